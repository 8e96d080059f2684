//! The chapter tour: every chapter in order, each image and its figures under `out/`
//! (`out/<chapter>.png`, `out/<chapter>.json`), then a summary table, `out/report.html` and the
//! book with this run's figures, `out/book/index.html`. `--out DIR/tour.png` puts all of it in DIR.
//!
//! Run: `cargo run --release --bin tour`

use clap::Parser;
use smoothray::chapters::CHAPTERS;
use smoothray::io::cli::{self, CommonArgs};
use smoothray::io::files::write_atomic;
use smoothray::progress::Progress;
use smoothray::tools::book::{book_dir, write_book};
use smoothray::tools::report::write_report;
use std::time::Instant;

/// Runs every chapter in order with the same flags and prints a summary.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        // Each chapter writes its own files: `--out` names the tour's folder, not one image.
        let dir = match &args.common.out {
            Some(out) if out.extension().is_some() => out.parent().map(|d| d.to_path_buf()),
            Some(out) => Some(out.clone()),
            None => None,
        }
        .unwrap_or_else(|| std::path::PathBuf::from("out"));
        let progress = Progress::new(CHAPTERS.len() as u64, "chapters");
        let mut rows = Vec::new();
        for chapter in CHAPTERS {
            let start = Instant::now();
            let mut a = args.common.clone();
            a.out = Some(dir.join(format!("{}.png", chapter.name)));
            let figures = (chapter.run)(&a)?;
            let seconds = start.elapsed().as_secs_f64();
            let json = serde_json::to_string_pretty(&figures.to_json()).unwrap_or_default();
            let json_path = a.out_path(chapter.name).with_extension("json");
            write_atomic(&json_path, json.as_bytes())?;
            let key = figures.get(chapter.key_figure).cloned().unwrap_or_default();
            let image = figures
                .get("image")
                .and_then(|v| v.as_str())
                .unwrap_or("")
                .to_string();
            rows.push((chapter.name, image, chapter.key_figure, key, seconds));
            progress.inc();
        }
        progress.finish();
        // The report gathers every chapter's golden, current render and figures in one page.
        let report = write_report(&dir)?;
        // The book's pages, with this run's figures: out/book/index.html.
        let book = write_book(&book_dir(), &dir)?;
        let book_page = book
            .first()
            .map(|p| p.display().to_string())
            .unwrap_or_default();
        if args.common.json {
            let summary: Vec<_> = rows
                .iter()
                .map(|(name, image, key, value, s)| {
                    serde_json::json!({ "chapter": name, "image": image, "key_figure": key, "value": value, "seconds": s })
                })
                .collect();
            println!(
                "{}",
                serde_json::to_string_pretty(&serde_json::json!({
                    "chapters": summary,
                    "report": report.page,
                    "book": book_page,
                    "book_pages": book.len(),
                }))
                .unwrap_or_default()
            );
        } else {
            println!(
                "{:<22} {:<30} {:>28} {:>8}",
                "chapter", "image", "key figure", "time"
            );
            for (name, image, key, value, s) in rows {
                let value = match (value.as_f64(), value.as_str()) {
                    (Some(x), _) => format!("{x:.3}"),
                    (_, Some(s)) => s.to_string(),
                    _ => value.to_string(),
                };
                println!(
                    "{name:<22} {image:<30} {:>28} {s:>7.2}s",
                    format!("{key} {value}")
                );
            }
            println!(
                "report: {} ({} images; open it in a browser)",
                report.page, report.images
            );
            println!("book: {book_page} ({} pages)", book.len());
        }
        Ok(())
    });
}
