//! The procedural shapes: closed (every edge shared by two triangles, in opposite order) and
//! facing outward, with the sphere's and the torus's exact normals.

use glam::Vec3;
use smoothray::chapters::ch01_cross_product::inward_faces;
use smoothray::geometry::mesh::Mesh;
use smoothray::geometry::shapes;
use smoothray::trace::world::World;
use std::collections::HashMap;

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
