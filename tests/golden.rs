//! Golden images: every chapter's image against its reference, the harness's teeth, and
//! determinism. Update with `cargo run --release --bin update_goldens`, then `cargo insta review`
//! (`UPDATE_GOLDEN=1 cargo test --test golden` does the same from the tests).

use glam::Vec3;
use smoothray::chapters::{
    golden_scene, golden_tolerance, render_golden, render_golden_scene, GOLDEN_NAMES,
    GOLDEN_SAMPLES, GOLDEN_SIZE,
};
use smoothray::golden::{self, compare, TOLERANCE};
use smoothray::render::render;
use smoothray::scene::Scene;

fn render_scene(scene: &Scene) -> image::RgbImage {
    render(scene, GOLDEN_SIZE.0, GOLDEN_SIZE.1, GOLDEN_SAMPLES).to_rgb8()
}

fn check_golden(name: &str) {
    let image = render_golden(name).unwrap();
    match golden::check(name, &image, &golden_tolerance(name)) {
        Ok(m) => insta::assert_json_snapshot!(format!("{name}_vs_golden"), m.rounded()),
        Err(message) => panic!("{message}"),
    }
}

#[test]
fn ch01_cross_product_matches_golden() {
    check_golden("ch01_cross_product");
}

#[test]
fn ch02_flat_shading_matches_golden() {
    check_golden("ch02_flat_shading");
}

#[test]
fn ch03_cube_no_crease_matches_golden() {
    check_golden("ch03_cube_no_crease");
}

#[test]
fn ch03_cube_crease_matches_golden() {
    check_golden("ch03_cube_crease");
}

#[test]
fn ch04_uv_vs_barycentric_matches_golden() {
    check_golden("ch04_uv_vs_barycentric");
}

#[test]
fn ch05_smooth_shading_matches_golden() {
    check_golden("ch05_smooth_shading");
}

#[test]
fn ch05_smooth_article_uv_matches_golden() {
    check_golden("ch05_smooth_article_uv");
}

#[test]
fn ch06_reflective_flat_matches_golden() {
    check_golden("ch06_reflective_flat");
}

#[test]
fn ch06_reflective_smooth_matches_golden() {
    check_golden("ch06_reflective_smooth");
}

#[test]
fn ch06_below_surface_unbent_matches_golden() {
    check_golden("ch06_below_surface_unbent");
}

#[test]
fn ch06_terminator_flat_matches_golden() {
    check_golden("ch06_terminator_flat");
}

#[test]
fn ch06_terminator_hanika_matches_golden() {
    check_golden("ch06_terminator_hanika");
}

#[test]
fn ch09_leaks_matches_golden() {
    check_golden("ch09_leaks");
}

/// The harness can fail: the flat teapot compared with the smooth golden is caught.
#[test]
fn flat_shading_fails_the_smooth_golden() {
    let smooth = render_golden("ch05_smooth_shading").unwrap();
    let flat = render_golden("ch02_flat_shading").unwrap();
    let m = compare(&smooth, &flat).unwrap();
    assert!(!m.within(&TOLERANCE), "flat passed as smooth: {m:?}");
}

/// Each step of the tour changes the image by more than the tolerance, and the change is
/// recorded so a review sees it quantified. (Chapter 4's heatmap is a different kind of image.)
#[test]
fn each_chapter_changes_the_image() {
    let steps = [
        ("ch01_cross_product", "ch02_flat_shading"),
        ("ch03_cube_no_crease", "ch03_cube_crease"),
        ("ch02_flat_shading", "ch05_smooth_shading"),
        ("ch05_smooth_shading", "ch05_smooth_article_uv"),
        ("ch05_smooth_shading", "ch06_reflective_smooth"),
        ("ch06_reflective_flat", "ch06_reflective_smooth"),
        ("ch06_terminator_flat", "ch06_terminator_hanika"),
    ];
    let mut recorded = serde_json::Map::new();
    for (before, after) in steps {
        let m = compare(
            &render_golden(before).unwrap(),
            &render_golden(after).unwrap(),
        )
        .unwrap();
        assert!(
            !m.within(&golden_tolerance(after)),
            "{after} looks like {before}: {m:?}"
        );
        recorded.insert(format!("{before} -> {after}"), m.rounded());
    }
    assert_eq!(recorded.len(), steps.len());
    insta::assert_json_snapshot!("chapter_steps", recorded);
}

/// The harness can fail: the flat teapot with its key light moved is caught.
#[test]
fn a_moved_light_fails_the_golden() {
    let golden = render_golden("ch02_flat_shading").unwrap();
    let mut scene = golden_scene("ch02_flat_shading").unwrap();
    scene.lights[0].position += Vec3::new(2.0, 0.0, 0.0);
    let m = compare(&golden, &render_scene(&scene)).unwrap();
    assert!(
        !m.within(&TOLERANCE),
        "a light moved by 2 units passed: {m:?}"
    );
}

/// The harness can fail: one patch of faces turned inside out (flipped normals) is caught.
#[test]
fn flipped_normals_fail_the_golden() {
    let golden = render_golden("ch01_cross_product").unwrap();
    let mut scene = golden_scene("ch01_cross_product").unwrap();
    // Flip the winding of the body's front patches (each patch has 128 triangles).
    for t in &mut scene.mesh.triangles[4 * 128..8 * 128] {
        t.swap(1, 2);
    }
    scene.bvh = smoothray::bvh::Bvh::build(&scene.mesh.positions, &scene.mesh.triangles);
    let m = compare(&golden, &render_scene(&scene)).unwrap();
    assert!(!m.within(&TOLERANCE), "flipped faces passed: {m:?}");
}

/// The tolerance is not tighter than noise: moving the camera and lights by 1e-5 of the scene
/// size (a stand-in for another platform's rounding) stays within it.
#[test]
fn rounding_noise_stays_within_tolerance() {
    for name in GOLDEN_NAMES {
        let golden = render_golden(name).unwrap();
        let mut scene = golden_scene(name).unwrap();
        let nudge = Vec3::new(1.0, -1.0, 1.0) * 1e-5 * scene.mesh.bounds().extent().length();
        let pivot = (scene.camera.eye - scene.mesh.bounds().center()).length();
        scene.camera = scene.camera.nudged(nudge, pivot);
        for light in &mut scene.lights {
            light.position += nudge;
        }
        let m = compare(&golden, &render_golden_scene(name, &scene)).unwrap();
        eprintln!("{name}: noise {m:?}");
        assert!(
            m.within(&golden_tolerance(name)),
            "{name}: rounding-sized noise fails the tolerance: {m:?}"
        );
    }
}

/// Rendering is deterministic: the same bytes on 1 thread and on 4.
#[test]
fn same_bytes_for_one_thread_or_many() {
    let on = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| render_golden("ch02_flat_shading").unwrap())
    };
    let (one, many) = (on(1), on(4));
    assert_eq!(
        one.as_raw(),
        many.as_raw(),
        "1-thread and 4-thread renders differ"
    );
    assert_eq!(one.as_raw(), on(4).as_raw(), "two 4-thread renders differ");
}

/// A missing golden is a failure naming the update command, and nothing is written.
#[test]
fn a_missing_golden_fails_with_the_update_command() {
    if golden::updating() {
        return;
    }
    let image = image::RgbImage::new(4, 4);
    let err = golden::check("no_such_chapter", &image, &TOLERANCE).unwrap_err();
    assert!(
        err.contains("missing") && err.contains("update_goldens"),
        "{err}"
    );
    assert!(!golden::golden_path("no_such_chapter").exists());
}
