//! Labels in pictures: a line of text drawn into an image, in the DejaVu Sans the charts embed,
//! so every panel of a multi-panel picture says what it is ("flat, n = 2", "exact").

use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use image::{Rgb, RgbImage};

/// DejaVu Sans, the charts' font, embedded so labels look the same on every machine.
static FONT: &[u8] = include_bytes!("fonts/DejaVuSans.ttf");

/// Label text height in pixels: legible at the 256 × 192 golden size and above.
const TEXT_PX: f32 = 12.0;
/// Padding around the text inside its box, in pixels.
const PAD: u32 = 3;

/// Draws `text` at the image's top-left corner, white on a dark box (70% black over the
/// picture), so it reads on any background. Text wider than the image is cut at its edge.
pub fn label(image: &mut RgbImage, text: &str) {
    let Ok(font) = FontRef::try_from_slice(FONT) else {
        return; // The embedded font always parses; a label is never worth a panic.
    };
    let font = font.as_scaled(PxScale::from(TEXT_PX));
    // Lay the glyphs out along one line, with kerning.
    let mut x = 0.0f32;
    let mut glyphs = Vec::new();
    let mut previous = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = previous {
            x += font.kern(p, id);
        }
        glyphs.push(id.with_scale_and_position(TEXT_PX, point(x, font.ascent())));
        x += font.h_advance(id);
        previous = Some(id);
    }
    let (w, h) = (
        x.ceil() as u32 + 2 * PAD,
        font.height().ceil() as u32 + 2 * PAD,
    );
    // Darken the box, then blend the glyphs' coverage in white.
    for y in 0..h.min(image.height()) {
        for x in 0..w.min(image.width()) {
            let p = image.get_pixel_mut(x, y);
            p.0 = p.0.map(|c| (c as f32 * 0.3).round() as u8);
        }
    }
    for g in glyphs {
        let Some(outline) = font.outline_glyph(g) else {
            continue; // A space has no outline.
        };
        let bounds = outline.px_bounds();
        outline.draw(|gx, gy, coverage| {
            let px = bounds.min.x as i64 + gx as i64 + PAD as i64;
            let py = bounds.min.y as i64 + gy as i64 + PAD as i64;
            if px >= 0 && py >= 0 && (px as u32) < image.width() && (py as u32) < image.height() {
                let p = image.get_pixel_mut(px as u32, py as u32);
                let c = coverage.clamp(0.0, 1.0);
                *p = Rgb(p
                    .0
                    .map(|v| (v as f32 + (255.0 - v as f32) * c).round() as u8));
            }
        });
    }
}

/// A copy of `image` with `text` as its label.
pub fn labelled(image: &RgbImage, text: &str) -> RgbImage {
    let mut out = image.clone();
    label(&mut out, text);
    out
}
