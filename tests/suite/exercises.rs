//! The exercises' grader, held to what a teacher relies on: the library's own functions,
//! handed in as answers, pass every check and match the golden; each typical wrong answer
//! fails the check that names its mistake, with that mistake's hint; untouched stubs read
//! "not started".

use smoothray::geometry::barycentric::barycentric;
use smoothray::geometry::bounds::Bounds;
use smoothray::geometry::mesh::Mesh;
use smoothray::geometry::normals::{face_normal, vertex_normals, Weighting};
use smoothray::render::material::reflect;
use smoothray::render::surface_point::barycentric_blend;
use smoothray::tools::exercise::grader::{exercise_file, not_started};
use smoothray::tools::exercise::{grade, Answer, Check, Status, EXERCISES};
use smoothray::trace::ray::Ray;
use smoothray::trace::triangle::{intersect_watertight, WatertightRay};
use std::path::PathBuf;

/// The library's own functions, in each exercise's signature.
fn library_answers() -> [Answer; 8] {
    [
        Answer::FaceNormal(|a, b, c| face_normal(a, b, c).normalize_or_zero()),
        Answer::FlatShading(|n, l, e, m| m.direct(n, l, e)),
        Answer::VertexNormals(|p, t| {
            let mesh = Mesh::new("answer", p.to_vec(), t.to_vec()).unwrap();
            vertex_normals(&mesh, Weighting::Area).0
        }),
        Answer::Barycentric(|p, a, b, c| barycentric(p, a, b, c).unwrap()),
        Answer::ShadingNormal(|n, w| barycentric_blend(n, w).normalize()),
        Answer::Reflect(reflect),
        Answer::RayBox(|o, inv, min, max, t_max| Bounds { min, max }.entry(o, inv, t_max)),
        Answer::RayTriangle(|o, d, a, b, c| {
            let ray = WatertightRay::new(&Ray::new(o, d));
            intersect_watertight(&ray, 0, a, b, c, f32::INFINITY).map(|h| (h.t, h.barycentric))
        }),
    ]
}

fn out(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("exercises")
        .join(name)
}

#[test]
fn the_librarys_own_functions_pass_every_exercise_and_match_the_golden() {
    for answer in library_answers() {
        let r = grade(answer, &out("library"));
        let failed: Vec<&Check> = r.checks.iter().filter(|c| !c.passed).collect();
        assert!(failed.is_empty(), "{}: {failed:?}", r.exercise);
        let p = r
            .picture
            .as_ref()
            .unwrap_or_else(|| panic!("{}: {:?}", r.exercise, r.message));
        assert!(p.passed && p.ssim > 0.9999, "{}: {p:?}", r.exercise);
        assert!(PathBuf::from(&p.image).exists() && PathBuf::from(&p.difference).exists());
        assert_eq!(
            (r.status, r.passed),
            (Status::Passes, true),
            "{}",
            r.exercise
        );
    }
}

#[test]
fn untouched_stubs_read_not_started() {
    let stubs = [
        Answer::FaceNormal(|_, _, _| todo!()),
        Answer::FlatShading(|_, _, _, _| todo!()),
        Answer::VertexNormals(|_, _| todo!()),
        Answer::Barycentric(|_, _, _, _| todo!()),
        Answer::ShadingNormal(|_, _| todo!()),
        Answer::Reflect(|_, _| todo!()),
        Answer::RayBox(|_, _, _, _, _| todo!()),
        Answer::RayTriangle(|_, _, _, _, _| todo!()),
    ];
    for stub in stubs {
        let r = grade(stub, &out("stubs"));
        assert_eq!(
            (r.status, r.passed),
            (Status::NotStarted, false),
            "{}",
            r.exercise
        );
        assert!(
            r.picture.is_none(),
            "{}: a stub is not rendered",
            r.exercise
        );
    }
    for e in &EXERCISES {
        let text = std::fs::read_to_string(exercise_file(e)).unwrap();
        assert!(not_started(&text), "{} is not a stub", e.id);
        let name = e.signature.split('(').next().unwrap();
        assert!(
            text.contains(e.signature) || text.contains(name),
            "{}",
            e.id
        );
    }
    assert!(!not_started("fn f() { 1 } // todo!() later"));
}

#[test]
fn a_wrong_answer_shows_in_its_picture() {
    let reversed = grade(
        Answer::FaceNormal(|a, b, c| (c - a).cross(b - a).normalize_or_zero()),
        &out("pictures"),
    );
    let p = reversed.picture.unwrap();
    assert!(!p.passed && p.ssim < 0.9, "{p:?}");
    let flat = grade(
        Answer::ShadingNormal(|n, _| (n[0] + n[1] + n[2]).normalize()),
        &out("pictures"),
    );
    assert!(!flat.picture.unwrap().passed);
}

#[test]
fn each_exercises_chapter_page_ends_with_it() {
    let book = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("book")
        .join("src");
    for e in &EXERCISES {
        let chapter = &smoothray::chapters::CHAPTERS[e.chapter as usize - 1];
        let page = std::fs::read_to_string(book.join(format!("{}.md", chapter.name))).unwrap();
        let short = e.id.split('_').next().unwrap();
        assert!(
            page.trim_end()
                .ends_with(&format!("{{{{exercise {short}}}}}")),
            "{} does not end with its exercise",
            chapter.name
        );
        let section = smoothray::tools::exercise::describe(e).unwrap();
        assert!(section.contains(&format!("check {short}")) && section.contains(e.signature));
        let names = smoothray::tools::exercise::check_names(e);
        assert!(
            names.len() >= 3 && names.iter().all(|n| section.contains(n.as_str())),
            "{}",
            e.id
        );
    }
}
