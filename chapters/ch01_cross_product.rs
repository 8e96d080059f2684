//! Chapter 1 — the cross product.
//!
//! The tutorial's first step: a triangle's face normal is the cross product of two of its
//! edges, `(b − a) × (c − a)`; its direction follows the winding (counter-clockwise seen from
//! outside points out) and its length is twice the area. This chapter computes it written out
//! and through glam, prints the mesh's figures (size, area against the exact surface, bounds,
//! faces pointing inward) and paints each triangle with its normal as a colour: look for the
//! flat facets, and for a colour that jumps where a face is wound the wrong way.
//!
//! Run: `cargo run --release --bin ch01_cross_product -- --tessellation 8`

use clap::Parser;
use smoothray::cli::{self, CommonArgs};
use smoothray::{chapters, output, render};
use std::time::Instant;

/// Face normals by the cross product, the mesh's figures, and the normals as colours.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        let a = &args.common;
        let loaded = cli::load_mesh(&a.mesh, a.tessellation)?;
        loaded
            .warnings
            .iter()
            .for_each(|w| eprintln!("warning: {w}"));
        let scene = chapters::ch01_scene(loaded.mesh);
        let mut figures = chapters::ch01_figures(&scene.mesh, &scene.bvh);

        let start = Instant::now();
        let image = render::render(&scene, a.width, a.height, a.samples).to_rgb8();
        let render_ms = start.elapsed().as_secs_f64() * 1e3;
        let path = a.out_path("ch01_cross_product");
        output::write_png(&path, &image)?;

        figures
            .set("tessellation", a.tessellation)
            .set("image", path.display().to_string())
            .set("width", a.width)
            .set("height", a.height)
            .set("render_ms", render_ms);
        figures.print(a.json);
        Ok(())
    });
}
