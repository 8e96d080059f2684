//! Where methods fail (chapter 9): leaks at shared edges, degenerate and grazing triangles, the
//! tutorial's u/v outside its domain, hostile scenes, and random bytes as OBJ files.

use glam::Vec3;
use proptest::prelude::*;
use smoothray::chapters::ch09_stability::{leak_meshes, leak_table};
use smoothray::chapters::goldens;
use smoothray::geometry::barycentric::{article_uv, barycentric};
use smoothray::geometry::normals::{face_normal, Weighting};
use smoothray::geometry::obj::parse_obj;
use smoothray::render::camera::render;
use smoothray::render::scene::{Light, Scene};
use smoothray::trace::ray::Ray;
use smoothray::trace::triangle::{intersect_moller_trumbore, intersect_watertight, WatertightRay};

#[test]
fn the_watertight_test_never_leaks_and_moller_trumbore_does() {
    let rows = leak_table(&leak_meshes(4).unwrap());
    assert_eq!(rows.len(), 2 * 3 * 5);
    for r in &rows {
        assert!(r.rays > 100, "{r:?}");
        if r.method == "watertight" {
            assert_eq!(r.leaks, 0, "{r:?}");
            assert_eq!(r.bvh_losses, 0, "the BVH loses no hit: {r:?}");
            // Near rays that truly cross a triangle (judged in f64) are hit, at every scale.
            assert_eq!(r.near_leaks, 0, "{r:?}");
        }
    }
    // The comparison can fail: the classic test slips between neighbours at the origin.
    let mt: usize = rows
        .iter()
        .filter(|r| r.method == "moller_trumbore" && r.transform == "origin")
        .map(|r| r.near_leaks)
        .sum();
    // Measured: 707 rays at n = 4. Half of that still shows the classic test leaking.
    eprintln!("Möller–Trumbore near leaks at the origin: {mt}");
    assert!(mt > 350, "Möller–Trumbore leaked only {mt} rays");
}

fn coordinate() -> impl Strategy<Value = f32> {
    prop_oneof![
        -10.0f32..10.0,
        Just(0.0),
        Just(1.0),
        Just(-1.0),
        -1e-6f32..1e-6
    ]
}

