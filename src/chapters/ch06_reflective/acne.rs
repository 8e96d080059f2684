//! Acne: secondary rays that hit the surface they leave. Each render is compared with an
//! oracle in which no secondary ray can hit the triangle or sphere it leaves.

use super::{differing_pixels, render_logged, retraced, scene, DEFAULT_REFLECTANCE, TRANSLATIONS};
use crate::error::Result;
use crate::geometry::mesh::Mesh;
use crate::render::path_log::PathLog;
use crate::render::scene::Scene;
use crate::render::settings::DEFAULT_DEPTH;
use crate::trace::ray::RayOffset;
use crate::trace::world::TracedAs;
use glam::Vec3;
use image::RgbImage;
use rayon::prelude::*;

/// One line of the acne table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct AcneRow {
    /// naive, waechter_binder or error_bound (pbrt-v4's).
    pub offset: RayOffset,
    /// flat, smooth, or exact (the exact surface's own normal).
    pub shading: &'static str,
    /// How far the scene was moved from the origin, along each axis.
    pub translation: f32,
    /// Pixels rendered (one ray each).
    pub pixels: usize,
    /// Pixels that differ from the oracle render, in which no secondary ray can hit the
    /// triangle or sphere it leaves: the acne.
    pub acne_pixels: usize,
    /// Pixels with a reflection ray whose first hit was the triangle it left.
    pub self_hit_pixels: usize,
    /// How far the offset moves a primary hit's origin off the mesh, mean over hit pixels:
    /// what a safe offset costs (light leaking under contact shadows if it is too large).
    pub mean_offset: f64,
}

/// Acne of the mirror scene built from `mesh` moved by `translation`, traced as `geometry`
/// (with its `--refine`), with `offset`; and the render it compared with the oracle.
pub fn acne_row(
    mesh: &Mesh,
    smooth: bool,
    (geometry, refine): (TracedAs, u32),
    offset: RayOffset,
    translation: f32,
    size: (u32, u32),
) -> Result<(AcneRow, RgbImage)> {
    let moved = mesh.transformed(1.0, Vec3::splat(translation));
    let mut s =
        scene(moved, smooth, DEFAULT_REFLECTANCE, DEFAULT_DEPTH).with_geometry(geometry, refine)?;
    s.integrator.offset = offset;
    s.integrator.count_own = true;
    let (image, logs) = render_logged(&s, size.0, size.1);
    s.integrator.count_own = false;
    s.integrator.exclude_own = true;
    let oracle = oracle_render(&s, &image, &logs, size);
    let row = AcneRow {
        offset,
        shading: match (geometry, smooth) {
            (TracedAs::Exact, _) => "exact",
            (_, true) => "smooth",
            (_, false) => "flat",
        },
        translation,
        pixels: logs.len(),
        acne_pixels: differing_pixels(&image, &oracle),
        self_hit_pixels: logs.iter().filter(|l| l.self_hits > 0).count(),
        mean_offset: mean_offset(&logs),
    };
    Ok((row, image))
}

/// The oracle's image (`scene` with `exclude_own`), given the image and logs of the same
/// scene traced without it and with `count_own`. On a triangle mesh only the pixels where a
/// secondary ray met what it left are traced again: elsewhere the oracle's path is the same
/// (`PathLog::own_met`). The exact surface excludes a neighbourhood, not a primitive, so its
/// oracle is traced whole.
pub fn oracle_render(
    scene: &Scene,
    image: &RgbImage,
    logs: &[PathLog],
    size: (u32, u32),
) -> RgbImage {
    if scene.world.bvh().is_none() {
        return render_logged(scene, size.0, size.1).0;
    }
    retraced(scene, image, logs, size, |log| log.own_met > 0)
}

/// The mean distance the scene's offset moves the origins of rays leaving the camera rays'
/// world hits, from the logs of a render with `count_own` (`PathLog::primary_offset`).
fn mean_offset(logs: &[PathLog]) -> f64 {
    let hits: Vec<f64> = logs
        .iter()
        .filter_map(|l| l.primary_offset)
        .map(f64::from)
        .collect();
    let mean = hits.iter().sum::<f64>() / hits.len().max(1) as f64;
    // Three significant digits: the figure spans ten orders of magnitude.
    format!("{mean:.3e}").parse().unwrap_or(mean)
}

/// The acne table: every offset × flat and smooth (the exact surface has one shading) × every
/// translation.
pub fn acne_table(
    mesh: &Mesh,
    geometry: (TracedAs, u32),
    size: (u32, u32),
) -> Result<Vec<AcneRow>> {
    Ok(acne_table_and_strip(mesh, geometry, size)?.0)
}

/// `acne_table`, and its smooth renders at the farthest translation with the error bound and
/// the naive offset: the chapter's strip, when it is drawn with the table's reflectance and
/// depth.
pub fn acne_table_and_strip(
    mesh: &Mesh,
    geometry: (TracedAs, u32),
    size: (u32, u32),
) -> Result<(Vec<AcneRow>, [Option<RgbImage>; 2])> {
    let shadings: &[bool] = if geometry.0 == TracedAs::Exact {
        &[true]
    } else {
        &[false, true]
    };
    let far = TRANSLATIONS[TRANSLATIONS.len() - 1];
    let offsets = [
        RayOffset::Naive,
        RayOffset::WaechterBinder,
        RayOffset::ErrorBound,
    ];
    let jobs: Vec<(RayOffset, bool, f32)> = offsets
        .into_iter()
        .flat_map(|o| {
            shadings
                .iter()
                .flat_map(move |&s| TRANSLATIONS.map(|t| (o, s, t)))
        })
        .collect();
    // The rows in parallel, as well as each render: one row's serial steps (building its
    // scene, comparing its images) overlap another's rendering. Collected in table order.
    let done: Vec<(AcneRow, Option<(usize, RgbImage)>)> = jobs
        .par_iter()
        .map(|&(offset, smooth, t)| {
            let (row, image) = acne_row(mesh, smooth, geometry, offset, t, size)?;
            // The strip: smooth at the farthest translation, error bound first, then naive.
            let slot = match offset {
                RayOffset::ErrorBound => Some(0),
                RayOffset::Naive => Some(1),
                RayOffset::WaechterBinder => None,
            };
            let kept = slot.filter(|_| smooth && t == far).map(|k| (k, image));
            Ok((row, kept))
        })
        .collect::<Result<_>>()?;
    let (mut rows, mut strip) = (Vec::new(), [None, None]);
    for (row, kept) in done {
        if let Some((k, image)) = kept {
            strip[k] = Some(image);
        }
        rows.push(row);
    }
    Ok((rows, strip))
}

/// The acne table for people.
pub fn acne_text(rows: &[AcneRow]) -> String {
    let mut out = format!(
        "  {:<15} {:<7} {:>11} {:>12} {:>16} {:>11}\n",
        "offset", "shading", "translation", "acne_pixels", "self_hit_pixels", "mean_offset"
    );
    for r in rows {
        let offset = serde_json::to_value(r.offset).unwrap_or_default();
        out += &format!(
            "  {:<15} {:<7} {:>11} {:>12} {:>16} {:>11.2e}\n",
            offset.as_str().unwrap_or(""),
            r.shading,
            r.translation,
            r.acne_pixels,
            r.self_hit_pixels,
            r.mean_offset
        );
    }
    out
}
