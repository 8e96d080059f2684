//! Chapter 6 — the reflective material: a mirror teapot beside two spheres on a checkered
//! ground (the tutorial's figs. 3 and 4), and the three ways secondary rays go wrong, each
//! counted and fixed: acne (rays that hit the triangle they leave), reflections that point
//! into the surface, and the shadow terminator of coarse smooth meshes.

use super::common::{load, note_geometry, with_flags_geometry_and_view, DEFAULT_MESH};
use super::goldens::{golden_render, golden_teapot, Golden, TOLERANCE};
use crate::error::Result;
use crate::geometry::bounds::Bounds;
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::Weighting;
use crate::geometry::teapot::teapot;
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::io::files::{beside, write_image};
use crate::io::picture::{difference_heatmap, side_by_side};
use crate::render::camera::{encode_image, encode_srgb, par_pixels, par_tiles, render, tile_rays};
use crate::render::material::{bend_above, reflect, Phong};
use crate::render::path_log::PathLog;
use crate::render::scene::{framing_camera, Light, Scene};
use crate::render::settings::{Terminator, DEFAULT_DEPTH};
use crate::render::surface_point::Interpolation;
use crate::trace::props::Sphere;
use crate::trace::ray::{RayOffset, NAIVE_EPSILON};
use glam::Vec3;
use image::RgbImage;
use rayon::prelude::*;

pub mod acne;
pub mod terminator;

pub use acne::{acne_row, acne_table, acne_table_and_strip, acne_text, oracle_render, AcneRow};
pub use terminator::{terminator_row, terminator_table, terminator_text, Near, TerminatorRow};

/// The chapter's mirror: chrome, reflectance 0.8.
pub const DEFAULT_REFLECTANCE: f32 = Phong::CHROME.reflectance;

/// How far the acne table moves the scene from the origin (along (1, 1, 1)).
pub const TRANSLATIONS: [f32; 3] = [0.0, 1e3, 1e5];

/// Teapot tessellations the terminator table measures (coarse meshes show it most).
pub const TERMINATOR_TESSELLATIONS: [u32; 4] = [2, 4, 8, 16];

/// The teapot tessellation of the terminator images: coarse enough to see the facets' shadows.
pub const TERMINATOR_IMAGE_TESSELLATION: u32 = 3;

/// The mirror scene: `mesh` in chrome of the given reflectance, flat or smooth (area-weighted
/// vertex normals, true barycentrics), two matte spheres beside it, framed together.
pub fn scene(mesh: Mesh, smooth: bool, reflectance: f32, depth: u32) -> Scene {
    let mut scene = if smooth {
        Scene::smooth(mesh, Weighting::Area, None, Interpolation::Barycentric)
    } else {
        Scene::standard(mesh)
    };
    scene.material = Phong {
        reflectance,
        ..Phong::CHROME
    };
    scene.integrator.max_depth = depth;
    let mut framed = scene.mesh().framing_bounds();
    for (s, material) in props(framed) {
        framed.min = framed.min.min(s.center - s.radius);
        framed.max = framed.max.max(s.center + s.radius);
        scene.add_sphere(s, material);
    }
    scene.camera = framing_camera(framed);
    scene
}

/// Two spheres standing on the ground, each with its material: a blue one front left, a green
/// one behind right.
pub fn props(bounds: Bounds) -> Vec<(Sphere, Phong)> {
    let size = bounds.extent().length() * 0.5;
    let on_ground = |x: f32, z: f32, radius: f32, color: Vec3| {
        let center = Vec3::new(x, bounds.min.y + radius, z);
        (Sphere { center, radius }, Phong::matte(color))
    };
    vec![
        on_ground(
            bounds.min.x - 0.1 * size,
            bounds.max.z + 0.15 * size,
            0.22 * size,
            Vec3::new(0.15, 0.3, 0.8),
        ),
        on_ground(
            bounds.max.x + 0.1 * size,
            bounds.min.z - 0.2 * size,
            0.3 * size,
            Vec3::new(0.2, 0.65, 0.25),
        ),
    ]
}

