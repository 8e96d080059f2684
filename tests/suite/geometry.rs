//! Analytic tests: cross products, intersection, barycentrics, the teapot's patches, welding.

use glam::{Vec3, Vec4};
use proptest::prelude::*;
use smoothray::chapters::ch01_cross_product::inward_faces;
use smoothray::geometry::mesh::Mesh;
use smoothray::geometry::normals::{face_normal, face_normal_written_out};
use smoothray::geometry::shapes;
use smoothray::geometry::teapot::{teapot, teapot_patches};
use smoothray::trace::bvh::Bvh;
use smoothray::trace::ray::{offset_ray_origin, Ray};
use smoothray::trace::triangle::TriangleTest;
use smoothray::trace::triangle::{
    intersect_moller_trumbore, intersect_watertight, intersect_watertight4, WatertightRay,
};
use smoothray::trace::world::World;
use std::collections::HashMap;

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
fn the_teapot_has_32_patches_and_converges_to_its_limit_area() {
    assert_eq!(teapot_patches().len(), 32);
    let limit = teapot(1).unwrap().surface.exact_area().unwrap();
    let errors: Vec<f64> = [2, 4, 8, 16]
        .iter()
        .map(|&n| ((teapot(n).unwrap().surface_area() - limit) / limit).abs())
        .collect();
    assert!(
        errors[2] < 0.01,
        "tessellation 8 is {:.3}% off the limit area",
        errors[2] * 100.0
    );
    for k in 1..errors.len() {
        // Chordal error is second order: halving the step should cut it by about 4.
        assert!(
            errors[k] < errors[k - 1] / 3.0,
            "area error does not converge: {errors:?}"
        );
    }
}

#[test]
fn the_teapot_has_the_original_extents() {
    let e = teapot(16).unwrap().bounds().extent();
    let mut sorted = e.to_array();
    sorted.sort_by(f32::total_cmp);
    for (got, want) in sorted.iter().zip([3.15f32, 4.0, 6.434]) {
        assert!(
            (got - want).abs() < 2e-3,
            "extent {e} against 6.434 x 4.0 x 3.15"
        );
    }
}

#[test]
fn the_teapot_poles_give_defined_normals_and_no_zero_area_triangles() {
    for n in [1, 2, 8] {
        let mesh = teapot(n).unwrap();
        // At n = 1 the spout lip (patches 19, 20) also flattens into a line: 4 more triangles.
        let flattened_lip = if n == 1 { 4 } else { 0 };
        let normals = mesh.true_normals.as_ref().unwrap();
        assert!(normals
            .iter()
            .all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-4));
        // Lid top and bottom centre: 4 patches each, one collapsed triangle per quad along the pole.
        assert_eq!(
            mesh.dropped_degenerate,
            8 * n as usize + flattened_lip,
            "tessellation {n}"
        );
        let top = mesh
            .positions
            .iter()
            .position(|p| (*p - Vec3::new(0.0, 3.15, 0.0)).length() < 1e-6)
            .unwrap();
        let bottom = mesh
            .positions
            .iter()
            .position(|p| p.length() < 1e-6)
            .unwrap();
        assert!(
            normals[top].dot(Vec3::Y) > 0.9999,
            "lid top normal {}",
            normals[top]
        );
        assert!(
            normals[bottom].dot(-Vec3::Y) > 0.9999,
            "bottom normal {}",
            normals[bottom]
        );
    }
}

#[test]
fn teapot_faces_point_outward() {
    let mesh = teapot(8).unwrap();
    let mesh = World::new(mesh);
    assert_eq!(inward_faces(&mesh).0, 0);
    let (mesh, _) = mesh.into_parts();
    // Independently of the patch normals: the body's faces (patches 5-12) point away from the axis.
    let smoothray::geometry::surface::Surface::Patches { triangle_patch, .. } = &mesh.surface
    else {
        panic!()
    };
    let axis_faces = (0..mesh.triangles.len()).filter(|&i| {
        let [a, b, c] = mesh.corners(i);
        let centre = (a + b + c) / 3.0;
        let radial = Vec3::new(centre.x, 0.0, centre.z);
        (4..12).contains(&triangle_patch[i]) && face_normal(a, b, c).dot(radial) <= 0.0
    });
    assert_eq!(axis_faces.count(), 0, "body faces pointing at the axis");
}

