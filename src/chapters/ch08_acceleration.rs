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
use crate::render::camera::Camera;
use crate::render::scene::{framing_camera, Scene};
use crate::trace::bvh::Bvh;
use crate::trace::ray::Ray;
use crate::trace::triangle::{intersect_watertight, WatertightRay};
use glam::Vec3;
use rayon::prelude::*;

pub mod sweep;

pub use sweep::{sweep_point, write_sweep, SweepPoint};

/// Tiles are 16 × 16 pixels: neighbouring rays visit the same nodes, so a tile stays in cache.
const TILE: u32 = 16;

/// tan(45° / 2) = √2 − 1, rounded to f32 as the benchmark's `(float)tan(…)` is; a constant so
/// that no ray pays for a tangent.
pub const BENCH_TAN_HALF_FOV: f32 = (std::f64::consts::SQRT_2 - 1.0) as f32;

/// Where primary rays come from.
#[derive(Debug, Clone, Copy)]
pub enum Eye {
    /// The Embree benchmark's camera: eye (0, 0, 4) looking down −z, 45° vertical field of
    /// view, directions normalised in f32 exactly as its C code does.
    Bench,
    /// A chapter camera.
    Camera(Camera),
}

impl Eye {
    /// The primary ray through the centre of pixel (`x`, `y`), `y = 0` at the top.
    #[inline]
    pub fn ray(&self, x: u32, y: u32, width: u32, height: u32) -> Ray {
        match self {
            Eye::Bench => {
                let tan_half = BENCH_TAN_HALF_FOV;
                let aspect = width as f32 / height as f32;
                let px = ((x as f32 + 0.5) / width as f32 * 2.0 - 1.0) * aspect * tan_half;
                let py = (1.0 - (y as f32 + 0.5) / height as f32 * 2.0) * tan_half;
                let inv = 1.0 / (px * px + py * py + 1.0).sqrt();
                Ray::new(
                    Vec3::new(0.0, 0.0, 4.0),
                    Vec3::new(px * inv, py * inv, -inv),
                )
            }
            Eye::Camera(c) => c.ray(x as f32 + 0.5, y as f32 + 0.5, width, height),
        }
    }
}

/// What a primary-ray pass found: the Embree benchmark's checksum.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Checksum {
    /// Rays traced.
    pub rays: u64,
    /// Rays that hit.
    pub hits: u64,
    /// Sum of the hit triangles' ids.
    pub sum_prim: u64,
    /// Sum of the hit distances.
    pub sum_t: f64,
}

impl Checksum {
    /// Counts one ray and, if it hit, its triangle and distance.
    fn record(&mut self, hit: Option<crate::trace::triangle::Hit>) {
        self.rays += 1;
        if let Some(h) = hit {
            self.hits += 1;
            self.sum_prim += h.triangle as u64;
            self.sum_t += h.t as f64;
        }
    }

    fn add(mut self, o: Checksum) -> Checksum {
        self.rays += o.rays;
        self.hits += o.hits;
        self.sum_prim += o.sum_prim;
        self.sum_t += o.sum_t;
        self
    }

    /// Share of rays that hit.
    pub fn hit_fraction(&self) -> f64 {
        self.hits as f64 / self.rays.max(1) as f64
    }
}

/// Sums `tile(x0..x1, y0..y1, sum)` over the image's 16 × 16 tiles, in parallel over bands
/// of 16 rows. One job per band, walked tile by tile, is the shape Embree's benchmark uses:
/// neighbouring tiles share most of their path through the tree, so a band keeps it in cache
/// (measured 5-9% faster on 2 threads than handing out single tiles). Each thread takes the
/// next band in order, as the Embree side does, so the threads work on neighbouring bands
/// (rayon's splitting gave them opposite halves of the image: at 10⁶ triangles single rays
/// ran 15.3–21.3 Mrays/s over 16 rounds, then 20.4–21.0 over 4). Bands are summed in order,
/// so the checksum is the same for any number of threads.
fn by_tiles(
    width: u32,
    height: u32,
    tile: impl Fn(std::ops::Range<u32>, std::ops::Range<u32>, &mut Checksum) + Sync,
) -> Checksum {
    let bands = height.div_ceil(TILE);
    let next = std::sync::atomic::AtomicU32::new(0);
    let mut done: Vec<(u32, Checksum)> = rayon::broadcast(|_| {
        let mut mine = Vec::new();
        loop {
            let band = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            if band >= bands {
                return mine;
            }
            let (y0, y1) = (band * TILE, ((band + 1) * TILE).min(height));
            let mut sum = Checksum::default();
            for x0 in (0..width).step_by(TILE as usize) {
                tile(x0..(x0 + TILE).min(width), y0..y1, &mut sum);
            }
            mine.push((band, sum));
        }
    })
    .into_iter()
    .flatten()
    .collect();
    done.sort_by_key(|&(band, _)| band);
    done.into_iter()
        .map(|(_, sum)| sum)
        .fold(Checksum::default(), Checksum::add)
}

