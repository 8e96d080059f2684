//! What work costs: median wall times, thread pools of a chosen size, peak memory, and the
//! time one hit's normals take (chapter 7).
//! Timings are figures for benchmarks and chapters, never pass/fail tests.

use crate::error::{Error, Result};
use crate::geometry::mesh::Mesh;
use crate::render::surface_point::{hit_position, normals_at, ShadingNormals};
use crate::trace::triangle::TriangleHit;
use std::hint::black_box;
use std::sync::{mpsc, Mutex};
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
    Threads::new().run(threads, f)
}

/// Thread pools of any size made in turn on the same OS threads: worker k of every pool is
/// thread k. A bench that times one thread, then all, in pools of fresh threads reports the
/// allocator's high-water mark, not its own: glibc keeps freed memory in the arena of the
/// thread that allocated it, and a fresh thread takes a fresh arena (the peaks either way:
/// see the performance notes (book/src/performance.md, "What the code's comments measured")). Embree's side runs on one pool throughout.
pub struct Threads {
    /// Per thread, where its next pool's worker is sent; dropping it ends the thread.
    workers: Mutex<Vec<mpsc::Sender<rayon::ThreadBuilder>>>,
}

impl Default for Threads {
    fn default() -> Threads {
        Threads::new()
    }
}

impl Threads {
    /// No threads yet: each starts when a pool first needs it.
    pub fn new() -> Threads {
        Threads {
            workers: Mutex::new(Vec::new()),
        }
    }

    /// Runs `f` on worker 0 of a pool of `threads` of these threads (0 = all cores), so the
    /// work's own allocations always come from the same thread. Not from inside another
    /// `run` of the same `Threads`: its worker 0 would wait for itself.
    pub fn run<T: Send>(&self, threads: usize, f: impl FnOnce() -> T + Send) -> Result<T> {
        let cannot =
            |e: &dyn std::fmt::Display| Error::new(format!("cannot start {threads} threads: {e}"));
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .spawn_handler(|worker| {
                let mut workers = self.workers.lock().unwrap_or_else(|e| e.into_inner());
                while workers.len() <= worker.index() {
                    let (send, receive) = mpsc::channel::<rayon::ThreadBuilder>();
                    std::thread::Builder::new()
                        .name(format!("smoothray-worker-{}", workers.len()))
                        .spawn(move || receive.iter().for_each(rayon::ThreadBuilder::run))?;
                    workers.push(send);
                }
                workers[worker.index()]
                    .send(worker)
                    .map_err(|_| std::io::Error::other("a worker thread has ended"))
            })
            .build()
            .map_err(|e| cannot(&e))?;
        // A broadcast runs on every worker; only worker 0 does the work, the others steal
        // from it as usual.
        let f = Mutex::new(Some(f));
        let mut answers = pool.broadcast(|worker| match worker.index() {
            0 => f
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .take()
                .map(|f| f()),
            _ => None,
        });
        answers
            .swap_remove(0)
            .ok_or_else(|| cannot(&"worker 0 did not run"))
    }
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
/// (one thread, `batches` of about 10⁵ evaluations, each long against the clock's resolution).
/// Chapter 7 times every point of its sweep, as many batches as renders.
pub fn ns_per_normal(mesh: &Mesh, normals: &ShadingNormals, batches: usize) -> f64 {
    let hits = sample_hits(mesh, 4096);
    let rounds = (100_000 / hits.len()).max(1);
    let (per_batch, _) = median_time(batches, || {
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
pub fn sample_hits(mesh: &Mesh, most: usize) -> Vec<(TriangleHit, glam::Vec3)> {
    let step = (mesh.triangles.len() / most.max(1)).max(1);
    (0..mesh.triangles.len())
        .step_by(step)
        .map(|t| {
            let hit = TriangleHit {
                triangle: t as u32,
                t: 1.0,
                barycentric: [0.2, 0.3, 0.5],
            };
            (hit, hit_position(mesh.corners(t), &hit))
        })
        .collect()
}
