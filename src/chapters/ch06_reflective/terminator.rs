//! The shadow terminator of coarse smooth meshes: how often a lit sample's shadow ray is
//! blocked by the mesh right next to where it starts.

use super::{terminator_scene, TERMINATOR_TESSELLATIONS};
use crate::error::Result;
use crate::geometry::teapot::teapot;
use crate::render::camera::par_pixels;
use crate::render::scene::Scene;
use crate::render::settings::Terminator;
use crate::render::surface_point::hit_corners;
use crate::trace::ray::Ray;
use crate::trace::world::WorldHit;
use rayon::prelude::*;

/// One line of the terminator table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TerminatorRow {
    /// Teapot tessellation.
    pub tessellation: u32,
    /// Where shadow rays start: flat or hanika.
    pub terminator: Terminator,
    /// (pixel, light) pairs on the lit side of the shading normal.
    pub lit_samples: usize,
    /// Of those, the ones whose shadow ray the mesh blocks within two edge lengths of its
    /// start (or whose flat facet faces away from the light): the terminator's shadow.
    pub locally_blocked: usize,
    /// `locally_blocked / lit_samples`, in percent.
    pub blocked_percent: f64,
}

/// How near its start a blocked shadow ray counts as the terminator's shadow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Near {
    /// Within two edge lengths of the triangle hit (chapter 6: the neighbouring facets).
    TwoEdges,
    /// Within this distance, the same for every geometry (chapter 10 compares meshes with the
    /// exact surface, which has no edges).
    Distance(f32),
}

/// Measures how often the world shadows itself near the shading point in `scene`.
pub fn terminator_row(
    scene: &Scene,
    tessellation: u32,
    size: (u32, u32),
    near: Near,
) -> TerminatorRow {
    let (w, h) = size;
    let per_pixel = par_pixels(w, h, "terminator", |x, y| {
        let ray = scene.camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
        let Some((hit, sp)) = scene.first_hit(&ray) else {
            return (0usize, 0usize);
        };
        let near = match (near, hit) {
            (Near::Distance(d), _) => d,
            (Near::TwoEdges, WorldHit::Triangle(hit)) => {
                let [a, b, c] = hit_corners(scene.mesh(), &hit);
                2.0 * (a - b).length().max((b - c).length()).max((c - a).length())
            }
            // The exact surface has no edges: only the fixed distance applies.
            (Near::TwoEdges, _) => 0.0,
        };
        let origin = scene.shadow_origin(&sp);
        let (mut lit, mut blocked) = (0, 0);
        for light in &scene.lights {
            // Lit side as the shading sees it (from the hit); the shadow ray from `origin`.
            let l = (light.position - sp.position).normalize();
            if sp.shading_normal.dot(l) <= 0.0 {
                continue;
            }
            lit += 1;
            let shadow = Ray::new(origin, (light.position - origin).normalize());
            if scene.self_shadowed(&sp, l) || scene.world.occluded_mesh(&shadow, 0.0, near, None) {
                blocked += 1;
            }
        }
        (lit, blocked)
    });
    let lit_samples = per_pixel.iter().map(|p| p.0).sum::<usize>();
    let locally_blocked = per_pixel.iter().map(|p| p.1).sum::<usize>();
    TerminatorRow {
        tessellation,
        terminator: scene.integrator.terminator,
        lit_samples,
        locally_blocked,
        blocked_percent: (100.0 * locally_blocked as f64 / lit_samples.max(1) as f64 * 1e3).round()
            / 1e3,
    }
}

/// The terminator table: flat and Hanika origins over `TERMINATOR_TESSELLATIONS`.
pub fn terminator_table(size: (u32, u32)) -> Result<Vec<TerminatorRow>> {
    let jobs: Vec<(u32, Terminator)> = TERMINATOR_TESSELLATIONS
        .into_iter()
        .flat_map(|n| [Terminator::Flat, Terminator::Hanika].map(|t| (n, t)))
        .collect();
    // The rows in parallel (each is parallel too), so that building one teapot overlaps
    // measuring another; collected in table order.
    jobs.par_iter()
        .map(|&(n, t)| {
            let s = terminator_scene(teapot(n)?, t);
            Ok(terminator_row(&s, n, size, Near::TwoEdges))
        })
        .collect()
}

/// The terminator table for people.
pub fn terminator_text(rows: &[TerminatorRow]) -> String {
    let mut out = format!(
        "  {:>12} {:<10} {:>11} {:>15} {:>9}\n",
        "tessellation", "terminator", "lit_samples", "locally_blocked", "percent"
    );
    for r in rows {
        let t = serde_json::to_value(r.terminator).unwrap_or_default();
        out += &format!(
            "  {:>12} {:<10} {:>11} {:>15} {:>9.3}\n",
            r.tessellation,
            t.as_str().unwrap_or(""),
            r.lit_samples,
            r.locally_blocked,
            r.blocked_percent
        );
    }
    out
}
