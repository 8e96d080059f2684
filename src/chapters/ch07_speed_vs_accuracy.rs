//! Chapter 7 — speed charted against accuracy: every shading method at every tessellation,
//! its cost (render time, ns per normal) against its error (angle to the exact normal, image
//! distance from a reference), the Pareto front, and the cheapest point that meets a budget.

use crate::chart::{write_chart, Chart, Series, SeriesLabelPosition};
use crate::cli::{load_mesh, CommonArgs};
use crate::error::{Error, Result};
use crate::figures::Figures;
use crate::golden::compare;
use crate::mesh::Mesh;
use crate::normals::{corner_normals, Weighting};
use crate::output::{beside, write_atomic, write_png};
use crate::progress::Progress;
use crate::render::{par_pixels, render};
use crate::scene::{Interpolation, Scene};
use crate::shading::{shading_normal, Normals};
use crate::stats::{angle_deg, AngleStats};
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

/// Teapot (and sphere) tessellations swept.
pub const TESSELLATIONS: [u32; 7] = [1, 2, 4, 8, 16, 32, 64];

/// The surfaces swept: both know their exact normals.
pub const SURFACES: [&str; 2] = ["teapot", "sphere"];

/// The reference render: this tessellation, shaded with the exact surface normal.
pub const REFERENCE_TESSELLATION: u32 = 64;

/// Renders timed per point; the median is reported.
pub const DEFAULT_REPS: usize = 3;

/// A way to get the shading normal: flat, or corner normals by a weighting blended by an
/// interpolation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Method {
    /// How corner normals are summed; `None` is flat shading.
    pub weighting: Option<Weighting>,
    /// How they are blended across a triangle.
    pub interpolation: Interpolation,
}

impl Method {
    /// Every method the chapter sweeps: flat, the tutorial's u/v (area weights, as the
    /// tutorial), and true barycentrics with each of chapter 3's weightings.
    pub fn all() -> Vec<Method> {
        let mut methods = vec![
            Method {
                weighting: None,
                interpolation: Interpolation::Barycentric,
            },
            Method {
                weighting: Some(Weighting::Area),
                interpolation: Interpolation::Article,
            },
        ];
        for w in [
            Weighting::Uniform,
            Weighting::Area,
            Weighting::Angle,
            Weighting::Max,
        ] {
            methods.push(Method {
                weighting: Some(w),
                interpolation: Interpolation::Barycentric,
            });
        }
        methods
    }

    /// A stable name: `flat`, `article_uv_area`, `barycentric_angle`, …
    pub fn name(&self) -> String {
        let Some(w) = self.weighting else {
            return "flat".into();
        };
        let w = serde_json::to_value(w)
            .ok()
            .and_then(|v| v.as_str().map(str::to_owned))
            .unwrap_or_default();
        match self.interpolation {
            Interpolation::Article => format!("article_uv_{w}"),
            Interpolation::Barycentric => format!("barycentric_{w}"),
            Interpolation::Exact => "exact".into(),
        }
    }
}

/// One measured point of the sweep.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Point {
    /// teapot or sphere.
    pub surface: String,
    /// The method's name (see `Method::name`).
    pub method: String,
    /// Mesh tessellation.
    pub tessellation: u32,
    /// Triangles in the mesh.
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
    /// No other point of this surface is both cheaper (render_ms) and more accurate (mean_deg).
    pub pareto: bool,
}

/// The scene of `mesh` shaded by `method` (sharing `base`'s hierarchy, camera and lights).
fn method_scene(base: &Scene, method: Method) -> Scene {
    let mut scene = base.clone();
    scene.corner_normals = method
        .weighting
        .map(|w| corner_normals(&base.mesh, w, None).normals);
    scene.interpolation = method.interpolation;
    scene
}

/// The angle between the scene's shading normal and the exact one at each hit pixel.
pub fn angle_errors(scene: &Scene, width: u32, height: u32) -> AngleStats {
    let normals = scene.normals();
    let per_pixel = par_pixels(width, height, "accuracy", |x, y| {
        let hit = scene.primary_hit(x, y, width, height)?;
        let (tri, bary, p) = (hit.triangle, hit.barycentric, hit.position);
        let truth = scene.mesh.surface.normal_at(tri, bary, p)?;
        Some(angle_deg(
            shading_normal(&scene.mesh, tri, bary, p, normals),
            truth,
        ))
    });
    AngleStats::of(&per_pixel.into_iter().flatten().collect::<Vec<_>>())
}

