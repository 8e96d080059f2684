//! Single rays on the four-wide tree: a ray walks it in the binary tree's order with a small
//! stack, and every query (nearest hit, any hit, hits counted) is one walk with a different
//! answer to each hit. Where the CPU has AVX2, the queries hand single rays to the eight-wide
//! walk (`walk8.rs`) instead.

use super::walk::{
    in_order, pop_in_front, watertight, AnyHit, Entry, NearestHit, Query, Slabs, Visit, DEEPEST,
    SHALLOW,
};
use super::wide::{Wide, WIDTH};
use super::Bvh;
use crate::trace::ray::Ray;
use crate::trace::triangle::{TriangleHit, TriangleTest};
use glam::Vec3;

/// No triangle has this id: `skip` for traversals that skip none.
const NO_TRIANGLE: u32 = u32::MAX;

impl Bvh {
    /// The nearest hit with `t < t_max`, using the watertight test.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<TriangleHit> {
        crate::ray_path!();
        self.intersect_with(ray, t_max, TriangleTest::Watertight)
    }

    /// The nearest hit with `t < t_max`, using the given triangle test.
    pub fn intersect_with(&self, ray: &Ray, t_max: f32, test: TriangleTest) -> Option<TriangleHit> {
        crate::ray_path!();
        self.nearest(ray, t_max, test, NO_TRIANGLE)
    }

    /// Whether anything blocks the ray before `t_max` (shadow rays).
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        crate::ray_path!();
        self.any_hit(ray, t_max, NO_TRIANGLE)
    }

    /// The nearest hit on any triangle but `skip`: chapter 6's acne oracle (a ray leaving a
    /// flat triangle cannot truly meet it again).
    pub fn intersect_excluding(&self, ray: &Ray, t_max: f32, skip: u32) -> Option<TriangleHit> {
        crate::ray_path!();
        self.nearest(ray, t_max, TriangleTest::Watertight, skip)
    }

    /// Whether any triangle but `skip` blocks the ray before `t_max` (see `intersect_excluding`).
    pub fn occluded_excluding(&self, ray: &Ray, t_max: f32, skip: u32) -> bool {
        crate::ray_path!();
        self.any_hit(ray, t_max, skip)
    }

    #[inline(always)]
    fn nearest(&self, ray: &Ray, t_max: f32, test: TriangleTest, skip: u32) -> Option<TriangleHit> {
        let [ox, oy, oz, dx, dy, dz] = origin_and_direction(ray);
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
    ) -> Option<TriangleHit> {
        #[cfg(target_arch = "x86_64")]
        if let Some(v3) = self.eight_wide(Vec3::new(dx, dy, dz)) {
            return self.nearest8(v3, [ox, oy, oz, dx, dy, dz], t_max, test, skip);
        }
        let ray = &Ray::new(Vec3::new(ox, oy, oz), Vec3::new(dx, dy, dz));
        let mut query = NearestHit { skip, best: None };
        self.walk4(ray, &mut { t_max }, test, |hit| query.visit(hit));
        query.answer()
    }

    #[inline(always)]
    fn any_hit(&self, ray: &Ray, t_max: f32, skip: u32) -> bool {
        let [ox, oy, oz, dx, dy, dz] = origin_and_direction(ray);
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
        let mut query = AnyHit { skip, found: false };
        let test = TriangleTest::Watertight;
        self.walk4(ray, &mut { t_max }, test, |hit| query.visit(hit));
        query.answer()
    }

    /// How many triangles the ray crosses (all of them, not just the nearest): for
    /// inside/outside parity tests.
    pub fn count_hits(&self, ray: &Ray) -> usize {
        crate::ray_path!();
        let mut n = 0;
        let mut t_max = f32::INFINITY;
        self.walk4(ray, &mut t_max, TriangleTest::Watertight, |_| {
            n += 1;
            Visit::Continue
        });
        n
    }

    /// How many nodes (interior and leaf) the nearest-hit walk of `ray` visits: the tree's
    /// quality as a ray sees it.
    pub fn nodes_visited(&self, ray: &Ray) -> usize {
        crate::ray_path!();
        let mut t_max = f32::INFINITY;
        let mut visited = 0;
        self.walk4_counted(
            ray,
            &mut t_max,
            TriangleTest::Watertight,
            &mut visited,
            |_| Visit::Shrink,
        );
        visited
    }

    /// How many eight-wide nodes and leaves the nearest-hit walk of `ray` enters, when single
    /// rays take the eight-wide walk (`walk8.rs`); None when they take the four-wide one,
    /// whose visits `nodes_visited` counts.
    pub fn eight_wide_nodes_visited(&self, ray: &Ray) -> Option<usize> {
        crate::ray_path!();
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
    fn walk4(
        &self,
        ray: &Ray,
        t_max: &mut f32,
        test: TriangleTest,
        on_hit: impl FnMut(TriangleHit) -> Visit,
    ) {
        // Counting visits costs nothing measurable: one add per node, on a register.
        self.walk4_counted(ray, t_max, test, &mut 0, on_hit);
    }

    /// `walk4`, adding the number of nodes and leaves it enters to `visited`.
    #[inline]
    fn walk4_counted(
        &self,
        ray: &Ray,
        t_max: &mut f32,
        test: TriangleTest,
        visited: &mut usize,
        on_hit: impl FnMut(TriangleHit) -> Visit,
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let slabs = Slabs::new(ray);
        if self.depth <= SHALLOW {
            self.walk4_on::<{ 3 * SHALLOW }>(&slabs, t_max, test, visited, on_hit);
        } else {
            self.walk4_on::<{ 3 * DEEPEST }>(&slabs, t_max, test, visited, on_hit);
        }
    }

    /// `walk4_counted` for the ray of `slabs`, with a stack of `N` entries (at least three per level)
    /// for the children to come.
    #[inline(always)]
    fn walk4_on<const N: usize>(
        &self,
        slabs: &Slabs,
        t_max: &mut f32,
        test: TriangleTest,
        visited: &mut usize,
        mut on_hit: impl FnMut(TriangleHit) -> Visit,
    ) {
        // The root first: a ray that misses all its children (many of a camera's rays)
        // leaves before the walk's set-up, its stack and its triangle-test data.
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
        let prepared = watertight(ray);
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
}

/// A ray's origin and direction as six numbers, for the walk's entry points to take as six
/// arguments, which arrive in registers. Given a `&Ray` its caller had just built, the walk
/// read it back with 8-byte loads that straddled the caller's stores; a load the store buffer
/// cannot forward waits until the stores reach the cache. `nearest_of` and `any_hit_of`
/// repeat the six parameters, as one generic entry taking the query as a closure was slower
/// (both measured: see the performance notes (book/src/performance.md, "What the code's comments measured")).
#[inline(always)]
fn origin_and_direction(ray: &Ray) -> [f32; 6] {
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
