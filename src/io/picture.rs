//! Pictures of figures: heatmaps with a legend, and labelled images side by side.

use crate::io::label::{labelled, text_at};
use image::{Rgb, RgbImage};

/// Height of the legend strip under a heatmap, in pixels: the colour ramp, then its ticks.
pub const LEGEND_HEIGHT: u32 = RAMP_HEIGHT + 2 + LEGEND_TEXT_PX as u32 + 3;
/// The colour ramp's height in the legend.
const RAMP_HEIGHT: u32 = 6;
/// The legend's text height, in pixels.
const LEGEND_TEXT_PX: f32 = 11.0;

/// A heatmap of per-pixel values from 0 to `max` in `unit` (black = 0, then blue, yellow,
/// red = `max`; `None` is a dark grey background), with a legend strip marked at 0, ¼, ½, ¾
/// and all of `max`, the last mark carrying the unit ("10°", "255 levels").
pub fn heatmap(values: &[Option<f32>], width: u32, height: u32, max: f32, unit: &str) -> RgbImage {
    let mut out = RgbImage::from_pixel(width, height + LEGEND_HEIGHT, Rgb([0, 0, 0]));
    for (i, v) in values.iter().enumerate().take((width * height) as usize) {
        let (x, y) = (i as u32 % width, i as u32 / width);
        let color = v.map_or(Rgb([40, 40, 40]), |v| heat(v / max));
        out.put_pixel(x, y, color);
    }
    for x in 0..width {
        let t = x as f32 / width.saturating_sub(1).max(1) as f32;
        for y in height..height + RAMP_HEIGHT {
            out.put_pixel(x, y, heat(t));
        }
    }
    for quarter in 0..=4u32 {
        let x = quarter * width.saturating_sub(1) / 4;
        let value = max * quarter as f32 / 4.0;
        let mut label = if value.fract() == 0.0 {
            format!("{value}")
        } else {
            format!("{value:.1}")
        };
        if quarter == 4 {
            label.push_str(unit);
        }
        text_at(
            &mut out,
            x,
            height + RAMP_HEIGHT + 1,
            &label,
            LEGEND_TEXT_PX,
        );
    }
    out
}

/// The heatmap's colour ramp over `t` in [0, 1]: exactly 0 is black; small values already show.
pub fn heat(t: f32) -> Rgb<u8> {
    if t.is_nan() || t <= 0.0 {
        return Rgb([0, 0, 0]);
    }
    let t = t.min(1.0).sqrt();
    let stops = [
        (0.0, [20.0, 30.0, 160.0]),
        (0.5, [250.0, 220.0, 40.0]),
        (1.0, [230.0, 30.0, 20.0]),
    ];
    let k = if t < 0.5 { 0 } else { 1 };
    let ((t0, c0), (t1, c1)) = (stops[k], stops[k + 1]);
    let f = (t - t0) / (t1 - t0);
    Rgb(std::array::from_fn(|i| (c0[i] + (c1[i] - c0[i]) * f) as u8))
}

/// Panels placed left to right with a 4-pixel gap, top-aligned on black, each with its label
/// drawn in its top-left corner: a reader never has to guess which panel is which.
pub fn side_by_side(panels: &[(&RgbImage, &str)]) -> RgbImage {
    const GAP: u32 = 4;
    let width = panels.iter().map(|p| p.0.width()).sum::<u32>()
        + GAP * panels.len().saturating_sub(1) as u32;
    let height = panels.iter().map(|p| p.0.height()).max().unwrap_or(0);
    let mut out = RgbImage::new(width, height);
    let mut left = 0;
    for (img, text) in panels {
        image::imageops::replace(&mut out, &labelled(img, text), left as i64, 0);
        left += img.width() + GAP;
    }
    out
}

/// A heatmap of the per-pixel largest channel difference, 0 to 255 levels, with its legend.
pub fn difference_heatmap(a: &RgbImage, b: &RgbImage) -> RgbImage {
    let values: Vec<Option<f32>> = a
        .enumerate_pixels()
        .map(|(x, y, pa)| {
            Some(
                b.get_pixel_checked(x, y)
                    .map_or(255, |pb| crate::measure::image_diff::channel_diff(pa, pb))
                    as f32,
            )
        })
        .collect();
    heatmap(&values, a.width(), a.height(), 255.0, " levels")
}

/// FLIP's error map in its magma colours, as FLIP's own tool shows it.
pub fn flip_image(expected: &RgbImage, actual: &RgbImage) -> RgbImage {
    let (w, h) = expected.dimensions();
    let colored = crate::measure::image_diff::flip_map(expected, actual)
        .apply_color_lut(&nv_flip::magma_lut());
    RgbImage::from_raw(w, h, colored.to_vec()).unwrap_or_else(|| RgbImage::new(w, h))
}
