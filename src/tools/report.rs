//! The report: one static HTML page (`out/report.html`, images beside it in `out/report/`)
//! with every chapter: its idea, its golden image, the current render, their difference and
//! FLIP map, the metrics, the chapter's figures and pictures from the tour, and its charts.

use crate::chapters::goldens::Golden;
use crate::chapters::CHAPTERS;
use crate::error::Result;
use crate::io::files::{read_png, write_atomic, write_image};
use crate::io::picture::{difference_heatmap, flip_image};
use crate::measure::image_diff::{compare, Metrics};
use crate::tools::golden::golden_path;
use rayon::prelude::*;
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// One golden as the report shows it.
#[derive(Debug, Clone, serde::Serialize)]
pub struct GoldenRow {
    /// The golden's name.
    pub name: String,
    /// The current render against the golden (`None` when the golden is missing).
    pub metrics: Option<Metrics>,
    /// Whether the current render passes the golden's tolerance.
    pub passes: bool,
}

/// What `write_report` wrote.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Report {
    /// The page.
    pub page: String,
    /// Images the page shows.
    pub images: usize,
    /// Every golden's comparison.
    pub goldens: Vec<GoldenRow>,
}

/// Escapes text for HTML.
fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `path` as the page in `dir` should link it: relative when inside `dir`.
fn link(dir: &Path, path: &Path) -> String {
    let rel = path
        .strip_prefix(dir)
        .map(Path::to_path_buf)
        .unwrap_or_else(|_| std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf()));
    escape(&rel.to_string_lossy())
}

/// Every `.png` path among a chapter's figures (images, strips, charts), in order.
pub fn pictures(figures: &Value) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut visit = |v: &Value| {
        if let Some(s) = v.as_str().filter(|s| s.ends_with(".png")) {
            out.push(PathBuf::from(s));
        }
    };
    if let Value::Object(map) = figures {
        for v in map.values() {
            match v {
                Value::Array(items) => items.iter().for_each(&mut visit),
                other => visit(other),
            }
        }
    }
    out
}

