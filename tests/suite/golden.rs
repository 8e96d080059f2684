//! Golden images: every chapter's image against its reference, the harness's teeth, and
//! determinism. Update with `cargo run --release --bin update_goldens`, then `cargo insta review`
//! (`UPDATE_GOLDEN=1 cargo test --test golden` does the same from the tests).

use glam::Vec3;
use smoothray::chapters::goldens::{self, golden_render, Golden, TOLERANCE};
use smoothray::chapters::{
    ch01_cross_product, ch02_flat_shading, ch03_vertex_normals, ch05_smooth_shading,
    ch06_reflective, ch10_curved_silhouettes, ch11_adaptive, CHAPTERS,
};
use smoothray::measure::image_diff::compare;
use smoothray::tools::golden;

/// Every golden the chapters declare (`CHAPTERS`, through `goldens::all`) against its file,
/// within its own tolerance, with its metrics snapshotted: generated from the registry, so a
/// golden cannot be declared and left untested. Each is checked before any fails, so one run
/// names every golden that moved.
#[test]
fn every_golden_matches_within_its_tolerance() {
    let all = goldens::all();
    assert!(all.len() >= 20, "only {} goldens declared", all.len());
    let mut failures = Vec::new();
    for g in &all {
        let image = g.render().unwrap();
        match golden::check(g.name, &image, &g.tolerance) {
            Ok(m) => insta::assert_json_snapshot!(format!("{}_vs_golden", g.name), m.rounded()),
            Err(message) => failures.push(message),
        }
    }
    assert!(failures.is_empty(), "\n{}", failures.join("\n"));
}

/// Each metric snapshot belongs to a declared golden: a golden removed or renamed leaves no
/// stale snapshot behind that a review would still read.
#[test]
fn every_golden_snapshot_belongs_to_a_golden() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/suite/snapshots");
    let mut snapshots: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter_map(|f| {
            f.strip_prefix("suite__golden__")
                .and_then(|f| f.strip_suffix("_vs_golden.snap"))
                .map(str::to_owned)
        })
        .collect();
    snapshots.sort();
    let mut declared: Vec<String> = goldens::all().iter().map(|g| g.name.to_owned()).collect();
    declared.sort();
    assert_eq!(snapshots, declared);
}

/// The harness can fail: the flat teapot compared with the smooth golden is caught.
#[test]
fn flat_shading_fails_the_smooth_golden() {
    let smooth = ch05_smooth_shading::SMOOTH.render().unwrap();
    let flat = ch02_flat_shading::GOLDEN.render().unwrap();
    let m = compare(&smooth, &flat).unwrap();
    assert!(!m.within(&TOLERANCE), "flat passed as smooth: {m:?}");
}

/// Each step of the tour changes the image by more than the tolerance, and the change is
/// recorded so a review sees it quantified. Every golden that is a plain render at the golden
/// size takes part in a step (chapter 4's heatmap and chapter 9's strip are other kinds of
/// picture), so a new chapter's golden cannot be left out unnoticed.
///
/// One step is smaller than the tolerance: unbent reflections change 0.25% of the smooth
/// mirror's pixels at 256 × 192 (rounding noise changes up to 0.1%, the tolerance allows 0.3%).
/// Its step must still change the image by more than twice that noise; chapter 6's counts
/// (tests/suite/reflective.rs) check the fix itself.
#[test]
fn each_chapter_changes_the_image() {
    use ch03_vertex_normals::{CUBE_CREASE, CUBE_NO_CREASE};
    use ch06_reflective::{BELOW_SURFACE_UNBENT, FLAT, SMOOTH, TERMINATOR_FLAT, TERMINATOR_HANIKA};
    /// The most pixels rounding noise changes in any golden (measured: 0.098%).
    const NOISE_CHANGED: f64 = 0.001;
    use ch10_curved_silhouettes as ch10;
    use smoothray::chapters::ch11_adaptive as ch11;
    let steps: [(&Golden, &Golden, bool); 13] = [
        (
            &ch01_cross_product::GOLDEN,
            &ch02_flat_shading::GOLDEN,
            true,
        ),
        (&CUBE_NO_CREASE, &CUBE_CREASE, true),
        (
            &ch02_flat_shading::GOLDEN,
            &ch05_smooth_shading::SMOOTH,
            true,
        ),
        (
            &ch05_smooth_shading::SMOOTH,
            &ch05_smooth_shading::ARTICLE_UV,
            true,
        ),
        (&ch05_smooth_shading::SMOOTH, &SMOOTH, true),
        (&FLAT, &SMOOTH, true),
        (&SMOOTH, &BELOW_SURFACE_UNBENT, false),
        (&TERMINATOR_FLAT, &TERMINATOR_HANIKA, true),
        (&ch10::FLAT, &ch10::SMOOTH, true),
        (&ch10::SMOOTH, &ch10::PHONG, true),
        (&ch10::PHONG, &ch10::PN, true),
        (&ch10::PN, &ch10::EXACT, true),
        (&ch11::UNIFORM_WIRE, &ch11::ADAPTIVE_WIRE, true),
    ];
    let mut recorded = serde_json::Map::new();
    for (before, after, beyond_tolerance) in steps {
        let m = compare(&before.render().unwrap(), &after.render().unwrap()).unwrap();
        let (a, b) = (after.name, before.name);
        if beyond_tolerance {
            assert!(!m.within(&after.tolerance), "{a} looks like {b}: {m:?}");
        } else {
            assert!(
                m.changed_fraction > 2.0 * NOISE_CHANGED,
                "{a} barely differs from {b}: {m:?}"
            );
        }
        recorded.insert(format!("{b} -> {a}"), m.rounded());
    }
    let in_a_step = |g: &Golden| {
        steps
            .iter()
            .any(|(a, b, _)| a.name == g.name || b.name == g.name)
    };
    for g in goldens::all() {
        let size = g.render().unwrap().dimensions();
        let plain = size == goldens::GOLDEN_SIZE && g.tolerance == TOLERANCE;
        assert!(
            !plain || in_a_step(g),
            "golden {} is a plain render but no step compares it with the one before",
            g.name
        );
    }
    insta::assert_json_snapshot!("chapter_steps", recorded);
}

