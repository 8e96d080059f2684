//! Chapter 10 — the silhouette: the exact teapot traced directly, and meshes curved by Phong
//! tessellation and PN triangles, all measured against the exact surface.
//!
//! After chapter 5 the facets are gone but the outline is still a polygon. Here the reference is
//! no longer a fine mesh: it is Newell's 32 Bézier patches, traced with no tessellation. Every
//! rung (flat mesh, smooth mesh, Phong, PN) at teapot tessellations 1 … 16 is measured against
//! it: the silhouette (pixels whose hit or miss differs), the largest distance to the surface,
//! the shading normal's error, the shadow terminator, and the cost.

use super::goldens::{Golden, GOLDEN_SAMPLES, GOLDEN_SIZE, TOLERANCE};
use crate::error::Result;
use crate::geometry::adaptive::teapot_adaptive;
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::Weighting;
use crate::geometry::teapot::teapot;
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::io::files::{beside, write_image};
use crate::measure::adaptive_rates::{adaptive_rates, RatePlanner, View, ADAPTIVE_WEIGHTING};
use crate::measure::cost::elapsed_ms;
use crate::measure::normal_error::{exact_surface_error, normal_error};
use crate::measure::position_error::max_distance_to_patches;
use crate::measure::silhouette::{silhouette_error, world_mask, Mask};
use crate::render::scene::Scene;
use crate::render::surface_point::Interpolation;
use crate::trace::world::TracedAs;
use image::RgbImage;
use std::time::Instant;

mod cost;
mod picture;
mod tables;
pub use cost::{exact_figures, ExactFigures};
pub use picture::{marked_panel, strip};
pub use tables::{table, table_text};

/// Teapot tessellations measured.
pub const TESSELLATIONS: [u32; 5] = [1, 2, 4, 8, 16];
/// The tessellation the picture shows: coarse enough that every outline is visibly wrong.
pub const PICTURE_TESSELLATION: u32 = 2;
/// The teapot the exact scene is framed by (its camera, lights and ground frame every rung).
const FRAMING_TESSELLATION: u32 = 8;
/// A blocked shadow ray counts as the terminator's when its blocker is this near its start, as a
/// fraction of the teapot's height: one distance for every rung, since the exact surface has no
/// facets to measure by. What the exact surface still shows is real contact shadow.
pub const TERMINATOR_RADIUS: f32 = 0.25;
/// Timed passes over the primary rays per rung; the median is reported.
const TIMING_REPS: usize = 3;
/// Where the stability counts move the teapot (along each axis).
pub const STABILITY_OFFSETS: [f64; 2] = [0.0, 1e3];

/// One rung: what the teapot is traced as, and how it is shaded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rung {
    /// mesh, phong, pn or exact.
    pub geometry: TracedAs,
    /// Flat (face normals) or smooth (corner normals blended); the exact surface has its own.
    pub smooth: bool,
}

/// The rungs, coarsest idea first.
pub const RUNGS: [Rung; 4] = [
    Rung {
        geometry: TracedAs::Mesh,
        smooth: false,
    },
    Rung {
        geometry: TracedAs::Mesh,
        smooth: true,
    },
    Rung {
        geometry: TracedAs::Phong,
        smooth: true,
    },
    Rung {
        geometry: TracedAs::Pn,
        smooth: true,
    },
];

impl Rung {
    /// The exact surface.
    pub const EXACT: Rung = Rung {
        geometry: TracedAs::Exact,
        smooth: true,
    };

    /// What a picture's panel says it is: "flat, n = 2", "Phong, n = 2", "exact".
    pub fn label(&self, n: u32) -> String {
        match (self.geometry, self.smooth) {
            (TracedAs::Exact, _) => "exact".into(),
            (TracedAs::Phong, _) => format!("Phong, n = {n}"),
            (TracedAs::Pn, _) => format!("PN, n = {n}"),
            (TracedAs::Mesh, _) => format!("{}, n = {n}", self.shading()),
        }
    }

