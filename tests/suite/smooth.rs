//! Chapters 3-5: vertex normals, the tutorial's u/v against barycentrics, smooth shading.

use glam::Vec3;
use proptest::prelude::*;
use smoothray::chapters::{
    ch03_vertex_normals as ch03, ch04_uv_vs_barycentric as ch04, ch05_smooth_shading as ch05,
};
use smoothray::geometry::barycentric::{article_uv, barycentric};
use smoothray::geometry::mesh::Mesh;
use smoothray::geometry::normals::{corner_normals, vertex_normals, Weighting};
use smoothray::render::surface_point::Interpolation;
use smoothray::render::surface_point::{normals_at, ShadingNormals};
use smoothray::trace::triangle::TriangleHit;
use std::sync::Arc;

/// The unit shading normal `normals` give at `p`, barycentrics `bary`, on triangle `t`.
fn shade(mesh: &Mesh, t: usize, bary: [f32; 3], p: Vec3, normals: &ShadingNormals) -> Vec3 {
    let hit = TriangleHit {
        triangle: t as u32,
        t: 1.0,
        barycentric: bary,
    };
    normals_at(mesh, &hit, p, normals)[1]
}

fn smooth_normals(corners: &[[Vec3; 3]], interpolation: Interpolation) -> ShadingNormals {
    ShadingNormals::Smooth {
        corners: Arc::new(corners.to_vec()),
        interpolation,
    }
}
use smoothray::geometry::teapot::teapot;

/// A hand-built fan around the origin: a big triangle in the xz plane (normal +y) and a small
/// one tilted 60° about x. Each weighting's vertex normal at the origin is predicted by hand.
#[test]
fn a_fan_gets_the_vertex_normal_each_weighting_predicts() {
    let tilt = 60f32.to_radians();
    let (big_a, big_b) = (Vec3::new(0.0, 0.0, 4.0), Vec3::new(4.0, 0.0, 0.0)); // right angle at 0
    let dir = Vec3::new(0.0, tilt.sin(), -tilt.cos()); // small face: edges X and `dir`
    let (small_a, small_b) = (dir, Vec3::new(-1.0, 0.0, 0.0) * 0.5 + dir * 0.0);
    let mesh = Mesh::new(
        "fan",
        vec![Vec3::ZERO, big_a, big_b, small_a, small_b],
        vec![[0, 1, 2], [0, 3, 4]],
    )
    .unwrap();
    let n_big = Vec3::Y;
    let n_small = (small_a).cross(small_b).normalize();
    let (area_big, area_small) = (8.0, 0.5 * small_a.cross(small_b).length());
    let angle_small = small_a.angle_between(small_b);
    let expected = [
        (
            Weighting::Area,
            (n_big * area_big + n_small * area_small).normalize(),
        ),
        (Weighting::Uniform, (n_big + n_small).normalize()),
        (
            Weighting::Angle,
            (n_big * std::f32::consts::FRAC_PI_2 + n_small * angle_small).normalize(),
        ),
        (
            Weighting::Max,
            (big_a.cross(big_b) / (16.0 * 16.0)
                + small_a.cross(small_b) / (small_a.length_squared() * small_b.length_squared()))
            .normalize(),
        ),
    ];
    for (w, want) in expected {
        let (normals, fallbacks) = vertex_normals(&mesh, w);
        assert_eq!(fallbacks, 0);
        assert!(
            (normals[0] - want).length() < 1e-5,
            "{w:?}: {} vs {want}",
            normals[0]
        );
    }
}

#[test]
fn cancelling_faces_fall_back_to_a_defined_normal() {
    let sheet = ch03::two_sided_sheet();
    for w in Weighting::ALL {
        let (normals, fallbacks) = vertex_normals(&sheet, w);
        assert_eq!(fallbacks, 3, "{w:?}");
        assert!(normals
            .iter()
            .all(|n| n.is_finite() && (n.length() - 1.0).abs() < 1e-6));
    }
}

#[test]
fn the_crease_keeps_a_cubes_edges_and_accumulation_rounds_them() {
    let blob = ch03::cube_scene(None).unwrap();
    let sharp = ch03::cube_scene(Some(30.0)).unwrap();
    assert!(ch03::max_corner_deviation(&blob) > 50.0);
    assert_eq!(ch03::max_corner_deviation(&sharp), 0.0);
}

