//! Chapter 10's pictures: each rung rendered with its outline's difference from the exact one
//! marked, the strip of panels, and silhouette error charted against cost.

use super::Row;
use crate::error::Result;
use crate::io::chart::{write_chart, Chart, Series, SeriesLabelPosition};
use crate::io::picture::side_by_side;
use crate::measure::silhouette::world_mask;
use crate::render::camera::render;
use crate::render::scene::Scene;
use crate::trace::world::World;
use image::{Rgb, RgbImage};
use std::path::Path;

/// Where the geometry covers a pixel the exact surface does not: magenta.
pub const OUTSIDE: Rgb<u8> = Rgb([230, 0, 200]);
/// Where the exact surface covers a pixel the geometry does not: cyan.
pub const INSIDE: Rgb<u8> = Rgb([0, 200, 230]);

/// `scene` rendered at `size`, every pixel whose centre ray's hit or miss differs from the exact
/// surface's painted `OUTSIDE` (the geometry sticks out) or `INSIDE` (it falls short). A scene
/// whose mesh has no exact surface is rendered unmarked.
pub fn marked_panel(scene: &Scene, (w, h): (u32, u32), samples: u32) -> RgbImage {
    let mut image = render(scene, w, h, samples).to_rgb8();
    if scene.world.is_exact() {
        return image;
    }
    let Ok(exact) = World::exact(scene.mesh().clone()) else {
        return image;
    };
    let truth = world_mask(&exact, &scene.camera, w, h);
    let mask = world_mask(&scene.world, &scene.camera, w, h);
    for (i, (t, m)) in truth.iter().zip(&mask).enumerate() {
        if t != m {
            let colour = if *m { OUTSIDE } else { INSIDE };
            image.put_pixel(i as u32 % w, i as u32 / w, colour);
        }
    }
    image
}

/// The panels side by side, each with its label.
pub fn strip(panels: &[(RgbImage, String)]) -> RgbImage {
    side_by_side(
        &panels
            .iter()
            .map(|(image, label)| (image, label.as_str()))
            .collect::<Vec<_>>(),
    )
}

/// Silhouette error (per 1000 object pixels) against ns per primary ray, one line per rung
/// through its tessellations; written as PNG and SVG. Points with no error are left off (the
/// axes are logarithmic): the exact surface is the reference, and fine meshes can reach it.
pub fn silhouette_chart(rows: &[Row], exact_ns_per_ray: f64, png: &Path) -> Result<()> {
    let mut series: Vec<Series> = Vec::new();
    // Flat and smooth meshes share one outline: the smooth mesh stands for both.
    let charted = |r: &&Row| r.silhouette_per_mille > 0.0 && r.shading != "flat";
    for r in rows.iter().filter(charted) {
        let g = serde_json::to_value(r.geometry).unwrap_or_default();
        let adaptive = r
            .adaptive_deg
            .map_or(String::new(), |d| format!(", adaptive {d}°"));
        let name = format!("{} {}{adaptive}", g.as_str().unwrap_or(""), r.shading);
        let point = (r.ns_per_ray.max(1e-3), r.silhouette_per_mille);
        match series.iter_mut().find(|s| s.name == name) {
            Some(s) => s.points.push(point),
            None => series.push(Series {
                name,
                points: vec![point],
                line: true,
            }),
        }
    }
    let chart = Chart {
        title: format!(
            "Teapot outline against the exact surface, n = 1 … 16 (exact: {exact_ns_per_ray:.0} ns/ray)"
        ),
        x_label: "ns per primary ray".into(),
        y_label: "silhouette error, pixels per 1000 object pixels".into(),
        series,
        highlight: None,
        legend: SeriesLabelPosition::UpperRight,
    };
    write_chart(&chart, png)
}
