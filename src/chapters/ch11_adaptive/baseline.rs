//! Chapter 11's baseline: the best uniform mesh for a budget (the coarsest n under any
//! vertex weighting the chapters offer), alone and with an outline bound as well.

use crate::error::{Error, Result};
use crate::geometry::adaptive::{Rates, MAX_RATE};
use crate::geometry::normals::Weighting;
use crate::geometry::teapot::teapot;
use crate::measure::adaptive_rates::{measure_every_weighting, View};
use crate::measure::silhouette::{mesh_mask, silhouette_error};
use crate::trace::world::World;

/// The coarsest uniform n from `from` up whose measured p95, shaded with `weighting`, meets
/// `budget` at `view`, and that p95.
pub fn coarsest_uniform(
    budget: f64,
    view: &View,
    from: u32,
    weighting: Weighting,
) -> Result<(u32, f64)> {
    for n in from.max(1)..=MAX_RATE {
        let rates = vec![Rates { u: n, v: n }; 32];
        let m = crate::measure::adaptive_rates::measure(&rates, view, weighting)?;
        if m.p95_deg <= budget {
            return Ok((n, m.p95_deg));
        }
    }
    Err(Error::new(format!(
        "no uniform n up to {MAX_RATE} meets {budget}°"
    )))
}

/// The best uniform mesh for a budget: the coarsest uniform n that meets it under any of the
/// vertex weightings the chapters offer, with the weighting that got there.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BestUniform {
    /// The weighting (area, uniform, angle or max).
    pub weighting: Weighting,
    /// Its n.
    pub tessellation: u32,
    /// Its triangles.
    pub triangles: usize,
    /// Its measured p95, in degrees.
    pub p95_deg: f64,
}

impl BestUniform {
    /// As the tables show it: "area n=7 3080".
    pub fn label(&self) -> String {
        format!(
            "{} n={} {}",
            self.weighting.name(),
            self.tessellation,
            self.triangles
        )
    }
}

/// Searches the best uniform mesh budget after budget (largest first): the coarsest n that
/// meets a budget only grows as the budget shrinks, so each search starts where the last one
/// stopped, and each n is measured under every weighting in one pass.
pub struct UniformSearch {
    from: u32,
}

impl UniformSearch {
    /// A search from n = 1.
    pub fn new() -> Self {
        UniformSearch { from: 1 }
    }

    /// The best uniform mesh for `budget` at `view`: the first n at which any weighting meets
    /// it, with the weighting of the smallest p95 there.
    pub fn best(&mut self, budget: f64, view: &View) -> Result<BestUniform> {
        for n in self.from..=MAX_RATE {
            if let Some(best) = best_at(n, budget, view)? {
                self.from = n;
                return Ok(best);
            }
        }
        Err(Error::new(format!(
            "no uniform n up to {MAX_RATE} meets {budget}° under any weighting"
        )))
    }
}

/// The uniform teapot at `n` with the weighting of the smallest p95 that meets `budget` at
/// `view`, if any does.
fn best_at(n: u32, budget: f64, view: &View) -> Result<Option<BestUniform>> {
    let rates = vec![Rates { u: n, v: n }; 32];
    let stats = measure_every_weighting(&rates, view)?;
    let met = Weighting::ALL
        .into_iter()
        .zip(stats)
        .filter(|(_, s)| s.p95_deg <= budget)
        .min_by(|a, b| a.1.p95_deg.total_cmp(&b.1.p95_deg));
    let Some((weighting, s)) = met else {
        return Ok(None);
    };
    Ok(Some(BestUniform {
        weighting,
        tessellation: n,
        triangles: teapot(n)?.triangles.len(),
        p95_deg: s.p95_deg,
    }))
}

impl Default for UniformSearch {
    fn default() -> Self {
        Self::new()
    }
}

/// The uniform teapot's silhouette pixels against the exact surface's `exact` mask at `view`.
pub fn uniform_silhouette_pixels(n: u32, view: &View, exact: &[bool]) -> Result<usize> {
    let world = World::new(teapot(n)?);
    let bvh = world
        .bvh()
        .ok_or_else(|| Error::new("a uniform teapot is a mesh"))?;
    let mask = mesh_mask(bvh, &view.camera, view.width, view.height);
    Ok(silhouette_error(exact, &mask).silhouette_pixels)
}

/// The best uniform mesh meeting two budgets at once: the p95 (`p95_best`, the best uniform
/// mesh for it alone, searched already) and at most `silhouette_pixels` of outline error. No
/// n below `p95_best`'s meets the p95 under any weighting, so the search starts there; at
/// the first n whose outline is within the bound, the weighting with the smallest p95 that
/// meets the budget is taken (n goes on when none does). Returns it and its outline pixels.
pub fn best_uniform_both(
    budget: f64,
    p95_best: &BestUniform,
    silhouette_pixels: usize,
    view: &View,
    exact: &[bool],
) -> Result<(BestUniform, usize)> {
    for n in p95_best.tessellation..=MAX_RATE {
        let outline = uniform_silhouette_pixels(n, view, exact)?;
        if outline > silhouette_pixels {
            continue;
        }
        if let Some(best) = best_at(n, budget, view)? {
            return Ok((best, outline));
        }
    }
    Err(Error::new(format!(
        "no uniform n up to {MAX_RATE} meets {budget}° and {silhouette_pixels} silhouette pixels"
    )))
}
