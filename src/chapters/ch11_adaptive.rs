//! Chapter 11 — model no more than the scene needs: each teapot patch tessellated at its own
//! rates along u and v, chosen to meet a budget on smooth shading's normal error (the p95 over
//! hit pixels) with as few triangles as the measurement allows, against the coarsest uniform
//! n that meets the same budget. Rates come from `measure::adaptive_rates`; the crack-free
//! mesh from `geometry::adaptive`.

mod baseline;
pub mod picture;
pub use baseline::{best_uniform_both, coarsest_uniform, BestUniform, UniformSearch};
pub use picture::wire_pair;
mod cameras;
mod tables;
pub use cameras::{camera_rows, CameraRow};

use tables::pixel_bound_rows;
pub use tables::{camera_table, pixel_bound_table, table};

use super::goldens::{Golden, GOLDEN_SAMPLES, GOLDEN_SIZE, TOLERANCE};
use crate::chapters::ch09_stability::{leak_row, TRANSFORMS};
use crate::error::{Error, Result};
use crate::geometry::adaptive::{teapot_adaptive, Rates};
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::{vertex_normals, Weighting};
use crate::geometry::teapot::{part_of_patch, teapot};
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::io::files::write_image;
use crate::measure::adaptive_rates::{
    adaptive_rates, adaptive_teapot, patch_errors, shaded_scene, RatePlanner, View,
    ADAPTIVE_WEIGHTING, FRAMING_TESSELLATION,
};
use crate::measure::cost::elapsed_ms;
use crate::measure::silhouette::{exact_mask, mesh_mask, silhouette_error};
use crate::measure::stats::{angle_deg, AngleStats};
use crate::render::camera::render;
use crate::render::scene::{framing_camera_from, Scene, STANDARD_DIRECTION};
use crate::trace::patches::ExactPatches;
use crate::trace::triangle::TriangleTest;
use glam::Vec3;
use image::RgbImage;
use std::time::Instant;

/// The budgets the chapter meets, in degrees.
pub const BUDGETS: [f64; 4] = [4.0, 2.0, 1.0, 0.5];

/// The budget the picture shows.
pub const PICTURE_BUDGET: f64 = 4.0;

/// The view from camera `direction` at `width × height`, framing the teapot as chapter 10 does.
pub fn view_from(direction: Vec3, width: u32, height: u32) -> Result<View> {
    let bounds = teapot(FRAMING_TESSELLATION)?.framing_bounds();
    Ok(View {
        camera: framing_camera_from(bounds, direction),
        width,
        height,
    })
}

/// What one mesh measured.
#[derive(Debug, Clone, serde::Serialize)]
pub struct MeshFigures {
    /// Uniform n (none for the adaptive mesh).
    pub tessellation: Option<u32>,
    /// Triangles.
    pub triangles: usize,
    /// Vertices.
    pub vertices: usize,
    /// Building the mesh and its hierarchy.
    pub build_ms: f64,
    /// Rendering it at the view (smooth, lit, the chapter's samples).
    pub render_ms: f64,
    /// Smooth shading's error at hit pixels.
    #[serde(flatten)]
    pub error: AngleStats,
    /// The part where the largest error is: body, handle, spout or lid.
    pub max_part: &'static str,
    /// The largest angle between a vertex normal and the exact normal there.
    pub vertex_max_deg: f64,
    /// Pixels whose coverage differs from the exact surface's.
    pub silhouette_pixels: usize,
    /// Chapter 9's watertight rays that slip through (at the origin).
    pub leaks: usize,
}

/// The part names of `part_of_patch`.
const PARTS: [&str; 4] = ["body", "handle", "spout", "lid"];

/// Smooth shading's error over a teapot scene's hit pixels at `view`, and the part where the
/// largest is.
fn error_and_worst_part(scene: &Scene, view: &View) -> (AngleStats, &'static str) {
    let errors = patch_errors(scene, view);
    let worst = errors.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
    let all: Vec<f64> = errors.iter().map(|e| e.1).collect();
    let part = worst.map_or("none", |(patch, _)| PARTS[part_of_patch(patch) as usize]);
    (AngleStats::of(&all), part)
}

