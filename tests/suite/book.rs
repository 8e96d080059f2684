//! The book (`book/src/`) cannot drift from the code, and every lesson page has the parts a
//! learner follows: numbered listings from the source by anchor (each at most 40 lines: the
//! idea, not the file), captioned figures, a drawing where geometry is the idea, *Try it* and
//! *Where it fails*; no measured number typed by hand, every "chapter N" and first glossary
//! term a link (`tools::book::lint`), and every link and picture a page names is there.

use smoothray::chapters::CHAPTERS;
use smoothray::tools::book::lint::{glossary_terms, lint_book, lint_page};
use std::path::{Path, PathBuf};

/// The most lines an included fragment may have.
const MAX_FRAGMENT: usize = 40;

/// The chapters whose idea is geometry, and so have a drawing.
const DRAWN: [u32; 8] = [1, 3, 4, 6, 8, 9, 10, 11];

fn book() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("book/src")
}

fn pages() -> Vec<(PathBuf, String)> {
    let mut pages: Vec<_> = std::fs::read_dir(book())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect();
    pages.sort();
    pages
}

/// The sources of a page's `{{name …}}` directives (what stands before the first `|`).
fn directives(text: &str, name: &str) -> Vec<String> {
    text.split(&format!("{{{{{name} "))
        .skip(1)
        .filter_map(|rest| rest.split_once("}}"))
        .map(|(inner, _)| inner.split('|').next().unwrap_or("").trim().to_owned())
        .collect()
}

/// What is wrong with one listing, relative to the page in `dir`: None when it resolves.
fn listing_problem(dir: &Path, source: &str) -> Option<String> {
    let Some((path, anchor)) = source.rsplit_once(':') else {
        return Some(format!("{source}: a whole file, not an anchored fragment"));
    };
    // The book's own reader of anchors, as the tour's HTML build uses it.
    match smoothray::tools::book::fragment(&dir.join(path), anchor) {
        Err(e) => Some(e.to_string()),
        Ok(text) if text.trim().is_empty() => Some(format!("{source}: empty")),
        // The recorder's marks are the suite's instrumentation, not the page's idea.
        Ok(text) if text.contains("ray_path!") => {
            Some(format!("{source}: shows the ray-path mark"))
        }
        Ok(text) => {
            let n = text.lines().count();
            (n > MAX_FRAGMENT).then(|| format!("{source}: {n} lines (at most {MAX_FRAGMENT})"))
        }
    }
}

#[test]
fn every_listing_names_an_anchor_that_exists() {
    let mut problems = Vec::new();
    let mut count = 0;
    for (page, text) in pages() {
        assert!(
            !text.contains("{{#include"),
            "{}: an unnumbered include",
            page.display()
        );
        for source in directives(&text, "listing") {
            count += 1;
            if let Some(p) = listing_problem(page.parent().unwrap(), &source) {
                problems.push(format!("{}: {p}", page.display()));
            }
        }
    }
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
    assert!(count >= CHAPTERS.len(), "{count} listings");
}

/// The check can fail: a missing anchor, a missing file and an overlong fragment are caught.
#[test]
fn a_missing_anchor_is_caught() {
    let dir = book();
    let src = "../../src/geometry/normals.rs";
    assert_eq!(listing_problem(&dir, &format!("{src}:face_normal")), None);
    let missing = listing_problem(&dir, &format!("{src}:no_such_anchor")).unwrap();
    assert!(missing.contains("no anchor 'no_such_anchor'"), "{missing}");
    let file = listing_problem(&dir, "../../src/no_such.rs:x").unwrap();
    assert!(file.contains("cannot read"), "{file}");
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("book");
    std::fs::create_dir_all(&tmp).unwrap();
    let long = format!(
        "// ANCHOR: long\n{}// ANCHOR_END: long\n",
        "x\n".repeat(MAX_FRAGMENT + 1)
    );
    std::fs::write(tmp.join("long.rs"), long).unwrap();
    let p = listing_problem(&tmp, "long.rs:long").unwrap();
    assert!(p.contains("41 lines"), "{p}");
}