    /// flat, smooth or exact.
    pub fn shading(&self) -> &'static str {
        match (self.geometry, self.smooth) {
            (TracedAs::Exact, _) => "exact",
            (_, true) => "smooth",
            (_, false) => "flat",
        }
    }
}

/// The exact teapot in the standard scene: the reference every rung is framed by and
/// measured against.
pub fn reference_scene() -> Result<Scene> {
    let framing = teapot(FRAMING_TESSELLATION)?;
    Scene::smooth(framing, Weighting::Area, None, Interpolation::Barycentric)
        .with_geometry(TracedAs::Exact, 1)
}

/// The teapot at tessellation `n` traced as `rung` (curved meshes refined `refine` times), in
/// the reference's camera, lights and ground.
pub fn rung_scene(reference: &Scene, rung: Rung, n: u32, refine: u32) -> Result<Scene> {
    rung_scene_on(reference, rung, teapot(n)?, Weighting::Area, refine)
}

/// `mesh` (a teapot, uniform or adaptive) traced as `rung`, smooth rungs with vertex normals
/// by `weighting`, in the reference's camera, lights and ground.
fn rung_scene_on(
    reference: &Scene,
    rung: Rung,
    mesh: Mesh,
    weighting: Weighting,
    refine: u32,
) -> Result<Scene> {
    let scene = if rung.smooth {
        Scene::smooth(mesh, weighting, None, Interpolation::Barycentric)
    } else {
        Scene::standard(mesh)
    }
    .with_geometry(rung.geometry, refine)?;
    let mut scene = Scene {
        camera: reference.camera,
        lights: reference.lights.clone(),
        ..scene
    };
    scene.take_props_of(reference);
    Ok(scene)
}

/// One line of the table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    /// mesh, phong, pn or exact.
    pub geometry: TracedAs,
    /// flat, smooth or exact.
    pub shading: &'static str,
    /// Teapot tessellation (none for the exact surface and the adaptive teapot).
    pub tessellation: Option<u32>,
    /// The adaptive teapot's budget on the p95 normal error (`--adaptive`; chapter 11).
    pub adaptive_deg: Option<f64>,
    /// Sub-triangles per triangle edge (curved meshes; 1 for the mesh; none for exact).
    pub refine: Option<u32>,
    /// Triangles traced (none for the exact surface).
    pub triangles: Option<usize>,
    /// Object pixels of the exact render.
    pub object_pixels: usize,
    /// Pixels whose hit or miss differs from the exact render.
    pub silhouette_pixels: usize,
    /// `silhouette_pixels` per 1000 object pixels.
    pub silhouette_per_mille: f64,
    /// Largest distance from the geometry to the exact surface (sampled on every triangle;
    /// for the exact surface, from each hit to the ray), as a fraction of the teapot's height.
    pub max_position_error: f64,
    /// Mean angle between the shading normal and the exact normal at hit pixels, in degrees.
    pub mean_deg: f64,
    /// Its 95th percentile.
    pub p95_deg: f64,
    /// Its largest value.
    pub max_deg: f64,
    /// Lit-side shadow samples blocked within `TERMINATOR_RADIUS` of their start, in percent.
    pub terminator_percent: f64,
    /// Time to refine and build the hierarchy (or the patches' quadtrees), in milliseconds.
    pub build_ms: f64,
    /// Time per primary ray (pixel centres), in nanoseconds: the median of `TIMING_ROUNDS`
    /// rounds, each timing every row of its table once.
    pub ns_per_ray: f64,
    /// Bytes the tracer holds (BVH nodes or quadtrees; not the mesh).
    pub tracer_bytes: usize,
}

/// The reference's figures every rung is measured against: its hit mask and the teapot's
/// height, computed once.
struct Truth {
    mask: Mask,
    height: f64,
}

impl Truth {
    fn of(reference: &Scene, size: (u32, u32)) -> Truth {
        Truth {
            mask: world_mask(&reference.world, &reference.camera, size.0, size.1),
            height: teapot_height(reference),
        }
    }
}

