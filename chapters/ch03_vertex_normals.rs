//! Chapter 3 — vertex normals by accumulation.
//!
//! A vertex normal is the sum of the face normals around it. The tutorial adds the raw cross
//! products (so big faces weigh more); Gouraud's uniform sum, Thürmer–Wüthrich's angle weights
//! and Max's weights are the alternatives. This chapter measures all four against the exact
//! normals of the teapot, a UV sphere, an icosphere and a torus at several tessellations, shows
//! the fallback where face normals cancel, and renders the cube twice: accumulated across its
//! 90° edges it becomes a blob (left); with a crease angle its edges stay sharp (right).
//!
//! Run: `cargo run --release --bin ch03_vertex_normals -- --crease 30`

use clap::Parser;
use smoothray::chapters::ch03_vertex_normals::{run, DEFAULT_CREASE_DEG};
use smoothray::io::cli::{self, CommonArgs};

/// Vertex normals by four weightings, measured against exact normals; the cube's crease.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Faces meeting at a sharper angle than this (degrees) do not share a vertex normal.
    #[arg(long, default_value_t = DEFAULT_CREASE_DEG)]
    crease: f32,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        if !(0.0..=180.0).contains(&args.crease) {
            return Err(smoothray::error::Error::new(format!(
                "--crease {}: expected 0 to 180 degrees",
                args.crease
            )));
        }
        run(&args.common, args.crease)?.print(args.common.json);
        Ok(())
    });
}
