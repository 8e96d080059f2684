//! Chapter 7 — speed charted against accuracy: every shading method at every tessellation,
//! the curved meshes (Phong, PN), the exact surface of chapter 10 and chapter 11's adaptive
//! teapots, their cost (render time, ns per normal, triangles) against their error (angle to
//! the exact normal, image distance from the exact render, silhouette pixels), the Pareto
//! front, and the cheapest point in budget.

use super::common::load_named;
use crate::error::{Error, Result};
use crate::geometry::adaptive::Rates;
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::io::files::{beside, write_csv, write_image};
use crate::measure::adaptive_rates::RatePlanner;
use crate::render::camera::render;
use crate::render::scene::{Scene, Viewpoint};
use crate::render::surface_point::ShadingNormals;
use crate::trace::world::TracedAs;

pub mod charts;
pub mod headline;
mod methods;
mod sweep;
pub use charts::{chart, criterion_ns_per_normal, points_text, triangle_chart, ErrorAxis};
use headline::point_scene;
pub use methods::ShadingMethod;
pub use sweep::sweep;

/// Teapot (and sphere) tessellations swept.
pub const TESSELLATIONS: [u32; 7] = [1, 2, 4, 8, 16, 32, 64];

/// The surfaces swept: both know their exact normals.
pub const SURFACES: [&str; 2] = ["teapot", "sphere"];

/// The mesh that frames the reference (its camera, lights and ground frame every render); the
/// reference itself is the exact surface.
pub const REFERENCE_TESSELLATION: u32 = 64;
/// Curved meshes are swept up to this tessellation: refined 4 × 4, n = 16 is already 260k
/// triangles on the teapot, and finer ones add nothing the smooth mesh does not.
pub const CURVED_MAX_TESSELLATION: u32 = 16;
/// Sub-triangles per triangle edge for the curved rungs (`--refine`'s default).
pub const CURVED_REFINE: u32 = crate::io::cli::DEFAULT_REFINE;

/// The adaptive teapot's budgets: chapter 11's.
pub const ADAPTIVE_BUDGETS: [f64; 4] = super::ch11_adaptive::BUDGETS;

/// The surface the adaptive rungs are swept on (chapter 11 rates the teapot's patches).
pub const ADAPTIVE_SURFACE: &str = "teapot";
/// The adaptive rungs' method name: chapter 11's mesh, angle-weighted vertex normals blended
/// by barycentrics.
pub const ADAPTIVE_METHOD: &str = "adaptive_angle";

/// Renders timed per point; the median is reported.
pub const DEFAULT_REPS: usize = 3;

/// One measured point of the sweep.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Point {
    /// teapot or sphere.
    pub surface: String,
    /// The method's name (see `ShadingMethod::name`).
    pub method: String,
    /// Mesh tessellation (0 for the exact surface and the adaptive teapot, which have none).
    pub tessellation: u32,
    /// The adaptive teapot's budget on the p95 normal error, in degrees (chapter 11); empty
    /// for uniform meshes.
    pub adaptive_deg: Option<f64>,
    /// Triangles traced (0 for the exact surface).
    pub triangles: usize,
    /// Median wall time of one render at the sweep's size, all threads, in milliseconds.
    pub render_ms: f64,
    /// Median time of one shading-normal evaluation, in nanoseconds (one thread).
    pub ns_per_normal: f64,
    /// Mean angle between the shading normal and the exact normal over hit pixels.
    pub mean_deg: f64,
    /// Its 95th percentile.
    pub p95_deg: f64,
    /// Its maximum.
    pub max_deg: f64,
    /// RMS distance of the image from the reference render (0 to 1).
    pub image_rms: f64,
    /// SSIM of the image against the reference.
    pub image_ssim: f64,
    /// Mean FLIP (perceptual error, 0 = identical) of the image against the reference.
    pub image_flip: f64,
    /// Pixels whose centre ray's hit or miss differs from the exact surface's (chapter 10).
    pub silhouette_pixels: usize,
    /// `silhouette_pixels` per 1000 object pixels of the exact surface.
    pub silhouette_per_mille: f64,
    /// No other point of this surface is both cheaper (render_ms) and more accurate (mean_deg).
    pub pareto: bool,
    /// The adaptive teapot's rates per patch (not in the CSV: the figures above say enough).
    #[serde(skip)]
    pub patch_rates: Option<Vec<Rates>>,
}

impl Point {
    /// The method and its mesh in a few words: `barycentric_area n=8`, `adaptive_angle 1°`,
    /// `exact`.
    pub fn mesh_label(&self) -> String {
        match (self.adaptive_deg, self.tessellation) {
            (Some(budget), _) => format!("{} {budget}°", self.method),
            (None, 0) => self.method.clone(),
            (None, n) => format!("{} n={n}", self.method),
        }
    }
}

