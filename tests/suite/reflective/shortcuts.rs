//! The shortcuts chapter 6's renders take give the image the whole render gives: the acne
//! oracle and the bent image traced again only where they can differ, and packets of rays.

use super::{sheet, teapot, SIZE};
use glam::Vec3;
use smoothray::chapters::ch06_reflective::{
    differing_pixels, oracle_render, render_logged, retraced, scene, DEFAULT_REFLECTANCE,
    TRANSLATIONS,
};
use smoothray::render::camera::render;
use smoothray::render::material::Phong;
use smoothray::render::material::BENT_MIN_COS;
use smoothray::render::path_log::PathLog;
use smoothray::render::scene::Scene;
use smoothray::render::settings::DEFAULT_DEPTH;
use smoothray::trace::ray::Ray;
use smoothray::trace::ray::RayOffset;

/// The acne oracle re-traces only the pixels where a secondary ray met what it left; every
/// other pixel must be what the whole oracle render gives. Checked on every offset, shading
/// and translation (the naive offset far out meets itself in hundreds of pixels), spheres
/// included.
#[test]
fn the_oracle_retraced_where_rays_meet_themselves_is_the_whole_oracle() {
    let (w, h) = (80, 60);
    let mut retraced = 0;
    for offset in [
        RayOffset::Naive,
        RayOffset::WaechterBinder,
        RayOffset::ErrorBound,
    ] {
        for smooth in [false, true] {
            for t in TRANSLATIONS {
                let moved = teapot().transformed(1.0, Vec3::splat(t));
                let mut s = scene(moved, smooth, DEFAULT_REFLECTANCE, DEFAULT_DEPTH);
                s.integrator.offset = offset;
                s.integrator.count_own = true;
                let (image, logs) = render_logged(&s, w, h);
                s.integrator.count_own = false;
                s.integrator.exclude_own = true;
                let (whole, _) = render_logged(&s, w, h);
                let oracle = oracle_render(&s, &image, &logs, (w, h));
                assert!(
                    oracle == whole,
                    "{offset:?}, smooth {smooth}, at {t}: {} pixels differ",
                    differing_pixels(&oracle, &whole)
                );
                retraced += logs.iter().filter(|l| l.own_met > 0).count();
            }
        }
    }
    assert!(retraced > 100, "only {retraced} pixels were traced again");
}

/// Bending changes only paths with a grazing reflection, so chapter 6 traces only those again
/// for its bent image: the rest of the unbent render must be what the whole bent render gives.
#[test]
fn the_bent_image_retraced_where_reflections_graze_is_the_whole_bent_render() {
    let mut retraced_pixels = 0;
    for smooth in [false, true] {
        for t in [0.0, 1e5] {
            let moved = teapot().transformed(1.0, Vec3::splat(t));
            let mut s = scene(moved, smooth, DEFAULT_REFLECTANCE, DEFAULT_DEPTH);
            s.integrator.bend_reflections = false;
            let (unbent, logs) = render_logged(&s, SIZE.0, SIZE.1);
            s.integrator.bend_reflections = true;
            let (whole, _) = render_logged(&s, SIZE.0, SIZE.1);
            let bent = retraced(&s, &unbent, &logs, SIZE, |l| l.grazing > 0);
            assert!(
                bent == whole,
                "smooth {smooth}, at {t}: {} pixels differ",
                differing_pixels(&bent, &whole)
            );
            retraced_pixels += logs.iter().filter(|l| l.grazing > 0).count();
        }
    }
    assert!(retraced_pixels > 0, "no pixel was traced again");
}

/// A reflection just above the surface, closer to it than `BENT_MIN_COS`, is one the bend
/// changes: it is logged as grazing though it is not below the surface (the retrace above
/// rests on this; such rays are too rare for the teapot's pixels to find).
#[test]
fn a_reflection_closer_than_the_bend_is_logged_as_grazing() {
    // A chrome sheet in the plane y = 0, nothing else in the scene.
    let mut s = Scene::standard(sheet());
    s.material = Phong::CHROME;
    let s = s.without_props();
    let logged = |cos: f32| {
        // Onto the sheet's centre from half a unit above it, at incidence cosine `cos`: the
        // mirror ray leaves at `cos` too.
        let d = Vec3::new(0.0, -cos, (1.0 - cos * cos).sqrt());
        let mut log = PathLog::default();
        s.trace_logged(&Ray::new(-d * (0.5 / cos), d), &mut log);
        (log.below_surface, log.grazing)
    };
    assert_eq!(logged(0.5 * BENT_MIN_COS), (0, 1));
    assert_eq!(logged(2.0 * BENT_MIN_COS), (0, 0));
    assert_eq!(logged(0.5), (0, 0));
}

/// Renders trace camera rays in packets (4 × 4 tiles of pixel centres; 2 × 2 blocks of a
/// pixel's samples), their shadow rays toward each light too: the image must be the one
/// traced ray by ray, bit for bit, on scenes with a mirror, props, a ground, the acne
/// oracle's exclusions and the face-colour shader, at sizes that leave partial tiles.
#[test]
fn packet_renders_are_the_ray_by_ray_image() {
    use smoothray::render::scene::{Scene, Shader};
    let one_by_one = |s: &Scene, w: u32, h: u32, samples: u32| -> Vec<glam::Vec3> {
        let n = samples as f32;
        (0..w * h)
            .map(|p| {
                let (x, y) = (p % w, p / w);
                let mut sum = glam::Vec3::ZERO;
                for i in 0..samples {
                    for j in 0..samples {
                        let (sx, sy) = (
                            x as f32 + (j as f32 + 0.5) / n,
                            y as f32 + (i as f32 + 0.5) / n,
                        );
                        sum += s.trace(&s.camera.ray(sx, sy, w, h));
                    }
                }
                sum * (1.0 / (samples * samples) as f32)
            })
            .collect()
    };
    let mut oracle = scene(teapot(), false, 0.5, DEFAULT_DEPTH);
    oracle.integrator.exclude_own = true;
    let mut face_colours = Scene::standard(teapot());
    face_colours.shader = Shader::FaceNormalColor;
    let scenes = [
        (
            "mirror teapot, props",
            scene(teapot(), true, 0.8, DEFAULT_DEPTH),
        ),
        ("flat teapot", Scene::standard(teapot())),
        ("acne oracle", oracle),
        ("face colours", face_colours),
    ];
    for (name, s) in &scenes {
        for (w, h, samples) in [(37, 29, 1), (18, 13, 2)] {
            let image = render(s, w, h, samples);
            let expected = one_by_one(s, w, h, samples);
            let differ = image
                .pixels
                .iter()
                .zip(&expected)
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(
                differ, 0,
                "{name}, {w}x{h}, {samples} samples: pixels differ"
            );
        }
    }
}
