//! Chapter 8's benchmark is Embree's: the meshes have its triangle counts, the camera its rays
//! bit for bit, and its figures are the same on one thread or two (each pool of threads runs
//! its work on the same thread).

use smoothray::chapters::ch08_acceleration::{trace_primary, Eye};
use smoothray::geometry::shapes::{bench_sphere, bench_torus};
use smoothray::measure::cost::{with_threads, Threads};
use smoothray::trace::bvh::Bvh;

#[test]
fn bench_meshes_have_the_anchor_triangle_counts() {
    // nv = round(sqrt(N / 4)), nu = 2 nv, 2 nu nv triangles: N = 10^6 gives exactly 10^6.
    assert_eq!(bench_torus(1_000_000).unwrap().triangles.len(), 1_000_000);
    assert_eq!(bench_torus(100).unwrap().triangles.len(), 100);
    // stacks 50, slices 100: 2 · 100 · 49.
    let sphere = bench_sphere(10_000).unwrap();
    assert_eq!(sphere.triangles.len(), 9_800);
    assert_eq!(sphere.dropped_degenerate, 0);
    let b = sphere.bounds();
    assert!((b.max.y - 1.2).abs() < 1e-6 && (b.min.y + 1.2).abs() < 1e-6);
}

/// The bench camera's rays are the Embree benchmark's, bit for bit: its C code computes the
/// tangent in double and rounds it to float, then each direction in float as written here.
#[test]
fn the_bench_camera_is_the_benchmarks_camera() {
    // The benchmark's own arithmetic (its PI_D is the f64 nearest π, as std's PI is):
    // `(float)tan(45.0 * 0.5 * PI_D / 180.0)`, then each ray in float.
    let tan_half = (45.0f64 * 0.5 * std::f64::consts::PI / 180.0).tan() as f32;
    for (w, h) in [(64u32, 48u32), (1024, 768), (7, 3)] {
        let aspect = w as f32 / h as f32;
        for y in (0..h).step_by((h / 16).max(1) as usize) {
            for x in (0..w).step_by((w / 16).max(1) as usize) {
                let px = ((x as f32 + 0.5) / w as f32 * 2.0 - 1.0) * aspect * tan_half;
                let py = (1.0 - (y as f32 + 0.5) / h as f32 * 2.0) * tan_half;
                let inv = 1.0 / (px * px + py * py + 1.0).sqrt();
                let ray = Eye::Bench.ray(x, y, w, h);
                assert_eq!(ray.origin.to_array(), [0.0, 0.0, 4.0]);
                assert_eq!(
                    ray.direction.to_array().map(f32::to_bits),
                    [px * inv, py * inv, -inv].map(f32::to_bits),
                    "pixel ({x}, {y}) of {w}x{h}"
                );
            }
        }
    }
}

#[test]
fn the_checksum_is_the_same_on_one_thread_or_two() {
    let mesh = bench_torus(20_000).unwrap();
    let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
    let one = with_threads(1, || trace_primary(&bvh, &Eye::Bench, 128, 96)).unwrap();
    let two = with_threads(2, || trace_primary(&bvh, &Eye::Bench, 128, 96)).unwrap();
    assert_eq!(one, two);
    // The torus, tilted 30°, covers about a third of the view.
    assert!(
        (0.2..0.5).contains(&one.hit_fraction()),
        "{}",
        one.hit_fraction()
    );
}

/// `Threads` makes each pool on the same OS threads and runs the work on worker 0, so that
/// chapter 8's one-thread and all-thread measurements allocate from one thread's arena (with
/// fresh threads per pool its peak at 10⁶ triangles was 148-195 MB, now 148-149). The work
/// still sees its pool.
#[test]
fn every_pool_of_threads_runs_its_work_on_the_same_thread() {
    let threads = Threads::new();
    let on = |n| {
        threads
            .run(n, || {
                (std::thread::current().id(), rayon::current_num_threads())
            })
            .unwrap()
    };
    let (first, _) = on(1);
    assert_ne!(
        first,
        std::thread::current().id(),
        "not on the caller's thread"
    );
    for round in 0..6 {
        for n in [1, 2, 3] {
            assert_eq!(on(n), (first, n), "a pool of {n} threads, round {round}");
        }
    }
    // The work's own parallel jobs run on its pool's other threads too.
    let seen = threads
        .run(2, || {
            let ids = std::sync::Mutex::new(std::collections::HashSet::new());
            rayon::broadcast(|_| ids.lock().unwrap().insert(std::thread::current().id()));
            ids.into_inner().unwrap().len()
        })
        .unwrap();
    assert_eq!(seen, 2);
}
