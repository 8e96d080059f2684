//! Every walk of the BVH finds what brute force and single rays find: the four- and eight-wide
//! walks, packets of 4 and of 16 rays, shadow rays, and a tree deeper than the short stack.

use super::cpu_has_avx2;
use smoothray::chapters::ch08_acceleration::{
    mesh_with_triangles, trace_primary, trace_primary_brute_force,
};
use smoothray::trace::bvh::Bvh;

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
            let fast = bvh.intersect(&ray, f32::INFINITY).map(|x| x.t);
            assert_eq!(fast, slow.map(|s| s.1), "{name}, pixel {p}");
            hits += fast.is_some() as usize;
        }
        assert!(hits > 100 && hits < (w * h) as usize, "{name}: {hits} hits");
        let sum = trace_primary(&bvh, &eye, w, h);
        assert_eq!(sum.hits as usize, hits);
    }
}

/// The coherent path finds exactly what single rays find: every 2 × 2 block of primary rays
/// on the bench meshes and the teapot, bit for bit, and mixed rays that cannot share a walk
/// (fallen back to one by one). The checksum over a whole image agrees too.
#[test]
fn four_ray_packets_find_the_single_rays_hits() {
    use smoothray::chapters::ch08_acceleration::trace_primary_packets;
    use smoothray::trace::ray::Ray;
    for name in ["bench-torus", "bench-sphere", "teapot"] {
        let (mesh, eye) = mesh_with_triangles(name, 20_000).unwrap();
        let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
        let (w, h) = (64, 48);
        let mut hits = 0;
        for y in (0..h).step_by(2) {
            for x in (0..w).step_by(2) {
                let rays = [0, 1, 2, 3].map(|k| eye.ray(x + k % 2, y + k / 2, w, h));
                let single = rays.each_ref().map(|r| bvh.intersect(r, f32::INFINITY));
                assert_eq!(
                    bvh.intersect_rows(std::array::from_ref(&rays), f32::INFINITY)[0],
                    single,
                    "{name} ({x}, {y})"
                );
                hits += single.iter().flatten().count();
            }
        }
        assert!(hits > 100, "{name}: {hits} hits");
        assert_eq!(
            trace_primary_packets(&bvh, &eye, 50, 37),
            trace_primary(&bvh, &eye, 50, 37),
            "{name}: odd image sizes leave partial blocks"
        );
    }
    let (mesh, _) = mesh_with_triangles("bench-torus", 5_000).unwrap();
    let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
    let toward = |d: glam::Vec3| Ray::new(glam::Vec3::new(0.0, 0.0, 4.0) - d * 4.0, d.normalize());
    let mixed = [
        toward(glam::Vec3::new(0.1, 0.2, -1.0)),
        toward(glam::Vec3::new(-0.3, 0.1, -1.0)),
        toward(glam::Vec3::new(0.0, 0.0, -1.0)),
        toward(glam::Vec3::new(0.2, -0.4, -1.0)),
    ];
    let single = mixed.each_ref().map(|r| bvh.intersect(r, 10.0));
    assert_eq!(
        bvh.intersect_rows(std::array::from_ref(&mixed), 10.0)[0],
        single
    );
}

/// Single rays walk the eight-wide tree where the CPU has AVX2, the four-wide one elsewhere.
/// Both take children in the binary tree's order and test the same blocks, so they report the
/// same hit, bit for bit and ties included: primary rays, rays from anywhere in every octant,
/// and rays aimed at vertices (where several triangles meet at one distance), as nearest hits,
/// Möller–Trumbore hits, hits that skip a triangle, and shadow rays.
#[test]
fn the_eight_wide_walk_finds_the_four_wide_walks_hits() {
    use glam::Vec3;
    use smoothray::trace::ray::Ray;
    use smoothray::trace::triangle::TriangleTest;
    let mut uniform = uniform_from(0x9e37_79b9);
    for name in ["bench-torus", "bench-sphere", "teapot"] {
        let (mesh, eye) = mesh_with_triangles(name, 20_000).unwrap();
        let eight = Bvh::build(&mesh.positions, &mesh.triangles);
        let four = eight.clone().four_wide_only();
        let (w, h) = (64, 48);
        let mut rays: Vec<Ray> = (0..w * h).map(|p| eye.ray(p % w, p / w, w, h)).collect();
        let mut from_anywhere = || Vec3::new(uniform(), uniform(), uniform()) * 8.0;
        for _ in 0..3000 {
            let (origin, aim) = (from_anywhere(), from_anywhere() * 0.2);
            rays.push(Ray::new(origin, aim - origin));
        }
        for v in mesh.positions.iter().step_by(7) {
            let origin = from_anywhere();
            rays.push(Ray::new(origin, *v - origin));
        }
        let ran = eight.eight_wide_nodes_visited(&rays[0]).is_some();
        assert_eq!(
            ran,
            cpu_has_avx2(),
            "{name}: the eight-wide walk ran where the CPU has AVX2, and only there"
        );
        if !ran {
            eprintln!(
                "SKIPPED: {name}: no eight-wide walk (this CPU has no AVX2), nothing to compare"
            );
            continue;
        }
        let mut hits = 0;
        for r in &rays {
            let hit = four.intersect(r, f32::INFINITY);
            assert_eq!(eight.intersect(r, f32::INFINITY), hit, "{name}: {r:?}");
            assert_eq!(
                eight.intersect_with(r, f32::INFINITY, TriangleTest::MollerTrumbore),
                four.intersect_with(r, f32::INFINITY, TriangleTest::MollerTrumbore),
                "{name}: {r:?}"
            );
            let Some(hit) = hit else { continue };
            hits += 1;
            assert_eq!(
                eight.intersect_excluding(r, f32::INFINITY, hit.triangle),
                four.intersect_excluding(r, f32::INFINITY, hit.triangle),
                "{name}: {r:?}"
            );
            for t_max in [hit.t, hit.t * 1.0001, f32::INFINITY] {
                assert_eq!(
                    eight.occluded(r, t_max),
                    four.occluded(r, t_max),
                    "{name}: {r:?}"
                );
            }
        }

        assert!(hits > rays.len() / 4, "{name}: {hits} hits");
    }
}

