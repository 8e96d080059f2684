//! Curved geometry from vertex normals (Phong tessellation, PN triangles): flat stays flat,
//! corners stay put, a sphere's edges bulge towards the sphere, and no edge cracks open.

use glam::Vec3;
use smoothray::geometry::curved::{refine, Curving, DEFAULT_ALPHA};
use smoothray::geometry::mesh::Mesh;
use smoothray::geometry::normals::{corner_normals, Weighting};
use smoothray::geometry::shapes;
use std::collections::HashMap;

const BOTH: [Curving; 2] = [
    Curving::Phong {
        alpha: DEFAULT_ALPHA,
    },
    Curving::PnTriangles,
];

/// Edges used by one triangle only (cracks, or the mesh's own open boundary).
fn open_edges(mesh: &Mesh) -> usize {
    let mut edges: HashMap<(u32, u32), i32> = HashMap::new();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *edges.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    edges.values().filter(|&&n| n == 1).count()
}

/// A bent plane's grid, its vertex normals all the plane's normal.
fn plane() -> (Mesh, Vec<[Vec3; 3]>) {
    let n = Vec3::new(0.2, 1.0, -0.3).normalize();
    let (u, v) = (
        n.any_orthonormal_vector(),
        n.cross(n.any_orthonormal_vector()),
    );
    let mesh = crate::grid_mesh("plane", |i, j| {
        u * i as f32 + v * (j as f32 * 0.7 + i as f32 * 0.2)
    });
    let corners = vec![[n; 3]; mesh.triangles.len()];
    (mesh, corners)
}

#[test]
fn a_planar_mesh_is_reproduced_exactly_and_keeps_its_corners() {
    let (mesh, corners) = plane();
    let n = corners[0][0];
    for curving in BOTH {
        let curved = refine(&mesh, &corners, curving, 4).unwrap();
        assert_eq!(curved.mesh.triangles.len(), mesh.triangles.len() * 16);
        // Every original vertex is still there, bit for bit.
        assert_eq!(
            &curved.mesh.positions[..mesh.positions.len()],
            &mesh.positions[..]
        );
        for (t, tri) in curved.mesh.triangles.iter().enumerate() {
            for (k, &v) in tri.iter().enumerate() {
                let p = curved.mesh.positions[v as usize];
                let off = (p - mesh.positions[0]).dot(n);
                assert!(
                    off.abs() < 1e-5,
                    "{curving:?}: vertex {v} is {off} off the plane"
                );
                assert!(
                    (curved.corners[t][k] - n).length() < 1e-5,
                    "{curving:?}: normal"
                );
            }
        }
        assert_eq!(
            open_edges(&curved.mesh),
            open_edges(&mesh) * 4,
            "{curving:?}"
        );
    }
}

#[test]
fn on_a_sphere_both_move_edge_midpoints_towards_the_sphere() {
    let mesh = shapes::uv_sphere(3).unwrap();
    let truth = mesh.true_normals.clone().unwrap();
    let corners: Vec<[Vec3; 3]> = mesh
        .triangles
        .iter()
        .map(|t| t.map(|v| truth[v as usize]))
        .collect();
    for curving in BOTH {
        let curved = refine(&mesh, &corners, curving, 2).unwrap();
        // At k = 2 the new vertices are exactly the edge midpoints.
        let (mut flat_error, mut curved_error) = (0.0f64, 0.0f64);
        for t in &mesh.triangles {
            for e in 0..3 {
                let (a, b) = (
                    mesh.positions[t[e] as usize],
                    mesh.positions[t[(e + 1) % 3] as usize],
                );
                let mid = (a + b) * 0.5;
                let nearest = curved
                    .mesh
                    .positions
                    .iter()
                    .min_by(|p, q| (**p - mid).length().total_cmp(&(**q - mid).length()))
                    .unwrap();
                flat_error += (1.0 - mid.length() as f64).abs();
                curved_error += (1.0 - nearest.length() as f64).abs();
                assert!(
                    nearest.length() > mid.length(),
                    "{curving:?}: a midpoint moved inwards"
                );
            }
        }
        assert!(
            curved_error < flat_error * 0.5,
            "{curving:?}: distance to the sphere {curved_error} against {flat_error} flat"
        );
        // Closed before, closed after: shared edges are made once, so nothing cracks.
        assert_eq!(open_edges(&curved.mesh), 0, "{curving:?}");
    }
}

#[test]
fn creased_edges_stay_straight_and_closed() {
    let cube = shapes::cube(1).unwrap();
    let corners = corner_normals(&cube, Weighting::Area, Some(30.0)).normals;
    for curving in BOTH {
        let curved = refine(&cube, &corners, curving, 3).unwrap();
        assert_eq!(open_edges(&curved.mesh), 0, "{curving:?}: the cube cracked");
        // Every face stays flat: each vertex lies on the cube's surface |x|∞ = 1.
        for p in &curved.mesh.positions {
            assert!(
                (p.abs().max_element() - 1.0).abs() < 1e-5,
                "{curving:?}: {p} is off the cube"
            );
        }
    }
    // Without the crease, the same cube's edges bulge out towards a rounded shape (and still
    // nothing cracks).
    let smooth = corner_normals(&cube, Weighting::Area, None).normals;
    let rounded = refine(&cube, &smooth, Curving::PnTriangles, 3).unwrap();
    assert_eq!(open_edges(&rounded.mesh), 0);
    assert!(rounded
        .mesh
        .positions
        .iter()
        .any(|p| p.abs().max_element() > 1.01));
}

#[test]
fn the_teapot_keeps_its_exact_surface_and_bad_input_is_an_error() {
    let mesh = smoothray::geometry::teapot::teapot(2).unwrap();
    let corners = corner_normals(&mesh, Weighting::Area, None).normals;
    let curved = refine(&mesh, &corners, Curving::PnTriangles, 2).unwrap();
    let t = curved.mesh.triangles.len() / 2;
    let p = curved.mesh.corners(t)[0];
    assert!(curved
        .mesh
        .surface
        .normal_at(t, [1.0, 0.0, 0.0], p)
        .is_some());
    assert_eq!(curved.corners.len(), curved.mesh.triangles.len());
    assert!(refine(&mesh, &corners[1..], Curving::PnTriangles, 2).is_err());
    assert!(refine(&mesh, &corners, Curving::PnTriangles, 0).is_err());
}
