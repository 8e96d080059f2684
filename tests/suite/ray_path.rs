//! The ray's path as it runs: the files rendering one pixel enters, recorded by
//! `smoothray::ray_path`, must be the path the book's first page tells, file for file and in
//! order, each with the file that calls into it; it stays short and one-way, and no file calls
//! back into one that called it. (That the record cannot skip a file is `ray_path_marks.rs`.)

use glam::Vec3;
use smoothray::chapters::ch05_smooth_shading;
use smoothray::geometry::normals::Weighting;
use smoothray::geometry::teapot::teapot;
use smoothray::ray_path::{record, Entered, Step};
use smoothray::render::camera::{render, Camera};
use smoothray::render::surface_point::Interpolation;
use smoothray::trace::world::TracedAs;

/// How many files the book lets a camera ray's path run through.
const MOST_FILES: usize = 12;

/// A file of the path, with the files it is entered from (the start of the path from none):
/// before the shadow rays, and for them (callers not already counted).
#[derive(Debug, PartialEq, Eq)]
struct PathFile {
    file: String,
    from: Vec<String>,
    shadow_from: Vec<String>,
}

/// What a recording shows: the files in the order first entered, each with where it is entered
/// from; the calls from one file into another, in all; and every chain of calls that comes back
/// into a file it left (a call cycle between files), as `a.rs → b.rs → a.rs`.
struct Walked {
    files: Vec<PathFile>,
    calls: usize,
    cycles: Vec<String>,
}

fn walked(log: &[Step]) -> Walked {
    let mut files: Vec<PathFile> = Vec::new();
    let (mut calls, mut cycles, mut shadow) = (0, Vec::new(), false);
    let mut stack: Vec<&str> = Vec::new();
    for step in log {
        let entered = match step {
            Step::Enter(e) => e.file.trim_start_matches("src/"),
            Step::Leave => {
                stack.pop();
                continue;
            }
            Step::ShadowRays => {
                shadow = true;
                continue;
            }
        };
        let caller = stack.last().copied();
        stack.push(entered);
        if caller == Some(entered) {
            continue;
        }
        calls += 1;
        if stack[..stack.len() - 1].contains(&entered) {
            let mut chain: Vec<&str> = Vec::new();
            for f in &stack {
                if chain.last() != Some(f) {
                    chain.push(f);
                }
            }
            let start = chain.iter().position(|f| *f == entered).unwrap();
            let cycle = chain[start..].join(" → ");
            if !cycles.contains(&cycle) {
                cycles.push(cycle);
            }
        }
        let index = match files.iter().position(|f| f.file == entered) {
            Some(i) => i,
            None => {
                files.push(PathFile {
                    file: entered.to_owned(),
                    from: Vec::new(),
                    shadow_from: Vec::new(),
                });
                files.len() - 1
            }
        };
        let (f, Some(caller)) = (&mut files[index], caller) else {
            continue;
        };
        let known = f.from.iter().chain(&f.shadow_from).any(|c| c == caller);
        if !known {
            match shadow {
                false => f.from.push(caller.to_owned()),
                true => f.shadow_from.push(caller.to_owned()),
            }
        }
    }
    Walked {
        files,
        calls,
        cycles,
    }
}

/// The scene of chapter 5's smooth teapot traced as `geometry`, as every chapter renders by
/// default (2 × 2 samples a pixel: one packet), its camera narrowed onto the body so that all
/// four rays of a pixel meet the teapot and are lit.
fn teapot_body(geometry: TracedAs) -> smoothray::render::scene::Scene {
    let mut scene = ch05_smooth_shading::scene(
        teapot(8).unwrap(),
        Weighting::Area,
        Interpolation::Barycentric,
    )
    .with_geometry(geometry, 1)
    .unwrap();
    let body = Vec3::new(0.3, 1.2, 0.0);
    scene.camera = Camera::look_at(Vec3::new(2.0, 3.0, 8.0), body, Vec3::Y, 1.0);
    scene
}

/// One pixel of `teapot_body(geometry)`, recorded.
fn recorded_path(geometry: TracedAs) -> Walked {
    let scene = teapot_body(geometry);
    let (image, log) = record(|| render(&scene, 1, 1, 2));
    // Lit red glaze, not the ground's grey or the sky's blue.
    let c = image.pixels[0];
    assert!(c.x > 2.0 * c.y && c.x > 2.0 * c.z, "{geometry:?}: {c}");
    walked(&log)
}

