//! The tree the BVH build makes: the same node for node on any thread count, as good as
//! measured (its SAH cost, the nodes a ray visits, its bytes), and leaves split to fit.

use super::cpu_has_avx2;
use smoothray::chapters::ch08_acceleration::mesh_with_triangles;
use smoothray::geometry::shapes::bench_torus;
use smoothray::measure::cost::with_threads;
use smoothray::trace::bvh::Bvh;

/// The build is deterministic: the same tree, node for node and slot for slot, on 1 thread
/// or 2 (the mesh is large enough for the parallel build and binning to run).
#[test]
fn the_bvh_is_the_same_for_any_thread_count() {
    let mesh = bench_torus(80_000).unwrap();
    let build = || Bvh::build(&mesh.positions, &mesh.triangles);
    let one = with_threads(1, build).unwrap();
    let two = with_threads(2, build).unwrap();
    assert!(one == two, "the trees built on 1 and 2 threads differ");
    assert!(one.stats().interior_nodes > 10_000);
}

/// The tree's quality, measured on fixed meshes: its SAH cost and the nodes a primary ray
/// visits, four-wide and (where the CPU has AVX2) eight-wide, and the eight-wide nodes' bytes.
/// A worse build (a cost that counts the wrong side, bins that split badly, a greedy
/// eight-wide collapse) still finds every hit, so only these figures catch it. The bounds are
/// the measured values plus 2%.
#[test]
fn the_bvh_is_as_good_as_measured() {
    // Measured: torus SAH 110.228 (binary tree, 4 per traversal step, leaves costed in
    // whole blocks), 5.429 four-wide nodes and leaves per ray; eight-wide (collapsed by the
    // SAH plan) 3.937 per ray and 9.357 bytes per triangle for its nodes. Teapot 78.400,
    // 3.312; 2.486, 9.504.
    let cases = [
        ("bench-torus", 20_000, 110.228, 5.429, 3.937, 9.357),
        ("teapot", 8_000, 78.400, 3.312, 2.486, 9.504),
    ]
    .map(|(name, n, sah, visits, visits8, bytes8)| {
        (
            name,
            n,
            sah * 1.02,
            visits * 1.02,
            visits8 * 1.02,
            bytes8 * 1.02,
        )
    });
    for (name, triangles, max_sah, max_visits, max_visits8, max_bytes8) in cases {
        let (mesh, eye) = mesh_with_triangles(name, triangles).unwrap();
        let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
        let stats = bvh.stats();
        let (w, h) = (64, 48);
        let visits: usize = (0..w * h)
            .map(|p| bvh.nodes_visited(&eye.ray(p % w, p / w, w, h)))
            .sum();
        let per_ray = visits as f64 / (w * h) as f64;
        eprintln!("{name}: {stats:?}, {per_ray:.3} nodes per ray");
        let eight: Option<usize> = (0..w * h)
            .map(|p| bvh.eight_wide_nodes_visited(&eye.ray(p % w, p / w, w, h)))
            .sum();
        assert_eq!(
            eight.is_some(),
            cpu_has_avx2(),
            "{name}: the eight-wide walk ran where the CPU has AVX2, and only there"
        );
        if eight.is_none() {
            eprintln!("SKIPPED: {name}: eight-wide bounds (this CPU has no AVX2)");
        }
        if let Some(eight) = eight {
            let per_ray = eight as f64 / (w * h) as f64;
            let four_wide = bvh.clone().four_wide_only().memory_bytes();
            let extra = (bvh.memory_bytes() - four_wide) as f64 / triangles as f64;
            eprintln!(
                "{name}: {per_ray:.3} eight-wide nodes per ray, {extra:.3} bytes more per triangle"
            );
            assert!(
                per_ray <= max_visits8,
                "{name}: {per_ray} eight-wide nodes per ray"
            );
            assert!(
                extra <= max_bytes8,
                "{name}: {extra} bytes more per triangle"
            );
        }
        assert!(
            stats.sah_cost <= max_sah,
            "{name}: SAH cost {}",
            stats.sah_cost
        );
        assert!(per_ray <= max_visits, "{name}: {per_ray} nodes per ray");
        assert!(stats.max_depth < 60, "{name}: depth {}", stats.max_depth);
    }
}

/// Leaves too large for a node's count (only the build's depth limit makes them) are split
/// in four until they fit. Forcing the split on every leaf of more than one triangle must
/// find the same hits, single rays, packets and hit counts alike, in a larger tree.
#[test]
fn leaves_split_to_fit_find_the_same_hits() {
    let (mesh, eye) = mesh_with_triangles("bench-torus", 20_000).unwrap();
    let whole = Bvh::build(&mesh.positions, &mesh.triangles);
    let split = Bvh::build_with_leaf_size(&mesh.positions, &mesh.triangles, 1);
    assert!(
        split.memory_bytes() > whole.memory_bytes(),
        "no leaf was split: {} bytes against {}",
        split.memory_bytes(),
        whole.memory_bytes()
    );
    let (w, h) = (48, 36);
    for y in (0..h).step_by(2) {
        for x in (0..w).step_by(2) {
            let rays = [0, 1, 2, 3].map(|k| eye.ray(x + k % 2, y + k / 2, w, h));
            let single = rays.each_ref().map(|r| whole.intersect(r, f32::INFINITY));
            assert_eq!(
                rays.each_ref().map(|r| split.intersect(r, f32::INFINITY)),
                single
            );
            assert_eq!(
                split.intersect_rows(std::array::from_ref(&rays), f32::INFINITY)[0],
                single
            );
            for r in &rays {
                assert_eq!(split.count_hits(r), whole.count_hits(r));
            }
        }
    }
}
