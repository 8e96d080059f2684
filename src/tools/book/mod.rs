//! The book as HTML: `book/src/*.md` (mdBook's layout) rendered into `out/book/`, in
//! `SUMMARY.md`'s order, with each `{{#include path:anchor}}` replaced by the source lines
//! between `// ANCHOR: anchor` and `// ANCHOR_END: anchor`, and each chapter page followed by
//! this run's figures from `out/<chapter>.json`. A missing anchor is an error, not a gap.

mod widgets;

use crate::error::{Error, Result};
use crate::io::files::write_atomic;
use crate::tools::report::GoldenRow;
use pulldown_cmark::{html, Options, Parser};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The book's source folder in the crate.
pub fn book_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("book")
        .join("src")
}

/// The pages `SUMMARY.md` lists, in order, as (title, file name).
pub fn summary(book: &Path) -> Result<Vec<(String, String)>> {
    let path = book.join("SUMMARY.md");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| Error::new(format!("{}: cannot read: {e}", path.display())))?;
    Ok(text
        .lines()
        .filter_map(|l| l.split_once("]("))
        .filter_map(|(title, rest)| {
            let title = title.trim_start_matches(['-', ' ', '[']);
            let file = rest.split_once(')')?.0;
            Some((title.to_owned(), file.to_owned()))
        })
        .collect())
}

/// `text` (the page at `page`) with every `{{#include path:anchor}}` replaced by the anchored
/// lines of `path`, relative to the page; the anchor comments themselves are left out.
pub fn expand_includes(text: &str, page: &Path) -> Result<String> {
    let mut out = String::new();
    let mut rest = text;
    while let Some(start) = rest.find("{{#include ") {
        out.push_str(&rest[..start]);
        let after = &rest[start + "{{#include ".len()..];
        let end = after
            .find("}}")
            .ok_or_else(|| Error::new(format!("{}: an unclosed {{{{#include", page.display())))?;
        let (path, anchor) = after[..end].trim().rsplit_once(':').ok_or_else(|| {
            Error::new(format!("{}: an include without an anchor", page.display()))
        })?;
        out.push_str(&fragment(
            &page.parent().unwrap_or(page).join(path),
            anchor,
        )?);
        rest = &after[end + 2..];
    }
    out.push_str(rest);
    Ok(out)
}

/// The lines of `source` between its `ANCHOR` and `ANCHOR_END` comments for `anchor`, with
/// their common indentation removed, and without the ray-path recorder's marks (instrumentation
/// for the suite, not part of the idea the page shows).
pub fn fragment(source: &Path, anchor: &str) -> Result<String> {
    let text = std::fs::read_to_string(source)
        .map_err(|e| Error::new(format!("{}: cannot read: {e}", source.display())))?;
    let lines: Vec<&str> = text.lines().collect();
    let at = |marker: &str| {
        let wanted = format!("// {marker}: {anchor}");
        lines.iter().position(|l| l.trim() == wanted)
    };
    let (Some(start), Some(end)) = (at("ANCHOR"), at("ANCHOR_END")) else {
        return Err(Error::new(format!(
            "{}: no anchor '{anchor}' (// ANCHOR: and // ANCHOR_END:)",
            source.display()
        )));
    };
    let body: Vec<&str> = lines[start + 1..end.max(start + 1)]
        .iter()
        .copied()
        .filter(|l| l.trim() != RAY_PATH_MARK)
        .collect();
    let indent = body
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.len() - l.trim_start().len())
        .min()
        .unwrap_or(0);
    Ok(body
        .iter()
        .map(|l| l.get(indent..).unwrap_or("").to_owned() + "\n")
        .collect())
}

/// The line that opens every function the ray-path recorder sees (`crate::ray_path`).
const RAY_PATH_MARK: &str = "crate::ray_path!();";

/// This run's figures of a chapter, as an HTML table: every number, flag and short text at
/// the top of `out/<chapter>.json` (lists and tables are in the JSON itself).
fn figures_table(json: &Value) -> String {
    let Some(map) = json.as_object() else {
        return String::new();
    };
    let mut rows = String::new();
    for (key, value) in map {
        let shown = match value {
            Value::Number(n) => match n.as_f64() {
                Some(x) if x.fract() != 0.0 => format!("{x:.4}"),
                _ => n.to_string(),
            },
            Value::Bool(b) => b.to_string(),
            Value::String(s) if s.len() <= 80 => s.clone(),
            _ => continue,
        };
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td><code>{key}</code></td></tr>\n",
            escape(&person_name(key)),
            escape(&shown)
        ));
    }
    if rows.is_empty() {
        return String::new();
    }
    format!(
        "<h2>This run's figures</h2>\n<p>From <code>out/{}.json</code>, written by this tour.</p>\n\
         <table class=\"figures\">\n<tr><th>figure</th><th>value</th><th>JSON key</th></tr>\n\
         {rows}</table>\n",
        json["chapter"].as_str().unwrap_or("chapter")
    )
}

