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
//!    the budget the allowance shrinks and the choice is made again; last, every rate steps up.
//!
//! Budgets are met on a ladder of rungs (8° halved every four), each rung starting from the
//! one above's rates: a smaller budget never gets a coarser patch, and a budget between rungs
//! is held to the rung below it.

pub mod predict;

pub use predict::{rung_deg, RATE_LADDER, RUNGS};

use crate::error::{Error, Result};
use crate::geometry::adaptive::{teapot_adaptive, Rates};
use crate::geometry::bezier::{edge_point, shared_edges, BicubicPatch};
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::Weighting;
use crate::geometry::surface::Surface;
use crate::geometry::teapot::teapot;
use crate::geometry::teapot::{part_of_patch, teapot_patches};
use crate::measure::normal_error::{per_hit_pixel, shading_normal_at};
use crate::measure::stats::angle_deg;
use crate::measure::stats::AngleStats;
use crate::render::camera::{par_pixels, Camera};
use crate::render::scene::framing_camera;
use crate::render::scene::Scene;
use crate::render::surface_point::Interpolation;
use crate::trace::patches::ExactPatches;
use predict::{predict, PatchPixels, Prediction};

/// The vertex normals chapter 11 shades with and plans for: angle weights. Area weights tilt
/// the normals on a seam between cells of different widths toward the wider side (measured:
/// adaptive meshes lost their advantage over uniform n); angles give each side its share.
pub const ADAPTIVE_WEIGHTING: Weighting = Weighting::Angle;

/// The smallest budget the rungs reach, in degrees.
pub const MIN_BUDGET_DEG: f64 = 0.25;

/// The share of pixels first allowed above the budget: under the p95's 5%, for the
/// prediction's error.
const FIRST_ALLOWANCE: f64 = 0.04;

/// How the allowance shrinks after a measured miss, and how many choices are tried so.
const SHRINK: f64 = 0.8;
const SHRINKS: u32 = 24;

/// Where the rates are chosen for: a camera and an image size.
#[derive(Debug, Clone, Copy)]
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
}

/// Chooses rates for budgets at one view; rungs already reached are kept.
pub struct RatePlanner {
    view: View,
    weighting: Weighting,
    classes: RateClasses,
    prediction: Prediction,
    chain: Vec<Step>,
}

impl RatePlanner {
    /// Sees the exact teapot from `view` and predicts every patch at every candidate rate,
    /// shaded with vertex normals weighted by `weighting`.
    pub fn new(view: View, weighting: Weighting) -> RatePlanner {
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
            // Each rung starts from the rates and the allowance the rung above ended with.
            let (floor, allowance) = match self.chain.last() {
                Some(step) => (step.classes.clone(), step.allowance),
                None => (
                    vec![0; self.classes.count],
                    FIRST_ALLOWANCE * self.prediction.pixels,
                ),
            };
            let step = self.reach(self.chain.len(), &floor, allowance)?;
            self.chain.push(step);
        }
        Ok(&self.chain[target])
    }

    /// Rung `j`'s rates, no coarser than `floor` (a ladder index per class), measured until
    /// they meet it: the predicted choice with a smaller allowance while the measurement
    /// misses; last, every class one rate finer at a time.
    fn reach(&self, j: usize, floor: &[usize], start_allowance: f64) -> Result<Step> {
        let budget = rung_deg(j);
        let mut allowance = start_allowance;
        let mut tries = 0;
        // Builds and measures one choice: the step, if it meets the budget.
        let mut attempt = |choice: &[usize], allowance: f64| -> Result<Option<Step>> {
            tries += 1;
            let rates = self.classes.rates(choice);
            let measured = measure(&rates, &self.view, self.weighting)?;
            Ok((measured.p95_deg <= budget).then(|| Step {
                rung_deg: budget,
                rates,
                classes: choice.to_vec(),
                allowance,
                measured,
                tries,
            }))
        };
        let mut choice = floor.to_vec();
        for _ in 0..SHRINKS {
            choice = choose(&self.prediction, &self.classes, j, allowance, floor);
            if let Some(step) = attempt(&choice, allowance)? {
                return Ok(step);
            }
            allowance *= SHRINK;
        }
        let top = RATE_LADDER.len() - 1;
        while choice.iter().any(|&c| c < top) {
            for c in &mut choice {
                *c = (*c + 1).min(top);
            }
            if let Some(step) = attempt(&choice, allowance)? {
                return Ok(step);
            }
        }
        Err(Error::new(format!(
            "--adaptive {budget}: not met with every patch at rate {}",
            RATE_LADDER[top]
        )))
    }
}

