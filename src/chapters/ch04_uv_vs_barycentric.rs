//! Chapter 4 — the tutorial's u/v projection against true barycentrics: where and by how much
//! the tutorial's method is wrong.

use super::common::{curved_mesh, load, note_geometry, DEFAULT_MESH};
use super::goldens::{golden_teapot, Golden, GOLDEN_SIZE, HEATMAP_TOLERANCE};
use crate::error::Result;
use crate::geometry::barycentric::{article_blend, article_uv, barycentric, ArticleUv};
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::Weighting;
use crate::geometry::shapes;
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::io::files::write_image;
use crate::io::picture::heatmap;
use crate::measure::normal_error::{per_hit_pixel, shading_normal_at};
use crate::measure::stats::{angle_deg, AngleStats};
use crate::render::scene::Scene;
use crate::render::surface_point::{hit_corners, Interpolation};
use glam::Vec3;
use image::RgbImage;

/// The heatmap's full scale, in degrees: the teapot's p95 difference at tessellation 8 is
/// well inside it, so the scale shows structure rather than saturating.
pub const HEATMAP_MAX_DEG: f32 = 8.0;

/// What the per-pixel comparison found.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Disagreement {
    /// Which mesh.
    pub surface: String,
    /// Angle between the normal interpolated by the tutorial's u/v and by true barycentrics,
    /// over pixels that hit the mesh.
    #[serde(flatten)]
    pub difference: AngleStats,
    /// Hits where N̂·Û was clamped (P beyond vb's perpendicular).
    pub clamped: usize,
    /// Hits where u + v > 1.
    pub outside: usize,
    /// Hits exactly at vb.
    pub at_vb: usize,
}

/// A smooth-shaded scene of `mesh` with the tutorial's area-weighted vertex normals.
pub fn smooth(mesh: Mesh) -> Scene {
    Scene::smooth(mesh, Weighting::Area, None, Interpolation::Barycentric)
}

/// Per pixel (one ray through each centre): the angle between the two interpolated normals, or
/// `None` where the ray misses the mesh; and the summary.
pub fn difference_map(scene: &Scene, width: u32, height: u32) -> (Vec<Option<f32>>, Disagreement) {
    let barycentric = scene.normals.blended_by(Interpolation::Barycentric);
    let tutorial = scene.normals.blended_by(Interpolation::Article);
    let per_pixel = per_hit_pixel(scene, width, height, "u/v vs bary", |hit, p| {
        let [a, b, c] = hit_corners(scene.mesh(), hit);
        let true_uv = shading_normal_at(scene, hit, p, &barycentric);
        let article = shading_normal_at(scene, hit, p, &tutorial);
        Some((angle_deg(true_uv, article) as f32, article_uv(p, a, b, c)))
    });
    let errors: Vec<f64> = per_pixel.iter().flatten().map(|(e, _)| *e as f64).collect();
    let count =
        |f: fn(&ArticleUv) -> bool| per_pixel.iter().flatten().filter(|(_, uv)| f(uv)).count();
    let summary = Disagreement {
        surface: scene.mesh().name.clone(),
        difference: AngleStats::of(&errors),
        clamped: count(|uv| uv.clamped),
        outside: count(|uv| uv.outside),
        at_vb: count(|uv| uv.at_vb),
    };
    (
        per_pixel.iter().map(|p| p.map(|(e, _)| e)).collect(),
        summary,
    )
}

/// Chapter 4's picture of a smooth scene: the heatmap of the two normals' difference.
pub fn heatmap_picture(scene: &Scene, width: u32, height: u32) -> RgbImage {
    let (map, _) = difference_map(scene, width, height);
    heatmap(&map, width, height, HEATMAP_MAX_DEG, "°")
}

/// The teapot's heatmap at the golden size.
pub const GOLDEN: Golden = Golden {
    name: "ch04_uv_vs_barycentric",
    scene: || Ok(smooth(golden_teapot()?)),
    picture: |scene| heatmap_picture(scene, GOLDEN_SIZE.0, GOLDEN_SIZE.1),
    tolerance: HEATMAP_TOLERANCE,
};

/// One row of the error-against-angle table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct AngleRow {
    /// The triangle's angle at vb (|U| = |V| = 1).
    pub angle_at_vb_deg: f64,
    /// Largest |u − b0| or |v − b2| over a grid of interior points.
    pub max_uv_error: f64,
    /// Mean of that error.
    pub mean_uv_error: f64,
    /// Largest angle between the two blended normals (corner normals 20° apart).
    pub max_normal_error_deg: f64,
    /// Share of the points whose u/v fall outside the triangle (u + v > 1).
    pub outside_fraction: f64,
    /// Share of the points where the projection was clamped.
    pub clamped_fraction: f64,
}

