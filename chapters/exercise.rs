//! The exercises: `exercise list` shows each with its chapter and status; `exercise check
//! ex04` grades the learner's `book/exercises/ex04_barycentric.rs` (or `--file PATH`, a
//! student's submission): property checks with hints, then the chapter's picture made with
//! the learner's function against its golden, both images under `out/exercises/`.
//!
//! Run: `cargo run --release --bin exercise -- check ex01`

use clap::{Parser, Subcommand};
use smoothray::error::{Error, Result};
use smoothray::io::cli;
use smoothray::tools::exercise::grader::{check, exercise_file, statuses};
use smoothray::tools::exercise::{find, Report, Status};
use std::path::PathBuf;
use std::time::Duration;

/// Exercises that grade themselves: write a chapter's function, and check it.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(subcommand)]
    command: Verb,
    /// Folder for the pictures and the last results [default: out/exercises].
    #[arg(long, global = true)]
    out: Option<PathBuf>,
    /// Stop a grading that takes longer than this many seconds (a loop that never ends).
    #[arg(long, global = true, default_value_t = 60)]
    time_limit: u64,
    /// Print exactly one JSON object on stdout instead of a table.
    #[arg(long, global = true)]
    json: bool,
}

#[derive(Subcommand)]
enum Verb {
    /// Every exercise, its chapter and its status (a file that still calls todo!() is not
    /// started; a changed file is graded again).
    List,
    /// Grade one exercise: ex01, ex02, ex03, ex04, ex05, ex06, ex08 or ex09.
    Check {
        /// The exercise: ex04 or ex04_barycentric.
        exercise: String,
        /// Grade this file instead of `book/exercises/EXERCISE.rs` (a student's submission).
        #[arg(long)]
        file: Option<PathBuf>,
    },
}

fn status_text(s: Status) -> &'static str {
    match s {
        Status::NotStarted => "not started",
        Status::Passes => "passes",
        Status::Fails => "fails",
        Status::DoesNotCompile => "does not compile",
        Status::TimedOut => "stopped (time limit)",
    }
}

fn print_report(r: &Report) {
    println!(
        "{} (chapter {}): {}",
        r.exercise,
        r.chapter,
        status_text(r.status)
    );
    for c in &r.checks {
        let mark = if c.passed { "pass" } else { "FAIL" };
        println!("  {mark}  {}", c.name);
        if !c.passed {
            println!("        {}", c.hint);
        }
    }
    if let Some(p) = &r.picture {
        let mark = if p.passed { "pass" } else { "FAIL" };
        println!(
            "  {mark}  the picture matches golden {} (ssim {:.4}, min {}; rms {:.4}, max {}; \
             flip {:.4}, max {})",
            p.golden, p.ssim, p.min_ssim, p.rms, p.max_rms, p.flip_mean, p.max_flip_mean
        );
        println!(
            "        yours: {}\n        where it differs from golden/{}.png: {}",
            p.image, p.golden, p.difference
        );
    }
    if let Some(m) = &r.message {
        println!("  {m}");
    }
}

fn main() {
    let args: Args = cli::parse();
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join("exercises"));
    let limit = Duration::from_secs(args.time_limit.max(1));
    let mut passed = true;
    cli::run(|| -> Result<()> {
        match &args.command {
            Verb::List => {
                let rows = statuses(&out, limit)?;
                if args.json {
                    let rows: Vec<_> = rows
                        .iter()
                        .map(|(e, s)| {
                            serde_json::json!({"exercise": e.id, "chapter": e.chapter,
                                "status": s, "file": exercise_file(e).display().to_string()})
                        })
                        .collect();
                    println!("{}", serde_json::json!({ "exercises": rows }));
                } else {
                    println!("{:<22} {:>7}  status", "exercise", "chapter");
                    for (e, s) in &rows {
                        println!("{:<22} {:>7}  {}", e.id, e.chapter, status_text(*s));
                    }
                }
            }
            Verb::Check { exercise, file } => {
                let e = find(exercise).ok_or_else(|| {
                    Error::new(format!(
                        "no exercise {exercise}: exercise list shows them (ex01 … ex09)"
                    ))
                })?;
                let file = file.clone().unwrap_or_else(|| exercise_file(e));
                if !file.is_file() {
                    return Err(Error::new(format!("{}: no such file", file.display())));
                }
                let report = check(e, &file, &out, limit, args.json)?;
                if args.json {
                    let json = serde_json::to_string_pretty(&report)
                        .map_err(|e| Error::new(e.to_string()))?;
                    println!("{json}");
                } else {
                    print_report(&report);
                }
                if args.json && report.status == Status::DoesNotCompile {
                    eprintln!("{}: {} does not compile", e.id, file.display());
                }
                passed = report.passed;
            }
        }
        Ok(())
    });
    if !passed {
        std::process::exit(1);
    }
}
