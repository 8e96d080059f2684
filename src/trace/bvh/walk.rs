//! The kit every walk of the tree shares, single rays and packets alike: the stack's sizes
//! and its pop, children taken in the binary tree's order, the slab tests (by octant, in four
//! lanes, and for rays parallel to an axis), the leaf step (a ray's watertight set-up and a
//! block's four triangles), and what a hit tells a walk.

use super::wide::{Wide, BLOCK, WIDTH};
use super::{Block, Bvh};
use crate::trace::ray::{Ray, FAR_WIDENING};
use crate::trace::triangle::{intersect_watertight4, TriangleHit, TriangleTest, WatertightRay};
use glam::{Vec3, Vec4};

/// A wide node pushes at most three children, so a walk's stack holds at most three entries
/// per level. Trees at most this many levels deep (every mesh here: the 10⁶-triangle torus
/// has 11) walk with a short stack, which costs less to set up than the deepest tree's (how
/// much: see the performance notes (book/src/performance.md, "What the code's comments measured")).
pub(super) const SHALLOW: usize = 12;
/// The most levels a tree has: one more than the binary tree's depth limit, and a few for
/// leaves too large for one count (split in four until they fit).
pub(super) const DEEPEST: usize = MAX_DEPTH + 8;
/// The build makes nodes deeper than this leaves, which bounds the traversal's stack (`DEEPEST`).
pub(super) const MAX_DEPTH: usize = 60;

/// The next entry of a walk's `stack` (below `depth`) whose box the ray enters (at `near(e)`)
/// in front of the nearest hit so far (`t_max`); the ones behind it are dropped. None when
/// none is left.
#[inline(always)]
pub(super) fn pop_in_front<T: Copy, const N: usize>(
    stack: &[T; N],
    depth: &mut usize,
    t_max: f32,
    near: impl Fn(&T) -> f32,
) -> Option<T> {
    crate::ray_path!();
    while *depth > 0 {
        *depth -= 1;
        if near(&stack[*depth]) <= t_max * FAR_WIDENING {
            return Some(stack[*depth]);
        }
    }
    None
}

// ANCHOR: in_order
/// `make(k)` for each lane `k` of `wide` set in `entered`, in the binary tree's order for
/// `octant`: the first returned, the rest pushed on `stack`, the last deepest. Single rays and
/// packets take children through this one loop.
///
/// Branches on the entered bits choose the lanes, which come from the node's order: the next
/// node's address does not wait for the slab test (computing it from the bits was slower: see
/// the performance notes (book/src/performance.md, "What the code's comments measured")).
#[inline(always)]
pub(super) fn in_order<T, const N: usize>(
    wide: &Wide,
    octant: usize,
    entered: u32,
    stack: &mut [T; N],
    depth: &mut usize,
    make: impl Fn(usize) -> T,
) -> Option<T> {
    crate::ray_path!();
    let order = wide.order[octant];
    let mut next = None;
    for position in (0..WIDTH).rev() {
        let k = (order >> (2 * position) & 3) as usize;
        if entered & (1 << k) != 0 {
            if let Some(later) = next.replace(k) {
                stack[*depth] = make(later);
                *depth += 1;
            }
        }
    }
    next.map(make)
}
// ANCHOR_END: in_order

/// A child still to visit: an interior node (`blocks` 0) or a leaf's blocks, and where the
/// ray enters its box.
#[derive(Clone, Copy)]
pub(super) struct Entry {
    pub child: u32,
    pub blocks: u16,
    pub near: f32,
}

impl Entry {
    pub const ROOT: Entry = Entry {
        child: 0,
        blocks: 0,
        near: 0.0,
    };
    #[inline(always)]
    pub fn child(wide: &Wide, k: usize, near: f32) -> Entry {
        crate::ray_path!();
        Entry {
            child: wide.child[k],
            blocks: wide.blocks[k],
            near,
        }
    }
}

/// A ray's slab tests against a node's four child boxes at once. Its direction's signs say,
/// per axis, which plane of a box the ray meets first (`near_plane`), so each box costs six
/// multiply-subtracts and a few min/max, with no per-box comparison of planes.
pub(super) struct Slabs<'r> {
    pub ray: &'r Ray,
    origin: [Vec4; 3],
    inv_dir: [Vec4; 3],
    /// The near and far planes per axis (`planes`).
    planes: [[usize; 3]; 2],
    /// Bit k set: direction component k is negative.
    pub octant: usize,
    /// A ray with a zero direction component (axis-aligned, common in tests) would make
    /// 0 × ∞ = NaN on a slab plane through its origin; it takes an exact scalar path.
    axis_parallel: bool,
}

