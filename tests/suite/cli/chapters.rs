//! Chapters 1 to 9 as a user runs them: each one's figures as one JSON object on stdout, its
//! pictures and tables written, and its own flags' mistakes as one-line errors.

use super::{
    assert_one_line_error, run, run_json, run_ok, tmp, CH01, CH02, CH06, CH07, CH08, CH09,
};

#[test]
fn ch01_json_reports_the_teapot_figures() {
    let out = tmp("ch01.png");
    let v = run_json(
        CH01,
        &[
            "--json",
            "--width",
            "64",
            "--height",
            "48",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let area = v["surface_area"].as_f64().unwrap();
    let limit = v["limit_surface_area"].as_f64().unwrap();
    assert!(
        ((area - limit) / limit).abs() < 0.01,
        "area {area} vs limit {limit}"
    );
    let mut extent: Vec<f64> = v["limit_extent"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    extent.sort_by(f64::total_cmp);
    for (got, want) in extent.iter().zip([3.15, 4.0, 6.434]) {
        assert!((got - want).abs() < 5e-4, "limit extent {extent:?}");
    }
    assert_eq!(v["inward_faces"], 0);
    assert_eq!(v["dropped_degenerate"], 64);
    assert!(image::open(&out).is_ok());
}

#[test]
fn ch02_writes_a_png_of_the_requested_size() {
    let out = tmp("ch02.png");
    let o = run_ok(
        CH02,
        &[
            "--width",
            "80",
            "--height",
            "60",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (80, 60));
    assert!(
        String::from_utf8_lossy(&o.stdout).contains("shading"),
        "a human table on stdout"
    );
}

#[test]
fn ch08_sweeps_charts_and_reports_primary_ray_figures() {
    let dir = tmp("ch08");
    let out = dir.join("ch08.png");
    let v = run_json(
        CH08,
        &[
            "--triangles",
            "1100",
            "--width",
            "48",
            "--height",
            "32",
            "--reps",
            "1",
            "--json",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(v["disagreements"], 0);
    let sweep = v["sweep"].as_array().unwrap();
    // Torus 100 and 1000 (1024 triangles), teapot 1, 2, 4 (52, 240, 992).
    assert_eq!(sweep.len(), 5, "{sweep:?}");
    for key in ["csv", "throughput_chart", "build_chart", "image"] {
        let path = v[key].as_str().unwrap();
        let min = if key == "csv" { 100 } else { 1000 };
        assert!(
            std::fs::metadata(path).unwrap().len() > min,
            "{key}: {path}"
        );
    }
    let chart = image::open(v["throughput_chart"].as_str().unwrap())
        .unwrap()
        .into_rgb8();
    let coloured = chart
        .pixels()
        .filter(|p| p.0[0].abs_diff(p.0[2]) > 60)
        .count();
    assert!(
        coloured > 500,
        "the chart draws its series ({coloured} coloured pixels)"
    );
    let csv = std::fs::read_to_string(v["csv"].as_str().unwrap()).unwrap();
    assert_eq!(csv.lines().count(), 6);

    let v = run_json(
        CH08,
        &[
            "--mesh",
            "bench-torus",
            "--triangles",
            "4000",
            "--width",
            "64",
            "--height",
            "48",
            "--primary-only",
            "--reps",
            "1",
            "--json",
        ],
    );
    for key in [
        "build_ms",
        "build_ms_1t",
        "rays",
        "mrays_per_s",
        "mrays_per_s_1t",
        "hit_fraction",
        "accel_bytes_per_triangle",
    ] {
        assert!(
            v[key].as_f64().is_some_and(|x| x > 0.0),
            "{key}: {}",
            v[key]
        );
    }
    assert_eq!(v["rays"], 64 * 48);
    // nv = round(sqrt(4000 / 4)) = 32, nu = 64: 4096 triangles, as Embree builds it.
    assert_eq!(v["triangles"], 4096);
}

#[test]
fn ch09_prints_the_leak_table_as_json() {
    let v = run_json(CH09, &["--json"]);
    let rows = v["leaks"].as_array().unwrap();
    assert_eq!(rows.len(), 30, "2 methods × 3 meshes × 5 transforms");
    assert_eq!(v["watertight_leaks"], 0);
    // The watertight test leaks nowhere, not even 1e5 from the origin: the near rays that miss
    // there pass outside the triangles (an ulp is 0.008 there), and are counted apart.
    assert_eq!(v["watertight_near_leaks"], 0);
    assert!(v["near_rays_outside"].as_u64().unwrap() > 0);
    assert!(v["moller_trumbore_near_leaks"].as_u64().unwrap() > 0);
    for key in [
        "method",
        "mesh",
        "transform",
        "rays",
        "leaks",
        "near_rays",
        "near_leaks",
        "near_outside",
        "bvh_losses",
    ] {
        assert!(rows[0].get(key).is_some(), "{key}");
    }
}

#[test]
fn ch06_prints_acne_below_surface_and_terminator_figures() {
    let dir = tmp("ch06");
    let out = dir.join("ch06.png");
    let v = run_json(
        CH06,
        &[
            "--json",
            "--width",
            "96",
            "--height",
            "72",
            "--depth",
            "2",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_eq!(v["robust_acne_pixels_worst_render"], 0);
    let acne: Vec<u64> = v["acne"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["offset"] == "naive")
        .map(|r| r["acne_pixels"].as_u64().unwrap())
        .collect();
    assert_eq!(
        v["naive_acne_pixels_worst_render"].as_u64(),
        acne.iter().max().copied(),
        "the worst naive render, not a sum over renders"
    );
    assert!(acne.iter().any(|&n| n > 0));
    assert_eq!(v["depth"], 2);
    assert_eq!(v["acne"].as_array().unwrap().len(), 18, "3 offsets × 2 × 3");
    for row in v["below_surface"].as_array().unwrap() {
        assert_eq!(row["after_pixels"], 0, "{row}");
    }
    assert_eq!(v["terminator"].as_array().unwrap().len(), 8);
    for key in [
        "image",
        "flat_image",
        "acne_image",
        "below_surface_image",
        "terminator_image",
    ] {
        let path = v[key].as_str().unwrap();
        assert!(image::open(path).is_ok(), "{key}: {path}");
    }
    assert_one_line_error(&run(CH06, &["--reflectance", "1.5"]), "--reflectance");
    assert_one_line_error(&run(CH06, &["--depth", "99"]), "--depth");
}

#[test]
fn ch07_sweeps_charts_and_picks_the_cheapest_point_within_budget() {
    let dir = tmp("ch07");
    let out = dir.join("ch07.png");
    let v = run_json(
        CH07,
        &[
            "--json",
            "--width",
            "48",
            "--height",
            "36",
            "--samples",
            "1",
            "--reps",
            "1",
            "--max-error",
            "2",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let points = v["points"].as_array().unwrap();
    assert_eq!(
        points.len(),
        2 * (7 * 6 + 5 * 2 + 1) + 4,
        "2 surfaces × (7 tessellations × 6 mesh methods, 5 × Phong and PN, the exact surface), \
         and 4 adaptive teapots"
    );
    assert_eq!(
        points
            .iter()
            .filter(|p| p["method"] == "adaptive_angle")
            .count(),
        4
    );
    assert_eq!(
        v["charts"].as_array().unwrap().len(),
        2 * 4,
        "angle, image, silhouette, triangles"
    );
    let choice = &v["choice"];
    let (cost, error) = (
        choice["render_ms"].as_f64().unwrap(),
        choice["mean_deg"].as_f64().unwrap(),
    );
    assert!(error <= 2.0, "{choice}");
    assert_eq!(choice["pareto"], true);
    for p in points.iter().filter(|p| p["surface"] == "teapot") {
        if p["render_ms"].as_f64().unwrap() < cost {
            assert!(
                p["mean_deg"].as_f64().unwrap() > 2.0,
                "cheaper within budget: {p}"
            );
        }
    }
    let csv = std::fs::read_to_string(v["csv"].as_str().unwrap()).unwrap();
    assert_eq!(csv.lines().count(), 1 + points.len());
    for chart in v["charts"].as_array().unwrap() {
        let png = chart.as_str().unwrap();
        assert!(image::open(png).is_ok(), "{png}");
        assert!(std::path::Path::new(png).with_extension("svg").exists());
    }
    assert!(image::open(&out).is_ok());
    assert_one_line_error(
        &run(
            CH07,
            &[
                "--max-error",
                "1e-9",
                "--width",
                "16",
                "--height",
                "12",
                "--reps",
                "1",
                "--out",
                out.to_str().unwrap(),
            ],
        ),
        "no measured point",
    );
    assert_one_line_error(&run(CH07, &["--mesh", "cube"]), "teapot or sphere");
    assert_one_line_error(&run(CH07, &["--max-error", "-1"]), "--max-error");
}
