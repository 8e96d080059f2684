//! Single rays where the CPU has AVX2: the walk of the eight-wide tree ([`Wide8`]), a node's
//! eight boxes in one AVX step. `pulp` checks the CPU once and runs this code compiled for
//! AVX2 behind a safe call, so the tracer has no `unsafe` (the allocator, `pages.rs`, alone
//! has); without AVX2, and for rays parallel to an axis, the four-wide walk (`walk4.rs`) answers instead. Both take
//! children in the binary tree's order and test the same blocks, so they find the same hit,
//! bit for bit.
//!
//! The eight-wide tree is shallower than the four-wide one; what makes its walk the faster
//! (children ordered by permutes, short stack entries, one copy of the walk per octant) was
//! measured step by step: see the performance notes (book/src/performance.md, "What the code's comments measured").

use super::walk::{
    octant, octant_planes, pop_in_front, watertight, AnyHit, NearestHit, Query, Visit,
};
use super::wide::{Wide8, DEEPEST8, INDEX_BITS, WIDTH8};
use super::Bvh;
use crate::trace::ray::{Ray, FAR_WIDENING};
use crate::trace::triangle::{TriangleHit, TriangleTest};
use core::arch::x86_64::{__m256, __m256i, _CMP_LE_OQ};
use glam::Vec3;
use pulp::x86::V3;

/// A node pushes at most seven children: seven entries per level, eight bytes each, so the
/// stack a ray clears stays under 512 bytes, past which clearing it costs (measured: see
/// the performance notes (book/src/performance.md, "What the code's comments measured")).
const STACK8: usize = 7 * DEEPEST8;

/// A child still to visit: its code (`Wide8::code`) and where the ray enters its box.
#[derive(Clone, Copy)]
struct Entry8 {
    code: u32,
    near: f32,
}

/// The ray's origin and reciprocal direction, eight lanes each.
struct Slabs8 {
    origin: [__m256; 3],
    inv_dir: [__m256; 3],
}

/// Whether this CPU runs the eight-wide walk: the build makes the eight-wide tree only then.
pub(super) fn available() -> bool {
    crate::ray_path!();
    V3::try_new().is_some()
}

impl Bvh {
    /// The AVX2 token when the tree has an eight-wide form, the CPU has AVX2 and the ray no
    /// zero direction component.
    #[inline(always)]
    pub(super) fn eight_wide(&self, direction: Vec3) -> Option<V3> {
        crate::ray_path!();
        if self.nodes8.is_empty() || direction.cmpeq(Vec3::ZERO).any() {
            return None;
        }
        V3::try_new()
    }

    /// `nearest_of` on the eight-wide tree.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub(super) fn nearest8(
        &self,
        v3: V3,
        [ox, oy, oz, dx, dy, dz]: [f32; 6],
        t_max: f32,
        test: TriangleTest,
        skip: u32,
    ) -> Option<TriangleHit> {
        crate::ray_path!();
        v3.vectorize(Nearest8 {
            walk: Walk8::new(self, v3, [ox, oy, oz, dx, dy, dz], t_max, skip),
            test,
        })
    }

    /// `any_hit_of` on the eight-wide tree.
    #[inline(always)]
    pub(super) fn any_hit8(&self, v3: V3, numbers: [f32; 6], t_max: f32, skip: u32) -> bool {
        crate::ray_path!();
        v3.vectorize(AnyHit8(Walk8::new(self, v3, numbers, t_max, skip)))
    }

    /// How many eight-wide nodes and leaves the nearest-hit walk of `ray` enters.
    pub(super) fn visits8(&self, v3: V3, ray: &Ray) -> usize {
        crate::ray_path!();
        let (o, d) = (ray.origin, ray.direction);
        let walk = Walk8::new(self, v3, [o.x, o.y, o.z, d.x, d.y, d.z], f32::INFINITY, 0);
        v3.vectorize(Visits8(walk))
    }
}

/// What every query hands the AVX2 code: the tree, the token, and the ray's numbers, two
/// f32 bit patterns to a word. `pulp` passes its argument in machine words; f32 fields would
/// be written one by one and read back by loads straddling them, which the store buffer
/// cannot forward (the stall that `origin_and_direction` in `walk4.rs` avoids).
struct Walk8<'a> {
    bvh: &'a Bvh,
    v3: V3,
    words: [u64; 4],
}

