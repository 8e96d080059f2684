//! Where the exact intersector fails (chapter 10), counted as chapter 9 counts leaks: rays aimed
//! at a grid of points on every patch (its edges, the collapsed poles and the seams included),
//! along the normal, tilted up to 80° off it, and grazing 2° below the tangent plane.
//!
//! Each ray is judged against a reference root found on the ray as it was actually traced (its
//! f32 origin and direction, in f64): Newton's method from the aimed point's own (u, v). Far
//! from the origin the f32 ray passes the point only within its rounding, and a grazing ray may
//! rightly miss or meet the surface elsewhere; the reference sees exactly the ray the
//! intersector saw, so every count is a fault of the intersector.

use crate::geometry::bezier::{edge_point, shared_edges, BicubicPatch};
use crate::trace::patches::ExactPatches;
use crate::trace::ray::Ray;
use glam::{DMat3, DVec3};
use std::sync::Arc;

/// Grid points per patch side (9 × 9 points, edges included).
const GRID: usize = 9;
/// How far before the aimed point each ray starts.
const START_DISTANCE: f64 = 0.5;
/// A hit this much (relative to t) past the reference root is the wrong, farther root.
const ROOT_TOLERANCE: f64 = 1e-6;

/// The failure counts of one placement of the teapot.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct StabilityCounts {
    /// How far the teapot was moved from the origin, along each axis.
    pub offset: f64,
    /// Rays traced.
    pub rays: usize,
    /// Of those, grazing ones.
    pub grazing_rays: usize,
    /// Rays whose reference root exists but which found nothing.
    pub misses: usize,
    /// Rays that returned a root farther than the reference root: not the nearest.
    pub wrong_roots: usize,
    /// Of the wrong roots, grazing rays'.
    pub grazing_wrong_roots: usize,
    /// The largest such excess, relative to the reference t.
    pub worst_excess: f64,
    /// Hits with a non-finite t, u or v.
    pub non_finite: usize,
    /// Rays whose reference Newton solve did not converge (not judged).
    pub unjudged: usize,
}

/// Counts the failures of `ExactPatches` on `patches` moved by `offset` along each axis.
pub fn aimed_ray_counts(patches: &[BicubicPatch], offset: f64) -> StabilityCounts {
    let moved: Vec<BicubicPatch> = patches
        .iter()
        .map(|p| BicubicPatch {
            points: p.points.map(|row| row.map(|q| q + DVec3::splat(offset))),
        })
        .collect();
    let open = open_edges(&moved);
    let exact = ExactPatches::new(Arc::new(moved.clone()));
    let samples: Vec<Vec<(f64, f64, DVec3)>> = moved.iter().map(sample_grid).collect();
    let mut c = StabilityCounts {
        offset,
        ..Default::default()
    };
    for (k, patch) in moved.iter().enumerate() {
        for i in 0..GRID {
            for j in 0..GRID {
                let last = (GRID - 1) as f64;
                let (u, v) = (i as f64 / last, j as f64 / last);
                // A tilted ray aimed at the teapot's open boundary (rim, spout tip, lid edge)
                // may rightly pass just outside it: those edges are left out.
                let on = [i == 0, i == GRID - 1, j == 0, j == GRID - 1];
                if (0..4).any(|e| on[e] && open[k][e]) {
                    continue;
                }
                for (d, grazing) in aimed_directions(patch, u, v) {
                    let p = patch.evaluate(u, v).0;
                    let ray = Ray::new((p - d * START_DISTANCE).as_vec3(), d.as_vec3());
                    c.rays += 1;
                    c.grazing_rays += grazing as usize;
                    let Some(reference) = reference_root(&moved, &samples, &ray, p) else {
                        c.unjudged += 1;
                        continue;
                    };
                    match exact.intersect(&ray, 0.0, f64::INFINITY) {
                        None => c.misses += 1,
                        Some(h) if !(h.t.is_finite() && h.u.is_finite() && h.v.is_finite()) => {
                            c.non_finite += 1
                        }
                        Some(h) if h.t > reference * (1.0 + ROOT_TOLERANCE) => {
                            c.wrong_roots += 1;
                            c.grazing_wrong_roots += grazing as usize;
                            c.worst_excess = c.worst_excess.max(h.t / reference - 1.0);
                        }
                        Some(_) => {}
                    }
                }
            }
        }
    }
    c
}