#[test]
fn interpolation_at_a_corner_returns_that_corners_normal() {
    let mesh = teapot(4).unwrap();
    let corners = corner_normals(&mesh, Weighting::Angle, None).normals;
    let interpolated = smooth_normals(&corners, Interpolation::Barycentric);
    let article = smooth_normals(&corners, Interpolation::Article);
    let mut worst_article = 0.0f64;
    for t in (0..mesh.triangles.len()).step_by(13) {
        let [a, b, c] = mesh.corners(t);
        for (k, p) in [a, b, c].into_iter().enumerate() {
            let mut bary = [0.0; 3];
            bary[k] = 1.0;
            let n = shade(&mesh, t, bary, p, &interpolated);
            assert!(
                (n - corners[t][k]).length() < 1e-5,
                "triangle {t} corner {k}"
            );
        }
        // The tutorial's method is right at va and vb (at vc only when the angle at vb is 90°),
        // up to acos's poor conditioning near 1: acos(1 − 6e-8) is already 3.5e-4 rad in f32.
        for (k, p) in [(0, a), (1, b)] {
            let n = shade(&mesh, t, [0.0; 3], p, &article);
            let off = smoothray::measure::stats::angle_deg(n, corners[t][k]);
            worst_article = worst_article.max(off);
            assert!(
                off < 0.5,
                "article at corner {k} of triangle {t}: {off} deg"
            );
        }
    }
    eprintln!("tutorial's method at va/vb: worst {worst_article:.4} deg off the corner normal");
}

#[test]
fn on_a_flat_mesh_shading_normals_equal_the_geometric_normal() {
    // Wound the other way round: the face normals point to −y's side.
    let up = crate::grid_mesh("plane", |i, j| {
        Vec3::new(
            i as f32,
            0.3 * (i + j) as f32,
            j as f32 * 0.7 + i as f32 * 0.1,
        )
    });
    let triangles = up.triangles.iter().map(|t| [t[0], t[2], t[1]]).collect();
    let mesh = Mesh::new("plane", up.positions, triangles).unwrap();
    let corners = corner_normals(&mesh, Weighting::Area, None).normals;
    let interpolated = smooth_normals(&corners, Interpolation::Barycentric);
    for t in 0..mesh.triangles.len() {
        let geometric = shade(&mesh, t, [0.2, 0.3, 0.5], Vec3::ZERO, &ShadingNormals::Flat);
        let smooth = shade(&mesh, t, [0.2, 0.3, 0.5], Vec3::ZERO, &interpolated);
        assert!((geometric - smooth).length() < 1e-5);
    }
}

/// The chapter 3 table: known results hold, and the figures are recorded.
#[test]
fn vertex_normal_accuracy_table() {
    let rows = ch03::accuracy_table().unwrap();
    let find = |s: &str, n: u32, w: Weighting| {
        rows.iter()
            .find(|r| r.surface == s && r.tessellation == n && r.weighting == w)
            .unwrap()
    };
    for w in Weighting::ALL {
        for s in ["teapot", "sphere", "icosphere", "torus"] {
            // Every weighting converges: finer meshes, smaller interior error.
            // (1e-4° of slack: Max on spheres is exact up to f32 rounding, ~1e-5°.)
            assert!(
                find(s, 16, w).interior.mean_deg < find(s, 4, w).interior.mean_deg + 1e-4,
                "{s} {w:?}"
            );
        }
    }
    // Max 1999: exact for vertices on a sphere.
    for n in [2, 4, 8, 16] {
        assert!(find("sphere", n, Weighting::Max).error.max_deg < 1e-3);
        // On the UV sphere, area weighting is worst (its triangles shrink towards the poles).
        assert!(
            find("sphere", n, Weighting::Area).error.mean_deg
                > find("sphere", n, Weighting::Angle).error.mean_deg
        );
    }
    assert!(rows
        .iter()
        .all(|r| r.fallbacks == 0 && r.error.max_deg.is_finite()));
    let snapshot: Vec<_> = rows
        .iter()
        .map(|r| {
            format!(
                "{} {} {} mean {:.3} p95 {:.3} max {:.3} interior_max {:.3}",
                r.surface,
                r.tessellation,
                r.weighting.name(),
                r.error.mean_deg,
                r.error.p95_deg,
                r.error.max_deg,
                r.interior.max_deg
            )
        })
        .collect();
    insta::assert_json_snapshot!("ch03_accuracy_table", snapshot);
}

