//! What smooth shading would show on one patch at candidate rates, before any mesh is built:
//! at the (u, v) of every pixel where the camera sees the patch, the area-weighted vertex
//! normals of that patch's grid, blended by the cell's barycentrics, against the exact normal.
//! Counted per candidate and per budget rung, the pixels above the rung are what the planner
//! spends.

use crate::geometry::bezier::{shared_edges, BicubicPatch};
use crate::geometry::normals::Weighting;
use crate::geometry::teapot::part_of_patch;
use glam::{DVec3, Vec3};
use rayon::prelude::*;

/// The rates a patch may take along u or along v.
pub const RATE_LADDER: [u32; 20] = [
    1, 2, 3, 4, 5, 6, 7, 8, 10, 12, 14, 16, 20, 24, 28, 32, 40, 48, 56, 64,
];

/// Budget rungs: 8° halved every four rungs, down to 0.25°.
pub const RUNGS: usize = 21;

/// The budget of rung `j`, in degrees: 8 · 2^(−j/4), exact at 8, 4, 2, 1, 0.5 and 0.25.
pub fn rung_deg(j: usize) -> f64 {
    8.0 / 2f64.powi((j / 4) as i32) / 2f64.powf((j % 4) as f64 / 4.0)
}

/// At most this many pixels per patch are predicted; more are subsampled evenly and weighted.
const MAX_SAMPLES: usize = 1024;

/// Where the camera sees one patch: the (u, v) of the pixels it covers, the exact normal
/// there, and how many pixels each sample stands for.
#[derive(Debug, Clone, Default)]
pub struct PatchPixels {
    /// (u, v) of each sample.
    pub uv: Vec<(f64, f64)>,
    /// The exact unit normal at each sample.
    pub normals: Vec<DVec3>,
    /// Pixels per sample (1 unless subsampled).
    pub weight: f64,
}

impl PatchPixels {
    /// Every `(u, v)` a patch was seen at, subsampled evenly to at most `MAX_SAMPLES`.
    pub fn new(patch: &BicubicPatch, seen: &[(f64, f64)]) -> PatchPixels {
        let stride = seen.len().div_ceil(MAX_SAMPLES).max(1);
        let uv: Vec<(f64, f64)> = seen.iter().step_by(stride).copied().collect();
        let normals = uv.iter().map(|&(u, v)| patch.normal(u, v)).collect();
        let weight = if uv.is_empty() {
            0.0
        } else {
            seen.len() as f64 / uv.len() as f64
        };
        PatchPixels {
            uv,
            normals,
            weight,
        }
    }
}

/// Per patch, per candidate `iu * RATE_LADDER.len() + iv` (ladder indices along u and v), the
/// pixels predicted above each rung's budget.
#[derive(Debug, Clone)]
pub struct Prediction {
    /// `exceed[patch][candidate][rung]`.
    pub exceed: Vec<Vec<[f32; RUNGS]>>,
    /// Pixels where the exact surface is seen.
    pub pixels: f64,
}

/// Predicts every candidate of every patch (in parallel over patches; the result does not
/// depend on the thread count).
pub fn predict(patches: &[BicubicPatch], seen: &[PatchPixels], weighting: Weighting) -> Prediction {
    let welded = welded_edges(patches);
    let budgets: [f64; RUNGS] = std::array::from_fn(rung_deg);
    let exceed = patches
        .par_iter()
        .zip(seen)
        .zip(&welded)
        .map(|((patch, pixels), &welded)| {
            let mut table = Vec::with_capacity(RATE_LADDER.len() * RATE_LADDER.len());
            for &ru in &RATE_LADDER {
                for &rv in &RATE_LADDER {
                    let mut row = [0f32; RUNGS];
                    if pixels.uv.is_empty() {
                        table.push(row);
                        continue;
                    }
                    let grid = GridNormals::new(patch, ru, rv, welded, weighting);
                    for (k, &(u, v)) in pixels.uv.iter().enumerate() {
                        let error = angle_deg(grid.at(u, v), pixels.normals[k]);
                        // Budgets fall along the rungs: an error above one is above the rest.
                        for j in (0..RUNGS).rev() {
                            if error <= budgets[j] {
                                break;
                            }
                            row[j] += pixels.weight as f32;
                        }
                    }
                    table.push(row);
                }
            }
            table
        })
        .collect();
    Prediction {
        exceed,
        pixels: seen.iter().map(|p| p.weight * p.uv.len() as f64).sum(),
    }
}

