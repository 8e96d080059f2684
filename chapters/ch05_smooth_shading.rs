//! Chapter 5 — smooth shading (the tutorial's fig. 2).
//!
//! The vertex normals of chapter 3, blended across each triangle by the hit's barycentric
//! coordinates (or, with `--uv article`, by the tutorial's u/v of chapter 4), replace the face
//! normal in the lighting. The facets of chapter 2 vanish; only the silhouette stays polygonal,
//! because the geometry has not changed. Writes the smooth image and a comparison strip (flat,
//! smooth, difference), and measures each method's shading normal against the exact surface.
//!
//! Run: `cargo run --release --bin ch05_smooth_shading -- --uv barycentric --weighting area`

use clap::Parser;
use smoothray::chapters::ch05_smooth_shading::run;
use smoothray::geometry::normals::Weighting;
use smoothray::io::cli::{self, CommonArgs};
use smoothray::render::surface_point::Interpolation;

/// The teapot smooth-shaded, beside the flat one, with accuracy against the true surface.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// How corner normals are blended: true barycentrics or the tutorial's u/v.
    #[arg(long, value_enum, default_value_t = Interpolation::Barycentric)]
    uv: Interpolation,
    /// How face normals are summed into vertex normals (the tutorial's: area).
    #[arg(long, value_enum, default_value_t = Weighting::Area)]
    weighting: Weighting,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        run(&args.common, args.weighting, args.uv)?.print(args.common.json);
        Ok(())
    });
}
