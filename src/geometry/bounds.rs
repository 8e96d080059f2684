//! Axis-aligned bounds: what a mesh and the exact surface behind it both report, and what the
//! cameras frame.

use glam::Vec3;

/// Axis-aligned bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Smallest coordinates.
    pub min: Vec3,
    /// Largest coordinates.
    pub max: Vec3,
}

impl Bounds {
    /// `max - min`.
    pub fn extent(&self) -> Vec3 {
        crate::ray_path!();
        self.max - self.min
    }
    /// The centre.
    pub fn center(&self) -> Vec3 {
        crate::ray_path!();
        (self.min + self.max) * 0.5
    }

    // ANCHOR: ray_box
    /// The slab test for one box: where a ray from `origin` with `1 / direction` =
    /// `inverse_direction` enters it (0 from inside), or `None` if it misses or enters past
    /// `t_max`. The hierarchy's walk runs the same test on four or eight boxes at once.
    pub fn entry(&self, origin: Vec3, inverse_direction: Vec3, t_max: f32) -> Option<f32> {
        crate::ray_path!();
        // Each slab's two planes, in the order the ray meets them (1/d < 0 swaps them);
        // glam's min and max skip the NaN of 0 × ∞ on a plane of an axis-parallel ray.
        let t0 = (self.min - origin) * inverse_direction;
        let t1 = (self.max - origin) * inverse_direction;
        let near = t0.min(t1).max_element().max(0.0);
        let far = t0.max(t1).min_element().min(t_max);
        (near <= far).then_some(near)
    }
    // ANCHOR_END: ray_box
}
