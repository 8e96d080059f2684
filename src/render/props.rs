//! The props around the mesh: exact spheres for the mirror to show (chapter 6), the checkered
//! ground it stands on, and the sky behind everything. Each knows how a ray meets it and what
//! surface point it shows there.

use crate::render::material::Phong;
use crate::render::surface_point::{Prim, SurfacePoint};
use crate::trace::float::gamma;
use crate::trace::ray::Ray;
use glam::Vec3;

/// The props of a scene.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Props {
    /// Spheres beside the mesh, each with its own material.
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
    /// Its material.
    pub material: Phong,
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

    /// The surface point where `ray` meets sphere number `index` at `t`.
    pub fn surface_point(&self, ray: &Ray, t: f32, index: usize) -> SurfacePoint {
        crate::ray_path!();
        let n = (ray.at(t) - self.center).normalize_or(Vec3::Y);
        let front_face = n.dot(ray.direction) < 0.0;
        let n = if front_face { n } else { -n };
        // Back onto the sphere: ray.at(t) is off it by the rounding of t.
        let p = self.center + n * self.radius;
        let error = gamma(5) * (self.center.abs() + self.radius);
        SurfacePoint::exact(p, n, Prim::Sphere(index), front_face, error)
    }
}

/// An infinite checkered plane `y = height` under the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    /// Its height.
    pub height: f32,
    /// The side of one checker square.
    pub square: f32,
    /// The two square colours.
    pub colors: [Vec3; 2],
}

impl Ground {
    /// Ray parameter where `ray` meets the ground, if it does in front of its origin.
    pub fn distance(&self, ray: &Ray) -> Option<f32> {
        crate::ray_path!();
        let t = (self.height - ray.origin.y) / ray.direction.y;
        (t.is_finite() && t > 0.0).then_some(t)
    }

    /// The surface point where `ray` meets the ground at `t`, and the checker's material there.
    pub fn surface_point(&self, ray: &Ray, t: f32) -> (SurfacePoint, Phong) {
        crate::ray_path!();
        let p = ray.at(t);
        let checker = ((p.x / self.square).floor() + (p.z / self.square).floor()) as i64 & 1;
        let material = Phong {
            color: self.colors[checker as usize],
            specular: 0.0,
            ..Phong::GLAZED
        };
        let front_face = ray.direction.y < 0.0;
        // On the plane exactly (y = height); x and z only say where on it.
        let on_plane = Vec3::new(p.x, self.height, p.z);
        let sp = SurfacePoint::exact(on_plane, Vec3::Y, Prim::Ground, front_face, Vec3::ZERO);
        (sp, material)
    }
}

/// A soft blue sky, brighter towards the horizon.
pub fn sky(direction: Vec3) -> Vec3 {
    crate::ray_path!();
    let up = direction.normalize_or_zero().y.clamp(0.0, 1.0);
    Vec3::new(0.78, 0.85, 0.95).lerp(Vec3::new(0.32, 0.45, 0.72), up)
}