/// The diffuse teapot, smooth, under one light from the left, square to the view, so the
/// shadow terminator runs down the middle of the body as the camera sees it.
pub fn terminator_scene(mesh: Mesh, terminator: Terminator) -> Scene {
    let mut scene = Scene::smooth(mesh, Weighting::Area, None, Interpolation::Barycentric);
    let bounds = scene.mesh().framing_bounds();
    let radius = bounds.extent().length() * 0.5;
    scene.lights = vec![Light {
        position: bounds.center() + Vec3::new(-4.0, 1.5, 1.0) * radius,
        intensity: Vec3::splat(1.0),
    }];
    scene.integrator.terminator = terminator;
    scene
}

/// The flat chrome teapot among its props.
pub const FLAT: Golden = Golden {
    name: "ch06_reflective_flat",
    scene: || {
        Ok(scene(
            golden_teapot()?,
            false,
            DEFAULT_REFLECTANCE,
            DEFAULT_DEPTH,
        ))
    },
    picture: golden_render,
    tolerance: TOLERANCE,
};

/// The smooth chrome teapot among its props.
pub const SMOOTH: Golden = Golden {
    name: "ch06_reflective_smooth",
    scene: || {
        Ok(scene(
            golden_teapot()?,
            true,
            DEFAULT_REFLECTANCE,
            DEFAULT_DEPTH,
        ))
    },
    picture: golden_render,
    tolerance: TOLERANCE,
};

/// The smooth mirror with reflections left pointing into the surface.
pub const BELOW_SURFACE_UNBENT: Golden = Golden {
    name: "ch06_below_surface_unbent",
    scene: || {
        let mut s = scene(golden_teapot()?, true, DEFAULT_REFLECTANCE, DEFAULT_DEPTH);
        s.integrator.bend_reflections = false;
        Ok(s)
    },
    picture: golden_render,
    tolerance: TOLERANCE,
};

/// The coarse teapot's jagged shadow terminator, shadow rays from the flat hit.
pub const TERMINATOR_FLAT: Golden = Golden {
    name: "ch06_terminator_flat",
    scene: || {
        Ok(terminator_scene(
            teapot(TERMINATOR_IMAGE_TESSELLATION)?,
            Terminator::Flat,
        ))
    },
    picture: golden_render,
    tolerance: TOLERANCE,
};

/// The same with shadow rays from Hanika's lifted point.
pub const TERMINATOR_HANIKA: Golden = Golden {
    name: "ch06_terminator_hanika",
    scene: || {
        Ok(terminator_scene(
            teapot(TERMINATOR_IMAGE_TESSELLATION)?,
            Terminator::Hanika,
        ))
    },
    picture: golden_render,
    tolerance: TOLERANCE,
};

/// One pass of `scene` at pixel centres, in 4 × 4 tiles (`Scene::trace_rows_logged`): the
/// image and what each pixel's path did.
pub fn render_logged(scene: &Scene, width: u32, height: u32) -> (RgbImage, Vec<PathLog>) {
    let traced = par_tiles(width, height, "render", |x, y| {
        let rows = tile_rays(x, y, width, height, |px, py| {
            let (sx, sy) = (px as f32 + 0.5, py as f32 + 0.5);
            scene.camera.ray(sx, sy, width, height)
        });
        scene.trace_rows_logged(&rows)
    });
    let image = encode_image(width, height, &traced, |&(colour, _)| colour);
    (image, traced.into_iter().map(|(_, log)| log).collect())
}

/// `image` (a render of another scene with its `logs`) with the pixels whose log `again`
/// picks traced again through `scene`, ray by ray: the render of `scene` when every other
/// pixel's path is the same in both scenes (the acne oracle, the bent reflections).
pub fn retraced(
    scene: &Scene,
    image: &RgbImage,
    logs: &[PathLog],
    (w, h): (u32, u32),
    again: impl Fn(&PathLog) -> bool,
) -> RgbImage {
    let pixels: Vec<u32> = (0..w * h).filter(|&p| again(&logs[p as usize])).collect();
    let traced: Vec<[u8; 3]> = pixels
        .par_iter()
        .map(|&p| {
            let ray = scene
                .camera
                .ray((p % w) as f32 + 0.5, (p / w) as f32 + 0.5, w, h);
            let color = scene.trace_logged(&ray, &mut PathLog::default());
            color.to_array().map(encode_srgb)
        })
        .collect();
    let mut out = image.clone();
    for (&p, rgb) in pixels.iter().zip(traced) {
        out.put_pixel(p % w, p / w, image::Rgb(rgb));
    }
    out
}