proptest! {
    /// Signed-area barycentrics rebuild any point of the triangle's plane and sum to 1.
    #[test]
    fn signed_area_barycentrics_rebuild_the_point(
        a in prop::array::uniform3(-10.0f32..10.0), b in prop::array::uniform3(-10.0f32..10.0),
        c in prop::array::uniform3(-10.0f32..10.0), w in prop::array::uniform2(-0.5f32..1.5),
    ) {
        let (a, b, c) = (Vec3::from(a), Vec3::from(b), Vec3::from(c));
        prop_assume!((b - a).cross(c - a).length() > 0.5);
        let p = a * (1.0 - w[0] - w[1]) + b * w[0] + c * w[1];
        let bary = barycentric(p, a, b, c).unwrap();
        prop_assert!((bary[0] + bary[1] + bary[2] - 1.0).abs() < 1e-5);
        let q = a * bary[0] + b * bary[1] + c * bary[2];
        prop_assert!((q - p).length() < 1e-3);
    }

    /// The condition found: with a right angle at vb, the tutorial's u/v are the true weights.
    #[test]
    fn article_uv_is_exact_when_the_angle_at_vb_is_right(
        vb in prop::array::uniform3(-5.0f32..5.0), axis in prop::array::uniform3(-1.0f32..1.0),
        lens in prop::array::uniform2(0.2f32..4.0), w in prop::array::uniform2(0.0f32..1.0), spin in 0.0f32..std::f32::consts::TAU,
    ) {
        let axis = Vec3::from(axis);
        prop_assume!(axis.length() > 0.1);
        let (e1, e2) = axis.normalize().any_orthonormal_pair();
        let (u_dir, v_dir) = (e1 * spin.cos() + e2 * spin.sin(), -e1 * spin.sin() + e2 * spin.cos());
        let vb = Vec3::from(vb);
        let (va, vc) = (vb + u_dir * lens[0], vb + v_dir * lens[1]);
        let (wa, wc) = (w[0] * (1.0 - w[1]), w[1] * (1.0 - w[0]) * 0.999);
        let p = vb + (va - vb) * wa + (vc - vb) * wc;
        let uv = article_uv(p, va, vb, vc);
        // Exact up to acos's conditioning: near t = 0 a cosine rounded by ε ≈ 6e-8 moves t by
        // √(2ε) ≈ 3.5e-4 rad, so v may be off by |N|/|V| times that (a real weakness of acos).
        let acos_slack = 3.5e-4 * (p - vb).length() / lens[1];
        prop_assert!((uv.u - wa).abs() < 1e-3, "{uv:?} vs {wa} {wc}");
        prop_assert!((uv.v - wc).abs() < 1e-3 + acos_slack, "{uv:?} vs {wa} {wc}");
    }
}

#[test]
fn the_tutorials_special_cases_are_reported() {
    let (va, vb) = (Vec3::X, Vec3::ZERO);
    let obtuse = Vec3::new(-0.5, 1.0, 0.0);
    assert!(article_uv(vb, va, vb, obtuse).at_vb);
    // Near vc of an obtuse triangle, P − vb points away from U: the cosine is clamped.
    let near_vc = obtuse * 0.9 + va * 0.05;
    assert!(article_uv(near_vc, va, vb, obtuse).clamped);
    // An acute triangle: near the edge va–vc the tutorial's u + v exceeds 1.
    let acute = Vec3::new(0.5, 0.8, 0.0);
    assert!(article_uv((va + acute) * 0.5, va, vb, acute).outside);
    assert!(article_uv(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, Vec3::X).degenerate);
}

#[test]
fn article_error_against_the_angle_at_vb() {
    let rows = ch04::angle_table();
    for r in &rows {
        if r.angle_at_vb_deg == 90.0 {
            assert!(
                r.max_uv_error < 1e-5 && r.outside_fraction == 0.0 && r.clamped_fraction == 0.0,
                "{r:?}"
            );
        } else {
            assert!(r.max_uv_error > 0.1, "{r:?}");
        }
    }
    let snapshot: Vec<String> = rows
        .iter()
        .map(|r| {
            format!(
                "{:.0} deg: max_uv {:.3} mean_uv {:.3} normal {:.2} outside {:.3} clamped {:.3}",
                r.angle_at_vb_deg,
                r.max_uv_error,
                r.mean_uv_error,
                r.max_normal_error_deg,
                r.outside_fraction,
                r.clamped_fraction
            )
        })
        .collect();
    insta::assert_json_snapshot!("ch04_angle_table", snapshot);
}

#[test]
fn the_tutorial_is_exact_on_right_triangles_and_off_on_the_teapot() {
    let (_, teapot_summary) = ch04::difference_map(&ch04::smooth(teapot(8).unwrap()), 128, 96);
    let right = ch04::smooth(smoothray::geometry::shapes::right_angle_cylinder(8).unwrap());
    let (_, right_summary) = ch04::difference_map(&right, 128, 96);
    assert!(right_summary.difference.max_deg < 0.01, "{right_summary:?}");
    assert!(
        teapot_summary.difference.mean_deg > 0.5,
        "{teapot_summary:?}"
    );
    assert!(teapot_summary.outside > 0 && teapot_summary.clamped > 0);
    insta::assert_json_snapshot!(
        "ch04_teapot_disagreement",
        teapot_summary.difference.rounded(1)
    );
}