/// Sixteen rays with different origins and directions (a tile of secondary rays, say) walk
/// the tree together on interval bounds and still find exactly the single rays' hits, and as
/// shadow rays (each its own distance, some left out) the single rays' answers. The bounds
/// must cover every ray's own slab distances: dropping the spread of the origins (or of the
/// directions) culls boxes some ray enters, and the hits differ.
#[test]
fn sixteen_ray_packets_with_spread_origins_find_the_single_rays_hits_and_shadows() {
    use glam::Vec3;
    use smoothray::trace::ray::Ray;
    let (mesh, _) = mesh_with_triangles("bench-torus", 20_000).unwrap();
    let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
    let mut uniform = uniform_from(0x2545_f491);
    let (mut packets, mut hits, mut blocked) = (0, 0, 0);
    for spread in [0.0, 0.01, 0.1, 0.5] {
        for _ in 0..200 {
            let centre = Vec3::new(uniform(), uniform(), 4.0) * Vec3::new(2.0, 2.0, 1.0);
            let aim = Vec3::new(uniform(), uniform(), uniform() * 0.4) * 1.5 - centre;
            let rays: [[Ray; 4]; 4] = std::array::from_fn(|_| {
                std::array::from_fn(|_| {
                    let jitter = Vec3::new(uniform(), uniform(), uniform()) * spread;
                    let turn = Vec3::new(uniform(), uniform(), uniform()) * 0.1;
                    Ray::new(centre + jitter, aim + turn * aim.length())
                })
            });
            let t_max = if uniform() > 0.0 { f32::INFINITY } else { 4.0 };
            let single = rays.map(|row| row.map(|r| bvh.intersect(&r, t_max)));
            assert_eq!(
                bvh.intersect_rows(&rays, t_max),
                single,
                "spread {spread}, centre {centre}, aim {aim}"
            );
            // The same rays as shadow rays, each with its own distance, some not traced.
            let distances = rays.map(|row| row.map(|_| 2.0 + 4.0 * (uniform() + 0.5)));
            let active = [0, 1, 2, 3].map(|_| ((uniform() + 0.5) * 16.0) as u32 & 15);
            let occluded: [u32; 4] = std::array::from_fn(|g| {
                (0..4)
                    .filter(|&r| active[g] & (1 << r) != 0)
                    .filter(|&r| bvh.occluded(&rays[g][r], distances[g][r]))
                    .fold(0, |mask, r| mask | 1 << r)
            });
            assert_eq!(
                bvh.occluded_rows(&rays, &distances, active),
                occluded,
                "shadow rays: spread {spread}, centre {centre}, aim {aim}, active {active:?}"
            );
            packets += 1;
            blocked += occluded
                .iter()
                .map(|m| m.count_ones() as usize)
                .sum::<usize>();
            hits += single.as_flattened().iter().flatten().count();
        }
    }
    assert!(hits > packets * 4, "{hits} hits in {packets} packets");
    assert!(
        blocked > packets,
        "{blocked} shadow rays blocked in {packets} packets"
    );
}