/// The files the numbered list under `### heading` of the book's first page names, in order
/// (the first `….rs` in backticks of each item), each with where its item says it is entered
/// from: "(the start)", "(entered from `a.rs`)", "(entered from `a.rs`; for the shadow rays,
/// from `b.rs`)" or "(entered for the shadow rays, from `b.rs`)".
fn book_path(heading: &str) -> Vec<PathFile> {
    let page = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("book/src/introduction.md"),
    )
    .unwrap();
    let start = page
        .find(&format!("### {heading}\n"))
        .unwrap_or_else(|| panic!("no '### {heading}' in the book's introduction"));
    let section = &page[start + heading.len() + 5..];
    let section = &section[..section.find("\n#").unwrap_or(section.len())];
    let files_in = |text: &str| -> Vec<String> {
        text.split('`')
            .skip(1)
            .step_by(2)
            .filter(|w| w.ends_with(".rs"))
            .map(str::to_owned)
            .collect()
    };
    section
        .lines()
        .filter(|l| {
            l.split_once(". ")
                .is_some_and(|(n, _)| n.parse::<u32>().is_ok())
        })
        .map(|l| {
            let (text, said) = l
                .trim_end()
                .strip_suffix(')')
                .and_then(|l| l.rsplit_once(" ("))
                .unwrap_or_else(|| panic!("'{l}' does not say where it is entered from"));
            let file = files_in(text)
                .into_iter()
                .next()
                .unwrap_or_else(|| panic!("no file in '{l}'"));
            let (from, shadow_from) = match said {
                "the start" => (Vec::new(), Vec::new()),
                said => {
                    let said = said
                        .strip_prefix("entered ")
                        .unwrap_or_else(|| panic!("'{l}': '({said})'"));
                    match said.split_once("for the shadow rays, ") {
                        Some((before, shadow)) => (files_in(before), files_in(shadow)),
                        None => (files_in(said), Vec::new()),
                    }
                }
            };
            PathFile {
                file,
                from,
                shadow_from,
            }
        })
        .collect()
}

#[test]
fn the_books_ray_path_is_the_recorded_one() {
    for (geometry, heading) in [
        (TracedAs::Mesh, "The default render"),
        (TracedAs::Exact, "With `--geometry exact`"),
    ] {
        let recorded = recorded_path(geometry);
        let told = book_path(heading);
        assert_eq!(
            told, recorded.files,
            "\nthe book's '{heading}' path (left) is not the recorded one (right)"
        );
    }
}

/// The path a reader follows is short and one-way: at most `MOST_FILES` files, each entered
/// from one file for the camera rays and from one more at most for the shadow rays.
#[test]
fn the_ray_path_is_short_and_one_way() {
    for geometry in [TracedAs::Mesh, TracedAs::Exact] {
        let Walked { files, .. } = recorded_path(geometry);
        assert!(
            files.len() <= MOST_FILES,
            "{geometry:?}: {} files, more than {MOST_FILES}",
            files.len()
        );
        for f in &files {
            assert!(
                f.from.len() <= 1 && f.shadow_from.len() <= 1,
                "{geometry:?}: {} is entered from {:?}, and for the shadow rays from {:?}",
                f.file,
                f.from,
                f.shadow_from
            );
        }
    }
}

/// No file calls into another that calls back into it, on any of the integrator's paths: the
/// camera ray's, the mirror's (chapter 6's spheres, bent reflections), the acne counts and the
/// oracle, Hanika's terminator, ray by ray and in tiles, mesh and exact.
#[test]
fn no_call_cycle_between_files() {
    use smoothray::chapters::ch06_reflective;
    use smoothray::render::settings::Terminator;
    let mut scenes = Vec::new();
    for geometry in [TracedAs::Mesh, TracedAs::Exact] {
        scenes.push((format!("{geometry:?}"), teapot_body(geometry)));
        let mirror = ch06_reflective::scene(teapot(4).unwrap(), true, 0.6, 3)
            .with_geometry(geometry, 1)
            .unwrap();
        let mut counted = mirror.clone();
        counted.integrator.count_own = true;
        let mut oracle = mirror.clone();
        oracle.integrator.exclude_own = true;
        let terminator = ch06_reflective::terminator_scene(teapot(4).unwrap(), Terminator::Hanika)
            .with_geometry(geometry, 1)
            .unwrap();
        scenes.push((format!("{geometry:?} mirror"), mirror));
        scenes.push((format!("{geometry:?} counted"), counted));
        scenes.push((format!("{geometry:?} oracle"), oracle));
        scenes.push((format!("{geometry:?} terminator"), terminator));
    }
    for (name, scene) in &scenes {
        let (_, log) = record(|| render(scene, 8, 6, 2));
        let Walked { cycles, calls, .. } = walked(&log);
        assert!(calls > 0, "{name}: nothing recorded");
        assert!(
            cycles.is_empty(),
            "{name}: calls come back:\n{}",
            cycles.join("\n")
        );
    }
}

/// The walk of a recording on invented steps: a cycle is caught, calls within a file and a
/// file's return to its caller are not entries, and a caller first met for the shadow rays is
/// told apart.
#[test]
fn the_recording_is_read_as_a_tree_of_files() {
    let enter = |file: &'static str| Step::Enter(Entered { file, line: 1 });
    let log = [
        enter("src/a.rs"),
        enter("src/b.rs"),
        enter("src/b.rs"),
        Step::Leave,
        enter("src/c.rs"),
        Step::Leave,
        Step::Leave,
        Step::ShadowRays,
        enter("src/c.rs"),
        Step::Leave,
        enter("src/b.rs"),
        Step::Leave,
    ];
    let w = walked(&log);
    let file = |file: &str, from: &[&str], shadow_from: &[&str]| PathFile {
        file: file.into(),
        from: from.iter().map(|s| s.to_string()).collect(),
        shadow_from: shadow_from.iter().map(|s| s.to_string()).collect(),
    };
    assert_eq!(
        w.files,
        [
            file("a.rs", &[], &[]),
            file("b.rs", &["a.rs"], &[]),
            file("c.rs", &["b.rs"], &["a.rs"]),
        ]
    );
    assert_eq!((w.calls, w.cycles.len()), (5, 0));
    let back = [enter("src/a.rs"), enter("src/b.rs"), enter("src/a.rs")];
    assert_eq!(walked(&back).cycles, ["a.rs → b.rs → a.rs"]);
}
