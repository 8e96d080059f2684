//! Chapter 5 — smooth shading: interpolated vertex normals, compared with flat shading and
//! measured against the exact surface normal at every hit.

use super::common::{
    load_shaded, note_color, note_geometry, with_flags_geometry_and_view, DEFAULT_MESH,
};
use super::goldens::{golden_render, golden_teapot, Golden, TOLERANCE};
use crate::error::{Error, Result};
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::Weighting;
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::io::files::{beside, write_image};
use crate::io::picture::{difference_heatmap, side_by_side};
use crate::measure::cost::elapsed_ms;
use crate::measure::image_diff::compare;
use crate::measure::normal_error::normal_errors;
use crate::measure::stats::AngleStats;
use crate::render::camera::render;
use crate::render::scene::Scene;
use crate::render::surface_point::{Interpolation, ShadingNormals};
use std::time::Instant;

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
/// `None` when the scene is not smooth or the mesh has no known surface.
pub fn accuracy(scene: &Scene, width: u32, height: u32) -> Option<Vec<Accuracy>> {
    scene.normals.corners()?;
    let methods = [
        ("flat", ShadingNormals::Flat),
        (
            "smooth_article_uv",
            scene.normals.blended_by(Interpolation::Article),
        ),
        (
            "smooth_barycentric",
            scene.normals.blended_by(Interpolation::Barycentric),
        ),
    ];
    let hits = normal_errors(
        scene,
        width,
        height,
        [&methods[0].1, &methods[1].1, &methods[2].1],
    );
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

/// The smooth teapot: area-weighted vertex normals, true barycentrics.
pub const SMOOTH: Golden = Golden {
    name: "ch05_smooth_shading",
    scene: || {
        Ok(scene(
            golden_teapot()?,
            Weighting::Area,
            Interpolation::Barycentric,
        ))
    },
    picture: golden_render,
    tolerance: TOLERANCE,
};

/// The same normals blended by the tutorial's u/v.
pub const ARTICLE_UV: Golden = Golden {
    name: "ch05_smooth_article_uv",
    scene: || {
        Ok(scene(
            golden_teapot()?,
            Weighting::Area,
            Interpolation::Article,
        ))
    },
    picture: golden_render,
    tolerance: TOLERANCE,
};

/// Runs chapter 5: the smooth image beside the flat one and their difference, the image
/// metrics, and each method's error against the true surface.
pub fn run(
    args: &CommonArgs,
    weighting: Weighting,
    interpolation: Interpolation,
) -> Result<Figures> {
    let mut f = Figures::new("ch05_smooth_shading");
    if args.adaptive.is_some() && interpolation != Interpolation::Barycentric {
        return Err(Error::new(
            "--adaptive plans for barycentric interpolation; --uv article is the tutorial's \
             method, measured beside it in every run (leave out --uv)",
        ));
    }
    // The plan assumes this chapter's weighting, so the budget holds in its own figures.
    let start = Instant::now();
    let mesh = load_shaded(args, DEFAULT_MESH, weighting)?;
    let load_ms = elapsed_ms(start);
    let start = Instant::now();
    let smooth = with_flags_geometry_and_view(scene(mesh, weighting, interpolation), args)?;
    let scene_ms = elapsed_ms(start);
    // The flat scene is the same scene (and hierarchy) without the corner normals: chapter 2's.
    let flat = Scene {
        normals: ShadingNormals::Flat,
        ..smooth.clone()
    };
    let (w, h) = (args.width, args.height);
    let flat_image = render(&flat, w, h, args.samples).to_rgb8();
    let start = Instant::now();
    let smooth_image = render(&smooth, w, h, args.samples).to_rgb8();
    let render_ms = elapsed_ms(start);
    let path = args.out_path("ch05_smooth_shading");
    write_image(&path, &smooth_image)?;
    let comparison_path = beside(&path, "vs_flat", "png");
    let diff = difference_heatmap(&flat_image, &smooth_image);
    write_image(
        &comparison_path,
        &side_by_side(&[
            (&flat_image, "flat"),
            (&smooth_image, "smooth"),
            (&diff, "difference"),
        ]),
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
    note_color(&mut f, &smooth);
    note_geometry(&mut f, args, &smooth);
    super::common::note_scene(&mut f, &smooth);
    // The mesh read (and welded), its normals and hierarchy, its smooth render: what a large
    // OBJ costs end to end (the Mitsuba comparison reads them).
    f.set("load_ms", load_ms)
        .set("scene_ms", scene_ms)
        .set("render_ms", render_ms);
    super::common::export_obj(&mut f, args, &smooth)?;
    f.set("mesh", &smooth.mesh().name)
        .set(
            "tessellation",
            super::common::tessellation_figure(args, DEFAULT_MESH.1),
        )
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
