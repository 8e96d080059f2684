//! Four coherent rays at once (a 2 × 2 block of pixels): one walk of the tree for all four,
//! each box tested for the four rays in one SIMD step (the rays' coordinates side by side in
//! a `Vec4`, one lane per ray). Each ray keeps its own nearest hit.
//!
//! The answers are the single-ray walk's, bit for bit: the box arithmetic is the same per
//! lane, the children are taken in the same order (the side the rays come from, which the
//! four must agree on, else they are traced one by one), and a lane tests a leaf only when
//! its own box test let it in. Nodes a lone ray would have skipped hold no nearer hit.

use super::traverse::FAR_WIDENING;
use super::{Bvh, Node};
use crate::trace::ray::Ray;
use crate::trace::triangle::{Hit, TriangleTest, WatertightRay};
use glam::{BVec4A, Vec3, Vec4};

/// Rays per packet.
pub const PACKET: usize = 4;

/// The four rays' origins and inverse directions, lane k for ray k.
struct Lanes {
    origin: [Vec4; 3],
    inv_dir: [Vec4; 3],
}

impl Lanes {
    fn new(rays: &[Ray; PACKET]) -> Lanes {
        let axis = |f: &dyn Fn(&Ray) -> f32| Vec4::from_array(rays.each_ref().map(f));
        Lanes {
            origin: [
                axis(&|r| r.origin.x),
                axis(&|r| r.origin.y),
                axis(&|r| r.origin.z),
            ],
            inv_dir: [
                axis(&|r| r.direction.x).recip(),
                axis(&|r| r.direction.y).recip(),
                axis(&|r| r.direction.z).recip(),
            ],
        }
    }

    /// Which rays enter `n` before their `t_max`: the single-ray slab test, lane by lane.
    #[inline]
    fn enter(&self, n: &Node, t_max: Vec4) -> BVec4A {
        let (lo, hi) = (n.min.to_array(), n.max.to_array());
        let mut near = Vec4::ZERO;
        let mut far = t_max;
        for k in 0..3 {
            let t0 = (Vec4::splat(lo[k]) - self.origin[k]) * self.inv_dir[k];
            let t1 = (Vec4::splat(hi[k]) - self.origin[k]) * self.inv_dir[k];
            near = near.max(t0.min(t1));
            far = far.min(t0.max(t1));
        }
        near.cmple(far * FAR_WIDENING)
    }
}

impl Bvh {
    /// The nearest hit of each of four rays with `t < t_max` (watertight test), the same as
    /// four calls of `intersect`. Rays that do not agree on the sign of every direction
    /// component, or run parallel to an axis, are traced one by one.
    pub fn intersect4(&self, rays: &[Ray; PACKET], t_max: f32) -> [Option<Hit>; PACKET] {
        let d0 = rays[0].direction;
        let sign = |d: Vec3| [d.x < 0.0, d.y < 0.0, d.z < 0.0];
        let coherent = rays
            .iter()
            .all(|r| sign(r.direction) == sign(d0) && !r.direction.cmpeq(Vec3::ZERO).any());
        if !coherent || self.vertices.is_empty() {
            return rays.each_ref().map(|r| self.intersect(r, t_max));
        }
        let dir_is_neg = sign(d0);
        let lanes = Lanes::new(rays);
        let prepared = rays.each_ref().map(WatertightRay::new);
        let test = TriangleTest::Watertight;
        let mut best: [Option<Hit>; PACKET] = [None; PACKET];
        let mut t = Vec4::splat(t_max);
        let mut stack = [0u32; super::traverse::STACK_SIZE];
        let mut depth = 0usize;
        let mut node = &self.root;
        let mut active = lanes.enter(node, t);
        if !active.any() {
            return best;
        }
        loop {
            if node.count() > 0 {
                let first = node.first();
                let mask = active.bitmask();
                for slot in first..first + node.count() {
                    let id = self.triangle_ids[slot];
                    let corners = self.vertices[slot];
                    for k in (0..PACKET).filter(|k| mask & (1 << k) != 0) {
                        let limit = t.to_array()[k];
                        if let Some(hit) =
                            test.intersect(&rays[k], &prepared[k], id, corners, limit)
                        {
                            best[k] = Some(hit);
                            let mut ts = t.to_array();
                            ts[k] = hit.t;
                            t = Vec4::from_array(ts);
                        }
                    }
                }
            } else {
                let pair = node.first();
                let [left, right] = &self.pairs[pair].0;
                // A ray follows only paths it entered itself.
                let (l, r) = (
                    lanes.enter(left, t) & active,
                    lanes.enter(right, t) & active,
                );
                match (l.any(), r.any()) {
                    (true, true) => {
                        let (near, near_mask, far) = if !dir_is_neg[node.axis()] {
                            (left, l, 2 * pair as u32 + 1)
                        } else {
                            (right, r, 2 * pair as u32)
                        };
                        stack[depth] = far;
                        depth += 1;
                        (node, active) = (near, near_mask);
                        continue;
                    }
                    (true, false) => {
                        (node, active) = (left, l);
                        continue;
                    }
                    (false, true) => {
                        (node, active) = (right, r);
                        continue;
                    }
                    (false, false) => {}
                }
            }
            // Pop the next node some ray still enters before its nearest hit.
            loop {
                if depth == 0 {
                    return best;
                }
                depth -= 1;
                let entry = stack[depth] as usize;
                let candidate = &self.pairs[entry / 2].0[entry % 2];
                let mask = lanes.enter(candidate, t);
                if mask.any() {
                    (node, active) = (candidate, mask);
                    break;
                }
            }
        }
    }
}