/// Pixels whose bytes differ between two images of the same size.
pub fn differing_pixels(a: &RgbImage, b: &RgbImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
}

/// Reflections that point into the surface, before and after bending them back.
#[derive(Debug, Clone, serde::Serialize)]
pub struct BelowSurface {
    /// flat or smooth.
    pub shading: &'static str,
    /// Pixels with a reflection pointing below the geometric surface, as traced unbent.
    pub before_pixels: usize,
    /// The same with reflections bent back above the surface (the count of reflections
    /// still traced below it: zero when the fix works).
    pub after_pixels: usize,
    /// Pixels the fix changed.
    pub changed_pixels: usize,
}

/// Counts below-surface reflections of `scene` with and without the bend; returns the
/// counts and the images before and after.
pub fn below_surface(scene: &Scene, size: (u32, u32)) -> (BelowSurface, RgbImage, RgbImage) {
    let with_bend = |bend_reflections| {
        let mut s = scene.clone();
        s.integrator.bend_reflections = bend_reflections;
        s
    };
    let (unbent, bent) = (with_bend(false), with_bend(true));
    let (before, before_logs) = render_logged(&unbent, size.0, size.1);
    // Bending changes only the paths with a grazing reflection; the rest are the same rays.
    let after = retraced(&bent, &before, &before_logs, size, |log| log.grazing > 0);
    // After bending, a reflection is below the surface only if the bend failed: recount
    // the bent directions themselves.
    let after_logs = bent_below_counts(&bent, size);
    let counts = BelowSurface {
        shading: if scene.normals.corners().is_some() {
            "smooth"
        } else {
            "flat"
        },
        before_pixels: before_logs.iter().filter(|l| l.below_surface > 0).count(),
        after_pixels: after_logs,
        changed_pixels: differing_pixels(&before, &after),
    };
    (counts, before, after)
}

/// Pixels whose first reflection, bent, still points below the geometric surface.
fn bent_below_counts(scene: &Scene, size: (u32, u32)) -> usize {
    let (w, h) = size;
    let below = par_pixels(w, h, "bent reflections", |x, y| {
        let ray = scene.camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
        let Some((_, sp)) = scene.first_hit(&ray) else {
            return false;
        };
        let r = reflect(ray.direction.normalize(), sp.shading_normal);
        bend_above(r, sp.geometric_normal).dot(sp.geometric_normal) <= 0.0
    });
    below.into_iter().filter(|&b| b).count()
}

