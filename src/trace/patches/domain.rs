//! The small pieces the intersector walks with: boxes, the ray in f64 with its slab test, and
//! a sub-patch's parameter range.

use super::DOMAIN_MARGIN;
use crate::geometry::bezier::BicubicPatch;
use crate::trace::ray::Ray;
use crate::trace::ray::{next_up, FAR_WIDENING};
use glam::{DVec3, Vec3A, Vec4};

/// An axis-aligned box in f64.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Bounds {
    pub(super) min: DVec3,
    pub(super) max: DVec3,
}

/// A stored box in f32, rounded outwards from its f64 bounds: half the memory, and a slab
/// test in SIMD lanes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Box32 {
    min: Vec3A,
    max: Vec3A,
}

impl Box32 {
    /// `b` rounded outwards to f32.
    pub(super) fn around(b: &Bounds) -> Box32 {
        crate::ray_path!();
        let down = |x: f64| {
            let y = x as f32;
            if y as f64 > x {
                -next_up(-y)
            } else {
                y
            }
        };
        let up = |x: f64| {
            let y = x as f32;
            if (y as f64) < x {
                next_up(y)
            } else {
                y
            }
        };
        Box32 {
            min: Vec3A::from(b.min.to_array().map(down)),
            max: Vec3A::from(b.max.to_array().map(up)),
        }
    }

    fn bounds(&self) -> Bounds {
        Bounds {
            min: self.min.as_dvec3(),
            max: self.max.as_dvec3(),
        }
    }
}

/// Four stored boxes side by side, one SIMD lane each (x, y and z of the four minima, then of
/// the maxima): a quadtree node's four children, or four patches, tested in one go.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Box4 {
    min: [Vec4; 3],
    max: [Vec4; 3],
    /// How many of the four lanes hold a box (the rest are never entered: a slab test cannot
    /// tell an inverted box from a whole one).
    lanes: usize,
}

impl Box4 {
    /// Up to four boxes; lanes past them are never entered.
    pub(super) fn pack(boxes: &[Box32]) -> Box4 {
        crate::ray_path!();
        let lane = |k: usize, axis: usize, max: bool| match boxes.get(k) {
            Some(b) if max => b.max[axis],
            Some(b) => b.min[axis],
            None => 0.0,
        };
        let side = |max: bool| {
            std::array::from_fn(|a| Vec4::from_array([0, 1, 2, 3].map(|k| lane(k, a, max))))
        };
        Box4 {
            min: side(false),
            max: side(true),
            lanes: boxes.len().min(4),
        }
    }

    /// Box `k` of the four.
    fn bounds(&self, k: usize) -> Bounds {
        let at = |v: &[Vec4; 3]| DVec3::new(v[0][k] as f64, v[1][k] as f64, v[2][k] as f64);
        Bounds {
            min: at(&self.min),
            max: at(&self.max),
        }
    }
}

/// An f32 entry distance may be this much too late (relative); it is moved this much earlier,
/// so that no nearer root is pruned by a rounding.
const ENTRY_SLACK: f64 = 1e-6;

/// A ray in f64, with what the slab tests need (in f64, and in f32 for stored boxes).
pub(super) struct Ray64 {
    pub(super) origin: DVec3,
    pub(super) direction: DVec3,
    inverse: DVec3,
    origin32: Vec3A,
    inverse32: Vec3A,
    /// A zero direction component: the f32 test would meet 0 × ∞; the f64 one handles it.
    axis_parallel: bool,
}

impl Ray64 {
    pub(super) fn new(ray: &Ray) -> Ray64 {
        crate::ray_path!();
        let direction = ray.direction.as_dvec3();
        Ray64 {
            origin: ray.origin.as_dvec3(),
            direction,
            inverse: direction.recip(),
            origin32: Vec3A::from(ray.origin),
            inverse32: Vec3A::from(ray.direction).recip(),
            axis_parallel: ray.direction.cmpeq(glam::Vec3::ZERO).any(),
        }
    }

    /// Whether the ray meets the stored box `b` within `[t_min, t_max]`: the entry is moved
    /// earlier by `ENTRY_SLACK` and the exit later by `FAR_WIDENING`, so that no rounding of
    /// the f32 test culls a box the ray meets. (Only the answer is used: the whole surface's
    /// box is tested before the patches are ordered by their own entries, `enters4`.)
    #[inline]
    pub(super) fn meets32(&self, b: &Box32, t_min: f64, t_max: f64) -> bool {
        crate::ray_path!();
        if self.axis_parallel {
            return self.enters(&b.bounds(), t_min, t_max).is_some();
        }
        let t0 = (b.min - self.origin32) * self.inverse32;
        let t1 = (b.max - self.origin32) * self.inverse32;
        let near = t0.min(t1).max_element();
        let far = t0.max(t1).min_element() * FAR_WIDENING;
        let (near, far) = (near as f64 * (1.0 - ENTRY_SLACK), far as f64);
        near.max(t_min) <= far.min(t_max)
    }

