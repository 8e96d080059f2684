//! The sweep: every method at every tessellation of every surface, and the adaptive teapot at
//! every budget, each rendered, timed and measured against the exact surface.

use super::{
    frame_like, mark_pareto, method_scene, reference_scene, Point, ShadingMethod, SweepConfig,
    ADAPTIVE_METHOD, ADAPTIVE_SURFACE,
};
use crate::chapters::common::load_named;
use crate::error::Result;
use crate::geometry::adaptive::Rates;
use crate::measure::adaptive_rates::{adaptive_teapot, RatePlanner, View, ADAPTIVE_WEIGHTING};
use crate::measure::cost::{median, ns_per_normal};
use crate::measure::image_diff::compare;
use crate::measure::normal_error::{exact_surface_error, normal_error};
use crate::measure::silhouette::{silhouette_error, world_mask};
use crate::progress::Progress;
use crate::render::camera::render;
use crate::render::scene::Scene;
use crate::render::surface_point::ShadingNormals;
use crate::trace::world::TracedAs;
use rayon::prelude::*;
use std::time::Instant;

/// One scene the sweep measures: its method's name, its mesh (a uniform tessellation, or
/// the adaptive teapot of a budget) and the scene itself.
struct Entry {
    method: String,
    tessellation: u32,
    adaptive: Option<(f64, Vec<Rates>)>,
    scene: Scene,
}

/// The adaptive teapot's rungs: for each budget, the rates planned at the sweep's own camera
/// and size (chapter 11), shaded as chapter 11 shades them.
fn adaptive_entries(reference: &Scene, config: &SweepConfig) -> Result<Vec<Entry>> {
    if config.adaptive_budgets.is_empty() {
        return Ok(Vec::new());
    }
    let (width, height) = config.size;
    let view = View {
        camera: reference.camera,
        width,
        height,
    };
    let mut planner = RatePlanner::new(view, ADAPTIVE_WEIGHTING);
    let method = ShadingMethod::adaptive();
    config
        .adaptive_budgets
        .iter()
        .map(|&budget| {
            let (mesh, rates, _) = adaptive_teapot(&mut planner, budget, config.adaptive_px)?;
            let mut base = Scene::standard(mesh);
            frame_like(&mut base, reference);
            Ok(Entry {
                method: ADAPTIVE_METHOD.into(),
                tessellation: 0,
                adaptive: Some((budget, rates)),
                scene: method_scene(&base, method)?,
            })
        })
        .collect()
}

/// Measures every method at every tessellation of every surface, and the adaptive teapot at
/// every budget, with a progress bar. Each surface's camera and lights come from its finest
/// mesh, so all images are comparable.
pub fn sweep(config: &SweepConfig) -> Result<Vec<Point>> {
    let all = ShadingMethod::all();
    let per_surface: usize = config
        .tessellations
        .iter()
        .map(|&n| all.iter().filter(|m| m.swept_at(n)).count())
        .sum::<usize>()
        + 1;
    let adaptive_points = if config.surfaces.iter().any(|s| s == ADAPTIVE_SURFACE) {
        config.adaptive_budgets.len()
    } else {
        0
    };
    let progress = Progress::new(
        (config.surfaces.len() * per_surface + adaptive_points) as u64,
        "sweep",
    );
    let (w, h) = config.size;
    let mut points = Vec::new();
    for surface in &config.surfaces {
        let reference_scene = reference_scene(surface)?.seen_from(config.view);
        // The reference image is the exact surface's own timed render (its round comes first).
        let mut reference: Option<image::RgbImage> = None;
        let exact_mask = world_mask(&reference_scene.world, &reference_scene.camera, w, h);
        // The exact surface once, then every other method at every tessellation, then the
        // adaptive teapots.
        let exact_method = *all
            .iter()
            .find(|m| m.geometry == TracedAs::Exact)
            .expect("the exact surface is a method");
        let mut rounds: Vec<Vec<Entry>> = vec![vec![Entry {
            method: exact_method.name(),
            tessellation: 0,
            adaptive: None,
            scene: reference_scene.clone(),
        }]];
        for &n in &config.tessellations {
            let mut base = Scene::standard(load_named(surface, n)?);
            frame_like(&mut base, &reference_scene);
            let round = all
                .iter()
                .filter(|m| m.swept_at(n))
                .map(|&m| {
                    Ok(Entry {
                        method: m.name(),
                        tessellation: n,
                        adaptive: None,
                        scene: method_scene(&base, m)?,
                    })
                })
                .collect::<Result<Vec<Entry>>>()?;
            rounds.push(round);
        }
        if surface == ADAPTIVE_SURFACE {
            rounds.push(adaptive_entries(&reference_scene, config)?);
        }
        for round in rounds.into_iter().filter(|r| !r.is_empty()) {
            // Round-robin over the methods, so that drift in the machine's speed (another
            // process, clock changes) falls on every method alike rather than on a few.
            let mut times = vec![Vec::new(); round.len()];
            let mut images = vec![None; round.len()];
            for _ in 0..config.reps.max(1) {
                for (k, entry) in round.iter().enumerate() {
                    let start = Instant::now();
                    images[k] = Some(render(&entry.scene, w, h, config.samples).to_rgb8());
                    times[k].push(start.elapsed().as_secs_f64() * 1e3);
                }
            }
            let reference: &image::RgbImage = match &reference {
                Some(r) => r,
                None => reference.insert(images[0].clone().expect("at least one render")),
            };
            // The accuracy figures need no quiet machine: one method per thread. The cost
            // figures were timed above, and ns per normal is timed below, one thread at a time.
            let accuracy: Vec<Result<_>> = round
                .par_iter()
                .zip(&images)
                .map(|(entry, image)| {
                    let scene = &entry.scene;
                    let image = image.as_ref().expect("at least one render");
                    let error = if scene.world.is_exact() {
                        exact_surface_error(scene, w, h).1
                    } else {
                        normal_error(scene, w, h, &scene.normals)
                    };
                    let mask = world_mask(&scene.world, &scene.camera, w, h);
                    Ok((
                        error,
                        compare(reference, image)?,
                        silhouette_error(&exact_mask, &mask),
                    ))
                })
                .collect();
            for (entry, (mut times, accuracy)) in
                round.into_iter().zip(times.into_iter().zip(accuracy))
            {
                let (error, metrics, silhouette) = accuracy?;
                let scene = &entry.scene;
                let exact = scene.world.is_exact();
                // The exact surface's normal costs what ShadingNormals::Exact costs on a mesh.
                let normals = if exact {
                    &ShadingNormals::Exact
                } else {
                    &scene.normals
                };
                let (adaptive_deg, patch_rates) = entry.adaptive.unzip();
                points.push(Point {
                    surface: surface.clone(),
                    method: entry.method,
                    tessellation: entry.tessellation,
                    adaptive_deg,
                    triangles: if exact {
                        0
                    } else {
                        scene.mesh().triangles.len()
                    },
                    render_ms: median(&mut times),
                    ns_per_normal: ns_per_normal(scene.mesh(), normals, config.reps),
                    mean_deg: error.mean_deg,
                    p95_deg: error.p95_deg,
                    max_deg: error.max_deg,
                    image_rms: metrics.rms,
                    image_ssim: metrics.ssim,
                    image_flip: metrics.flip_mean,
                    silhouette_pixels: silhouette.silhouette_pixels,
                    silhouette_per_mille: (silhouette.silhouette_per_mille * 1e3).round() / 1e3,
                    pareto: false,
                    patch_rates,
                });
                progress.inc();
            }
        }
    }
    progress.finish();
    mark_pareto(&mut points);
    Ok(points)
}