/// Per patch, which edges (u = 0, u = 1, v = 0, v = 1) are welded to a patch of the same part:
/// there the mesh's vertex normals sum both sides, which the exact normal stands in for.
pub fn welded_edges(patches: &[BicubicPatch]) -> Vec<[bool; 4]> {
    shared_edges(patches)
        .iter()
        .enumerate()
        .map(|(k, seams)| {
            std::array::from_fn(|e| {
                seams[e]
                    .iter()
                    .any(|&(other, _)| part_of_patch(other) == part_of_patch(k))
            })
        })
        .collect()
}

/// A patch's `ru × rv` grid with area-weighted vertex normals, as `teapot` would shade it.
pub struct GridNormals {
    ru: usize,
    rv: usize,
    /// Unit normals, u-major: `(i, j)` at `i * (rv + 1) + j`.
    normals: Vec<DVec3>,
}

impl GridNormals {
    /// The grid at `ru × rv`; vertices on `welded` edges take the exact normal, for the sum
    /// over both sides of a seam sampled alike.
    pub fn new(
        patch: &BicubicPatch,
        ru: u32,
        rv: u32,
        welded: [bool; 4],
        weighting: Weighting,
    ) -> GridNormals {
        let (ru, rv) = (ru as usize, rv as usize);
        let at = |i: usize, j: usize| i * (rv + 1) + j;
        let uv = |i: usize, j: usize| (i as f64 / ru as f64, j as f64 / rv as f64);
        // In f32, as the mesh stores its points.
        let points: Vec<Vec3> = (0..=ru)
            .flat_map(|i| (0..=rv).map(move |j| (i, j)))
            .map(|(i, j)| {
                let (u, v) = uv(i, j);
                patch.evaluate(u, v).0.as_vec3()
            })
            .collect();
        // Each triangle adds its weighted face normal to its corners, as `vertex_normals` does.
        let mut sums = vec![DVec3::ZERO; points.len()];
        for i in 0..ru {
            for j in 0..rv {
                let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                for t in [[a, c, b], [a, d, c]] {
                    let corners = t.map(|k| points[k]);
                    for (k, &v) in t.iter().enumerate() {
                        sums[v] += weighting.contribution(corners, k).as_dvec3();
                    }
                }
            }
        }
        let normals = (0..=ru)
            .flat_map(|i| (0..=rv).map(move |j| (i, j)))
            .map(|(i, j)| {
                let (u, v) = uv(i, j);
                let exact = patch.normal(u, v);
                let on_welded = (i == 0 && welded[0])
                    || (i == ru && welded[1])
                    || (j == 0 && welded[2])
                    || (j == rv && welded[3]);
                let sum = sums[at(i, j)];
                if on_welded || sum.length_squared() == 0.0 {
                    exact
                } else {
                    let n = sum.normalize();
                    // The winding is the mesh's; the exact normal says which side is out.
                    if n.dot(exact) < 0.0 {
                        -n
                    } else {
                        n
                    }
                }
            })
            .collect();
        GridNormals { ru, rv, normals }
    }

    /// The blended normal at `(u, v)`: the cell's triangle (split along its (i, j)–(i+1, j+1)
    /// diagonal, as `uniform_grid` splits it), barycentrics taken in the parameter plane.
    pub fn at(&self, u: f64, v: f64) -> DVec3 {
        let (fu, fv) = (u * self.ru as f64, v * self.rv as f64);
        let i = (fu.floor().max(0.0) as usize).min(self.ru - 1);
        let j = (fv.floor().max(0.0) as usize).min(self.rv - 1);
        let (s, t) = (fu - i as f64, fv - j as f64);
        let n = |di: usize, dj: usize| self.normals[(i + di) * (self.rv + 1) + j + dj];
        let blend = if s >= t {
            (1.0 - s) * n(0, 0) + (s - t) * n(1, 0) + t * n(1, 1)
        } else {
            (1.0 - t) * n(0, 0) + (t - s) * n(0, 1) + s * n(1, 1)
        };
        blend.normalize_or_zero()
    }
}

/// The angle between two directions in degrees (atan2, accurate near 0).
fn angle_deg(a: DVec3, b: DVec3) -> f64 {
    a.cross(b).length().atan2(a.dot(b)).to_degrees()
}
