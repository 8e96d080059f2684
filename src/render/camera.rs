//! The pinhole camera: where it looks from, the ray through any point of the image, and where
//! a point appears in it. The film it exposes (the pixel loops) is `film.rs`.

use crate::trace::ray::Ray;
use glam::Vec3;

/// A perspective camera looking from `eye` towards a target.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The centre of projection.
    pub eye: Vec3,
    /// The point looked at: what the camera orbits about when the view changes.
    target: Vec3,
    forward: Vec3,
    right: Vec3,
    up: Vec3,
    /// tan(vertical field of view / 2).
    tan_half_fov: f32,
}

impl Camera {
    /// A camera at `eye` looking at `target`, with `up` roughly up and a vertical field of view
    /// in degrees.
    pub fn look_at(eye: Vec3, target: Vec3, up: Vec3, vertical_fov_deg: f32) -> Self {
        crate::ray_path!();
        let forward = (target - eye).normalize();
        let right = forward.cross(up).normalize();
        let up = right.cross(forward);
        Camera {
            eye,
            target,
            forward,
            right,
            up,
            tan_half_fov: (vertical_fov_deg.to_radians() * 0.5).tan(),
        }
    }

    /// The camera with its eye moved by `offset`, still aimed at the point `pivot` ahead of
    /// the old eye: a small perturbation for tolerance tests.
    pub fn nudged(&self, offset: Vec3, pivot: f32) -> Self {
        crate::ray_path!();
        let eye = self.eye + offset;
        let target = self.eye + self.forward * pivot;
        let forward = (target - eye).normalize();
        let right = forward.cross(Vec3::Y).normalize();
        Camera {
            eye,
            target,
            forward,
            right,
            up: right.cross(forward),
            tan_half_fov: self.tan_half_fov,
        }
    }

    /// The same camera moved around its target to look from `direction` (from the target
    /// towards the eye), at the same distance: the framing is kept, the viewpoint changes.
    pub fn orbit(&self, direction: Vec3) -> Self {
        crate::ray_path!();
        let distance = (self.eye - self.target).length();
        let fov_deg = (self.tan_half_fov.atan() * 2.0).to_degrees();
        let eye = self.target + direction.normalize() * distance;
        Camera::look_at(eye, self.target, Vec3::Y, fov_deg)
    }

    /// Where `p` appears in the image (pixels, `y = 0` at the top), if it is in front of the
    /// camera: the inverse of `ray`.
    pub fn project(&self, p: Vec3, width: u32, height: u32) -> Option<(f32, f32)> {
        crate::ray_path!();
        let d = p - self.eye;
        let z = d.dot(self.forward);
        if z <= 0.0 {
            return None;
        }
        let aspect = width as f32 / height as f32;
        let px = d.dot(self.right) / z / (aspect * self.tan_half_fov);
        let py = d.dot(self.up) / z / self.tan_half_fov;
        Some((
            (px + 1.0) * 0.5 * width as f32,
            (1.0 - py) * 0.5 * height as f32,
        ))
    }

    /// How many pixels one unit of length spans at `p`, across the line of sight, in an image
    /// `height` pixels tall; `None` behind the camera.
    pub fn pixels_per_unit(&self, p: Vec3, height: u32) -> Option<f32> {
        crate::ray_path!();
        let z = (p - self.eye).dot(self.forward);
        (z > 0.0).then(|| height as f32 / (2.0 * self.tan_half_fov * z))
    }

    /// The ray through image position (`x`, `y`) in pixels, `y = 0` at the top; pixel centres
    /// sit at half-integers. The direction is unit length.
    pub fn ray(&self, x: f32, y: f32, width: u32, height: u32) -> Ray {
        crate::ray_path!();
        let aspect = width as f32 / height as f32;
        let px = (x / width as f32 * 2.0 - 1.0) * aspect * self.tan_half_fov;
        let py = (1.0 - y / height as f32 * 2.0) * self.tan_half_fov;
        let direction = (self.forward + px * self.right + py * self.up).normalize();
        Ray::new(self.eye, direction)
    }
}
