//! Chapter 10 — the silhouette: the exact teapot, Phong tessellation and PN triangles.
//!
//! Newell's 32 Bézier patches are traced directly (hull quadtrees and Newton's method), and
//! every other rung is measured against them: the flat and smooth meshes, and meshes curved by
//! Phong tessellation and PN triangles, at tessellations 1 to 16. Look at the strip: magenta
//! where the outline sticks out past the true one, cyan where it falls short.
//!
//! Run: `cargo run --release --bin ch10_curved_silhouettes -- --json`

use clap::Parser;
use smoothray::chapters::ch10_curved_silhouettes::run;
use smoothray::error::Error;
use smoothray::io::cli::{self, CommonArgs};
use smoothray::trace::world::TracedAs;

/// Silhouette, position, normal and terminator errors of every rung against the exact teapot.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        let c = &args.common;
        if c.geometry != TracedAs::Mesh || c.mesh.is_some() || c.tessellation.is_some() {
            return Err(Error::new(
                "chapter 10 measures every geometry of the teapot at n = 1 to 16 itself: \
                 --geometry, --mesh and --tessellation do not apply (--refine does)",
            ));
        }
        run(c, None)?.print(c.json);
        Ok(())
    });
}
