//! Coherent rays walk the tree together: a 2 × 2 block of samples (`intersect4`) or a 4 × 4
//! tile of pixels (`intersect16`), in groups of four rays side by side in SIMD lanes.
//!
//! A node's four children are tested once for the whole packet, on interval bounds of its
//! rays: the lowest and highest origin and inverse direction per axis. Rounding is monotone,
//! so each bound's slab distances are the extremes of the rays' own: a child that no ray of
//! the bounds enters is entered by none of the rays, and is culled for all of them at once.
//! Only at a leaf does each ray test the leaf's box itself, in its group's lanes.
//!
//! The answers are the single-ray walk's, bit for bit. A ray tests a leaf exactly when the
//! single-ray walk would: the leaf's box lies inside every box above it, so a ray that misses
//! a box above (or meets it behind its nearest hit) misses the leaf's box too. Children are
//! taken in the same order (the binary tree's for the rays' octant, which the packet must
//! share, else its rays are traced one by one), and the leaf test is the single ray's.

use super::traverse::{planes, slab_lanes, Entry, Visit, DEEPEST, FAR_WIDENING, SHALLOW};
use super::wide::{Wide, WIDTH};
use super::Bvh;
use crate::trace::ray::Ray;
use crate::trace::triangle::{Hit, TriangleTest, WatertightRay};
use glam::{Vec3, Vec4};

/// Rays per group: one per SIMD lane.
pub const PACKET: usize = 4;

/// A group's four rays' origins and inverse directions, lane k for ray k, and the planes of a
/// box they meet first (they share their direction's signs).
struct Lanes {
    origin: [Vec4; 3],
    inv_dir: [Vec4; 3],
}

impl Lanes {
    fn new(rays: &[Ray; PACKET]) -> Lanes {
        let inv = rays.each_ref().map(|r| Vec3::ONE / r.direction);
        let o = rays.each_ref().map(|r| r.origin);
        Lanes {
            origin: [0, 1, 2].map(|k| Vec4::from_array(o.map(|o| o[k]))),
            inv_dir: [0, 1, 2].map(|k| Vec4::from_array(inv.map(|i| i[k]))),
        }
    }

