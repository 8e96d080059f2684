//! The house rules, checked so they hold after the next feature: small files (the library's
//! and the tests'), layers that import only the layers above them in `lib.rs`'s list, and no
//! import cycle between files. The source is read as text: imports are the `crate::…`,
//! `super::…` and `self::…` paths outside comments, resolved to the file of the longest module
//! they name. A parent module naming its own children by a bare path (`sah::TRAVERSAL_COST` in
//! `bvh/mod.rs`) is not counted: a folder's `mod.rs` declares its children and holds what they
//! share.
//!
//! How imports are read is in `imports.rs`; the rules themselves, and their checks, are here.

mod imports;
mod unsafe_code;

use imports::{cycles, file_graph, layers};
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use unsafe_code::unsafe_outside_pages;

/// The most lines a source file may have, the library's or a test's: past about 300 a file is
/// usually two ideas (STYLE.md); 400 leaves room to finish one.
const MAX_LINES: usize = 400;

/// One source file of the library: its module path (`["trace", "bvh", "traverse"]`), the
/// folder it belongs to (a module with children shares theirs), and its text.
pub(crate) struct SourceFile {
    pub(crate) path: PathBuf,
    pub(crate) module: Vec<String>,
    pub(crate) folder: Vec<String>,
    pub(crate) text: String,
}

/// Every `.rs` file below `src/`.
pub(crate) fn library() -> Vec<SourceFile> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut paths = Vec::new();
    collect_rs(&src, &mut paths);
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let rel = path.strip_prefix(&src).unwrap();
            let mut module: Vec<String> = rel
                .with_extension("")
                .iter()
                .map(|s| s.to_string_lossy().into_owned())
                .collect();
            if matches!(module.last().map(String::as_str), Some("mod" | "lib")) {
                module.pop();
            }
            // A module with a folder of children (`x.rs` beside `x/`, or `x/mod.rs`) belongs
            // to that folder; any other file to its parent's.
            let has_children = path.file_name().unwrap() == "mod.rs"
                || path.file_name().unwrap() == "lib.rs"
                || path.with_extension("").is_dir();
            let mut folder = module.clone();
            if !has_children {
                folder.pop();
            }
            let text = std::fs::read_to_string(&path).unwrap();
            SourceFile {
                path: rel.to_path_buf(),
                module,
                folder,
                text,
            }
        })
        .collect()
}

