//! Rays, and where a secondary ray may start without hitting the surface it leaves.

use glam::Vec3;

/// A half-line `origin + t * direction`, `t >= 0`. The direction need not be unit length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vec3,
    /// Where it goes.
    pub direction: Vec3,
}

impl Ray {
    /// A ray from `origin` along `direction`.
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        crate::ray_path!();
        Ray { origin, direction }
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        crate::ray_path!();
        self.origin + t * self.direction
    }
}

/// Moves a hit point off its surface along the geometric normal `n` (unit, on the side the new
/// ray leaves from), so that a ray starting there cannot re-hit the same triangle.
///
/// Wächter & Binder, "A Fast and Robust Method for Avoiding Self-Intersection" (Ray Tracing Gems,
/// 2019): the offset is a fixed number of ulps of the point's own coordinates, so it scales with
/// the point's magnitude (a fixed epsilon is too small far from the origin and too large near it).
pub fn offset_ray_origin(p: Vec3, n: Vec3) -> Vec3 {
    crate::ray_path!();
    /// Below this magnitude ulps are tiny, so a small absolute offset is used instead.
    const ORIGIN: f32 = 1.0 / 32.0;
    /// The absolute offset near the origin, in scene units.
    const FLOAT_SCALE: f32 = 1.0 / 65536.0;
    /// The offset elsewhere, in ulps of the coordinate per unit of normal.
    const INT_SCALE: f32 = 256.0;

    let offset_axis = |p: f32, n: f32| -> f32 {
        if p.abs() < ORIGIN {
            return p + FLOAT_SCALE * n;
        }
        // Step the bit pattern: positive floats grow with their bits, negative ones shrink.
        let ulps = (INT_SCALE * n) as i32;
        let signed = if p < 0.0 { -ulps } else { ulps };
        f32::from_bits((p.to_bits() as i32).wrapping_add(signed) as u32)
    };
    Vec3::new(
        offset_axis(p.x, n.x),
        offset_axis(p.y, n.y),
        offset_axis(p.z, n.z),
    )
}
