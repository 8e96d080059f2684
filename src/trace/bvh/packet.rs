//! Four coherent rays at once (a 2 × 2 block of pixels): one walk of the tree for all four,
//! each child box tested for the four rays in one SIMD step (the rays' coordinates side by
//! side in a `Vec4`, one lane per ray). Each ray keeps its own nearest hit.
//!
//! The answers are the single-ray walk's, bit for bit: the box arithmetic is the same per
//! lane, the children are taken in the same order (the binary tree's for the rays' octant,
//! which the four must share, else they are traced one by one), and a ray tests a leaf only
//! when it entered the leaf's box and every box above it itself.

use super::traverse::{planes, slab_lanes, Entry, Visit, DEEPEST, FAR_WIDENING, SHALLOW};
use super::wide::{Wide, WIDTH};
use super::Bvh;
use crate::trace::ray::Ray;
use crate::trace::triangle::{Hit, TriangleTest, WatertightRay};
use glam::{Vec3, Vec4};

/// Rays per packet.
pub const PACKET: usize = 4;

/// The four rays' origins and inverse directions, lane k for ray k, and the planes of a box
/// they meet first (they share their direction's signs).
struct Lanes {
    origin: [Vec4; 3],
    inv_dir: [Vec4; 3],
    planes: [[usize; 3]; 2],
}

impl Lanes {
    fn new(rays: &[Ray; PACKET], negative: [bool; 3]) -> Lanes {
        let axis = |f: &dyn Fn(&Ray) -> f32| Vec4::from_array(rays.each_ref().map(f));
        let inv = rays.each_ref().map(|r| Vec3::ONE / r.direction);
        Lanes {
            origin: [
                axis(&|r| r.origin.x),
                axis(&|r| r.origin.y),
                axis(&|r| r.origin.z),
            ],
            inv_dir: [
                Vec4::from_array(inv.map(|i| i.x)),
                Vec4::from_array(inv.map(|i| i.y)),
                Vec4::from_array(inv.map(|i| i.z)),
            ],
            planes: planes(negative),
        }
    }

    /// Which rays enter child `k` of `wide` before their `t_max` (a bit per ray), and where:
    /// the single-ray slab test, lane by lane.
    #[inline(always)]
    fn enter(&self, wide: &Wide, k: usize, t_max: Vec4) -> (u32, Vec4) {
        slab_lanes(
            |p, axis| {
                (Vec4::splat(wide.bounds[p].to_array()[k]) - self.origin[axis]) * self.inv_dir[axis]
            },
            &self.planes,
            t_max,
        )
    }
}

/// A child still to visit by some of the rays: which, and where each enters it.
#[derive(Clone, Copy)]
struct PacketEntry {
    entry: Entry,
    rays: u32,
    near: Vec4,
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
        if !coherent || self.nodes.is_empty() {
            return rays.each_ref().map(|r| self.intersect(r, t_max));
        }
        let root = PacketEntry {
            entry: Entry::ROOT,
            rays: (1 << PACKET) - 1,
            near: Vec4::ZERO,
        };
        if self.depth <= SHALLOW {
            self.intersect4_on(&mut [root; 3 * SHALLOW], rays, t_max)
        } else {
            self.intersect4_on(&mut [root; 3 * DEEPEST], rays, t_max)
        }
    }

    /// `intersect4` of coherent rays, with `stack` (three entries per level).
    #[inline(always)]
    fn intersect4_on<const N: usize>(
        &self,
        stack: &mut [PacketEntry; N],
        rays: &[Ray; PACKET],
        t_max: f32,
    ) -> [Option<Hit>; PACKET] {
        let d0 = rays[0].direction;
        let negative = [d0.x < 0.0, d0.y < 0.0, d0.z < 0.0];
        let octant =
            negative[0] as usize | (negative[1] as usize) << 1 | (negative[2] as usize) << 2;
        let lanes = Lanes::new(rays, negative);
        let prepared = rays.each_ref().map(WatertightRay::new);
        let mut best: [Option<Hit>; PACKET] = [None; PACKET];
        let mut t = [t_max; PACKET];
        let mut depth = 0usize;
        let mut current = stack[0];
        loop {
            if current.entry.blocks == 0 {
                let wide = &self.nodes[current.entry.child as usize];
                let t_vec = Vec4::from_array(t);
                let order = wide.order[octant];
                let mut next: Option<PacketEntry> = None;
                for position in (0..WIDTH).rev() {
                    let k = (order >> (2 * position) & 3) as usize;
                    // A ray follows only paths it entered itself.
                    let (entered, near) = lanes.enter(wide, k, t_vec);
                    let entered = entered & current.rays;
                    if entered != 0 {
                        let child = PacketEntry {
                            entry: Entry::child(wide, k, 0.0),
                            rays: entered,
                            near,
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
                let first = current.entry.child as usize;
                for block in &self.blocks[first..first + current.entry.blocks as usize] {
                    let mut rays_left = current.rays;
                    while rays_left != 0 {
                        let k = rays_left.trailing_zeros() as usize;
                        rays_left &= rays_left - 1;
                        // The single-ray leaf test, so each ray keeps the same nearest hit.
                        let mut nearer = |hit| {
                            best[k] = Some(hit);
                            Visit::Shrink
                        };
                        let watertight = TriangleTest::Watertight;
                        let (ray, ready) = (&rays[k], &prepared[k]);
                        self.test_block(ray, ready, block, watertight, &mut t[k], &mut nearer);
                    }
                }
            }
            // Pop the next child some ray still enters before its nearest hit.
            loop {
                if depth == 0 {
                    return best;
                }
                depth -= 1;
                let e = stack[depth];
                let still = e.near.cmple(Vec4::from_array(t) * FAR_WIDENING).bitmask() & e.rays;
                if still != 0 {
                    current = PacketEntry { rays: still, ..e };
                    break;
                }
            }
        }
    }
}
