//! Chapter 6 — the reflective material: a mirror teapot beside two spheres on a checkered
//! ground (the tutorial's figs. 3 and 4), and the three ways secondary rays go wrong, each
//! counted and fixed: acne (rays that hit the triangle they leave), reflections that point
//! into the surface, and the shadow terminator of coarse smooth meshes.

use super::{load, DEFAULT_MESH};
use crate::cli::CommonArgs;
use crate::error::Result;
use crate::figures::Figures;
use crate::golden::difference_heatmap;
use crate::material::Phong;
use crate::mesh::{Bounds, Mesh};
use crate::normals::Weighting;
use crate::output::{beside, write_png};
use crate::picture::side_by_side;
use crate::ray::Ray;
use crate::render::{encode_srgb, par_pixels, render};
use crate::scene::{
    framing_camera, Interpolation, Light, PathLog, Prim, Scene, Sphere, Terminator, DEFAULT_DEPTH,
};
use crate::secondary::RayOffset;
use crate::shading::surface_point;
use glam::Vec3;
use image::RgbImage;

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
    scene.max_depth = depth;
    scene.spheres = props(scene.mesh.bounds());
    let mut framed = scene.mesh.bounds();
    for s in &scene.spheres {
        framed.min = framed.min.min(s.center - s.radius);
        framed.max = framed.max.max(s.center + s.radius);
    }
    scene.camera = framing_camera(framed);
    scene
}

/// Two spheres standing on the ground: a blue one front left, a green one behind right.
pub fn props(bounds: Bounds) -> Vec<Sphere> {
    let size = bounds.extent().length() * 0.5;
    let on_ground = |x: f32, z: f32, radius: f32, color: Vec3| Sphere {
        center: Vec3::new(x, bounds.min.y + radius, z),
        radius,
        material: Phong::matte(color),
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
    let bounds = scene.mesh.bounds();
    let radius = bounds.extent().length() * 0.5;
    scene.lights = vec![Light {
        position: bounds.center() + Vec3::new(-4.0, 1.5, 1.0) * radius,
        intensity: Vec3::splat(1.0),
    }];
    scene.terminator = terminator;
    scene
}

/// One pass of `scene` at pixel centres: the image and what each pixel's path did.
pub fn render_logged(scene: &Scene, width: u32, height: u32) -> (RgbImage, Vec<PathLog>) {
    let traced = par_pixels(width, height, "render", |x, y| {
        let ray = scene
            .camera
            .ray(x as f32 + 0.5, y as f32 + 0.5, width, height);
        let mut log = PathLog::default();
        let color = scene.trace_logged(&ray, &mut log);
        (color, log)
    });
    let mut image = RgbImage::new(width, height);
    for (dst, (color, _)) in image.pixels_mut().zip(&traced) {
        dst.0 = color.to_array().map(encode_srgb);
    }
    (image, traced.into_iter().map(|(_, log)| log).collect())
}

/// Pixels whose bytes differ between two images of the same size.
pub fn differing_pixels(a: &RgbImage, b: &RgbImage) -> usize {
    a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count()
}

/// One line of the acne table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct AcneRow {
    /// naive, waechter_binder or error_bound (pbrt-v4's).
    pub offset: RayOffset,
    /// flat or smooth.
    pub shading: &'static str,
    /// How far the scene was moved from the origin, along each axis.
    pub translation: f32,
    /// Pixels rendered (one ray each).
    pub pixels: usize,
    /// Pixels that differ from the oracle render, in which no secondary ray can hit the
    /// triangle or sphere it leaves: the acne.
    pub acne_pixels: usize,
    /// Pixels with a reflection ray whose first hit was the triangle it left.
    pub self_hit_pixels: usize,
    /// How far the offset moves a primary hit's origin off the mesh, mean over hit pixels:
    /// what a safe offset costs (light leaking under contact shadows if it is too large).
    pub mean_offset: f64,
}

/// Acne of the mirror scene built from `mesh` moved by `translation`, with `offset`.
pub fn acne_row(
    mesh: &Mesh,
    smooth: bool,
    offset: RayOffset,
    translation: f32,
    size: (u32, u32),
) -> AcneRow {
    let moved = mesh.transformed(1.0, Vec3::splat(translation));
    let mut s = scene(moved, smooth, DEFAULT_REFLECTANCE, DEFAULT_DEPTH);
    s.offset = offset;
    let (image, logs) = render_logged(&s, size.0, size.1);
    s.exclude_own = true;
    let (oracle, _) = render_logged(&s, size.0, size.1);
    AcneRow {
        offset,
        shading: if smooth { "smooth" } else { "flat" },
        translation,
        pixels: logs.len(),
        acne_pixels: differing_pixels(&image, &oracle),
        self_hit_pixels: logs.iter().filter(|l| l.self_hits > 0).count(),
        mean_offset: mean_offset(&s, size),
    }
}

