//! Chapter 11's rates: for a budget on smooth shading's normal error (the 95th percentile over
//! hit pixels, as chapter 5 measures it), each teapot patch's rates along u and along v.
//!
//! 1. **See.** The exact surface is traced through every pixel of the view: which patch, at
//!    which (u, v), each pixel sees (`predict::PatchPixels`). Unseen patches have no pixels.
//! 2. **Predict.** For every patch and every candidate pair of rates, the pixels whose blended
//!    vertex normal would miss the exact one by more than each budget rung (`predict`).
//! 3. **Spend globally.** The p95 allows 5% of all pixels above the budget, wherever they are:
//!    a Lagrangian choice per patch (fewest triangles + λ · pixels over) with λ as small as the
//!    allowance permits, so patches seen in few pixels, or hard to fix, stay coarse.
//! 4. **Measure.** The mesh is built and chapter 5's measurement run on it. If the p95 misses
//!    the budget, each patch with more pixels over than predicted teaches the prediction its
//!    excess (seams between different rates are where it is optimistic) and the choice is
//!    made again; a miss with no such patch shrinks the allowance. Last, every rate steps up.
//! 5. **Trim.** The met choice is made coarser one class at a time while the measurement
//!    still meets the budget with nothing turned over (`trim`): the prediction, corrected
//!    where it was optimistic, is pessimistic elsewhere.
//!
//! Budgets are met on a ladder of rungs (8° halved every four), each rung starting from the
//! one above's rates: a smaller budget never gets a coarser patch, and a budget between rungs
//! is held to the rung below it.

mod classes;
mod made;
mod measured;
mod pixels;
pub mod predict;
mod trim;

pub use classes::RateClasses;
use classes::{choose, triangles};
pub use measured::{
    measure, measure_by_patch, measure_every_weighting, measure_mesh, patch_errors, shaded_scene,
};
pub use pixels::rates_for_pixels;
pub use predict::{rung_deg, RATE_LADDER, RUNGS};
use trim::turned_triangles;

use crate::error::{Error, Result};
use crate::geometry::adaptive::{teapot_adaptive, Rates};
use crate::geometry::bezier::BicubicPatch;
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::Weighting;
use crate::geometry::surface::Surface;
use crate::geometry::teapot::teapot;
use crate::geometry::teapot::teapot_patches;
use crate::measure::cost::elapsed_ms;
use crate::measure::stats::AngleStats;
use crate::render::camera::par_pixels;
use crate::render::camera::Camera;
use crate::render::scene::framing_camera;
use crate::trace::patches::ExactPatches;
use predict::{predict, PatchPixels, Prediction};
use std::time::Instant;

/// The vertex normals chapter 11 shades with and plans for: Max's weights, which need the
/// fewest triangles over its four budgets (measured in the book's performance notes).
pub const ADAPTIVE_WEIGHTING: Weighting = Weighting::Max;

/// The smallest budget the rungs reach, in degrees.
pub const MIN_BUDGET_DEG: f64 = 0.25;

/// The share of pixels first allowed above the budget: under the p95's 5%, for the
/// prediction's error.
const FIRST_ALLOWANCE: f64 = 0.04;

/// How the allowance shrinks after a miss the prediction foresaw, and how many measured
/// choices are tried before every rate steps up instead.
const SHRINK: f64 = 0.8;
const TRIES: u32 = 24;

/// Where the rates are chosen for: a camera and an image size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// The camera.
    pub camera: Camera,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
}

/// One rung's rates and what they measured.
#[derive(Debug, Clone)]
pub struct Step {
    /// The rung's budget, in degrees.
    pub rung_deg: f64,
    /// Rates per patch.
    pub rates: Vec<Rates>,
    /// Smooth shading's error on the mesh, measured at the view.
    pub measured: AngleStats,
    /// A ladder index per rate class.
    pub classes: Vec<usize>,
    /// Pixels the choice allowed over the budget, predicted.
    pub allowance: f64,
    /// Meshes built and measured to reach it.
    pub tries: u32,
    /// The planner's time until this step was found: seeing, predicting and every rung up to
    /// this one, in milliseconds (in the run that found it: see `made.rs`).
    pub spent_ms: f64,
}