/// The unit directions of the rays aimed at (u, v): along the inward normal, tilted 40° and 80°
/// three ways, and one grazing 2° below the tangent plane (flagged `true`).
fn aimed_directions(patch: &BicubicPatch, u: f64, v: f64) -> Vec<(DVec3, bool)> {
    let n = patch.normal(u, v);
    let su = patch.evaluate(u, v).1;
    let tangent = (su - su.dot(n) * n)
        .try_normalize()
        .unwrap_or(n.any_orthonormal_vector());
    let side = n.cross(tangent);
    let mut out: Vec<(DVec3, bool)> = [0.0f64, 40.0, 80.0]
        .iter()
        .flat_map(|deg| {
            let r = deg.to_radians();
            [tangent, side, -tangent].map(|t| (-(n * r.cos() + t * r.sin()), false))
        })
        .collect();
    let g = 2f64.to_radians();
    out.push((-(tangent * g.cos() + n * g.sin()), true));
    out
}

/// Points on a 9 × 9 grid of a patch, with their parameters: where the reference's Newton
/// solves start.
fn sample_grid(patch: &BicubicPatch) -> Vec<(f64, f64, DVec3)> {
    let last = (GRID - 1) as f64;
    (0..GRID * GRID)
        .map(|k| {
            let (u, v) = ((k / GRID) as f64 / last, (k % GRID) as f64 / last);
            (u, v, patch.evaluate(u, v).0)
        })
        .collect()
}

/// The reference root of the f32 ray as traced, near the aimed point `p`: on every patch that
/// comes near `p` (the aimed patch and, at a seam or pole, its neighbours), Newton's method on
/// (u, v, t) from that patch's grid point nearest `p`; the nearest root inside its own patch
/// wins. `None` if no solve converges there.
fn reference_root(
    patches: &[BicubicPatch],
    samples: &[Vec<(f64, f64, DVec3)>],
    ray: &Ray,
    p: DVec3,
) -> Option<f64> {
    let mut best: Option<f64> = None;
    for (patch, grid) in patches.iter().zip(samples) {
        let &(u, v, q) = grid
            .iter()
            .min_by(|a, b| (a.2 - p).length().total_cmp(&(b.2 - p).length()))?;
        // Only patches within a grid cell of the point.
        if (q - p).length() > 0.5 * patch.scale() / (GRID - 1) as f64 + 1e-9 {
            continue;
        }
        if let Some(t) = newton_on_ray(patch, ray, (u, v)) {
            best = Some(best.map_or(t, |b: f64| b.min(t)));
        }
    }
    best
}

/// Newton's method for S(u, v) = o + t·d on one patch from (u, v) (nudged off a collapsed
/// edge, where the Jacobian is singular): the root, if it converges inside the patch.
fn newton_on_ray(patch: &BicubicPatch, ray: &Ray, (u, v): (f64, f64)) -> Option<f64> {
    let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
    let nudge = |x: f64| x + (0.5 - x).signum() * 1e-4;
    let (mut u, mut v) = (nudge(u), nudge(v));
    let mut t = (patch.evaluate(u, v).0 - o).dot(d) / d.length_squared();
    let tolerance = 1e-10 * patch.scale();
    for _ in 0..50 {
        let (s, su, sv) = patch.evaluate(u, v);
        let r = s - (o + t * d);
        if r.length() < tolerance {
            let inside = |x: f64| (-1e-9..=1.0 + 1e-9).contains(&x);
            return (inside(u) && inside(v) && t > 0.0).then_some(t);
        }
        let j = DMat3::from_cols(su, sv, -d);
        if j.determinant().abs() < 1e-300 {
            return None;
        }
        let step = j.inverse() * r;
        (u, v, t) = (u - step.x, v - step.y, t - step.z);
        if !(u.is_finite() && v.is_finite() && t.is_finite()) {
            return None;
        }
    }
    None
}

/// Per patch, which of its edges u = 0, u = 1, v = 0, v = 1 no other patch shares (the teapot's
/// open boundary); a collapsed edge (a pole) is not open.
fn open_edges(patches: &[BicubicPatch]) -> Vec<[bool; 4]> {
    let near = |a: DVec3, b: DVec3| (a - b).length() < 1e-9 * (1.0 + a.length());
    shared_edges(patches)
        .iter()
        .zip(patches)
        .map(|(seams, p)| {
            std::array::from_fn(|e| {
                let collapsed = near(edge_point(p, e, 0.0), edge_point(p, e, 0.5));
                seams[e].is_empty() && !collapsed
            })
        })
        .collect()
}