/// Welding: on a closed mesh every edge is shared by exactly two triangles, in opposite order.
fn assert_closed_and_consistent(mesh: &Mesh) {
    let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *edges.entry((a.min(b), a.max(b))).or_default() += if a < b { 1 } else { -1 };
        }
    }
    let open = edges.values().filter(|&&v| v != 0).count();
    assert_eq!(
        open, 0,
        "{}: {open} edges not shared by two opposite half-edges",
        mesh.name
    );
}

#[test]
fn procedural_meshes_are_closed_and_outward() {
    for mesh in [
        shapes::uv_sphere(4).unwrap(),
        shapes::icosphere(2).unwrap(),
        shapes::torus(4).unwrap(),
        shapes::cube(3).unwrap(),
    ] {
        assert_closed_and_consistent(&mesh);
        assert_eq!(
            inward_faces(&World::new(mesh.clone())).0,
            0,
            "{}",
            mesh.name
        );
        let reversed = Mesh {
            triangles: mesh.triangles.iter().map(|t| [t[0], t[2], t[1]]).collect(),
            ..mesh.clone()
        };
        assert_eq!(
            inward_faces(&World::new(reversed)).0,
            mesh.triangles.len(),
            "{} reversed",
            mesh.name
        );
    }
}

#[test]
fn the_teapot_body_is_welded_across_patch_seams() {
    // The body (patches 5-12) is a surface of revolution split in 8 patches: after welding,
    // its only open edges are its top and bottom circles (4 patches x n edges each).
    let mesh = teapot(4).unwrap();
    let smoothray::geometry::surface::Surface::Patches { triangle_patch, .. } = &mesh.surface
    else {
        panic!()
    };
    let mut edges: HashMap<(u32, u32), usize> = HashMap::new();
    for (t, &p) in mesh.triangles.iter().zip(triangle_patch) {
        if (4..12).contains(&p) {
            for k in 0..3 {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                *edges.entry((a.min(b), a.max(b))).or_default() += 1;
            }
        }
    }
    let open = edges.values().filter(|&&c| c == 1).count();
    assert_eq!(open, 2 * 4 * 4, "open body edges after welding");
}

#[test]
fn sphere_true_normals_are_radial() {
    let mesh = shapes::uv_sphere(6).unwrap();
    for (p, n) in mesh
        .positions
        .iter()
        .zip(mesh.true_normals.as_ref().unwrap())
    {
        assert!((*p - *n).length() < 1e-6);
    }
    let at = mesh
        .surface
        .normal_at(0, [0.2, 0.3, 0.5], Vec3::new(0.0, 2.0, 0.0))
        .unwrap();
    assert_eq!(at, Vec3::Y);
}

