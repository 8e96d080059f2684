//! A packet's rays in SIMD lanes: a group of four rays side by side (`Lanes`), and the bounds
//! of a whole packet's rays per axis (`Interval`), on which a node's children are culled for
//! every ray at once.

use super::walk::{octant, planes, slab_lanes};
use super::wide::Wide;
use crate::trace::float::FAR_WIDENING;
use crate::trace::ray::Ray;
use glam::{Vec3, Vec4};

/// Rays per group: one per SIMD lane.
pub const PACKET: usize = 4;

/// A group's four rays' origins and inverse directions, lane k for ray k.
#[derive(Clone, Copy)]
pub(super) struct Lanes {
    pub(super) origin: [Vec4; 3],
    pub(super) inv_dir: [Vec4; 3],
}

impl Lanes {
    #[inline]
    pub(super) fn new([a, b, c, d]: &[Ray; PACKET]) -> Lanes {
        crate::ray_path!();
        let lanes = |f: fn(&Ray) -> Vec3, k: usize| Vec4::new(f(a)[k], f(b)[k], f(c)[k], f(d)[k]);
        let (origin, direction) = (|r: &Ray| r.origin, |r: &Ray| r.direction);
        Lanes {
            origin: [0, 1, 2].map(|k| lanes(origin, k)),
            // Division is rounded exactly, so a lane's inverse is the single ray's.
            inv_dir: [0, 1, 2].map(|k| Vec4::ONE / lanes(direction, k)),
        }
    }

    /// Which rays enter child `k` of `wide` before their `t_max` (a bit per ray): the
    /// single-ray slab test, lane by lane.
    #[inline(always)]
    pub(super) fn enter(
        &self,
        wide: &Wide,
        k: usize,
        planes: &[[usize; 3]; 2],
        t_max: Vec4,
    ) -> u32 {
        crate::ray_path!();
        let (entered, _) = slab_lanes(
            |p, axis| {
                (Vec4::splat(wide.bounds[p].to_array()[k]) - self.origin[axis]) * self.inv_dir[axis]
            },
            planes,
            t_max,
        );
        entered
    }
}

/// A packet's rays bounded per axis: origins and inverse directions, lowest and highest, each
/// splat across the lanes of a node's four children.
pub(super) struct Interval {
    pub(super) origin: [[Vec4; 3]; 2],
    pub(super) inv_dir: [[Vec4; 3]; 2],
    pub(super) planes: [[usize; 3]; 2],
}

impl Interval {
    /// The bounds of the groups' rays, if they share every direction component's sign and
    /// have no zero, vanishing or infinite one (the signs choose the planes and the children's
    /// order), and their octant.
    #[inline]
    pub(super) fn new(groups: &[Lanes]) -> Option<(Interval, usize)> {
        crate::ray_path!();
        let (o, i) = (&groups[0].origin, &groups[0].inv_dir);
        let (mut o_lo, mut o_hi, mut i_lo, mut i_hi) = (*o, *o, *i, *i);
        // Lanes whose origin and inverse direction are finite (x · 0 = 0), the latter non-zero.
        let mut usable = Vec4::ZERO.cmpeq(Vec4::ZERO);
        for g in groups {
            for k in 0..3 {
                (o_lo[k], o_hi[k]) = (o_lo[k].min(g.origin[k]), o_hi[k].max(g.origin[k]));
                (i_lo[k], i_hi[k]) = (i_lo[k].min(g.inv_dir[k]), i_hi[k].max(g.inv_dir[k]));
                let (o, i) = (g.origin[k], g.inv_dir[k]);
                usable &=
                    (o * 0.0).cmpeq(Vec4::ZERO) & (i * 0.0).cmpeq(Vec4::ZERO) & i.cmpne(Vec4::ZERO);
            }
        }
        let usable = usable.all();
        let negative = [0, 1, 2].map(|k| i_hi[k].cmplt(Vec4::ZERO).all());
        let positive = [0, 1, 2].map(|k| i_lo[k].cmpgt(Vec4::ZERO).all());
        if !usable || (0..3).any(|k| negative[k] == positive[k]) {
            return None;
        }
        let splat = |v: [Vec4; 3], f: fn(Vec4) -> f32| v.map(|v| Vec4::splat(f(v)));
        let interval = Interval {
            origin: [
                splat(o_lo, Vec4::min_element),
                splat(o_hi, Vec4::max_element),
            ],
            inv_dir: [
                splat(i_lo, Vec4::min_element),
                splat(i_hi, Vec4::max_element),
            ],
            planes: planes(negative),
        };
        Some((interval, octant(negative)))
    }

    /// Which of `wide`'s children some ray may enter before `t_max` (the farthest of the
    /// rays' nearest hits), and the least distance where one enters each: the slab test on
    /// the bounds. A plane's distance `(plane - o) / d` is monotone in `o` and in `1 / d`, and
    /// so is its rounding, so the lowest and highest of the four corner products bound every
    /// ray's own distance.
    #[inline(always)]
    pub(super) fn enter4(&self, wide: &Wide, t_max: f32) -> (u32, Vec4) {
        crate::ray_path!();
        let b = &wide.bounds;
        let [o_lo, o_hi] = &self.origin;
        let [i_lo, i_hi] = &self.inv_dir;
        let corners = |p: usize, k: usize| {
            let (far_side, near_side) = (b[p] - o_hi[k], b[p] - o_lo[k]);
            [
                far_side * i_lo[k],
                far_side * i_hi[k],
                near_side * i_lo[k],
                near_side * i_hi[k],
            ]
        };
        let lowest = |p, k| {
            let [a, b, c, d] = corners(p, k);
            a.min(b).min(c.min(d))
        };
        let highest = |p, k| {
            let [a, b, c, d] = corners(p, k);
            a.max(b).max(c.max(d))
        };
        // `slab_lanes`'s combination, with the near planes' lowest and the far planes'
        // highest distances (one shared helper changed the single-ray walk's code: kept apart).
        let [near_plane, far_plane] = &self.planes;
        let near = lowest(near_plane[0], 0)
            .max(lowest(near_plane[1], 1))
            .max(lowest(near_plane[2], 2))
            .max(Vec4::ZERO);
        let far = highest(far_plane[0], 0)
            .min(highest(far_plane[1], 1))
            .min(highest(far_plane[2], 2))
            .min(Vec4::splat(t_max));
        (near.cmple(far * FAR_WIDENING).bitmask(), near)
    }
}
