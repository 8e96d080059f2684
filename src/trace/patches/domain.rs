//! The small pieces the intersector walks with: boxes, the ray in f64 with its slab test, and
//! a sub-patch's parameter range.

use super::DOMAIN_MARGIN;
use crate::trace::ray::Ray;
use glam::DVec3;

/// An axis-aligned box in f64.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Bounds {
    pub(super) min: DVec3,
    pub(super) max: DVec3,
}

/// A ray in f64, with what the slab test needs.
pub(super) struct Ray64 {
    pub(super) origin: DVec3,
    pub(super) direction: DVec3,
    inverse: DVec3,
}

impl Ray64 {
    pub(super) fn new(ray: &Ray) -> Ray64 {
        let direction = ray.direction.as_dvec3();
        Ray64 {
            origin: ray.origin.as_dvec3(),
            direction,
            inverse: direction.recip(),
        }
    }

    /// The entry distance into `b` if the ray meets it within `[t_min, t_max]`.
    pub(super) fn enters(&self, b: &Bounds, t_min: f64, t_max: f64) -> Option<f64> {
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
        (self.u[0] - DOMAIN_MARGIN..=self.u[1] + DOMAIN_MARGIN).contains(&u)
            && (self.v[0] - DOMAIN_MARGIN..=self.v[1] + DOMAIN_MARGIN).contains(&v)
    }
}
