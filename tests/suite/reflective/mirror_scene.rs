//! Chapter 6's mirror scene: reflections converge with depth, reflectance blends Phong with
//! the mirror, and the world answers each ray with the nearest of mesh, props and ground.

use super::{sheet, teapot, SIZE};
use glam::Vec3;
use smoothray::chapters::ch06_reflective::{render_logged, scene};
use smoothray::measure::image_diff::compare;
use smoothray::render::camera::render;
use smoothray::render::material::Phong;
use smoothray::render::scene::Scene;
use smoothray::render::settings::DEFAULT_DEPTH;
use smoothray::trace::props::Sphere;
use smoothray::trace::ray::Ray;

/// Recursion converges: each doubling of the depth changes fewer pixels than the one before
/// (paths trapped between spout, handle and body need more than 4 bounces, but few do).
#[test]
fn reflections_converge_with_depth() {
    let at = |depth| render_logged(&scene(teapot(), true, 0.8, depth), SIZE.0, SIZE.1).0;
    let images: Vec<_> = [0, 1, 2, 4, 8, 16].map(at).into_iter().collect();
    let changed: Vec<f64> = images
        .windows(2)
        .map(|w| compare(&w[0], &w[1]).unwrap().changed_fraction)
        .collect();
    eprintln!("changed fraction per doubling: {changed:?}");
    // Measured: the first reflection changes 8.8% of the pixels (the teapot's mirror shows the
    // ground and the props); 5% is well above what depth 1 -> 2 changes (0.9%).
    assert!(
        changed[0] > 0.05,
        "the first reflection changes little: {changed:?}"
    );
    assert!(changed.windows(2).all(|w| w[1] < w[0]), "{changed:?}");
    assert!(
        changed[3] < changed[0] / 20.0,
        "depth 4 -> 8 changes a lot: {changed:?}"
    );
}

/// Reflectance blends Phong with the mirror: a pixel is `(1 − r)·phong + r·mirror`. With the
/// depth limit at 0 the mirror term is black, so reflectance 0.8 must give exactly 0.2 of the
/// reflectance-0 image on the teapot (and the same props and ground elsewhere); reflectance 0
/// takes no reflection at all. And 1 shows no Phong colour where the mirror sees sky.
#[test]
fn reflectance_blends_phong_and_mirror() {
    let (w, h) = SIZE;
    let phong = render(&scene(teapot(), true, 0.0, DEFAULT_DEPTH), w, h, 1);
    let mirror_cut = render(&scene(teapot(), true, 0.8, 0), w, h, 1);
    let s = scene(teapot(), true, 0.0, DEFAULT_DEPTH);
    let (mut teapot_pixels, mut worst) = (0, 0.0f32);
    for (i, (p, m)) in phong.pixels.iter().zip(&mirror_cut.pixels).enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        let ray = s.camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
        // The teapot is the nearest thing (no prop in front of it).
        let on_teapot = s
            .world
            .intersect(&ray, 0.0, f32::INFINITY, Default::default())
            .is_some_and(|hit| hit.on_mesh());
        let expected = if on_teapot { *p * 0.2 } else { *p };
        teapot_pixels += on_teapot as usize;
        worst = worst.max((expected - *m).abs().max_element() / p.max_element().max(1e-3));
    }
    assert!(teapot_pixels > 1000, "{teapot_pixels} teapot pixels");
    assert!(
        worst < 1e-5,
        "reflectance 0.8 at depth 0 is not 0.2 of Phong: {worst}"
    );

    let s = scene(teapot(), true, 1.0, DEFAULT_DEPTH);
    let ray = Ray::new(Vec3::new(0.0, 10.0, 0.0), Vec3::NEG_Y);
    // Straight down onto the lid's knob: a perfect mirror sends the ray straight up, to the sky.
    let c = s.trace(&ray);
    let sky = smoothray::render::looks::sky(Vec3::Y);
    assert!((c - sky).abs().max_element() < 0.05, "{c} vs sky {sky}");
}

/// The world answers each ray with the one nearest thing it meets: the mesh, a prop sphere in
/// front of it, or the ground; the mesh wins a tie with the ground it stands on, and a sphere a
/// ray is told to skip is never the answer.
#[test]
fn the_world_answers_with_the_nearest_of_mesh_and_props() {
    use smoothray::trace::world::{Exclude, WorldHit};
    // The sheet lies at y = 0, the ground's own height (the standard scene's ground is at the
    // bottom of the mesh's bounds).
    let mut scene = Scene::standard(sheet());
    let sphere = Sphere {
        center: Vec3::new(0.0, 2.0, 0.0),
        radius: 0.5,
    };
    scene.add_sphere(sphere, Phong::GLAZED);
    let world = &scene.world;
    let none = Exclude::default();
    let down = |x: f32| Ray::new(Vec3::new(x, 5.0, 0.0), Vec3::NEG_Y);
    // Straight down through the sphere: the sphere, at its top.
    let hit = world.intersect(&down(0.0), 0.0, f32::INFINITY, none);
    assert!(
        matches!(hit, Some(WorldHit::Sphere { index: 0, t }) if (t - 2.5).abs() < 1e-5),
        "{hit:?}"
    );
    // Beside the sphere onto the sheet, which lies on the ground: the sheet wins the tie.
    let hit = world.intersect(&down(0.7), 0.0, f32::INFINITY, none);
    assert!(
        matches!(hit, Some(WorldHit::Triangle(h)) if (h.t - 5.0).abs() < 1e-5),
        "{hit:?}"
    );
    // Past the sheet's edge: the ground.
    let hit = world.intersect(&down(3.0), 0.0, f32::INFINITY, none);
    assert!(
        matches!(hit, Some(WorldHit::Ground { t }) if (t - 5.0).abs() < 1e-5),
        "{hit:?}"
    );
    // Told to skip the sphere, the ray through it meets the sheet.
    let skip = Exclude {
        sphere: Some(0),
        ..none
    };
    let hit = world.intersect(&down(0.0), 0.0, f32::INFINITY, skip);
    assert!(matches!(hit, Some(WorldHit::Triangle(_))), "{hit:?}");
    // The mesh alone, for the figures: the sheet even under the sphere.
    let hit = world.intersect_mesh(&down(0.0), 0.0, f32::INFINITY, None);
    assert!(matches!(hit, Some(WorldHit::Triangle(_))), "{hit:?}");
    // Blocking agrees: the sphere blocks a shadow ray up from the sheet, the ground does not
    // block one that starts on it.
    let up = Ray::new(Vec3::new(0.0, 1e-3, 0.0), Vec3::Y);
    assert!(world.occluded(&up, 0.0, 10.0, none));
    assert!(!world.occluded(&up, 0.0, 10.0, skip));
}
