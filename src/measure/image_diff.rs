//! How two images differ: SSIM, RMS, the largest channel difference, the share of changed
//! pixels, and NVIDIA's FLIP, each computed on decoded pixels.

use crate::error::{Error, Result};
use image::{Rgb, RgbImage};

/// How two images differ.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Mean SSIM over 8×8 windows, worst RGB channel (1 = identical).
    pub ssim: f64,
    /// Root-mean-square difference, worst RGB channel, in [0, 1].
    pub rms: f64,
    /// Largest difference of any channel of any pixel, in 8-bit levels.
    pub max_channel_diff: u8,
    /// Share of pixels with any channel more than `CHANGED_LEVELS` apart.
    pub changed_fraction: f64,
    /// NVIDIA's FLIP, mean over pixels (0 = identical, 1 = as different as can be): a
    /// perceptual error, the one wgpu's image tests use (Andersson et al., 2020).
    pub flip_mean: f64,
}

/// A pixel counts as changed when a channel differs by more than this many 8-bit levels.
pub const CHANGED_LEVELS: u8 = 2;

/// What a golden comparison accepts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Smallest SSIM accepted.
    pub min_ssim: f64,
    /// Largest RMS accepted.
    pub max_rms: f64,
    /// Largest share of changed pixels accepted.
    pub max_changed_fraction: f64,
    /// Largest mean FLIP accepted.
    pub max_flip_mean: f64,
}

impl Metrics {
    /// Whether these metrics pass `tol`.
    pub fn within(&self, tol: &Tolerance) -> bool {
        self.ssim >= tol.min_ssim
            && self.rms <= tol.max_rms
            && self.changed_fraction <= tol.max_changed_fraction
            && self.flip_mean <= tol.max_flip_mean
    }

    /// The metrics rounded for snapshots, so that platform noise does not churn them.
    pub fn rounded(&self) -> serde_json::Value {
        let r = |x: f64, digits: i32| (x * 10f64.powi(digits)).round() / 10f64.powi(digits);
        serde_json::json!({
            "ssim": r(self.ssim, 3),
            "rms": r(self.rms, 3),
            "changed_percent": r(self.changed_fraction * 100.0, 1),
            "flip": r(self.flip_mean, 4),
        })
    }
}

/// Compares two images of the same size.
pub fn compare(expected: &RgbImage, actual: &RgbImage) -> Result<Metrics> {
    if expected.dimensions() != actual.dimensions() {
        return Err(Error::new(format!(
            "images differ in size: {:?} against {:?}",
            expected.dimensions(),
            actual.dimensions()
        )));
    }
    let score = |algorithm| {
        image_compare::rgb_similarity_structure(&algorithm, expected, actual)
            .map(|s| s.score)
            .map_err(|e| Error::new(format!("image comparison failed: {e}")))
    };
    let ssim = score(image_compare::Algorithm::MSSIMSimple)?;
    let rms = 1.0 - score(image_compare::Algorithm::RootMeanSquared)?;
    let (mut max_diff, mut changed) = (0u8, 0usize);
    for (a, b) in expected.pixels().zip(actual.pixels()) {
        let d = channel_diff(a, b);
        max_diff = max_diff.max(d);
        changed += (d > CHANGED_LEVELS) as usize;
    }
    let flip_mean = if max_diff == 0 {
        0.0
    } else {
        nv_flip::FlipPool::from_image(&flip_map(expected, actual)).mean() as f64
    };
    Ok(Metrics {
        ssim,
        rms,
        max_channel_diff: max_diff,
        changed_fraction: changed as f64 / (expected.width() * expected.height()).max(1) as f64,
        flip_mean,
    })
}

/// FLIP's per-pixel error between two sRGB images of the same size, at its default viewing
/// distance (67 pixels per degree: a 0.7 m distance from a 24" 4K screen).
pub fn flip_map(expected: &RgbImage, actual: &RgbImage) -> nv_flip::FlipImageFloat {
    let (w, h) = expected.dimensions();
    nv_flip::flip(
        nv_flip::FlipImageRgb8::with_data(w, h, expected.as_raw()),
        nv_flip::FlipImageRgb8::with_data(w, h, actual.as_raw()),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    )
}

/// The largest difference of any channel between two pixels, in 8-bit levels.
pub fn channel_diff(a: &Rgb<u8>, b: &Rgb<u8>) -> u8 {
    (0..3).map(|c| a.0[c].abs_diff(b.0[c])).max().unwrap_or(0)
}

/// The share of pixels (percent) with any channel more than `levels` apart.
pub fn over_threshold_percent(a: &RgbImage, b: &RgbImage, levels: u8) -> f64 {
    let over = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| channel_diff(p, q) > levels)
        .count();
    100.0 * over as f64 / (a.width() * a.height()).max(1) as f64
}
