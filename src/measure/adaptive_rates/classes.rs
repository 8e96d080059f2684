//! Rate classes and the global choice: which rates move together (welded seams sample alike
//! from both sides), and how the p95's allowance is spent over them.

use super::predict::{Prediction, RATE_LADDER};
use crate::geometry::adaptive::Rates;
use crate::geometry::bezier::{edge_point, shared_edges, BicubicPatch};
use crate::geometry::teapot::part_of_patch;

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

    /// The smallest ladder index per class whose rate reaches every patch's `rates` in the
    /// class's direction.
    pub fn floor_for(&self, rates: &[Rates]) -> Vec<usize> {
        let mut floor = vec![0; self.count];
        for (&[cu, cv], r) in self.of_patch.iter().zip(rates) {
            for (class, rate) in [(cu, r.u), (cv, r.v)] {
                let index = RATE_LADDER
                    .iter()
                    .position(|&x| x >= rate)
                    .unwrap_or(RATE_LADDER.len() - 1);
                floor[class] = floor[class].max(index);
            }
        }
        floor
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

/// A ladder index per class (none below `floor`) minimising the triangles plus λ · predicted
/// pixels over rung `j`, λ the smallest that keeps the pixels over within `allowance`. Each λ
/// is solved by coordinate descent over the classes (a class moves every patch it rates).
pub(super) fn choose(
    prediction: &Prediction,
    classes: &RateClasses,
    j: usize,
    allowance: f64,
    floor: &[usize],
    learned: &[Vec<f32>],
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
        let candidate = x[cu] * l + x[cv];
        (prediction.exceed[k][candidate][j] + learned[k][candidate]) as f64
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

/// Triangles of a patch at ladder rates `(iu, iv)`.
pub(super) fn triangles(iu: usize, iv: usize) -> f64 {
    2.0 * RATE_LADDER[iu] as f64 * RATE_LADDER[iv] as f64
}
