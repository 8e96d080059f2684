//! How the props look: each sphere's material, the ground's checker, and the sky behind
//! everything. The props' shapes, and how a ray meets them, are the world's (`trace::props`);
//! the surface point a ray sees on one is `surface_point`'s.

use crate::render::material::Phong;
use glam::Vec3;

/// What the props look like.
#[derive(Debug, Clone, PartialEq)]
pub struct PropLooks {
    /// The material of each of the world's spheres, in their order.
    pub sphere_materials: Vec<Phong>,
    /// The ground's checker.
    pub checker: Checker,
}

/// A checkered ground's squares.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Checker {
    /// The side of one square.
    pub square: f32,
    /// The two square colours.
    pub colors: [Vec3; 2],
}

impl Checker {
    /// The material of the square at `p` on the ground.
    pub fn material_at(&self, p: Vec3) -> Phong {
        crate::ray_path!();
        let checker = ((p.x / self.square).floor() + (p.z / self.square).floor()) as i64 & 1;
        Phong {
            color: self.colors[checker as usize],
            specular: 0.0,
            ..Phong::GLAZED
        }
    }
}

/// A soft blue sky, brighter towards the horizon.
pub fn sky(direction: Vec3) -> Vec3 {
    crate::ray_path!();
    let up = direction.normalize_or_zero().y.clamp(0.0, 1.0);
    Vec3::new(0.78, 0.85, 0.95).lerp(Vec3::new(0.32, 0.45, 0.72), up)
}
