//! Golden images: compare decoded pixels with a reference within a tolerance, and on failure
//! write the actual image and a difference heatmap where a reviewer can look; re-bless them.

use crate::chapters::goldens::Golden;
use crate::error::Result;
use crate::io::files::{read_png, write_image};
use crate::io::picture::difference_heatmap;
use crate::measure::image_diff::{compare, Metrics, Tolerance};
use image::RgbImage;
use std::path::{Path, PathBuf};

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
    /// Whether the render passes the golden's own tolerance against the file (what the golden
    /// tests judge by): always when unchanged, never when new.
    pub within_tolerance: bool,
    /// The fresh render.
    pub image: RgbImage,
}

/// Renders every golden in `goldens` with `render` (usually `Golden::render`) and compares it
/// with its file in `dir`. Nothing is written: see `apply_updates`.
pub fn plan_updates(
    goldens: &[&Golden],
    dir: &Path,
    render: impl Fn(&Golden) -> Result<RgbImage>,
) -> Result<Vec<Update>> {
    goldens
        .iter()
        .map(|&golden| {
            let name = golden.name;
            let image = render(golden)?;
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
            let within_tolerance = match &change {
                Change::Unchanged => true,
                Change::Changed(m) => m.within(&golden.tolerance),
                Change::New => false,
            };
            Ok(Update {
                name: name.to_string(),
                change,
                within_tolerance,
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
        write_image(&dir.join(format!("{}.png", u.name)), &u.image)?;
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
            write_image(&path, actual).map_err(|e| e.to_string())?;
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
    let written = write_image(&actual_path, actual).and_then(|_| {
        write_image(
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
