//! Golden images: compare decoded pixels with a reference, quantify the difference, and on
//! failure write the actual image and a difference heatmap where a reviewer can look.

use crate::error::{Error, Result};
use crate::output::{read_png, write_png};
use crate::picture::heatmap;
use image::{Rgb, RgbImage};
use std::path::{Path, PathBuf};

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

/// Rendering is deterministic, so on this platform every golden matches exactly. The tolerance
/// is for other platforms (another libm, FMA contraction). It was bounded by re-rendering every
/// golden scene with the camera and lights moved by 1e-5 of the scene size, a stand-in for
/// rounding differences that flips a few silhouette and shadow-edge pixels. Worst measured
/// (ch02): SSIM 0.99970, RMS 0.00092, 0.098% of pixels changed; mean FLIP at most 0.00044
/// (ch09_leaks). The limits sit at about 3× that;
/// `tests/golden.rs` re-measures it on every golden and checks that a moved light or flipped
/// faces fail by a wide margin.
pub const TOLERANCE: Tolerance = Tolerance {
    min_ssim: 0.999,
    max_rms: 0.003,
    max_changed_fraction: 0.003,
    max_flip_mean: 0.0013,
};

/// Heatmaps (chapter 4) trace one ray per pixel and have hard, high-contrast edges: a flipped
/// silhouette pixel costs up to 200 levels where an antialiased render's costs ~30. Bounded the
/// same way (1e-5 nudge): SSIM 0.99959, RMS 0.00355, 0.057% of pixels changed, mean FLIP
/// 0.0012; limits at ~3×.
pub const HEATMAP_TOLERANCE: Tolerance = Tolerance {
    min_ssim: 0.9985,
    max_rms: 0.011,
    max_changed_fraction: 0.002,
    max_flip_mean: 0.0036,
};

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

/// FLIP's error map in its magma colours, as FLIP's own tool shows it.
pub fn flip_image(expected: &RgbImage, actual: &RgbImage) -> RgbImage {
    let (w, h) = expected.dimensions();
    let colored = flip_map(expected, actual).apply_color_lut(&nv_flip::magma_lut());
    RgbImage::from_raw(w, h, colored.to_vec()).unwrap_or_else(|| RgbImage::new(w, h))
}

fn channel_diff(a: &Rgb<u8>, b: &Rgb<u8>) -> u8 {
    (0..3).map(|c| a.0[c].abs_diff(b.0[c])).max().unwrap_or(0)
}

/// A heatmap of the per-pixel largest channel difference, 0 to 255 levels, with its legend.
pub fn difference_heatmap(a: &RgbImage, b: &RgbImage) -> RgbImage {
    let values: Vec<Option<f32>> = a
        .enumerate_pixels()
        .map(|(x, y, pa)| {
            Some(
                b.get_pixel_checked(x, y)
                    .map_or(255, |pb| channel_diff(pa, pb)) as f32,
            )
        })
        .collect();
    heatmap(&values, a.width(), a.height(), 255.0)
}

/// Where golden `name` lives: `golden/<name>.png` in the crate.
pub fn golden_path(name: &str) -> PathBuf {
    golden_dir().join(format!("{name}.png"))
}

/// The crate's `golden/` folder.
pub fn golden_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("golden")
}

/// How a fresh render of a golden compares with the file on disk.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(rename_all = "snake_case", tag = "status")]
pub enum Change {
    /// The same bytes.
    Unchanged,
    /// Different pixels: the metrics of the new render against the old golden.
    Changed(Metrics),
    /// No golden yet, or one of another size (nothing to compare pixel by pixel).
    New,
}

/// One golden's fresh render and how it differs from its file.
#[derive(Debug, Clone)]
pub struct Update {
    /// The golden's name.
    pub name: String,
    /// Against the file.
    pub change: Change,
    /// The fresh render.
    pub image: RgbImage,
}