/// The harness can fail: the flat teapot with its key light moved is caught.
#[test]
fn a_moved_light_fails_the_golden() {
    let g = &ch02_flat_shading::GOLDEN;
    let golden = g.render().unwrap();
    let mut scene = (g.scene)().unwrap();
    scene.lights[0].position += Vec3::new(2.0, 0.0, 0.0);
    let m = compare(&golden, &g.render_scene(&scene)).unwrap();
    assert!(
        !m.within(&TOLERANCE),
        "a light moved by 2 units passed: {m:?}"
    );
}

/// The harness can fail: one patch of faces turned inside out (flipped normals) is caught.
#[test]
fn flipped_normals_fail_the_golden() {
    let g = &ch01_cross_product::GOLDEN;
    let golden = g.render().unwrap();
    let scene = (g.scene)().unwrap();
    let mut mesh = scene.mesh().clone();
    // Flip the winding of the body's front patches (each patch has 128 triangles).
    for t in &mut mesh.triangles[4 * 128..8 * 128] {
        t.swap(1, 2);
    }
    let m = compare(&golden, &golden_render(&scene.with_mesh(mesh))).unwrap();
    assert!(!m.within(&TOLERANCE), "flipped faces passed: {m:?}");
}

/// The tolerance is not tighter than noise: moving the camera and lights by 1e-5 of the scene
/// size (a stand-in for another platform's rounding) stays within it.
#[test]
fn rounding_noise_stays_within_tolerance() {
    for g in goldens::all() {
        let golden = g.render().unwrap();
        let mut scene = (g.scene)().unwrap();
        let bounds = scene.mesh().bounds();
        let nudge = Vec3::new(1.0, -1.0, 1.0) * 1e-5 * bounds.extent().length();
        let pivot = (scene.camera.eye - bounds.center()).length();
        scene.camera = scene.camera.nudged(nudge, pivot);
        for light in &mut scene.lights {
            light.position += nudge;
        }
        let m = compare(&golden, &g.render_scene(&scene)).unwrap();
        eprintln!("{}: noise {m:?}", g.name);
        assert!(
            m.within(&g.tolerance),
            "{}: rounding-sized noise fails the tolerance: {m:?}",
            g.name
        );
    }
}

/// Every chapter's goldens are on disk under their own names, and no file in golden/ is
/// left without a chapter that declares it.
#[test]
fn every_golden_file_belongs_to_a_chapter() {
    let declared: Vec<&str> = CHAPTERS
        .iter()
        .flat_map(|c| c.goldens.iter().map(|g| g.name))
        .collect();
    let mut files: Vec<String> = std::fs::read_dir(golden::golden_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter_map(|f| f.strip_suffix(".png").map(str::to_owned))
        .collect();
    files.sort();
    let mut expected: Vec<String> = declared.iter().map(|s| s.to_string()).collect();
    expected.sort();
    assert_eq!(files, expected);
}

/// Rendering is deterministic: the same bytes on 1 thread and on 4, for a plain render and
/// for chapter 11's adaptive teapot (its rates planned on those threads too).
#[test]
fn same_bytes_for_one_thread_or_many() {
    for golden in [&ch02_flat_shading::GOLDEN, &ch11_adaptive::ADAPTIVE_WIRE] {
        let on = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| golden.render().unwrap())
        };
        let (one, many) = (on(1), on(4));
        // assert! rather than assert_eq!: a failure names the image, not a million bytes.
        assert!(
            one.as_raw() == many.as_raw(),
            "{}: 1-thread and 4-thread renders differ",
            golden.name
        );
        assert!(
            one.as_raw() == on(4).as_raw(),
            "{}: two 4-thread renders differ",
            golden.name
        );
    }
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

/// Linear values become sRGB bytes by the standard curve: a linear segment below 0.0031308,
/// a 1/2.4 power above, rounded to the nearest byte.
#[test]
fn linear_values_are_encoded_by_the_srgb_curve() {
    use smoothray::render::camera::encode_srgb;
    for i in 0..=1000 {
        let x = i as f64 / 1000.0 * 0.02
            + if i > 500 {
                0.3 * (i - 500) as f64 / 500.0
            } else {
                0.0
            };
        let s = if x <= 0.003_130_8 {
            12.92 * x
        } else {
            1.055 * x.powf(1.0 / 2.4) - 0.055
        };
        let expected = (s * 255.0).round();
        let got = encode_srgb(x as f32) as f64;
        assert!(
            (got - expected).abs() <= 1.0 && (x > 0.003 || got == expected),
            "{x}: {got} against {expected}"
        );
    }
    assert_eq!(encode_srgb(0.002), 7);
    assert_eq!(encode_srgb(f32::NAN), 0);
    assert_eq!(encode_srgb(2.0), 255);
}