/// The mean distance `scene.offset` moves the origins of rays leaving primary mesh hits.
fn mean_offset(scene: &Scene, size: (u32, u32)) -> f64 {
    let (w, h) = size;
    let per_pixel = par_pixels(w, h, "offsets", |x, y| {
        let ray = scene.camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
        let hit = scene.bvh.intersect(&ray, f32::INFINITY)?;
        let sp = surface_point(&scene.mesh, &hit, &ray, scene.normals());
        let moved = scene
            .offset
            .apply(sp.position, sp.geometric_normal, sp.position_error);
        Some((moved - sp.position).length() as f64)
    });
    let hits: Vec<f64> = per_pixel.into_iter().flatten().collect();
    let mean = hits.iter().sum::<f64>() / hits.len().max(1) as f64;
    // Three significant digits: the figure spans ten orders of magnitude.
    format!("{mean:.3e}").parse().unwrap_or(mean)
}

/// The acne table: every offset × flat and smooth × every translation.
pub fn acne_table(mesh: &Mesh, size: (u32, u32)) -> Vec<AcneRow> {
    let mut rows = Vec::new();
    for offset in [
        RayOffset::Naive,
        RayOffset::WaechterBinder,
        RayOffset::ErrorBound,
    ] {
        for smooth in [false, true] {
            for t in TRANSLATIONS {
                rows.push(acne_row(mesh, smooth, offset, t, size));
            }
        }
    }
    rows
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
    let unbent = Scene {
        bend_reflections: false,
        ..scene.clone()
    };
    let bent = Scene {
        bend_reflections: true,
        ..scene.clone()
    };
    let (before, before_logs) = render_logged(&unbent, size.0, size.1);
    let (after, _) = render_logged(&bent, size.0, size.1);
    // After bending, a reflection is below the surface only if the bend failed: recount
    // the bent directions themselves.
    let after_logs = bent_below_counts(&bent, size);
    let counts = BelowSurface {
        shading: if scene.corner_normals.is_some() {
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
        let Some(hit) = scene.bvh.intersect(&ray, f32::INFINITY) else {
            return false;
        };
        let sp = surface_point(&scene.mesh, &hit, &ray, scene.normals());
        let r = crate::secondary::reflect(ray.direction.normalize(), sp.shading_normal);
        crate::secondary::bend_above(r, sp.geometric_normal).dot(sp.geometric_normal) <= 0.0
    });
    below.into_iter().filter(|&b| b).count()
}

/// One line of the terminator table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct TerminatorRow {
    /// Teapot tessellation.
    pub tessellation: u32,
    /// Where shadow rays start: flat or hanika.
    pub terminator: Terminator,
    /// (pixel, light) pairs on the lit side of the shading normal.
    pub lit_samples: usize,
    /// Of those, the ones whose shadow ray the mesh blocks within two edge lengths of its
    /// start (or whose flat facet faces away from the light): the terminator's shadow.
    pub locally_blocked: usize,
    /// `locally_blocked / lit_samples`, in percent.
    pub blocked_percent: f64,
}

/// Measures how often the mesh shadows itself near the shading point in `scene`.
pub fn terminator_row(scene: &Scene, tessellation: u32, size: (u32, u32)) -> TerminatorRow {
    let (w, h) = size;
    let per_pixel = par_pixels(w, h, "terminator", |x, y| {
        let ray = scene.camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
        let Some(hit) = scene.bvh.intersect(&ray, f32::INFINITY) else {
            return (0usize, 0usize);
        };
        let sp = surface_point(&scene.mesh, &hit, &ray, scene.normals());
        let [a, b, c] = scene.mesh.corners(hit.triangle as usize);
        let near = 2.0 * (a - b).length().max((b - c).length()).max((c - a).length());
        let origin = scene.shadow_origin(&sp, Prim::Triangle(hit.triangle));
        let (mut lit, mut blocked) = (0, 0);
        for light in &scene.lights {
            // Lit side as the shading sees it (from the hit); the shadow ray from `origin`.
            let l = (light.position - sp.position).normalize();
            if sp.shading_normal.dot(l) <= 0.0 {
                continue;
            }
            lit += 1;
            let shadow = Ray::new(origin, (light.position - origin).normalize());
            if scene.self_shadowed(&sp, l) || scene.bvh.intersect(&shadow, near).is_some() {
                blocked += 1;
            }
        }
        (lit, blocked)
    });
    let lit_samples = per_pixel.iter().map(|p| p.0).sum::<usize>();
    let locally_blocked = per_pixel.iter().map(|p| p.1).sum::<usize>();
    TerminatorRow {
        tessellation,
        terminator: scene.terminator,
        lit_samples,
        locally_blocked,
        blocked_percent: (100.0 * locally_blocked as f64 / lit_samples.max(1) as f64 * 1e3).round()
            / 1e3,
    }
}