/// Rate classes: a patch's rate along u or v is tied to its welded neighbours' rate along the
/// edge they share, so that every welded seam is sampled alike from both sides. Stitching a
/// seam between different rates works (`geometry::adaptive`), but its skewed triangles tilt
/// the vertex normals there: measured, a body patch next to stitched seams went from 0 to
/// 349 pixels over 4°.
#[derive(Debug, Clone)]
pub struct RateClasses {
    /// Per patch, the class of its rate along u and along v.
    pub of_patch: Vec<[usize; 2]>,
    /// Number of classes.
    pub count: usize,
}

impl RateClasses {
    /// The classes of the teapot's patches: union of (patch, direction) along welded seams.
    pub fn new(patches: &[BicubicPatch]) -> RateClasses {
        let mut parent: Vec<usize> = (0..patches.len() * 2).collect();
        fn root(parent: &mut [usize], mut x: usize) -> usize {
            while parent[x] != x {
                parent[x] = parent[parent[x]];
                x = parent[x];
            }
            x
        }
        // Edges u = 0 and u = 1 run along v; v = 0 and v = 1 along u.
        let along = |edge: usize| if edge < 2 { 1 } else { 0 };
        for (k, seams) in shared_edges(patches).iter().enumerate() {
            for (e, with) in seams.iter().enumerate() {
                if is_collapsed(&patches[k], e) {
                    continue; // a pole has no samples to match
                }
                for &(other, f) in with {
                    if part_of_patch(other) == part_of_patch(k) {
                        let a = root(&mut parent, 2 * k + along(e));
                        let b = root(&mut parent, 2 * other + along(f));
                        parent[a.max(b)] = a.min(b);
                    }
                }
            }
        }
        let mut class_of_root = std::collections::BTreeMap::new();
        let of_patch = (0..patches.len())
            .map(|k| {
                [0, 1].map(|d| {
                    let r = root(&mut parent, 2 * k + d);
                    let next = class_of_root.len();
                    *class_of_root.entry(r).or_insert(next)
                })
            })
            .collect();
        RateClasses {
            of_patch,
            count: class_of_root.len(),
        }
    }

    /// Per patch rates from a ladder index per class.
    pub fn rates(&self, choice: &[usize]) -> Vec<Rates> {
        self.of_patch
            .iter()
            .map(|&[cu, cv]| Rates {
                u: RATE_LADDER[choice[cu]],
                v: RATE_LADDER[choice[cv]],
            })
            .collect()
    }
}

/// Whether edge `e` of a patch is a single point (a pole).
fn is_collapsed(patch: &BicubicPatch, e: usize) -> bool {
    let (a, b) = (edge_point(patch, e, 0.0), edge_point(patch, e, 1.0));
    let m = edge_point(patch, e, 0.5);
    (a - b).length() + (a - m).length() <= 1e-9 * (1.0 + a.length())
}

/// Like `measure`, and per patch the pixels over `budget_deg`.
pub fn measure_by_patch(
    rates: &[Rates],
    view: &View,
    weighting: Weighting,
    budget_deg: f64,
) -> Result<(AngleStats, Vec<usize>)> {
    let scene = shaded_scene(teapot_adaptive(rates)?, view, weighting);
    let errors = patch_errors(&scene, view);
    let mut over = vec![0; rates.len()];
    for &(patch, e) in &errors {
        if e > budget_deg {
            over[patch] += 1;
        }
    }
    let all: Vec<f64> = errors.iter().map(|&(_, e)| e).collect();
    Ok((AngleStats::of(&all), over))
}

