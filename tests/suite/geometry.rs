//! Analytic tests: cross products, intersection, barycentrics, the teapot's patches, welding.
//!
//! Here the triangle: the cross product's winding and length, rays that hit and miss it (one
//! by one, and through the BVH against brute force), barycentrics, offset origins, the
//! four-wide test and the f64 re-check of an edge (this file's saved proptest cases are filed
//! under its name). One part a file besides:
//!
//! - `teapot.rs`: the teapot's patches and mesh (limit area, extents, poles, outward faces,
//!   welded seams, exact normals, quarters and bounds of its patches);
//! - `shapes.rs`: the procedural shapes, closed and outward, with their exact normals.

mod shapes;
mod teapot;

use glam::{Vec3, Vec4};
use proptest::prelude::*;
use smoothray::geometry::mesh::Mesh;
use smoothray::geometry::normals::{face_normal, face_normal_written_out};
use smoothray::geometry::teapot::teapot;
use smoothray::trace::bvh::Bvh;
use smoothray::trace::ray::{offset_ray_origin, Ray};
use smoothray::trace::triangle::TriangleTest;
use smoothray::trace::triangle::{
    intersect_moller_trumbore, intersect_watertight, intersect_watertight4, WatertightRay,
};

#[test]
fn cross_product_follows_the_winding_and_measures_twice_the_area() {
    let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
    assert_eq!(
        face_normal(a, b, c),
        Vec3::Z,
        "counter-clockwise in xy points to +z"
    );
    assert_eq!(
        face_normal(a, c, b),
        -Vec3::Z,
        "the other winding points to -z"
    );
    let n = face_normal(
        Vec3::ZERO,
        Vec3::new(3.0, 0.0, 0.0),
        Vec3::new(0.0, 4.0, 0.0),
    );
    assert_eq!(n.length(), 12.0, "|cross| = 2 x area of the 3-4-5 triangle");
}

