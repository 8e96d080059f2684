//! The tools beside the chapters: `compare` writes its pictures and prints its metrics, and
//! `update_goldens --dry-run` finds every golden within its tolerance.

use super::{assert_one_line_error, run, run_json, tmp, COMPARE, UPDATE_GOLDENS};

#[test]
fn compare_two_files_writes_its_pictures_and_prints_json() {
    let dir = tmp("compare");
    let golden = |n: &str| format!("{}/golden/{n}.png", env!("CARGO_MANIFEST_DIR"));
    let (a, b) = (golden("ch02_flat_shading"), golden("ch05_smooth_shading"));
    let out = dir.to_str().unwrap();
    let v = run_json(
        COMPARE,
        &[&a, &b, "--json", "--out", out, "--threshold", "10"],
    );
    for key in ["side_by_side", "heatmap", "flip_map"] {
        assert!(image::open(v[key].as_str().unwrap()).is_ok(), "{key}");
    }
    let over = v["over_threshold_percent"].as_f64().unwrap();
    assert!(over > 0.0 && over < 100.0 * v["changed_fraction"].as_f64().unwrap());
    assert!(v["ssim"].as_f64().unwrap() < 1.0 && v["flip_mean"].as_f64().unwrap() > 0.0);
    assert_eq!(v["threshold_levels"], 10);
    let text = run(COMPARE, &["--chapters", "ch02", "ch05", "--out", out]);
    assert!(text.status.success());
    let text = String::from_utf8_lossy(&text.stdout);
    for word in ["ssim", "rms", "flip", "over threshold"] {
        assert!(text.contains(word), "{word} in {text}");
    }
    assert_one_line_error(&run(COMPARE, &["no_such.png", &b]), "no_such.png");
    let small = dir.join("small.png");
    image::RgbImage::new(4, 4).save(&small).unwrap();
    assert_one_line_error(
        &run(COMPARE, &[&a, small.to_str().unwrap()]),
        "differ in size",
    );
    assert_one_line_error(&run(COMPARE, &["--chapters", "ch02", "ch99"]), "ch99");
    assert_one_line_error(&run(COMPARE, &[&a]), "B");
}

/// The dry run judges as the golden tests do, by each golden's tolerance: on another platform a
/// golden may differ in a few pixels and still pass. It writes nothing.
#[test]
fn update_goldens_dry_run_finds_every_golden_within_tolerance() {
    let v = run_json(UPDATE_GOLDENS, &["--dry-run", "--json"]);
    assert_eq!(v["outside_tolerance"].as_array().unwrap().len(), 0, "{v}");
    for g in v["goldens"].as_array().unwrap() {
        assert_eq!(g["within_tolerance"], true, "{g}");
        if g["change"]["status"] != "unchanged" {
            eprintln!("{} changed, within its tolerance: {g}", g["name"]);
        }
    }
    assert_eq!(v["written"], 0);
    assert_eq!(
        v["goldens"].as_array().unwrap().len(),
        smoothray::chapters::goldens::all().len()
    );
}
