//! What chapter 7 shows people: cost against error for one surface, a series per method and
//! the Pareto front ringed; the table of every point; criterion's own figures beside ours.

use super::{Point, ShadingMethod, ADAPTIVE_METHOD};
use crate::io::chart::{Chart, Series, SeriesLabelPosition};
use std::path::Path;

/// Which error a chart puts on its y axis.
#[derive(Debug, Clone, Copy)]
pub enum ErrorAxis {
    /// Mean angle to the exact normal.
    AngleDeg,
    /// RMS distance from the reference image.
    ImageRms,
    /// Silhouette pixels per 1000 object pixels (chapter 10's measure).
    Silhouette,
}

/// The cost–error chart of one surface: a series per method (tessellation grows along it),
/// the Pareto front (by the chart's own error) ringed and joined.
pub fn chart(points: &[Point], surface: &str, axis: ErrorAxis) -> Chart {
    let y = |p: &Point| match axis {
        ErrorAxis::AngleDeg => p.mean_deg.max(1e-4),
        ErrorAxis::ImageRms => p.image_rms.max(1e-5),
        // The exact surface has no silhouette error: it sits on the axis's floor.
        ErrorAxis::Silhouette => p.silhouette_per_mille.max(1e-2),
    };
    let of_surface: Vec<&Point> = points.iter().filter(|p| p.surface == surface).collect();
    let (series, front) = series_and_front(&of_surface, |p| Some((p.render_ms, y(p))));
    let (what, unit) = match axis {
        ErrorAxis::AngleDeg => ("normal error", "mean angle to the exact normal, degrees"),
        ErrorAxis::ImageRms => ("image error", "RMS distance from the exact render (0-1)"),
        ErrorAxis::Silhouette => (
            "silhouette error",
            "pixels whose hit differs from the exact surface's, per 1000",
        ),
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

/// Every method's name, in the charts' order: the mesh methods, the curved meshes, the exact
/// surface, then the adaptive teapot.
fn method_names() -> Vec<String> {
    let mut names: Vec<String> = ShadingMethod::all().iter().map(|m| m.name()).collect();
    names.push(ADAPTIVE_METHOD.into());
    names
}

/// A series per method (those with points) of `xy` over `points`, and the front: walked by x,
/// each point with a smaller y than every point before it.
fn series_and_front(
    points: &[&Point],
    xy: impl Fn(&Point) -> Option<(f64, f64)>,
) -> (Vec<Series>, Vec<(f64, f64)>) {
    let series = method_names()
        .into_iter()
        .map(|name| Series {
            points: points
                .iter()
                .filter(|p| p.method == name)
                .filter_map(|p| xy(p))
                .collect(),
            name,
            line: true,
        })
        .filter(|s| !s.points.is_empty())
        .collect();
    let mut by_x: Vec<(f64, f64)> = points.iter().filter_map(|p| xy(p)).collect();
    by_x.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    let mut front = Vec::new();
    for (x, e) in by_x {
        if front.last().is_none_or(|&(_, best): &(f64, f64)| e < best) {
            front.push((x, e));
        }
    }
    (series, front)
}

/// The p95 normal error of one surface against the triangles traced (a curved mesh's refined
/// ones; the exact surface has none and is left out): where memory and build time go, and
/// where the adaptive teapot saves them. The front is the fewest triangles for each error.
pub fn triangle_chart(points: &[Point], surface: &str) -> Chart {
    let of_surface: Vec<&Point> = points.iter().filter(|p| p.surface == surface).collect();
    let (series, front) = series_and_front(&of_surface, |p| {
        (p.triangles > 0).then(|| (p.triangles as f64, p.p95_deg.max(1e-4)))
    });
    Chart {
        title: format!("{surface}: triangles against normal error"),
        x_label: "triangles traced".into(),
        y_label: "p95 angle to the exact normal, degrees".into(),
        series,
        highlight: Some(Series {
            name: "fewest triangles for the error".into(),
            points: front,
            line: true,
        }),
        legend: SeriesLabelPosition::UpperRight,
    }
}

/// Criterion's own median ns per normal, if `cargo bench --bench normals` has run here.
pub fn criterion_ns_per_normal() -> serde_json::Value {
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

/// The sweep for people: one line per point, the front starred.
pub fn points_text(points: &[Point]) -> String {
    let mut out = format!(
        "  {:<7} {:<19} {:>4} {:>8} {:>9} {:>7} {:>8} {:>8} {:>9} {:>7}\n",
        "surface", "method", "n", "tris", "ms", "ns/nrm", "mean°", "p95°", "img_rms", "sil_‰"
    );
    for p in points {
        let n = match p.adaptive_deg {
            Some(budget) => format!("{budget}°"),
            None => p.tessellation.to_string(),
        };
        out += &format!(
            "  {:<7} {:<19} {:>4} {:>8} {:>9.2} {:>7.1} {:>8.3} {:>8.3} {:>9.5} {:>7.2}{}\n",
            p.surface,
            p.method,
            n,
            p.triangles,
            p.render_ms,
            p.ns_per_normal,
            p.mean_deg,
            p.p95_deg,
            p.image_rms,
            p.silhouette_per_mille,
            if p.pareto { " *" } else { "" }
        );
    }
    out
}
