//! The rule on `unsafe`: the allocator (`src/pages.rs`) is the library's one file that may use
//! it; `lib.rs` denies it everywhere and allows it for that module alone.

use super::imports::code_only;
use super::SourceFile;

/// The module that may use `unsafe`, and the line of `lib.rs` that declares it.
const ALLOWED: &str = "pages";

/// Where `files` break the rule, one line each.
pub(super) fn unsafe_outside_pages(files: &[SourceFile]) -> Vec<String> {
    let mut found = Vec::new();
    let declaration = format!("pub mod {ALLOWED};");
    for f in files {
        let path = format!("src/{}", f.path.display());
        let code = code_only(&f.text);
        let lines: Vec<&str> = code.lines().map(str::trim).collect();
        for (i, line) in lines.iter().enumerate() {
            let uses = line.contains("unsafe ") || line.contains("unsafe{");
            if uses && f.module != [ALLOWED] {
                found.push(format!(
                    "{path}:{} uses unsafe (only src/{ALLOWED}.rs may)",
                    i + 1
                ));
            }
            if line.contains("allow(unsafe_code)")
                && lines.get(i + 1) != Some(&declaration.as_str())
            {
                found.push(format!(
                    "{path}:{} allows unsafe code for more than src/{ALLOWED}.rs",
                    i + 1
                ));
            }
        }
        let denies = ["#![deny(unsafe_code)]", "#![forbid(unsafe_code)]"];
        if f.module.is_empty() && !lines.iter().any(|l| denies.contains(l)) {
            found.push(format!("{path} does not deny unsafe code"));
        }
    }
    found
}