#[test]
fn smooth_barycentric_is_far_closer_to_the_true_surface_than_flat() {
    let scene = ch05::scene(
        teapot(8).unwrap(),
        Weighting::Area,
        Interpolation::Barycentric,
    );
    let acc = ch05::accuracy(&scene, 128, 96).unwrap();
    let get = |m: &str| acc.iter().find(|a| a.method == m).unwrap().error;
    let (flat, article, bary) = (
        get("flat"),
        get("smooth_article_uv"),
        get("smooth_barycentric"),
    );
    assert!(
        bary.mean_deg < flat.mean_deg / 3.0,
        "barycentric {bary:?} vs flat {flat:?}"
    );
    assert!(bary.p95_deg < flat.p95_deg / 2.0);
    assert!(
        bary.mean_deg < article.mean_deg,
        "barycentric beats the tutorial's u/v"
    );
    let rounded: Vec<_> = acc.iter().map(|a| (a.method, a.error.rounded(1))).collect();
    insta::assert_json_snapshot!("ch05_accuracy", rounded);
}

/// Where a vertex's faces cancel, its normal falls back to its largest face's: here a big
/// face up against two small faces down, whose area-weighted sum is zero at the shared vertex.
#[test]
fn a_cancelled_vertex_normal_takes_its_largest_face() {
    let positions = vec![
        Vec3::ZERO,
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(0.0, 2.0, 0.0),
        Vec3::new(0.0, 2.0, 0.0),
        Vec3::new(1.0, 0.0, 0.0),
        Vec3::new(0.0, -2.0, 0.0),
        Vec3::new(-1.0, 0.0, 0.0),
    ];
    // Face 0 points up (+z, cross product of length 4); faces 1 and 2 down (length 2 each).
    let triangles = vec![[0, 1, 2], [0, 3, 4], [0, 5, 6]];
    let mesh = Mesh::new("cancelling_fan", positions, triangles).unwrap();
    let (normals, fallbacks) = vertex_normals(&mesh, Weighting::Area);
    assert_eq!(fallbacks, 1, "only the shared vertex cancels");
    let off = smoothray::measure::stats::angle_deg(normals[0], Vec3::Z);
    assert!(
        off < 0.1,
        "the fallback is {:?}, not the largest face's +z",
        normals[0]
    );
}

/// The crease angle keeps apart only the faces that meet more sharply than it: on a strip of
/// faces bent by 10° and then by 60°, a 30° crease blends the first edge and keeps the second.
#[test]
fn the_crease_angle_separates_only_sharper_edges() {
    // Four quads in a strip along x, bent about edges x = 1 (10°) and x = 2 (60°).
    let bend = |deg: f32| Vec3::new(deg.to_radians().cos(), deg.to_radians().sin(), 0.0);
    let (a, b) = (bend(10.0), bend(70.0));
    let xs = [Vec3::ZERO, Vec3::X, Vec3::X + a, Vec3::X + a + b];
    let mut positions = Vec::new();
    for x in xs {
        positions.extend([x, x + Vec3::Z]);
    }
    let triangles: Vec<[u32; 3]> = (0..3u32)
        .flat_map(|q| {
            let (p0, p1, p2, p3) = (2 * q, 2 * q + 2, 2 * q + 3, 2 * q + 1);
            [[p0, p2, p1], [p0, p3, p2]]
        })
        .collect();
    let mesh = Mesh::new("bent_strip", positions, triangles).unwrap();
    let creased = corner_normals(&mesh, Weighting::Angle, Some(30.0)).normals;
    let face = |t: usize| {
        let [p, q, r] = mesh.corners(t);
        (q - p).cross(r - p).normalize()
    };
    let deviation =
        |t: usize, k: usize| smoothray::measure::stats::angle_deg(creased[t][k], face(t));
    // Triangle 0 is in the first quad; its corner at vertex 2 (x = 1) blends across 10°.
    let at = |t: usize, v: u32| mesh.triangles[t].iter().position(|&w| w == v).unwrap();
    eprintln!(
        "across 10°: {}°, at the 60° edge: {}°",
        deviation(0, at(0, 2)),
        deviation(4, at(4, 4))
    );
    // Angle weights give both faces at the 10° edge the same share (each meets it with a right
    // angle), so the normal lies halfway: 5° from each face (measured 5.0000005°).
    let smoothed = deviation(0, at(0, 2));
    assert!((smoothed - 5.0).abs() < 1e-3, "the 10° edge: {smoothed}°");
    // Triangle 4 is in the third quad; at vertex 4 (x = 2) the 60° edge stays sharp on its side:
    // the face's own normal, to rounding (measured 2e-6°).
    let sharp = deviation(4, at(4, 4));
    assert!(sharp < 1e-3, "the 60° edge was smoothed: {sharp}°");
}