/// A figure for the page: numbers rounded, strings as they are.
fn shown(v: &Value) -> String {
    match v {
        Value::Number(n) if n.is_f64() => format!("{:.4}", n.as_f64().unwrap_or(f64::NAN)),
        Value::String(s) => s.clone(),
        Value::Null => "—".into(),
        other => other.to_string(),
    }
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1400px;margin:auto;padding:1em;color:#222}\
h2{border-top:1px solid #ccc;padding-top:.6em}figure{display:inline-block;margin:.3em;vertical-align:top}\
figcaption{font-size:.8em;color:#555}img{max-width:100%;border:1px solid #ddd}img.chart{max-width:680px}\
table{border-collapse:collapse;font-size:.9em}td,th{border:1px solid #ccc;padding:.2em .5em;text-align:right}\
.fail{color:#b00;font-weight:bold}.pass{color:#070}.broken{outline:4px solid red}pre{font-size:.75em;max-height:20em;overflow:auto;background:#f6f6f6}";

/// A script that records, once the page has loaded, how many of its images loaded: the
/// headless-browser check reads `data-images-broken` from the DOM.
const CHECK_SCRIPT: &str = "window.addEventListener('load',()=>{const all=[...document.images];\
const broken=all.filter(i=>!(i.complete&&i.naturalWidth>0));broken.forEach(i=>i.classList.add('broken'));\
document.body.dataset.images=all.length;document.body.dataset.imagesBroken=broken.length;\
document.getElementById('status').textContent=(all.length-broken.length)+' of '+all.length+' images loaded';});";

/// Writes `dir/report.html` and its images in `dir/report/`: every golden re-rendered and
/// compared, and the figures and pictures the tour left in `dir` (`<chapter>.json`).
pub fn write_report(dir: &Path) -> Result<Report> {
    let assets = dir.join("report");
    let mut html = String::new();
    let mut images = 0usize;
    let mut rows = Vec::new();
    let mut img = |html: &mut String, src: String, caption: &str, class: &str| {
        images += 1;
        let _ = write!(
            html,
            "<figure><img class=\"{class}\" src=\"{src}\" alt=\"{c}\"><figcaption>{c}</figcaption></figure>",
            c = escape(caption)
        );
    };
    let _ = write!(
        html,
        "<!doctype html><html lang=\"en\"><head><meta charset=\"utf-8\"><title>smoothray report</title>\
         <style>{STYLE}</style></head><body><h1>smoothray: the chapters, their goldens and figures</h1>\
         <p id=\"status\">loading images…</p>"
    );
    // Every golden rendered and compared first, side by side (each render is deterministic,
    // and the serial parts of one, planning and building, leave a core to another).
    let goldens: Vec<&Golden> = CHAPTERS
        .iter()
        .flat_map(|c| c.goldens.iter().copied())
        .collect();
    let checked: Vec<Result<Option<Metrics>>> = goldens
        .par_iter()
        .map(|golden| check_golden(golden, &assets))
        .collect();
    let mut checked = checked.into_iter();
    for chapter in CHAPTERS {
        let _ = write!(
            html,
            "<h2 id=\"{n}\">{n}</h2><p>{}</p>",
            escape(chapter.idea),
            n = chapter.name
        );
        for golden in chapter.goldens {
            let name = golden.name;
            let metrics = checked.next().transpose()?.flatten();
            let [golden_copy, current_path, diff, flip] = golden_files(&assets, name);
            let _ = write!(html, "<h3>{name}</h3>");
            let metrics = match metrics {
                Some(m) => {
                    img(&mut html, link(dir, &golden_copy), "golden", "");
                    img(&mut html, link(dir, &current_path), "current render", "");
                    img(&mut html, link(dir, &diff), "difference (8-bit levels)", "");
                    img(&mut html, link(dir, &flip), "FLIP error map", "");
                    Some(m)
                }
                None => {
                    img(
                        &mut html,
                        link(dir, &current_path),
                        "current render (no golden yet)",
                        "",
                    );
                    None
                }
            };
            let passes = metrics.is_some_and(|m| m.within(&golden.tolerance));
            match &metrics {
                Some(m) => {
                    let _ = write!(
                        html,
                        "<table><tr><th>SSIM</th><th>RMS</th><th>changed %</th><th>FLIP</th><th>max diff</th><th>verdict</th></tr>\
                         <tr><td>{:.5}</td><td>{:.5}</td><td>{:.3}</td><td>{:.5}</td><td>{}</td><td class=\"{v}\">{v}</td></tr></table>",
                        m.ssim,
                        m.rms,
                        m.changed_fraction * 100.0,
                        m.flip_mean,
                        m.max_channel_diff,
                        v = if passes { "pass" } else { "fail" }
                    );
                }
                None => html.push_str("<p class=\"fail\">no golden image</p>"),
            }
            rows.push(GoldenRow {
                name: name.to_string(),
                metrics,
                passes,
            });
        }
        // The tour's figures and pictures for this chapter, when the tour has run.
        let json_path = dir.join(format!("{}.json", chapter.name));
        let figures: Option<Value> = std::fs::read(&json_path)
            .ok()
            .and_then(|b| serde_json::from_slice(&b).ok());
        match figures {
            Some(f) => {
                let _ = write!(
                    html,
                    "<p>Key figure <b>{}</b>: {}</p>",
                    chapter.key_figure,
                    escape(&shown(&f[chapter.key_figure]))
                );
                for picture in pictures(&f).iter().filter(|p| p.exists()) {
                    let stem = picture
                        .file_stem()
                        .map(|s| s.to_string_lossy().into_owned())
                        .unwrap_or_default();
                    let chart = stem.contains("chart")
                        || stem.contains("throughput")
                        || stem.contains("_build")
                        || stem.ends_with("_angle")
                        || stem.ends_with("_image");
                    let class = if chart { "chart" } else { "" };
                    img(&mut html, link(dir, picture), &stem, class);
                }
                let _ = write!(
                    html,
                    "<details><summary>all figures ({})</summary><pre>{}</pre></details>",
                    json_path.display(),
                    escape(&serde_json::to_string_pretty(&f).unwrap_or_default())
                );
            }
            None => {
                let _ = write!(
                    html,
                    "<p>No figures yet: run the tour (<code>cargo run --release --bin tour</code>) to add them.</p>"
                );
            }
        }
    }
    let _ = write!(html, "<script>{CHECK_SCRIPT}</script></body></html>");
    let page = dir.join("report.html");
    write_atomic(&page, html.as_bytes())?;
    Ok(Report {
        page: page.display().to_string(),
        images,
        goldens: rows,
    })
}

/// Where the report keeps golden `name`'s copy, its current render, their difference and FLIP
/// maps.
fn golden_files(assets: &Path, name: &str) -> [PathBuf; 4] {
    ["golden", "current", "diff", "flip"].map(|kind| assets.join(format!("{name}_{kind}.png")))
}

/// Renders `golden` and writes its files (`golden_files`); its metrics against the stored
/// golden, `None` when there is none yet.
fn check_golden(golden: &Golden, assets: &Path) -> Result<Option<Metrics>> {
    let [golden_copy, current_path, diff, flip] = golden_files(assets, golden.name);
    let current = golden.render()?;
    write_image(&current_path, &current)?;
    let golden_file = golden_path(golden.name);
    if !golden_file.exists() {
        return Ok(None);
    }
    let old = read_png(&golden_file)?;
    write_image(&golden_copy, &old)?;
    write_image(&diff, &difference_heatmap(&old, &current))?;
    write_image(&flip, &flip_image(&old, &current))?;
    compare(&old, &current).map(Some)
}

/// Whether a screenshot shows something: how many distinct colours it has (a blank page
/// has one or two).
pub fn distinct_colors(image: &image::RgbImage) -> usize {
    let mut seen = std::collections::HashSet::new();
    for p in image.pixels() {
        seen.insert(p.0);
        if seen.len() > 4096 {
            break;
        }
    }
    seen.len()
}
