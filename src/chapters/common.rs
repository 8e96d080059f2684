//! What every chapter does the same way: load its mesh through the registry (printing the
//! loader's warnings), render and write its image, and say where the mesh's colour came from.

use crate::error::{Error, Result};
use crate::geometry::curved;
use crate::geometry::mesh::Mesh;
use crate::geometry::registry;
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::io::files::write_image;
use crate::measure::cost::elapsed_ms;
use crate::render::camera::render;
use crate::render::scene::Scene;
use crate::trace::world::Geometry;
use std::time::Instant;

/// Renders `scene` as `args` ask, writes the image to `args.out_path(chapter)`, and records the
/// image's figures (path, size, rays per pixel, time).
pub fn render_and_write(
    scene: &Scene,
    args: &CommonArgs,
    chapter: &str,
    figures: &mut Figures,
) -> Result<()> {
    let start = Instant::now();
    let image = render(scene, args.width, args.height, args.samples).to_rgb8();
    let render_ms = elapsed_ms(start);
    let path = args.out_path(chapter);
    write_image(&path, &image)?;
    figures
        .set("image", path.display().to_string())
        .set("width", args.width)
        .set("height", args.height)
        .set("samples_per_pixel", args.samples * args.samples)
        .set("render_ms", render_ms);
    Ok(())
}

/// Records the mesh's colour in the figures, and where it came from: the file's material
/// (an OBJ's `Kd`), or the default glaze.
pub fn note_color(figures: &mut Figures, scene: &Scene) {
    let from = if scene.mesh().color.is_some() {
        "material file (Kd)"
    } else {
        "default"
    };
    figures
        .set("material_color", scene.material.color.to_array())
        .set("material_color_from", from);
}

/// `scene` with its mesh traced as `args` ask (`--geometry`, `--refine`).
pub fn with_geometry(scene: Scene, args: &CommonArgs) -> Result<Scene> {
    scene.with_geometry(args.geometry, args.refine)
}

/// `mesh` as `args` ask, for chapters that measure triangles themselves (4, 8, 9): refined and
/// curved (by its angle-weighted vertex normals) for phong and pn; exact is an error naming
/// `chapter`, whose measurement needs triangles.
pub fn curved_mesh(mesh: Mesh, args: &CommonArgs, chapter: &str) -> Result<Mesh> {
    if args.geometry == Geometry::Exact {
        return Err(Error::new(format!(
            "--geometry exact: {chapter} measures triangles, and the exact surface has none \
             (use mesh, phong or pn; chapter 10 measures the exact surface)"
        )));
    }
    match args.geometry.curving() {
        Some(curving) => Ok(curved::refine_by_vertex_normals(&mesh, curving, args.refine)?.mesh),
        None => Ok(mesh),
    }
}

/// Records what the mesh was traced as: the geometry, the refinement (curved meshes only) and
/// the triangles traced (none on the exact surface).
pub fn note_geometry(figures: &mut Figures, args: &CommonArgs, scene: &Scene) {
    let curved = args.geometry.curving().is_some();
    let traced = (!scene.world.is_exact()).then(|| scene.mesh().triangles.len());
    figures
        .set("geometry", args.geometry)
        .set("refine", curved.then_some(args.refine))
        .set("triangles_traced", traced);
}

/// The teapot at tessellation 8: the mesh most chapters use unless told otherwise.
pub const DEFAULT_MESH: (&str, u32) = ("teapot", 8);

/// Loads the mesh `args` name (or `default`) through the registry, printing the loader's
/// warnings to stderr.
pub fn load(args: &CommonArgs, default: (&str, u32)) -> Result<Mesh> {
    load_named(args.mesh_or(default.0), args.tessellation_or(default.1))
}

/// Loads mesh `name` at tessellation `n` through the registry, printing its warnings.
pub fn load_named(name: &str, n: u32) -> Result<Mesh> {
    let loaded = registry::load_named(name, n)?;
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    Ok(loaded.mesh)
}