/// Median of `reps` timings of `f`, in milliseconds.
fn median_ms(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..reps.max(1))
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

/// Median ns per shading-normal evaluation over a fixed interior point of up to 4096
/// triangles, as the criterion bench `normals` measures it (one thread, 5 batches).
pub fn ns_per_normal(mesh: &Mesh, normals: Normals) -> f64 {
    let step = (mesh.triangles.len() / 4096).max(1);
    let hits: Vec<(usize, [f32; 3], glam::Vec3)> = (0..mesh.triangles.len())
        .step_by(step)
        .map(|t| {
            let [a, b, c] = mesh.corners(t);
            let bary = [0.2, 0.3, 0.5];
            (t, bary, a * bary[0] + b * bary[1] + c * bary[2])
        })
        .collect();
    let rounds = (200_000 / hits.len()).max(1);
    let per_batch = median_ms(5, || {
        for _ in 0..rounds {
            let mut sum = glam::Vec3::ZERO;
            for &(t, bary, p) in &hits {
                sum += shading_normal(mesh, t, bary, p, black_box(normals));
            }
            black_box(sum);
        }
    });
    per_batch * 1e6 / (rounds * hits.len()) as f64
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
    /// Timed renders per point.
    pub reps: usize,
}

/// The reference scene for `surface`: the finest tessellation, exact normals. Its camera,
/// lights and ground frame every render of that surface (see `frame_like`).
pub fn reference_scene(surface: &str) -> Result<Scene> {
    let mut scene = Scene::standard(load_mesh(surface, REFERENCE_TESSELLATION)?.mesh);
    scene.interpolation = Interpolation::Exact;
    Ok(scene)
}

/// Gives `scene` the camera, lights and ground of `reference`, so images of one surface at
/// any tessellation are comparable pixel for pixel.
fn frame_like(scene: &mut Scene, reference: &Scene) {
    (scene.camera, scene.lights, scene.ground) =
        (reference.camera, reference.lights.clone(), reference.ground);
}

/// Measures every method at every tessellation of every surface, with a progress bar.
/// Each surface's camera and lights come from its finest mesh, so all images are comparable.
pub fn sweep(config: &SweepConfig) -> Result<Vec<Point>> {
    let methods = Method::all();
    let total = config.surfaces.len() * config.tessellations.len() * methods.len();
    let progress = Progress::new(total as u64, "sweep");
    let (w, h) = config.size;
    let mut points = Vec::new();
    for surface in &config.surfaces {
        let reference_scene = reference_scene(surface)?;
        let reference = render(&reference_scene, w, h, config.samples).to_rgb8();
        for &n in &config.tessellations {
            let mut base = Scene::standard(load_mesh(surface, n)?.mesh);
            frame_like(&mut base, &reference_scene);
            let scenes: Vec<Scene> = methods.iter().map(|&m| method_scene(&base, m)).collect();
            // Round-robin over the methods, so that drift in the machine's speed (another
            // process, clock changes) falls on every method alike rather than on a few.
            let mut times = vec![Vec::new(); scenes.len()];
            let mut images = vec![None; scenes.len()];
            for _ in 0..config.reps.max(1) {
                for (k, scene) in scenes.iter().enumerate() {
                    let start = Instant::now();
                    images[k] = Some(render(scene, w, h, config.samples).to_rgb8());
                    times[k].push(start.elapsed().as_secs_f64() * 1e3);
                }
            }
            for ((scene, method), (mut t, image)) in scenes
                .iter()
                .zip(&methods)
                .zip(times.into_iter().zip(images))
            {
                t.sort_by(f64::total_cmp);
                let image = image.expect("at least one render");
                let error = angle_errors(scene, w, h);
                let metrics = compare(&reference, &image)?;
                points.push(Point {
                    surface: surface.clone(),
                    method: method.name(),
                    tessellation: n,
                    triangles: scene.mesh.triangles.len(),
                    render_ms: t[t.len() / 2],
                    ns_per_normal: ns_per_normal(&scene.mesh, scene.normals()),
                    mean_deg: error.mean_deg,
                    p95_deg: error.p95_deg,
                    max_deg: error.max_deg,
                    image_rms: metrics.rms,
                    image_ssim: metrics.ssim,
                    image_flip: metrics.flip_mean,
                    pareto: false,
                });
                progress.inc();
            }
        }
    }
    progress.finish();
    mark_pareto(&mut points);
    Ok(points)
}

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