    /// Which rays enter child `k` of `wide` before their `t_max` (a bit per ray): the
    /// single-ray slab test, lane by lane.
    #[inline(always)]
    fn enter(&self, wide: &Wide, k: usize, planes: &[[usize; 3]; 2], t_max: Vec4) -> u32 {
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
struct Interval {
    origin: [[Vec4; 3]; 2],
    inv_dir: [[Vec4; 3]; 2],
    planes: [[usize; 3]; 2],
}

impl Interval {
    /// The bounds of the groups' rays, if they share every direction component's sign and
    /// have no zero, vanishing or infinite one (the signs choose the planes and the children's
    /// order), and their octant.
    fn new(groups: &[Lanes]) -> Option<(Interval, usize)> {
        let (o, i) = (&groups[0].origin, &groups[0].inv_dir);
        let (mut o_lo, mut o_hi, mut i_lo, mut i_hi) = (*o, *o, *i, *i);
        let mut usable = true;
        for g in groups {
            for k in 0..3 {
                (o_lo[k], o_hi[k]) = (o_lo[k].min(g.origin[k]), o_hi[k].max(g.origin[k]));
                (i_lo[k], i_hi[k]) = (i_lo[k].min(g.inv_dir[k]), i_hi[k].max(g.inv_dir[k]));
                let size = g.inv_dir[k].abs();
                usable &= g.origin[k].is_finite()
                    && size.cmpgt(Vec4::ZERO).all()
                    && size.cmplt(Vec4::INFINITY).all();
            }
        }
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
        let octant =
            negative[0] as usize | (negative[1] as usize) << 1 | (negative[2] as usize) << 2;
        Some((interval, octant))
    }

    /// Which of `wide`'s children some ray may enter before `t_max` (the farthest of the
    /// rays' nearest hits), and the least distance where one enters each: the slab test on
    /// the bounds. A plane's distance `(plane - o) / d` is monotone in `o` and in `1 / d`, and
    /// so is its rounding, so the lowest and highest of the four corner products bound every
    /// ray's own distance.
    #[inline(always)]
    fn enter4(&self, wide: &Wide, t_max: f32) -> (u32, Vec4) {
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

/// A child still to visit, and for a leaf the node above it and the leaf's lane there (whose
/// box each ray tests before the leaf's triangles).
#[derive(Clone, Copy)]
struct Pending {
    entry: Entry,
    parent: u32,
    lane: u32,
}

impl Pending {
    const ROOT: Pending = Pending {
        entry: Entry::ROOT,
        parent: 0,
        lane: 0,
    };
}

impl Bvh {
    /// The nearest hit of each of four rays with `t < t_max` (watertight test), the same as
    /// four calls of `intersect`. Rays that do not agree on the sign of every direction
    /// component, or run parallel to an axis, are traced one by one.
    pub fn intersect4(&self, rays: &[Ray; PACKET], t_max: f32) -> [Option<Hit>; PACKET] {
        let mut hits = [None; PACKET];
        let (groups, out) = (std::array::from_ref(rays), std::array::from_mut(&mut hits));
        self.intersect_groups(groups, t_max, out);
        hits
    }

    /// `intersect4` for a 4 × 4 tile of rays, row by row: one walk for sixteen rays.
    pub fn intersect16(
        &self,
        rows: &[[Ray; PACKET]; PACKET],
        t_max: f32,
    ) -> [[Option<Hit>; PACKET]; PACKET] {
        let mut hits = [[None; PACKET]; PACKET];
        self.intersect_groups(rows, t_max, &mut hits);
        hits
    }

    /// The nearest hits of `G` groups of rays into `hits`.
    #[inline(always)]
    fn intersect_groups<const G: usize>(
        &self,
        groups: &[[Ray; PACKET]; G],
        t_max: f32,
        hits: &mut [[Option<Hit>; PACKET]; G],
    ) {
        let lanes = groups.each_ref().map(Lanes::new);
        let bounds = Interval::new(&lanes).filter(|_| !self.nodes.is_empty());
        let Some((interval, octant)) = bounds else {
            for (group, hits) in groups.iter().zip(hits.iter_mut()) {
                *hits = group.each_ref().map(|r| self.intersect(r, t_max));
            }
            return;
        };
        let packet = Packet {
            groups,
            lanes: &lanes,
            interval: &interval,
            octant,
        };
        if self.depth <= SHALLOW {
            self.intersect_on(&mut [Pending::ROOT; 3 * SHALLOW], &packet, t_max, hits)
        } else {
            self.intersect_on(&mut [Pending::ROOT; 3 * DEEPEST], &packet, t_max, hits)
        }
    }

    /// The walk of a coherent packet, with `stack` (three entries per level).
    #[inline(always)]
    fn intersect_on<const G: usize, const N: usize>(
        &self,
        stack: &mut [Pending; N],
        packet: &Packet<G>,
        t_max: f32,
        best: &mut [[Option<Hit>; PACKET]; G],
    ) {
        let Packet {
            groups,
            lanes,
            interval,
            octant,
        } = packet;
        let prepared = groups
            .each_ref()
            .map(|g| g.each_ref().map(WatertightRay::new));
        let mut t = [[t_max; PACKET]; G];
        // The farthest of the rays' nearest hits: the packet culls nothing nearer.
        let mut t_far = t_max;
        let mut depth = 0usize;
        let mut current = Pending::ROOT;
        loop {
            if current.entry.blocks == 0 {
                let wide = &self.nodes[current.entry.child as usize];
                let (entered, near) = interval.enter4(wide, t_far);
                let near = near.to_array();
                let order = wide.order[*octant];
                let mut next = None;
                for position in (0..WIDTH).rev() {
                    let k = (order >> (2 * position) & 3) as usize;
                    if entered & (1 << k) != 0 {
                        let child = Pending {
                            entry: Entry::child(wide, k, near[k]),
                            parent: current.entry.child,
                            lane: k as u32,
                        };
                        if let Some(later) = next.replace(child) {
                            stack[depth] = later;
                            depth += 1;
                        }
                    }
                }
                if let Some(child) = next {
                    current = child;
                    continue;
                }
            } else {
                let parent = &self.nodes[current.parent as usize];
                let (k, first) = (current.lane as usize, current.entry.child as usize);
                let blocks = &self.blocks[first..first + current.entry.blocks as usize];
                for g in 0..G {
                    // Each ray enters the leaf only through its own box test.
                    let t_g = Vec4::from_array(t[g]);
                    let mut rays_in = lanes[g].enter(parent, k, &interval.planes, t_g);
                    while rays_in != 0 {
                        let r = rays_in.trailing_zeros() as usize;
                        rays_in &= rays_in - 1;
                        let mut nearer = |hit| {
                            best[g][r] = Some(hit);
                            Visit::Shrink
                        };
                        let (ray, ready) = (&groups[g][r], &prepared[g][r]);
                        let watertight = TriangleTest::Watertight;
                        for block in blocks {
                            self.test_block(
                                ray,
                                ready,
                                block,
                                watertight,
                                &mut t[g][r],
                                &mut nearer,
                            );
                        }
                    }
                }
                t_far = t
                    .iter()
                    .fold(Vec4::splat(f32::NEG_INFINITY), |a, t| {
                        a.max(Vec4::from_array(*t))
                    })
                    .max_element();
            }
            // Pop the next child some ray may still enter before its nearest hit.
            loop {
                if depth == 0 {
                    return;
                }
                depth -= 1;
                if stack[depth].entry.near <= t_far * FAR_WIDENING {
                    current = stack[depth];
                    break;
                }
            }
        }
    }
}

/// A coherent packet: its rays in groups, each group's lanes, the bounds of them all, and
/// their octant.
struct Packet<'p, const G: usize> {
    groups: &'p [[Ray; PACKET]; G],
    lanes: &'p [Lanes; G],
    interval: &'p Interval,
    octant: usize,
}