/// `base` shaded by `method` and traced as its geometry (the mesh's hierarchy shared; curved
/// meshes refined `CURVED_REFINE` times), with its camera and lights.
fn method_scene(base: &Scene, method: ShadingMethod) -> Result<Scene> {
    Scene {
        normals: method.normals(base.mesh()),
        ..base.clone()
    }
    .with_geometry(method.geometry, CURVED_REFINE)
}

/// What the sweep renders and how often.
#[derive(Debug, Clone)]
pub struct SweepConfig {
    /// Surfaces (mesh names).
    pub surfaces: Vec<String>,
    /// Tessellations.
    pub tessellations: Vec<u32>,
    /// Image size of every render.
    pub size: (u32, u32),
    /// Rays per pixel along each axis.
    pub samples: u32,
    /// Timed renders per point, and timed batches of its normals (medians are reported).
    pub reps: usize,
    /// Budgets (p95 degrees) of the adaptive teapots swept beside the uniform ones; none for
    /// the sphere, which has no patches.
    pub adaptive_budgets: Vec<f64>,
    /// The adaptive teapots' bound on chord deviation in pixels, if any (`--adaptive-px`).
    pub adaptive_px: Option<f64>,
    /// Where every render and measurement looks from (`--view`).
    pub view: Viewpoint,
}

/// Chapter 11's budgets, and `--adaptive DEG` among them if given (checked as chapter 11
/// checks it), largest first.
pub fn adaptive_budgets(extra: Option<f64>) -> Result<Vec<f64>> {
    let mut budgets = ADAPTIVE_BUDGETS.to_vec();
    if let Some(deg) = extra {
        RatePlanner::rung_of(deg)?;
        if !budgets.contains(&deg) {
            budgets.push(deg);
        }
    }
    budgets.sort_by(|a, b| b.total_cmp(a));
    Ok(budgets)
}

/// The reference scene for `surface`: the exact surface, framed by the finest mesh. Its
/// camera, lights and ground frame every render of that surface (see `frame_like`).
pub fn reference_scene(surface: &str) -> Result<Scene> {
    Scene {
        normals: ShadingNormals::Exact,
        ..Scene::standard(load_named(surface, REFERENCE_TESSELLATION)?)
    }
    .with_geometry(TracedAs::Exact, 1)
}

/// Gives `scene` the camera, lights and props (the ground) of `reference`, so images of one surface at
/// any tessellation are comparable pixel for pixel.
fn frame_like(scene: &mut Scene, reference: &Scene) {
    (scene.camera, scene.lights) = (reference.camera, reference.lights.clone());
    scene.take_props_of(reference);
}

// ANCHOR: mark_pareto
/// Marks the points no other point of the same surface dominates: cheaper or as cheap, and
/// more accurate or as accurate, better in one of the two.
pub fn mark_pareto(points: &mut [Point]) {
    let dominated: Vec<bool> = points
        .iter()
        .map(|p| {
            points.iter().any(|q| {
                q.surface == p.surface
                    && q.render_ms <= p.render_ms
                    && q.mean_deg <= p.mean_deg
                    && (q.render_ms < p.render_ms || q.mean_deg < p.mean_deg)
            })
        })
        .collect();
    for (p, d) in points.iter_mut().zip(dominated) {
        p.pareto = !d;
    }
}
// ANCHOR_END: mark_pareto

/// The cheapest measured point of `surface` whose mean angle error is within `max_deg`.
pub fn cheapest_within<'a>(points: &'a [Point], surface: &str, max_deg: f64) -> Option<&'a Point> {
    points
        .iter()
        .filter(|p| p.surface == surface && p.mean_deg <= max_deg)
        .min_by(|a, b| a.render_ms.total_cmp(&b.render_ms))
}

