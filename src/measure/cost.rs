//! What work costs: median wall times, thread pools of a chosen size, peak memory, and the
//! time one hit's normals take (chapter 7).
//! Timings are figures for benchmarks and chapters, never pass/fail tests.

use crate::error::{Error, Result};
use crate::geometry::mesh::Mesh;
use crate::render::surface_point::{hit_position, normals_at, ShadingNormals};
use crate::trace::triangle::Hit;
use std::hint::black_box;
use std::time::Instant;

/// The median of `reps` timings of `f` (at least one), in seconds, with the last result.
pub fn median_time<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, T) {
    let mut times = Vec::with_capacity(reps.max(1));
    let mut last = None;
    for _ in 0..reps.max(1) {
        // The previous result goes before the next is made: two hierarchies alive at once
        // would double the peak memory chapter 8 reports.
        drop(last.take());
        let start = Instant::now();
        last = Some(f());
        times.push(start.elapsed().as_secs_f64());
    }
    (median(&mut times), last.expect("at least one run"))
}

/// The median of `values` (the upper one of an even count); sorts them.
pub fn median(values: &mut [f64]) -> f64 {
    values.sort_by(f64::total_cmp);
    values[values.len() / 2]
}

/// Milliseconds since `start`.
pub fn elapsed_ms(start: Instant) -> f64 {
    start.elapsed().as_secs_f64() * 1e3
}

/// Runs `f` on a pool of `threads` threads (0 = all cores).
pub fn with_threads<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> Result<T> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| Error::new(format!("cannot start {threads} threads: {e}")))?;
    Ok(pool.install(f))
}

/// The process's peak resident memory in bytes (Linux `VmHWM`), if known.
pub fn peak_memory_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// Median ns per evaluation of a hit's normals (the face's and the shading normal) over a
/// fixed interior point of up to 4096 triangles, as the criterion bench `normals` measures it
/// (one thread, 5 batches of about 10⁵ evaluations: 1-3 ms each, a thousand times the
/// clock's resolution; chapter 7 times some 120 points, and 2 × 10⁵ took 2.4 s of its 14).
pub fn ns_per_normal(mesh: &Mesh, normals: &ShadingNormals) -> f64 {
    let hits = sample_hits(mesh, 4096);
    let rounds = (100_000 / hits.len()).max(1);
    let (per_batch, _) = median_time(5, || {
        for _ in 0..rounds {
            let mut sum = glam::Vec3::ZERO;
            for (hit, p) in &hits {
                sum += normals_at(mesh, hit, *p, black_box(normals))[1];
            }
            black_box(sum);
        }
    });
    per_batch * 1e9 / (rounds * hits.len()) as f64
}

/// Hits at a fixed interior point (barycentrics 0.2, 0.3, 0.5) of up to `most` triangles spread
/// evenly over `mesh`, with their positions: what the normal timings evaluate.
pub fn sample_hits(mesh: &Mesh, most: usize) -> Vec<(Hit, glam::Vec3)> {
    let step = (mesh.triangles.len() / most.max(1)).max(1);
    (0..mesh.triangles.len())
        .step_by(step)
        .map(|t| {
            let hit = Hit {
                triangle: t as u32,
                t: 1.0,
                barycentric: [0.2, 0.3, 0.5],
            };
            (hit, hit_position(mesh.corners(t), &hit))
        })
        .collect()
}
