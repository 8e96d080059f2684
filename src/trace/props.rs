//! The props around the mesh: exact spheres for the mirror to show (chapter 6) and the ground
//! it stands on, as shapes a ray meets. How they look (their materials, the ground's checker,
//! the sky behind everything) is the renderer's: `render::looks`.

use crate::trace::ray::Ray;
use glam::Vec3;

/// The spheres and the ground around the mesh.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Props {
    /// Spheres beside the mesh (their materials are the scene's: `Scene::add_sphere`).
    pub spheres: Vec<Sphere>,
    /// The ground, if any.
    pub ground: Option<Ground>,
}

/// The clearance, relative to the squared distance from the centre, past which a ray's line
/// surely misses a sphere (`Sphere::intersect`): 10⁻⁴, some 10³ times the rounding of either
/// test.
const CLEAR_MARGIN: f32 = 1e-4;

/// A sphere prop, exact, so the mirror has something round to show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Its centre.
    pub center: Vec3,
    /// Its radius.
    pub radius: f32,
}

impl Sphere {
    /// The nearest `t` in `(0, t_max)` where `ray` meets the sphere. The discriminant is
    /// taken from the ray's closest approach, which does not cancel far from the sphere
    /// (Haines et al., "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems 2019).
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        crate::ray_path!();
        let f = ray.origin - self.center;
        let r2 = self.radius * self.radius;
        // Most rays pass well clear: their line's squared distance from the centre, times
        // |d|², exceeds r² by a margin far above this test's rounding and the exact test's
        // (a few ulps of |f|²), so it rejects only rays the exact test would miss, without a
        // square root or a division. NaN or overflow falls through to the exact test.
        let (ff, dd, fd) = (
            f.length_squared(),
            ray.direction.length_squared(),
            f.dot(ray.direction),
        );
        if ff * dd - fd * fd > (r2 + CLEAR_MARGIN * ff) * dd {
            return None;
        }
        let length = ray.direction.length();
        let d = ray.direction / length;
        let b = -f.dot(d);
        let discriminant = r2 - (f + b * d).length_squared();
        if discriminant.is_nan() || discriminant < 0.0 {
            return None;
        }
        let q = b + b.signum() * discriminant.sqrt();
        let (t0, t1) = ((f.length_squared() - r2) / q, q);
        let (near, far) = (t0.min(t1), t0.max(t1));
        let t = if near > 0.0 { near } else { far } / length;
        (t > 0.0 && t < t_max).then_some(t)
    }
}

/// An infinite plane `y = height` under the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    /// Its height.
    pub height: f32,
}

impl Ground {
    /// Ray parameter where `ray` meets the ground, if it does with `0 < t < t_max`.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        crate::ray_path!();
        let t = (self.height - ray.origin.y) / ray.direction.y;
        (t.is_finite() && t > 0.0 && t < t_max).then_some(t)
    }
}
