//! Update the golden images after an intended change: re-renders every golden, lists which
//! changed and by how much (the new render against the old file), and only then writes them,
//! each atomically. `--dry-run` lists without writing.
//!
//! Run: `cargo run --release --bin update_goldens`, then `cargo insta review`

use clap::Parser;
use smoothray::chapters::goldens;
use smoothray::io::cli;
use smoothray::progress::Progress;
use smoothray::tools::golden::{apply_updates, golden_dir, plan_updates, Change};

/// Re-render every golden image, show what changed, then write the changed ones.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    /// List what changed; write nothing.
    #[arg(long)]
    dry_run: bool,
    /// Print exactly one JSON object on stdout instead of a table.
    #[arg(long)]
    json: bool,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        let dir = golden_dir();
        let all = goldens::all();
        let progress = Progress::new(all.len() as u64, "goldens");
        let updates = plan_updates(&all, &dir, |golden| {
            let image = golden.render();
            progress.inc();
            image
        })?;
        progress.finish();
        let changed: Vec<_> = updates
            .iter()
            .filter(|u| u.change != Change::Unchanged)
            .collect();
        let written = if args.dry_run {
            0
        } else {
            apply_updates(&updates, &dir)?
        };
        if args.json {
            let rows: Vec<_> = updates
                .iter()
                .map(|u| {
                    serde_json::json!({
                        "name": u.name,
                        "change": u.change,
                        "within_tolerance": u.within_tolerance,
                    })
                })
                .collect();
            let outside: Vec<_> = updates
                .iter()
                .filter(|u| !u.within_tolerance)
                .map(|u| &u.name)
                .collect();
            let out = serde_json::json!({
                "goldens": rows,
                "changed": changed.iter().map(|u| &u.name).collect::<Vec<_>>(),
                "outside_tolerance": outside,
                "written": written,
                "dry_run": args.dry_run,
            });
            println!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
            return Ok(());
        }
        println!(
            "{:<28} {:<9} {:>8} {:>8} {:>9} {:>8} {:>9} {:>9}",
            "golden", "status", "ssim", "rms", "changed%", "flip", "max_diff", "tolerance"
        );
        for u in &updates {
            match &u.change {
                Change::Changed(m) => println!(
                    "{:<28} {:<9} {:>8.5} {:>8.5} {:>9.3} {:>8.5} {:>9} {:>9}",
                    u.name,
                    "changed",
                    m.ssim,
                    m.rms,
                    m.changed_fraction * 100.0,
                    m.flip_mean,
                    m.max_channel_diff,
                    if u.within_tolerance {
                        "within"
                    } else {
                        "outside"
                    }
                ),
                Change::New => println!("{:<28} new", u.name),
                Change::Unchanged => println!("{:<28} unchanged", u.name),
            }
        }
        match (changed.len(), args.dry_run) {
            (0, _) => println!("every golden is unchanged; nothing to write"),
            (n, true) => println!("{n} golden(s) would change; run without --dry-run to write them"),
            (_, false) => println!(
                "wrote {written} golden(s) to {}; now run `cargo insta review` (or `cargo test`) for the metric snapshots",
                dir.display()
            ),
        }
        Ok(())
    });
}