/// Every rung on chapter 11's adaptive teapot for `budget_deg` (and `px`), planned at the
/// reference's camera and `size`, smooth rungs shaded as chapter 11 shades (`ADAPTIVE_WEIGHTING`,
/// so the smooth row meets the budget): what do curved meshes do for an outline the plan
/// did not pay for?
pub fn adaptive_rows(
    reference: &Scene,
    budget_deg: f64,
    px: Option<f64>,
    refine: u32,
    size: (u32, u32),
) -> Result<Vec<Row>> {
    let exact = Truth::of(reference, size);
    let view = View {
        camera: reference.camera,
        width: size.0,
        height: size.1,
    };
    let mut planner = RatePlanner::new(view, ADAPTIVE_WEIGHTING);
    // The rates only: each rung builds its own mesh, timed, as the uniform rows do.
    let (rates, _) = adaptive_rates(&mut planner, budget_deg, px)?;
    let (mut rows, mut scenes) = (Vec::new(), Vec::new());
    for rung in RUNGS {
        let start = Instant::now();
        let mesh = teapot_adaptive(&rates)?;
        let scene = rung_scene_on(reference, rung, mesh, ADAPTIVE_WEIGHTING, refine)?;
        let build_ms = elapsed_ms(start);
        rows.push(Row {
            build_ms,
            tessellation: None,
            adaptive_deg: Some(budget_deg),
            ..measure(&scene, rung, 0, refine, &exact, size)
        });
        scenes.push(scene);
    }
    cost::time_interleaved(&mut rows, &scenes, size);
    Ok(rows)
}

/// Measures `scene` (rung `rung` at tessellation `n`) against the exact surface.
fn measure(scene: &Scene, rung: Rung, n: u32, refine: u32, truth: &Truth, size: (u32, u32)) -> Row {
    let (w, h) = size;
    let (exact, height) = (&truth.mask, truth.height);
    let silhouette = silhouette_error(exact, &world_mask(&scene.world, &scene.camera, w, h));
    let is_exact = scene.world.is_exact();
    let (position, normals) = if is_exact {
        exact_surface_error(scene, size.0, size.1)
    } else {
        let position = max_distance_to_patches(scene.mesh()).unwrap_or(f64::NAN);
        (position, normal_error(scene, w, h, &scene.normals))
    };
    let near = super::ch06_reflective::Near::Distance(TERMINATOR_RADIUS * height as f32);
    let terminator = super::ch06_reflective::terminator_row(scene, n, size, near);
    let curved = rung.geometry.curving().is_some();
    Row {
        geometry: rung.geometry,
        shading: rung.shading(),
        tessellation: (!is_exact).then_some(n),
        adaptive_deg: None,
        refine: (!is_exact).then_some(if curved { refine } else { 1 }),
        triangles: (!is_exact).then(|| scene.mesh().triangles.len()),
        object_pixels: silhouette.object_pixels,
        silhouette_pixels: silhouette.silhouette_pixels,
        silhouette_per_mille: round(silhouette.silhouette_per_mille, 3),
        max_position_error: significant(position / height),
        mean_deg: round(normals.mean_deg, 4),
        p95_deg: round(normals.p95_deg, 4),
        max_deg: round(normals.max_deg, 4),
        terminator_percent: terminator.blocked_percent,
        build_ms: 0.0,
        ns_per_ray: 0.0, // Timed with its neighbours afterwards (`cost::time_interleaved`).
        tracer_bytes: scene.world.tracer_bytes(),
    }
}

/// The teapot's height (its exact bounds' y extent).
fn teapot_height(scene: &Scene) -> f64 {
    let bounds = scene.mesh().surface.exact_bounds();
    bounds.map_or(1.0, |b| b.extent().y as f64)
}

/// `x` rounded to `digits` decimals (figures that noise would churn).
fn round(x: f64, digits: i32) -> f64 {
    let k = 10f64.powi(digits);
    (x * k).round() / k
}

/// `x` to three significant digits.
fn significant(x: f64) -> f64 {
    format!("{x:.2e}").parse().unwrap_or(x)
}