fn collect_rs(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            collect_rs(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Every `.rs` file below `tests/`, each by its path from the crate's root
/// (`tests/suite/cli.rs`), with its text.
fn test_files() -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut paths = Vec::new();
    collect_rs(&root.join("tests"), &mut paths);
    paths.sort();
    paths
        .into_iter()
        .map(|path| {
            let text = std::fs::read_to_string(&path).unwrap();
            (path.strip_prefix(root).unwrap().to_path_buf(), text)
        })
        .collect()
}

/// The size rule, for any file: a line saying so when `text` has more than `MAX_LINES` lines,
/// naming the file by `path` and saying how to split it.
fn too_long(path: &str, text: &str, split_by: &str) -> Option<String> {
    let lines = text.lines().count();
    (lines > MAX_LINES)
        .then(|| format!("{path} has {lines} lines (at most {MAX_LINES}: split it by {split_by})"))
}

/// The test files in `files` that break the size rule, one line each.
fn long_test_files(files: &[(PathBuf, String)]) -> Vec<String> {
    files
        .iter()
        .filter_map(|(path, text)| too_long(&path.display().to_string(), text, "what it checks"))
        .collect()
}

/// What breaks the rules in `files`, one line each.
fn violations(files: &[SourceFile]) -> Vec<String> {
    let mut found = Vec::new();
    // Small files.
    for f in files {
        let path = format!("src/{}", f.path.display());
        found.extend(too_long(&path, &f.text, "idea"));
    }
    // No two files share a name (a folder's `mod.rs` aside, and each chapter's own folder,
    // whose `picture.rs` is that chapter's): two `props.rs` read as one file.
    let mut by_name: std::collections::BTreeMap<String, Vec<String>> = Default::default();
    for f in files
        .iter()
        .filter(|f| f.module.first().is_none_or(|l| l != "chapters"))
    {
        let name = f.path.file_name().unwrap().to_string_lossy().into_owned();
        if name != "mod.rs" {
            by_name
                .entry(name)
                .or_default()
                .push(format!("src/{}", f.path.display()));
        }
    }
    for (name, paths) in by_name.iter().filter(|(_, p)| p.len() > 1) {
        found.push(format!(
            "{} files share the name {name}: {}",
            paths.len(),
            paths.join(", ")
        ));
    }
    // Layers import only the layers above them.
    let lib = files.iter().find(|f| f.module.is_empty()).expect("lib.rs");
    let order = layers(&lib.text);
    let rank = |m: &[String]| m.first().and_then(|l| order.iter().position(|o| o == l));
    let graph = file_graph(files);
    for (k, to) in graph.iter().enumerate() {
        let Some(from) = rank(&files[k].module) else {
            continue;
        };
        for &t in to {
            if let Some(r) = rank(&files[t].module).filter(|&r| r > from) {
                found.push(format!(
                    "src/{} ({}) imports src/{} from a layer below it ({})",
                    files[k].path.display(),
                    order[from],
                    files[t].path.display(),
                    order[r]
                ));
            }
        }
    }
    // No import cycle: each file reads after the files it imports (the restructure removed
    // the last ones, within folders too: camera ↔ scene ↔ integrator, build ↔ wide ↔
    // traverse, mesh ↔ surface).
    for component in cycles(&graph) {
        let folders: BTreeSet<&[String]> = component
            .iter()
            .map(|&k| files[k].folder.as_slice())
            .collect();
        let mut names: Vec<String> = component
            .iter()
            .map(|&k| format!("src/{}", files[k].path.display()))
            .collect();
        names.sort();
        let span = if folders.len() > 1 {
            "spans folders"
        } else {
            "within one folder"
        };
        found.push(format!("an import cycle {span}: {}", names.join(" ↔ ")));
    }
    found.extend(unsafe_outside_pages(files));
    found
}

#[test]
fn the_library_keeps_the_house_rules() {
    let files = library();
    let found = violations(&files);
    assert!(found.is_empty(), "\n{}", found.join("\n"));
}

/// The tests keep the library's size rule: no file below `tests/` over `MAX_LINES`.
#[test]
fn the_tests_keep_the_size_rule() {
    let files = test_files();
    // The walk reaches the suite's root and the folders below it.
    for file in ["tests/suite/main.rs", "tests/suite/structure/imports.rs"] {
        assert!(files.iter().any(|(p, _)| p == Path::new(file)), "{file}");
    }
    let found = long_test_files(&files);
    assert!(found.is_empty(), "\n{}", found.join("\n"));
}

/// The same check on a small invented tree: each rule broken once is caught.
#[test]
fn each_house_rule_catches_its_breach() {
    let file = |path: &str, text: &str| {
        let module: Vec<String> = path
            .trim_end_matches(".rs")
            .split('/')
            .filter(|s| *s != "mod" && *s != "lib")
            .map(str::to_owned)
            .collect();
        let mut folder = module.clone();
        if !(path.ends_with("mod.rs") || path == "lib.rs") {
            folder.pop();
        }
        SourceFile {
            path: PathBuf::from(path),
            module,
            folder,
            text: text.to_owned(),
        }
    };
    let lib = "//! - [`geometry`]: shapes.\n//! - [`render`]: pixels.\n#![deny(unsafe_code)]\n\
               pub mod geometry;\npub mod render;\n";
    let tree = |mesh: &str, camera: &str, scene: &str| {
        vec![
            file("lib.rs", lib),
            file("geometry/mod.rs", "pub mod mesh;\n"),
            file("geometry/mesh.rs", mesh),
            file("render/mod.rs", "pub mod camera;\npub mod scene;\n"),
            file("render/camera.rs", camera),
            file("render/scene.rs", scene),
        ]
    };
    let clean = tree(
        "// crate::render::camera in a comment is no import\nlet s = \"crate::render\";\n",
        "use crate::geometry::mesh::Mesh;\nuse super::scene::Scene;\n",
        "use crate::geometry::{mesh::Mesh};\n",
    );
    assert_eq!(violations(&clean), Vec::<String>::new());

    let upward = tree("use crate::render::{camera::Camera, scene};\n", "", "");
    let v = violations(&upward);
    assert!(
        v.iter()
            .any(|l| l.contains("geometry/mesh.rs (geometry) imports src/render/camera.rs")),
        "{v:?}"
    );

    // A cycle is caught inside one folder, and through two.
    let in_folder = tree(
        "",
        "use super::scene::Scene;\n",
        "use super::camera::Camera;\n",
    );
    let v = violations(&in_folder);
    assert!(
        v.iter().any(|l| l.contains("cycle within one folder")),
        "{v:?}"
    );
    let mut across = tree("fn f() { crate::render::scene::g() }\n", "", "");
    across.push(file("geometry/shape.rs", ""));
    across[5].text = "use crate::geometry::mesh::Mesh;\n".into();
    let lib_both = "//! - [`render`]: pixels.\n//! - [`geometry`]: shapes.\n\
                    #![deny(unsafe_code)]\npub mod geometry;\npub mod render;\n";
    across[0].text = lib_both.into();
    let v = violations(&across);
    assert!(v.iter().any(|l| l.contains("cycle spans folders")), "{v:?}");

    let mut twice = tree("", "", "");
    twice.push(file("geometry/camera.rs", ""));
    let v = violations(&twice);
    assert!(
        v.iter()
            .any(|l| l.contains("2 files share the name camera.rs")),
        "{v:?}"
    );

    // `unsafe` outside `pages.rs`, or allowed for another module, or not denied at all.
    let mut risky = tree(
        "fn f() { unsafe { g() } } // unsafe { in a comment }\n",
        "",
        "",
    );
    risky[0].text = lib.replace(
        "pub mod geometry",
        "#[allow(unsafe_code)]\npub mod geometry",
    );
    let v = violations(&risky);
    assert!(
        v.iter().any(|l| l.contains("mesh.rs:1 uses unsafe")),
        "{v:?}"
    );
    assert!(
        v.iter().any(|l| l.contains("lib.rs:4 allows unsafe")),
        "{v:?}"
    );
    risky[0].text = lib.replace("#![deny(unsafe_code)]", "");
    let v = violations(&risky);
    assert!(v.iter().any(|l| l.contains("does not deny")), "{v:?}");

    let mut long = tree("", "", "");
    long[2].text = "let x = 1;\n".repeat(MAX_LINES + 1);
    let v = violations(&long);
    assert!(
        v.iter()
            .any(|l| l.contains("geometry/mesh.rs has 401 lines")),
        "{v:?}"
    );

    // A test file too, named by its path from the crate's root: one line over the most is
    // caught, and a file of exactly the most is not.
    let test = |path: &str, lines: usize| (PathBuf::from(path), "#[test]\n".repeat(lines));
    let v = long_test_files(&[
        test("tests/suite/short.rs", MAX_LINES),
        test("tests/suite/cli/long.rs", MAX_LINES + 1),
    ]);
    assert_eq!(
        v,
        ["tests/suite/cli/long.rs has 401 lines (at most 400: split it by what it checks)"]
    );
}

/// The units a measured figure is given in: a doc comment saying one is a lab diary (the
/// performance notes keep those; the comment says why in a line and links there).
const MEASURED_UNITS: [&str; 7] = ["ms", "µs", "ns", "Mrays", "MB", "GB", "KB"];

/// The doc comment lines of `text` (outside quotes) that give a measured figure: a number
/// followed by one of `MEASURED_UNITS`, or a figure and the one it became ("8.5 → 8.8").
fn measured_figures(path: &str, text: &str) -> Vec<String> {
    let mut found = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let code = line.trim_start();
        let Some(doc) = code
            .strip_prefix("///")
            .or_else(|| code.strip_prefix("//!"))
        else {
            continue;
        };
        // Quoted text is an example of output, not a claim.
        let doc: String = doc.split('"').step_by(2).collect::<Vec<_>>().join(" ");
        let words: Vec<&str> = doc.split_whitespace().collect();
        let number = |w: &str| {
            let w = w.trim_start_matches(['(', '[']);
            w.starts_with(|c: char| c.is_ascii_digit())
                && w.chars()
                    .all(|c| c.is_ascii_digit() || ".,-–×⁰¹²³⁴⁵⁶⁷⁸⁹".contains(c))
        };
        let unit = |w: &str| {
            let w = w.trim_end_matches([')', ',', ';', '.', ':', '/']);
            MEASURED_UNITS
                .iter()
                .any(|u| w == *u || w.strip_prefix(u) == Some("/s"))
        };
        let glued = words.iter().any(|w| {
            let digits = w
                .trim_start_matches('(')
                .find(|c: char| !c.is_ascii_digit() && c != '.');
            digits.is_some_and(|k| k > 0 && unit(&w.trim_start_matches('(')[k..]))
        });
        let spaced = words.windows(2).any(|p| number(p[0]) && unit(p[1]));
        let became = words
            .windows(3)
            .any(|p| number(p[0]) && p[1] == "→" && number(p[2]));
        if glued || spaced || became {
            found.push(format!("{path}:{}: {}", i + 1, line.trim()));
        }
    }
    found
}

/// No doc comment in `src/` keeps a measured figure: code says why, the performance notes say
/// how much.
#[test]
fn doc_comments_keep_no_measured_figures() {
    let found: Vec<String> = library()
        .iter()
        .flat_map(|f| measured_figures(&format!("src/{}", f.path.display()), &f.text))
        .collect();
    assert!(
        found.is_empty(),
        "move these figures to book/src/performance.md and link there:\n{}",
        found.join("\n")
    );
    // Each form is caught on an invented file, and the ordinary words are not.
    let text = "/// 64 MB at 10⁶ triangles\n/// (30ms a frame)\n/// 8.5 → 8.8 Mrays/s\n\
                /// the \"52.2 ms\" headline\n/// a 70% black box, 10⁻⁴ of the size\n\
                let t = 3; // 5 ms in code comments is not a doc\n";
    let v = measured_figures("x.rs", text);
    assert_eq!(v.len(), 3, "{v:?}");
}
