//! The chapter binaries as a user runs them: JSON on stdout, errors as one line and exit 1.

use std::path::PathBuf;
use std::process::{Command, Output};

fn run(bin: &str, args: &[&str]) -> Output {
    Command::new(bin)
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Runs `bin` and demands success: on failure the assertion shows its stderr.
fn run_ok(bin: &str, args: &[&str]) -> Output {
    let o = run(bin, args);
    assert!(
        o.status.success(),
        "{bin} {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// Runs `bin` with `--json` among `args`, demands success, and parses stdout as exactly one
/// JSON object (progress and messages go to stderr).
fn run_json(bin: &str, args: &[&str]) -> serde_json::Value {
    let o = run_ok(bin, args);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "{bin}: stdout is not one JSON object ({e}): {}",
            String::from_utf8_lossy(&o.stdout)
        )
    });
    assert!(
        v.is_object(),
        "{bin}: stdout is JSON but not an object: {v}"
    );
    v
}

fn tmp(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const CH01: &str = env!("CARGO_BIN_EXE_ch01_cross_product");
const CH02: &str = env!("CARGO_BIN_EXE_ch02_flat_shading");
const CH05: &str = env!("CARGO_BIN_EXE_ch05_smooth_shading");
const CH06: &str = env!("CARGO_BIN_EXE_ch06_reflective");
const CH07: &str = env!("CARGO_BIN_EXE_ch07_speed_vs_accuracy");
const COMPARE: &str = env!("CARGO_BIN_EXE_compare");
const UPDATE_GOLDENS: &str = env!("CARGO_BIN_EXE_update_goldens");
const CH08: &str = env!("CARGO_BIN_EXE_ch08_acceleration");
const CH09: &str = env!("CARGO_BIN_EXE_ch09_stability");
const CH10: &str = env!("CARGO_BIN_EXE_ch10_curved_silhouettes");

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

fn assert_one_line_error(o: &Output, needle: &str) {
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "exit code; stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "panic: {stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
    assert!(stderr.contains(needle), "expected '{needle}' in: {stderr}");
    assert!(o.stdout.is_empty(), "nothing on stdout");
}

#[test]
fn a_malformed_obj_exits_1_with_a_message() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/index_out_of_range.obj"
    );
    let out = tmp("never.png");
    let o = run(CH02, &["--mesh", file, "--out", out.to_str().unwrap()]);
    assert_one_line_error(&o, "index_out_of_range.obj: line 4");
    assert!(!out.exists(), "no image for a failed run");
}

#[test]
fn bad_flags_exit_1_with_a_message() {
    assert_one_line_error(&run(CH01, &["--width", "0"]), "--width");
    assert_one_line_error(&run(CH01, &["--width", "100000"]), "--width");
    assert_one_line_error(&run(CH01, &["--tessellation", "abc"]), "--tessellation");
    assert_one_line_error(&run(CH01, &["--no-such-flag"]), "--no-such-flag");
    assert_one_line_error(
        &run(CH01, &["--mesh", "dodecahedron"]),
        "unknown mesh 'dodecahedron'",
    );
}

#[test]
fn an_unwritable_output_exits_1_and_leaves_nothing() {
    let blocker = tmp("a_file");
    std::fs::write(&blocker, b"x").unwrap();
    let out = blocker.join("image.png");
    let o = run(
        CH02,
        &[
            "--width",
            "8",
            "--height",
            "8",
            "--out",
            out.to_str().unwrap(),
        ],
    );
    assert_one_line_error(&o, "cannot");
}

