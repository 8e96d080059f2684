//! Chapter 11 — model no more than the scene needs: adaptive tessellation to a measured
//! normal-error budget, against the coarsest uniform n meeting the same budget. Look at the
//! picture: on the left the triangles gather on the spout, the handle and the rim's roll; on
//! the right every patch gets the same n.
//!
//! Run: `cargo run --release --bin ch11_adaptive -- --json`

use clap::Parser;
use smoothray::chapters::ch11_adaptive::run;
use smoothray::error::Error;
use smoothray::io::cli::{self, CommonArgs};
use smoothray::trace::world::TracedAs;

/// Adaptive against uniform tessellation at budgets of 4°, 2°, 1° and 0.5°.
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
        if c.geometry != TracedAs::Mesh
            || c.mesh.is_some()
            || c.tessellation.is_some()
            || c.adaptive.is_some()
        {
            return Err(Error::new(
                "chapter 11 measures the teapot's meshes at budgets 4°, 2°, 1° and 0.5° itself: \
                 --geometry, --mesh, --tessellation and --adaptive do not apply",
            ));
        }
        run(c, None)?.print(c.json);
        Ok(())
    });
}
