//! What the exact surface costs beside the meshes (chapter 10): time per primary ray, timed
//! alternately with the n = 8 mesh; memory; and the stability counts.

use super::{round, rung_scene, Row, RUNGS, STABILITY_OFFSETS, TIMING_REPS};
use crate::error::Result;
use crate::geometry::teapot::teapot_patches;
use crate::measure::cost::median;
use crate::measure::exact_stability::{aimed_ray_counts, StabilityCounts};
use crate::render::scene::Scene;

/// Nanoseconds per primary ray through the pixel centres, nearest hit only: the median of
/// `TIMING_REPS` passes.
pub(super) fn ns_per_primary_ray(scene: &Scene, size: (u32, u32)) -> f64 {
    let mut passes: Vec<f64> = (0..TIMING_REPS).map(|_| ns_per_pass(scene, size)).collect();
    round(median(&mut passes), 1)
}

/// Rounds of the table's timing: each round times every scene once, in order.
pub const TIMING_ROUNDS: usize = 7;

/// Sets each row's `ns_per_ray` to the median over `TIMING_ROUNDS` interleaved rounds of its
/// scene's time per primary ray (one pass per scene per round): a shared machine's slow
/// moments fall on every scene alike, so neighbouring points of the chart keep their order.
pub(super) fn time_interleaved(rows: &mut [Row], scenes: &[Scene], size: (u32, u32)) {
    let mut times = vec![Vec::with_capacity(TIMING_ROUNDS); scenes.len()];
    for _ in 0..TIMING_ROUNDS {
        for (scene, t) in scenes.iter().zip(&mut times) {
            t.push(ns_per_pass(scene, size));
        }
    }
    for (row, t) in rows.iter_mut().zip(&mut times) {
        row.ns_per_ray = round(median(t), 1);
    }
}

/// One pass of primary rays through the pixel centres, nearest hit only: nanoseconds per ray.
fn ns_per_pass(scene: &Scene, (w, h): (u32, u32)) -> f64 {
    let rays: Vec<_> = (0..w * h)
        .map(|p| {
            let (x, y) = ((p % w) as f32 + 0.5, (p / w) as f32 + 0.5);
            scene.camera.ray(x, y, w, h)
        })
        .collect();
    let start = std::time::Instant::now();
    let hits = rays
        .iter()
        .filter(|r| {
            scene
                .world
                .intersect_mesh(r, 0.0, f32::INFINITY, None)
                .is_some()
        })
        .count();
    let seconds = start.elapsed().as_secs_f64();
    std::hint::black_box(hits);
    seconds * 1e9 / rays.len().max(1) as f64
}

/// The exact intersector's figures: cost, memory and the stability counts.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ExactFigures {
    /// Nanoseconds per primary ray on the exact teapot.
    pub ns_per_ray: f64,
    /// The same for the n = 8 smooth mesh, timed alternately with it.
    pub mesh_n8_ns_per_ray: f64,
    /// The median over the rounds of exact / mesh time per ray (the target is at most 5).
    pub ratio_to_mesh_n8: f64,
    /// Bytes of the 32 patches and their quadtrees (the target: a megabyte at most).
    pub memory_bytes: usize,
    /// Rays aimed at every patch, at the origin and moved 1e3 away.
    pub stability: Vec<StabilityCounts>,
}

/// Timing rounds of the exact surface against the n = 8 mesh, alternating, for the ratio.
const RATIO_ROUNDS: usize = 7;

/// Measures the exact intersector (`reference`, chapter 10's exact scene) at `size`: its cost per primary ray against the n = 8 smooth
/// mesh's, timed alternately in `RATIO_ROUNDS` rounds (the median of each, and of their
/// ratios: a shared machine's drift falls on both alike), its memory and stability counts.
pub fn exact_figures(exact: &Scene, size: (u32, u32)) -> Result<ExactFigures> {
    let mesh = rung_scene(exact, RUNGS[1], 8, 1)?;
    let (mut e, mut m, mut ratios) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..RATIO_ROUNDS {
        let (a, b) = (
            ns_per_primary_ray(exact, size),
            ns_per_primary_ray(&mesh, size),
        );
        e.push(a);
        m.push(b);
        ratios.push(a / b);
    }
    let patches = teapot_patches();
    Ok(ExactFigures {
        ns_per_ray: median(&mut e),
        mesh_n8_ns_per_ray: median(&mut m),
        ratio_to_mesh_n8: round(median(&mut ratios), 2),
        memory_bytes: exact.world.tracer_bytes(),
        stability: STABILITY_OFFSETS
            .iter()
            .map(|&o| aimed_ray_counts(&patches, o))
            .collect(),
    })
}
