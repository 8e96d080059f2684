//! Traversal: a ray walks the tree nearer child first with a small stack, and every query
//! (nearest hit, any hit, hits counted) is one walk with a different answer to each hit.

use super::{Bvh, Node};
use crate::trace::ray::Ray;
use crate::trace::triangle::{Hit, TriangleTest, WatertightRay};
use glam::{BVec4A, Vec3, Vec4};

/// Deeper nodes are leaves (see `build::MAX_DEPTH`); the stack holds one entry per level.
pub(super) const STACK_SIZE: usize = super::build::MAX_DEPTH + 4;

/// Slab distances are rounded; widening the far one by 2γ₃ (pbrt-v4, after Ize 2013) keeps a
/// triangle lying exactly on a box face from being culled by a rounding error.
pub(super) const FAR_WIDENING: f32 =
    1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);

/// No triangle has this id: `skip` for traversals that skip none.
const NO_TRIANGLE: u32 = u32::MAX;

impl Bvh {
    /// The nearest hit with `t < t_max`, using the watertight test.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<Hit> {
        self.intersect_with(ray, t_max, TriangleTest::Watertight)
    }

    /// The nearest hit with `t < t_max`, using the given triangle test.
    pub fn intersect_with(&self, ray: &Ray, t_max: f32, test: TriangleTest) -> Option<Hit> {
        self.nearest(ray, t_max, test, NO_TRIANGLE)
    }

    /// Whether anything blocks the ray before `t_max` (shadow rays).
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        self.any_hit(ray, t_max, NO_TRIANGLE)
    }

    /// The nearest hit on any triangle but `skip`: chapter 6's acne oracle (a ray leaving a
    /// flat triangle cannot truly meet it again).
    pub fn intersect_excluding(&self, ray: &Ray, t_max: f32, skip: u32) -> Option<Hit> {
        self.nearest(ray, t_max, TriangleTest::Watertight, skip)
    }

    /// Whether any triangle but `skip` blocks the ray before `t_max` (see `intersect_excluding`).
    pub fn occluded_excluding(&self, ray: &Ray, t_max: f32, skip: u32) -> bool {
        self.any_hit(ray, t_max, skip)
    }

    fn nearest(&self, ray: &Ray, t_max: f32, test: TriangleTest, skip: u32) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        let mut t_max = t_max;
        self.traverse(ray, &mut t_max, test, |hit| {
            if hit.triangle == skip {
                return Visit::Continue;
            }
            best = Some(hit);
            Visit::Shrink
        });
        best
    }

    fn any_hit(&self, ray: &Ray, t_max: f32, skip: u32) -> bool {
        let mut found = false;
        let mut t_max = t_max;
        self.traverse(ray, &mut t_max, TriangleTest::Watertight, |hit| {
            if hit.triangle == skip {
                return Visit::Continue;
            }
            found = true;
            Visit::Stop
        });
        found
    }

    /// How many triangles the ray crosses (all of them, not just the nearest): for
    /// inside/outside parity tests.
    pub fn count_hits(&self, ray: &Ray) -> usize {
        let mut n = 0;
        let mut t_max = f32::INFINITY;
        self.traverse(ray, &mut t_max, TriangleTest::Watertight, |_| {
            n += 1;
            Visit::Continue
        });
        n
    }

    /// How many nodes (interior and leaf) the nearest-hit walk of `ray` visits: the tree's
    /// quality as a ray sees it.
    pub fn nodes_visited(&self, ray: &Ray) -> usize {
        let mut t_max = f32::INFINITY;
        let mut visited = 0;
        self.walk(
            ray,
            &mut t_max,
            TriangleTest::Watertight,
            &mut visited,
            |_| Visit::Shrink,
        );
        visited
    }

    /// Visits every leaf the ray reaches before `t_max`, nearer child first, and calls `on_hit`
    /// for each triangle hit; its answer says whether to stop, shrink `t_max` to the hit, or go on.
    /// Cost per node: six multiply-adds and a few min/max on the slab distances.
    #[inline]
    fn traverse(
        &self,
        ray: &Ray,
        t_max: &mut f32,
        test: TriangleTest,
        on_hit: impl FnMut(Hit) -> Visit,
    ) {
        // Counting visits costs nothing measurable: one add per node, on a register.
        self.walk(ray, t_max, test, &mut 0, on_hit);
    }

    /// `traverse`, adding the number of nodes it enters to `visited`.
    #[inline]
    fn walk(
        &self,
        ray: &Ray,
        t_max: &mut f32,
        test: TriangleTest,
        visited: &mut usize,
        mut on_hit: impl FnMut(Hit) -> Visit,
    ) {
        if self.vertices.is_empty() {
            return;
        }
        let prepared = WatertightRay::new(ray);
        let d = ray.direction;
        let inv_dir = Vec4::new(d.x, d.y, d.z, 1.0).recip();
        // w lanes: origin 0 and inverse 0 make lane w of t0 and t1 zero, which clamps `near`
        // at the ray's start; `far` takes t_max in that lane instead.
        let inv_dir = inv_dir * Vec4::new(1.0, 1.0, 1.0, 0.0);
        let origin = ray.origin.extend(0.0);
        let xyz = BVec4A::new(true, true, true, false);
        // A ray with a zero direction component (axis-aligned, common in tests) would make
        // 0 × ∞ = NaN on a slab plane through its origin; it takes an exact scalar path.
        let axis_parallel = d.cmpeq(Vec3::ZERO).any();
        let dir_is_neg = [d.x < 0.0, d.y < 0.0, d.z < 0.0];
        let slab = |n: &Node, t_max: f32| -> Option<f32> {
            if axis_parallel {
                return slab_axis_parallel(n, ray, t_max);
            }
            let t0 = (n.min - origin) * inv_dir;
            let t1 = (n.max - origin) * inv_dir;
            let near = t0.min(t1).max_element();
            let far = Vec4::select(xyz, t0.max(t1), Vec4::splat(t_max)).min_element();
            (near <= far * FAR_WIDENING).then_some(near)
        };
        let Some(root_near) = slab(&self.root, *t_max) else {
            return;
        };
        // Nodes still to visit, with their entry distance: skipped once a hit is nearer.
        // An entry names a node by its pair and side: `2 * pair + side`.
        let mut stack = [0u32; STACK_SIZE];
        let _ = root_near;
        let mut depth = 0usize;
        let mut node = &self.root;
        loop {
            *visited += 1;
            if node.count() > 0 {
                let first = node.first();
                for slot in first..first + node.count() {
                    let id = self.triangle_ids[slot];
                    let hit = test.intersect(ray, &prepared, id, self.vertices[slot], *t_max);
                    if let Some(hit) = hit {
                        match on_hit(hit) {
                            Visit::Stop => return,
                            Visit::Shrink => *t_max = hit.t,
                            Visit::Continue => {}
                        }
                    }
                }
            } else {
                // Go to the nearer child; remember the farther one.
                let pair = node.first();
                let [left, right] = &self.pairs[pair].0;
                match (slab(left, *t_max), slab(right, *t_max)) {
                    (Some(_), Some(_)) => {
                        // The child on the side the ray comes from first (pbrt's choice): a
                        // branch coherent rays agree on, where comparing entry distances is
                        // a coin toss for the branch predictor.
                        let (near, far) = if !dir_is_neg[node.axis()] {
                            (left, 2 * pair as u32 + 1)
                        } else {
                            (right, 2 * pair as u32)
                        };
                        stack[depth] = far;
                        depth += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = left;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = right;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the next node that is still in front of the nearest hit.
            loop {
                if depth == 0 {
                    return;
                }
                depth -= 1;
                let entry = stack[depth] as usize;
                let candidate = &self.pairs[entry / 2].0[entry % 2];
                if slab(candidate, *t_max).is_some() {
                    node = candidate;
                    break;
                }
            }
        }
    }
}

/// The slab test for a ray parallel to an axis: on that axis the ray is inside the slab for
/// every t (if its origin is between the planes, boundaries included) or for none.
fn slab_axis_parallel(n: &Node, ray: &Ray, t_max: f32) -> Option<f32> {
    let (lo, hi) = (n.min.truncate().to_array(), n.max.truncate().to_array());
    let (o, d) = (ray.origin.to_array(), ray.direction.to_array());
    let (mut near, mut far) = (0.0f32, t_max);
    for k in 0..3 {
        if d[k] == 0.0 {
            if o[k] < lo[k] || o[k] > hi[k] {
                return None;
            }
        } else {
            let (a, b) = ((lo[k] - o[k]) / d[k], (hi[k] - o[k]) / d[k]);
            near = near.max(a.min(b));
            far = far.min(a.max(b));
        }
    }
    (near <= far * FAR_WIDENING).then_some(near)
}

enum Visit {
    Stop,
    Shrink,
    Continue,
}
