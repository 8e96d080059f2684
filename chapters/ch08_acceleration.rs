//! Chapter 8 — acceleration: why testing every triangle for every ray cannot scale.
//!
//! The tutorial loops over all triangles for each ray. A bounding volume hierarchy (binned SAH,
//! built in parallel) visits a few dozen boxes and triangles instead. This chapter charts rays
//! per second against triangle count both ways, and with `--primary-only --triangles N` prints
//! the figures to set beside Embree's benchmark (`../shared/anchors`, same torus, same camera).
//!
//! Run: `cargo run --release --bin ch08_acceleration -- --mesh bench-torus --triangles 1000000
//!       --width 1024 --height 768 --primary-only --json`

use clap::Parser;
use smoothray::chapters::ch08_acceleration::{mesh_with_triangles, throughput};
use smoothray::cli::{self, CommonArgs};
use smoothray::figures::Figures;

/// Brute force against a BVH; primary-ray throughput for comparison with Embree.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Trace this many triangles: the Embree benchmark's torus or sphere (bench-torus,
    /// bench-sphere), or the teapot at the nearest tessellation.
    #[arg(long, value_parser = clap::value_parser!(u64).range(8..=50_000_000))]
    triangles: Option<u64>,
    /// Only time primary rays through the BVH on one mesh (no sweep, no brute force, no chart).
    #[arg(long)]
    primary_only: bool,
    /// Timed repetitions; the median is reported.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=100))]
    reps: u32,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        let c = &args.common;
        let n = args.triangles.unwrap_or(1_000_000) as usize;
        let (mesh, eye) = mesh_with_triangles(c.mesh_or("bench-torus"), n)?;
        let t = throughput(&mesh, &eye, c.width, c.height, args.reps as usize)?;
        let mut f = Figures::new("ch08_acceleration");
        f.set("primary", &t);
        f.print(c.json);
        Ok(())
    });
}
