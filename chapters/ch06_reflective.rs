//! Chapter 6 — the reflective material (the tutorial's figs. 3 and 4).
//!
//! A chrome teapot that mirrors two spheres and the checkered ground, flat and smooth, with
//! reflections followed to `--depth`. Then the three ways secondary rays go wrong, counted:
//! acne from a fixed epsilon far from the origin (against a robust offset), smooth normals
//! that reflect into the surface (before and after bending them back), and the jagged shadow
//! terminator of a coarse smooth mesh (before and after Hanika's shading point).
//!
//! Run: `cargo run --release --bin ch06_reflective -- --reflectance 0.8 --depth 4`

use clap::Parser;
use smoothray::chapters::ch06_reflective::{run, DEFAULT_REFLECTANCE};
use smoothray::io::cli::{self, CommonArgs};
use smoothray::render::settings::DEFAULT_DEPTH;

/// A mirror teapot beside two spheres, and the acne, below-surface and terminator counts.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Share of the teapot's colour that is mirror reflection: 0 is Phong, 1 a perfect mirror.
    #[arg(long, default_value_t = DEFAULT_REFLECTANCE, value_parser = reflectance)]
    reflectance: f32,
    /// The most reflections a path follows (0 to 32).
    #[arg(long, default_value_t = DEFAULT_DEPTH, value_parser = clap::value_parser!(u32).range(0..=32))]
    depth: u32,
}

/// A reflectance in [0, 1].
fn reflectance(s: &str) -> Result<f32, String> {
    let r: f32 = s.parse().map_err(|_| format!("'{s}' is not a number"))?;
    if (0.0..=1.0).contains(&r) {
        Ok(r)
    } else {
        Err(format!("{r} is outside 0 to 1"))
    }
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        run(&args.common, args.reflectance, args.depth)?.print(args.common.json);
        Ok(())
    });
}
