//! The reader's workflow: updating goldens lists exactly what changed and writes only that;
//! compare writes its pictures and measures; the report links every image it shows.

use smoothray::chapters::goldens::{self, Golden};
use smoothray::chapters::{ch01_cross_product, ch02_flat_shading, ch04_uv_vs_barycentric};
use smoothray::chapters::{ch05_smooth_shading, ch06_reflective};
use smoothray::measure::image_diff::over_threshold_percent;
use smoothray::tools::compare::{compare_images, golden_for};
use smoothray::tools::golden::{apply_updates, golden_path, plan_updates, Change};
use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("workflow")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A copy of the goldens to update without touching the real ones.
fn golden_copy(name: &str) -> PathBuf {
    let dir = tmp(name);
    for g in goldens::all() {
        std::fs::copy(golden_path(g.name), dir.join(format!("{}.png", g.name))).unwrap();
    }
    dir
}

/// Dimming the key light of every scene changes exactly the goldens it lights: not the
/// unlit normals of chapter 1, not chapter 4's heatmap, not the terminator scenes (their own
/// light). Only those are written, and afterwards nothing is left to update.
#[test]
fn a_dimmer_key_light_updates_exactly_the_lit_goldens() {
    let dir = golden_copy("dim");
    let own_light = [
        ch06_reflective::TERMINATOR_FLAT.name,
        ch06_reflective::TERMINATOR_HANIKA.name,
    ];
    let unlit = [
        ch01_cross_product::GOLDEN.name,
        ch04_uv_vs_barycentric::GOLDEN.name,
    ];
    let dimmed = |g: &Golden| {
        let mut scene = (g.scene)()?;
        if !own_light.contains(&g.name) {
            scene.lights[0].intensity *= 0.9;
        }
        Ok(g.render_scene(&scene))
    };
    let all = goldens::all();
    let updates = plan_updates(&all, &dir, dimmed).unwrap();
    let changed: Vec<&str> = updates
        .iter()
        .filter(|u| u.change != Change::Unchanged)
        .map(|u| u.name.as_str())
        .collect();
    let expected: Vec<&str> = all
        .iter()
        .map(|g| g.name)
        .filter(|n| !unlit.contains(n) && !own_light.contains(n))
        .collect();
    assert_eq!(changed, expected);
    for u in &updates {
        if let Change::Changed(m) = &u.change {
            assert!(
                m.max_channel_diff > 0 && m.flip_mean > 0.0,
                "{}: {m:?}",
                u.name
            );
            assert!(
                !u.within_tolerance,
                "{}: a dimmer light passed: {m:?}",
                u.name
            );
        }
    }
    let before = std::fs::read(dir.join("ch01_cross_product.png")).unwrap();
    assert_eq!(apply_updates(&updates, &dir).unwrap(), expected.len());
    assert_eq!(
        std::fs::read(dir.join("ch01_cross_product.png")).unwrap(),
        before
    );
    let again = plan_updates(&all, &dir, dimmed).unwrap();
    assert!(again.iter().all(|u| u.change == Change::Unchanged));
    // No temporary files are left behind by the atomic writes.
    let leftovers = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .starts_with('.')
        })
        .count();
    assert_eq!(leftovers, 0);
}

/// With nothing changed, the current goldens are all unchanged, and a missing one is new.
#[test]
fn unchanged_goldens_are_unchanged_and_missing_ones_new() {
    let dir = golden_copy("same");
    std::fs::remove_file(dir.join("ch02_flat_shading.png")).unwrap();
    let updates = plan_updates(&goldens::all(), &dir, Golden::render).unwrap();
    for u in &updates {
        let expected = if u.name == ch02_flat_shading::GOLDEN.name {
            Change::New
        } else {
            Change::Unchanged
        };
        assert_eq!(u.change, expected, "{}", u.name);
        assert_eq!(
            u.within_tolerance,
            expected == Change::Unchanged,
            "{}",
            u.name
        );
    }
}

/// A golden that differs from its file by rounding (two levels in 16 pixels, as another
/// platform's libm might) is changed but within its tolerance: the dry run judges as the
/// golden tests do.
#[test]
fn a_rounding_change_is_a_change_within_tolerance() {
    let dir = golden_copy("pixel");
    let g = &ch02_flat_shading::GOLDEN;
    let rounded_otherwise = |golden: &Golden| {
        let mut image = golden.render()?;
        for x in 100..116 {
            let p = image.get_pixel_mut(x, 100);
            p.0[0] = p.0[0].saturating_add(2);
        }
        Ok(image)
    };
    let updates = plan_updates(&[g], &dir, rounded_otherwise).unwrap();
    assert!(matches!(updates[0].change, Change::Changed(_)));
    assert!(updates[0].within_tolerance, "{:?}", updates[0].change);
}