/// Chooses rates for budgets at one view; rungs already reached are kept (for the process:
/// `made.rs`).
#[derive(Clone)]
pub struct RatePlanner {
    view: View,
    weighting: Weighting,
    classes: RateClasses,
    prediction: Prediction,
    chain: Vec<Step>,
    /// Milliseconds spent so far: seeing, predicting and the rungs in `chain`.
    spent_ms: f64,
}

impl RatePlanner {
    /// Sees the exact teapot from `view` and predicts every patch at every candidate rate,
    /// shaded with vertex normals weighted by `weighting`.
    pub fn new(view: View, weighting: Weighting) -> RatePlanner {
        if let Some(planner) = made::made(&view, weighting) {
            return planner;
        }
        let start = Instant::now();
        let patches = teapot_patches();
        let exact = ExactPatches::new(patches.clone());
        let (w, h) = (view.width, view.height);
        let hits = par_pixels(w, h, "adaptive: seeing", |x, y| {
            let ray = view.camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            exact
                .intersect(&ray, 0.0, f64::INFINITY)
                .map(|hit| (hit.patch, hit.u, hit.v))
        });
        let mut seen = vec![Vec::new(); patches.len()];
        for (patch, u, v) in hits.into_iter().flatten() {
            seen[patch as usize].push((u, v));
        }
        let seen: Vec<PatchPixels> = patches
            .iter()
            .zip(&seen)
            .map(|(p, s)| PatchPixels::new(p, s))
            .collect();
        RatePlanner {
            view,
            weighting,
            classes: RateClasses::new(&patches),
            prediction: predict(&patches, &seen, weighting),
            chain: Vec::new(),
            spent_ms: elapsed_ms(start),
        }
    }

    /// The view the rates are for.
    pub fn view(&self) -> View {
        self.view
    }

    /// The rung a budget is held to: the largest at or below it.
    pub fn rung_of(budget_deg: f64) -> Result<usize> {
        if !budget_deg.is_finite() || budget_deg < MIN_BUDGET_DEG {
            return Err(Error::new(format!(
                "--adaptive {budget_deg}: the budget must be at least {MIN_BUDGET_DEG}°"
            )));
        }
        Ok((0..RUNGS)
            .find(|&j| rung_deg(j) <= budget_deg * (1.0 + 1e-12))
            .unwrap_or(RUNGS - 1))
    }

    /// The rates for `budget_deg`, met as measured at the view; every rung above it is
    /// reached first (and kept for the next call).
    pub fn plan(&mut self, budget_deg: f64) -> Result<&Step> {
        let target = Self::rung_of(budget_deg)?;
        while self.chain.len() <= target {
            let start = Instant::now();
            // Each rung starts from the rates and the allowance the rung above ended with.
            let (floor, allowance) = match self.chain.last() {
                Some(step) => (step.classes.clone(), step.allowance),
                None => (
                    vec![0; self.classes.count],
                    FIRST_ALLOWANCE * self.prediction.pixels,
                ),
            };
            let j = self.chain.len();
            let step = self.unfold(self.reach(j, &floor, allowance)?, j)?;
            // Every rung is trimmed, so the next starts from the fewest triangles found.
            let mut step = self.trim(step, j, &floor)?;
            self.spent_ms += elapsed_ms(start);
            step.spent_ms = self.spent_ms;
            self.chain.push(step);
        }
        made::keep(self);
        Ok(&self.chain[target])
    }

