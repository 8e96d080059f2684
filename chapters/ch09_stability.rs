//! Chapter 9 — stability: where ray–triangle intersection fails, and a test that never does.
//!
//! Rays aimed exactly at the edges and vertices that triangles share, on the teapot, an
//! icosphere and a cube, at the origin, far from it (1e3, 1e5) and scaled by 1e-3 and 1e3.
//! Möller–Trumbore lets some slip between neighbours; the watertight test lets none.
//!
//! Run: `cargo run --release --bin ch09_stability -- --json`

use clap::Parser;
use smoothray::chapters::ch09_stability::run;
use smoothray::io::cli::{self, CommonArgs};

/// The leak table: intersection method × mesh × transform → rays that slip through.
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