/// Runs chapter 7: the sweep (at `sweep_size`, or the image size), its CSV and eight charts, the
/// table, and with `max_error_deg` the cheapest point within budget, rendered at the image size.
pub fn run(
    args: &CommonArgs,
    max_error_deg: Option<f64>,
    reps: usize,
    sweep_size: Option<(u32, u32)>,
) -> Result<Figures> {
    let mut f = Figures::new("ch07_speed_vs_accuracy");
    super::common::refuse_export(
        args,
        "chapter 7",
        "export one with chapter 5 and the same flags",
    )?;
    if args.geometry != TracedAs::Mesh {
        return Err(Error::new(
            "--geometry: chapter 7 sweeps every geometry (mesh, phong, pn, exact) itself",
        ));
    }
    let surface = args.mesh_or("teapot");
    if !SURFACES.contains(&surface) {
        return Err(Error::new(format!(
            "--mesh {surface}: chapter 7 sweeps surfaces with exact normals: teapot or sphere"
        )));
    }
    if let Some(deg) = max_error_deg {
        if !(deg.is_finite() && deg > 0.0) {
            return Err(Error::new(format!(
                "--max-error {deg}: expected a positive number of degrees"
            )));
        }
    }
    let config = SweepConfig {
        surfaces: SURFACES.iter().map(|s| s.to_string()).collect(),
        tessellations: TESSELLATIONS.to_vec(),
        size: sweep_size.unwrap_or((args.width, args.height)),
        samples: args.samples,
        reps,
        adaptive_budgets: adaptive_budgets(args.adaptive)?,
        adaptive_px: args.adaptive_px,
        view: args.view,
    };
    let points = sweep(&config)?;
    let path = args.out_path("ch07_speed_vs_accuracy");
    let csv = beside(&path, "sweep", "csv");
    write_csv(&csv, &points)?;
    let mut charts = Vec::new();
    for s in SURFACES {
        for (axis, name) in [
            (ErrorAxis::AngleDeg, "angle"),
            (ErrorAxis::ImageRms, "image"),
            (ErrorAxis::Silhouette, "silhouette"),
        ] {
            let png = beside(&path, &format!("{s}_{name}"), "png");
            crate::io::chart::write_chart(&chart(&points, s, axis), &png)?;
            charts.push(png.display().to_string());
        }
        let png = beside(&path, &format!("{s}_triangles"), "png");
        crate::io::chart::write_chart(&triangle_chart(&points, s), &png)?;
        charts.push(png.display().to_string());
    }

    let choice = match max_error_deg {
        Some(deg) => {
            let Some(p) = cheapest_within(&points, surface, deg) else {
                let best = points
                    .iter()
                    .filter(|p| p.surface == surface)
                    .map(|p| p.mean_deg)
                    .fold(f64::INFINITY, f64::min);
                return Err(Error::new(format!(
                    "--max-error {deg}: no measured point of the {surface} is that accurate \
                     (the best mean error is {best:.3} degrees)"
                )));
            };
            Some(p.clone())
        }
        None => None,
    };
    // The chapter's image: the chosen point, or the most accurate point of the front.
    let shown = choice.clone().unwrap_or_else(|| {
        points
            .iter()
            .filter(|p| p.surface == surface)
            .min_by(|a, b| a.mean_deg.total_cmp(&b.mean_deg))
            .cloned()
            .expect("the sweep measured this surface")
    });
    let reference = reference_scene(surface)?.seen_from(args.view);
    let scene = point_scene(&shown, surface, &reference)?;
    write_image(
        &path,
        &render(&scene, args.width, args.height, args.samples).to_rgb8(),
    )?;

    let front: Vec<&Point> = points.iter().filter(|p| p.pareto).collect();
    let headline =
        headline::cheapest_within(&points, surface, 1.0, &reference, config.size, args.samples)?;
    let (within_1, rounds) = headline.unzip();
    f.set("surface", surface)
        .set("cheapest_within_1_deg", within_1)
        .set("cheapest_within_1_deg_rounds", rounds)
        .set("max_error_deg", max_error_deg)
        .set("choice", &choice)
        .set("pareto_points", front.len())
        .set("criterion_ns_per_normal", criterion_ns_per_normal())
        .set(
            "reference",
            format!("the exact surface, framed by tessellation {REFERENCE_TESSELLATION}"),
        )
        .set("curved_refine", CURVED_REFINE)
        .set("adaptive_budgets_deg", config.adaptive_budgets.clone())
        .set("curved_max_tessellation", CURVED_MAX_TESSELLATION)
        .set("sweep_width", config.size.0)
        .set("sweep_height", config.size.1)
        .set("samples_per_pixel", args.samples * args.samples)
        .set("reps", reps)
        .set_with_table("points", &points, points_text(&points))
        .set("csv", csv.display().to_string())
        .set("charts", &charts)
        .set("view", args.view)
        .set("image", path.display().to_string());
    if let Some(c) = &choice {
        eprintln!(
            "choice for {:.3} degrees: {} ({} triangles): {:.3} degrees mean, {:.2} ms",
            max_error_deg.unwrap_or_default(),
            c.mesh_label(),
            c.triangles,
            c.mean_deg,
            c.render_ms
        );
    }
    Ok(f)
}
