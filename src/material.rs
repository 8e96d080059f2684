//! Materials: the chapters' Phong model.

use glam::Vec3;

/// Phong's model: ambient + diffuse (Lambert) + specular highlight, per point light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Phong {
    /// Base colour (linear RGB).
    pub color: Vec3,
    /// Share of the colour seen without direct light.
    pub ambient: f32,
    /// Weight of the Lambert term.
    pub diffuse: f32,
    /// Weight of the white highlight.
    pub specular: f32,
    /// Phong exponent: larger is a tighter highlight.
    pub shininess: f32,
}

impl Phong {
    /// The teapot's glazed red.
    pub const GLAZED: Phong = Phong {
        color: Vec3::new(0.75, 0.18, 0.12),
        ambient: 0.08,
        diffuse: 0.85,
        specular: 0.5,
        shininess: 60.0,
    };

    /// Light reflected towards `to_eye` from one light in direction `to_light` (both unit)
    /// at a point with unit normal `n`, per unit of light intensity. Zero below the horizon.
    pub fn direct(&self, n: Vec3, to_light: Vec3, to_eye: Vec3) -> Vec3 {
        let cos = n.dot(to_light);
        if cos <= 0.0 {
            return Vec3::ZERO;
        }
        let mirror = 2.0 * cos * n - to_light;
        let highlight = mirror.dot(to_eye).max(0.0).powf(self.shininess);
        self.diffuse * cos * self.color + Vec3::splat(self.specular * highlight)
    }
}
