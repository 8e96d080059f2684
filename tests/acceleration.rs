//! Chapter 8: the benchmark meshes are Embree's, and the BVH finds what brute force finds.

use smoothray::bvh::Bvh;
use smoothray::chapters::ch08_acceleration::{
    mesh_with_triangles, trace_primary, trace_primary_brute_force, with_threads, Eye,
};
use smoothray::shapes::{bench_sphere, bench_torus};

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

#[test]
fn the_bvh_agrees_with_brute_force_on_every_pixel() {
    for name in ["bench-torus", "bench-sphere", "teapot"] {
        let (mesh, eye) = mesh_with_triangles(name, 3_000).unwrap();
        let (w, h) = (48, 36);
        let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
        let brute = trace_primary_brute_force(&mesh, &eye, w, h, 1);
        let mut hits = 0;
        for (p, slow) in brute.iter().enumerate() {
            let ray = eye.ray(p as u32 % w, p as u32 / w, w, h);
            let fast = bvh.intersect(&ray, f32::INFINITY).map(|x| x.hit.t);
            assert_eq!(fast, slow.map(|s| s.1), "{name}, pixel {p}");
            hits += fast.is_some() as usize;
        }
        assert!(hits > 100 && hits < (w * h) as usize, "{name}: {hits} hits");
        let sum = trace_primary(&bvh, &eye, w, h);
        assert_eq!(sum.hits as usize, hits);
    }
}

#[test]
fn the_bench_camera_uses_the_benchmarks_tangent() {
    use smoothray::chapters::ch08_acceleration::BENCH_TAN_HALF_FOV;
    assert_eq!(
        BENCH_TAN_HALF_FOV,
        (45.0f64 * 0.5).to_radians().tan() as f32
    );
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

#[test]
fn the_bvh_is_the_same_for_any_thread_count() {
    let mesh = bench_torus(50_000).unwrap();
    let build = || Bvh::build(&mesh.positions, &mesh.triangles).memory_bytes();
    let a = with_threads(1, build).unwrap();
    let b = with_threads(2, build).unwrap();
    assert_eq!(a, b);
    let sum = |threads| {
        with_threads(threads, || {
            let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
            trace_primary(&bvh, &Eye::Bench, 64, 48)
        })
        .unwrap()
    };
    assert_eq!(sum(1), sum(2));
}
