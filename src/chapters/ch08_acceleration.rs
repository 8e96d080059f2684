//! Chapter 8 — acceleration: the tutorial tests every triangle for every ray; a bounding
//! volume hierarchy tests a few dozen. Rays per second against triangle count, both ways, and
//! the figures a comparison with Embree's primary-ray benchmark needs (same torus, same camera).

use super::common::curved_mesh;
use crate::error::{Error, Result};
use crate::geometry::mesh::Mesh;
use crate::geometry::registry::{self, MeshName, Resolution};
use crate::geometry::shapes::bench_torus;
use crate::geometry::teapot::teapot;
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::measure::cost::{median_time, peak_memory_bytes, Threads};
use crate::progress::Progress;
use crate::render::scene::{framing_camera, Scene};
use crate::trace::bvh::Bvh;

pub mod primary;
pub mod sweep;

pub use primary::{
    trace_primary, trace_primary_brute_force, trace_primary_packets, Checksum, Eye,
    BENCH_TAN_HALF_FOV,
};
pub use sweep::{sweep_point, write_sweep, SweepPoint};

/// Primary-ray figures for one mesh: what a comparison with Embree's benchmark needs.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Throughput {
    /// Mesh name.
    pub mesh: String,
    /// Triangles traced.
    pub triangles: usize,
    /// Image size.
    pub width: u32,
    /// Image size.
    pub height: u32,
    /// Threads in the "all threads" figures.
    pub threads: usize,
    /// Median BVH build time on one thread.
    pub build_ms_1t: f64,
    /// Median BVH build time on all threads.
    pub build_ms: f64,
    /// Rays per pass (one per pixel).
    pub rays: u64,
    /// Millions of rays per second, one thread (median pass).
    pub mrays_per_s_1t: f64,
    /// Millions of rays per second, all threads (median pass).
    pub mrays_per_s: f64,
    /// Millions of rays per second through the coherent path (4 × 4 packets), all threads.
    pub mrays_per_s_packet: f64,
    /// Whether the packets found exactly the single rays' hits (the same checksum).
    pub packet_checksum_matches: bool,
    /// Share of rays that hit the mesh.
    pub hit_fraction: f64,
    /// The pass's checksum.
    pub checksum: Checksum,
    /// Bytes held by the BVH (nodes, reordered vertices, ids).
    pub accel_bytes: usize,
    /// `accel_bytes` per triangle.
    pub accel_bytes_per_triangle: f64,
}

/// Builds the BVH and traces one primary ray per pixel, `reps` times on one thread and on all.
pub fn throughput(
    mesh: &Mesh,
    eye: &Eye,
    width: u32,
    height: u32,
    reps: usize,
) -> Result<Throughput> {
    // One set of threads for every pool, as Embree's side has (see `Threads`).
    let threads = Threads::new();
    let build = || Bvh::build(&mesh.positions, &mesh.triangles);
    let (build_1t, _) = threads.run(1, || median_time(reps, build))?;
    let (build_nt, bvh) = threads.run(0, || median_time(reps, build))?;
    let pass = || trace_primary(&bvh, eye, width, height);
    // Each figure is the median of `reps` passes after one untimed pass, as Embree's side
    // measures its own: the first pass on a pool also wakes its threads and fills the caches.
    let warm = |f: &dyn Fn() -> Checksum| {
        f();
        median_time(reps, f)
    };
    let (trace_1t, sum_1t) = threads.run(1, || warm(&pass))?;
    let (trace_nt, sum) = threads.run(0, || warm(&pass))?;
    if sum != sum_1t {
        return Err(Error::new(
            "the checksum differs between 1 thread and all threads",
        ));
    }
    let packets = || trace_primary_packets(&bvh, eye, width, height);
    let (trace_packets, packet_sum) = threads.run(0, || warm(&packets))?;
    let rays = sum.rays;
    Ok(Throughput {
        mesh: mesh.name.clone(),
        triangles: mesh.triangles.len(),
        width,
        height,
        threads: rayon::current_num_threads(),
        build_ms_1t: build_1t * 1e3,
        build_ms: build_nt * 1e3,
        rays,
        mrays_per_s_1t: rays as f64 / trace_1t / 1e6,
        mrays_per_s: rays as f64 / trace_nt / 1e6,
        mrays_per_s_packet: rays as f64 / trace_packets / 1e6,
        packet_checksum_matches: packet_sum == sum,
        hit_fraction: sum.hit_fraction(),
        checksum: sum,
        accel_bytes: bvh.memory_bytes(),
        accel_bytes_per_triangle: bvh.memory_bytes() as f64 / mesh.triangles.len().max(1) as f64,
    })
}

/// The mesh chapter 8 traces for `--mesh NAME --triangles N` (through the registry: the
/// Embree benchmark's torus and sphere exactly, or the teapot at the tessellation nearest N),
/// and the camera to use: the benchmark's for its meshes, the framing camera otherwise.
pub fn mesh_with_triangles(name: &str, triangles: usize) -> Result<(Mesh, Eye)> {
    let name = MeshName::parse(name)?;
    let loaded = registry::load(&name, Resolution::Triangles(triangles))?;
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    let mesh = loaded.mesh;
    // `torus` and `sphere` at a triangle count are the benchmark's meshes.
    let eye = match name {
        MeshName::Teapot => Eye::Camera(framing_camera(mesh.bounds())),
        _ => Eye::Bench,
    };
    Ok((mesh, eye))
}

