//! Primary rays for chapter 8: from the Embree benchmark's camera or a chapter's, traced in
//! 16 × 16 tiles handed out in order (as the C side does), one by one, as packets, or by the
//! tutorial's brute force, each summed into a checksum both tracers can compare.

use crate::geometry::mesh::Mesh;
use crate::render::camera::Camera;
use crate::trace::bvh::Bvh;
use crate::trace::ray::Ray;
use crate::trace::triangle::{intersect_watertight, WatertightRay};
use glam::Vec3;
use rayon::prelude::*;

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
    fn record(&mut self, hit: Option<crate::trace::triangle::TriangleHit>) {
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
/// neighbouring tiles share most of their path through the tree, so a band keeps it in cache.
/// Each thread takes the next band in order, as the Embree side does, so the threads work on
/// neighbouring bands (rayon's splitting gave them opposite halves of the image, and the rate
/// varied; both measured: see the performance notes (book/src/performance.md, "What the code's comments measured")). Bands are summed in order,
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
/// walk of the tree (`Bvh::intersect_rows`). The checksum is the single-ray one.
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
                let hits = bvh.intersect_rows(&rays, f32::INFINITY);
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
