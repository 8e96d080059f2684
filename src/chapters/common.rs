//! What every chapter does the same way: load its mesh through the registry (printing the
//! loader's warnings), render and write its image, and say where the mesh's colour came from.

use crate::error::{Error, Result};
use crate::geometry::adaptive::Rates;
use crate::geometry::curved;
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::Weighting;
use crate::geometry::registry::{self, MeshName};
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::io::files::write_image;
use crate::measure::adaptive_rates::{adaptive_teapot, standard_view, RatePlanner, View};
use crate::measure::cost::elapsed_ms;
use crate::render::camera::render;
use crate::render::scene::Scene;
use crate::trace::world::TracedAs;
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

/// `scene` as `args` ask: its mesh traced as `--geometry` (and `--refine`) say, seen from
/// `--view`.
pub fn with_flags_geometry_and_view(scene: Scene, args: &CommonArgs) -> Result<Scene> {
    Ok(scene
        .with_geometry(args.geometry, args.refine)?
        .seen_from(args.view))
}

/// `mesh` as `args` ask, for chapters that measure triangles themselves (4, 8, 9): refined and
/// curved (by its angle-weighted vertex normals) for phong and pn; exact is an error naming
/// `chapter`, whose measurement needs triangles.
pub fn curved_mesh(mesh: Mesh, args: &CommonArgs, chapter: &str) -> Result<Mesh> {
    if args.geometry == TracedAs::Exact {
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

/// Records what the mesh was traced as and from where: the geometry, the refinement (curved
/// meshes only), the triangles traced (none on the exact surface), the adaptive budget, if
/// any, the view and the image size (every figure measured at the camera is at that size).
pub fn note_geometry(figures: &mut Figures, args: &CommonArgs, scene: &Scene) {
    let curved = args.geometry.curving().is_some();
    let traced = (!scene.world.is_exact()).then(|| scene.mesh().triangles.len());
    figures
        .set("view", args.view)
        .set("geometry", args.geometry)
        .set("refine", curved.then_some(args.refine))
        .set("triangles_traced", traced)
        .set("adaptive_deg", args.adaptive)
        .set("adaptive_px", args.adaptive_px)
        .set("width", args.width)
        .set("height", args.height);
}

/// What another renderer needs to draw `scene` as this chapter does (the Mitsuba comparison
/// in `benches/` reads it): the camera, the point lights and the ground's height.
pub fn note_scene(figures: &mut Figures, scene: &Scene) {
    let (camera, ground) = (&scene.camera, scene.world.props().ground);
    let lights: Vec<_> = scene
        .lights
        .iter()
        .map(|l| serde_json::json!({ "position": l.position.to_array(), "intensity": l.intensity.to_array() }))
        .collect();
    figures
        .set(
            "camera",
            serde_json::json!({
                "eye": camera.eye.to_array(),
                "target": camera.target().to_array(),
                "vertical_fov_deg": camera.vertical_fov_deg(),
            }),
        )
        .set("lights", lights)
        .set("ground_height", ground.map(|g| g.height));
}

/// The tessellation a chapter's figures report: `--tessellation` or the default, none when
/// `--adaptive` chose rates per patch instead.
pub fn tessellation_figure(args: &CommonArgs, default: u32) -> Option<u32> {
    args.adaptive
        .is_none()
        .then(|| args.tessellation_or(default))
}

/// The teapot at tessellation 8: the mesh most chapters use unless told otherwise.
pub const DEFAULT_MESH: (&str, u32) = ("teapot", 8);

/// The vertex weighting chapters smooth-shade with unless told otherwise (`Scene::smooth`'s
/// callers): what `--adaptive` plans for in them.
pub const CHAPTER_WEIGHTING: Weighting = Weighting::Area;

/// Loads the mesh `args` name (or `default`) through the registry, printing the loader's
/// warnings to stderr; with `--adaptive`, the adaptive teapot for that budget, planned for
/// the chapters' smooth shading (`CHAPTER_WEIGHTING`).
pub fn load(args: &CommonArgs, default: (&str, u32)) -> Result<Mesh> {
    load_shaded(args, default, CHAPTER_WEIGHTING)
}

/// `load` for a chapter that smooth-shades with `weighting`: `--adaptive` plans for it, so
/// the budget holds as the chapter measures it.
pub fn load_shaded(args: &CommonArgs, default: (&str, u32), weighting: Weighting) -> Result<Mesh> {
    match (args.adaptive, args.adaptive_px) {
        (Some(deg), _) => Ok(adaptive_mesh(args, default.0, deg, weighting)?.0),
        // A bound on the adaptive teapot's chords means nothing for a uniform mesh.
        (None, Some(_)) => Err(Error::new(
            "--adaptive-px bounds the adaptive teapot's chords: give --adaptive DEG as well",
        )),
        (None, None) => load_named(args.mesh_or(default.0), args.tessellation_or(default.1)),
    }
}

/// The adaptive teapot `--adaptive DEG` (and `--adaptive-px`) ask for, planned at the
/// chapter's camera (`--view`) and image size for smooth shading with `weighting`, and its
/// rates per patch.
pub fn adaptive_mesh(
    args: &CommonArgs,
    default: &str,
    deg: f64,
    weighting: Weighting,
) -> Result<(Mesh, Vec<Rates>)> {
    let name = args.mesh_or(default);
    if MeshName::parse(name)? != MeshName::Teapot {
        return Err(Error::new(format!(
            "--adaptive: only the teapot has patches to tessellate adaptively, not '{name}'"
        )));
    }
    let standard = standard_view(args.width, args.height)?;
    let view = View {
        camera: standard.camera.orbit(args.view.direction()),
        ..standard
    };
    let mut planner = RatePlanner::new(view, weighting);
    let (mesh, rates, step) = adaptive_teapot(&mut planner, deg, args.adaptive_px)?;
    eprintln!(
        "adaptive: {} triangles for {deg}° with {} weights (measured p95 {:.3}° at {}×{})",
        mesh.triangles.len(),
        weighting.name(),
        step.measured.p95_deg,
        args.width,
        args.height
    );
    Ok((mesh, rates))
}

/// Loads mesh `name` at tessellation `n` through the registry, printing its warnings.
pub fn load_named(name: &str, n: u32) -> Result<Mesh> {
    let loaded = registry::load_named(name, n)?;
    for w in &loaded.warnings {
        eprintln!("warning: {w}");
    }
    Ok(loaded.mesh)
}

/// With `--export-obj PATH`: writes the mesh `scene` traces, with its shading normals, as OBJ
/// (atomically, as images are), and records the path. The exact surface has no mesh to write.
pub fn export_obj(figures: &mut Figures, args: &CommonArgs, scene: &Scene) -> Result<()> {
    let Some(path) = &args.export_obj else {
        return Ok(());
    };
    if scene.world.is_exact() {
        return Err(Error::new(format!(
            "--export-obj {}: --geometry exact traces the surface itself, not a mesh",
            path.display()
        )));
    }
    let text = crate::geometry::obj::to_obj_text(scene.mesh(), scene.normals.corners());
    crate::io::files::write_atomic(path, text.as_bytes())?;
    figures.set("exported_obj", path.display().to_string());
    Ok(())
}

/// For chapters that trace many meshes and no one of them is *the* mesh: `--export-obj` is
/// a one-line error before any work, naming the chapter that would export it.
pub fn refuse_export(args: &CommonArgs, chapter: &str, instead: &str) -> Result<()> {
    match &args.export_obj {
        Some(path) => Err(Error::new(format!(
            "--export-obj {}: {chapter} traces many meshes; {instead}",
            path.display()
        ))),
        None => Ok(()),
    }
}
