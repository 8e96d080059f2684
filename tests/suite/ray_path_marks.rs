//! Every function another file can call in the layers a ray runs through carries the
//! recorder's mark, so the recorded ray path (`ray_path.rs`) cannot skip a file.

use crate::structure::{library, SourceFile};

/// The mark every function another file can call opens with.
const MARK: &str = "crate::ray_path!();";

/// The layers a ray runs through, whose functions carry the mark.
const RECORDED_LAYERS: [&str; 3] = ["geometry", "trace", "render"];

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
