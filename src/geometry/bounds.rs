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
}
