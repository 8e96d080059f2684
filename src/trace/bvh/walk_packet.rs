//! Coherent rays walk the tree together, in groups of four side by side in SIMD lanes: a
//! 2 × 2 block of samples (`intersect4`), a 4 × 4 tile of pixels (`intersect16`, and
//! `intersect_rows` for any number of groups), or the shadow rays from a tile's hits toward
//! one light (`occluded_rows`, where a blocked ray leaves the walk).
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

pub use super::packet_lanes::PACKET;
use super::packet_lanes::{Interval, Lanes};
use super::walk::{in_order, Entry, Visit, DEEPEST, SHALLOW};
use super::wide::Wide;
use super::Bvh;
use crate::trace::float::FAR_WIDENING;
use crate::trace::ray::Ray;
use crate::trace::triangle::{TriangleHit, TriangleTest, WatertightRay};
use glam::Vec4;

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
    pub fn intersect4(&self, rays: &[Ray; PACKET], t_max: f32) -> [Option<TriangleHit>; PACKET] {
        crate::ray_path!();
        let [hits] = self.intersect_rows(std::array::from_ref(rays), t_max);
        hits
    }

    /// `intersect4` for a 4 × 4 tile of rays, row by row: one walk for sixteen rays.
    pub fn intersect16(
        &self,
        rows: &[[Ray; PACKET]; PACKET],
        t_max: f32,
    ) -> [[Option<TriangleHit>; PACKET]; PACKET] {
        crate::ray_path!();
        self.intersect_rows(rows, t_max)
    }

    /// `intersect4` for `G` rows of four rays: one walk for them all.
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

    /// For `G` rows of four rays, whether anything blocks ray `r` of row `g` before
    /// `t_max[g][r]` (bit `r` of answer `g`), the same as calls of `occluded`: shadow rays
    /// from a tile's hits toward one light. Only the rays in `active` (a bit per ray) are
    /// traced; the others answer false.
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

    /// One walk of the tree for `G` rows of rays, calling `on_hit(g, r, hit)` for each
    /// triangle ray `r` of row `g` hits nearer than its `t[g][r]`. A `Shrink` answer lowers
    /// that `t`; a `Stop` answer ends the ray's walk and sets it to -∞ (as a ray that starts
    /// with -∞ never walks). False, having done nothing, when the rays cannot share a walk
    /// (see `Interval::new`).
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
        // The root first: a packet that misses all its children leaves before the walk's
        // set-up (as a single ray does, see `Bvh::walk4_on`).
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
        let mut prepared = [[WatertightRay::new(&rows[0][0]); PACKET]; G];
        for (prepared, rays) in prepared.iter_mut().zip(rows.iter()) {
            for (prepared, ray) in prepared.iter_mut().zip(rays) {
                *prepared = WatertightRay::new(ray);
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

/// The farthest of the rays' nearest hits: a packet culls nothing nearer. A ray whose walk is
/// over has t = -∞, so it enters no box and counts for nothing here.
#[inline(always)]
fn farthest<const G: usize>(t: &[[f32; PACKET]; G]) -> f32 {
    t.iter()
        .fold(Vec4::NEG_INFINITY, |far, t| far.max(Vec4::from_array(*t)))
        .max_element()
}

/// A coherent packet: its rays in rows, each row's lanes, the bounds of them all, and
/// their octant.
struct Packet<'p, const G: usize> {
    rows: &'p [[Ray; PACKET]; G],
    lanes: &'p [Lanes; G],
    interval: &'p Interval,
    octant: usize,
}