/// The terminator table: flat and Hanika origins over `TERMINATOR_TESSELLATIONS`.
pub fn terminator_table(size: (u32, u32)) -> Result<Vec<TerminatorRow>> {
    let mut rows = Vec::new();
    for n in TERMINATOR_TESSELLATIONS {
        for t in [Terminator::Flat, Terminator::Hanika] {
            let s = terminator_scene(crate::teapot::teapot(n)?, t);
            rows.push(terminator_row(&s, n, size));
        }
    }
    Ok(rows)
}

/// Runs chapter 6: the smooth and flat mirror images, and the acne, below-surface and
/// terminator tables with their comparison strips.
pub fn run(args: &CommonArgs, reflectance: f32, depth: u32) -> Result<Figures> {
    let mut f = Figures::new("ch06_reflective");
    let mesh = load(args, DEFAULT_MESH)?;
    let (w, h) = (args.width, args.height);
    let path = args.out_path("ch06_reflective");

    let smooth = scene(mesh.clone(), true, reflectance, depth);
    let flat = scene(mesh.clone(), false, reflectance, depth);
    write_png(&path, &render(&smooth, w, h, args.samples).to_rgb8())?;
    let flat_path = beside(&path, "flat", "png");
    write_png(&flat_path, &render(&flat, w, h, args.samples).to_rgb8())?;

    eprintln!("acne: 3 offsets x 2 shadings x 3 translations, each against its oracle");
    let acne = acne_table(&mesh, (w, h));
    let acne_of = |robust: bool| -> usize {
        acne.iter()
            .filter(|r| (r.offset != RayOffset::Naive) == robust)
            .map(|r| r.acne_pixels)
            .sum()
    };
    // The strip: robust and naive at 1e5, and where they differ.
    let far = mesh.transformed(1.0, Vec3::splat(TRANSLATIONS[2]));
    let mut far_scene = scene(far, true, reflectance, depth);
    let (robust_far, _) = render_logged(&far_scene, w, h);
    far_scene.offset = RayOffset::Naive;
    let (naive_far, _) = render_logged(&far_scene, w, h);
    let acne_path = beside(&path, "acne_1e5", "png");
    write_png(
        &acne_path,
        &side_by_side(&[
            &robust_far,
            &naive_far,
            &difference_heatmap(&robust_far, &naive_far),
        ]),
    )?;

    let (below_smooth, before, after) = below_surface(&smooth, (w, h));
    let (below_flat, _, _) = below_surface(&flat, (w, h));
    let below_path = beside(&path, "below_surface", "png");
    write_png(
        &below_path,
        &side_by_side(&[&before, &after, &difference_heatmap(&before, &after)]),
    )?;

    let terminator = terminator_table((w, h))?;
    let coarse = || crate::teapot::teapot(TERMINATOR_IMAGE_TESSELLATION);
    let jagged = render(
        &terminator_scene(coarse()?, Terminator::Flat),
        w,
        h,
        args.samples,
    );
    let lifted = render(
        &terminator_scene(coarse()?, Terminator::Hanika),
        w,
        h,
        args.samples,
    );
    let (jagged, lifted) = (jagged.to_rgb8(), lifted.to_rgb8());
    let terminator_path = beside(&path, "terminator", "png");
    write_png(
        &terminator_path,
        &side_by_side(&[&jagged, &lifted, &difference_heatmap(&jagged, &lifted)]),
    )?;

    f.set("robust_acne_pixels", acne_of(true))
        .set("naive_acne_pixels", acne_of(false))
        .set("mesh", &mesh.name)
        .set("tessellation", args.tessellation_or(DEFAULT_MESH.1))
        .set("reflectance", reflectance)
        .set("depth", depth)
        .set("naive_epsilon", crate::secondary::NAIVE_EPSILON)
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

/// The acne table for people.
fn acne_text(rows: &[AcneRow]) -> String {
    let mut out = format!(
        "  {:<15} {:<7} {:>11} {:>12} {:>16} {:>11}\n",
        "offset", "shading", "translation", "acne_pixels", "self_hit_pixels", "mean_offset"
    );
    for r in rows {
        let offset = serde_json::to_value(r.offset).unwrap_or_default();
        out += &format!(
            "  {:<15} {:<7} {:>11} {:>12} {:>16} {:>11.2e}\n",
            offset.as_str().unwrap_or(""),
            r.shading,
            r.translation,
            r.acne_pixels,
            r.self_hit_pixels,
            r.mean_offset
        );
    }
    out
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

/// The terminator table for people.
fn terminator_text(rows: &[TerminatorRow]) -> String {
    let mut out = format!(
        "  {:>12} {:<10} {:>11} {:>15} {:>9}\n",
        "tessellation", "terminator", "lit_samples", "locally_blocked", "percent"
    );
    for r in rows {
        let t = serde_json::to_value(r.terminator).unwrap_or_default();
        out += &format!(
            "  {:>12} {:<10} {:>11} {:>15} {:>9.3}\n",
            r.tessellation,
            t.as_str().unwrap_or(""),
            r.lit_samples,
            r.locally_blocked,
            r.blocked_percent
        );
    }
    out
}
