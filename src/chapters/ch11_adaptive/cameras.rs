//! Chapter 11's check from the two other cameras: the adaptive mesh planned there, measured
//! there, against the best uniform mesh there.

use super::{error_and_worst_part, view_from, BestUniform, UniformSearch, BUDGETS};
use crate::error::Result;
use crate::measure::adaptive_rates::{
    adaptive_teapot, shaded_scene, RatePlanner, ADAPTIVE_WEIGHTING,
};
use crate::measure::stats::AngleStats;
use crate::render::scene::Viewpoint;
use rayon::prelude::*;

/// One camera's check: the adaptive mesh planned there, measured there.
#[derive(Debug, Clone, serde::Serialize)]
pub struct CameraRow {
    /// The camera's name.
    pub camera: &'static str,
    /// The budget.
    pub budget_deg: f64,
    /// The best uniform mesh meeting it there under any weighting: the baseline.
    pub best_uniform: BestUniform,
    /// The best uniform mesh's triangles per adaptive triangle.
    pub ratio_to_best_uniform: f64,
    /// The adaptive mesh's triangles.
    pub adaptive_triangles: usize,
    /// Adaptive triangles whose face is turned more than 90° from the surface.
    pub folds: usize,
    /// The adaptive mesh's measured error there.
    #[serde(flatten)]
    pub error: AngleStats,
    /// Where its largest error is.
    pub max_part: &'static str,
}

/// Every budget from `left_low` and `high_back` at `size`, planned there (with `px`, as
/// `--adaptive-px`).
/// The cameras are planned side by side: nothing here is timed, and each planner's mesh
/// builds are single-threaded, which the other camera's work fills.
pub fn camera_rows(size: (u32, u32), px: Option<f64>) -> Result<Vec<CameraRow>> {
    let rows: Vec<Result<Vec<CameraRow>>> = Viewpoint::ALL[1..]
        .par_iter()
        .map(|viewpoint| camera_rows_from(*viewpoint, size, px))
        .collect();
    Ok(rows.into_iter().collect::<Result<Vec<_>>>()?.concat())
}

/// Every budget from `viewpoint` at `size`, planned there.
fn camera_rows_from(
    viewpoint: Viewpoint,
    (w, h): (u32, u32),
    px: Option<f64>,
) -> Result<Vec<CameraRow>> {
    let mut cameras = Vec::new();
    let (name, view) = (viewpoint.name(), view_from(viewpoint.direction(), w, h)?);
    let mut planner = RatePlanner::new(view, ADAPTIVE_WEIGHTING);
    let mut search = UniformSearch::new();
    for &budget in &BUDGETS {
        eprintln!("chapter 11: {budget}° from {name}");
        let best_uniform = search.best(budget, &view)?;
        let (mesh, _, _) = adaptive_teapot(&mut planner, budget, px)?;
        let scene = shaded_scene(mesh, &view, ADAPTIVE_WEIGHTING);
        let (error, max_part) = error_and_worst_part(&scene, &view);
        let adaptive_triangles = scene.mesh().triangles.len();
        cameras.push(CameraRow {
            camera: name,
            budget_deg: budget,
            ratio_to_best_uniform: best_uniform.triangles as f64 / adaptive_triangles.max(1) as f64,
            best_uniform,
            adaptive_triangles,
            folds: scene.mesh().folded_triangles().len(),
            error,
            max_part,
        });
    }
    Ok(cameras)
}
