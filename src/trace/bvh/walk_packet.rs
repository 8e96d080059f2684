//! Coherent rays walk the tree together, in groups of four side by side in SIMD lanes: a
//! 2 × 2 block of samples or a 4 × 4 tile of pixels (`intersect_rows`, for any number of
//! groups), or a tile's shadow rays toward one light (`occluded_rows`).
//!
//! A node's four children are tested once for the whole packet, on interval bounds of its
//! rays (the lowest and highest origin and inverse direction per axis). Rounding is monotone,
//! so a child no ray of the bounds enters is entered by none of the rays. Only at a leaf does
//! each ray test the leaf's box itself, in its group's lanes: it tests a leaf exactly when the
//! single-ray walk would, as the leaf's box lies inside every box above it. Children are taken
//! in the single ray's order (the binary tree's for the rays' octant, which the packet must
//! share, else its rays go one by one), and the leaf test is the single ray's: the answers are
//! the single-ray walk's, bit for bit.

use super::walk::{
    in_order, octant, planes, slab_lanes, watertight, Entry, Visit, DEEPEST, SHALLOW,
};
use super::wide::Wide;
use super::Bvh;
use crate::trace::ray::{Ray, FAR_WIDENING};
use crate::trace::triangle::{TriangleHit, TriangleTest};
use glam::{Vec3, Vec4};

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
    /// The nearest hit of each of `G` rows of four rays with `t < t_max`, as calls of `intersect`,
    /// in one walk (rays that differ in a direction's sign, or run along an axis, go one by one).
    pub fn intersect_rows<const G: usize>(
        &self,
        rows: &[[Ray; PACKET]; G],
        t_max: f32,
    ) -> [[Option<TriangleHit>; PACKET]; G] {
        crate::ray_path!();
        let mut best = [[None; PACKET]; G];
        let mut t = [[t_max; PACKET]; G];
        let walked = self.walk_packet(rows, &mut t, |g, r, hit| {
            best[g][r] = Some(hit);
            Visit::Shrink
        });
        if !walked {
            return rows
                .each_ref()
                .map(|row| row.each_ref().map(|r| self.intersect(r, t_max)));
        }
        best
    }

    /// Whether anything blocks ray `r` of row `g` before `t_max[g][r]` (bit `r` of answer `g`),
    /// as calls of `occluded`: a tile's shadow rays toward one light. Rays not `active`: false.
    pub fn occluded_rows<const G: usize>(
        &self,
        rows: &[[Ray; PACKET]; G],
        t_max: &[[f32; PACKET]; G],
        active: [u32; G],
    ) -> [u32; G] {
        crate::ray_path!();
        let Some(first) = (0..G * PACKET).find(|&i| active[i / PACKET] & (1 << (i % PACKET)) != 0)
        else {
            return [0; G];
        };
        // Inactive rays repeat an active one, so that they leave the packet's bounds alone.
        let stand_in = rows[first / PACKET][first % PACKET];
        let rows: [[Ray; PACKET]; G] = std::array::from_fn(|g| {
            std::array::from_fn(|r| match active[g] & (1 << r) {
                0 => stand_in,
                _ => rows[g][r],
            })
        });
        let mut blocked = [0; G];
        let mut t: [[f32; PACKET]; G] = std::array::from_fn(|g| {
            std::array::from_fn(|r| match active[g] & (1 << r) {
                0 => f32::NEG_INFINITY,
                _ => t_max[g][r],
            })
        });
        let walked = self.walk_packet(&rows, &mut t, |g, r, _| {
            blocked[g] |= 1 << r;
            Visit::Stop
        });
        if !walked {
            return std::array::from_fn(|g| {
                (0..PACKET)
                    .filter(|&r| {
                        active[g] & (1 << r) != 0 && self.occluded(&rows[g][r], t_max[g][r])
                    })
                    .fold(0, |mask, r| mask | 1 << r)
            });
        }
        blocked
    }

    /// One walk of the tree for `G` rows of rays, calling `on_hit(g, r, hit)` for each triangle
    /// ray `r` of row `g` hits nearer than its `t[g][r]`. `Shrink` lowers that `t`; `Stop` ends
    /// the ray's walk, setting it to -∞ (a ray starting with -∞ never walks). False, having
    /// done nothing, when the rays cannot share a walk (see `Interval::new`).
    #[inline(always)]
    fn walk_packet<const G: usize>(
        &self,
        rows: &[[Ray; PACKET]; G],
        t: &mut [[f32; PACKET]; G],
        on_hit: impl FnMut(usize, usize, TriangleHit) -> Visit,
    ) -> bool {
        let mut lanes = [Lanes::new(&rows[0]); G];
        for (lanes, rays) in lanes.iter_mut().zip(rows).skip(1) {
            *lanes = Lanes::new(rays);
        }
        let Some((interval, octant)) = Interval::new(&lanes).filter(|_| !self.nodes.is_empty())
        else {
            return false;
        };
        let packet = Packet {
            rows,
            lanes: &lanes,
            interval: &interval,
            octant,
        };
        if self.depth <= SHALLOW {
            self.walk_packet_on::<G, { 3 * SHALLOW }>(&packet, t, on_hit);
        } else {
            self.walk_packet_on::<G, { 3 * DEEPEST }>(&packet, t, on_hit);
        }
        true
    }

    /// `walk_packet` of coherent rays, with a stack of `N` entries (three per level).
    #[inline(always)]
    fn walk_packet_on<const G: usize, const N: usize>(
        &self,
        packet: &Packet<G>,
        t: &mut [[f32; PACKET]; G],
        mut on_hit: impl FnMut(usize, usize, TriangleHit) -> Visit,
    ) {
        let Packet {
            rows,
            lanes,
            interval,
            octant,
        } = packet;
        // The root first: a packet missing all its children leaves before the walk's set-up.
        let mut t_far = farthest(t);
        let (entered, near) = interval.enter4(&self.nodes[0], t_far);
        if entered == 0 {
            return;
        }
        let mut stack = [Pending::ROOT; N];
        let mut depth = 0usize;
        let Some(mut current) = next_pending(
            &self.nodes[0],
            0,
            *octant,
            entered,
            near,
            &mut stack,
            &mut depth,
        ) else {
            return;
        };
        let mut prepared = [[watertight(&rows[0][0]); PACKET]; G];
        for (prepared, rays) in prepared.iter_mut().zip(rows.iter()) {
            for (prepared, ray) in prepared.iter_mut().zip(rays) {
                *prepared = watertight(ray);
            }
        }
        loop {
            if current.entry.blocks == 0 {
                let node = current.entry.child;
                let wide = &self.nodes[node as usize];
                let (entered, near) = interval.enter4(wide, t_far);
                let next = next_pending(wide, node, *octant, entered, near, &mut stack, &mut depth);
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
                        let (ray, ready) = (&rows[g][r], &prepared[g][r]);
                        let mut answer = |hit| on_hit(g, r, hit);
                        for block in blocks {
                            let watertight = TriangleTest::Watertight;
                            if self.test_block(
                                ray,
                                ready,
                                block,
                                watertight,
                                &mut t[g][r],
                                &mut answer,
                            ) {
                                t[g][r] = f32::NEG_INFINITY;
                                break;
                            }
                        }
                    }
                }
                t_far = farthest(t);
                if t_far == f32::NEG_INFINITY {
                    return;
                }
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

/// The children of node `wide` (index `node`) some ray of the packet entered (`entered`, at
/// least distances `near`) in the binary tree's order for `octant` (`in_order`, as for single
/// rays), each with its parent and lane for its rays' own box tests.
#[inline(always)]
fn next_pending<const N: usize>(
    wide: &Wide,
    node: u32,
    octant: usize,
    entered: u32,
    near: Vec4,
    stack: &mut [Pending; N],
    depth: &mut usize,
) -> Option<Pending> {
    let near = near.to_array();
    in_order(wide, octant, entered, stack, depth, |k| Pending {
        entry: Entry::child(wide, k, near[k]),
        parent: node,
        lane: k as u32,
    })
}

/// The farthest of the rays' nearest hits, which the packet culls beyond (a finished ray's -∞
/// counts for nothing).
#[inline(always)]
fn farthest<const G: usize>(t: &[[f32; PACKET]; G]) -> f32 {
    t.iter()
        .fold(Vec4::NEG_INFINITY, |far, t| far.max(Vec4::from_array(*t)))
        .max_element()
}

/// A coherent packet: its rays in rows, each row's lanes, the bounds of them all, their octant.
struct Packet<'p, const G: usize> {
    rows: &'p [[Ray; PACKET]; G],
    lanes: &'p [Lanes; G],
    interval: &'p Interval,
    octant: usize,
}

/// Rays per group: one per SIMD lane.
pub const PACKET: usize = 4;

/// A group's four rays' origins and inverse directions, lane k for ray k.
#[derive(Clone, Copy)]
struct Lanes {
    origin: [Vec4; 3],
    inv_dir: [Vec4; 3],
}

impl Lanes {
    #[inline]
    fn new([a, b, c, d]: &[Ray; PACKET]) -> Lanes {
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
    #[inline]
    fn new(groups: &[Lanes]) -> Option<(Interval, usize)> {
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
    /// rays' nearest hits), and the least distance where one enters each: the slab test on the
    /// bounds. A plane's distance `(plane - o) / d` is monotone in `o` and `1 / d`, rounding
    /// too, so the extremes of the four corner products bound every ray's own.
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
