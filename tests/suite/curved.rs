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

/// Which edges of a curved refinement stay straight: exactly the shared edges whose two
/// triangles disagree on a corner normal at either end (a crease, even one that ends at that
/// edge's other vertex). Two triangles share edge v1–v2; each case below gives triangle 1
/// other normals at neither, one or both of its ends, and every other edge (all of them
/// boundaries, never creases) must bulge, so a flag read from the wrong edge is caught too.
#[test]
fn creased_edges_stay_straight_and_only_they_do() {
    use glam::Vec3;
    use smoothray::geometry::mesh::Mesh;
    let positions = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.2)];
    let mesh = Mesh::new("hinge", positions.clone(), vec![[0, 1, 2], [1, 3, 2]]).unwrap();
    // Normals tilted away from each corner's opposite side, so that every smooth edge bulges.
    let tilted = |v: usize| (Vec3::Z + (positions[v] - Vec3::new(0.5, 0.5, 0.0)) * 0.8).normalize();
    let other = |v: usize| (tilted(v) + Vec3::new(0.3, -0.2, 0.0)).normalize();
    // (triangle 1's normal at v1, at v2): shared edge creased?
    let cases = [
        ((tilted(1), tilted(2)), false),
        ((other(1), tilted(2)), true),
        ((tilted(1), other(2)), true),
        ((other(1), other(2)), true),
    ];
    for curving in [
        Curving::Phong {
            alpha: DEFAULT_ALPHA,
        },
        Curving::PnTriangles,
    ] {
        for ((n1, n2), creased) in cases {
            let corners = vec![[tilted(0), tilted(1), tilted(2)], [n1, tilted(3), n2]];
            let curved = refine(&mesh, &corners, curving, 4).unwrap();
            // Whether the refined mesh has vertices on the chord a–b at a quarter, half and
            // three quarters: a straight edge.
            let straight = |a: usize, b: usize| {
                [0.25f32, 0.5, 0.75].iter().all(|&s| {
                    let on_chord = positions[a].lerp(positions[b], s);
                    curved
                        .mesh
                        .positions
                        .iter()
                        .any(|p| p.distance(on_chord) < 1e-6)
                })
            };
            let case = format!("{curving:?}, creased {creased}");
            assert_eq!(straight(1, 2), creased, "shared edge: {case}");
            for (a, b) in [(0, 1), (2, 0), (1, 3), (3, 2)] {
                assert!(!straight(a, b), "boundary edge {a}-{b} is straight: {case}");
            }
        }
    }
}

/// A PN triangle's points are Vlachos et al.'s cubic (I3D 2001), written out here from the
/// paper: edge control points b210 = (2P₁ + P₂ − w₁₂N₁) / 3 with w₁₂ = (P₂ − P₁)·N₁, and so on
/// round the triangle; the centre b111 = E + (E − V) / 2, E the edge points' mean, V the
/// corners'. Refined three times, the mesh must have a vertex at every point of that cubic at
/// barycentrics (i/3, j/3, k/3).
#[test]
fn pn_triangle_points_follow_the_papers_cubic() {
    use glam::Vec3;
    use smoothray::geometry::mesh::Mesh;
    let p = [
        Vec3::ZERO,
        Vec3::new(2.0, 0.1, 0.0),
        Vec3::new(0.3, 1.7, 0.4),
    ];
    let n = [
        Vec3::new(-0.3, -0.2, 1.0).normalize(),
        Vec3::new(0.4, -0.1, 1.0).normalize(),
        Vec3::new(0.1, 0.5, 1.0).normalize(),
    ];
    let mesh = Mesh::new("one", p.to_vec(), vec![[0, 1, 2]]).unwrap();
    let curved = refine(&mesh, &[n], Curving::PnTriangles, 3).unwrap();
    let w = |i: usize, j: usize| (p[j] - p[i]).dot(n[i]);
    let edge = |i: usize, j: usize| (2.0 * p[i] + p[j] - w(i, j) * n[i]) / 3.0;
    let (b210, b120, b021, b012, b102, b201) = (
        edge(0, 1),
        edge(1, 0),
        edge(1, 2),
        edge(2, 1),
        edge(2, 0),
        edge(0, 2),
    );
    let e = (b210 + b120 + b021 + b012 + b102 + b201) / 6.0;
    let v = (p[0] + p[1] + p[2]) / 3.0;
    let b111 = e + (e - v) / 2.0;
    let cubic = |u: f32, v: f32, w: f32| {
        p[0] * u.powi(3)
            + p[1] * v.powi(3)
            + p[2] * w.powi(3)
            + b210 * 3.0 * u * u * v
            + b120 * 3.0 * u * v * v
            + b021 * 3.0 * v * v * w
            + b012 * 3.0 * v * w * w
            + b102 * 3.0 * w * w * u
            + b201 * 3.0 * u * u * w
            + b111 * 6.0 * u * v * w
    };
    for i in 0..=3 {
        for j in 0..=3 - i {
            let (u, v) = (i as f32 / 3.0, j as f32 / 3.0);
            let expected = cubic(u, v, 1.0 - u - v);
            let nearest = curved
                .mesh
                .positions
                .iter()
                .map(|q| q.distance(expected))
                .fold(f32::INFINITY, f32::min);
            assert!(
                nearest < 1e-5,
                "({u}, {v}): {expected} is {nearest} from every vertex"
            );
        }
    }
}