/// The tutorial's error as a function of the angle at vb: for each angle, a triangle with unit
/// legs and 171 interior points on a barycentric grid.
pub fn angle_table() -> Vec<AngleRow> {
    (2..=10)
        .map(|k| {
            let theta = (15.0 * k as f64).to_radians() as f32;
            let (vb, va, vc) = (
                Vec3::ZERO,
                Vec3::X,
                Vec3::new(theta.cos(), theta.sin(), 0.0),
            );
            // Corner normals leaning 20° towards their own corner, so a wrong blend shows.
            let lean = |d: Vec3| (Vec3::Z + d * 20f32.to_radians().tan()).normalize();
            let (na, nb, nc) = (lean(va), Vec3::Z, lean(vc));
            let (mut uv_errors, mut normal_max, mut outside, mut clamped) =
                (Vec::new(), 0.0f64, 0, 0);
            const STEPS: usize = 20;
            for i in 1..STEPS {
                for j in 1..STEPS - i {
                    let (w0, w2) = (i as f32 / STEPS as f32, j as f32 / STEPS as f32);
                    let p = va * w0 + vb * (1.0 - w0 - w2) + vc * w2;
                    let truth = barycentric(p, va, vb, vc).expect("a proper triangle");
                    let uv = article_uv(p, va, vb, vc);
                    uv_errors.push(((uv.u - truth[0]).abs().max((uv.v - truth[2]).abs())) as f64);
                    let blend_true = na * truth[0] + nb * truth[1] + nc * truth[2];
                    let blend_article = article_blend(&uv, na, nb, nc);
                    normal_max = normal_max.max(angle_deg(blend_true, blend_article));
                    outside += uv.outside as usize;
                    clamped += uv.clamped as usize;
                }
            }
            let n = uv_errors.len() as f64;
            AngleRow {
                angle_at_vb_deg: 15.0 * k as f64,
                max_uv_error: uv_errors.iter().cloned().fold(0.0, f64::max),
                mean_uv_error: uv_errors.iter().sum::<f64>() / n,
                max_normal_error_deg: normal_max,
                outside_fraction: outside as f64 / n,
                clamped_fraction: clamped as f64 / n,
            }
        })
        .collect()
}

/// The human table for `angle_table`.
pub fn angle_table_text(rows: &[AngleRow]) -> String {
    let mut out = format!(
        "  {:>9} {:>10} {:>11} {:>14} {:>9} {:>9}\n",
        "angle_vb", "max_uv_err", "mean_uv_err", "max_normal_deg", "outside", "clamped"
    );
    for r in rows {
        out += &format!(
            "  {:>9.0} {:>10.4} {:>11.4} {:>14.3} {:>9.3} {:>9.3}\n",
            r.angle_at_vb_deg,
            r.max_uv_error,
            r.mean_uv_error,
            r.max_normal_error_deg,
            r.outside_fraction,
            r.clamped_fraction
        );
    }
    out
}

/// Runs chapter 4: the teapot's heatmap, the right-angle mesh where the method is exact, and the
/// error against the angle at vb.
pub fn run(args: &CommonArgs) -> Result<Figures> {
    let mut f = Figures::new("ch04_uv_vs_barycentric");
    let scene =
        smooth(curved_mesh(load(args, DEFAULT_MESH)?, args, "chapter 4")?).seen_from(args.view);
    let (map, teapot) = difference_map(&scene, args.width, args.height);
    let path = args.out_path("ch04_uv_vs_barycentric");
    write_image(
        &path,
        &heatmap(&map, args.width, args.height, HEATMAP_MAX_DEG, "°"),
    )?;
    let right = smooth(shapes::right_angle_cylinder(
        args.tessellation_or(DEFAULT_MESH.1),
    )?);
    let (_, right_summary) = difference_map(&right, args.width, args.height);
    let rows = angle_table();
    note_geometry(&mut f, args, &scene);
    super::common::export_obj(&mut f, args, &scene)?;
    f.set(
        "tessellation",
        super::common::tessellation_figure(args, DEFAULT_MESH.1),
    )
    .set("teapot_mean_deg", teapot.difference.mean_deg)
    .set("surfaces", [&teapot, &right_summary])
    .set(
        "exact_when",
        "the triangle's angle at vb is 90 degrees (U and V perpendicular)",
    )
    .set_with_table("error_by_angle_at_vb", &rows, angle_table_text(&rows))
    .set("image", path.display().to_string())
    .set("heatmap_max_deg", HEATMAP_MAX_DEG);
    Ok(f)
}
