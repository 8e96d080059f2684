//! Step 4 of the plan, the measurement: chapter 5's smooth-shading error on an adaptive
//! teapot, over every hit pixel and per patch.

use super::View;
use crate::error::Result;
use crate::geometry::adaptive::{teapot_adaptive, Rates};
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::Weighting;
use crate::geometry::surface::Surface;
use crate::measure::normal_error::{per_hit_pixel, shading_normal_at};
use crate::measure::stats::{angle_deg, AngleStats};
use crate::render::scene::Scene;
use crate::render::surface_point::{Interpolation, ShadingNormals};

/// Like `measure`, and per patch the pixels over `budget_deg`.
pub fn measure_by_patch(
    rates: &[Rates],
    view: &View,
    weighting: Weighting,
    budget_deg: f64,
) -> Result<(AngleStats, Vec<usize>)> {
    let scene = shaded_scene(teapot_adaptive(rates)?, view, weighting);
    let errors = patch_errors(&scene, view);
    let mut over = vec![0; rates.len()];
    for &(patch, e) in &errors {
        if e > budget_deg {
            over[patch] += 1;
        }
    }
    let all: Vec<f64> = errors.iter().map(|&(_, e)| e).collect();
    Ok((AngleStats::of(&all), over))
}

/// Per hit pixel of a teapot scene, the patch hit and smooth shading's error there (chapter
/// 5's measurement, with the patch kept).
pub fn patch_errors(scene: &Scene, view: &View) -> Vec<(usize, f64)> {
    let mesh = scene.mesh();
    let Surface::Patches { triangle_patch, .. } = &mesh.surface else {
        return Vec::new();
    };
    per_hit_pixel(
        scene,
        view.width,
        view.height,
        "adaptive: measuring",
        |hit, p| {
            let truth = mesh
                .surface
                .normal_at(hit.triangle as usize, hit.barycentric, p)?;
            let shading = shading_normal_at(scene, hit, p, &scene.normals);
            Some((
                triangle_patch[hit.triangle as usize] as usize,
                angle_deg(shading, truth),
            ))
        },
    )
    .into_iter()
    .flatten()
    .collect()
}

/// Smooth shading's error on the teapot at `rates` (vertex normals by `weighting`, blended by
/// barycentrics), measured as chapter 5 measures it, at `view`.
pub fn measure(rates: &[Rates], view: &View, weighting: Weighting) -> Result<AngleStats> {
    Ok(measure_mesh(teapot_adaptive(rates)?, view, weighting))
}

/// `measure` on a teapot mesh already built.
pub fn measure_mesh(mesh: Mesh, view: &View, weighting: Weighting) -> AngleStats {
    let scene = shaded_scene(mesh, view, weighting);
    let errors: Vec<f64> = patch_errors(&scene, view)
        .into_iter()
        .map(|(_, e)| e)
        .collect();
    AngleStats::of(&errors)
}

/// `measure` under every weighting at once, in `Weighting::ALL`'s order: one mesh, one
/// hierarchy and one pass of camera rays (the hits do not depend on the normals), and each
/// weighting's shading normal at every hit. The same figures as four calls of `measure`.
pub fn measure_every_weighting(rates: &[Rates], view: &View) -> Result<[AngleStats; 4]> {
    // The scene's own normals are not used: each weighting's are made below.
    let scene = Scene {
        camera: view.camera,
        ..Scene::standard(teapot_adaptive(rates)?)
    };
    let mesh = scene.mesh();
    let normals =
        Weighting::ALL.map(|w| ShadingNormals::smooth(mesh, w, None, Interpolation::Barycentric));
    let errors: Vec<[f64; 4]> = per_hit_pixel(
        &scene,
        view.width,
        view.height,
        "uniform: measuring",
        |hit, p| {
            let truth = mesh
                .surface
                .normal_at(hit.triangle as usize, hit.barycentric, p)?;
            Some(
                normals
                    .each_ref()
                    .map(|n| angle_deg(shading_normal_at(&scene, hit, p, n), truth)),
            )
        },
    )
    .into_iter()
    .flatten()
    .collect();
    Ok(std::array::from_fn(|k| {
        AngleStats::of(&errors.iter().map(|e| e[k]).collect::<Vec<f64>>())
    }))
}

/// `mesh` smooth-shaded as chapter 5 shades it (vertex normals by `weighting`), seen from
/// `view`'s camera.
pub fn shaded_scene(mesh: Mesh, view: &View, weighting: Weighting) -> Scene {
    Scene {
        camera: view.camera,
        ..Scene::smooth(mesh, weighting, None, Interpolation::Barycentric)
    }
}