    /// The rates for `budget_deg` with every patch's chords also within `px` pixels at the
    /// view (`rates_for_pixels`). The pixel rates are a floor per rate class, not per patch:
    /// raised patch by patch, welded seams would be stitched between different rates, and
    /// their skewed triangles broke the normal budget (see the performance notes).
    /// From that floor the rung is reached and measured again, so the budget still holds.
    pub fn plan_bounded(&mut self, budget_deg: f64, px: f64) -> Result<Step> {
        let step = self.plan(budget_deg)?.clone();
        let pixel_floor = self.classes.floor_for(&rates_for_pixels(&self.view, px));
        let floor: Vec<usize> = step
            .classes
            .iter()
            .zip(&pixel_floor)
            .map(|(&a, &b)| a.max(b))
            .collect();
        if floor == step.classes {
            return Ok(step);
        }
        let (j, start) = (Self::rung_of(budget_deg)?, Instant::now());
        let bounded = self.unfold(self.reach(j, &floor, step.allowance)?, j)?;
        Ok(Step {
            spent_ms: step.spent_ms + elapsed_ms(start),
            ..self.trim(bounded, j, &floor)?
        })
    }

    /// `step` with no folded triangle and no vertex normal turned more than 90° from the
    /// surface: while the mesh has one, the rate class of that patch's coarser direction (the
    /// one cut too few times across a curve) goes one rate finer, for the whole class so seams
    /// stay matched, and rung `j` is reached again from there.
    fn unfold(&self, mut step: Step, j: usize) -> Result<Step> {
        let top = RATE_LADDER.len() - 1;
        loop {
            let mesh = teapot_adaptive(&step.rates)?;
            let Surface::Patches { triangle_patch, .. } = &mesh.surface else {
                return Ok(step);
            };
            let mut floor = step.classes.clone();
            for t in turned_triangles(&mesh, self.weighting) {
                let k = triangle_patch[t] as usize;
                let ([cu, cv], r) = (self.classes.of_patch[k], step.rates[k]);
                let class = if r.u <= r.v { cu } else { cv };
                floor[class] = (step.classes[class] + 1).min(top);
            }
            if floor == step.classes {
                return Ok(step); // Nothing turned over, or nothing finer to try.
            }
            step = self.reach(j, &floor, step.allowance)?;
        }
    }

    /// Rung `j`'s rates, no coarser than `floor` (a ladder index per class), measured until
    /// they meet it. After each miss the measurement corrects the prediction: a patch with
    /// more pixels over than predicted has the excess learned at its rates and every coarser
    /// pair, so the next choice refines where the prediction was wrong; a miss the prediction
    /// saw coming shrinks the allowance instead. Last, every class one rate finer at a time.
    fn reach(&self, j: usize, floor: &[usize], start_allowance: f64) -> Result<Step> {
        let budget = rung_deg(j);
        let mut allowance = start_allowance;
        let mut tries = 0;
        // Builds and measures one choice: the step if it meets the budget, else the pixels
        // over the budget per patch.
        let mut attempt = |choice: &[usize],
                           allowance: f64|
         -> Result<std::result::Result<Step, Vec<usize>>> {
            tries += 1;
            let rates = self.classes.rates(choice);
            let (measured, over) = measure_by_patch(&rates, &self.view, self.weighting, budget)?;
            if measured.p95_deg > budget {
                return Ok(Err(over));
            }
            Ok(Ok(Step {
                rung_deg: budget,
                rates,
                classes: choice.to_vec(),
                allowance,
                measured,
                tries,
                spent_ms: 0.0,
            }))
        };
        let l = RATE_LADDER.len();
        let mut learned = vec![vec![0.0f32; l * l]; self.classes.of_patch.len()];
        let mut choice = floor.to_vec();
        for _ in 0..TRIES {
            choice = choose(
                &self.prediction,
                &self.classes,
                j,
                allowance,
                floor,
                &learned,
            );
            let over = match attempt(&choice, allowance)? {
                Ok(step) => return Ok(step),
                Err(over) => over,
            };
            let mut corrected = false;
            for (k, &[cu, cv]) in self.classes.of_patch.iter().enumerate() {
                let (iu, iv) = (choice[cu], choice[cv]);
                let exceed = |c: usize| self.prediction.exceed[k][c][j];
                let measured = over[k] as f32;
                if measured <= exceed(iu * l + iv) + learned[k][iu * l + iv] {
                    continue;
                }
                corrected = true;
                // Coarser rates along either direction are assumed no better.
                for cu in 0..=iu {
                    for cv in 0..=iv {
                        let c = cu * l + cv;
                        learned[k][c] = learned[k][c].max(measured - exceed(c));
                    }
                }
            }
            if !corrected {
                allowance *= SHRINK;
            }
        }
        let top = RATE_LADDER.len() - 1;
        while choice.iter().any(|&c| c < top) {
            for c in &mut choice {
                *c = (*c + 1).min(top);
            }
            if let Ok(step) = attempt(&choice, allowance)? {
                return Ok(step);
            }
        }
        Err(Error::new(format!(
            "--adaptive {budget}: not met with every patch at rate {}",
            RATE_LADDER[top]
        )))
    }
}