impl<'r> Slabs<'r> {
    #[inline(always)]
    pub(super) fn new(ray: &'r Ray) -> Slabs<'r> {
        crate::ray_path!();
        let (o, d) = (ray.origin, ray.direction);
        let inv = Vec3::ONE / d;
        let negative = [d.x < 0.0, d.y < 0.0, d.z < 0.0];
        Slabs {
            ray,
            origin: [o.x, o.y, o.z].map(Vec4::splat),
            inv_dir: [inv.x, inv.y, inv.z].map(Vec4::splat),
            planes: planes(negative),
            octant: octant(negative),
            axis_parallel: d.cmpeq(Vec3::ZERO).any(),
        }
    }

    /// Which of `wide`'s children the ray enters before `t_max` (a bit per child), and the
    /// distance where it enters each.
    #[inline(always)]
    pub(super) fn enter4(&self, wide: &Wide, t_max: f32) -> (u32, [f32; WIDTH]) {
        crate::ray_path!();
        if self.axis_parallel {
            return enter4_axis_parallel(wide, self.ray, t_max);
        }
        let b = &wide.bounds;
        let (entered, near) = slab_lanes(
            |p, k| (b[p] - self.origin[k]) * self.inv_dir[k],
            &self.planes,
            Vec4::splat(t_max),
        );
        (entered, near.to_array())
    }
}

/// `planes` for the direction signs of `octant` (bit k set: component k negative), for
/// walks compiled once per octant.
pub(super) const fn octant_planes(octant: usize) -> [[usize; 3]; 2] {
    let mut planes = [[0; 3]; 2];
    let mut k = 0;
    while k < 3 {
        let negative = octant >> k & 1 == 1;
        planes[0][k] = if negative { 3 + k } else { k };
        planes[1][k] = if negative { k } else { 3 + k };
        k += 1;
    }
    planes
}

/// Per axis, the index in `Wide::bounds` of the plane a ray with these direction signs meets
/// first (min, or max when the direction is negative), and of the other.
#[inline]
pub(super) fn planes(negative: [bool; 3]) -> [[usize; 3]; 2] {
    crate::ray_path!();
    octant_planes(octant(negative))
}

/// The octant of a direction with these signs per axis: bit k set when component k is
/// negative.
#[inline]
pub(super) fn octant(negative: [bool; 3]) -> usize {
    crate::ray_path!();
    negative[0] as usize | (negative[1] as usize) << 1 | (negative[2] as usize) << 2
}

/// The slab test in four lanes (four boxes for a ray, or a box for four rays): `distance(p,
/// k)` is each lane's distance to plane `p` of `Wide::bounds` on axis `k`, `planes` the near
/// and far ones. A bit per lane that enters before `t_max`, and where each enters; the same
/// arithmetic however the lanes are filled, so single rays and packets agree bit for bit.
#[inline(always)]
pub(super) fn slab_lanes(
    distance: impl Fn(usize, usize) -> Vec4,
    [near_plane, far_plane]: &[[usize; 3]; 2],
    t_max: Vec4,
) -> (u32, Vec4) {
    crate::ray_path!();
    let near = distance(near_plane[0], 0)
        .max(distance(near_plane[1], 1))
        .max(distance(near_plane[2], 2))
        .max(Vec4::ZERO);
    let far = distance(far_plane[0], 0)
        .min(distance(far_plane[1], 1))
        .min(distance(far_plane[2], 2))
        .min(t_max);
    (near.cmple(far * FAR_WIDENING).bitmask(), near)
}

/// `Slabs::enter4` for a ray parallel to an axis, out of line: rare, and it would crowd the
/// common walk's registers.
#[cold]
#[inline(never)]
fn enter4_axis_parallel(wide: &Wide, ray: &Ray, t_max: f32) -> (u32, [f32; WIDTH]) {
    let mut near = [0.0; WIDTH];
    let mut mask = 0;
    for (k, near) in near.iter_mut().enumerate() {
        let (lo, hi) = wide.child_bounds(k);
        if let Some(t) = slab_axis_parallel(lo, hi, ray, t_max) {
            *near = t;
            mask |= 1 << k;
        }
    }
    (mask, near)
}

/// The slab test for a ray parallel to an axis: on that axis the ray is inside the slab for
/// every t (if its origin is between the planes, boundaries included) or for none.
fn slab_axis_parallel(lo: [f32; 3], hi: [f32; 3], ray: &Ray, t_max: f32) -> Option<f32> {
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

pub(super) enum Visit {
    Stop,
    Shrink,
    Continue,
}

/// What a walk looks for, the same in the four- and eight-wide walks: each hit it is told of
/// (`visit`) says how the walk goes on, and `answer` is what it found. Both queries pass over
/// the triangle `skip` (a ray's own, for the acne oracle; `u32::MAX` skips none).
pub(super) trait Query {
    type Answer;
    fn visit(&mut self, hit: TriangleHit) -> Visit;
    fn answer(self) -> Self::Answer;
}

/// The nearest hit: every hit shrinks the ray.
pub(super) struct NearestHit {
    pub skip: u32,
    pub best: Option<TriangleHit>,
}

impl Query for NearestHit {
    type Answer = Option<TriangleHit>;
    #[inline(always)]
    fn visit(&mut self, hit: TriangleHit) -> Visit {
        crate::ray_path!();
        if hit.triangle == self.skip {
            return Visit::Continue;
        }
        self.best = Some(hit);
        Visit::Shrink
    }
    #[inline(always)]
    fn answer(self) -> Option<TriangleHit> {
        crate::ray_path!();
        self.best
    }
}

/// Any hit at all: the first one stops the walk.
pub(super) struct AnyHit {
    pub skip: u32,
    pub found: bool,
}

impl Query for AnyHit {
    type Answer = bool;
    #[inline(always)]
    fn visit(&mut self, hit: TriangleHit) -> Visit {
        crate::ray_path!();
        if hit.triangle == self.skip {
            return Visit::Continue;
        }
        self.found = true;
        Visit::Stop
    }
    #[inline(always)]
    fn answer(self) -> bool {
        crate::ray_path!();
        self.found
    }
}

/// A ray set up for the watertight triangle test, once per walk: the leaf step's first half
/// (`Bvh::test_block` the second), kept here so that every walk reaches the triangles the same
/// way.
#[inline(always)]
pub(super) fn watertight(ray: &Ray) -> WatertightRay {
    crate::ray_path!();
    WatertightRay::new(ray)
}

impl Bvh {
    /// `test_block` for each of the blocks in `blocks`, in order; true when `on_hit` says stop.
    #[inline(always)]
    pub(super) fn test_blocks(
        &self,
        ray: &Ray,
        prepared: &WatertightRay,
        blocks: std::ops::Range<usize>,
        test: TriangleTest,
        t_max: &mut f32,
        on_hit: &mut impl FnMut(TriangleHit) -> Visit,
    ) -> bool {
        crate::ray_path!();
        for block in &self.blocks[blocks] {
            if self.test_block(ray, prepared, block, test, t_max, on_hit) {
                return true;
            }
        }
        false
    }

    /// Tests a block's triangles in slot order, calling `on_hit` for each hit nearer than
    /// `t_max` (which it may shrink); true when `on_hit` says stop.
    #[inline(always)]
    pub(super) fn test_block(
        &self,
        ray: &Ray,
        prepared: &WatertightRay,
        block: &Block,
        test: TriangleTest,
        t_max: &mut f32,
        on_hit: &mut impl FnMut(TriangleHit) -> Visit,
    ) -> bool {
        crate::ray_path!();
        let mut answer = |hit: TriangleHit, t_max: &mut f32| match on_hit(hit) {
            Visit::Stop => true,
            Visit::Shrink => {
                *t_max = hit.t;
                false
            }
            Visit::Continue => false,
        };
        if test == TriangleTest::Watertight {
            let hits = intersect_watertight4(prepared, &block.corners, *t_max);
            let mut mask = hits.mask;
            while mask != 0 {
                let lane = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                // An earlier lane's hit may be nearer: the scalar test's `t < t_max`.
                let t = hits.t[lane];
                if t < *t_max {
                    let b = &hits.barycentric;
                    let hit = TriangleHit {
                        triangle: block.ids[lane],
                        t,
                        barycentric: [b[0][lane], b[1][lane], b[2][lane]],
                    };
                    if answer(hit, t_max) {
                        return true;
                    }
                }
            }
            return false;
        }
        for lane in (0..BLOCK).filter(|&lane| block.ids[lane] != u32::MAX) {
            let (id, corners) = (block.ids[lane], block.corners(lane));
            if let Some(hit) = test.intersect(ray, prepared, id, corners, *t_max) {
                if answer(hit, t_max) {
                    return true;
                }
            }
        }
        false
    }
}
