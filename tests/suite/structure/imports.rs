//! Reading a library file's imports, for the layer and cycle rules: the module paths its code
//! names, the import graph between files, the layers `lib.rs` lists, and the graph's cycles.

use super::SourceFile;
use std::collections::{BTreeMap, BTreeSet};

/// The code of `text` without `//` comments (doc comments name paths in prose) and without
/// string literals' contents (raw strings are not handled: the library has none).
pub(super) fn code_only(text: &str) -> String {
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
pub(super) fn file_graph(files: &[SourceFile]) -> Vec<BTreeSet<usize>> {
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
pub(super) fn layers(lib: &str) -> Vec<String> {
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
pub(super) fn cycles(graph: &[BTreeSet<usize>]) -> Vec<Vec<usize>> {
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