/// The golden of one panel of the strip: rung `rung` at the picture's tessellation.
fn panel_golden_scene(rung: Rung) -> Result<Scene> {
    let reference = reference_scene()?;
    rung_scene(
        &reference,
        rung,
        PICTURE_TESSELLATION,
        crate::io::cli::DEFAULT_REFINE,
    )
}

/// A marked panel at the golden size.
fn golden_panel(scene: &Scene) -> RgbImage {
    marked_panel(scene, GOLDEN_SIZE, GOLDEN_SAMPLES)
}

macro_rules! panel_golden {
    ($name:literal, $rung:expr) => {
        Golden {
            name: $name,
            scene: || panel_golden_scene($rung),
            picture: golden_panel,
            tolerance: TOLERANCE,
        }
    };
}

/// The flat n = 2 teapot, its outline's difference from the exact one marked.
pub const FLAT: Golden = panel_golden!("ch10_flat", RUNGS[0]);
/// The smooth n = 2 teapot: smooth shading, the same polygonal outline.
pub const SMOOTH: Golden = panel_golden!("ch10_smooth", RUNGS[1]);
/// The n = 2 teapot curved by Phong tessellation.
pub const PHONG: Golden = panel_golden!("ch10_phong", RUNGS[2]);
/// The n = 2 teapot curved as PN triangles.
pub const PN: Golden = panel_golden!("ch10_pn", RUNGS[3]);
/// The exact teapot (nothing to mark).
pub const EXACT: Golden = panel_golden!("ch10_exact", Rung::EXACT);

/// Runs chapter 10: the table (measured at `measured_size`, or the image size), the exact
/// intersector's figures, and the strip (five panels, each half the image size).
pub fn run(args: &CommonArgs, measured_size: Option<(u32, u32)>) -> Result<Figures> {
    let mut f = Figures::new("ch10_curved_silhouettes");
    super::common::refuse_export(
        args,
        "chapter 10",
        "export one rung with chapter 5 and --tessellation 2 --geometry phong or pn",
    )?;
    let size = measured_size.unwrap_or((args.width, args.height));
    let panel = ((args.width / 2).max(1), (args.height / 2).max(1));
    eprintln!(
        "chapter 10: {} rungs x {} tessellations and the exact surface, at {}x{}",
        RUNGS.len(),
        TESSELLATIONS.len(),
        size.0,
        size.1
    );
    let reference = reference_scene()?.seen_from(args.view);
    let mut rows = table(&reference, &TESSELLATIONS, args.refine, size)?;
    if let Some(budget) = args.adaptive {
        // Before the exact surface's row, which stays last.
        let at = rows.len() - 1;
        rows.splice(
            at..at,
            adaptive_rows(&reference, budget, args.adaptive_px, args.refine, size)?,
        );
    }
    let exact = exact_figures(&reference, size)?;
    let mut panels = Vec::new();
    for rung in RUNGS.into_iter().chain([Rung::EXACT]) {
        let scene = rung_scene(&reference, rung, PICTURE_TESSELLATION, args.refine)?;
        let image = marked_panel(&scene, panel, args.samples);
        panels.push((image, rung.label(PICTURE_TESSELLATION)));
    }
    let path = args.out_path("ch10_curved_silhouettes");
    write_image(&path, &strip(&panels))?;
    let chart_path = beside(&path, "silhouette_vs_cost", "png");
    picture::silhouette_chart(&rows, exact.ns_per_ray, &chart_path)?;
    f.set_with_table("rows", &rows, table_text(&rows))
        .set("exact", &exact)
        .set("exact_ratio_to_mesh_n8", exact.ratio_to_mesh_n8)
        .set("refine", args.refine)
        .set("picture_tessellation", PICTURE_TESSELLATION)
        .set("terminator_radius_of_height", TERMINATOR_RADIUS)
        .set("measured_width", size.0)
        .set("measured_height", size.1)
        .set("view", args.view)
        .set("image", path.display().to_string())
        .set("chart", chart_path.display().to_string());
    Ok(f)
}
