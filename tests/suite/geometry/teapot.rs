//! The teapot's patches and its mesh: 32 patches converging to the limit area, the original
//! extents, defined normals at the poles, faces outward, the body welded across its seams,
//! and its patches' exact normals, quarters and bounds.

use glam::Vec3;
use smoothray::chapters::ch01_cross_product::inward_faces;
use smoothray::geometry::normals::face_normal;
use smoothray::geometry::teapot::{teapot, teapot_patches};
use smoothray::trace::world::World;
use std::collections::HashMap;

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
