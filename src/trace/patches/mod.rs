//! Rays against the exact surface: bicubic Bézier patches traced directly, with no tessellation
//! at render time (chapter 10).
//!
//! A patch's control hull bounds it, and so does each sub-patch's. Each patch keeps a quadtree of
//! its sub-patches' hull boxes, four levels deep (256 leaves); a ray walks the quadtrees nearest
//! box first. At a leaf, Newton's method solves S(u, v) = o + t·d from the leaf's centre. Where
//! Newton cannot be trusted (it did not converge, or the ray grazes the surface and could cross
//! the small piece twice), the leaf is split again on the fly, one more level, and its
//! children's hulls are tested the same way: the nearest root is found, not just a root.

use crate::geometry::bezier::BicubicPatch;
use crate::trace::ray::Ray;
use glam::DVec3;
use std::sync::Arc;

mod domain;
mod newton;
mod poles;
mod solve;
use domain::{Bounds, Box32, Box4, Domain, Ray64};
use newton::{cone, newton, Cone, Tangent};
use poles::collapsed_edges;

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

/// Sorts up to four `(entry, child)` pairs by entry: insertion sort, cheaper than the
/// library's at this size.
fn nearest_first(hits: &mut [(f64, usize)]) {
    crate::ray_path!();
    for a in 1..hits.len() {
        let mut b = a;
        while b > 0 && hits[b].0 < hits[b - 1].0 {
            hits.swap(b, b - 1);
            b -= 1;
        }
    }
}

/// Index of sub-patch `(i, j)` of quadtree level `level` among a patch's boxes.
fn node(level: u32, i: usize, j: usize) -> usize {
    crate::ray_path!();
    (4usize.pow(level) - 1) / 3 + (i << level) + j
}

/// The hull box of `patch` restricted to `domain`, widened by a rounding margin.
fn hull(patch: &BicubicPatch, domain: &Domain, scale: f64) -> Bounds {
    crate::ray_path!();
    padded_hull(&patch.sub_patch(domain.u, domain.v), scale)
}

/// The hull box of a piece's control points, widened by a rounding margin: the subdivision
/// rounds at about 1e-16 of the size; the margin is far above that.
fn padded_hull(piece: &BicubicPatch, scale: f64) -> Bounds {
    crate::ray_path!();
    let (min, max) = piece.hull_bounds();
    let pad = DVec3::splat(1e-12 * scale);
    Bounds {
        min: min - pad,
        max: max + pad,
    }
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

    /// The nearest hit with `t_min < t < t_max`.
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<PatchHit> {
        crate::ray_path!();
        self.intersect_excluding(ray, t_min, t_max, None)
    }

    /// The nearest hit with `t_min < t < t_max`, where patch `own.0` (the one a ray leaves)
    /// counts only beyond `own.1`: its own neighbourhood is skipped, the rest of it and every
    /// other patch are not (chapter 6's oracle on the exact surface).
    pub fn intersect_excluding(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        own: Option<(u32, f64)>,
    ) -> Option<PatchHit> {
        crate::ray_path!();
        let Root { patch, u, v, t } = self.nearest_root(ray, t_min, t_max, own)?;
        let surface = &self.patches[patch as usize];
        Some(PatchHit {
            patch,
            u,
            v,
            t,
            point: surface.evaluate(u, v).0,
            normal: surface.normal(u, v),
        })
    }

    /// The nearest root of `intersect_excluding`, the patch not yet evaluated there.
    fn nearest_root(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        own: Option<(u32, f64)>,
    ) -> Option<Root> {
        crate::ray_path!();
        let ray = Ray64::new(ray);
        self.patches.first()?;
        if !ray.meets32(&self.all, t_min, t_max) {
            return None;
        }
        // Patches nearest first, by where the ray enters their hulls.
        // On the stack for up to 32 patches (the teapot's): no allocation per ray.
        let mut on_stack = [(f64::INFINITY, 0u32); 32];
        let mut on_heap = Vec::new();
        let mut count = 0;
        for (g, group) in self.roots.iter().enumerate() {
            for (k, entry) in ray.enters4(group, t_min, t_max).into_iter().enumerate() {
                if entry == f64::INFINITY {
                    continue;
                }
                let p = (g * GROUP + k) as u32;
                if count < on_stack.len() {
                    on_stack[count] = (entry, p);
                } else {
                    on_heap.push((entry, p));
                }
                count += 1;
            }
        }
        let order: &mut [(f64, u32)] = if on_heap.is_empty() {
            &mut on_stack[..count]
        } else {
            on_heap.extend_from_slice(&on_stack);
            &mut on_heap
        };
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let mut best: Option<Root> = None;
        for &(entry, p) in order.iter() {
            if best.is_some_and(|b| b.t < entry) {
                break;
            }
            let domain = Domain {
                u: [0.0, 1.0],
                v: [0.0, 1.0],
            };
            let t_min = match own {
                Some((q, near)) if q == p => t_min.max(near),
                _ => t_min,
            };
            self.visit_node(&ray, p as usize, 0, (0, 0), domain, t_min, &mut best, t_max);
        }
        best
    }

    /// Whether any patch blocks the ray between `t_min` and `t_max`.
    pub fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        crate::ray_path!();
        self.nearest_root(ray, t_min, t_max, None).is_some()
    }

    /// Visits quadtree node `(level, ij)` of patch `p`, children nearest first.
    #[allow(clippy::too_many_arguments)]
    fn visit_node(
        &self,
        ray: &Ray64,
        p: usize,
        level: u32,
        (i, j): (usize, usize),
        domain: Domain,
        t_min: f64,
        best: &mut Option<Root>,
        t_max: f64,
    ) {
        crate::ray_path!();
        if level == LEVELS {
            let leaf = (p << (2 * LEVELS)) + (i << LEVELS) + j;
            let cone = &self.cones[leaf];
            // Newton's first step from the stored tangent plane, kept inside the leaf.
            let guess = self.tangents[leaf].step(ray).map(|(du, dv, t)| {
                let centre = |r: [f64; 2], x: f64| (0.5 * (r[0] + r[1]) + x).clamp(r[0], r[1]);
                (centre(domain.u, du), centre(domain.v, dv), t)
            });
            self.solve(ray, p, domain, None, (cone, guess), 0, t_min, best, t_max);
            return;
        }
        let children = domain.quarters();
        let limit = best.map_or(t_max, |b| b.t);
        let mut hit = [(f64::INFINITY, 0usize); 4];
        let mut count = 0;
        let entries = ray.enters4(&self.children[p * INNER + node(level, i, j)], t_min, limit);
        for (c, entry) in entries.into_iter().enumerate() {
            if entry != f64::INFINITY {
                hit[count] = (entry, c);
                count += 1;
            }
        }
        let hit = &mut hit[..count];
        nearest_first(hit);
        for &(entry, c) in hit.iter() {
            if best.is_some_and(|b| b.t < entry) {
                break;
            }
            let child = (2 * i + c / 2, 2 * j + c % 2);
            self.visit_node(ray, p, level + 1, child, children[c], t_min, best, t_max);
        }
    }
}