impl<'a> Walk8<'a> {
    #[inline(always)]
    fn new(bvh: &'a Bvh, v3: V3, n: [f32; 6], t_max: f32, skip: u32) -> Walk8<'a> {
        let pack = |a: f32, b: f32| a.to_bits() as u64 | (b.to_bits() as u64) << 32;
        Walk8 {
            bvh,
            v3,
            words: [
                pack(n[0], n[1]),
                pack(n[2], n[3]),
                pack(n[4], n[5]),
                pack(t_max, f32::from_bits(skip)),
            ],
        }
    }

    /// The ray, its `t_max` and the triangle to skip.
    #[inline(always)]
    fn unpack(&self) -> (Ray, f32, u32) {
        let lo = |w: u64| f32::from_bits(w as u32);
        let hi = |w: u64| f32::from_bits((w >> 32) as u32);
        let w = self.words;
        let ray = Ray {
            origin: Vec3::new(lo(w[0]), hi(w[0]), lo(w[1])),
            direction: Vec3::new(hi(w[1]), lo(w[2]), hi(w[2])),
        };
        (ray, lo(w[3]), hi(w[3]).to_bits())
    }

    /// The walk, in the copy for the ray's octant.
    #[inline(always)]
    fn run(
        &self,
        ray: &Ray,
        t_max: &mut f32,
        test: TriangleTest,
        visited: &mut usize,
        on_hit: impl FnMut(TriangleHit) -> Visit,
    ) {
        let (bvh, v3) = (self.bvh, self.v3);
        let d = ray.direction;
        match octant([d.x < 0.0, d.y < 0.0, d.z < 0.0]) {
            0 => bvh.walk8::<0>(v3, ray, t_max, test, visited, on_hit),
            1 => bvh.walk8::<1>(v3, ray, t_max, test, visited, on_hit),
            2 => bvh.walk8::<2>(v3, ray, t_max, test, visited, on_hit),
            3 => bvh.walk8::<3>(v3, ray, t_max, test, visited, on_hit),
            4 => bvh.walk8::<4>(v3, ray, t_max, test, visited, on_hit),
            5 => bvh.walk8::<5>(v3, ray, t_max, test, visited, on_hit),
            6 => bvh.walk8::<6>(v3, ray, t_max, test, visited, on_hit),
            _ => bvh.walk8::<7>(v3, ray, t_max, test, visited, on_hit),
        }
    }
}

struct Nearest8<'a> {
    walk: Walk8<'a>,
    test: TriangleTest,
}

impl pulp::NullaryFnOnce for Nearest8<'_> {
    type Output = Option<TriangleHit>;
    #[inline(always)]
    fn call(self) -> Option<TriangleHit> {
        crate::ray_path!();
        let (ray, mut t_max, skip) = self.walk.unpack();
        let mut query = NearestHit { skip, best: None };
        self.walk
            .run(&ray, &mut t_max, self.test, &mut 0, |hit| query.visit(hit));
        query.answer()
    }
}

struct AnyHit8<'a>(Walk8<'a>);

impl pulp::NullaryFnOnce for AnyHit8<'_> {
    type Output = bool;
    #[inline(always)]
    fn call(self) -> bool {
        crate::ray_path!();
        let (ray, mut t_max, skip) = self.0.unpack();
        let mut query = AnyHit { skip, found: false };
        let test = TriangleTest::Watertight;
        self.0
            .run(&ray, &mut t_max, test, &mut 0, |hit| query.visit(hit));
        query.answer()
    }
}

struct Visits8<'a>(Walk8<'a>);

impl pulp::NullaryFnOnce for Visits8<'_> {
    type Output = usize;
    #[inline(always)]
    fn call(self) -> usize {
        crate::ray_path!();
        let (ray, mut t_max, _) = self.0.unpack();
        let mut visited = 0;
        self.0.run(
            &ray,
            &mut t_max,
            TriangleTest::Watertight,
            &mut visited,
            |_| Visit::Shrink,
        );
        visited
    }
}

