//! Rays against the exact surface: bicubic Bézier patches traced directly, with no tessellation
//! at render time (chapter 10).
//!
//! A patch's control hull bounds it, and so does each sub-patch's. Each patch keeps a quadtree of
//! its sub-patches' hull boxes, four levels deep (256 leaves); a ray walks the quadtrees nearest
//! box first. At a leaf, Newton's method solves S(u, v) = o + t·d from the leaf's centre. Where
//! Newton cannot be trusted (it did not converge, or the ray grazes the surface and could cross
//! the small piece twice), the leaf is split again on the fly, one more level, and its
//! children's hulls are tested the same way: the nearest root is found, not just a root.
//!
//! Here, the quadtrees built; `intersect.rs`, a ray's walk of them and the solve at a leaf
//! (with the poles' rule); `newton.rs`, where the walk meets the surface: Newton's method, the
//! cone that says when to trust it, the pole as one point and the hit's point and normal;
//! `domain.rs`, the boxes, the ray in f64 and a sub-patch's parameter range.

use crate::geometry::bezier::BicubicPatch;
use glam::DVec3;
use std::sync::Arc;

mod domain;
mod intersect;
mod newton;
use domain::{padded_hull, Bounds, Box32, Box4, Domain, Ray64};
use intersect::{collapsed_edges, node};
use newton::{cone, newton, Cone, Tangent};

/// Quadtree levels kept per patch below its root: 4⁴ = 256 leaves.
const LEVELS: u32 = 4;
/// Boxes kept per patch: 1 + 4 + … + 4⁴.
const NODES: usize = (4usize.pow(LEVELS + 1) - 1) / 3;
/// Inner nodes per patch (1 + 4 + … + 4³), each holding its four children's boxes.
const INNER: usize = (4usize.pow(LEVELS) - 1) / 3;
/// Further levels a leaf is split into when its Newton solve cannot be trusted. The finest
/// pieces try Newton from nine starts, so depth buys little, and one level is the fastest
/// (grazing rays counted for each depth: see the performance notes (book/src/performance.md, "What the code's comments measured")).
const EXTRA_LEVELS: u32 = 1;
/// Patches per group of the top level: one SIMD test of their four boxes.
const GROUP: usize = 4;
/// A leaf's normals are sampled on this grid (per side) to bound how far they turn.
const CONE_SAMPLES: usize = 5;
/// The sampled spread of a leaf's normals is widened by this factor, and by this many radians,
/// to bound the spread between the samples.
const CONE_WIDENING: (f64, f64) = (1.5, 0.02);
/// Newton iterations before a solve is given up.
const MAX_ITERATIONS: usize = 16;
/// Converged when the point is this close to the ray, relative to the patch's size…
const TOLERANCE: f64 = 1e-10;
/// A ray given in f32 is itself known only to about this, relative to its coordinates (a few
/// f32 ulps). Near a pole, a ray that misses the pole point by its own rounding can be met only
/// by turning v, which the collapsed edge makes ill-conditioned for Newton; a ray that close
/// to the pole meets the surface at the pole, as far as anyone can tell.
const RAY_ROUNDING: f64 = 4.0 * f32::EPSILON as f64;
/// A root may sit this far outside its sub-patch's parameter range and still count: rays
/// through a seam between sub-patches (or patches) are claimed by both, never by neither.
const DOMAIN_MARGIN: f64 = 1e-7;

/// Where a ray meets a patch: which patch, its parameters, the distance along the ray, and
/// the point and exact normal there, so no later stage evaluates the patch again.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchHit {
    /// The patch's index.
    pub patch: u32,
    /// Its u parameter.
    pub u: f64,
    /// Its v parameter.
    pub v: f64,
    /// Ray parameter of the hit.
    pub t: f64,
    /// The point on the patch at (u, v).
    pub point: DVec3,
    /// The outward unit normal there (the limit normal at a collapsed edge).
    pub normal: DVec3,
}

/// The nearest root the search has found so far: a hit before the patch is evaluated there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Root {
    patch: u32,
    u: f64,
    v: f64,
    t: f64,
}

/// The exact patches and the quadtrees of their sub-patch bounds.
#[derive(Debug, Clone)]
pub struct ExactPatches {
    patches: Arc<Vec<BicubicPatch>>,
    /// `INNER` nodes per patch, level by level, each the boxes of its four children side by
    /// side (child `c` is sub-patch `(2i + c / 2, 2j + c % 2)` of the next level); in level
    /// `l` the node of sub-patch `(i, j)` (i along u) is at `(4ˡ − 1) / 3 + i·2ˡ + j`.
    children: Vec<Box4>,
    /// Each patch's size, for its convergence tolerance.
    scales: Vec<f64>,
    /// Per leaf (patch-major, `i·2ᴸ + j`): the cone that holds its normals. A ray steeper
    /// than the cone to its axis's plane crosses the leaf at most once.
    cones: Vec<Cone>,
    /// Per leaf (as `cones`): its tangent plane at its centre, for Newton's first step.
    tangents: Vec<Tangent>,
    /// Per patch, which of its edges u = 0, u = 1, v = 0, v = 1 collapse to a point (a pole).
    poles: Vec<[bool; 4]>,
    /// The bounds of every patch, tested first: most rays miss the teapot altogether.
    all: Box32,
    /// The root boxes of each run of `GROUP` consecutive patches, side by side.
    roots: Vec<Box4>,
}