fn finite_point() -> impl Strategy<Value = Vec3> {
    (-100.0f32..100.0, -100.0f32..100.0, -100.0f32..100.0).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

proptest! {
    #[test]
    fn written_out_cross_product_is_glams(a in finite_point(), b in finite_point(), c in finite_point()) {
        prop_assert_eq!(face_normal(a, b, c), face_normal_written_out(a, b, c));
    }

    /// A ray aimed at a random interior point hits it: barycentrics sum to 1 and rebuild it.
    #[test]
    fn barycentrics_rebuild_the_hit_point(
        a in finite_point(), b in finite_point(), c in finite_point(),
        w in (0.01f32..1.0, 0.01f32..1.0, 0.01f32..1.0), origin in finite_point(),
    ) {
        let area = face_normal(a, b, c).length();
        let longest = (b - a).length().max((c - a).length()).max((c - b).length());
        prop_assume!(area > 1e-2 * longest * longest); // not a needle
        let s = w.0 + w.1 + w.2;
        let target = (a * w.0 + b * w.1 + c * w.2) / s;
        let dir = target - origin;
        prop_assume!(dir.length() > 1.0);
        let n = face_normal(a, b, c).normalize();
        prop_assume!(n.dot(dir.normalize()).abs() > 0.05); // not grazing
        let ray = Ray::new(origin, dir);
        for hit in [
            intersect_watertight(&WatertightRay::new(&ray), 0, a, b, c, f32::INFINITY),
            intersect_moller_trumbore(&ray, 0, a, b, c, f32::INFINITY),
        ] {
            let hit = hit.expect("the ray aims inside the triangle");
            prop_assert!((hit.barycentric[0] + hit.barycentric[1] + hit.barycentric[2] - 1.0).abs() < 1e-4);
            let p = a * hit.barycentric[0] + b * hit.barycentric[1] + c * hit.barycentric[2];
            prop_assert!((p - target).length() < 1e-3 * (1.0 + target.length()), "{p} vs {target}");
            prop_assert!((hit.t - 1.0).abs() < 1e-3, "t = {}", hit.t);
        }
    }
}

#[test]
fn a_ray_off_the_triangle_misses() {
    let ray = Ray::new(Vec3::new(2.0, 2.0, 1.0), -Vec3::Z);
    let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
    assert!(intersect_watertight(&WatertightRay::new(&ray), 0, a, b, c, f32::INFINITY).is_none());
    assert!(intersect_moller_trumbore(&ray, 0, a, b, c, f32::INFINITY).is_none());
    let behind = Ray::new(Vec3::new(0.2, 0.2, -1.0), -Vec3::Z);
    assert!(
        intersect_watertight(&WatertightRay::new(&behind), 0, a, b, c, f32::INFINITY).is_none()
    );
}

#[test]
fn the_bvh_finds_what_brute_force_finds() {
    let mesh = teapot(4).unwrap();
    let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
    let mut checked = 0;
    for i in 0..400 {
        let u = i as f32 / 400.0;
        let origin = Vec3::new(
            8.0 * (u * 37.0).sin(),
            1.5 + 3.0 * (u * 11.0).cos(),
            8.0 * (u * 37.0).cos(),
        );
        let target = Vec3::new(
            0.3 * (u * 5.0).sin(),
            1.5 + (u * 7.0).sin(),
            0.5 * (u * 3.0).cos(),
        );
        let ray = Ray::new(origin, (target - origin).normalize());
        let prepared = WatertightRay::new(&ray);
        let brute = (0..mesh.triangles.len())
            .filter_map(|t| {
                let [a, b, c] = mesh.corners(t);
                intersect_watertight(&prepared, 0, a, b, c, f32::INFINITY).map(|h| h.t)
            })
            .fold(f32::INFINITY, f32::min);
        let fast = bvh
            .intersect_with(&ray, f32::INFINITY, TriangleTest::Watertight)
            .map_or(f32::INFINITY, |h| h.t);
        assert_eq!(fast, brute, "ray {i}");
        checked += brute.is_finite() as usize;
    }
    assert!(
        checked > 100,
        "only {checked} rays hit: the test aims badly"
    );
}

#[test]
fn offset_origins_leave_the_surface_at_any_magnitude() {
    // A ray leaving a triangle from its own hit point must not hit the triangle again.
    for scale in [1e-3f32, 1.0, 1e3, 1e5] {
        let (a, b, c) = (
            Vec3::new(1.0, 0.0, 0.3) * scale,
            Vec3::new(0.0, 1.0, 0.2) * scale,
            Vec3::new(0.2, 0.1, 1.0) * scale,
        );
        let n = face_normal(a, b, c).normalize();
        for k in 0..50 {
            let (u, v) = ((k % 7) as f32 / 8.0 + 0.05, (k / 7) as f32 / 9.0 + 0.02);
            let p = a * (1.0 - u - v).max(0.0) + b * u + c * v;
            let dir = (n + Vec3::new(0.3, -0.2, 0.1) * (k as f32 / 50.0)).normalize();
            let ray = Ray::new(offset_ray_origin(p, n), dir);
            assert!(
                intersect_watertight(&WatertightRay::new(&ray), 0, a, b, c, f32::INFINITY)
                    .is_none(),
                "scale {scale}, sample {k}"
            );
        }
    }
}

/// Four triangles side by side, as the hierarchy's leaves hold them (lane j is triangle j).
fn corners4(triangles: &[[Vec3; 3]; 4]) -> [[Vec4; 3]; 3] {
    std::array::from_fn(|c| {
        std::array::from_fn(|axis| Vec4::from_array(triangles.map(|t| t[c][axis])))
    })
}

/// A point on a small integer grid: rays through such points meet vertices and edges
/// exactly, so edge functions of exactly zero (the f64 re-check) come up often.
fn grid_point() -> impl Strategy<Value = Vec3> {
    (-3i32..=3, -3i32..=3, -3i32..=3).prop_map(|(x, y, z)| Vec3::new(x as f32, y as f32, z as f32))
}

proptest! {
    /// The four-wide watertight test gives each lane the scalar test's answer, bit for bit:
    /// hit or miss, `t` and barycentrics, on edges and vertices too (grid points), with lanes
    /// shrunk by `t_max` and an empty lane (NaN corners) that never hits.
    #[test]
    fn the_four_wide_test_is_the_scalar_test_in_each_lane(
        points in proptest::collection::vec(grid_point(), 12),
        origin in grid_point(), target in grid_point(), t_max in prop_oneof![Just(f32::INFINITY), 0.5f32..2.0],
        empty in 0usize..5,
    ) {
        prop_assume!(target != origin);
        let ray = Ray::new(origin, target - origin);
        let prepared = WatertightRay::new(&ray);
        let mut triangles: [[Vec3; 3]; 4] = std::array::from_fn(|j| {
            [points[3 * j], points[3 * j + 1], points[3 * j + 2]]
        });
        if empty < 4 {
            triangles[empty] = [Vec3::NAN; 3];
        }
        let hits = intersect_watertight4(&prepared, &corners4(&triangles), t_max);
        for (j, [a, b, c]) in triangles.iter().enumerate() {
            let scalar = intersect_watertight(&prepared, 7, *a, *b, *c, t_max);
            let lane = (hits.mask & (1 << j) != 0).then(|| (hits.t[j], [0, 1, 2].map(|k| hits.barycentric[k][j])));
            let bits = |(t, b): (f32, [f32; 3])| (t.to_bits(), b.map(f32::to_bits));
            prop_assert_eq!(
                lane.map(bits),
                scalar.map(|h| bits((h.t, h.barycentric))),
                "lane {}", j
            );
        }
    }
}

/// A ray exactly along a shared edge whose f32 edge function rounds to exactly zero, though the
/// true value is not: both triangles would claim the ray. The f64 re-check gives the edge
/// function its true sign in each, so exactly one triangle is hit.
#[test]
fn an_edge_function_that_rounds_to_zero_is_decided_once() {
    // Projected on the ray's plane (the ray runs along +z through x = y = 0), the shared edge
    // runs from B to C through the origin: C·x·B·y = −(1 + 2⁻¹¹ + 2⁻²⁴) rounds (ties to even) to
    // −(1 + 2⁻¹¹) = C·y·B·x, so the f32 edge function is 0; in f64 it is −2⁻²⁴.
    let e12 = 2f32.powi(-12);
    let b = Vec3::new(1.0, 1.0 + e12, 0.0);
    let c = Vec3::new(-(1.0 + e12), -(1.0 + 2.0 * e12), 0.0);
    assert_eq!(
        c.x * b.y - c.y * b.x,
        0.0,
        "the f32 edge function must round to zero"
    );
    assert_ne!(
        c.x as f64 * b.y as f64 - c.y as f64 * b.x as f64,
        0.0,
        "but not in f64"
    );
    let (above, below) = (Vec3::new(-1.0, 1.0, 0.0), Vec3::new(1.0, -1.0, 0.0));
    let mesh = Mesh::new("edge", vec![above, b, c, below], vec![[0, 1, 2], [3, 2, 1]]).unwrap();
    let ray = Ray::new(Vec3::new(0.0, 0.0, -1.0), Vec3::Z);
    let prepared = WatertightRay::new(&ray);
    let hits: Vec<u32> = (0..2u32)
        .filter(|&t| {
            let [p0, p1, p2] = mesh.corners(t as usize);
            intersect_watertight(&prepared, t, p0, p1, p2, f32::INFINITY).is_some()
        })
        .collect();
    assert_eq!(hits.len(), 1, "triangles hit: {hits:?}");
    let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
    assert_eq!(bvh.count_hits(&ray), 1);
}