/// A tree deeper than the short stack holds walks with the deepest one and finds what brute
/// force finds. Nested triangles, each 15% larger than the last and a step farther from the
/// camera, all meeting at one corner: every SAH split peels the largest few off, so the
/// tree is a chain of about twenty wide levels, and a ray near the corner walks all of it.
#[test]
fn a_deep_tree_finds_what_brute_force_finds() {
    use glam::Vec3;
    use smoothray::trace::ray::Ray;
    use smoothray::trace::triangle::{intersect_watertight, WatertightRay};
    let size = |k: usize| 1e-18 * 1.15f32.powi(k as i32);
    let (mut positions, mut triangles) = (Vec::new(), Vec::new());
    for k in 0..580 {
        let (s, z) = (size(k), -(k as f32));
        let i = positions.len() as u32;
        positions.extend([
            Vec3::new(0.0, 0.0, z),
            Vec3::new(s, 0.0, z),
            Vec3::new(0.0, s, z),
        ]);
        triangles.push([i, i + 1, i + 2]);
    }
    let bvh = Bvh::build(&positions, &triangles);
    // The short stack holds twelve levels; the eight-wide walk's stack nine eight-wide levels,
    // fewer than this tree has, so single rays walk it four-wide.
    assert!(bvh.levels() > 16, "{} levels", bvh.levels());
    let corner = Ray::new(Vec3::new(0.0, 0.0, 1.0), Vec3::new(1e-3, 1e-3, -1.0));
    assert_eq!(bvh.eight_wide_nodes_visited(&corner), None);
    let nearest = |ray: &Ray| {
        let prepared = WatertightRay::new(ray);
        let mut best: Option<(u32, f32)> = None;
        for (id, t) in triangles.iter().enumerate() {
            let [a, b, c] = t.map(|v| positions[v as usize]);
            let t_max = best.map_or(f32::INFINITY, |b| b.1);
            if let Some(hit) = intersect_watertight(&prepared, id as u32, a, b, c, t_max) {
                best = Some((hit.triangle, hit.t));
            }
        }
        best
    };
    let mut hits = 0;
    for j in (0..560).step_by(20) {
        let s = size(j);
        // Sixteen rays around the corner at this scale, leaning a little on x and y.
        let rays: [[Ray; 4]; 4] = std::array::from_fn(|row| {
            std::array::from_fn(|col| {
                let origin = Vec3::new(0.1 + 0.05 * col as f32, 0.1 + 0.05 * row as f32, 0.0) * s;
                let lean = Vec3::new(1e-4 * s, 2e-4 * s, -1.0).normalize();
                Ray::new(origin + Vec3::Z, lean)
            })
        });
        let packet = bvh.intersect_rows(&rays, f32::INFINITY);
        for (row, found) in rays.iter().zip(&packet) {
            for (ray, from_packet) in row.iter().zip(found) {
                let single = bvh.intersect(ray, f32::INFINITY).map(|h| (h.triangle, h.t));
                assert_eq!(single, nearest(ray), "scale {j}");
                assert_eq!(from_packet.map(|h| (h.triangle, h.t)), single, "scale {j}");
                hits += single.is_some() as usize;
            }
        }
    }
    assert!(hits > 300, "{hits} of {} rays hit", 28 * 16);
}

/// A small deterministic generator of numbers in [-0.5, 0.5] (xorshift): the same rays on
/// every run.
fn uniform_from(seed: u32) -> impl FnMut() -> f32 {
    let mut state = seed;
    move || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        state as f32 / u32::MAX as f32 - 0.5
    }
}

/// Tiles of camera rays traced as packets (their hits in one walk, their shadow rays toward
/// each light in one more) light every pixel exactly as rays traced one by one do, with one,
/// three and five lights (five is past what a tile packs: made where used), each light
/// somewhere else, so a shadow ray sent toward the wrong light, or blocked for the wrong one,
/// changes a colour.
#[test]
fn packet_shadows_light_each_pixel_as_single_rays_do() {
    use glam::Vec3;
    use smoothray::geometry::normals::Weighting;
    use smoothray::geometry::teapot::teapot;
    use smoothray::render::scene::{Light, Scene};
    use smoothray::render::surface_point::Interpolation;
    use smoothray::trace::ray::Ray;
    let base = Scene::smooth(
        teapot(8).unwrap(),
        Weighting::Area,
        None,
        Interpolation::Barycentric,
    );
    let places = [
        Vec3::new(-6.0, 8.0, 5.0),
        Vec3::new(7.0, 2.0, 3.0),
        Vec3::new(0.5, 3.0, -7.0),
        Vec3::new(-4.0, 0.6, 2.0),
        Vec3::new(2.0, 9.0, -1.0),
    ];
    let (w, h) = (48u32, 36u32);
    for lights in [1, 3, 5] {
        let scene = Scene {
            lights: places[..lights]
                .iter()
                .enumerate()
                .map(|(k, &position)| Light {
                    position,
                    intensity: Vec3::new(0.2 + 0.15 * k as f32, 0.5, 0.7 - 0.1 * k as f32),
                })
                .collect(),
            ..base.clone()
        };
        let mut differing = 0;
        for ty in (0..h).step_by(4) {
            for tx in (0..w).step_by(4) {
                let ray = |x: u32, y: u32| scene.camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
                let rows: [[Ray; 4]; 4] = std::array::from_fn(|g| {
                    std::array::from_fn(|r| ray(tx + r as u32, ty + g as u32))
                });
                let tiled = scene.trace_rows(&rows);
                for g in 0..4 {
                    for r in 0..4 {
                        differing += (tiled[g][r] != scene.trace(&rows[g][r])) as usize;
                    }
                }
            }
        }
        assert_eq!(differing, 0, "{lights} lights: {differing} pixels differ");
    }
}
