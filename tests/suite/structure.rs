//! The house rules, checked so they hold after the next feature: small files, layers that
//! import only the layers above them in `lib.rs`'s list, and no import cycle between files.
//! The source is read as text: imports are the `crate::…`, `super::…` and `self::…` paths
//! outside comments, resolved to the file of the longest module they name. A parent module
//! naming its own children by a bare path (`sah::TRAVERSAL_COST` in `bvh/mod.rs`) is not
//! counted: a folder's `mod.rs` declares its children and holds what they share.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The most lines a source file may have: past about 300 a file is usually two ideas
/// (STYLE.md); 400 leaves room to finish one.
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

/// The code of `text` without `//` comments (doc comments name paths in prose) and without
/// string literals' contents (raw strings are not handled: the library has none).
fn code_only(text: &str) -> String {
    let mut out = String::new();
    for line in text.lines() {
        let mut in_string = false;
        let mut prev = ' ';
        let mut chars = line.chars().peekable();
        while let Some(c) = chars.next() {
            if in_string {
                if c == '"' && prev != '\\' {
                    in_string = false;
                    out.push('"');
                }
                prev = if prev == '\\' && c == '\\' { ' ' } else { c };
                continue;
            }
            if c == '/' && chars.peek() == Some(&'/') {
                break;
            }
            // A quote as a character literal (`'"'`) opens no string.
            if c == '\'' && chars.peek() == Some(&'"') {
                out.push(c);
                out.push(chars.next().unwrap());
                prev = '"';
                continue;
            }
            if c == '"' {
                in_string = true;
            }
            out.push(c);
            prev = c;
        }
        out.push('\n');
    }
    out
}

/// Every module path `file` imports or names: `crate::a::b::{c::D, e}` gives `a::b::c::D` and
/// `a::b::e`; `super::` and `self::` are resolved against the file's own module.
fn imported_paths(file: &SourceFile) -> Vec<Vec<String>> {
    let code = code_only(&file.text);
    let bytes: Vec<char> = code.chars().collect();
    let mut paths = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let starts_word = i == 0 || !(bytes[i - 1].is_alphanumeric() || bytes[i - 1] == '_');
        let rest: String = bytes[i..bytes.len().min(i + 7)].iter().collect();
        let root = if !starts_word {
            None
        } else if rest.starts_with("crate::") {
            Some((Vec::new(), 7))
        } else if rest.starts_with("super::") {
            let mut m = file.module.clone();
            m.pop();
            let mut skip = 7;
            // `super::super::`
            while bytes[i + skip..]
                .iter()
                .collect::<String>()
                .starts_with("super::")
            {
                m.pop();
                skip += 7;
            }
            Some((m, skip))
        } else if rest.starts_with("self::") {
            Some((file.module.clone(), 6))
        } else {
            None
        };
        match root {
            Some((prefix, skip)) => {
                let (found, end) = parse_tree(&bytes, i + skip, prefix);
                paths.extend(found);
                i = end.max(i + 1);
            }
            None => i += 1,
        }
    }
    paths
}

/// Parses `a::b::{c, d::e}` from `at`, each leaf path prefixed by `prefix`.
fn parse_tree(s: &[char], mut at: usize, mut prefix: Vec<String>) -> (Vec<Vec<String>>, usize) {
    loop {
        if s.get(at) == Some(&'{') {
            let mut out = Vec::new();
            at += 1;
            loop {
                while s.get(at).is_some_and(|c| c.is_whitespace() || *c == ',') {
                    at += 1;
                }
                match s.get(at) {
                    Some('}') | None => return (out, at + 1),
                    _ => {}
                }
                let (inner, end) = parse_tree(s, at, prefix.clone());
                out.extend(inner);
                at = end;
            }
        }
        let start = at;
        while s.get(at).is_some_and(|c| c.is_alphanumeric() || *c == '_') {
            at += 1;
        }
        if at == start {
            return (vec![prefix], at);
        }
        prefix.push(s[start..at].iter().collect());
        if s.get(at) == Some(&':') && s.get(at + 1) == Some(&':') {
            at += 2;
        } else {
            return (vec![prefix], at);
        }
    }
}

/// The import graph between files: for each file, the files whose modules it names (by the
/// longest module prefix of each path), itself left out.
fn file_graph(files: &[SourceFile]) -> Vec<BTreeSet<usize>> {
    let by_module: BTreeMap<&[String], usize> = files
        .iter()
        .enumerate()
        .map(|(k, f)| (f.module.as_slice(), k))
        .collect();
    files
        .iter()
        .enumerate()
        .map(|(k, f)| {
            let mut to = BTreeSet::new();
            for path in imported_paths(f) {
                let target = (0..=path.len())
                    .rev()
                    .find_map(|n| by_module.get(&path[..n]).copied());
                if let Some(t) = target.filter(|&t| t != k && !files[t].module.is_empty()) {
                    to.insert(t);
                }
            }
            to
        })
        .collect()
}

/// The layers in the order `lib.rs` lists them (`//! - [`name`]: …`), checked against its
/// `pub mod` lines so the list cannot drift from the crate.
fn layers(lib: &str) -> Vec<String> {
    let listed: Vec<String> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("//! - [`"))
        .filter_map(|l| l.split('`').next())
        .map(str::to_owned)
        .collect();
    let mut declared: Vec<String> = lib
        .lines()
        .filter_map(|l| l.strip_prefix("pub mod "))
        .map(|l| l.trim_end_matches(';').to_owned())
        .collect();
    let mut sorted = listed.clone();
    sorted.sort();
    declared.sort();
    assert_eq!(
        sorted, declared,
        "lib.rs lists other layers than it declares"
    );
    listed
}

/// Strongly connected components (Tarjan), each as its files, for those of two or more.
fn cycles(graph: &[BTreeSet<usize>]) -> Vec<Vec<usize>> {
    struct State<'g> {
        graph: &'g [BTreeSet<usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on_stack: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for &w in s.graph[v].iter() {
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                _ => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                component.push(w);
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                s.out.push(component);
            }
        }
    }
    let n = graph.len();
    let mut s = State {
        graph,
        index: vec![None; n],
        low: vec![0; n],
        on_stack: vec![false; n],
        stack: Vec::new(),
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

/// What breaks the rules in `files`, one line each.
fn violations(files: &[SourceFile]) -> Vec<String> {
    let mut found = Vec::new();
    // Small files.
    for f in files {
        let lines = f.text.lines().count();
        if lines > MAX_LINES {
            found.push(format!(
                "src/{} has {lines} lines (at most {MAX_LINES}: split it by idea)",
                f.path.display()
            ));
        }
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
    found
}

#[test]
fn the_library_keeps_the_house_rules() {
    let files = library();
    let found = violations(&files);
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
    let lib = "//! - [`geometry`]: shapes.\n//! - [`render`]: pixels.\n\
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
                    pub mod geometry;\npub mod render;\n";
    across[0].text = lib_both.into();
    let v = violations(&across);
    assert!(v.iter().any(|l| l.contains("cycle spans folders")), "{v:?}");

    let mut long = tree("", "", "");
    long[2].text = "let x = 1;\n".repeat(MAX_LINES + 1);
    let v = violations(&long);
    assert!(
        v.iter()
            .any(|l| l.contains("geometry/mesh.rs has 401 lines")),
        "{v:?}"
    );
}