/// The sweep's meshes: the bench torus at 10² … 10⁶ triangles and the teapot at tessellations
/// 1 … 128 (about 60 … 10⁶ triangles).
pub const TORUS_TRIANGLES: [usize; 5] = [100, 1_000, 10_000, 100_000, 1_000_000];
/// Teapot tessellations in the sweep.
pub const TEAPOT_TESSELLATIONS: [u32; 8] = [1, 2, 4, 8, 16, 32, 64, 128];

/// Runs chapter 8. With `primary_only`, times primary rays through the BVH on one mesh of
/// `triangles` (default 10⁶): the figures to set beside Embree's. Otherwise sweeps both meshes
/// up to `triangles` (default: all of the sweep), charts it, and renders the largest teapot.
pub fn run(
    args: &CommonArgs,
    triangles: Option<usize>,
    primary_only: bool,
    reps: usize,
) -> Result<Figures> {
    let mut f = Figures::new("ch08_acceleration");
    let (w, h) = (args.width, args.height);
    if primary_only {
        let (mesh, eye) =
            mesh_with_triangles(args.mesh_or("bench-torus"), triangles.unwrap_or(1_000_000))?;
        let mesh = curved_mesh(mesh, args, "chapter 8")?;
        let t = throughput(&mesh, &eye, w, h, reps)?;
        f.set("mode", "primary_only");
        if let serde_json::Value::Object(map) = serde_json::to_value(&t).unwrap_or_default() {
            for (k, v) in map {
                f.set(&k, v);
            }
        }
        let peak = peak_memory_bytes();
        f.set("peak_memory_bytes", peak).set(
            "peak_memory_bytes_per_triangle",
            peak.map(|p| p as f64 / t.triangles.max(1) as f64),
        );
        return Ok(f);
    }
    if args.mesh.is_some() {
        return Err(Error::new(
            "the sweep uses its own meshes: give --mesh only with --primary-only",
        ));
    }
    let cap = triangles.unwrap_or(usize::MAX);
    let mut meshes: Vec<(Mesh, Eye)> = Vec::new();
    for &n in TORUS_TRIANGLES.iter().filter(|&&n| n <= cap) {
        meshes.push((bench_torus(n)?, Eye::Bench));
    }
    let mut teapot_n = 1;
    for &n in &TEAPOT_TESSELLATIONS {
        let mesh = teapot(n)?;
        if mesh.triangles.len() > cap && n > 1 {
            break;
        }
        teapot_n = n;
        let camera = framing_camera(mesh.bounds());
        meshes.push((mesh, Eye::Camera(camera)));
    }
    let meshes = meshes
        .into_iter()
        .map(|(mesh, eye)| Ok((curved_mesh(mesh, args, "chapter 8")?, eye)))
        .collect::<Result<Vec<_>>>()?;
    f.set("geometry", args.geometry);
    let progress = Progress::new(meshes.len() as u64, "sweep");
    let points: Vec<SweepPoint> = meshes
        .iter()
        .map(|(mesh, eye)| {
            let p = sweep_point(mesh, eye, w, h, reps);
            progress.inc();
            p
        })
        .collect();
    progress.finish();
    drop(meshes);
    // The chapter's picture: the finest teapot of the sweep, shaded, at the requested size.
    let scene = Scene::standard(teapot(teapot_n)?);
    let mut table = format!(
        "  {:<12} {:>9} {:>10} {:>12} {:>14} {:>6}\n",
        "mesh", "triangles", "build ms", "BVH Mrays/s", "brute Mrays/s", "diff"
    );
    for p in &points {
        table.push_str(&format!(
            "  {:<12} {:>9} {:>10.2} {:>12.3} {:>14.6} {:>6}\n",
            p.mesh,
            p.triangles,
            p.build_ms,
            p.bvh_mrays_per_s,
            p.brute_force_mrays_per_s,
            p.disagreements
        ));
    }
    f.set("mode", "sweep")
        .set("width", w)
        .set("height", h)
        .set("threads", rayon::current_num_threads())
        .set_with_table("sweep", &points, table)
        .set(
            "disagreements",
            points.iter().map(|p| p.disagreements).sum::<u64>(),
        );
    let speedup = points
        .iter()
        .rfind(|p| p.mesh == "teapot")
        .map(|p| p.bvh_mrays_per_s / p.brute_force_mrays_per_s);
    f.set("largest_teapot_bvh_speedup", speedup)
        .set("teapot_tessellation", teapot_n)
        .set("triangles", scene.mesh().triangles.len());
    super::common::export_obj(&mut f, args, &scene)?;
    super::common::render_and_write(&scene, args, "ch08_acceleration", &mut f)?;
    let [csv, speed, build] = write_sweep(&points, &args.out_path("ch08_acceleration"))?;
    let peak = peak_memory_bytes();
    f.set("csv", csv.display().to_string())
        .set("throughput_chart", speed.display().to_string())
        .set("build_chart", build.display().to_string())
        .set("peak_memory_bytes", peak);
    Ok(f)
}
