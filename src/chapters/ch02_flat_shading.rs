//! Chapter 2 — flat shading: one normal per triangle, Phong lighting, hard shadows.

use super::{load, render_and_write, DEFAULT_MESH};
use crate::cli::CommonArgs;
use crate::error::Result;
use crate::figures::Figures;
use crate::mesh::Mesh;
use crate::scene::Scene;
use std::time::Instant;

/// Chapter 2's image: one normal per triangle, Phong lighting, hard shadows.
pub fn scene(mesh: Mesh) -> Scene {
    Scene::standard(mesh)
}

/// Runs chapter 2: the flat-shaded image and its figures.
pub fn run(args: &CommonArgs) -> Result<Figures> {
    let mesh = load(args, DEFAULT_MESH)?;
    let start = Instant::now();
    let scene = scene(mesh);
    let build_ms = start.elapsed().as_secs_f64() * 1e3;
    let mut f = Figures::new("ch02_flat_shading");
    f.set("mesh", &scene.mesh.name)
        .set("tessellation", args.tessellation_or(DEFAULT_MESH.1))
        .set("triangles", scene.mesh.triangles.len())
        .set("shading", "flat")
        .set("bvh_build_ms", build_ms);
    render_and_write(&scene, args, "ch02_flat_shading", &mut f)?;
    Ok(f)
}
