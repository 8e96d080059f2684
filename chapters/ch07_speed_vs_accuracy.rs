//! Chapter 7 — speed charted against accuracy (beyond the tutorial).
//!
//! Sweeps flat shading, the tutorial's u/v and true barycentrics with each of chapter 3's
//! weightings over teapot and sphere tessellations 1 to 64. Each point is measured for cost
//! (median render time, ns per normal) and error (mean/p95/max angle to the exact normal, RMS
//! and SSIM against a reference render: tessellation 64 with exact normals). Writes a CSV,
//! four log-log charts with the Pareto front, and an image. With `--max-error DEG` it picks
//! the cheapest measured point whose mean error is within budget and renders that.
//!
//! Run: `cargo run --release --bin ch07_speed_vs_accuracy -- --max-error 1`

use clap::Parser;
use smoothray::chapters::ch07_speed_vs_accuracy::{run, DEFAULT_REPS};
use smoothray::io::cli::{self, CommonArgs};

/// Speed against accuracy for every shading method and tessellation, with the Pareto front.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Error budget in degrees (mean angle to the exact normal): render the cheapest
    /// measured method and tessellation that meets it.
    #[arg(long, value_name = "DEG", allow_negative_numbers = true)]
    max_error: Option<f64>,
    /// Timed renders per point, and timed batches of its normals (medians are reported), 1 to 50.
    #[arg(long, default_value_t = DEFAULT_REPS as u32, value_parser = clap::value_parser!(u32).range(1..=50))]
    reps: u32,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        run(&args.common, args.max_error, args.reps as usize, None)?.print(args.common.json);
        Ok(())
    });
}