/// Renders every golden in `names` with `render` and compares it with its file in `dir`.
/// Nothing is written: see `apply_updates`.
pub fn plan_updates(
    names: &[&str],
    dir: &Path,
    render: impl Fn(&str) -> Result<RgbImage>,
) -> Result<Vec<Update>> {
    names
        .iter()
        .map(|&name| {
            let image = render(name)?;
            let path = dir.join(format!("{name}.png"));
            let change = if !path.exists() {
                Change::New
            } else {
                let old = read_png(&path)?;
                if old.dimensions() == image.dimensions() && old.as_raw() == image.as_raw() {
                    Change::Unchanged
                } else if old.dimensions() != image.dimensions() {
                    Change::New
                } else {
                    Change::Changed(compare(&old, &image)?)
                }
            };
            Ok(Update {
                name: name.to_string(),
                change,
                image,
            })
        })
        .collect()
}

/// Writes the changed and new goldens of `updates` into `dir`, each atomically (a temporary
/// file, then a rename); returns how many were written.
pub fn apply_updates(updates: &[Update], dir: &Path) -> Result<usize> {
    let mut written = 0;
    for u in updates.iter().filter(|u| u.change != Change::Unchanged) {
        write_png(&dir.join(format!("{}.png", u.name)), &u.image)?;
        written += 1;
    }
    Ok(written)
}

/// Where failing comparisons write their evidence: `target/golden-diff/`.
pub fn diff_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("target")
        .join("golden-diff")
}

/// The command that re-blesses goldens.
pub const UPDATE_COMMAND: &str =
    "cargo run --release --bin update_goldens (then cargo insta review)";

/// Whether goldens are being updated (`UPDATE_GOLDEN=1`).
pub fn updating() -> bool {
    std::env::var("UPDATE_GOLDEN").is_ok_and(|v| v == "1")
}

/// Checks `actual` against golden `name` within `tolerance`. With `UPDATE_GOLDEN=1`, writes it instead (after
/// printing how it differs from the old one). A missing golden is a failure, never written
/// silently. On failure the message holds the metrics, the evidence paths and the update command.
pub fn check(
    name: &str,
    actual: &RgbImage,
    tolerance: &Tolerance,
) -> std::result::Result<Metrics, String> {
    let path = golden_path(name);
    let old = path
        .exists()
        .then(|| read_png(&path))
        .transpose()
        .map_err(|e| e.to_string())?;
    let metrics = old
        .as_ref()
        .map(|old| compare(old, actual))
        .transpose()
        .map_err(|e| e.to_string())?;
    if updating() {
        match &metrics {
            Some(m) if m.max_channel_diff == 0 => {}
            Some(m) => eprintln!("golden {name}: changed: {m:?}; writing"),
            None => eprintln!("golden {name}: new; writing"),
        }
        if metrics.is_none_or(|m| m.max_channel_diff > 0) {
            write_png(&path, actual).map_err(|e| e.to_string())?;
        }
        return Ok(metrics.unwrap_or(Metrics {
            ssim: 1.0,
            rms: 0.0,
            max_channel_diff: 0,
            changed_fraction: 0.0,
            flip_mean: 0.0,
        }));
    }
    let Some(m) = metrics else {
        return Err(format!(
            "golden {} is missing; create it with: {UPDATE_COMMAND}",
            path.display()
        ));
    };
    if m.within(tolerance) {
        return Ok(m);
    }
    let dir = diff_dir();
    let actual_path = dir.join(format!("{name}.actual.png"));
    let diff_path = dir.join(format!("{name}.diff.png"));
    let written = write_png(&actual_path, actual).and_then(|_| {
        write_png(
            &diff_path,
            &difference_heatmap(old.as_ref().unwrap(), actual),
        )
    });
    Err(format!(
        "golden {name} differs: ssim {:.4} (min {}), rms {:.4} (max {}), changed {:.3}% (max {}%), \
         flip {:.5} (max {}), max channel diff {}\n  actual: {}\n  difference: {}{}\n  if the change is intended: {UPDATE_COMMAND}",
        m.ssim,
        tolerance.min_ssim,
        m.rms,
        tolerance.max_rms,
        m.changed_fraction * 100.0,
        tolerance.max_changed_fraction * 100.0,
        m.flip_mean,
        tolerance.max_flip_mean,
        m.max_channel_diff,
        actual_path.display(),
        diff_path.display(),
        written.err().map(|e| format!(" (could not write: {e})")).unwrap_or_default(),
    ))
}