/// Measures `mesh` (built by `build`, timed) at `view`.
fn measure_mesh(
    build: impl FnOnce() -> Result<Mesh>,
    tessellation: Option<u32>,
    view: &View,
    weighting: Weighting,
    exact: &[bool],
    samples: u32,
) -> Result<(MeshFigures, Scene)> {
    let start = Instant::now();
    let scene = shaded_scene(build()?, view, weighting);
    let build_ms = elapsed_ms(start);
    let start = Instant::now();
    render(&scene, view.width, view.height, samples);
    let render_ms = elapsed_ms(start);
    let mesh = scene.mesh();
    let (error, max_part) = error_and_worst_part(&scene, view);
    let (normals, _) = vertex_normals(mesh, weighting);
    let vertex_max_deg = mesh
        .true_normals
        .iter()
        .flatten()
        .zip(&normals)
        .map(|(t, n)| angle_deg(*t, *n))
        .fold(0.0, f64::max);
    let bvh = scene
        .world
        .bvh()
        .ok_or_else(|| Error::new("chapter 11 traces meshes"))?;
    let mask = mesh_mask(bvh, &view.camera, view.width, view.height);
    let figures = MeshFigures {
        tessellation,
        triangles: mesh.triangles.len(),
        vertices: mesh.positions.len(),
        build_ms,
        render_ms,
        error,
        max_part,
        vertex_max_deg,
        silhouette_pixels: silhouette_error(exact, &mask).silhouette_pixels,
        leaks: leak_row(mesh, &TRANSFORMS[0], TriangleTest::Watertight).leaks,
    };
    Ok((figures, scene))
}

/// One budget's comparison.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BudgetRow {
    /// The budget on the p95, in degrees.
    pub budget_deg: f64,
    /// The best uniform mesh meeting it under any weighting: the baseline.
    pub best_uniform: BestUniform,
    /// What the best uniform mesh measured, shaded with its weighting.
    pub uniform: MeshFigures,
    /// The best uniform mesh's triangles per adaptive triangle.
    pub ratio_to_best_uniform: f64,
    /// The adaptive mesh for it.
    pub adaptive: AdaptiveFigures,
    /// Adaptive triangles whose face is turned more than 90° from the surface.
    pub folds: usize,
    /// The adaptive mesh with the screen-space bound as well (`--adaptive-px`).
    pub pixel_bound: PixelBoundFigures,
}

/// The outline's bound in pixels the table shows beside the normal budget: about one pixel,
/// as RenderMan dices.
pub const PIXEL_BOUND_PX: f64 = 1.0;

/// The adaptive mesh for a budget with each patch's chords also held within `px` pixels.
#[derive(Debug, Clone, serde::Serialize)]
pub struct PixelBoundFigures {
    /// The bound on chord deviation, in pixels at the view.
    pub px: f64,
    /// What it measured.
    #[serde(flatten)]
    pub mesh: MeshFigures,
    /// The best uniform mesh meeting both the p95 and this mesh's outline error.
    pub best_uniform: BestUniform,
    /// That uniform mesh's silhouette pixels.
    pub best_uniform_silhouette_pixels: usize,
    /// Its triangles per triangle of this mesh.
    pub ratio_to_best_uniform: f64,
}

/// The adaptive mesh's figures, with its rates and what planning took.
#[derive(Debug, Clone, serde::Serialize)]
pub struct AdaptiveFigures {
    /// What it measured.
    #[serde(flatten)]
    pub mesh: MeshFigures,
    /// Rates per patch, in patch order.
    pub patch_rates: Vec<Rates>,
    /// Choosing the rates (seeing, predicting and measuring), for this budget and the rungs
    /// above it not yet reached (as long as that took where it was done: see `RatePlanner`).
    pub plan_ms: f64,
    /// Meshes the planner built and measured for this budget's rung.
    pub tries: u32,
}