fn point() -> impl Strategy<Value = Vec3> {
    (coordinate(), coordinate(), coordinate()).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Degenerate and near-degenerate triangles: repeated points, collinear, needles, caps.
fn awkward_triangle() -> impl Strategy<Value = [Vec3; 3]> {
    (
        point(),
        point(),
        point(),
        0.0f32..1.0,
        -1e-7f32..1e-7,
        0usize..5,
    )
        .prop_map(|(a, b, c, t, e, kind)| match kind {
            0 => [a, a, b],                             // repeated vertex
            1 => [a, b, a.lerp(b, t)],                  // collinear
            2 => [a, b, a.lerp(b, t) + Vec3::splat(e)], // cap: angle ≈ 180°
            3 => [a, a + Vec3::splat(e), b],            // needle
            _ => [a, b, c],
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn degenerate_triangles_give_defined_values(t in awkward_triangle(), p in point()) {
        let [a, b, c] = t;
        prop_assert!(face_normal(a, b, c).is_finite());
        if let Some(w) = barycentric(p, a, b, c) {
            prop_assert!(w.iter().all(|x| x.is_finite()), "{w:?}");
        }
        let uv = article_uv(p, a, b, c);
        prop_assert!(uv.u.is_finite() && uv.v.is_finite(), "{uv:?}");
        for weighting in [Weighting::Area, Weighting::Uniform, Weighting::Angle, Weighting::Max] {
            for k in 0..3 {
                prop_assert!(weighting.contribution(t, k).is_finite());
            }
        }
        let ray = Ray::new(p + Vec3::new(0.3, 7.0, 0.2), -Vec3::new(0.3, 7.0, 0.2));
        for hit in [
            intersect_watertight(&WatertightRay::new(&ray), 0, a, b, c, f32::INFINITY),
            intersect_moller_trumbore(&ray, 0, a, b, c, f32::INFINITY),
        ].into_iter().flatten() {
            prop_assert!(hit.t.is_finite() && hit.barycentric[0].is_finite() && hit.barycentric[1].is_finite() && hit.barycentric[2].is_finite());
        }
    }

    #[test]
    fn grazing_rays_give_sane_hits(
        a in point(), b in point(), c in point(),
        s in 0.0f32..1.0, r in 0.0f32..1.0, tilt in -1e-3f32..1e-3, back in 0.0f32..10.0,
    ) {
        let n = face_normal(a, b, c);
        prop_assume!(n.length() > 1e-3);
        let (s, r) = if s + r > 1.0 { (1.0 - s, 1.0 - r) } else { (s, r) };
        let target = a + s * (b - a) + r * (c - a);
        // Almost in the triangle's plane: along an edge, tilted by at most 1e-3.
        let direction = ((b - a).normalize() + n.normalize() * tilt).normalize();
        let origin = target - direction * 5.0;
        let ray = Ray::new(origin, direction);
        if let Some(hit) = intersect_watertight(&WatertightRay::new(&ray), 0, a, b, c, f32::INFINITY) {
            prop_assert!(hit.t.is_finite() && hit.t > 0.0);
            for w in [hit.barycentric[0], hit.barycentric[1], hit.barycentric[2]] {
                prop_assert!((-1e-6..=1.0 + 1e-6).contains(&w), "{hit:?}");
            }
            prop_assert!((hit.barycentric[0] + hit.barycentric[1] + hit.barycentric[2] - 1.0).abs() < 1e-4, "{hit:?}");
            // Moving the origin back along the ray finds the same point, within the distance's
            // conditioning: t is ill-conditioned this close to the plane.
            let farther = Ray::new(origin - direction * back, direction);
            if let Some(h2) = intersect_watertight(&WatertightRay::new(&farther), 0, a, b, c, f32::INFINITY) {
                let moved = (h2.t as f64 - back as f64) - hit.t as f64;
                let bound = 2.0 * (hit_distance_condition([a, b, c], &ray, hit.t)
                    + hit_distance_condition([a, b, c], &farther, h2.t));
                prop_assert!(moved.abs() <= bound, "{} then {} (back {back}): {moved} against {bound}", hit.t, h2.t);
            }
        }
    }

    #[test]
    fn random_bytes_never_panic_the_obj_loader(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = parse_obj("fuzz.obj", &String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn random_obj_statements_load_or_fail_cleanly(
        lines in proptest::collection::vec(
            prop_oneof![
                (coordinate(), coordinate(), coordinate()).prop_map(|(x, y, z)| format!("v {x} {y} {z}")),
                proptest::collection::vec(-6i64..8, 0..6).prop_map(|ix| format!(
                    "f {}", ix.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ")
                )),
                Just("vn 0 1 0".to_string()), Just("vt 0.5 0.5".to_string()),
                Just("f 1/1/1 2//1 3/2".to_string()), Just("v nan 1 inf".to_string()),
                Just("mtllib missing.mtl".to_string()), Just("# comment".to_string()),
                "[ -~]{0,12}",
            ],
            0..24,
        )
    ) {
        if let Ok((mesh, _)) = parse_obj("statements.obj", &lines.join("\n")) {
            prop_assert!(!mesh.triangles.is_empty());
            let image = render(&Scene::standard(mesh), 8, 6, 1);
            prop_assert!(image.pixels.iter().all(|p| p.is_finite()));
        }
    }
}

/// How far rounding may move the watertight test's hit distance along `ray` to triangle
/// `[a, b, c]`, hit at `t`: its edge functions are 2 × 2 determinants of the vertices' coordinates
/// relative to the origin (largest M), rounded by about εM², and t divides their sums by the
/// triangle's area projected across the ray, 2·area·sin θ. So |Δt| ≈ εM²(M + t) / (2·area·sin θ),
/// in f64 from the f32 inputs. The worst of 3 million random grazing cases (this test's
/// distribution) moved 0.79 of it; the test allows twice it. A ray within an ulp of the plane
/// has no meaningful t at all (the bound is then infinite).
fn hit_distance_condition(triangle: [Vec3; 3], ray: &Ray, t: f32) -> f64 {
    let [a, b, c] = triangle.map(|v| v.as_dvec3());
    let cross = (b - a).cross(c - a);
    let sin = ray
        .direction
        .as_dvec3()
        .normalize()
        .dot(cross.normalize())
        .abs();
    let o = ray.origin.as_dvec3();
    let m = [a, b, c]
        .iter()
        .map(|v| (*v - o).abs().max_element())
        .fold(0.0, f64::max);
    let eps = f32::EPSILON as f64;
    eps * m * m * (m + t as f64) / (cross.length() * sin)
}

/// The case that made the grazing-ray property flaky (1 run in 10): a ray 1.6e-7 rad from the
/// triangle's plane, whose hit moved 0.17 nearer when its origin moved 0.088 back. Its t is that
/// ill-conditioned: the move is within `hit_distance_condition`, which is what is true.
#[test]
fn a_grazing_hit_moves_only_within_its_conditioning() {
    let (a, b, c) = (
        Vec3::new(9.110532, 1.0, -1.0),
        Vec3::new(0.0, 1.0, 1.0),
        Vec3::X,
    );
    let (s, r, tilt, back) = (0.15280299f32, 0.2809212f32, -1.5702749e-7f32, 0.08799379f32);
    let n = face_normal(a, b, c);
    let target = a + s * (b - a) + r * (c - a);
    let direction = ((b - a).normalize() + n.normalize() * tilt).normalize();
    let origin = target - direction * 5.0;
    let (ray, farther) = (
        Ray::new(origin, direction),
        Ray::new(origin - direction * back, direction),
    );
    let hit = |r: &Ray| intersect_watertight(&WatertightRay::new(r), 0, a, b, c, f32::INFINITY);
    let (h1, h2) = (hit(&ray).unwrap(), hit(&farther).unwrap());
    let moved = (h2.t as f64 - back as f64) - h1.t as f64;
    assert!(moved < -0.1, "the case still moves the hit nearer: {moved}");
    let bound = hit_distance_condition([a, b, c], &ray, h1.t)
        + hit_distance_condition([a, b, c], &farther, h2.t);
    assert!(moved.abs() <= bound, "{moved} against {bound}");
    // The bound has teeth: a ray at 0.01 rad allows under a tenth of that move.
    let steep = ((b - a).normalize() + n.normalize() * 1e-2).normalize();
    let ray = Ray::new(target - steep * 5.0, steep);
    let t = hit(&ray).unwrap().t;
    assert!(hit_distance_condition([a, b, c], &ray, t) < 0.1 * moved.abs());
}

#[test]
fn the_tutorials_uv_reports_leaving_its_domain() {
    let (va, vb, vc) = (Vec3::ZERO, Vec3::X, Vec3::new(0.3, 1.0, 0.0));
    let at_vb = article_uv(vb, va, vb, vc);
    assert!(at_vb.at_vb && at_vb.u == 0.0 && at_vb.v == 0.0);
    let (mut clamped, mut outside, mut unnoticed) = (0, 0, 0);
    for i in -20..=40 {
        for j in -20..=40 {
            let p = Vec3::new(i as f32 * 0.05, j as f32 * 0.05, 0.0);
            let uv = article_uv(p, va, vb, vc);
            assert!(uv.u.is_finite() && uv.v.is_finite(), "{p}: {uv:?}");
            // The flag says exactly what it claims: u + v > 1.
            assert_eq!(uv.outside, uv.u + uv.v > 1.0, "{p}: {uv:?}");
            clamped += uv.clamped as usize;
            outside += uv.outside as usize;
            let truly_outside = barycentric(p, va, vb, vc)
                .unwrap()
                .iter()
                .any(|w| *w < -1e-6);
            unnoticed += (truly_outside && !uv.outside && !uv.clamped) as usize;
        }
    }
    // Both special cases occur and are reported.
    assert!(
        clamped > 0 && outside > 0,
        "clamped {clamped}, outside {outside}"
    );
    // But the tutorial's coordinates cannot see every point outside the triangle: they
    // measure distances, not signed areas. That is why the chapter counts, not trusts, them.
    assert!(unnoticed > 0);
}

#[test]
fn hostile_scenes_never_put_nan_in_a_pixel() {
    for golden in goldens::all() {
        let name = golden.name;
        let base = (golden.scene)().unwrap();
        let center = base.mesh().bounds().center();
        let hostile: Vec<Scene> = vec![
            // The coarsest teapot, in the golden's set-up.
            Scene {
                normals: smoothray::render::surface_point::ShadingNormals::Flat,
                ..base.clone()
            }
            .with_mesh(smoothray::geometry::teapot::teapot(1).unwrap()),
            // Lights at extreme distances, on the surface and inside the mesh.
            Scene {
                lights: vec![
                    Light {
                        position: Vec3::splat(1e30),
                        intensity: Vec3::ONE,
                    },
                    Light {
                        position: Vec3::splat(-1e-30),
                        intensity: Vec3::splat(1e30),
                    },
                    Light {
                        position: center,
                        intensity: Vec3::ONE,
                    },
                    Light {
                        position: base.mesh().positions[0],
                        intensity: Vec3::ONE,
                    },
                ],
                ..base.clone()
            },
            // The camera inside the mesh.
            Scene {
                camera: smoothray::render::camera::Camera::look_at(
                    center,
                    center + Vec3::X,
                    Vec3::Y,
                    90.0,
                ),
                ..base.clone()
            },
        ];
        for (i, scene) in hostile.iter().enumerate() {
            let image = render(scene, 40, 30, 1);
            let bad = image.pixels.iter().filter(|p| !p.is_finite()).count();
            assert_eq!(bad, 0, "{name}, hostile scene {i}: {bad} non-finite pixels");
        }
    }
}

/// Chapter 9's picture marks leaks: none on the watertight half, many on Möller–Trumbore's.
#[test]
fn the_leak_picture_marks_only_moller_trumbore() {
    use smoothray::chapters::ch09_stability::{leak_picture, picture_scene};
    let (w, h) = (160, 120);
    let img = leak_picture(
        &picture_scene(smoothray::geometry::teapot::teapot(8).unwrap()),
        w,
        h,
    );
    let red = |x0: u32| {
        (x0..x0 + w)
            .flat_map(|x| (0..h).map(move |y| (x, y)))
            .filter(|&(x, y)| {
                let [r, g, b] = img.get_pixel(x, y).0;
                r > 200 && g < 60 && b < 60
            })
            .count()
    };
    assert_eq!(red(0), 0, "the watertight half shows leaks");
    let leaks_shown = red(w + 4);
    eprintln!("Möller–Trumbore half: {leaks_shown} red pixels");
    // Measured: 1877 red pixels; half of that still shows the classic test leaking.
    assert!(
        leaks_shown > 900,
        "the Möller–Trumbore half shows few leaks"
    );
}
