//! Chapter 1 — the cross product: face normals, the mesh's figures, normals as colours.

use super::common::{as_asked, load, note_geometry, render_and_write, DEFAULT_MESH};
use super::goldens::{golden_render, golden_teapot, Golden, TOLERANCE};
use crate::error::Result;
use crate::geometry::normals::{face_normal, face_normal_written_out};
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::render::scene::{Scene, Shader};
use crate::trace::world::{inward_faces, World};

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
    let scene = as_asked(scene(load(args, DEFAULT_MESH)?), args)?;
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
