//! What each chapter renders and measures. The binaries, the golden tests and the tour all
//! call these, so a chapter's image is defined once.

use crate::bvh::Bvh;
use crate::figures::Figures;
use crate::mesh::{Bounds, Mesh};
use crate::normals::{face_normal, face_normal_written_out, inward_faces};
use crate::scene::{Scene, Shader};
use crate::surface::Surface;
use glam::Vec3;
use std::f64::consts::PI;

/// The exact area of the surface a mesh approximates, when it is known.
pub fn limit_surface_area(mesh: &Mesh) -> Option<f64> {
    match &mesh.surface {
        Surface::Unknown => None,
        Surface::Sphere { radius, .. } => Some(4.0 * PI * (*radius as f64).powi(2)),
        Surface::Torus { major, minor, .. } => Some(4.0 * PI * PI * *major as f64 * *minor as f64),
        Surface::Patches { patches, .. } => Some(patches.iter().map(|p| p.area(8)).sum()),
    }
}

/// The bounds of the exact surface behind a mesh (Bézier patches sampled 64 × 64 each).
pub fn limit_bounds(mesh: &Mesh) -> Option<Bounds> {
    let Surface::Patches { patches, .. } = &mesh.surface else {
        return None;
    };
    let (mut min, mut max) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for patch in patches.iter() {
        for i in 0..=64 {
            for j in 0..=64 {
                let p = patch.evaluate(i as f64 / 64.0, j as f64 / 64.0).0.as_vec3();
                (min, max) = (min.min(p), max.max(p));
            }
        }
    }
    Some(Bounds { min, max })
}

/// Chapter 1's figures: the mesh's size, area, bounds and orientation, and a check that the
/// written-out cross product is glam's.
pub fn ch01_figures(mesh: &Mesh, bvh: &Bvh) -> Figures {
    let mut f = Figures::new("ch01_cross_product");
    let max_difference = (0..mesh.triangles.len())
        .map(|i| {
            let [a, b, c] = mesh.corners(i);
            (face_normal(a, b, c) - face_normal_written_out(a, b, c))
                .abs()
                .max_element()
        })
        .fold(0.0f32, f32::max);
    let area = mesh.surface_area();
    let limit = limit_surface_area(mesh);
    let bounds = mesh.bounds();
    let (inward, check) = inward_faces(mesh, bvh);
    f.set("mesh", &mesh.name)
        .set("triangles", mesh.triangles.len())
        .set("vertices", mesh.positions.len())
        .set("dropped_degenerate", mesh.dropped_degenerate)
        .set("surface_area", area)
        .set("limit_surface_area", limit)
        .set("area_error_percent", limit.map(|l| (area - l) / l * 100.0))
        .set("bounds_min", bounds.min.to_array())
        .set("bounds_max", bounds.max.to_array())
        .set("extent", bounds.extent().to_array())
        .set(
            "limit_extent",
            limit_bounds(mesh).map(|b| b.extent().to_array()),
        )
        .set("inward_faces", inward)
        .set("orientation_check", check)
        .set("cross_product_max_difference", max_difference);
    f
}

/// Chapter 1's image: each triangle coloured by its face normal, unlit.
pub fn ch01_scene(mesh: Mesh) -> Scene {
    let mut scene = Scene::standard(mesh);
    scene.shader = Shader::FaceNormalColor;
    scene
}

/// Chapter 2's image: one normal per triangle, Phong lighting, hard shadows.
pub fn ch02_scene(mesh: Mesh) -> Scene {
    Scene::standard(mesh)
}
