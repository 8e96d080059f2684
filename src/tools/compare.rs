//! Comparing two renders the way a reader wants to see it: side by side, a difference heatmap
//! with its legend, FLIP's error map, and the numbers (SSIM, RMS, FLIP, share over threshold).

use crate::chapters::goldens::{self, Golden};
use crate::chapters::CHAPTERS;
use crate::error::{Error, Result};
use crate::io::files::write_image;
use crate::io::picture::{difference_heatmap, flip_image, side_by_side};
use crate::measure::image_diff::{compare, over_threshold_percent, Metrics};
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
        (
            path("side_by_side"),
            side_by_side(&[(a, a_name), (b, b_name), (&heatmap, "difference")]),
        ),
        (path("heatmap"), heatmap.clone()),
        (path("flip"), flip_image(a, b)),
    ];
    for (p, image) in &written {
        write_image(p, image)?;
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

/// The golden a user names: a golden's full name (`ch05_smooth_article_uv`), or a chapter by
/// number or name, meaning its first golden (`ch05`, `5`, `ch05_smooth_shading`).
pub fn golden_for(chapter: &str) -> Result<&'static Golden> {
    let all = goldens::all();
    if let Some(exact) = all.iter().find(|g| g.name == chapter) {
        return Ok(exact);
    }
    // A chapter's number: `5`, or the digits after `ch` in `ch05` or `ch05_smooth_shading`.
    let digits = chapter.strip_prefix("ch").unwrap_or(chapter);
    let digits = digits.split('_').next().unwrap_or("");
    let number = digits.parse::<u32>().ok();
    let chapter_named = CHAPTERS
        .iter()
        .find(|c| Some(c.number) == number && (chapter.len() <= 4 || c.name == chapter));
    chapter_named
        .and_then(|c| c.goldens.first().copied())
        .ok_or_else(|| {
            let names: Vec<&str> = all.iter().map(|g| g.name).collect();
            Error::new(format!(
                "--chapters {chapter}: no such chapter image; expected a chapter with a golden \
                 (ch01 … ch06, ch09) or one of {}",
                names.join(", ")
            ))
        })
}

/// Renders the golden `chapter` names (see `golden_for`) at the golden size.
pub fn render_chapter(chapter: &str) -> Result<(&'static str, RgbImage)> {
    let golden = golden_for(chapter)?;
    Ok((golden.name, golden.render()?))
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
