//! Compare two renders: `compare A.png B.png`, or `compare --chapters ch02 ch05` to render two
//! chapters' images first. Writes A, B and their difference side by side, the difference
//! heatmap (with its legend) and FLIP's error map, and prints SSIM, RMS, FLIP and the share
//! of pixels over a threshold.
//!
//! Run: `cargo run --release --bin compare -- --chapters ch02 ch05`

use clap::Parser;
use smoothray::io::cli;
use smoothray::io::files::read_png;
use smoothray::measure::image_diff::CHANGED_LEVELS;
use smoothray::tools::compare::{compare_images, default_dir, render_chapter};
use std::path::PathBuf;

/// Side-by-side, heatmap, FLIP map and metrics for two images or two chapters.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    /// The two PNG files to compare (A is the reference).
    #[arg(num_args = 2, value_names = ["A", "B"], required_unless_present = "chapters", conflicts_with = "chapters")]
    images: Vec<PathBuf>,
    /// Render two chapters' images (at the golden size) and compare them: ch02, 5,
    /// ch05_smooth_article_uv, …
    #[arg(long, num_args = 2, value_names = ["A", "B"])]
    chapters: Option<Vec<String>>,
    /// A pixel counts as over the threshold when a channel differs by more than this many
    /// 8-bit levels.
    #[arg(long, default_value_t = CHANGED_LEVELS)]
    threshold: u8,
    /// Folder for the pictures [default: out/compare].
    #[arg(long)]
    out: Option<PathBuf>,
    /// Print exactly one JSON object on stdout instead of a table.
    #[arg(long)]
    json: bool,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        let ((a_name, a), (b_name, b)) = match &args.chapters {
            Some(c) => {
                let (a, b) = (render_chapter(&c[0])?, render_chapter(&c[1])?);
                ((a.0.to_string(), a.1), (b.0.to_string(), b.1))
            }
            None => {
                let read = |p: &PathBuf| read_png(p).map(|i| (p.display().to_string(), i));
                (read(&args.images[0])?, read(&args.images[1])?)
            }
        };
        let dir = args.out.clone().unwrap_or_else(default_dir);
        let c = compare_images((&a_name, &a), (&b_name, &b), args.threshold, &dir)?;
        if args.json {
            println!("{}", serde_json::to_string_pretty(&c).unwrap_or_default());
        } else {
            let m = &c.metrics;
            println!("{} against {} ({}×{})", c.a, c.b, c.size.0, c.size.1);
            println!("  ssim              {:.5}  (1 = identical)", m.ssim);
            println!("  rms               {:.5}  (0 to 1)", m.rms);
            println!(
                "  flip              {:.5}  (mean; 0 = identical)",
                m.flip_mean
            );
            println!("  max channel diff  {} levels", m.max_channel_diff);
            println!(
                "  over threshold    {:.3}% of pixels differ by more than {} levels",
                c.over_threshold_percent, c.threshold_levels
            );
            println!("  side by side      {}", c.side_by_side);
            println!("  heatmap           {}", c.heatmap);
            println!("  flip map          {}", c.flip_map);
        }
        Ok(())
    });
}
