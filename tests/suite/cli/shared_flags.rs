//! The flags every chapter shares: `--help` lists them, `--out` names the format, an OBJ
//! renders in its material, `--geometry` and `--refine`, `--export-obj` and `--view`.

use super::{assert_one_line_error, run, run_json, run_ok, tmp, CH01, CH02, CH05, CH07};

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