/// Every budget at one view: uniform against adaptive.
pub fn budget_table(view: &View, px: Option<f64>, samples: u32) -> Result<Vec<BudgetRow>> {
    let exact = exact_mask(
        &ExactPatches::new(crate::geometry::teapot::teapot_patches()),
        &view.camera,
        view.width,
        view.height,
    );
    let mut planner = RatePlanner::new(*view, ADAPTIVE_WEIGHTING);
    // The planner's time up to the rung above, to tell each budget's own share.
    let mut spent_ms = 0.0;
    let mut rows = Vec::new();
    let mut search = UniformSearch::new();
    for &budget in &BUDGETS {
        eprintln!("chapter 11: {budget}° at {}×{}", view.width, view.height);
        let best_uniform = search.best(budget, view)?;
        let n = best_uniform.tessellation;
        let (uniform, _) = measure_mesh(
            || teapot(n),
            Some(n),
            view,
            best_uniform.weighting,
            &exact,
            samples,
        )?;
        let (rates, step) = adaptive_rates(&mut planner, budget, px)?;
        let plan_ms = step.spent_ms - spent_ms;
        spent_ms = planner.plan(budget)?.spent_ms;
        let measure_adaptive = |rates: &[Rates]| {
            let build = || teapot_adaptive(rates);
            measure_mesh(build, None, view, ADAPTIVE_WEIGHTING, &exact, samples)
        };
        let (adaptive, adaptive_scene) = measure_adaptive(&rates)?;
        let bound = PIXEL_BOUND_PX.min(px.unwrap_or(f64::INFINITY));
        let (bounded, _) = adaptive_rates(&mut planner, budget, Some(bound))?;
        let (bounded, _) = measure_adaptive(&bounded)?;
        let (both, both_outline) = best_uniform_both(
            budget,
            &best_uniform,
            bounded.silhouette_pixels,
            view,
            &exact,
        )?;
        rows.push(BudgetRow {
            pixel_bound: PixelBoundFigures {
                px: bound,
                ratio_to_best_uniform: both.triangles as f64 / bounded.triangles.max(1) as f64,
                best_uniform: both,
                best_uniform_silhouette_pixels: both_outline,
                mesh: bounded,
            },
            budget_deg: budget,
            ratio_to_best_uniform: best_uniform.triangles as f64 / adaptive.triangles.max(1) as f64,
            best_uniform,
            folds: adaptive_scene.mesh().folded_triangles().len(),
            uniform,
            adaptive: AdaptiveFigures {
                mesh: adaptive,
                patch_rates: rates,
                plan_ms,
                tries: step.tries,
            },
        });
    }
    Ok(rows)
}

/// The adaptive teapot for `budget` at `view`, shaded.
pub fn adaptive_scene(view: &View, budget: f64) -> Result<Scene> {
    let mut planner = RatePlanner::new(*view, ADAPTIVE_WEIGHTING);
    let (mesh, _, _) = adaptive_teapot(&mut planner, budget, None)?;
    Ok(shaded_scene(mesh, view, ADAPTIVE_WEIGHTING))
}

/// The best uniform teapot for `budget` at `view`, shaded with the weighting that got there.
pub fn uniform_scene(view: &View, budget: f64) -> Result<Scene> {
    let best = UniformSearch::new().best(budget, view)?;
    Ok(shaded_scene(
        teapot(best.tessellation)?,
        view,
        best.weighting,
    ))
}

fn golden_view() -> Result<View> {
    view_from(STANDARD_DIRECTION, GOLDEN_SIZE.0, GOLDEN_SIZE.1)
}

fn golden_wire(scene: &Scene) -> RgbImage {
    picture::wireframe(scene, GOLDEN_SIZE.0, GOLDEN_SIZE.1, GOLDEN_SAMPLES)
}

