//! The report: `out/report.html`, a static page with every chapter's golden, current render,
//! difference and FLIP map, metrics, and the figures, pictures and charts the tour left in
//! `out/` (run the tour first for those); and the book in `out/book/`, each chapter's page with
//! its comparisons and this run's figures. Open either in any browser; no server needed.
//!
//! Run: `cargo run --release --bin report`
//! `--check-screenshot PNG` instead checks that a browser's screenshot of the page is not
//! blank (used by `.ci/check_report`).

use clap::Parser;
use smoothray::error::Error;
use smoothray::io::cli;
use smoothray::io::files::read_png;
use smoothray::tools::book::lint::lint_book;
use smoothray::tools::book::{book_dir, write_book};
use smoothray::tools::report::{distinct_colors, write_report};
use std::path::PathBuf;

/// Write the HTML report of every chapter, or check a screenshot of it.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    /// The folder the tour wrote into, and where report.html goes.
    #[arg(long, default_value = "out")]
    out: PathBuf,
    /// Print exactly one JSON object on stdout instead of a summary.
    #[arg(long)]
    json: bool,
    /// Rewrite only the book (`out/book/`) from the tour's figures, not the report.
    #[arg(long)]
    book_only: bool,
    /// Check that this screenshot of the page shows something (more than 16 colours).
    #[arg(long, value_name = "PNG")]
    check_screenshot: Option<PathBuf>,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        if let Some(shot) = &args.check_screenshot {
            let colors = distinct_colors(&read_png(shot)?);
            if colors <= 16 {
                return Err(Error::new(format!(
                    "{}: the screenshot is blank ({colors} colours)",
                    shot.display()
                )));
            }
            println!("{}: {colors} colours, not blank", shot.display());
            return Ok(());
        }
        if args.book_only {
            let book = write_book(&book_dir(), &args.out)?;
            println!(
                "book: {} pages in {}",
                book.len(),
                args.out.join("book").display()
            );
            let problems = lint_book(&book_dir())?;
            if problems.is_empty() {
                return Ok(());
            }
            println!("problems:");
            for p in &problems {
                println!("  {p}");
            }
            return Err(Error::new(format!(
                "{} problems on the lesson pages",
                problems.len()
            )));
        }
        let report = write_report(&args.out)?;
        let book = write_book(&book_dir(), &args.out)?;
        if args.json {
            let mut v = serde_json::to_value(&report).unwrap_or_default();
            v["book_pages"] = book.iter().map(|p| p.display().to_string()).collect();
            println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        } else {
            let failing: Vec<_> = report.goldens.iter().filter(|g| !g.passes).collect();
            println!(
                "{}: {} images, {} goldens ({} failing)",
                report.page,
                report.images,
                report.goldens.len(),
                failing.len()
            );
            for g in failing {
                println!("  failing: {}", g.name);
            }
            println!(
                "book: {} pages, {}",
                book.len(),
                book.first()
                    .map(|p| p.display().to_string())
                    .unwrap_or_default()
            );
        }
        Ok(())
    });
}