impl Bvh {
    /// The walk for rays of direction signs `O` (bit k set: component k negative): the
    /// four-wide walk's loop, eight children per node.
    #[inline(always)]
    fn walk8<const O: usize>(
        &self,
        v3: V3,
        ray: &Ray,
        t_max: &mut f32,
        test: TriangleTest,
        visited: &mut usize,
        mut on_hit: impl FnMut(TriangleHit) -> Visit,
    ) {
        let a = v3.avx;
        let (o, inv) = (ray.origin, Vec3::ONE / ray.direction);
        let slabs = Slabs8 {
            origin: [o.x, o.y, o.z].map(|x| a._mm256_set1_ps(x)),
            inv_dir: [inv.x, inv.y, inv.z].map(|x| a._mm256_set1_ps(x)),
        };
        let root = &self.nodes8[0];
        let (entered, near) = enter8::<O>(v3, &slabs, root, *t_max);
        *visited += 1;
        if a._mm256_movemask_ps(entered) == 0 {
            return;
        }
        let mut stack = [Entry8 { code: 0, near: 0.0 }; STACK8];
        let mut depth = 0usize;
        let Some(mut current) = in_order8::<O>(v3, root, entered, near, &mut stack, &mut depth)
        else {
            return;
        };
        let prepared = watertight(ray);
        loop {
            *visited += 1;
            let blocks = (current.code >> INDEX_BITS) as usize;
            if blocks == 0 {
                let wide = &self.nodes8[current.code as usize];
                let (entered, near) = enter8::<O>(v3, &slabs, wide, *t_max);
                if let Some(next) = in_order8::<O>(v3, wide, entered, near, &mut stack, &mut depth)
                {
                    current = next;
                    continue;
                }
            } else {
                let first = (current.code & ((1 << INDEX_BITS) - 1)) as usize;
                if self.test_blocks(
                    ray,
                    &prepared,
                    first..first + blocks,
                    test,
                    t_max,
                    &mut on_hit,
                ) {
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

/// The slab test of `node`'s eight boxes for a ray of octant `O` (`slab_lanes` in eight
/// lanes, the same operations in the same order): all-ones lanes for the children entered
/// before `t_max`, and where the ray enters each.
#[inline(always)]
fn enter8<const O: usize>(v3: V3, s: &Slabs8, node: &Wide8, t_max: f32) -> (__m256, __m256) {
    let a = v3.avx;
    let [near_plane, far_plane] = const { octant_planes(O) };
    let distance = |p: usize, k: usize| {
        let plane: __m256 = pulp::cast(node.bounds[p]);
        a._mm256_mul_ps(a._mm256_sub_ps(plane, s.origin[k]), s.inv_dir[k])
    };
    let near = a._mm256_max_ps(
        a._mm256_max_ps(
            a._mm256_max_ps(distance(near_plane[0], 0), distance(near_plane[1], 1)),
            distance(near_plane[2], 2),
        ),
        a._mm256_setzero_ps(),
    );
    let far = a._mm256_min_ps(
        a._mm256_min_ps(
            a._mm256_min_ps(distance(far_plane[0], 0), distance(far_plane[1], 1)),
            distance(far_plane[2], 2),
        ),
        a._mm256_set1_ps(t_max),
    );
    let far = a._mm256_mul_ps(far, a._mm256_set1_ps(FAR_WIDENING));
    (a._mm256_cmp_ps::<_CMP_LE_OQ>(near, far), near)
}

/// The children of `wide` the ray entered, in the binary tree's order for octant `O`: the
/// first returned, the rest pushed on `stack`, the last deepest. None when it entered none.
///
/// Two permutes put the entered lanes, their distances and their codes in visiting order;
/// then a branch per position (a predicted branch loads the next node before the slab test
/// ends, as in the four-wide `in_order`), each at a constant offset.
#[inline(always)]
fn in_order8<const O: usize>(
    v3: V3,
    wide: &Wide8,
    entered: __m256,
    near: __m256,
    stack: &mut [Entry8; STACK8],
    depth: &mut usize,
) -> Option<Entry8> {
    let (a, a2) = (v3.avx, v3.avx2);
    // Position p's lane: three bits of the octant's order each.
    let lanes = a2._mm256_and_si256(
        a2._mm256_srlv_epi32(
            a._mm256_set1_epi32(wide.order[O] as i32),
            a._mm256_setr_epi32(0, 3, 6, 9, 12, 15, 18, 21),
        ),
        a._mm256_set1_epi32(7),
    );
    let entered = a._mm256_movemask_ps(a2._mm256_permutevar8x32_ps(entered, lanes)) as u32;
    let near: [f32; WIDTH8] = pulp::cast(a2._mm256_permutevar8x32_ps(near, lanes));
    let code: __m256i = pulp::cast(wide.code);
    let code: [u32; WIDTH8] = pulp::cast(a2._mm256_permutevar8x32_epi32(code, lanes));
    let entry = |p: usize| Entry8 {
        code: code[p],
        near: near[p],
    };
    let mut next = None;
    for position in (0..WIDTH8).rev() {
        if entered & (1 << position) != 0 {
            if let Some(later) = next.replace(position) {
                stack[*depth] = entry(later);
                *depth += 1;
            }
        }
    }
    next.map(entry)
}
