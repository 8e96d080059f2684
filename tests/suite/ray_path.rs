//! The ray's path as it runs: the files rendering one pixel enters, recorded by
//! `smoothray::ray_path`, must be the path the book's first page tells, file for file and in
//! order; and every function another file can call carries the recorder's mark, so the record
//! cannot skip a file.

use crate::structure::{library, SourceFile};
use glam::Vec3;
use smoothray::chapters::ch05_smooth_shading;
use smoothray::geometry::normals::Weighting;
use smoothray::geometry::teapot::teapot;
use smoothray::ray_path::{record, Entered};
use smoothray::render::camera::Camera;
use smoothray::render::film::render;
use smoothray::render::surface_point::Interpolation;
use smoothray::trace::world::TracedAs;

/// The mark every function another file can call opens with.
const MARK: &str = "crate::ray_path!();";

/// The layers a ray runs through, whose functions carry the mark.
const RECORDED_LAYERS: [&str; 3] = ["geometry", "trace", "render"];

/// Each file in the order it is first entered (`src/` left out), with how many times the path
/// enters it: a call from another file into it (calls within the file are one entry).
fn first_entered(log: &[Entered]) -> Vec<(String, usize)> {
    let mut order: Vec<(String, usize)> = Vec::new();
    let mut previous = "";
    for e in log {
        let file = e.file.trim_start_matches("src/");
        if file == previous {
            continue;
        }
        previous = file;
        match order.iter_mut().find(|(f, _)| f == file) {
            Some((_, n)) => *n += 1,
            None => order.push((file.to_owned(), 1)),
        }
    }
    order
}

/// One pixel of chapter 5's smooth teapot traced as `geometry`, as every chapter renders by
/// default (2 × 2 samples: one packet), its camera narrowed onto the body so that all four
/// rays meet the teapot and are lit; the files it entered.
fn recorded_path(geometry: TracedAs) -> Vec<(String, usize)> {
    let mut scene = ch05_smooth_shading::scene(
        teapot(8).unwrap(),
        Weighting::Area,
        Interpolation::Barycentric,
    )
    .with_geometry(geometry, 1)
    .unwrap();
    let body = Vec3::new(0.3, 1.2, 0.0);
    scene.camera = Camera::look_at(Vec3::new(2.0, 3.0, 8.0), body, Vec3::Y, 1.0);
    let (image, log) = record(|| render(&scene, 1, 1, 2));
    // Lit red glaze, not the ground's grey or the sky's blue.
    let c = image.pixels[0];
    assert!(c.x > 2.0 * c.y && c.x > 2.0 * c.z, "{geometry:?}: {c}");
    first_entered(&log)
}

/// The files the numbered list under `### heading` of the book's first page names, in order
/// (the first `….rs` in backticks of each item), each with the entries its item ends with
/// ("(entered once)", "(entered 3 times)").
fn book_path(heading: &str) -> Vec<(String, usize)> {
    let page = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("book/src/introduction.md"),
    )
    .unwrap();
    let start = page
        .find(&format!("### {heading}\n"))
        .unwrap_or_else(|| panic!("no '### {heading}' in the book's introduction"));
    let section = &page[start + heading.len() + 5..];
    let section = &section[..section.find("\n#").unwrap_or(section.len())];
    section
        .lines()
        .filter(|l| {
            l.split_once(". ")
                .is_some_and(|(n, _)| n.parse::<u32>().is_ok())
        })
        .map(|l| {
            let file = l
                .split('`')
                .skip(1)
                .step_by(2)
                .find(|w| w.ends_with(".rs"))
                .unwrap_or_else(|| panic!("no file in '{l}'"))
                .to_owned();
            let entered = l
                .rsplit_once("(entered ")
                .map(|(_, count)| count.trim_end().trim_end_matches(')'))
                .unwrap_or_else(|| panic!("'{l}' does not say how often it is entered"));
            let count = match entered {
                "once" => 1,
                n => n
                    .trim_end_matches(" times")
                    .parse()
                    .unwrap_or_else(|_| panic!("'{l}': 'entered {n}'")),
            };
            (file, count)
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
            told, recorded,
            "\nthe book's '{heading}' path (left) is not the recorded one (right)"
        );
    }
}

