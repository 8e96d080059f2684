//! What each chapter renders and measures, one file per chapter named like its binary
//! (`chapters/ch01_cross_product.rs` parses flags; `src/chapters/ch01_cross_product.rs` holds
//! the scene and the figures). The binaries, the golden tests and the tour all call these.

pub mod ch01_cross_product;
pub mod ch02_flat_shading;
pub mod ch03_vertex_normals;
pub mod ch04_uv_vs_barycentric;
pub mod ch05_smooth_shading;
pub mod ch06_reflective;
pub mod ch07_speed_vs_accuracy;
pub mod ch08_acceleration;
pub mod ch09_stability;

use crate::cli::CommonArgs;
use crate::error::Result;
use crate::figures::Figures;
use crate::mesh::{Bounds, Mesh};
use crate::normals::Weighting;
use crate::output::write_png;
use crate::render::render;
use crate::scene::{Interpolation, Scene};
use crate::surface::Surface;
use glam::Vec3;
use std::f64::consts::PI;
use std::time::Instant;
/// The exact area of the surface a mesh approximates, when it is known.
pub fn limit_surface_area(mesh: &Mesh) -> Option<f64> {
    match &mesh.surface {
        Surface::Unknown => None,
        Surface::Sphere { radius, .. } => Some(4.0 * PI * (*radius as f64).powi(2)),
        Surface::Torus { major, minor, .. } => Some(4.0 * PI * PI * *major as f64 * *minor as f64),
        Surface::Patches { patches, .. } => Some(patches.iter().map(|p| p.area(8)).sum()),
    }
}

/// The bounds of the exact surface behind a mesh (Bézier patches sampled 64 × 64 each).
pub fn limit_bounds(mesh: &Mesh) -> Option<Bounds> {
    let Surface::Patches { patches, .. } = &mesh.surface else {
        return None;
    };
    let (mut min, mut max) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for patch in patches.iter() {
        for i in 0..=64 {
            for j in 0..=64 {
                let p = patch.evaluate(i as f64 / 64.0, j as f64 / 64.0).0.as_vec3();
                (min, max) = (min.min(p), max.max(p));
            }
        }
    }
    Some(Bounds { min, max })
}

/// Renders `scene` as `args` ask, writes the PNG to `args.out_path(chapter)`, and records the
/// image's figures (path, size, rays per pixel, time).
pub fn render_and_write(
    scene: &Scene,
    args: &CommonArgs,
    chapter: &str,
    figures: &mut Figures,
) -> Result<()> {
    let start = Instant::now();
    let image = render(scene, args.width, args.height, args.samples).to_rgb8();
    let render_ms = start.elapsed().as_secs_f64() * 1e3;
    let path = args.out_path(chapter);
    write_png(&path, &image)?;
    figures
        .set("image", path.display().to_string())
        .set("width", args.width)
        .set("height", args.height)
        .set("samples_per_pixel", args.samples * args.samples)
        .set("render_ms", render_ms);
    Ok(())
}

/// The teapot at tessellation 8: the mesh most chapters use unless told otherwise.
pub const DEFAULT_MESH: (&str, u32) = ("teapot", 8);

/// Loads the mesh `args` name (or `default`), printing the loader's warnings to stderr.
pub fn load(args: &CommonArgs, default: (&str, u32)) -> Result<Mesh> {
    let loaded = crate::cli::load_mesh(args.mesh_or(default.0), args.tessellation_or(default.1))?;
    loaded
        .warnings
        .iter()
        .for_each(|w| eprintln!("warning: {w}"));
    Ok(loaded.mesh)
}

/// A chapter as the tour sees it: its name, how to run it, and the figure that sums it up.
pub struct Chapter {
    /// The binary's name, e.g. `ch01_cross_product`.
    pub name: &'static str,
    /// Runs the chapter with the shared flags (its own flags at their defaults).
    pub run: fn(&CommonArgs) -> Result<Figures>,
    /// The key in its figures that sums it up.
    pub key_figure: &'static str,
    /// Its idea in a sentence (for the tour and the report).
    pub idea: &'static str,
}

/// Every chapter, in order.
pub const CHAPTERS: &[Chapter] = &[
    Chapter {
        name: "ch01_cross_product",
        run: ch01_cross_product::run,
        key_figure: "area_error_percent",
        idea: "A triangle's face normal is the cross product of two edges; its winding decides which way it points.",
    },
    Chapter {
        name: "ch02_flat_shading",
        run: ch02_flat_shading::run,
        key_figure: "render_ms",
        idea: "One normal per triangle: Phong lighting shows every facet of the teapot.",
    },
    Chapter {
        name: "ch03_vertex_normals",
        run: |a| ch03_vertex_normals::run(a, ch03_vertex_normals::DEFAULT_CREASE_DEG),
        key_figure: "two_sided_sheet_fallbacks",
        idea: "A vertex normal is the sum of its faces' normals; the weights (uniform, area, angle, Max) decide how good it is.",
    },
    Chapter {
        name: "ch04_uv_vs_barycentric",
        run: ch04_uv_vs_barycentric::run,
        key_figure: "teapot_mean_deg",
        idea: "The tutorial's u/v (acos of a projection) against true barycentric coordinates: where and by how much it is wrong.",
    },
    Chapter {
        name: "ch05_smooth_shading",
        run: |a| ch05_smooth_shading::run(a, Weighting::Area, Interpolation::Barycentric),
        key_figure: "smooth_mean_deg",
        idea: "Corner normals blended across each triangle: the facets vanish, the silhouette stays polygonal.",
    },
    Chapter {
        name: "ch06_reflective",
        run: |a| {
            ch06_reflective::run(
                a,
                ch06_reflective::DEFAULT_REFLECTANCE,
                crate::scene::DEFAULT_DEPTH,
            )
        },
        key_figure: "robust_acne_pixels",
        idea: "A mirror teapot, and secondary rays that stay stable: robust offsets, reflections bent above the surface, Hanika's terminator fix.",
    },
    Chapter {
        name: "ch07_speed_vs_accuracy",
        run: |a| ch07_speed_vs_accuracy::run(a, None, ch07_speed_vs_accuracy::DEFAULT_REPS),
        key_figure: "cheapest_within_1_deg",
        idea: "Every method at every tessellation, cost against error, the Pareto front and the cheapest point within a budget.",
    },
    Chapter {
        name: "ch08_acceleration",
        // The tour sweeps up to 10^5 triangles; the chapter alone goes to 10^6.
        run: |a| ch08_acceleration::run(a, Some(100_000), false, 3),
        key_figure: "largest_teapot_bvh_speedup",
        idea: "Brute force against a BVH, from 100 to a million triangles, beside Embree.",
    },
    Chapter {
        name: "ch09_stability",
        run: ch09_stability::run,
        key_figure: "watertight_leaks",
        idea: "Rays aimed exactly where methods fail: shared edges and vertices, far from the origin, at tiny and huge scales.",
    },
];

