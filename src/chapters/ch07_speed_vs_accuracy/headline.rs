//! The chapter's headline, the cheapest point within 1°, decided so that noise cannot flip it:
//! the points whose single sweep timing came close are timed again in interleaved rounds, and
//! a point wins only when all its rounds beat all of every rival's; otherwise it is a tie.

use super::{frame_like, method_scene, Point, ShadingMethod};
use crate::chapters::common::load_named;
use crate::error::{Error, Result};
use crate::geometry::adaptive::teapot_adaptive;
use crate::render::camera::render;
use crate::render::scene::Scene;
use crate::trace::world::TracedAs;
use std::time::Instant;

/// Interleaved timing rounds of each contender.
pub const ROUNDS: usize = 5;
/// A point contends when its sweep time is within this factor of the fastest one's.
pub const CONTENDER_FACTOR: f64 = 1.5;
/// At most this many contenders, the fastest by the sweep.
pub const MAX_CONTENDERS: usize = 4;

/// One contender's rounds, in milliseconds.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Contender {
    /// The point, as `Point::mesh_label` names it.
    pub point: String,
    /// The median of its rounds.
    pub median_ms: f64,
    /// Its fastest round.
    pub min_ms: f64,
    /// Its slowest round.
    pub max_ms: f64,
}

/// The headline and the rounds behind it: "barycentric_area n=8 (52.2 ms)" when one point's
/// slowest round beats every rival's fastest, else "tied within noise: …" naming, in the
/// order of their names, every point whose rounds overlap the fastest median's.
pub fn cheapest_within(
    points: &[Point],
    surface: &str,
    max_deg: f64,
    reference: &Scene,
    size: (u32, u32),
    samples: u32,
) -> Result<Option<(String, Vec<Contender>)>> {
    let mut within: Vec<&Point> = points
        .iter()
        .filter(|p| p.surface == surface && p.mean_deg <= max_deg)
        .collect();
    within.sort_by(|a, b| a.render_ms.total_cmp(&b.render_ms));
    let Some(fastest) = within.first().map(|p| p.render_ms) else {
        return Ok(None);
    };
    let contenders: Vec<&Point> = within
        .into_iter()
        .filter(|p| p.render_ms <= fastest * CONTENDER_FACTOR)
        .take(MAX_CONTENDERS)
        .collect();
    let scenes: Vec<Scene> = contenders
        .iter()
        .map(|p| point_scene(p, surface, reference))
        .collect::<Result<_>>()?;
    // Round-robin, so that a slow moment of the machine falls on every contender alike.
    let mut times = vec![Vec::with_capacity(ROUNDS); scenes.len()];
    for _ in 0..ROUNDS {
        for (scene, t) in scenes.iter().zip(&mut times) {
            let start = Instant::now();
            std::hint::black_box(render(scene, size.0, size.1, samples));
            t.push(start.elapsed().as_secs_f64() * 1e3);
        }
    }
    let mut rounds: Vec<Contender> = contenders
        .iter()
        .zip(&mut times)
        .map(|(p, t)| Contender {
            point: p.mesh_label(),
            median_ms: crate::measure::cost::median(t),
            min_ms: t.iter().copied().fold(f64::INFINITY, f64::min),
            max_ms: t.iter().copied().fold(0.0, f64::max),
        })
        .collect();
    rounds.sort_by(|a, b| a.median_ms.total_cmp(&b.median_ms));
    let best = &rounds[0];
    let mut tied: Vec<&Contender> = rounds.iter().filter(|c| c.min_ms <= best.max_ms).collect();
    let headline = if tied.len() == 1 {
        format!("{} ({:.1} ms)", best.point, best.median_ms)
    } else {
        tied.sort_by(|a, b| a.point.cmp(&b.point));
        let names: Vec<&str> = tied.iter().map(|c| c.point.as_str()).collect();
        format!("tied within noise: {}", names.join(", "))
    };
    Ok(Some((headline, rounds)))
}

/// The scene a swept point was measured on: its mesh shaded by its method, framed like the
/// reference (the exact surface is the reference itself).
pub fn point_scene(point: &Point, surface: &str, reference: &Scene) -> Result<Scene> {
    if let Some(rates) = &point.patch_rates {
        let mut base = Scene::standard(teapot_adaptive(rates)?);
        frame_like(&mut base, reference);
        return method_scene(&base, ShadingMethod::adaptive());
    }
    let method = ShadingMethod::all()
        .into_iter()
        .find(|m| m.name() == point.method)
        .ok_or_else(|| Error::new(format!("no swept method is called {}", point.method)))?;
    if method.geometry == TracedAs::Exact {
        return Ok(reference.clone());
    }
    let mut base = Scene::standard(load_named(surface, point.tessellation)?);
    frame_like(&mut base, reference);
    method_scene(&base, method)
}