/// The functions of `file` that another file can call (public ones, trait methods, and every
/// function of a module with children, which its children can call) and that do not open with
/// the mark, as `path:line`. Read from rustfmt's layout: one item per line, four spaces a
/// level.
fn unmarked(file: &SourceFile) -> Vec<String> {
    let lines: Vec<&str> = file.text.lines().collect();
    let has_children = file.folder == file.module;
    let ends = |j: usize, s: &str| lines[j].trim_end().ends_with(s);
    let body_or_end = |from: usize| (from..lines.len()).find(|&j| ends(j, "{") || ends(j, ";"));
    // Open `impl` and `trait` blocks: their indentation, and whether other files call in.
    let mut blocks: Vec<(usize, bool)> = Vec::new();
    let mut found = Vec::new();
    let mut i = 0;
    while i < lines.len() {
        let code = lines[i].trim_start();
        let indent = lines[i].len() - code.len();
        if code.starts_with('}') && blocks.last().is_some_and(|b| b.0 == indent) {
            blocks.pop();
        }
        let item = code.strip_prefix("pub ").or_else(|| {
            code.strip_prefix("pub(")
                .and_then(|c| c.split_once(") ").map(|(_, rest)| rest))
        });
        let public = item.is_some();
        let item = item.unwrap_or(code);
        if item.starts_with("impl") || item.starts_with("trait ") {
            let end = (i..lines.len())
                .find(|&j| ends(j, "{") || ends(j, "}"))
                .unwrap();
            if ends(end, "{") {
                let header = lines[i..=end].join(" ");
                let for_trait = item.starts_with("trait ")
                    || header.split(" where ").next().unwrap().contains(" for ");
                blocks.push((indent, for_trait));
            }
            i = end + 1;
            continue;
        }
        if item.starts_with("fn ") || item.starts_with("unsafe fn ") {
            let block = blocks.last().filter(|b| indent == b.0 + 4);
            let reachable = public || has_children || block.is_some_and(|b| b.1);
            if (indent == 0 || block.is_some()) && reachable {
                let end = body_or_end(i).unwrap();
                if ends(end, "{") && !ends(end, "{}") && lines[end + 1].trim() != MARK {
                    found.push(format!("src/{}:{}", file.path.display(), i + 1));
                }
            }
        }
        i += 1;
    }
    found
}

#[test]
fn every_function_a_ray_can_enter_is_recorded() {
    let files = library();
    let found: Vec<String> = files
        .iter()
        .filter(|f| RECORDED_LAYERS.contains(&f.module.first().map_or("", String::as_str)))
        .flat_map(unmarked)
        .collect();
    assert!(
        found.is_empty(),
        "these functions do not open with {MARK} (the ray path would not see them):\n{}",
        found.join("\n")
    );
}

/// The mark rule on invented files: a public function, a trait method and a parent module's
/// private function without the mark are each caught; a leaf file's private helper is not.
#[test]
fn an_unmarked_function_is_caught() {
    let file = |path: &str, children: bool, text: &str| {
        let module: Vec<String> = path
            .trim_end_matches(".rs")
            .split('/')
            .map(str::to_owned)
            .collect();
        let folder = if children {
            module.clone()
        } else {
            module[..module.len() - 1].to_vec()
        };
        SourceFile {
            path: path.into(),
            module,
            folder,
            text: text.to_owned(),
        }
    };
    let leaf = "pub fn seen(x: f32) -> f32 {\n    crate::ray_path!();\n    helper(x)\n}\n\n\
                fn helper(x: f32) -> f32 {\n    x\n}\n\n\
                impl Shape for Ball {\n    fn hit(&self) -> bool {\n        true\n    }\n}\n\n\
                impl Ball {\n    pub(crate) fn radius(\n        &self,\n    ) -> f32 {\n        \
                crate::ray_path!();\n        self.r\n    }\n\n    fn private(&self) {\n        \
                let _ = 1;\n    }\n}\n";
    assert_eq!(
        unmarked(&file("trace/ball.rs", false, leaf)),
        ["src/trace/ball.rs:11"]
    );
    let unmarked_pub = leaf.replacen("    crate::ray_path!();\n    helper(x)", "    helper(x)", 1);
    assert_eq!(
        unmarked(&file("trace/ball.rs", false, &unmarked_pub)),
        ["src/trace/ball.rs:1", "src/trace/ball.rs:10"]
    );
    // In a module with children, its private functions too.
    let parent = unmarked(&file("trace/ball.rs", true, leaf));
    assert_eq!(
        parent,
        [
            "src/trace/ball.rs:6",
            "src/trace/ball.rs:11",
            "src/trace/ball.rs:24"
        ]
    );
}
