//! Chapter 8 — acceleration: why testing every triangle for every ray cannot scale.
//!
//! The tutorial loops over all triangles for each ray. A bounding volume hierarchy (binned SAH,
//! built in parallel) visits a few dozen boxes and triangles instead. This chapter charts rays
//! per second against triangle count both ways (out/ch08_acceleration_throughput.png, .svg, .csv)
//! and renders a million-triangle teapot. With `--primary-only` it prints the figures to set
//! beside Embree's benchmark (`benches/embree_compare.sh`: same torus, same camera, same run).
//!
//! Run: `cargo run --release --bin ch08_acceleration -- --mesh bench-torus --triangles 1000000
//!       --width 1024 --height 768 --primary-only --json`

use clap::Parser;
use smoothray::chapters::ch08_acceleration::run;
use smoothray::io::cli::{self, CommonArgs};

/// Brute force against a BVH; primary-ray throughput for comparison with Embree.
#[derive(Parser)]
#[command(version, about)]
struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// With --primary-only: trace this many triangles (bench-torus and bench-sphere are
    /// Embree's benchmark meshes; teapot takes the nearest tessellation) [default: 1000000].
    /// Without: sweep only meshes up to this size.
    #[arg(long, value_parser = clap::value_parser!(u64).range(8..=50_000_000))]
    triangles: Option<u64>,
    /// Only time primary rays through the BVH on one mesh (no sweep, no brute force, no chart).
    #[arg(long)]
    primary_only: bool,
    /// Timed repetitions; the median is reported.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    reps: u32,
}

fn main() {
    let args: Args = cli::parse();
    cli::run(|| {
        let triangles = args.triangles.map(|n| n as usize);
        run(
            &args.common,
            triangles,
            args.primary_only,
            args.reps as usize,
        )?
        .print(args.common.json);
        Ok(())
    });
}