#[test]
fn compare_writes_three_pictures_and_measures() {
    let dir = tmp("compare");
    let flat = ch02_flat_shading::GOLDEN.render().unwrap();
    let smooth = ch05_smooth_shading::SMOOTH.render().unwrap();
    let c = compare_images(("flat", &flat), ("smooth", &smooth), 2, &dir).unwrap();
    for p in [&c.side_by_side, &c.heatmap, &c.flip_map] {
        let img = image::open(p).unwrap();
        assert!(img.width() >= flat.width(), "{p}");
    }
    assert_eq!(
        image::open(&c.side_by_side).unwrap().width(),
        3 * flat.width() + 8
    );
    assert!(
        c.metrics.ssim < 0.999 && c.metrics.flip_mean > 0.001,
        "{c:?}"
    );
    assert!((c.over_threshold_percent - c.metrics.changed_fraction * 100.0).abs() < 1e-9);
    assert!(over_threshold_percent(&flat, &smooth, 50) < c.over_threshold_percent);
    let same = compare_images(("a", &flat), ("b", &flat), 0, &dir).unwrap();
    assert_eq!(same.metrics.flip_mean, 0.0);
    assert_eq!(same.over_threshold_percent, 0.0);
    assert!(same.metrics.ssim > 0.99999);
}

#[test]
fn chapters_name_their_goldens() {
    assert_eq!(golden_for("ch05").unwrap().name, "ch05_smooth_shading");
    assert_eq!(golden_for("5").unwrap().name, "ch05_smooth_shading");
    assert_eq!(
        golden_for("ch05_smooth_article_uv").unwrap().name,
        "ch05_smooth_article_uv"
    );
    assert_eq!(golden_for("ch06").unwrap().name, "ch06_reflective_flat");
    for bad in ["ch99", "ch07", "teapot", ""] {
        let e = golden_for(bad).unwrap_err().to_string();
        assert!(e.contains("no such chapter image"), "{bad}: {e}");
    }
}

/// The report shows every golden with its three comparison images, and every image it links
/// exists beside it.
#[test]
fn the_report_links_only_images_that_exist() {
    let dir = tmp("report");
    let report = smoothray::tools::report::write_report(&dir).unwrap();
    let html = std::fs::read_to_string(&report.page).unwrap();
    let sources: Vec<&str> = html
        .split("src=\"")
        .skip(1)
        .map(|s| &s[..s.find('"').unwrap()])
        .collect();
    assert_eq!(sources.len(), report.images);
    assert_eq!(
        report.images,
        4 * goldens::all().len(),
        "no tour figures yet"
    );
    for src in sources {
        assert!(dir.join(src).exists(), "{src}");
    }
    assert!(report.goldens.iter().all(|g| g.passes));
    assert!(html.contains("data") && html.contains("imagesBroken"));
}

/// A heatmap's legend reads: under the colour ramp, its five ticks are drawn in the embedded
/// DejaVu Sans (white glyphs in the tick rows, at both ends), and the last carries the unit.
#[test]
fn heatmap_legends_have_ticks_and_a_unit() {
    use smoothray::io::picture::{heatmap, LEGEND_HEIGHT};
    let (w, h) = (120, 10);
    let values = vec![Some(1.0f32); (w * h) as usize];
    let plain = heatmap(&values, w, h, 8.0, "");
    let degrees = heatmap(&values, w, h, 8.0, "°");
    assert_eq!(plain.height(), h + LEGEND_HEIGHT);
    let lit = |img: &image::RgbImage, xs: std::ops::Range<u32>| {
        xs.flat_map(|x| (h + 7..h + LEGEND_HEIGHT).map(move |y| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0.iter().all(|&c| c > 200))
            .count()
    };
    assert!(lit(&plain, 0..10) > 3, "the tick '0' at the left end");
    assert!(lit(&plain, w - 10..w) > 3, "the tick '8' at the right end");
    let legend = |img: &image::RgbImage, xs: std::ops::Range<u32>| {
        xs.flat_map(|x| (h..h + LEGEND_HEIGHT).map(move |y| img.get_pixel(x, y).0))
            .collect::<Vec<_>>()
    };
    assert_ne!(
        legend(&plain, w - 16..w),
        legend(&degrees, w - 16..w),
        "the unit after the last tick"
    );
    assert_eq!(
        legend(&plain, 0..w - 30),
        legend(&degrees, 0..w - 30),
        "only the last tick carries the unit"
    );
    let first_rows = |img: &image::RgbImage| img.as_raw()[..(w * (h + 6) * 3) as usize].to_vec();
    assert_eq!(
        first_rows(&plain),
        first_rows(&degrees),
        "the unit changes only the ticks"
    );
}

/// Log axes are labelled at every power of ten they span, and at 2 and 5 times each when they
/// span three decades or fewer, so a narrow axis (chapter 10's 30–70 ns) still has ticks.
#[test]
fn log_axes_are_labelled_at_every_decade() {
    use smoothray::io::chart::log_ticks;
    assert_eq!(log_ticks(&(10.0..100.0)), vec![10.0, 20.0, 50.0, 100.0]);
    let three_decades = log_ticks(&(0.1..100.0));
    assert_eq!(three_decades.len(), 10, "{three_decades:?}");
    assert!([0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0]
        .iter()
        .zip(&three_decades)
        .all(|(a, b)| (a - b).abs() < 1e-12 * a));
    assert_eq!(
        log_ticks(&(0.1..1000.0)).len(),
        5,
        "four decades: powers of ten only"
    );
    let wide = log_ticks(&(1.0..1e6));
    assert_eq!(wide, (0..=6).map(|d| 10f64.powi(d)).collect::<Vec<_>>());
}