    /// The entry distances into the four boxes of `b` (infinite where the ray does not meet a
    /// box within `[t_min, t_max]`; never later than the true entry).
    #[inline]
    pub(super) fn enters4(&self, b: &Box4, t_min: f64, t_max: f64) -> [f64; 4] {
        crate::ray_path!();
        if self.axis_parallel {
            return std::array::from_fn(|k| match k < b.lanes {
                true => self
                    .enters(&b.bounds(k), t_min, t_max)
                    .unwrap_or(f64::INFINITY),
                false => f64::INFINITY,
            });
        }
        let (mut near, mut far) = (Vec4::NEG_INFINITY, Vec4::INFINITY);
        for a in 0..3 {
            let (o, inv) = (
                Vec4::splat(self.origin32[a]),
                Vec4::splat(self.inverse32[a]),
            );
            let t0 = (b.min[a] - o) * inv;
            let t1 = (b.max[a] - o) * inv;
            near = near.max(t0.min(t1));
            far = far.min(t0.max(t1));
        }
        // The whole test in f32 lanes: the entry moved earlier by ENTRY_SLACK (far above an
        // f32 ulp), the range widened outwards by two ulps, so no box is culled by a rounding.
        let near = near * (1.0 - ENTRY_SLACK as f32);
        let far = far * FAR_WIDENING;
        let widen = 1.0 + 2.0 * f32::EPSILON;
        let (lo, hi) = (
            Vec4::splat(t_min as f32 / widen),
            Vec4::splat(t_max as f32 * widen),
        );
        let entered = near.max(lo).cmple(far.min(hi)).bitmask() & ((1u32 << b.lanes) - 1);
        let near = near.max(lo);
        std::array::from_fn(|k| {
            if entered & (1 << k) != 0 {
                (near[k] as f64).max(t_min)
            } else {
                f64::INFINITY
            }
        })
    }

    /// The entry distance into `b` if the ray meets it within `[t_min, t_max]`.
    pub(super) fn enters(&self, b: &Bounds, t_min: f64, t_max: f64) -> Option<f64> {
        crate::ray_path!();
        let (mut near, mut far) = (t_min, t_max);
        for k in 0..3 {
            if self.direction[k] == 0.0 {
                // Parallel to this slab: inside it for every t, or for none.
                if self.origin[k] < b.min[k] || self.origin[k] > b.max[k] {
                    return None;
                }
                continue;
            }
            let t0 = (b.min[k] - self.origin[k]) * self.inverse[k];
            let t1 = (b.max[k] - self.origin[k]) * self.inverse[k];
            near = near.max(t0.min(t1));
            far = far.min(t0.max(t1));
        }
        (near <= far).then_some(near)
    }
}

/// A sub-patch's parameter range.
#[derive(Debug, Clone, Copy)]
pub(super) struct Domain {
    pub(super) u: [f64; 2],
    pub(super) v: [f64; 2],
}

impl Domain {
    /// Its four quarters.
    pub(super) fn quarters(&self) -> [Domain; 4] {
        crate::ray_path!();
        let (um, vm) = (0.5 * (self.u[0] + self.u[1]), 0.5 * (self.v[0] + self.v[1]));
        [
            Domain {
                u: [self.u[0], um],
                v: [self.v[0], vm],
            },
            Domain {
                u: [self.u[0], um],
                v: [vm, self.v[1]],
            },
            Domain {
                u: [um, self.u[1]],
                v: [self.v[0], vm],
            },
            Domain {
                u: [um, self.u[1]],
                v: [vm, self.v[1]],
            },
        ]
    }

    pub(super) fn contains(&self, u: f64, v: f64) -> bool {
        crate::ray_path!();
        (self.u[0] - DOMAIN_MARGIN..=self.u[1] + DOMAIN_MARGIN).contains(&u)
            && (self.v[0] - DOMAIN_MARGIN..=self.v[1] + DOMAIN_MARGIN).contains(&v)
    }
}

/// The hull box of a piece's control points, widened by a rounding margin: the subdivision
/// rounds at about 1e-16 of the size; the margin is far above that.
pub(super) fn padded_hull(piece: &BicubicPatch, scale: f64) -> Bounds {
    crate::ray_path!();
    let (min, max) = piece.hull_bounds();
    let pad = DVec3::splat(1e-12 * scale);
    Bounds {
        min: min - pad,
        max: max + pad,
    }
}
