//! Chapter 11's text tables: the budgets, the pixel bound beside them, and the cameras.

use super::{BudgetRow, CameraRow};

/// The human table of the budgets.
pub fn table(rows: &[BudgetRow]) -> String {
    let mut out = format!(
        "  {:>6} {:>16} {:>8} {:>7} {:>7} {:>8} {:>7} {:>6} {:>6} {:>6} {:>6}\n",
        "budget",
        "best uniform",
        "p95",
        "adapt",
        "ratio",
        "p95",
        "max",
        "folds",
        "silh",
        "u-silh",
        "leaks"
    );
    for r in rows {
        let (b, a) = (&r.best_uniform, &r.adaptive.mesh);
        out.push_str(&format!(
            "  {:>5}° {:>16} {:>7.3}° {:>7} {:>6.2}× {:>7.3}° {:>6.1}° {:>6} {:>6} {:>6} {:>6}\n",
            r.budget_deg,
            b.label(),
            b.p95_deg,
            a.triangles,
            r.ratio_to_best_uniform,
            a.error.p95_deg,
            a.error.max_deg,
            r.folds,
            a.silhouette_pixels,
            r.uniform.silhouette_pixels,
            a.leaks
        ));
    }
    out
}

/// Per budget, the pixel-bound mesh against the adaptive and uniform ones: what bounding the
/// outline costs in triangles and gives in silhouette pixels.
pub(super) fn pixel_bound_rows(rows: &[BudgetRow]) -> Vec<serde_json::Value> {
    rows.iter()
        .map(|r| {
            let b = &r.pixel_bound;
            serde_json::json!({
                "budget_deg": r.budget_deg,
                "px": b.px,
                "triangles": b.mesh.triangles,
                "p95_deg": b.mesh.error.p95_deg,
                "silhouette_pixels": b.mesh.silhouette_pixels,
                "adaptive_silhouette_pixels": r.adaptive.mesh.silhouette_pixels,
                "uniform_silhouette_pixels": r.uniform.silhouette_pixels,
                "best_uniform": b.best_uniform,
                "best_uniform_silhouette_pixels": b.best_uniform_silhouette_pixels,
                "ratio_to_best_uniform": b.ratio_to_best_uniform,
                "leaks": b.mesh.leaks,
            })
        })
        .collect()
}

/// The human table of the pixel bound: the bounded mesh against the best uniform mesh that
/// meets the same p95 and outline error.
pub fn pixel_bound_table(rows: &[BudgetRow]) -> String {
    let mut out = format!(
        "  {:>6} {:>5} {:>8} {:>8} {:>7} {:>7} {:>16} {:>7} {:>7} {:>6}\n",
        "budget",
        "px",
        "bounded",
        "p95",
        "silh",
        "adapt",
        "best uniform",
        "u-silh",
        "ratio",
        "leaks"
    );
    for r in rows {
        let b = &r.pixel_bound;
        out.push_str(&format!(
            "  {:>5}° {:>5} {:>8} {:>7.3}° {:>7} {:>7} {:>16} {:>7} {:>6.2}× {:>6}\n",
            r.budget_deg,
            b.px,
            b.mesh.triangles,
            b.mesh.error.p95_deg,
            b.mesh.silhouette_pixels,
            r.adaptive.mesh.silhouette_pixels,
            b.best_uniform.label(),
            b.best_uniform_silhouette_pixels,
            b.ratio_to_best_uniform,
            b.mesh.leaks
        ));
    }
    out
}

/// The human table of the other cameras.
pub fn camera_table(rows: &[CameraRow]) -> String {
    let mut out = format!(
        "  {:<10} {:>6} {:>16} {:>7} {:>7} {:>8} {:>7} {:>6}  {}\n",
        "camera", "budget", "best uniform", "adapt", "ratio", "p95", "max", "folds", "where"
    );
    for c in rows {
        let b = &c.best_uniform;
        out.push_str(&format!(
            "  {:<10} {:>5}° {:>16} {:>7} {:>6.2}× {:>7.3}° {:>6.1}° {:>6}  {}\n",
            c.camera,
            c.budget_deg,
            b.label(),
            c.adaptive_triangles,
            c.ratio_to_best_uniform,
            c.error.p95_deg,
            c.error.max_deg,
            c.folds,
            c.max_part
        ));
    }
    out
}

/// The smallest ratio to the best uniform mesh over every budget and camera, and the folds
/// of all their adaptive meshes together.
pub(super) fn baseline_summary(rows: &[BudgetRow], cameras: &[CameraRow]) -> (f64, usize) {
    let min = rows
        .iter()
        .map(|r| r.ratio_to_best_uniform)
        .chain(cameras.iter().map(|c| c.ratio_to_best_uniform))
        .fold(f64::INFINITY, f64::min);
    let folds = rows.iter().map(|r| r.folds).sum::<usize>()
        + cameras.iter().map(|c| c.folds).sum::<usize>();
    (min, folds)
}