/// Runs chapter 6: the smooth and flat mirror images, and the acne, below-surface and
/// terminator tables with their comparison strips.
pub fn run(args: &CommonArgs, reflectance: f32, depth: u32) -> Result<Figures> {
    let mut f = Figures::new("ch06_reflective");
    let mesh = load(args, DEFAULT_MESH)?;
    let (w, h) = (args.width, args.height);
    let path = args.out_path("ch06_reflective");

    let smooth = with_flags_geometry_and_view(scene(mesh.clone(), true, reflectance, depth), args)?;
    let flat = with_flags_geometry_and_view(scene(mesh.clone(), false, reflectance, depth), args)?;
    write_image(&path, &render(&smooth, w, h, args.samples).to_rgb8())?;
    let flat_path = beside(&path, "flat", "png");
    write_image(&flat_path, &render(&flat, w, h, args.samples).to_rgb8())?;

    eprintln!("acne: 3 offsets x 2 shadings x 3 translations, each against its oracle");
    let (acne, strip) = acne_table_and_strip(&mesh, (args.geometry, args.refine), (w, h))?;
    // The worst single render of each kind: a sum over renders would count no one image.
    let acne_of = |robust: bool| -> usize {
        acne.iter()
            .filter(|r| (r.offset != RayOffset::Naive) == robust)
            .map(|r| r.acne_pixels)
            .max()
            .unwrap_or(0)
    };
    // The strip: robust and naive at 1e5, and where they differ. The table rendered both
    // when the chapter's reflectance and depth are its own.
    let (robust_far, naive_far) = match strip {
        [Some(robust), Some(naive)]
            if reflectance == DEFAULT_REFLECTANCE && depth == DEFAULT_DEPTH =>
        {
            (robust, naive)
        }
        _ => {
            let far = mesh.transformed(1.0, Vec3::splat(TRANSLATIONS[2]));
            let mut far_scene =
                with_flags_geometry_and_view(scene(far, true, reflectance, depth), args)?;
            let (robust_far, _) = render_logged(&far_scene, w, h);
            far_scene.integrator.offset = RayOffset::Naive;
            let (naive_far, _) = render_logged(&far_scene, w, h);
            (robust_far, naive_far)
        }
    };
    let acne_path = beside(&path, "acne_1e5", "png");
    write_image(
        &acne_path,
        &side_by_side(&[
            (&robust_far, "error-bound offset, 1e5 away"),
            (&naive_far, "fixed 1e-4 offset"),
            (&difference_heatmap(&robust_far, &naive_far), "difference"),
        ]),
    )?;

    let ((below_smooth, before, after), (below_flat, _, _)) = rayon::join(
        || below_surface(&smooth, (w, h)),
        || below_surface(&flat, (w, h)),
    );
    let below_path = beside(&path, "below_surface", "png");
    write_image(
        &below_path,
        &side_by_side(&[
            (&before, "reflections unbent"),
            (&after, "bent above the surface"),
            (&difference_heatmap(&before, &after), "difference"),
        ]),
    )?;

    let terminator = terminator_table((w, h))?;
    let coarse = teapot(TERMINATOR_IMAGE_TESSELLATION)?;
    let shown = |t| render(&terminator_scene(coarse.clone(), t), w, h, args.samples).to_rgb8();
    let (jagged, lifted) = rayon::join(|| shown(Terminator::Flat), || shown(Terminator::Hanika));
    let terminator_path = beside(&path, "terminator", "png");
    write_image(
        &terminator_path,
        &side_by_side(&[
            (&jagged, "shadows from the flat hit"),
            (&lifted, "from Hanika's point"),
            (&difference_heatmap(&jagged, &lifted), "difference"),
        ]),
    )?;

    note_geometry(&mut f, args, &smooth);
    super::common::export_obj(&mut f, args, &smooth)?;
    f.set("robust_acne_pixels_worst_render", acne_of(true))
        .set("naive_acne_pixels_worst_render", acne_of(false))
        .set("mesh", &mesh.name)
        .set(
            "tessellation",
            super::common::tessellation_figure(args, DEFAULT_MESH.1),
        )
        .set("reflectance", reflectance)
        .set("depth", depth)
        .set("naive_epsilon", NAIVE_EPSILON)
        .set_with_table("acne", &acne, acne_text(&acne))
        .set_with_table(
            "below_surface",
            [&below_flat, &below_smooth],
            below_text(&[&below_flat, &below_smooth]),
        )
        .set_with_table("terminator", &terminator, terminator_text(&terminator))
        .set("image", path.display().to_string())
        .set("flat_image", flat_path.display().to_string())
        .set("acne_image", acne_path.display().to_string())
        .set("below_surface_image", below_path.display().to_string())
        .set("terminator_image", terminator_path.display().to_string());
    Ok(f)
}

/// The below-surface counts for people.
fn below_text(rows: &[&BelowSurface]) -> String {
    let mut out = format!(
        "  {:<7} {:>13} {:>12} {:>14}\n",
        "shading", "before_pixels", "after_pixels", "changed_pixels"
    );
    for r in rows {
        out += &format!(
            "  {:<7} {:>13} {:>12} {:>14}\n",
            r.shading, r.before_pixels, r.after_pixels, r.changed_pixels
        );
    }
    out
}
