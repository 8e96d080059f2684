//! Chapter 4 — the tutorial's u/v projection against true barycentric coordinates.
//!
//! The tutorial finds where a hit sits in its triangle by projecting P − vb onto the edge U and
//! measuring its distance from U's line, as if U and V were perpendicular axes. That is exact
//! only when the angle at vb is 90°. This chapter reproduces the method faithfully
//! (`article_uv`), compares its interpolated normal with true barycentrics pixel by pixel
//! (the heatmap: black = identical, red = the legend's maximum), checks a mesh of right
//! triangles where the two agree, and tabulates the error against the angle at vb.
//!
//! Run: `cargo run --release --bin ch04_uv_vs_barycentric`

use clap::Parser;
use smoothray::chapters::ch04_uv_vs_barycentric::run;
use smoothray::io::cli::{self, CommonArgs};

/// Where and by how much the tutorial's u/v method differs from true barycentrics.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        run(&args.common)?.print(args.common.json);
        Ok(())
    });
}
