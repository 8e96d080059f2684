//! Chapter 10's table: every rung at every tessellation, then the exact surface, measured
//! against the exact render; and its text form.

use super::cost::time_interleaved;
use super::{measure, rung_scene, Row, Rung, Truth, FRAMING_TESSELLATION, RUNGS};
use crate::error::Result;
use crate::measure::cost::elapsed_ms;
use crate::render::scene::Scene;
use std::time::Instant;

/// The table: every rung at every tessellation in `tessellations`, then the exact surface, all
/// framed and measured against `reference` (`reference_scene`), and timed in interleaved
/// rounds.
pub fn table(
    reference: &Scene,
    tessellations: &[u32],
    refine: u32,
    size: (u32, u32),
) -> Result<Vec<Row>> {
    let exact = Truth::of(reference, size);
    let (mut rows, mut scenes) = (Vec::new(), Vec::new());
    for &n in tessellations {
        for rung in RUNGS {
            let start = Instant::now();
            let scene = rung_scene(reference, rung, n, refine)?;
            let build_ms = elapsed_ms(start);
            rows.push(Row {
                build_ms,
                ..measure(&scene, rung, n, refine, &exact, size)
            });
            scenes.push(scene);
        }
    }
    let start = Instant::now();
    let scene = rung_scene(reference, Rung::EXACT, FRAMING_TESSELLATION, refine)?;
    let build_ms = elapsed_ms(start);
    rows.push(Row {
        build_ms,
        ..measure(
            &scene,
            Rung::EXACT,
            FRAMING_TESSELLATION,
            refine,
            &exact,
            size,
        )
    });
    scenes.push(scene);
    time_interleaved(&mut rows, &scenes, size);
    Ok(rows)
}

/// The table for people.
pub fn table_text(rows: &[Row]) -> String {
    let mut out = format!(
        "  {:<6} {:<7} {:>2} {:>2} {:>9} {:>7} {:>8} {:>9} {:>7} {:>7} {:>6} {:>9} {:>7}\n",
        "geom",
        "shading",
        "n",
        "k",
        "triangles",
        "sil_px",
        "sil_‰",
        "pos_err",
        "mean°",
        "p95°",
        "term%",
        "build_ms",
        "ns/ray"
    );
    for r in rows {
        let g = serde_json::to_value(r.geometry).unwrap_or_default();
        let opt = |x: Option<u32>| x.map_or("-".into(), |v| v.to_string());
        let n = match r.adaptive_deg {
            Some(budget) => format!("{budget}°"),
            None => opt(r.tessellation),
        };
        out += &format!(
            "  {:<6} {:<7} {:>2} {:>2} {:>9} {:>7} {:>8.2} {:>9.2e} {:>7.3} {:>7.3} {:>6.2} {:>9.1} {:>7.0}\n",
            g.as_str().unwrap_or(""),
            r.shading,
            n,
            opt(r.refine),
            r.triangles.map_or("-".into(), |t| t.to_string()),
            r.silhouette_pixels,
            r.silhouette_per_mille,
            r.max_position_error,
            r.mean_deg,
            r.p95_deg,
            r.terminator_percent,
            r.build_ms,
            r.ns_per_ray
        );
    }
    out
}
