//! Chapter 11's picture: the smooth render with the mesh's wireframe drawn over it, so that a
//! reader sees where the triangles went.

use crate::io::picture::side_by_side;
use crate::render::camera::{par_pixels, render};
use crate::render::scene::Scene;
use crate::trace::world::WorldHit;
use image::{Rgb, RgbImage};

/// Lines this many pixels wide, with a one-pixel ramp on each side: anti-aliased, so that a
/// rounding-sized move shifts a line's shade a little instead of flipping whole pixels.
const LINE_PX: f32 = 0.6;

/// The wire colour: dark, so that it reads on the red glaze and the pale ground.
const WIRE: [f32; 3] = [20.0, 20.0, 28.0];

/// `scene` rendered at `width × height` with every visible triangle edge drawn, each pixel's
/// wire coverage averaged over the same `samples × samples` rays as its render (so outlines
/// stay anti-aliased): a ray covers the wire when its hit lies within half a line width of
/// its triangle's edge, measured in the image.
pub fn wireframe(scene: &Scene, width: u32, height: u32, samples: u32) -> RgbImage {
    let mut image = render(scene, width, height, samples).to_rgb8();
    let mesh = scene.mesh();
    let camera = scene.camera;
    let s = samples.max(1);
    let cover_at = |x: f32, y: f32| -> f32 {
        let ray = camera.ray(x, y, width, height);
        let Some(WorldHit::Triangle(hit)) =
            scene.world.intersect_mesh(&ray, 0.0, f32::INFINITY, None)
        else {
            return 0.0;
        };
        let screen = mesh
            .corners(hit.triangle as usize)
            .map(|p| camera.project(p, width, height));
        let [Some(a), Some(b), Some(c)] = screen else {
            return 0.0;
        };
        // Twice the triangle's area in the image over an edge's length there is the corner's
        // height above that edge; its barycentric scales it to the hit.
        let area2 = ((b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)).abs();
        let length =
            |p: (f32, f32), q: (f32, f32)| ((p.0 - q.0).powi(2) + (p.1 - q.1).powi(2)).sqrt();
        let opposite = [length(b, c), length(c, a), length(a, b)];
        let distance = (0..3)
            .map(|k| hit.barycentric[k] * area2 / opposite[k].max(1e-6))
            .fold(f32::INFINITY, f32::min);
        // Full wire within half the width, fading to none a pixel further out.
        (LINE_PX * 0.5 + 1.0 - distance).clamp(0.0, 1.0)
    };
    let coverage = par_pixels(width, height, "wireframe", |x, y| {
        let mut sum = 0.0;
        for i in 0..s {
            for j in 0..s {
                let sx = x as f32 + (j as f32 + 0.5) / s as f32;
                let sy = y as f32 + (i as f32 + 0.5) / s as f32;
                sum += cover_at(sx, sy);
            }
        }
        sum / (s * s) as f32
    });
    for (i, c) in coverage.iter().enumerate() {
        // At most 75% wire, so that the shading still shows through.
        let cover = 0.75 * c;
        if cover > 0.0 {
            let (x, y) = (i as u32 % width, i as u32 / width);
            let p = image.get_pixel_mut(x, y);
            *p = Rgb(std::array::from_fn(|k| {
                (cover * WIRE[k] + (1.0 - cover) * p.0[k] as f32).round() as u8
            }));
        }
    }
    image
}

/// Two teapot scenes wireframed side by side, each panel `panel` pixels and labelled.
pub fn wire_pair(scenes: [(&Scene, &str); 2], panel: (u32, u32), samples: u32) -> RgbImage {
    let [a, b] = scenes.map(|(s, _)| wireframe(s, panel.0, panel.1, samples));
    side_by_side(&[(&a, scenes[0].1), (&b, scenes[1].1)])
}
