//! Chapter 5 — smooth shading: interpolated vertex normals, compared with flat shading and
//! measured against the exact surface normal at every hit.

use super::{load, DEFAULT_MESH};
use crate::cli::CommonArgs;
use crate::error::Result;
use crate::figures::Figures;
use crate::golden::{compare, difference_heatmap};
use crate::mesh::Mesh;
use crate::normals::Weighting;
use crate::output::{beside, write_png};
use crate::picture::side_by_side;
use crate::render::{par_pixels, render};
use crate::scene::{Interpolation, Scene};
use crate::shading::{shading_normal, Normals};
use crate::stats::{angle_deg, AngleStats};

/// The smooth scene: corner normals by `weighting`, blended by `interpolation`.
pub fn scene(mesh: Mesh, weighting: Weighting, interpolation: Interpolation) -> Scene {
    Scene::smooth(mesh, weighting, None, interpolation)
}

/// One method's error against the exact surface normal.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Accuracy {
    /// flat, smooth_article_uv or smooth_barycentric.
    pub method: &'static str,
    /// Angle between the method's shading normal and the exact normal at each hit pixel.
    #[serde(flatten)]
    pub error: AngleStats,
}

/// For every pixel centre that hits the mesh, the angle between each method's shading normal
/// and the exact surface normal there (for the teapot: the patch at the blended (u, v)).
/// `None` when the mesh has no known surface.
pub fn accuracy(scene: &Scene, width: u32, height: u32) -> Option<Vec<Accuracy>> {
    let corners = scene.corner_normals.as_deref()?;
    let methods = [
        ("flat", Normals::Flat),
        ("smooth_article_uv", Normals::ArticleUv(corners)),
        ("smooth_barycentric", Normals::Interpolated(corners)),
    ];
    let per_pixel = par_pixels(width, height, "accuracy", |x, y| {
        let hit = scene.primary_hit(x, y, width, height)?;
        let (tri, bary, p) = (hit.triangle, hit.barycentric, hit.position);
        let truth = scene.mesh.surface.normal_at(tri, bary, p)?;
        Some(methods.map(|(_, m)| angle_deg(shading_normal(&scene.mesh, tri, bary, p, m), truth)))
    });
    let hits: Vec<[f64; 3]> = per_pixel.into_iter().flatten().collect();
    if hits.is_empty() {
        return None;
    }
    Some(
        methods
            .iter()
            .enumerate()
            .map(|(k, (name, _))| Accuracy {
                method: name,
                error: AngleStats::of(&hits.iter().map(|h| h[k]).collect::<Vec<_>>()),
            })
            .collect(),
    )
}

/// Runs chapter 5: the smooth image beside the flat one and their difference, the image
/// metrics, and each method's error against the true surface.
pub fn run(
    args: &CommonArgs,
    weighting: Weighting,
    interpolation: Interpolation,
) -> Result<Figures> {
    let mut f = Figures::new("ch05_smooth_shading");
    let mesh = load(args, DEFAULT_MESH)?;
    let smooth = scene(mesh, weighting, interpolation);
    // The flat scene is the same scene (and hierarchy) without the corner normals: chapter 2's.
    let flat = Scene {
        corner_normals: None,
        ..smooth.clone()
    };
    let (w, h) = (args.width, args.height);
    let flat_image = render(&flat, w, h, args.samples).to_rgb8();
    let smooth_image = render(&smooth, w, h, args.samples).to_rgb8();
    let path = args.out_path("ch05_smooth_shading");
    write_png(&path, &smooth_image)?;
    let comparison_path = beside(&path, "vs_flat", "png");
    let diff = difference_heatmap(&flat_image, &smooth_image);
    write_png(
        &comparison_path,
        &side_by_side(&[&flat_image, &smooth_image, &diff]),
    )?;
    let accuracy = accuracy(&smooth, w, h);
    let mean_of = |m: &str| {
        accuracy
            .as_ref()
            .and_then(|a| a.iter().find(|x| x.method == m))
            .map(|x| x.error.mean_deg)
    };
    f.set("flat_mean_deg", mean_of("flat")).set(
        "smooth_mean_deg",
        mean_of(if interpolation == Interpolation::Article {
            "smooth_article_uv"
        } else {
            "smooth_barycentric"
        }),
    );
    f.set("mesh", &smooth.mesh.name)
        .set("tessellation", args.tessellation_or(DEFAULT_MESH.1))
        .set("weighting", weighting)
        .set("interpolation", interpolation)
        .set(
            "flat_vs_smooth",
            compare(&flat_image, &smooth_image)?.rounded(),
        )
        .set("accuracy", &accuracy)
        .set("image", path.display().to_string())
        .set("comparison_image", comparison_path.display().to_string());
    Ok(f)
}