/// The cheapest measured point of `surface` whose mean angle error is within `max_deg`.
pub fn cheapest_within<'a>(points: &'a [Point], surface: &str, max_deg: f64) -> Option<&'a Point> {
    points
        .iter()
        .filter(|p| p.surface == surface && p.mean_deg <= max_deg)
        .min_by(|a, b| a.render_ms.total_cmp(&b.render_ms))
}

/// Writes the table as CSV.
pub fn write_csv(points: &[Point], path: &Path) -> Result<()> {
    let mut csv = String::from(
        "surface,method,tessellation,triangles,render_ms,ns_per_normal,mean_deg,p95_deg,max_deg,image_rms,image_ssim,image_flip,pareto\n",
    );
    for p in points {
        csv += &format!(
            "{},{},{},{},{:.3},{:.2},{:.4},{:.4},{:.4},{:.5},{:.5},{:.5},{}\n",
            p.surface,
            p.method,
            p.tessellation,
            p.triangles,
            p.render_ms,
            p.ns_per_normal,
            p.mean_deg,
            p.p95_deg,
            p.max_deg,
            p.image_rms,
            p.image_ssim,
            p.image_flip,
            p.pareto
        );
    }
    write_atomic(path, csv.as_bytes())
}

/// Which error a chart puts on its y axis.
#[derive(Debug, Clone, Copy)]
pub enum ErrorAxis {
    /// Mean angle to the exact normal.
    AngleDeg,
    /// RMS distance from the reference image.
    ImageRms,
}

/// The cost–error chart of one surface: a series per method (tessellation grows along it),
/// the Pareto front (by the chart's own error) ringed and joined.
pub fn chart(points: &[Point], surface: &str, axis: ErrorAxis) -> Chart {
    let y = |p: &Point| match axis {
        ErrorAxis::AngleDeg => p.mean_deg.max(1e-4),
        ErrorAxis::ImageRms => p.image_rms.max(1e-5),
    };
    let of_surface: Vec<&Point> = points.iter().filter(|p| p.surface == surface).collect();
    let series = Method::all()
        .iter()
        .map(|m| Series {
            name: m.name(),
            points: of_surface
                .iter()
                .filter(|p| p.method == m.name())
                .map(|p| (p.render_ms, y(p)))
                .collect(),
            line: true,
        })
        .collect();
    // The front for this axis: walk by cost, keep each point better than all cheaper ones.
    let mut by_cost: Vec<(f64, f64)> = of_surface.iter().map(|p| (p.render_ms, y(p))).collect();
    by_cost.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut front = Vec::new();
    for (x, e) in by_cost {
        if front.last().is_none_or(|&(_, best): &(f64, f64)| e < best) {
            front.push((x, e));
        }
    }
    let (what, unit) = match axis {
        ErrorAxis::AngleDeg => ("normal error", "mean angle to the exact normal, degrees"),
        ErrorAxis::ImageRms => ("image error", "RMS distance from the reference (0-1)"),
    };
    Chart {
        title: format!("{surface}: render time against {what}"),
        x_label: "median render time, ms".into(),
        y_label: unit.into(),
        series,
        highlight: Some(Series {
            name: "Pareto front".into(),
            points: front,
            line: true,
        }),
        legend: SeriesLabelPosition::UpperRight,
    }
}

