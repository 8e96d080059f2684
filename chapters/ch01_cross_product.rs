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
use smoothray::chapters::ch01_cross_product;
use smoothray::io::cli::{self, CommonArgs};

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
        ch01_cross_product::run(&args.common)?.print(args.common.json);
        Ok(())
    });
}
