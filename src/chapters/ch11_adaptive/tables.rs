//! Chapter 11's text tables: the budgets, the pixel bound beside them, and the cameras.

use super::{BudgetRow, CameraRow};

/// The human table of the budgets.
pub fn table(rows: &[BudgetRow]) -> String {
    let mut out = format!(
        "  {:>6} {:>4} {:>8} {:>8} {:>7} {:>8} {:>7} {:>7} {:>6} {:>6}\n",
        "budget", "n", "uniform", "p95", "adapt", "p95", "max", "ratio", "silh", "leaks"
    );
    for r in rows {
        let (u, a) = (&r.uniform, &r.adaptive.mesh);
        out.push_str(&format!(
            "  {:>5}° {:>4} {:>8} {:>7.3}° {:>7} {:>7.3}° {:>6.1}° {:>6.2}× {:>6} {:>6}\n",
            r.budget_deg,
            u.tessellation.unwrap_or(0),
            u.triangles,
            u.error.p95_deg,
            a.triangles,
            a.error.p95_deg,
            a.error.max_deg,
            r.triangle_ratio,
            a.silhouette_pixels,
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
                "leaks": b.mesh.leaks,
            })
        })
        .collect()
}

/// The human table of the pixel bound.
pub fn pixel_bound_table(rows: &[BudgetRow]) -> String {
    let mut out = format!(
        "  {:>6} {:>5} {:>8} {:>8} {:>7} {:>7} {:>7} {:>6}
",
        "budget", "px", "bounded", "p95", "silh", "adapt", "uniform", "leaks"
    );
    for r in rows {
        let b = &r.pixel_bound;
        out.push_str(&format!(
            "  {:>5}° {:>5} {:>8} {:>7.3}° {:>7} {:>7} {:>7} {:>6}\n",
            r.budget_deg,
            b.px,
            b.mesh.triangles,
            b.mesh.error.p95_deg,
            b.mesh.silhouette_pixels,
            r.adaptive.mesh.silhouette_pixels,
            r.uniform.silhouette_pixels,
            b.mesh.leaks
        ));
    }
    out
}

/// The human table of the other cameras.
pub fn camera_table(rows: &[CameraRow]) -> String {
    let mut out = format!(
        "  {:<10} {:>6} {:>4} {:>8} {:>7} {:>7} {:>8} {:>7}  {}\n",
        "camera", "budget", "n", "uniform", "adapt", "ratio", "p95", "max", "where"
    );
    for c in rows {
        out.push_str(&format!(
            "  {:<10} {:>5}° {:>4} {:>8} {:>7} {:>6.2}× {:>7.3}° {:>6.1}°  {}\n",
            c.camera,
            c.budget_deg,
            c.uniform_tessellation,
            c.uniform_triangles,
            c.adaptive_triangles,
            c.triangle_ratio,
            c.error.p95_deg,
            c.error.max_deg,
            c.max_part
        ));
    }
    out
}
