//! Chapter 2 — flat shading (the tutorial's fig. 1).
//!
//! One normal per triangle: the face normal of chapter 1, lit by two point lights (diffuse and
//! a specular highlight) with hard shadows. Every facet has one colour, so the teapot looks cut
//! from gemstone: look at the highlight breaking into tiles and the jagged silhouette of shading
//! along the body. Chapter 5 removes the facets by interpolating vertex normals.
//!
//! Run: `cargo run --release --bin ch02_flat_shading -- --tessellation 8`

use clap::Parser;
use smoothray::chapters::ch02_flat_shading;
use smoothray::io::cli::{self, CommonArgs};

/// The teapot with one normal per triangle, Phong-lit, hard shadows.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        ch02_flat_shading::run(&args.common)?.print(args.common.json);
        Ok(())
    });
}