/// Per hit pixel of a teapot scene, the patch hit and smooth shading's error there (chapter
/// 5's measurement, with the patch kept).
pub fn patch_errors(scene: &Scene, view: &View) -> Vec<(usize, f64)> {
    let mesh = scene.mesh();
    let Surface::Patches { triangle_patch, .. } = &mesh.surface else {
        return Vec::new();
    };
    per_hit_pixel(
        scene,
        view.width,
        view.height,
        "adaptive: measuring",
        |hit, p| {
            let truth = mesh
                .surface
                .normal_at(hit.triangle as usize, hit.barycentric, p)?;
            let shading = shading_normal_at(scene, hit, p, &scene.normals);
            Some((
                triangle_patch[hit.triangle as usize] as usize,
                angle_deg(shading, truth),
            ))
        },
    )
    .into_iter()
    .flatten()
    .collect()
}

/// Smooth shading's error on the teapot at `rates` (vertex normals by `weighting`, blended by
/// barycentrics), measured as chapter 5 measures it, at `view`.
pub fn measure(rates: &[Rates], view: &View, weighting: Weighting) -> Result<AngleStats> {
    let scene = shaded_scene(teapot_adaptive(rates)?, view, weighting);
    let errors: Vec<f64> = patch_errors(&scene, view)
        .into_iter()
        .map(|(_, e)| e)
        .collect();
    Ok(AngleStats::of(&errors))
}

/// `mesh` smooth-shaded as chapter 5 shades it (vertex normals by `weighting`), seen from
/// `view`'s camera.
pub fn shaded_scene(mesh: Mesh, view: &View, weighting: Weighting) -> Scene {
    Scene {
        camera: view.camera,
        ..Scene::smooth(mesh, weighting, None, Interpolation::Barycentric)
    }
}

