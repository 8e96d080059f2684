//! Chapter 2 — flat shading: one normal per triangle, Phong lighting, hard shadows.

use super::common::{
    load, note_color, note_geometry, render_and_write, with_flags_geometry_and_view, DEFAULT_MESH,
};
use super::goldens::{golden_render, golden_teapot, Golden, TOLERANCE};
use crate::error::Result;
use crate::geometry::mesh::Mesh;
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::measure::cost::elapsed_ms;
use crate::render::scene::Scene;
use std::time::Instant;

/// Chapter 2's image: one normal per triangle, Phong lighting, hard shadows.
pub fn scene(mesh: Mesh) -> Scene {
    Scene::standard(mesh)
}

/// The flat-shaded teapot.
pub const GOLDEN: Golden = Golden {
    name: "ch02_flat_shading",
    scene: || Ok(scene(golden_teapot()?)),
    picture: golden_render,
    tolerance: TOLERANCE,
};

/// Runs chapter 2: the flat-shaded image and its figures.
pub fn run(args: &CommonArgs) -> Result<Figures> {
    let mesh = load(args, DEFAULT_MESH)?;
    let start = Instant::now();
    let scene = with_flags_geometry_and_view(scene(mesh), args)?;
    let build_ms = elapsed_ms(start);
    let mut f = Figures::new("ch02_flat_shading");
    f.set("mesh", &scene.mesh().name)
        .set(
            "tessellation",
            super::common::tessellation_figure(args, DEFAULT_MESH.1),
        )
        .set("triangles", scene.mesh().triangles.len())
        .set("shading", "flat")
        .set("bvh_build_ms", build_ms);
    note_color(&mut f, &scene);
    note_geometry(&mut f, args, &scene);
    super::common::export_obj(&mut f, args, &scene)?;
    render_and_write(&scene, args, "ch02_flat_shading", &mut f)?;
    Ok(f)
}