/// One primary ray per pixel through the BVH (see `by_tiles`).
pub fn trace_primary(bvh: &Bvh, eye: &Eye, width: u32, height: u32) -> Checksum {
    by_tiles(width, height, |xs, ys, sum| {
        for y in ys {
            for x in xs.clone() {
                sum.record(bvh.intersect(&eye.ray(x, y, width, height), f32::INFINITY));
            }
        }
    })
}

/// `trace_primary` with the coherent path: each tile walked in 4 × 4 blocks, sixteen rays per
/// walk of the tree (`Bvh::intersect16`). The checksum is the single-ray one.
pub fn trace_primary_packets(bvh: &Bvh, eye: &Eye, width: u32, height: u32) -> Checksum {
    by_tiles(width, height, |xs, ys, sum| {
        let inside = |px: u32, py: u32| xs.contains(&px) && ys.contains(&py);
        for y in ys.clone().step_by(4) {
            for x in xs.clone().step_by(4) {
                let mut rays = [[Ray::new(Vec3::ZERO, Vec3::Z); 4]; 4];
                for (dy, row) in (0u32..).zip(&mut rays) {
                    for (dx, ray) in (0u32..).zip(row) {
                        // Pixels past the tile's edge repeat the block's first; not counted.
                        let (px, py) = match inside(x + dx, y + dy) {
                            true => (x + dx, y + dy),
                            false => (x, y),
                        };
                        *ray = eye.ray(px, py, width, height);
                    }
                }
                let hits = bvh.intersect16(&rays, f32::INFINITY);
                for (dy, row) in (0u32..).zip(&hits) {
                    for (dx, hit) in (0u32..).zip(row) {
                        if inside(x + dx, y + dy) {
                            sum.record(*hit);
                        }
                    }
                }
            }
        }
    })
}

/// The tutorial's way: every triangle for every ray. Traces every `stride`-th pixel (in
/// scanline order) so that huge meshes still finish, and returns each one's nearest hit
/// (triangle, distance).
pub fn trace_primary_brute_force(
    mesh: &Mesh,
    eye: &Eye,
    width: u32,
    height: u32,
    stride: usize,
) -> Vec<Option<(u32, f32)>> {
    let corners: Vec<[Vec3; 3]> = (0..mesh.triangles.len()).map(|i| mesh.corners(i)).collect();
    let pixels: Vec<u32> = (0..width * height).step_by(stride.max(1)).collect();
    pixels
        .par_iter()
        .map(|&p| {
            let ray = eye.ray(p % width, p / width, width, height);
            let prepared = WatertightRay::new(&ray);
            let mut nearest: Option<(u32, f32)> = None;
            for (i, [a, b, c]) in corners.iter().enumerate() {
                let t_max = nearest.map_or(f32::INFINITY, |n| n.1);
                if let Some(h) = intersect_watertight(&prepared, i as u32, *a, *b, *c, t_max) {
                    nearest = Some((i as u32, h.t));
                }
            }
            nearest
        })
        .collect()
}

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
    super::common::render_and_write(&scene, args, "ch08_acceleration", &mut f)?;
    let [csv, speed, build] = write_sweep(&points, &args.out_path("ch08_acceleration"))?;
    let peak = peak_memory_bytes();
    f.set("csv", csv.display().to_string())
        .set("throughput_chart", speed.display().to_string())
        .set("build_chart", build.display().to_string())
        .set("peak_memory_bytes", peak);
    Ok(f)
}