/// Every chapter has its page, listed in SUMMARY.md, with a listing of its code, a numbered
/// figure, a drawing where its idea is geometry, *Try it* (a command that runs its own binary)
/// and *Where it fails*; every page SUMMARY.md lists exists, and every relative link or
/// picture a page names is there.
#[test]
fn every_chapter_page_is_a_lesson_and_every_link_resolves() {
    let summary = std::fs::read_to_string(book().join("SUMMARY.md")).unwrap();
    for c in CHAPTERS {
        let page = format!("{}.md", c.name);
        assert!(
            summary.contains(&format!("]({page})")),
            "{page} not in SUMMARY.md"
        );
        let text = std::fs::read_to_string(book().join(&page)).unwrap();
        assert!(
            !directives(&text, "listing").is_empty(),
            "{page} shows none of its code"
        );
        let pictures = directives(&text, "picture");
        assert!(
            !pictures.is_empty() || text.contains("{{flip ") || text.contains("{{slider "),
            "{page}: no numbered figure"
        );
        let drawings: Vec<&String> = pictures.iter().filter(|p| p.contains(".svg")).collect();
        if DRAWN.contains(&c.number) {
            assert!(
                !drawings.is_empty(),
                "{page}: its idea is geometry, and it has no drawing"
            );
        }
        for d in drawings.iter().flat_map(|d| d.split(',')) {
            let svg = std::fs::read_to_string(book().join(d.trim())).unwrap_or_default();
            assert!(
                svg.contains("<svg") && svg.trim_end().ends_with("</svg>") && svg.contains("<text"),
                "{page}: {d} is not a labelled SVG drawing"
            );
        }
        let try_it = text.split("## Try it").nth(1).unwrap_or("");
        assert!(
            try_it.contains(&format!("cargo run --release --bin {} --", c.name)),
            "{page}: no '## Try it' with a command running {}",
            c.name
        );
        assert!(
            text.contains("## Where it fails"),
            "{page}: no '## Where it fails'"
        );
    }
    let mut missing = Vec::new();
    for (page, text) in pages() {
        for target in text.split("](").skip(1).filter_map(|r| r.split_once(')')) {
            let link = target.0.split('#').next().unwrap();
            if link.is_empty() || link.contains("://") {
                continue;
            }
            if !page.parent().unwrap().join(link).exists() {
                missing.push(format!("{}: {link}", page.display()));
            }
        }
    }
    assert!(missing.is_empty(), "\n{}", missing.join("\n"));
}

