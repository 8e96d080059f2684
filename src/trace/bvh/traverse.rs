//! Traversal: a ray walks the four-wide tree in the binary tree's order with a small stack, and every query
//! (nearest hit, any hit, hits counted) is one walk with a different answer to each hit.

use super::wide::{Wide, BLOCK, WIDTH};
use super::{Block, Bvh};
use crate::trace::float::FAR_WIDENING;
use crate::trace::ray::Ray;
use crate::trace::triangle::{intersect_watertight4, Hit, TriangleTest, WatertightRay};
use glam::{Vec3, Vec4};

/// A wide node pushes at most three children, so a walk's stack holds at most three entries
/// per level. Trees at most this many levels deep (every mesh here: the 10⁶-triangle torus
/// has 11) walk with a short stack, which costs less to set up than the deepest tree's.
/// Twelve rather than sixteen levels (432 bytes to clear rather than 576): single rays 2-3%
/// faster at 4k, 100k and 10⁶ triangles.
pub(super) const SHALLOW: usize = 12;
/// The most levels a tree has: one more than the binary tree's depth limit, and a few for
/// leaves too large for one count (split in four until they fit).
pub(super) const DEEPEST: usize = super::build::MAX_DEPTH + 8;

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

    #[inline(always)]
    fn nearest(&self, ray: &Ray, t_max: f32, test: TriangleTest, skip: u32) -> Option<Hit> {
        let [ox, oy, oz, dx, dy, dz] = numbers(ray);
        self.nearest_of(ox, oy, oz, dx, dy, dz, t_max, test, skip)
    }

    /// `nearest` for the ray of these six numbers (see `numbers`).
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn nearest_of(
        &self,
        ox: f32,
        oy: f32,
        oz: f32,
        dx: f32,
        dy: f32,
        dz: f32,
        t_max: f32,
        test: TriangleTest,
        skip: u32,
    ) -> Option<Hit> {
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = self.eight_wide(Vec3::new(dx, dy, dz)) {
            return self.nearest8(v3, [ox, oy, oz, dx, dy, dz], t_max, test, skip);
        }
        let ray = &Ray::new(Vec3::new(ox, oy, oz), Vec3::new(dx, dy, dz));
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

    #[inline(always)]
    fn any_hit(&self, ray: &Ray, t_max: f32, skip: u32) -> bool {
        let [ox, oy, oz, dx, dy, dz] = numbers(ray);
        self.any_hit_of(ox, oy, oz, dx, dy, dz, t_max, skip)
    }

    /// `any_hit` for the ray of these six numbers (see `numbers`).
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn any_hit_of(
        &self,
        ox: f32,
        oy: f32,
        oz: f32,
        dx: f32,
        dy: f32,
        dz: f32,
        t_max: f32,
        skip: u32,
    ) -> bool {
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = self.eight_wide(Vec3::new(dx, dy, dz)) {
            return self.any_hit8(v3, [ox, oy, oz, dx, dy, dz], t_max, skip);
        }
        let ray = &Ray::new(Vec3::new(ox, oy, oz), Vec3::new(dx, dy, dz));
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

    /// How many eight-wide nodes and leaves the nearest-hit walk of `ray` enters, when single
    /// rays take the eight-wide walk (`traverse8.rs`); None when they take the four-wide one,
    /// whose visits `nodes_visited` counts.
    pub fn eight_wide_nodes_visited(&self, ray: &Ray) -> Option<usize> {
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = self.eight_wide(ray.direction) {
            return Some(self.visits8(v3, ray));
        }
        let _ = ray;
        None
    }

    /// Visits every leaf the ray reaches before `t_max`, nearer child first, and calls `on_hit`
    /// for each triangle hit; its answer says whether to stop, shrink `t_max` to the hit, or go on.
    /// Cost per node: four boxes in one SIMD slab test (see `Slabs`); per leaf block, four
    /// triangles in one SIMD watertight test.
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

    /// `traverse`, adding the number of nodes and leaves it enters to `visited`.
    #[inline]
    fn walk(
        &self,
        ray: &Ray,
        t_max: &mut f32,
        test: TriangleTest,
        visited: &mut usize,
        on_hit: impl FnMut(Hit) -> Visit,
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let slabs = Slabs::new(ray);
        if self.depth <= SHALLOW {
            self.walk_on::<{ 3 * SHALLOW }>(&slabs, t_max, test, visited, on_hit);
        } else {
            self.walk_on::<{ 3 * DEEPEST }>(&slabs, t_max, test, visited, on_hit);
        }
    }

    /// `walk` for the ray of `slabs`, with a stack of `N` entries (at least three per level)
    /// for the children to come.
    #[inline(always)]
    fn walk_on<const N: usize>(
        &self,
        slabs: &Slabs,
        t_max: &mut f32,
        test: TriangleTest,
        visited: &mut usize,
        mut on_hit: impl FnMut(Hit) -> Visit,
    ) {
        // The root first: a ray that misses all its children (28% of the bench torus's
        // primary rays) leaves before the walk's set-up, its stack and its triangle-test
        // data. That halves such a ray's time.
        let root = &self.nodes[0];
        let (entered, near) = slabs.enter4(root, *t_max);
        *visited += 1;
        if entered == 0 {
            return;
        }
        let mut stack = [Entry::ROOT; N];
        // Children still to visit, with their entry distance: skipped once a hit is nearer.
        let mut depth = 0usize;
        let Some(mut current) =
            next_child(root, slabs.octant, entered, &near, &mut stack, &mut depth)
        else {
            return;
        };
        let ray = slabs.ray;
        let prepared = WatertightRay::new(ray);
        loop {
            *visited += 1;
            if current.blocks == 0 {
                let wide = &self.nodes[current.child as usize];
                let (entered, near) = slabs.enter4(wide, *t_max);
                let next = next_child(wide, slabs.octant, entered, &near, &mut stack, &mut depth);
                if let Some(next) = next {
                    current = next;
                    continue;
                }
            } else {
                let first = current.child as usize;
                let blocks = first..first + current.blocks as usize;
                if self.test_blocks(ray, &prepared, blocks, test, t_max, &mut on_hit) {
                    return;
                }
            }
            match pop_in_front(&stack, &mut depth, *t_max, |e| e.near) {
                Some(next) => current = next,
                None => return,
            }
        }
    }

    /// `test_block` for each of the blocks in `blocks`, in order; true when `on_hit` says stop.
    #[inline(always)]
    pub(super) fn test_blocks(
        &self,
        ray: &Ray,
        prepared: &WatertightRay,
        blocks: std::ops::Range<usize>,
        test: TriangleTest,
        t_max: &mut f32,
        on_hit: &mut impl FnMut(Hit) -> Visit,
    ) -> bool {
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
        on_hit: &mut impl FnMut(Hit) -> Visit,
    ) -> bool {
        let mut answer = |hit: Hit, t_max: &mut f32| match on_hit(hit) {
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
                    let hit = Hit {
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
    while *depth > 0 {
        *depth -= 1;
        if near(&stack[*depth]) <= t_max * FAR_WIDENING {
            return Some(stack[*depth]);
        }
    }
    None
}

/// A ray's origin and direction as six numbers, for the walk's entry points to take as six
/// arguments, which arrive in registers. Given a `&Ray` its caller had just built, the walk
/// read it back with 8-byte loads that straddled the caller's stores; a load the store buffer
/// cannot forward waits until the stores reach the cache (3-4% of a primary ray at 4k).
/// `nearest_of` and `any_hit_of` repeat the six parameters: one generic out-of-line entry
/// taking the query as a closure ran 1-3% slower at 10⁶ triangles.
#[inline(always)]
fn numbers(ray: &Ray) -> [f32; 6] {
    let (o, d) = (ray.origin, ray.direction);
    [o.x, o.y, o.z, d.x, d.y, d.z]
}

/// The children of `wide` the ray entered (`entered`, at distances `near`) in the binary
/// tree's order for `octant`: the first returned, the rest pushed on `stack`, the last deepest.
/// None when it entered none.
#[inline(always)]
fn next_child<const N: usize>(
    wide: &Wide,
    octant: usize,
    entered: u32,
    near: &[f32; WIDTH],
    stack: &mut [Entry; N],
    depth: &mut usize,
) -> Option<Entry> {
    in_order(wide, octant, entered, stack, depth, |k| {
        Entry::child(wide, k, near[k])
    })
}

/// `make(k)` for each lane `k` of `wide` set in `entered`, in the binary tree's order for
/// `octant`: the first returned, the rest pushed on `stack`, the last deepest. Single rays and
/// packets take children through this one loop.
///
/// Branches on the entered bits choose the lanes, which come from the node's order: the next
/// node's address does not wait for the slab test (computing it from the bits, by a table or a
/// bit scan, measured up to a third slower).
#[inline(always)]
pub(super) fn in_order<T, const N: usize>(
    wide: &Wide,
    octant: usize,
    entered: u32,
    stack: &mut [T; N],
    depth: &mut usize,
    make: impl Fn(usize) -> T,
) -> Option<T> {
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
pub(super) fn planes(negative: [bool; 3]) -> [[usize; 3]; 2] {
    octant_planes(octant(negative))
}

/// The octant of a direction with these signs per axis: bit k set when component k is
/// negative.
pub(super) fn octant(negative: [bool; 3]) -> usize {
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