/// A ladder index per class (none below `floor`) minimising the triangles plus λ · predicted
/// pixels over rung `j`, λ the smallest that keeps the pixels over within `allowance`. Each λ
/// is solved by coordinate descent over the classes (a class moves every patch it rates).
fn choose(
    prediction: &Prediction,
    classes: &RateClasses,
    j: usize,
    allowance: f64,
    floor: &[usize],
) -> Vec<usize> {
    let l = RATE_LADDER.len();
    let mut touching = vec![Vec::new(); classes.count];
    for (k, &[cu, cv]) in classes.of_patch.iter().enumerate() {
        touching[cu].push(k);
        if cv != cu {
            touching[cv].push(k);
        }
    }
    let over = |k: usize, x: &[usize]| {
        let [cu, cv] = classes.of_patch[k];
        prediction.exceed[k][x[cu] * l + x[cv]][j] as f64
    };
    let tris = |k: usize, x: &[usize]| {
        let [cu, cv] = classes.of_patch[k];
        triangles(x[cu], x[cv])
    };
    let pick = |lambda: f64| -> (Vec<usize>, f64) {
        let mut x = floor.to_vec();
        for _sweep in 0..8 {
            let mut changed = false;
            for c in 0..classes.count {
                let cost = |x: &[usize]| -> f64 {
                    touching[c]
                        .iter()
                        .map(|&k| tris(k, x) + lambda * over(k, x))
                        .sum()
                };
                let before = x[c];
                let (mut best, mut best_cost) = (before, cost(&x));
                for value in floor[c]..l {
                    x[c] = value;
                    let here = cost(&x);
                    if here < best_cost {
                        (best, best_cost) = (value, here);
                    }
                }
                x[c] = best;
                changed |= best != before;
            }
            if !changed {
                break;
            }
        }
        let total = (0..classes.of_patch.len()).map(|k| over(k, &x)).sum();
        (x, total)
    };
    let (at_zero, over_at_zero) = pick(0.0);
    if over_at_zero <= allowance {
        return at_zero;
    }
    let mut hi = 1.0;
    while pick(hi).1 > allowance && hi < 1e15 {
        hi *= 4.0;
    }
    let mut lo = 0.0;
    for _ in 0..48 {
        let mid = 0.5 * (lo + hi);
        if pick(mid).1 > allowance {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    pick(hi).0
}

/// Triangles of the adaptive teapot at `rates`.
pub fn triangle_count(rates: &[Rates]) -> Result<usize> {
    Ok(teapot_adaptive(rates)?.triangles.len())
}

/// Triangles of a patch at ladder rates `(iu, iv)`.
fn triangles(iu: usize, iv: usize) -> f64 {
    2.0 * RATE_LADDER[iu] as f64 * RATE_LADDER[iv] as f64
}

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

/// The standard view of the teapot (chapter 10's camera) at an image size.
pub fn standard_view(width: u32, height: u32) -> Result<View> {
    Ok(View {
        camera: framing_camera(teapot(FRAMING_TESSELLATION)?.bounds()),
        width,
        height,
    })
}

/// The tessellation the standard camera frames (its bounds), as chapter 10 frames it.
pub const FRAMING_TESSELLATION: u32 = 8;

/// Per patch, the fewest triangles whose chords stay within `px` pixels of the patch at
/// `view`: the distance from each cell's edge and diagonal midpoints to the surface there,
/// times the pixels a unit spans at that depth. That is how far an outline can move, so it
/// bounds the silhouette error in pixels (RenderMan dices to about a pixel for the same
/// reason); patches far away or small get few triangles, patches behind the eye none extra.
pub fn rates_for_pixels(view: &View, px: f64) -> Vec<Rates> {
    let l = RATE_LADDER.len();
    let mut order: Vec<(usize, usize)> = (0..l).flat_map(|i| (0..l).map(move |j| (i, j))).collect();
    order.sort_by(|a, b| {
        triangles(a.0, a.1)
            .total_cmp(&triangles(b.0, b.1))
            .then(a.cmp(b))
    });
    teapot_patches()
        .iter()
        .map(|patch| {
            let fits = |ru: u32, rv: u32| chord_deviation_px(patch, ru, rv, view) <= px;
            let &(iu, iv) = order
                .iter()
                .find(|&&(iu, iv)| fits(RATE_LADDER[iu], RATE_LADDER[iv]))
                .unwrap_or(&(l - 1, l - 1));
            Rates {
                u: RATE_LADDER[iu],
                v: RATE_LADDER[iv],
            }
        })
        .collect()
}

/// The largest distance, in pixels at `view`, between a patch and its `ru × rv` grid's
/// chords, sampled at the midpoints of every cell's edges and diagonal.
fn chord_deviation_px(patch: &BicubicPatch, ru: u32, rv: u32, view: &View) -> f64 {
    let (ru, rv) = (ru as usize, rv as usize);
    let point = |i: f64, j: f64| patch.evaluate(i / ru as f64, j / rv as f64).0;
    let mut worst = 0.0f64;
    for i in 0..ru {
        for j in 0..rv {
            let (i, j) = (i as f64, j as f64);
            for ((a, b), mid) in [
                (((i, j), (i + 1.0, j)), (i + 0.5, j)),
                (((i, j), (i, j + 1.0)), (i, j + 0.5)),
                (((i, j), (i + 1.0, j + 1.0)), (i + 0.5, j + 0.5)),
                (((i + 1.0, j), (i + 1.0, j + 1.0)), (i + 1.0, j + 0.5)),
                (((i, j + 1.0), (i + 1.0, j + 1.0)), (i + 0.5, j + 1.0)),
            ] {
                let on_surface = point(mid.0, mid.1);
                let chord = 0.5 * (point(a.0, a.1) + point(b.0, b.1));
                let scale = view
                    .camera
                    .pixels_per_unit(on_surface.as_vec3(), view.height)
                    .unwrap_or(0.0) as f64;
                worst = worst.max((on_surface - chord).length() * scale);
            }
        }
    }
    worst
}

/// The rates for `budget_deg` (and, if given, `px` pixels of outline: each patch's rates the
/// larger of the two) at the planner's view, and the rung's measured step.
pub fn adaptive_rates(
    planner: &mut RatePlanner,
    budget_deg: f64,
    px: Option<f64>,
) -> Result<(Vec<Rates>, Step)> {
    let step = planner.plan(budget_deg)?.clone();
    let rates = match px {
        Some(px) => step
            .rates
            .iter()
            .zip(rates_for_pixels(&planner.view, px))
            .map(|(a, b)| Rates {
                u: a.u.max(b.u),
                v: a.v.max(b.v),
            })
            .collect(),
        None => step.rates.clone(),
    };
    Ok((rates, step))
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