#[test]
fn help_lists_the_shared_flags() {
    let o = run(CH02, &["--help"]);
    assert!(o.status.success());
    let text = String::from_utf8_lossy(&o.stdout);
    for flag in [
        "--width",
        "--height",
        "--out",
        "--mesh",
        "--tessellation",
        "--json",
        "--geometry",
        "--refine",
        "--adaptive",
        "--samples",
        "--view",
        "--export-obj",
    ] {
        assert!(text.contains(flag), "--help lacks {flag}");
    }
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

/// `--out` names the format: a .jpg is a JPEG, and a format smoothray does not write is a
/// one-line error before any work is done.
#[test]
fn the_output_extension_names_the_format() {
    let jpg = tmp("flat.JPG");
    run_ok(
        CH02,
        &[
            "--width",
            "40",
            "--height",
            "30",
            "--out",
            jpg.to_str().unwrap(),
        ],
    );
    let bytes = std::fs::read(&jpg).unwrap();
    assert_eq!(&bytes[..3], &[0xFF, 0xD8, 0xFF], "a JPEG starts with SOI");
    assert_eq!(
        image::guess_format(&bytes).unwrap(),
        image::ImageFormat::Jpeg
    );
    for bad in ["flat.bmp", "flat"] {
        let path = tmp(bad);
        let o = run(CH02, &["--out", path.to_str().unwrap()]);
        assert_one_line_error(&o, ".png, .jpg or .jpeg");
        assert!(!path.exists(), "{bad} was written");
    }
}

/// An OBJ's material colour (`Kd` in its .mtl) is the colour it renders in, and the figures
/// say where the colour came from.
#[test]
fn an_obj_renders_in_its_material_colour() {
    let obj = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/with_mtl.obj");
    let render = |mesh: &str, name: &str| {
        let out = tmp(name);
        let v = run_json(
            CH02,
            &[
                "--json",
                "--mesh",
                mesh,
                "--width",
                "64",
                "--height",
                "48",
                "--out",
                out.to_str().unwrap(),
            ],
        );
        (v, image::open(&out).unwrap().into_rgb8())
    };
    let (v, image) = render(obj, "green.png");
    assert_eq!(v["material_color_from"], "material file (Kd)");
    let kd: Vec<f64> = v["material_color"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert!(
        (kd[0] - 0.1).abs() < 1e-6 && (kd[1] - 0.8).abs() < 1e-6 && (kd[2] - 0.2).abs() < 1e-6,
        "{kd:?}"
    );
    let green = |img: &image::RgbImage| {
        img.pixels()
            .filter(|p| p[1] as i32 > p[0] as i32 + 50 && p[1] as i32 > p[2] as i32 + 30)
            .count()
    };
    assert!(green(&image) > 100, "{} green pixels", green(&image));
    let (v, teapot) = render("teapot", "red.png");
    assert_eq!(v["material_color_from"], "default");
    assert_eq!(green(&teapot), 0);
}

#[test]
fn geometry_exact_without_an_exact_surface_exits_1_and_curved_obj_meshes_render() {
    let obj = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/with_mtl.obj");
    let out = tmp("curved_obj.png");
    let out = out.to_str().unwrap();
    let size = ["--width", "32", "--height", "24", "--out", out];
    let exact = [&["--geometry", "exact", "--mesh", obj][..], &size].concat();
    assert_one_line_error(&run(CH02, &exact), "has no exact surface");
    let cube = [&["--geometry", "exact", "--mesh", "cube"][..], &size].concat();
    assert_one_line_error(&run(CH05, &cube), "mesh 'cube' has no exact surface");
    assert_one_line_error(&run(CH02, &["--refine", "0"]), "--refine");
    assert_one_line_error(&run(CH02, &["--geometry", "bezier"]), "--geometry");
    // Phong and PN curve any mesh, an OBJ file's too: the triangles multiply by refine².
    for (geometry, refine) in [("phong", 3u32), ("pn", 2)] {
        let k = refine.to_string();
        let args = [
            &[
                "--json",
                "--geometry",
                geometry,
                "--refine",
                &k,
                "--mesh",
                obj,
            ][..],
            &size,
        ];
        let v = run_json(CH02, &args.concat());
        assert_eq!(v["geometry"], geometry);
        assert_eq!(v["refine"], refine);
        let flat = run_json(CH02, &[&["--json", "--mesh", obj][..], &size].concat());
        assert_eq!(
            v["triangles"].as_u64().unwrap(),
            flat["triangles"].as_u64().unwrap() * (refine * refine) as u64
        );
    }
}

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

const CH11: &str = env!("CARGO_BIN_EXE_ch11_adaptive");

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

/// `--export-obj` writes the mesh the chapter traced, refined meshes too, with a normal per
/// corner; the file loads back into the chapters with the same triangles. A path that cannot
/// be written, a chapter with no single mesh, and the exact surface are one-line errors.
#[test]
fn export_obj_writes_the_traced_mesh_and_it_loads_back() {
    let obj = tmp("exported.obj");
    let _ = std::fs::remove_file(&obj);
    let out = tmp("exported.png");
    let (o, p) = (obj.to_str().unwrap(), out.to_str().unwrap());
    let size = ["--width", "40", "--height", "30", "--out", p];
    let refined = [
        &["--json", "--geometry", "phong", "--refine", "2"][..],
        &size,
    ]
    .concat();
    let v = run_json(CH05, &[&refined[..], &["--export-obj", o]].concat());
    assert_eq!(v["exported_obj"], o);
    let traced = v["triangles_traced"].as_u64().unwrap();
    assert_eq!(
        traced,
        4032 * 4,
        "teapot n = 8, each triangle refined 2 × 2"
    );
    let text = std::fs::read_to_string(&obj).unwrap();
    assert_eq!(
        text.lines().filter(|l| l.starts_with("f ")).count() as u64,
        traced
    );
    assert_eq!(
        text.lines().filter(|l| l.starts_with("vn ")).count() as u64,
        3 * traced
    );
    let back = run_json(CH02, &[&["--json", "--mesh", o][..], &size].concat());
    assert_eq!(back["triangles_traced"].as_u64().unwrap(), traced);
    let missing = tmp("no_such_folder").join("x.obj");
    assert_one_line_error(
        &run(CH05, &["--export-obj", missing.to_str().unwrap()]),
        "does not exist",
    );
    assert_one_line_error(&run(CH05, &["--export-obj", "mesh.stl"]), ".obj");
    assert_one_line_error(
        &run(CH07, &["--export-obj", o]),
        "chapter 7 traces many meshes",
    );
    assert_one_line_error(
        &run(
            CH05,
            &[&size[..], &["--geometry", "exact", "--export-obj", o]].concat(),
        ),
        "not a mesh",
    );
}

/// `--view` moves the camera around the same framing: every view renders a different image,
/// the figures say which view they were measured from (chapter 5's error follows the camera),
/// and a view that does not exist is a one-line error naming the choices.
#[test]
fn view_moves_the_camera_and_the_measurement_follows() {
    let mut images = Vec::new();
    let mut p95 = Vec::new();
    for view in ["standard", "left_low", "high_back"] {
        let out = tmp(&format!("view_{view}.png"));
        let size = [
            "--width",
            "48",
            "--height",
            "36",
            "--out",
            out.to_str().unwrap(),
        ];
        let v = run_json(CH05, &[&["--json", "--view", view][..], &size].concat());
        assert_eq!(v["view"], view);
        p95.push(v["accuracy"][2]["p95_deg"].as_f64().unwrap());
        assert_eq!(v["accuracy"][2]["method"], "smooth_barycentric");
        images.push(std::fs::read(&out).unwrap());
    }
    for i in 0..3 {
        for j in i + 1..3 {
            assert_ne!(
                images[i], images[j],
                "views {i} and {j} show the same image"
            );
            assert_ne!(p95[i], p95[j], "views {i} and {j} measured the same p95");
        }
    }
    assert_one_line_error(&run(CH05, &["--view", "above"]), "high_back");
    let ch11 = env!("CARGO_BIN_EXE_ch11_adaptive");
    assert_one_line_error(&run(ch11, &["--view", "left_low"]), "every view itself");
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

/// The exact surface frames its own camera by its exact bounds, so `--geometry exact` renders
/// the same image whatever `--tessellation` the mesh behind it had.
#[test]
fn the_exact_surface_does_not_move_with_the_tessellation() {
    let images: Vec<Vec<u8>> = ["2", "16"]
        .iter()
        .map(|n| {
            let out = tmp(&format!("exact_n{n}.png"));
            let args = [
                "--geometry",
                "exact",
                "--tessellation",
                n,
                "--width",
                "64",
                "--height",
                "48",
            ];
            run_ok(
                CH01,
                &[&args[..], &["--out", out.to_str().unwrap()]].concat(),
            );
            std::fs::read(&out).unwrap()
        })
        .collect();
    assert_eq!(
        images[0], images[1],
        "the exact render moved with the tessellation"
    );
}