/// Triangles of the adaptive teapot at `rates`.
pub fn triangle_count(rates: &[Rates]) -> Result<usize> {
    Ok(teapot_adaptive(rates)?.triangles.len())
}

// ANCHOR: rates_alone
/// The rates one patch gets on its own: the fewest triangles whose predicted error is within
/// `budget_deg` at every `(u, v)` in `seen` (no allowance, no neighbours: a patch's own
/// curvature, measured by refinement).
pub fn rates_alone(
    patch: &BicubicPatch,
    seen: &[(f64, f64)],
    budget_deg: f64,
    weighting: Weighting,
) -> Result<Rates> {
    let j = RatePlanner::rung_of(budget_deg)?;
    let prediction = predict(
        std::slice::from_ref(patch),
        &[PatchPixels::new(patch, seen)],
        weighting,
    );
    let l = RATE_LADDER.len();
    let best = (0..l * l)
        .filter(|&c| prediction.exceed[0][c][j] == 0.0)
        .min_by(|&a, &b| {
            triangles(a / l, a % l)
                .total_cmp(&triangles(b / l, b % l))
                .then(a.cmp(&b))
        })
        .ok_or_else(|| Error::new(format!("patch not within {budget_deg}° at any rate")))?;
    Ok(Rates {
        u: RATE_LADDER[best / l],
        v: RATE_LADDER[best % l],
    })
}
// ANCHOR_END: rates_alone

/// The standard view of the teapot (chapter 10's camera) at an image size.
pub fn standard_view(width: u32, height: u32) -> Result<View> {
    Ok(View {
        camera: framing_camera(teapot(FRAMING_TESSELLATION)?.framing_bounds()),
        width,
        height,
    })
}

/// The tessellation the standard camera frames (its bounds), as chapter 10 frames it.
pub const FRAMING_TESSELLATION: u32 = 8;

/// The rates for `budget_deg` (and, if given, `px` pixels of outline) at the planner's view,
/// and the step that measured them.
pub fn adaptive_rates(
    planner: &mut RatePlanner,
    budget_deg: f64,
    px: Option<f64>,
) -> Result<(Vec<Rates>, Step)> {
    let step = match px {
        Some(px) => planner.plan_bounded(budget_deg, px)?,
        None => planner.plan(budget_deg)?.clone(),
    };
    Ok((step.rates.clone(), step))
}

/// The adaptive teapot for `budget_deg` (and `px`, as `adaptive_rates`): the mesh, the rates
/// it was built from, and the rung's measured step.
pub fn adaptive_teapot(
    planner: &mut RatePlanner,
    budget_deg: f64,
    px: Option<f64>,
) -> Result<(Mesh, Vec<Rates>, Step)> {
    let (rates, step) = adaptive_rates(planner, budget_deg, px)?;
    Ok((teapot_adaptive(&rates)?, rates, step))
}