/// The adaptive teapot at 4°, planned at the golden size, wireframed.
pub const ADAPTIVE_WIRE: Golden = Golden {
    name: "ch11_adaptive_wire",
    scene: || adaptive_scene(&golden_view()?, PICTURE_BUDGET),
    picture: golden_wire,
    tolerance: TOLERANCE,
};

/// The coarsest uniform teapot meeting 4° at the golden size, wireframed.
pub const UNIFORM_WIRE: Golden = Golden {
    name: "ch11_uniform_wire",
    scene: || uniform_scene(&golden_view()?, PICTURE_BUDGET),
    picture: golden_wire,
    tolerance: TOLERANCE,
};

/// Runs chapter 11 at `args`' size (or `measured_size`): the budget table at the standard
/// camera, the check at the two other cameras, and the wireframe picture.
pub fn run(args: &CommonArgs, measured_size: Option<(u32, u32)>) -> Result<Figures> {
    let mut f = Figures::new("ch11_adaptive");
    if args.view != crate::render::scene::Viewpoint::Standard {
        return Err(Error::new(format!(
            "--view {}: chapter 11 plans and measures at every view itself (its cameras \
             table); its picture is the standard view",
            args.view.name()
        )));
    }
    let (w, h) = measured_size.unwrap_or((args.width, args.height));
    let standard = view_from(STANDARD_DIRECTION, w, h)?;
    let rows = budget_table(&standard, args.adaptive_px, args.samples)?;
    let cameras = camera_rows((w, h), args.adaptive_px)?;
    let panel = ((args.width / 2).max(1), (args.height / 2).max(1));
    // The picture's two meshes are the table's at its budget, built again from its figures.
    let shown = rows
        .iter()
        .find(|r| r.budget_deg == PICTURE_BUDGET)
        .ok_or_else(|| Error::new("chapter 11's picture budget is one of its budgets"))?;
    let adaptive = shaded_scene(
        teapot_adaptive(&shown.adaptive.patch_rates)?,
        &standard,
        ADAPTIVE_WEIGHTING,
    );
    super::common::export_obj(&mut f, args, &adaptive)?;
    let best = &shown.best_uniform;
    let uniform = shaded_scene(teapot(best.tessellation)?, &standard, best.weighting);
    let labels = [
        format!(
            "adaptive {PICTURE_BUDGET}°, {} triangles",
            adaptive.mesh().triangles.len()
        ),
        format!(
            "best uniform: {} n = {}, {} triangles",
            best.weighting.name(),
            best.tessellation,
            uniform.mesh().triangles.len()
        ),
    ];
    let image = wire_pair(
        [(&adaptive, &labels[0]), (&uniform, &labels[1])],
        panel,
        args.samples,
    );
    let path = args.out_path("ch11_adaptive");
    write_image(&path, &image)?;
    let (min_best, folds_total) = tables::baseline_summary(&rows, &cameras);
    let met = rows
        .iter()
        .all(|r| r.adaptive.mesh.error.p95_deg <= r.budget_deg)
        && cameras.iter().all(|c| c.error.p95_deg <= c.budget_deg);
    f.set("image", path.display().to_string())
        .set("picture", format!("left: adaptive at {PICTURE_BUDGET}°, right: the best uniform mesh meeting it (the coarsest n under any weighting); both with their wireframe"))
        .set("width", w)
        .set("height", h)
        .set("weighting", ADAPTIVE_WEIGHTING.name())
        .set("adaptive_px", args.adaptive_px)
        .set_with_table("budgets", &rows, table(&rows))
        .set_with_table("pixel_bound", pixel_bound_rows(&rows), pixel_bound_table(&rows))
        .set_with_table("cameras", &cameras, camera_table(&cameras))
        .set("every_budget_met", met)
        .set("min_ratio_to_best_uniform", (min_best * 100.0).round() / 100.0)
        .set("folds", folds_total);
    Ok(f)
}
