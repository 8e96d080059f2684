//! Chapter 1 — the cross product: face normals, the mesh's figures, normals as colours.

use super::common::{
    load, note_geometry, render_and_write, with_flags_geometry_and_view, DEFAULT_MESH,
};
use super::goldens::{golden_render, golden_teapot, Golden, TOLERANCE};
use crate::error::Result;
use crate::geometry::normals::{face_normal, face_normal_written_out, face_normals};
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::render::scene::{Scene, Shader};
use crate::trace::bvh::Bvh;
use crate::trace::ray::{offset_ray_origin, Ray};
use crate::trace::world::World;
use glam::Vec3;
use rayon::prelude::*;

/// Chapter 1's figures: the mesh's size, area, bounds and orientation, and a check that the
/// written-out cross product is glam's.
pub fn figures(world: &World) -> Figures {
    let mesh = world.mesh();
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
    let limit = mesh.surface.exact_area();
    let bounds = mesh.bounds();
    let (inward, check) = inward_faces(world);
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
            mesh.surface.exact_bounds().map(|b| b.extent().to_array()),
        )
        .set("inward_faces", inward)
        .set("orientation_check", check)
        .set("cross_product_max_difference", max_difference);
    f
}

/// Chapter 1's image: each triangle coloured by its face normal, unlit.
pub fn scene(mesh: crate::geometry::mesh::Mesh) -> Scene {
    Scene {
        shader: Shader::FaceNormalColor,
        ..Scene::standard(mesh)
    }
    .without_props()
}

/// The teapot's face normals as colours.
pub const GOLDEN: Golden = Golden {
    name: "ch01_cross_product",
    scene: || Ok(scene(golden_teapot()?)),
    picture: golden_render,
    tolerance: TOLERANCE,
};

/// Runs chapter 1: figures of the mesh, and its image.
pub fn run(args: &CommonArgs) -> Result<Figures> {
    let scene = with_flags_geometry_and_view(scene(load(args, DEFAULT_MESH)?), args)?;
    let mut f = figures(&scene.world);
    f.set(
        "tessellation",
        super::common::tessellation_figure(args, DEFAULT_MESH.1),
    );
    note_geometry(&mut f, args, &scene);
    super::common::export_obj(&mut f, args, &scene)?;
    render_and_write(&scene, args, "ch01_cross_product", &mut f)?;
    Ok(f)
}

/// How the orientation of faces was judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OrientationCheck {
    /// Against the exact surface normals at the triangle's corners.
    ExactNormals,
    /// A ray from the face along its normal crosses the mesh an odd number of times
    /// (for closed meshes).
    RayParity,
}

/// A small vector with no symmetry, added to parity rays' directions.
const PARITY_TILT: Vec3 = Vec3::new(0.0123, 0.0171, 0.0089);

/// The number of faces whose normal points into the object, and how that was decided.
pub fn inward_faces(world: &World) -> (usize, OrientationCheck) {
    let mesh = world.mesh();
    let normals = face_normals(mesh);
    if let Some(truth) = &mesh.true_normals {
        let inward = mesh
            .triangles
            .iter()
            .zip(&normals)
            .filter(|(t, n)| {
                let exact: Vec3 = t.iter().map(|&v| truth[v as usize]).sum();
                n.dot(exact) < 0.0
            })
            .count();
        return (inward, OrientationCheck::ExactNormals);
    }
    // An exact world keeps no hierarchy over its mesh: build one for the parity rays.
    let built;
    let bvh = match world.bvh() {
        Some(bvh) => bvh,
        None => {
            built = Bvh::build(&mesh.positions, &mesh.triangles);
            &built
        }
    };
    let inward = (0..mesh.triangles.len())
        .into_par_iter()
        .filter(|&i| {
            let [a, b, c] = mesh.corners(i);
            let n = normals[i];
            // Tilt off the normal by a generic small vector, so that a symmetric mesh's
            // ray does not run exactly through a shared edge (counted once per triangle).
            let direction = (n + PARITY_TILT).normalize();
            let ray = Ray::new(offset_ray_origin((a + b + c) / 3.0, n), direction);
            bvh.count_hits(&ray) % 2 == 1
        })
        .count();
    (inward, OrientationCheck::RayParity)
}