/// The hull box of `patch` restricted to `domain`, widened by a rounding margin.
fn hull(patch: &BicubicPatch, domain: &Domain, scale: f64) -> Bounds {
    crate::ray_path!();
    padded_hull(&patch.sub_patch(domain.u, domain.v), scale)
}

impl ExactPatches {
    /// Builds the quadtree of every patch.
    pub fn new(patches: Arc<Vec<BicubicPatch>>) -> ExactPatches {
        crate::ray_path!();
        let mut bounds = Vec::with_capacity(patches.len() * NODES);
        let scales: Vec<f64> = patches.iter().map(|p| p.scale()).collect();
        for (patch, &scale) in patches.iter().zip(&scales) {
            for level in 0..=LEVELS {
                let n = 1usize << level;
                for i in 0..n {
                    for j in 0..n {
                        let (step, (i, j)) = (1.0 / n as f64, (i as f64, j as f64));
                        let domain = Domain {
                            u: [i * step, (i + 1.0) * step],
                            v: [j * step, (j + 1.0) * step],
                        };
                        bounds.push(hull(patch, &domain, scale));
                    }
                }
            }
        }
        let leaves = 1usize << LEVELS;
        let mut cones = Vec::with_capacity(patches.len() * leaves * leaves);
        let mut tangents = Vec::with_capacity(patches.len() * leaves * leaves);
        for patch in patches.iter() {
            for i in 0..leaves {
                for j in 0..leaves {
                    cones.push(cone(patch, i, j, leaves));
                    let centre = |k: usize| (k as f64 + 0.5) / leaves as f64;
                    tangents.push(Tangent::at(patch, centre(i), centre(j)));
                }
            }
        }
        let poles = patches
            .iter()
            .zip(&scales)
            .map(|(p, &s)| collapsed_edges(p, s))
            .collect();
        let union = |a: Bounds, b: &Bounds| Bounds {
            min: a.min.min(b.min),
            max: a.max.max(b.max),
        };
        let boxes: Vec<Box32> = bounds.iter().map(Box32::around).collect();
        let root_bounds: Vec<Bounds> = bounds.iter().step_by(NODES).copied().collect();
        let all = Box32::around(&root_bounds.iter().fold(root_bounds[0], union));
        let root_boxes: Vec<Box32> = boxes.iter().step_by(NODES).copied().collect();
        let roots = root_boxes.chunks(GROUP).map(Box4::pack).collect();
        let mut children = Vec::with_capacity(patches.len() * INNER);
        for own in boxes.chunks(NODES) {
            for level in 0..LEVELS {
                let n = 1usize << level;
                for i in 0..n {
                    for j in 0..n {
                        let kids: Vec<Box32> = (0..4)
                            .map(|c| own[node(level + 1, 2 * i + c / 2, 2 * j + c % 2)])
                            .collect();
                        children.push(Box4::pack(&kids));
                    }
                }
            }
        }
        ExactPatches {
            patches,
            children,
            scales,
            cones,
            tangents,
            poles,
            all,
            roots,
        }
    }

    /// The patches.
    pub fn patches(&self) -> &[BicubicPatch] {
        crate::ray_path!();
        &self.patches
    }

    /// Bytes held: control points, boxes and scales.
    pub fn memory_bytes(&self) -> usize {
        crate::ray_path!();
        self.patches.len() * std::mem::size_of::<BicubicPatch>()
            + self.children.len() * std::mem::size_of::<Box4>()
            + self.roots.len() * std::mem::size_of::<Box4>()
            + std::mem::size_of::<Box32>()
            + self.cones.len() * std::mem::size_of::<Cone>()
            + self.tangents.len() * std::mem::size_of::<Tangent>()
            + self.poles.len() * 4
            + self.scales.len() * 8
    }

    /// The least margin, in radians, by which a leaf's cone holds the patch's normals sampled
    /// on a `samples × samples` grid over each leaf (finer than the cone's own 5 × 5): positive
    /// when every normal is inside, as the grazing test's proof needs.
    pub fn cone_margin(&self, samples: usize) -> f64 {
        crate::ray_path!();
        let leaves = 1usize << LEVELS;
        let at = |k: usize, x: usize| (k as f64 + x as f64 / (samples - 1) as f64) / leaves as f64;
        let mut least = f64::INFINITY;
        for (p, patch) in self.patches.iter().enumerate() {
            for i in 0..leaves {
                for j in 0..leaves {
                    let cone = &self.cones[(p * leaves + i) * leaves + j];
                    for a in 0..samples {
                        for b in 0..samples {
                            let n = patch.normal(at(i, a), at(j, b));
                            if n.is_finite() && n != DVec3::ZERO {
                                least = least.min(cone.margin(n));
                            }
                        }
                    }
                }
            }
        }
        least
    }
}
