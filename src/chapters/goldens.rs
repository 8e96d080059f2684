//! Golden images as typed values: each chapter declares its own (name, how to render it,
//! tolerance) beside its scenes; the tests, `update_goldens`, `compare` and the report walk
//! them through `CHAPTERS`. Goldens are small so the suite stays fast: 256 × 192, 2 × 2 rays
//! per pixel, the teapot at tessellation 8.

use crate::chapters::CHAPTERS;
use crate::error::Result;
use crate::geometry::mesh::Mesh;
use crate::measure::image_diff::Tolerance;
use crate::render::camera::render;
use crate::render::scene::Scene;
use image::RgbImage;

/// Golden images' size in pixels.
pub const GOLDEN_SIZE: (u32, u32) = (256, 192);
/// Rays per pixel along each axis in golden renders.
pub const GOLDEN_SAMPLES: u32 = 2;
/// Teapot tessellation in golden renders.
pub const GOLDEN_TESSELLATION: u32 = 8;

/// One golden image: its name (`golden/<name>.png`), the scene it shows, how that scene
/// becomes the picture, and what a comparison with the file accepts.
#[derive(Debug)]
pub struct Golden {
    /// The file's stem, e.g. `ch05_smooth_shading`.
    pub name: &'static str,
    /// Builds the scene.
    pub scene: fn() -> Result<Scene>,
    /// Makes the picture of a scene at the golden size (a render, a heatmap, a marked render).
    pub picture: fn(&Scene) -> RgbImage,
    /// What a comparison with the file accepts.
    pub tolerance: Tolerance,
}

impl Golden {
    /// Renders this golden from its own scene.
    pub fn render(&self) -> Result<RgbImage> {
        Ok((self.picture)(&(self.scene)()?))
    }

    /// Renders this golden's picture of `scene` (a perturbed copy of its own, say).
    pub fn render_scene(&self, scene: &Scene) -> RgbImage {
        (self.picture)(scene)
    }
}

/// A render at the golden size: what most goldens' `picture` is.
pub fn golden_render(scene: &Scene) -> RgbImage {
    render(scene, GOLDEN_SIZE.0, GOLDEN_SIZE.1, GOLDEN_SAMPLES).to_rgb8()
}

/// The teapot at the golden tessellation.
pub fn golden_teapot() -> Result<Mesh> {
    crate::geometry::teapot::teapot(GOLDEN_TESSELLATION)
}

/// Every golden, in chapter order.
pub fn all() -> Vec<&'static Golden> {
    CHAPTERS
        .iter()
        .flat_map(|c| c.goldens.iter().copied())
        .collect()
}

/// Rendering is deterministic, so on this platform every golden matches exactly. The tolerance
/// is for other platforms (another libm, FMA contraction), bounded by re-rendering every
/// golden scene with the camera and lights nudged (a stand-in for rounding differences) and
/// set at a few times the worst difference that made (the figures: see the performance notes (book/src/performance.md, "What the code's comments measured"));
/// the golden tests re-measure it on every golden and check that a moved light or flipped
/// faces fail by a wide margin.
pub const TOLERANCE: Tolerance = Tolerance {
    min_ssim: 0.999,
    max_rms: 0.003,
    max_changed_fraction: 0.003,
    max_flip_mean: 0.0013,
};

/// Heatmaps (chapter 4) trace one ray per pixel and have hard, high-contrast edges: a flipped
/// silhouette pixel costs far more than an antialiased render's. Bounded the same way (the
/// figures: see the performance notes (book/src/performance.md, "What the code's comments measured")).
pub const HEATMAP_TOLERANCE: Tolerance = Tolerance {
    min_ssim: 0.9985,
    max_rms: 0.011,
    max_changed_fraction: 0.002,
    max_flip_mean: 0.0036,
};