/// A figure's key as a person would say it, its unit after a comma: `smooth_p95_deg` is
/// "smooth 95th percentile, degrees", `render_ms` "render, ms".
pub fn person_name(key: &str) -> String {
    const UNITS: [(&str, &str); 9] = [
        ("_deg", "degrees"),
        ("_ms", "ms"),
        ("_percent", "%"),
        ("_per_mille", "‰"),
        ("_mrays_per_s", "Mrays/s"),
        ("_ns", "ns"),
        ("_bytes", "bytes"),
        ("_px", "pixels"),
        ("_s", "s"),
    ];
    let (stem, unit) = UNITS
        .iter()
        .find_map(|(suffix, unit)| key.strip_suffix(suffix).map(|stem| (stem, Some(*unit))))
        .unwrap_or((key, None));
    let words: Vec<&str> = stem
        .split('_')
        .map(|w| match w {
            "p95" => "95th percentile",
            "mt" => "Möller–Trumbore",
            "bvh" => "BVH",
            "n8" => "n = 8",
            w => w,
        })
        .collect();
    let name = words
        .join(" ")
        .replace("moller trumbore", "Möller–Trumbore");
    match unit {
        Some(u) => format!("{name}, {u}"),
        None => name,
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Writes the book's pages as HTML into `out/book/` (`out` being the tour's folder, where each
/// chapter's `<name>.json` is read from), `index.html` first; returns the pages written. Each
/// chapter page gains its comparisons and, from the report's `goldens`, its golden checks.
pub fn write_book(book: &Path, out: &Path, goldens: &[GoldenRow]) -> Result<Vec<PathBuf>> {
    let pages = summary(book)?;
    let dir = out.join("book");
    let nav: String = pages
        .iter()
        .map(|(title, file)| {
            let href = file
                .replace(".md", ".html")
                .replace("introduction.html", "index.html");
            format!("<li><a href=\"{href}\">{}</a></li>\n", escape(title))
        })
        .collect();
    let mut written = Vec::new();
    for (title, file) in &pages {
        let page = book.join(file);
        let text = std::fs::read_to_string(&page)
            .map_err(|e| Error::new(format!("{}: cannot read: {e}", page.display())))?;
        let markdown = expand_includes(&text, &page)?;
        let mut body = String::new();
        html::push_html(
            &mut body,
            Parser::new_ext(&markdown, Options::ENABLE_TABLES),
        );
        // Pages sit in out/book/: the markdown's ../../ links reach the crate's root there too.
        let stem = file.trim_end_matches(".md");
        if let Ok(json) = std::fs::read_to_string(out.join(format!("{stem}.json"))) {
            if let Ok(v) = serde_json::from_str::<Value>(&json) {
                body.push_str(&figures_table(&v));
                body.push_str(&widgets::pictures_html(&v, stem, out));
            }
        }
        let compared: String = widgets::pairs(stem)
            .iter()
            .map(|p| widgets::pair_html(p, out))
            .collect();
        if !compared.is_empty() {
            body.push_str(&format!("<h2>Compare</h2>\n{compared}"));
        }
        body.push_str(&widgets::golden_checks(stem, goldens, out));
        let name = if stem == "introduction" {
            "index"
        } else {
            stem
        };
        let path = dir.join(format!("{name}.html"));
        let html = format!(
            "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
             <title>{} — smoothray</title><style>{STYLE}{}</style></head>\n<body>\
             <nav><ol>\n{nav}</ol></nav>\n<main>\n{body}</main><script>{}</script></body></html>\n",
            escape(title),
            widgets::STYLE,
            widgets::SCRIPT
        );
        write_atomic(&path, html.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}

/// The pages' style: a narrow column to read, code and tables that scroll, pixels as pixels.
const STYLE: &str = "body{margin:0;display:flex;font:16px/1.5 sans-serif;color:#222}\
nav{width:16em;padding:1em;background:#f4f4f4;min-height:100vh}nav ol{padding-left:1.2em}\
main{max-width:52em;padding:1em 2em}pre{background:#f6f6f6;padding:.6em;overflow-x:auto}\
img{max-width:100%;image-rendering:pixelated}table{border-collapse:collapse;display:block;\
overflow-x:auto}td,th{border:1px solid #ddd;padding:.2em .5em;text-align:left}";