#[test]
fn teapot_exact_normal_at_a_corner_is_the_vertex_normal() {
    let mesh = teapot(4).unwrap();
    let truth = mesh.true_normals.as_ref().unwrap();
    for t in (0..mesh.triangles.len()).step_by(7) {
        for k in 0..3 {
            let mut b = [0.0; 3];
            b[k] = 1.0;
            let n = mesh.surface.normal_at(t, b, Vec3::ZERO).unwrap();
            let v = mesh.triangles[t][k] as usize;
            assert!(
                n.dot(truth[v]) > 0.9999,
                "triangle {t} corner {k}: {n} vs {}",
                truth[v]
            );
        }
    }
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

/// The torus's exact normal is the parametric one, ∂S/∂u × ∂S/∂v, at any point of the surface
/// (not only at the vertices where the mesh samples it).
#[test]
fn the_torus_exact_normal_is_the_parametric_normal() {
    let mesh = shapes::torus(4).unwrap();
    let (major, minor) = (1.0f64, 0.4f64);
    for i in 0..37 {
        for j in 0..23 {
            let (u, v) = (0.17 * i as f64, 0.29 * j as f64);
            let ring = glam::DVec3::new(u.cos(), 0.0, u.sin());
            let p = ring * (major + minor * v.cos()) + glam::DVec3::Y * minor * v.sin();
            // Partial derivatives of S(u, v) = (R + r cos v)·ring(u) + r sin v·y.
            let du = glam::DVec3::new(-u.sin(), 0.0, u.cos()) * (major + minor * v.cos());
            let dv = ring * (-minor * v.sin()) + glam::DVec3::Y * minor * v.cos();
            let truth = dv.cross(du).normalize().as_vec3();
            let n = mesh
                .surface
                .normal_at(0, [1.0, 0.0, 0.0], p.as_vec3())
                .unwrap();
            let off = smoothray::measure::stats::angle_deg(n, truth);
            assert!(off < 1e-3, "at u = {u}, v = {v}: {off} degrees off");
        }
    }
    // And at the vertices, where the mesh recorded the exact normal itself.
    let truth = mesh.true_normals.as_ref().unwrap();
    for (p, t) in mesh.positions.iter().zip(truth) {
        let n = mesh.surface.normal_at(0, [1.0, 0.0, 0.0], *p).unwrap();
        assert!(smoothray::measure::stats::angle_deg(n, *t) < 1e-3);
    }
}

/// A patch's quarters, split once at ½, are its restrictions to the four quarter squares.
#[test]
fn a_patchs_quarters_are_its_restrictions() {
    let patch = teapot_patches()[13];
    let halves = [[0.0, 0.5], [0.5, 1.0]];
    let expected = [
        patch.sub_patch(halves[0], halves[0]),
        patch.sub_patch(halves[0], halves[1]),
        patch.sub_patch(halves[1], halves[0]),
        patch.sub_patch(halves[1], halves[1]),
    ];
    for (q, e) in patch.quarters().iter().zip(&expected) {
        for (row, erow) in q.points.iter().zip(&e.points) {
            for (p, ep) in row.iter().zip(erow) {
                assert!((*p - *ep).length() < 1e-12, "{p} against {ep}");
            }
        }
        // And each quarter evaluates to the patch at the matching parameters.
        let (a, _, _) = q.evaluate(0.3, 0.7);
        assert!(a.is_finite());
    }
    let (p, _, _) = patch.quarters()[3].evaluate(0.5, 0.5);
    let (w, _, _) = patch.evaluate(0.75, 0.75);
    assert!((p - w).length() < 1e-12);
}

/// The exact bounds of a patch surface are its own, whichever set was asked before: they are
/// kept for the last set only, and a set moved by one unit has bounds moved by one unit.
#[test]
fn patch_bounds_belong_to_their_own_patches() {
    use smoothray::geometry::surface::Surface;
    use std::sync::Arc;
    let surface = |patches| Surface::Patches {
        patches,
        triangle_patch: Vec::new(),
        corner_uv: Vec::new(),
    };
    let teapot = surface(teapot_patches());
    let mut moved = teapot_patches().as_ref().clone();
    for patch in &mut moved {
        patch.points = patch.points.map(|row| row.map(|p| p + glam::DVec3::X));
    }
    let moved = surface(Arc::new(moved));
    let first = teapot.exact_bounds().unwrap();
    let shifted = moved.exact_bounds().unwrap();
    assert_eq!(
        shifted.min - first.min,
        Vec3::X,
        "{first:?} and {shifted:?}"
    );
    assert_eq!(teapot.exact_bounds().unwrap(), first);
    assert!(first.min.y < 0.5 && first.max.y > 3.0, "{first:?}");
}