/// Golden images are small so the suite stays fast: 256 × 192, 2 × 2 rays per pixel, the
/// teapot at tessellation 8.
pub const GOLDEN_SIZE: (u32, u32) = (256, 192);
/// Rays per pixel along each axis in golden renders.
pub const GOLDEN_SAMPLES: u32 = 2;
/// Teapot tessellation in golden renders.
pub const GOLDEN_TESSELLATION: u32 = 8;

/// Every golden image, in chapter order.
pub const GOLDEN_NAMES: &[&str] = &[
    "ch01_cross_product",
    "ch02_flat_shading",
    "ch03_cube_no_crease",
    "ch03_cube_crease",
    "ch04_uv_vs_barycentric",
    "ch05_smooth_shading",
    "ch05_smooth_article_uv",
    "ch06_reflective_flat",
    "ch06_reflective_smooth",
    "ch06_below_surface_unbent",
    "ch06_terminator_flat",
    "ch06_terminator_hanika",
    "ch09_leaks",
];

/// The tolerance golden `name` is checked with: heatmaps have their own (see `golden.rs`).
pub fn golden_tolerance(name: &str) -> crate::golden::Tolerance {
    if name == "ch04_uv_vs_barycentric" {
        crate::golden::HEATMAP_TOLERANCE
    } else {
        crate::golden::TOLERANCE
    }
}

/// The scene of golden image `name`.
pub fn golden_scene(name: &str) -> crate::error::Result<Scene> {
    let teapot = || crate::teapot::teapot(GOLDEN_TESSELLATION);
    Ok(match name {
        "ch01_cross_product" => ch01_cross_product::scene(teapot()?),
        "ch02_flat_shading" => ch02_flat_shading::scene(teapot()?),
        "ch03_cube_no_crease" => ch03_vertex_normals::cube_scene(None)?,
        "ch03_cube_crease" => {
            ch03_vertex_normals::cube_scene(Some(ch03_vertex_normals::DEFAULT_CREASE_DEG))?
        }
        "ch04_uv_vs_barycentric" => ch04_uv_vs_barycentric::smooth(teapot()?),
        "ch05_smooth_shading" => {
            ch05_smooth_shading::scene(teapot()?, Weighting::Area, Interpolation::Barycentric)
        }
        "ch05_smooth_article_uv" => {
            ch05_smooth_shading::scene(teapot()?, Weighting::Area, Interpolation::Article)
        }
        "ch06_reflective_flat" | "ch06_reflective_smooth" => ch06_reflective::scene(
            teapot()?,
            name.ends_with("smooth"),
            ch06_reflective::DEFAULT_REFLECTANCE,
            crate::scene::DEFAULT_DEPTH,
        ),
        "ch06_below_surface_unbent" => Scene {
            bend_reflections: false,
            ..ch06_reflective::scene(
                teapot()?,
                true,
                ch06_reflective::DEFAULT_REFLECTANCE,
                crate::scene::DEFAULT_DEPTH,
            )
        },
        "ch06_terminator_flat" | "ch06_terminator_hanika" => ch06_reflective::terminator_scene(
            crate::teapot::teapot(ch06_reflective::TERMINATOR_IMAGE_TESSELLATION)?,
            if name.ends_with("hanika") {
                crate::scene::Terminator::Hanika
            } else {
                crate::scene::Terminator::Flat
            },
        ),
        "ch09_leaks" => ch09_stability::picture_scene(teapot()?),
        other => {
            return Err(crate::error::Error::new(format!(
                "no golden image named '{other}'"
            )))
        }
    })
}

/// Renders golden image `name` at the golden size.
pub fn render_golden(name: &str) -> crate::error::Result<image::RgbImage> {
    Ok(render_golden_scene(name, &golden_scene(name)?))
}

/// Renders `scene` the way golden `name` is made (a possibly altered copy of its scene, for
/// tests that perturb it). Chapter 4's golden is its heatmap.
pub fn render_golden_scene(name: &str, scene: &Scene) -> image::RgbImage {
    let (w, h) = GOLDEN_SIZE;
    if name == "ch04_uv_vs_barycentric" {
        let (map, _) = ch04_uv_vs_barycentric::difference_map(scene, w, h);
        return crate::picture::heatmap(&map, w, h, ch04_uv_vs_barycentric::HEATMAP_MAX_DEG);
    }
    if name == "ch09_leaks" {
        return ch09_stability::leak_picture(scene, w, h);
    }
    crate::render::render(scene, w, h, GOLDEN_SAMPLES).to_rgb8()
}
