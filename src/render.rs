//! Rendering: one job per image row on rayon's pool, one writer per pixel, so the bytes are
//! the same for one thread or many.

use crate::progress::Progress;
use crate::scene::Scene;
use glam::Vec3;
use image::RgbImage;
use rayon::prelude::*;

/// A linear-RGB image.
#[derive(Debug, Clone, PartialEq)]
pub struct Framebuffer {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major pixels, top row first.
    pub pixels: Vec<Vec3>,
}

impl Framebuffer {
    /// 8-bit sRGB. Anything non-finite becomes black, so no NaN reaches a pixel.
    pub fn to_rgb8(&self) -> RgbImage {
        let mut img = RgbImage::new(self.width, self.height);
        for (dst, src) in img.pixels_mut().zip(&self.pixels) {
            dst.0 = src.to_array().map(encode_srgb);
        }
        img
    }
}

/// Linear [0, 1] to an sRGB byte (clamped; NaN to 0).
pub fn encode_srgb(linear: f32) -> u8 {
    let x = if linear.is_finite() {
        linear.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let s = if x <= 0.003_130_8 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0 + 0.5) as u8
}

/// Evaluates `f(x, y)` for every pixel in parallel over rows, with a progress bar on long runs.
pub fn par_pixels<T: Send + Clone + Default>(
    width: u32,
    height: u32,
    label: &str,
    f: impl Fn(u32, u32) -> T + Sync,
) -> Vec<T> {
    let mut out = vec![T::default(); width as usize * height as usize];
    let progress = Progress::new(height as u64, label);
    out.par_chunks_mut(width.max(1) as usize)
        .enumerate()
        .for_each(|(y, row)| {
            for (x, px) in row.iter_mut().enumerate() {
                *px = f(x as u32, y as u32);
            }
            progress.inc();
        });
    progress.finish();
    out
}

/// Renders `scene` with `samples × samples` stratified rays per pixel (1 = pixel centres).
pub fn render(scene: &Scene, width: u32, height: u32, samples: u32) -> Framebuffer {
    let samples = samples.max(1);
    let weight = 1.0 / (samples * samples) as f32;
    let pixels = par_pixels(width, height, "render", |x, y| {
        let mut sum = Vec3::ZERO;
        for i in 0..samples {
            for j in 0..samples {
                let sx = x as f32 + (j as f32 + 0.5) / samples as f32;
                let sy = y as f32 + (i as f32 + 0.5) / samples as f32;
                sum += scene.trace(&scene.camera.ray(sx, sy, width, height));
            }
        }
        sum * weight
    });
    Framebuffer {
        width,
        height,
        pixels,
    }
}