/// Criterion's own median ns per normal, if `cargo bench --bench normals` has run here.
fn criterion_ns_per_normal() -> serde_json::Value {
    let mut out = serde_json::Map::new();
    for name in ["flat", "barycentric", "article_uv"] {
        let dir = Path::new("target/criterion/shading_normal")
            .join(name)
            .join("new");
        let read = |f: &str| -> Option<serde_json::Value> {
            serde_json::from_slice(&std::fs::read(dir.join(f)).ok()?).ok()
        };
        let (Some(estimates), Some(bench)) = (read("estimates.json"), read("benchmark.json"))
        else {
            continue;
        };
        let median = estimates["median"]["point_estimate"].as_f64();
        let elements = bench["throughput"]["Elements"].as_f64();
        if let (Some(m), Some(e)) = (median, elements) {
            out.insert(name.into(), ((m / e * 100.0).round() / 100.0).into());
        }
    }
    serde_json::Value::Object(out)
}

/// Runs chapter 7: the sweep, its CSV and four charts, the table, and with `max_error_deg`
/// the cheapest point within budget, rendered at the chapter's size.
pub fn run(args: &CommonArgs, max_error_deg: Option<f64>, reps: usize) -> Result<Figures> {
    let mut f = Figures::new("ch07_speed_vs_accuracy");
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
        size: (args.width, args.height),
        samples: args.samples,
        reps,
    };
    let points = sweep(&config)?;
    let path = args.out_path("ch07_speed_vs_accuracy");
    let csv = beside(&path, "sweep", "csv");
    write_csv(&points, &csv)?;
    let mut charts = Vec::new();
    for s in SURFACES {
        for (axis, name) in [
            (ErrorAxis::AngleDeg, "angle"),
            (ErrorAxis::ImageRms, "image"),
        ] {
            let png = beside(&path, &format!("{s}_{name}"), "png");
            write_chart(&chart(&points, s, axis), &png)?;
            charts.push(png.display().to_string());
        }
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
    let method = Method::all()
        .into_iter()
        .find(|m| m.name() == shown.method)
        .expect("points name swept methods");
    let mesh = load_mesh(surface, shown.tessellation)?.mesh;
    let mut scene = method_scene(&Scene::standard(mesh), method);
    frame_like(&mut scene, &reference_scene(surface)?);
    write_png(
        &path,
        &render(&scene, args.width, args.height, args.samples).to_rgb8(),
    )?;

    let front: Vec<&Point> = points.iter().filter(|p| p.pareto).collect();
    let within_1 = cheapest_within(&points, surface, 1.0)
        .map(|p| format!("{} n={} ({:.1} ms)", p.method, p.tessellation, p.render_ms));
    f.set("surface", surface)
        .set("cheapest_within_1_deg", within_1)
        .set("max_error_deg", max_error_deg)
        .set("choice", &choice)
        .set("pareto_points", front.len())
        .set("criterion_ns_per_normal", criterion_ns_per_normal())
        .set(
            "reference",
            format!("tessellation {REFERENCE_TESSELLATION}, exact normals"),
        )
        .set("sweep_width", args.width)
        .set("sweep_height", args.height)
        .set("samples_per_pixel", args.samples * args.samples)
        .set("reps", reps)
        .set_with_table("points", &points, points_text(&points))
        .set("csv", csv.display().to_string())
        .set("charts", &charts)
        .set("image", path.display().to_string());
    if let Some(c) = &choice {
        eprintln!(
            "choice for {:.3} degrees: {} at tessellation {} ({} triangles): {:.3} degrees mean, {:.2} ms",
            max_error_deg.unwrap_or_default(),
            c.method,
            c.tessellation,
            c.triangles,
            c.mean_deg,
            c.render_ms
        );
    }
    Ok(f)
}

/// The sweep for people: one line per point, the front starred.
fn points_text(points: &[Point]) -> String {
    let mut out = format!(
        "  {:<7} {:<19} {:>4} {:>8} {:>9} {:>7} {:>8} {:>8} {:>9}\n",
        "surface", "method", "n", "tris", "ms", "ns/nrm", "mean°", "p95°", "img_rms"
    );
    for p in points {
        out += &format!(
            "  {:<7} {:<19} {:>4} {:>8} {:>9.2} {:>7.1} {:>8.3} {:>8.3} {:>9.5}{}\n",
            p.surface,
            p.method,
            p.tessellation,
            p.triangles,
            p.render_ms,
            p.ns_per_normal,
            p.mean_deg,
            p.p95_deg,
            p.image_rms,
            if p.pareto { " *" } else { "" }
        );
    }
    out
}
