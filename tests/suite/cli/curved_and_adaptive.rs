//! Chapters 10 and 11 as a user runs them, and `--adaptive` wherever a chapter takes it: the
//! figures as JSON, the budget met under every weighting, and the flag's errors in one line.

use super::{assert_one_line_error, run, run_json, tmp, CH05, CH07, CH09, CH10, CH11};

#[test]
fn ch10_prints_rows_and_the_exact_figures_as_json() {
    let out = tmp("ch10.png");
    let v = run_json(
        CH10,
        &[
            "--json",
            "--width",
            "64",
            "--height",
            "48",
            "--adaptive",
            "4",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(
        rows.len(),
        4 * 5 + 4 + 1,
        "4 rungs × (5 n and the adaptive teapot), exact"
    );
    let adaptive: Vec<&serde_json::Value> = rows
        .iter()
        .filter(|r| !r["adaptive_deg"].is_null())
        .collect();
    assert_eq!(adaptive.len(), 4);
    for r in &adaptive {
        assert_eq!(r["adaptive_deg"], 4.0);
        assert!(r["tessellation"].is_null(), "{r}");
    }
    let smooth = adaptive
        .iter()
        .find(|r| r["geometry"] == "mesh" && r["shading"] == "smooth")
        .expect("the smooth adaptive mesh");
    assert!(smooth["p95_deg"].as_f64().unwrap() <= 4.0, "{smooth}");
    for key in [
        "geometry",
        "tessellation",
        "refine",
        "triangles",
        "silhouette_pixels",
        "silhouette_per_mille",
        "max_position_error",
        "mean_deg",
        "p95_deg",
        "max_deg",
        "terminator_percent",
        "ns_per_ray",
    ] {
        assert!(
            rows.iter().all(|r| r.get(key).is_some()),
            "a row lacks {key}"
        );
    }
    let exact = rows.last().unwrap();
    assert_eq!(exact["geometry"], "exact");
    assert_eq!(exact["silhouette_pixels"], 0);
    assert!(v["exact"]["ns_per_ray"].as_f64().unwrap() > 0.0);
    assert_eq!(v["exact"]["stability"].as_array().unwrap().len(), 2);
    let strip = image::open(&out).unwrap();
    assert_eq!(strip.height(), 24, "panels are half the image size");
    assert!(out.with_file_name("ch10_silhouette_vs_cost.png").exists());
    assert_one_line_error(&run(CH10, &["--geometry", "pn"]), "chapter 10 measures");
}

#[test]
fn adaptive_flag_errors_are_one_line() {
    for (bin, args, says) in [
        (
            CH05,
            &["--adaptive", "2", "--tessellation", "8"][..],
            "cannot be used with",
        ),
        (CH05, &["--adaptive", "0.1"][..], "at least 0.25"),
        (
            CH05,
            &["--adaptive", "2", "--mesh", "torus"][..],
            "only the teapot",
        ),
        (CH05, &["--adaptive-px", "1"][..], "--adaptive"),
        (CH07, &["--adaptive", "0.1"][..], "at least 0.25"),
        (CH11, &["--tessellation", "4"][..], "chapter 11"),
    ] {
        assert_one_line_error(&run(bin, args), says);
    }
}

#[test]
fn chapters_take_the_adaptive_teapot() {
    let out = tmp("ch05_adaptive.png");
    let v = run_json(
        CH05,
        &[
            "--json",
            "--width",
            "96",
            "--height",
            "72",
            "--samples",
            "1",
            "--adaptive",
            "4",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(v["adaptive_deg"], 4.0);
    assert!(v["tessellation"].is_null());
    let v = run_json(
        CH09,
        &[
            "--json",
            "--adaptive",
            "2",
            "--width",
            "96",
            "--height",
            "72",
        ],
    );
    assert_eq!(v["watertight_leaks"], 0, "{v}");
}

#[test]
fn ch11_json_compares_uniform_and_adaptive() {
    let out = tmp("ch11.png");
    let v = run_json(
        CH11,
        &[
            "--json",
            "--width",
            "128",
            "--height",
            "96",
            "--samples",
            "1",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let budgets = v["budgets"].as_array().unwrap();
    assert_eq!(budgets.len(), 4);
    for b in budgets {
        let budget = b["budget_deg"].as_f64().unwrap();
        for key in [
            "tessellation",
            "triangles",
            "mean_deg",
            "p95_deg",
            "max_deg",
        ] {
            assert!(!b["uniform"][key].is_null(), "uniform.{key}: {b}");
        }
        for key in [
            "triangles",
            "mean_deg",
            "p95_deg",
            "max_deg",
            "leaks",
            "patch_rates",
        ] {
            assert!(!b["adaptive"][key].is_null(), "adaptive.{key}: {b}");
        }
        assert!(b["adaptive"]["p95_deg"].as_f64().unwrap() <= budget, "{b}");
        assert!(b["uniform"]["p95_deg"].as_f64().unwrap() <= budget, "{b}");
        assert_eq!(b["adaptive"]["leaks"], 0);
        assert_eq!(b["adaptive"]["patch_rates"].as_array().unwrap().len(), 32);
        // The pixel bound only adds triangles, and keeps the normal budget and the seams.
        let bound = &b["pixel_bound"];
        assert_eq!(bound["px"], 1.0);
        assert!(bound["triangles"].as_u64() >= b["adaptive"]["triangles"].as_u64());
        assert!(bound["p95_deg"].as_f64().unwrap() <= budget, "{b}");
        assert_eq!(bound["leaks"], 0);
    }
    assert_eq!(v["pixel_bound"].as_array().unwrap().len(), 4);
    for row in v["pixel_bound"].as_array().unwrap() {
        // Against the best uniform mesh that meets both: the p95 and the same outline.
        let both = &row["best_uniform"];
        assert!(both["p95_deg"].as_f64().unwrap() <= row["budget_deg"].as_f64().unwrap());
        assert!(
            row["best_uniform_silhouette_pixels"].as_u64() <= row["silhouette_pixels"].as_u64()
        );
        assert!(row["ratio_to_best_uniform"].as_f64().unwrap() > 0.0);
    }
    let cameras = v["cameras"].as_array().unwrap();
    assert_eq!(cameras.len(), 8);
    // Every row, at every camera: the baseline is named, and nothing is turned over.
    for row in budgets.iter().chain(cameras) {
        let best = &row["best_uniform"];
        for key in ["weighting", "tessellation", "triangles", "p95_deg"] {
            assert!(!best[key].is_null(), "best_uniform.{key}: {row}");
        }
        let ratio = row["ratio_to_best_uniform"].as_f64().unwrap();
        let adaptive = row["adaptive"]["triangles"]
            .as_u64()
            .or(row["adaptive_triangles"].as_u64())
            .unwrap();
        assert!((ratio - best["triangles"].as_f64().unwrap() / adaptive as f64).abs() < 1e-9);
        assert_eq!(row["folds"], 0, "{row}");
        let max = row["adaptive"]["max_deg"]
            .as_f64()
            .or(row["max_deg"].as_f64())
            .unwrap();
        assert!(max < 90.0, "largest error {max}°: {row}");
    }
    assert_eq!(v["folds"], 0);
    assert_eq!(v["every_budget_met"], true);
    assert!(out.exists());
}

/// `--adaptive DEG` plans for the weighting the chapter shades with, so chapter 5's own
/// figure (smooth, barycentric p95 at its camera) meets DEG under every weighting it accepts;
/// the tutorial's u/v, which the planner does not model, is refused in one line.
#[test]
fn chapter_5_meets_its_adaptive_budget_under_every_weighting() {
    let out = tmp("adaptive_weighting.png");
    for weighting in ["area", "uniform", "angle", "max"] {
        let v = run_json(
            CH05,
            &[
                "--json",
                "--adaptive",
                "2",
                "--weighting",
                weighting,
                "--width",
                "128",
                "--height",
                "96",
                "--out",
                out.to_str().unwrap(),
            ],
        );
        let smooth = &v["accuracy"][2];
        assert_eq!(smooth["method"], "smooth_barycentric");
        let p95 = smooth["p95_deg"].as_f64().unwrap();
        assert!(p95 <= 2.0, "{weighting}: p95 {p95}° over the 2° budget");
    }
    assert_one_line_error(&run(CH05, &["--adaptive", "2", "--uv", "article"]), "--uv");
}