/// The lesson pages pass the book's own check: no measured number typed by hand, every
/// "chapter N" a link, each glossary term linked where a page first uses it, no date.
#[test]
fn the_lesson_pages_pass_the_books_check() {
    let problems = lint_book(&book()).unwrap();
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

/// The glossary defines at least the words the book uses as jargon.
#[test]
fn the_glossary_defines_the_books_jargon() {
    let glossary = std::fs::read_to_string(book().join("glossary.md")).unwrap();
    let terms: Vec<String> = glossary_terms(&glossary)
        .iter()
        .map(|t| t.to_lowercase())
        .collect();
    for word in [
        "golden",
        "ssim",
        "rms",
        "flip",
        "p95",
        "ulp",
        "γ(n)",
        "bvh",
        "sah",
        "packet",
        "simd lane",
        "watertight",
        "leak",
        "acne",
        "oracle",
        "terminator",
        "phong tessellation",
        "pn triangle",
        "silhouette ‰",
        "fold",
        "rate class",
        "budget",
    ] {
        assert!(
            terms.iter().any(|t| t == word),
            "the glossary has no '{word}': {terms:?}"
        );
    }
}

/// The check has teeth: a typed measurement, an unlinked chapter, an unlinked first use and
/// a date are each caught; the same words written as directives and links pass.
#[test]
fn the_books_check_catches_what_a_learner_cannot_trust() {
    let terms = vec!["SSIM".to_owned(), "γ(n)".to_owned()];
    let bad = "The error is 9.64° at n = 8, 46661 px (2.5× slower), as chapter 5 showed.\n\
               SSIM is high; γ(n) bounds it. Measured 2026-12-18.\n";
    let problems = lint_page(bad, Some(6), &terms);
    for needle in [
        "'9.64°'",
        "'2.5×'",
        "'chapter 5'",
        "first 'SSIM'",
        "first 'γ(n)'",
        "2026-12-18",
    ] {
        assert!(
            problems.iter().any(|p| p.contains(needle)),
            "{needle} not caught: {problems:?}"
        );
    }
    let good = "The error is {{fig ch05.smooth_p95_deg}} at n = 8, a right angle is {{const 90°}},\n\
                as [chapter 5](ch05_smooth_shading.md) showed; chapter 6 is this page.\n\
                [SSIM](glossary.md#ssim) is high, [γ(n)](glossary.md#gamma-n) bounds it; SSIM again.\n\
                `let x = 1.5;` and {{picture a.png | Figure 6.1 reads left to right}}\n";
    assert_eq!(lint_page(good, Some(6), &terms), Vec::<String>::new());
}

/// This run's numbers are found by key and written with their unit; a key that names
/// nothing, or a selector that matches several rows, is an error naming the key.
#[test]
fn figures_are_looked_up_by_key_and_written_with_their_unit() {
    use smoothray::tools::book::{format_figure, Figures};
    let json = serde_json::json!({
        "smooth_p95_deg": 2.8812, "width": 640, "ratio_to_mesh_n8": 7.87,
        "acne": [
            {"offset": "naive", "translation": 0.0, "acne_pixels": 0},
            {"offset": "naive", "translation": 100000.0, "acne_pixels": 21535},
            {"offset": "robust", "translation": 100000.0, "acne_pixels": 0}
        ]
    });
    let figures = Figures {
        sources: vec![("ch06".into(), json)],
    };
    let show = |key: &str| {
        let (key, digits) = smoothray::tools::book::lookup_key(key);
        let (v, field) = figures.lookup(key)?;
        format_figure(v, &field, digits)
    };
    assert_eq!(show("ch06.smooth_p95_deg").unwrap(), "2.88°");
    assert_eq!(show("ch06.smooth_p95_deg:1").unwrap(), "2.9°");
    assert_eq!(show("ch06.width").unwrap(), "640");
    assert_eq!(show("ch06.ratio_to_mesh_n8").unwrap(), "7.87×");
    assert_eq!(
        show("ch06.acne[offset=naive,translation=1e5].acne_pixels").unwrap(),
        "21535"
    );
    let several = show("ch06.acne[offset=naive].acne_pixels")
        .unwrap_err()
        .to_string();
    assert!(several.contains("matches 2 rows"), "{several}");
    let gone = show("ch06.no_such_deg").unwrap_err().to_string();
    assert!(gone.contains("no field 'no_such_deg'"), "{gone}");
    let chapter = show("ch05.smooth_p95_deg").unwrap_err().to_string();
    assert!(chapter.contains("no figures named 'ch05'"), "{chapter}");
    assert_eq!(figures.rows("ch06.acne[translation=1e5]").unwrap().len(), 2);
}

/// The README's chapter table carries no measured number a run could contradict: the pages
/// quote the run.
#[test]
fn the_readme_quotes_no_measured_number() {
    let readme =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let table = readme
        .split("## The chapters")
        .nth(1)
        .and_then(|t| t.split("\n## ").next())
        .expect("README has a chapter table");
    let typed: Vec<String> = lint_page(table, None, &[])
        .into_iter()
        .filter(|p| p.contains("typed by hand"))
        .collect();
    assert!(typed.is_empty(), "{typed:?}");
}
