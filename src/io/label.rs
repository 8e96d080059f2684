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

/// A line of text laid out in DejaVu Sans at `size` pixels: its glyphs, its width and height.
struct Line {
    font: FontRef<'static>,
    glyphs: Vec<ab_glyph::Glyph>,
    width: f32,
    height: f32,
}

impl Line {
    /// `text` laid out along one line, with kerning; `None` only if the embedded font fails
    /// to parse, which it never does (a label is never worth a panic).
    fn new(text: &str, size: f32) -> Option<Line> {
        let font = FontRef::try_from_slice(FONT).ok()?;
        let scaled = font.as_scaled(PxScale::from(size));
        let (mut x, mut previous, mut glyphs) = (0.0f32, None, Vec::new());
        for c in text.chars() {
            let id = scaled.glyph_id(c);
            if let Some(p) = previous {
                x += scaled.kern(p, id);
            }
            glyphs.push(id.with_scale_and_position(size, point(x, scaled.ascent())));
            x += scaled.h_advance(id);
            previous = Some(id);
        }
        let height = scaled.height();
        Some(Line {
            font,
            glyphs,
            width: x,
            height,
        })
    }

    /// Blends the glyphs in white into `image` with the line's top-left corner at (`x`, `y`);
    /// whatever falls outside the image is cut.
    fn draw(&self, image: &mut RgbImage, x: i64, y: i64) {
        for g in &self.glyphs {
            let Some(outline) = self.font.outline_glyph(g.clone()) else {
                continue; // A space has no outline.
            };
            let bounds = outline.px_bounds();
            outline.draw(|gx, gy, coverage| {
                let px = bounds.min.x as i64 + gx as i64 + x;
                let py = bounds.min.y as i64 + gy as i64 + y;
                if px >= 0 && py >= 0 && (px as u32) < image.width() && (py as u32) < image.height()
                {
                    let p = image.get_pixel_mut(px as u32, py as u32);
                    let c = coverage.clamp(0.0, 1.0);
                    *p = Rgb(p
                        .0
                        .map(|v| (v as f32 + (255.0 - v as f32) * c).round() as u8));
                }
            });
        }
    }
}

/// Draws `text` at the image's top-left corner, white on a dark box (70% black over the
/// picture), so it reads on any background. Text wider than the image is cut at its edge.
pub fn label(image: &mut RgbImage, text: &str) {
    let Some(line) = Line::new(text, TEXT_PX) else {
        return;
    };
    let (w, h) = (
        line.width.ceil() as u32 + 2 * PAD,
        line.height.ceil() as u32 + 2 * PAD,
    );
    for y in 0..h.min(image.height()) {
        for x in 0..w.min(image.width()) {
            let p = image.get_pixel_mut(x, y);
            p.0 = p.0.map(|c| (c as f32 * 0.3).round() as u8);
        }
    }
    line.draw(image, PAD as i64, PAD as i64);
}

/// Draws `text` in white, `size` pixels tall, centred on `centre_x` but kept inside the image,
/// its top at `y` (for the ticks of a legend).
pub fn text_at(image: &mut RgbImage, centre_x: u32, y: u32, text: &str, size: f32) {
    let Some(line) = Line::new(text, size) else {
        return;
    };
    let width = line.width.ceil() as i64;
    let left = (centre_x as i64 - width / 2).clamp(0, (image.width() as i64 - width).max(0));
    line.draw(image, left, y as i64);
}

/// A copy of `image` with `text` as its label.
pub fn labelled(image: &RgbImage, text: &str) -> RgbImage {
    let mut out = image.clone();
    label(&mut out, text);
    out
}
