//! The book (`book/src/`) cannot drift from the code: every `{{#include path:anchor}}` names a
//! file and an anchor that exist (the fragment at most 40 lines: the idea, not the file), every
//! chapter has a page in `SUMMARY.md` that shows some of its code, and every link and picture a
//! page names is there.

use smoothray::chapters::CHAPTERS;
use std::path::{Path, PathBuf};

/// The most lines an included fragment may have.
const MAX_FRAGMENT: usize = 40;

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

/// The `{{#include path:anchor}}` directives of `text`, as (path, anchor).
fn includes(text: &str) -> Vec<(String, String)> {
    text.split("{{#include ")
        .skip(1)
        .filter_map(|rest| rest.split_once("}}"))
        .map(|(inner, _)| match inner.trim().rsplit_once(':') {
            Some((path, anchor)) => (path.to_owned(), anchor.to_owned()),
            None => (inner.trim().to_owned(), String::new()),
        })
        .collect()
}

/// What is wrong with one include, relative to the page in `dir`: None when it resolves.
fn include_problem(dir: &Path, path: &str, anchor: &str) -> Option<String> {
    if anchor.is_empty() {
        return Some(format!("{path}: a whole file, not an anchored fragment"));
    }
    // The book's own reader of anchors, as the tour's HTML build uses it.
    match smoothray::tools::book::fragment(&dir.join(path), anchor) {
        Err(e) => Some(e.to_string()),
        Ok(text) if text.trim().is_empty() => Some(format!("{path}:{anchor}: empty")),
        // The recorder's marks are the suite's instrumentation, not the page's idea.
        Ok(text) if text.contains("ray_path!") => {
            Some(format!("{path}:{anchor}: shows the ray-path mark"))
        }
        Ok(text) => {
            let n = text.lines().count();
            (n > MAX_FRAGMENT)
                .then(|| format!("{path}:{anchor}: {n} lines (at most {MAX_FRAGMENT})"))
        }
    }
}

#[test]
fn every_include_names_an_anchor_that_exists() {
    let mut problems = Vec::new();
    let mut count = 0;
    for (page, text) in pages() {
        for (path, anchor) in includes(&text) {
            count += 1;
            if let Some(p) = include_problem(page.parent().unwrap(), &path, &anchor) {
                problems.push(format!("{}: {p}", page.display()));
            }
        }
    }
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
    assert!(count >= CHAPTERS.len(), "{count} includes");
}

/// The check can fail: a missing anchor, a missing file and an overlong fragment are caught.
#[test]
fn a_missing_anchor_is_caught() {
    let dir = book();
    let src = "../../src/geometry/normals.rs";
    assert_eq!(include_problem(&dir, src, "face_normal"), None);
    let missing = include_problem(&dir, src, "no_such_anchor").unwrap();
    assert!(missing.contains("no anchor 'no_such_anchor'"), "{missing}");
    let file = include_problem(&dir, "../../src/no_such.rs", "x").unwrap();
    assert!(file.contains("cannot read"), "{file}");
    let tmp = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("book");
    std::fs::create_dir_all(&tmp).unwrap();
    let long = format!(
        "// ANCHOR: long\n{}// ANCHOR_END: long\n",
        "x\n".repeat(MAX_FRAGMENT + 1)
    );
    std::fs::write(tmp.join("long.rs"), long).unwrap();
    let p = include_problem(&tmp, "long.rs", "long").unwrap();
    assert!(p.contains("41 lines"), "{p}");
}

/// Every chapter has its page, listed in SUMMARY.md, and the page includes code, says how to
/// try it (a command that runs its own binary) and where it fails; every page SUMMARY.md lists
/// exists, and every relative link or picture a page names is there.
#[test]
fn every_chapter_has_a_page_and_every_link_resolves() {
    let summary = std::fs::read_to_string(book().join("SUMMARY.md")).unwrap();
    for c in CHAPTERS {
        let page = format!("{}.md", c.name);
        assert!(
            summary.contains(&format!("]({page})")),
            "{page} not in SUMMARY.md"
        );
        let text = std::fs::read_to_string(book().join(&page)).unwrap();
        assert!(!includes(&text).is_empty(), "{page} shows none of its code");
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
            // Links into out/ are the tour's own output, there after a run.
            if link.is_empty() || link.contains("://") || link.contains("/out/") {
                continue;
            }
            if !page.parent().unwrap().join(link).exists() {
                missing.push(format!("{}: {link}", page.display()));
            }
        }
    }
    assert!(missing.is_empty(), "\n{}", missing.join("\n"));
}

