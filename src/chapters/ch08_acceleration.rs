//! Chapter 8 — acceleration: the tutorial tests every triangle for every ray; a bounding
//! volume hierarchy tests a few dozen. Rays per second against triangle count, both ways, and
//! the figures a comparison with another tracer (Embree, `../shared/anchors`) needs.

use crate::bvh::Bvh;
use crate::camera::Camera;
use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::ray::Ray;
use crate::scene::framing_camera;
use crate::triangle::{intersect_watertight, WatertightRay};
use glam::Vec3;
use rayon::prelude::*;
use std::time::Instant;

/// Tiles are 16 × 16 pixels: neighbouring rays visit the same nodes, so a tile stays in cache.
const TILE: u32 = 16;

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
                let tan_half = (45.0f64 * 0.5).to_radians().tan() as f32;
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

/// One primary ray per pixel through the BVH, in parallel over 16 × 16 tiles. Tiles are summed
/// in order, so the checksum is the same for any number of threads.
pub fn trace_primary(bvh: &Bvh, eye: &Eye, width: u32, height: u32) -> Checksum {
    let (tiles_x, tiles_y) = (width.div_ceil(TILE), height.div_ceil(TILE));
    let tiles: Vec<Checksum> = (0..tiles_x * tiles_y)
        .into_par_iter()
        .map(|tile| {
            let (x0, y0) = ((tile % tiles_x) * TILE, (tile / tiles_x) * TILE);
            let mut sum = Checksum::default();
            for y in y0..(y0 + TILE).min(height) {
                for x in x0..(x0 + TILE).min(width) {
                    sum.rays += 1;
                    if let Some(h) = bvh.intersect(&eye.ray(x, y, width, height), f32::INFINITY) {
                        sum.hits += 1;
                        sum.sum_prim += h.triangle as u64;
                        sum.sum_t += h.hit.t as f64;
                    }
                }
            }
            sum
        })
        .collect();
    tiles.into_iter().fold(Checksum::default(), Checksum::add)
}

/// The tutorial's way: every triangle for every ray. Traces every `stride`-th pixel (in
/// scanline order) so that huge meshes still finish; the checksum covers those rays only.
pub fn trace_primary_brute_force(
    mesh: &Mesh,
    eye: &Eye,
    width: u32,
    height: u32,
    stride: usize,
) -> Checksum {
    let corners: Vec<[Vec3; 3]> = (0..mesh.triangles.len()).map(|i| mesh.corners(i)).collect();
    let pixels: Vec<u32> = (0..width * height).step_by(stride.max(1)).collect();
    let per_ray: Vec<Checksum> = pixels
        .par_iter()
        .map(|&p| {
            let ray = eye.ray(p % width, p / width, width, height);
            let prepared = WatertightRay::new(&ray);
            let mut nearest: Option<(usize, f32)> = None;
            for (i, [a, b, c]) in corners.iter().enumerate() {
                let t_max = nearest.map_or(f32::INFINITY, |n| n.1);
                if let Some(h) = intersect_watertight(&prepared, *a, *b, *c, t_max) {
                    nearest = Some((i, h.t));
                }
            }
            Checksum {
                rays: 1,
                hits: nearest.is_some() as u64,
                sum_prim: nearest.map_or(0, |n| n.0 as u64),
                sum_t: nearest.map_or(0.0, |n| n.1 as f64),
            }
        })
        .collect();
    per_ray.into_iter().fold(Checksum::default(), Checksum::add)
}

/// Runs `f` on a pool of `threads` threads (0 = all cores).
pub fn with_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> Result<T> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::new(format!("cannot start {threads} threads: {e}")))?;
    Ok(pool.install(f))
}

/// The median of `reps` timings of `f`, in seconds, with the last result.
pub fn median_time<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::with_capacity(reps.max(1));
    let mut last = None;
    for _ in 0..reps.max(1) {
        let start = Instant::now();
        last = Some(f());
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], last.expect("at least one run"))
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
    let build = || Bvh::build(&mesh.positions, &mesh.triangles);
    let (build_1t, _) = with_threads(1, || median_time(reps, build))?;
    let (build_nt, bvh) = with_threads(0, || median_time(reps, build))?;
    let pass = || trace_primary(&bvh, eye, width, height);
    let (trace_1t, sum_1t) = with_threads(1, || median_time(reps, pass))?;
    let (trace_nt, sum) = with_threads(0, || median_time(reps, pass))?;
    if sum != sum_1t {
        return Err(Error::new(
            "the checksum differs between 1 thread and all threads",
        ));
    }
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
        hit_fraction: sum.hit_fraction(),
        checksum: sum,
        accel_bytes: bvh.memory_bytes(),
        accel_bytes_per_triangle: bvh.memory_bytes() as f64 / mesh.triangles.len().max(1) as f64,
    })
}

/// The mesh chapter 8 traces for `--mesh NAME --triangles N`: the Embree benchmark's torus and
/// sphere exactly (`bench-torus`, `bench-sphere`; `torus` and `sphere` mean the same here), or
/// the teapot at the tessellation nearest N triangles. The second value is the camera to use.
pub fn mesh_with_triangles(name: &str, triangles: usize) -> Result<(Mesh, Eye)> {
    let bench = |mesh: Result<Mesh>| mesh.map(|m| (m, Eye::Bench));
    match name {
        "bench-torus" | "torus" => bench(crate::shapes::bench_torus(triangles)),
        "bench-sphere" | "sphere" => bench(crate::shapes::bench_sphere(triangles)),
        "teapot" => {
            // The teapot has 32 patches of 2n² triangles, less 8n at the poles: about 64 n².
            let n = ((triangles as f64 / 64.0).sqrt().round() as u32).clamp(1, 256);
            let mesh = crate::teapot::teapot(n)?;
            let camera = framing_camera(mesh.bounds());
            Ok((mesh, Eye::Camera(camera)))
        }
        other => Err(Error::new(format!(
            "--triangles works with bench-torus, bench-sphere, torus, sphere or teapot, not '{other}'"
        ))),
    }
}
