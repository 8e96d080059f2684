//! Comparing two renders the way a reader wants to see it: side by side, a difference heatmap
//! with its legend, FLIP's error map, and the numbers (SSIM, RMS, FLIP, share over threshold).

use crate::chapters::{render_golden, GOLDEN_NAMES};
use crate::error::{Error, Result};
use crate::golden::{compare, difference_heatmap, flip_image, Metrics};
use crate::output::write_png;
use crate::picture::side_by_side;
use image::RgbImage;
use std::path::{Path, PathBuf};

/// What a comparison measured and wrote.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Comparison {
    /// The first image's name (a path or a golden name).
    pub a: String,
    /// The second's.
    pub b: String,
    /// Width and height of both.
    pub size: (u32, u32),
    /// SSIM, RMS, FLIP, largest channel difference, share over `CHANGED_LEVELS`.
    #[serde(flatten)]
    pub metrics: Metrics,
    /// The threshold asked for, in 8-bit levels.
    pub threshold_levels: u8,
    /// Share of pixels with a channel more than `threshold_levels` apart, in percent.
    pub over_threshold_percent: f64,
    /// A, B and the heatmap side by side.
    pub side_by_side: String,
    /// The heatmap of the largest channel difference, with a legend in 8-bit levels.
    pub heatmap: String,
    /// FLIP's error map (magma: black is no visible difference).
    pub flip_map: String,
}

/// The share of pixels (percent) with any channel more than `levels` apart.
pub fn over_threshold_percent(a: &RgbImage, b: &RgbImage, levels: u8) -> f64 {
    let over = a
        .pixels()
        .zip(b.pixels())
        .filter(|(p, q)| (0..3).any(|c| p.0[c].abs_diff(q.0[c]) > levels))
        .count();
    100.0 * over as f64 / (a.width() * a.height()).max(1) as f64
}

/// Compares `a` with `b` and writes the three pictures into `dir`, named after both.
pub fn compare_images(
    (a_name, a): (&str, &RgbImage),
    (b_name, b): (&str, &RgbImage),
    threshold_levels: u8,
    dir: &Path,
) -> Result<Comparison> {
    let metrics = compare(a, b)?;
    let stem = format!("{}_vs_{}", file_stem(a_name), file_stem(b_name));
    let path = |what: &str| dir.join(format!("{stem}_{what}.png"));
    let heatmap = difference_heatmap(a, b);
    let written = [
        (path("side_by_side"), side_by_side(&[a, b, &heatmap])),
        (path("heatmap"), heatmap.clone()),
        (path("flip"), flip_image(a, b)),
    ];
    for (p, image) in &written {
        write_png(p, image)?;
    }
    let shown = |k: usize| written[k].0.display().to_string();
    Ok(Comparison {
        a: a_name.into(),
        b: b_name.into(),
        size: a.dimensions(),
        metrics,
        threshold_levels,
        over_threshold_percent: over_threshold_percent(a, b, threshold_levels),
        side_by_side: shown(0),
        heatmap: shown(1),
        flip_map: shown(2),
    })
}

/// The golden named by `chapter`: a golden's full name (`ch05_smooth_article_uv`), or a
/// chapter's number or name, meaning its first golden (`ch05`, `5`, `ch05_smooth_shading`).
pub fn golden_for(chapter: &str) -> Result<&'static str> {
    if let Some(exact) = GOLDEN_NAMES.iter().find(|n| **n == chapter) {
        return Ok(exact);
    }
    let prefix = match chapter.parse::<u32>() {
        Ok(n) => format!("ch{n:02}"),
        Err(_) => chapter.chars().take(4).collect(),
    };
    let is_chapter = prefix.len() == 4 && prefix.starts_with("ch");
    let named_like = |n: &&&str| is_chapter && n.starts_with(&prefix);
    GOLDEN_NAMES.iter().find(named_like).copied().ok_or_else(|| {
        Error::new(format!(
            "--chapters {chapter}: no such chapter image; expected a chapter (ch01 … ch06) or one of {}",
            GOLDEN_NAMES.join(", ")
        ))
    })
}

/// Renders chapter `chapter`'s golden scene at the golden size.
pub fn render_chapter(chapter: &str) -> Result<(&'static str, RgbImage)> {
    let name = golden_for(chapter)?;
    Ok((name, render_golden(name)?))
}

/// A name for output files: the file stem of a path, or the name itself.
fn file_stem(name: &str) -> String {
    Path::new(name)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| name.to_string())
}

/// Where `compare` writes unless told: `out/compare/`.
pub fn default_dir() -> PathBuf {
    PathBuf::from("out").join("compare")
}