/// The book builds as HTML with nothing but the crate: every page SUMMARY.md lists, its code
/// included from the source (the text of the anchored function is in the page, the include
/// directive is not), a chapter's figures from its JSON (every row's value is the JSON's),
/// this run's images compared and its goldens' checks; and a missing anchor stops the build
/// with an error that names it.
#[test]
fn the_book_builds_as_html_with_its_code_and_figures() {
    use smoothray::tools::book::{book_dir, expand_includes, summary, write_book};
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("book_out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(
        out.join("ch09_stability.json"),
        r#"{"chapter": "ch09_stability", "watertight_leaks": 0, "moller_trumbore_near_leaks": 10837,
            "near_outside_percent": 4.8165, "watertight": true}"#,
    )
    .unwrap();
    // Two of this run's images and one golden's pair: chapter 5's page compares them.
    let tiny = image::RgbImage::from_pixel(4, 3, image::Rgb([200, 60, 40]));
    std::fs::create_dir_all(out.join("report")).unwrap();
    for file in [
        "ch02_flat_shading.png",
        "ch05_smooth_shading.png",
        "report/ch05_smooth_shading_golden.png",
        "report/ch05_smooth_shading_current.png",
    ] {
        tiny.save(out.join(file)).unwrap();
    }
    let checked = smoothray::tools::report::GoldenRow {
        name: "ch05_smooth_shading".into(),
        metrics: Some(smoothray::measure::image_diff::Metrics {
            ssim: 0.98765,
            rms: 0.0,
            max_channel_diff: 0,
            changed_fraction: 0.0,
            flip_mean: 0.0,
        }),
        passes: true,
    };
    let pages = write_book(&book_dir(), &out, &[checked]).unwrap();
    assert_eq!(pages.len(), summary(&book_dir()).unwrap().len());
    let read = |name: &str| std::fs::read_to_string(out.join("book").join(name)).unwrap();
    let ch01 = read("ch01_cross_product.html");
    assert!(
        ch01.contains("pub fn face_normal"),
        "the included code is in the page"
    );
    assert!(
        !ch01.contains("{{#include") && !ch01.contains("ANCHOR"),
        "{ch01}"
    );
    let ch09 = read("ch09_stability.html");
    assert!(ch09.contains("This run's figures"), "{ch09}");
    let shown = figure_rows(&ch09);
    assert_eq!(
        shown,
        [
            ("chapter", "ch09_stability"),
            ("watertight_leaks", "0"),
            ("moller_trumbore_near_leaks", "10837"),
            ("near_outside_percent", "4.8165"),
            ("watertight", "true"),
        ]
        .map(|(k, v)| (k.to_owned(), v.to_owned())),
        "every figure of the JSON, in its order, with its value"
    );
    let ch05 = read("ch05_smooth_shading.html");
    assert!(
        ch05.contains("class=\"slider\"") && ch05.contains("flat (chapter 2)"),
        "flat against smooth, labelled: {ch05}"
    );
    assert!(
        ch05.contains("Checked against its goldens")
            && ch05.contains("0.98765")
            && ch05.contains("data-labels=\"golden|this run\""),
        "the golden's check, with its metrics: {ch05}"
    );
    assert!(
        !read("ch04_uv_vs_barycentric.html").contains("class=\"flip\""),
        "no flip where this run wrote no images"
    );
    assert!(read("index.html").contains("<nav>"));
    let page = book_dir().join("ch01_cross_product.md");
    let err = expand_includes("{{#include ../../src/geometry/normals.rs:gone}}", &page)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("no anchor 'gone'") && err.contains("normals.rs"),
        "{err}"
    );
}

/// The (JSON key, value) of each row of a page's figures table.
fn figure_rows(page: &str) -> Vec<(String, String)> {
    let table = page
        .split("<table class=\"figures\">")
        .nth(1)
        .and_then(|t| t.split("</table>").next())
        .unwrap_or("");
    table
        .split("<tr><td>")
        .skip(1)
        .filter_map(|row| {
            let cells: Vec<&str> = row.split("</td><td>").collect();
            let key = cells
                .get(2)?
                .split("</code>")
                .next()?
                .trim_start_matches("<code>");
            Some((key.to_owned(), cells.get(1)?.to_string()))
        })
        .collect()
}

/// Figures are shown by the names a person would say, with their units.
#[test]
fn figure_keys_become_names_with_units() {
    use smoothray::tools::book::person_name;
    assert_eq!(
        person_name("smooth_p95_deg"),
        "smooth 95th percentile, degrees"
    );
    assert_eq!(person_name("render_ms"), "render, ms");
    assert_eq!(person_name("silhouette_per_mille"), "silhouette, ‰");
    assert_eq!(
        person_name("moller_trumbore_near_leaks"),
        "Möller–Trumbore near leaks"
    );
    assert_eq!(person_name("triangles"), "triangles");
}
