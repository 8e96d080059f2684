//! Chapter 9's picture: where rays slipped through, marked on the mesh.

use super::{leak_row, TRANSFORMS};
use crate::render::scene::Scene;
use crate::trace::triangle::TriangleTest;

/// Radius of a leak's mark, in pixels.
const DOT_RADIUS: f32 = 1.2;

/// Chapter 9's picture: `scene`'s mesh with the points where rays slipped through marked in
/// red (a soft dot where the point is visible), the watertight test on the left and
/// Möller–Trumbore on the right.
pub fn leak_picture(scene: &Scene, width: u32, height: u32) -> image::RgbImage {
    let base = crate::render::camera::render(scene, width, height, 2).to_rgb8();
    let size = scene.mesh().bounds().extent().length();
    let marked = |method: TriangleTest| {
        let row = leak_row(scene.mesh(), &TRANSFORMS[0], method);
        let mut img = base.clone();
        for p in &row.leaked_at {
            let Some((x, y)) = scene.camera.project(*p, width, height) else {
                continue;
            };
            let (px, py) = (x.floor() as i64, y.floor() as i64);
            if px < 0 || py < 0 || px >= width as i64 || py >= height as i64 {
                continue;
            }
            // Only points the camera sees: nothing in front of them along the pixel's ray (a
            // grazing ray that misses the mesh there still sees the point's edge).
            let ray = scene.camera.ray(x, y, width, height);
            let distance = (*p - scene.camera.eye).length();
            let seen = scene
                .world
                .intersect_mesh(&ray, 0.0, f32::INFINITY, None)
                .is_none_or(|h| h.t() > distance - 0.01 * size);
            if !seen {
                continue;
            }
            // A soft dot, its coverage falling off with distance from the point: a tiny
            // shift of the camera changes it a little, not by whole pixels.
            for qy in (py - 2).max(0)..(py + 3).min(height as i64) {
                for qx in (px - 2).max(0)..(px + 3).min(width as i64) {
                    let d = ((qx as f32 + 0.5 - x).powi(2) + (qy as f32 + 0.5 - y).powi(2)).sqrt();
                    let cover = (DOT_RADIUS + 0.5 - d).clamp(0.0, 1.0);
                    if cover > 0.0 {
                        let q = img.get_pixel_mut(qx as u32, qy as u32);
                        for (c, red) in q.0.iter_mut().zip([230.0, 20.0, 20.0]) {
                            *c = (*c as f32 + (red - *c as f32) * cover).round() as u8;
                        }
                    }
                }
            }
        }
        img
    };
    crate::io::picture::side_by_side(&[
        (&marked(TriangleTest::Watertight), "watertight"),
        (&marked(TriangleTest::MollerTrumbore), "Möller–Trumbore"),
    ])
}
