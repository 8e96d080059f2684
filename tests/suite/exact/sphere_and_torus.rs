//! The exact sphere and torus, traced as formulas: hits on the surface with the analytic
//! normal, roots that keep their digits near the surface and do not depend on `t_min`.

use super::CHORD_HALVING;
use smoothray::measure::silhouette::{mesh_mask, silhouette_error};
use smoothray::render::scene::framing_camera;
use smoothray::trace::bvh::Bvh;
use smoothray::trace::ray::Ray;

/// The exact sphere and torus: hits lie on the surface with the analytic normal, and the
/// meshes' outlines converge to theirs about 4× per halving of the edge.
#[test]
fn the_exact_sphere_and_torus_are_traced_as_formulas() {
    use smoothray::geometry::shapes::{torus, uv_sphere};
    use smoothray::trace::exact_shapes;
    let (w, h) = (320, 240);
    for (name, build) in [
        (
            "sphere",
            uv_sphere as fn(u32) -> smoothray::error::Result<smoothray::geometry::mesh::Mesh>,
        ),
        ("torus", torus),
    ] {
        let fine = build(8).unwrap();
        let shape = &fine.surface;
        let camera = framing_camera(fine.bounds());
        let mut exact = Vec::new();
        for p in 0..w * h {
            let ray = camera.ray((p % w) as f32 + 0.5, (p / w) as f32 + 0.5, w, h);
            let hit = exact_shapes::intersect(shape, &ray, 0.0, f64::INFINITY);
            if let Some(hit) = hit {
                let on_ray = ray.origin.as_dvec3() + hit.t * ray.direction.as_dvec3();
                assert!((hit.point - on_ray).length() < 1e-6, "{name}: {hit:?}");
                let truth = fine
                    .surface
                    .normal_at(0, [1.0, 0.0, 0.0], hit.point.as_vec3())
                    .unwrap();
                let off = smoothray::measure::stats::angle_deg(hit.normal.as_vec3(), truth);
                assert!(off < 1e-3, "{name}: normal {off} degrees off");
            }
            exact.push(hit.is_some());
        }
        let against = |n: u32| {
            let mesh = build(n).unwrap();
            let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
            silhouette_error(&exact, &mesh_mask(&bvh, &camera, w, h)).silhouette_pixels
        };
        let coarse: Vec<usize> = [4, 8, 16].map(against).into();
        eprintln!("{name}: n = 4, 8, 16 differ on {coarse:?} pixels");
        for pair in coarse.windows(2) {
            let ratio = pair[0] as f64 / pair[1].max(1) as f64;
            assert!(CHORD_HALVING.contains(&ratio), "{name}: {coarse:?}");
        }
    }
}

/// The exact sphere's roots are found without cancellation: for rays that start just off the
/// sphere (1e-6 of its radius, inside and out, at many angles), t puts the ray's own point on
/// the sphere to within a few ulps of that point, where the textbook form (−b ± √disc with the
/// sign that cancels) loses six digits of the far root.
#[test]
fn the_exact_sphere_root_keeps_its_digits_near_the_surface() {
    use glam::{DVec3, Vec3};
    use smoothray::geometry::surface::Surface;
    use smoothray::trace::exact_shapes;
    let sphere = Surface::Sphere {
        center: Vec3::new(0.25, -0.5, 0.125),
        radius: 1.5,
    };
    let mut worst = 0.0f64;
    for k in 0..200 {
        let a = k as f32 * 0.1;
        let radial = Vec3::new(a.cos(), (a * 0.37).sin(), a.sin()).normalize();
        for sign in [1.0f32, -1.0] {
            let origin = Vec3::new(0.25, -0.5, 0.125) + radial * 1.5 * (1.0 + sign * 1e-6);
            // Toward the far side, tilted off the radius.
            let tilt = radial.any_orthonormal_vector() * 0.6;
            let ray = Ray::new(origin, -radial + tilt);
            let Some(hit) = exact_shapes::intersect(&sphere, &ray, 0.0, f64::INFINITY) else {
                panic!("{ray:?} misses");
            };
            let on_ray = ray.origin.as_dvec3() + hit.t * ray.direction.as_dvec3();
            let off = ((on_ray - DVec3::new(0.25, -0.5, 0.125)).length() - 1.5).abs();
            worst = worst.max(off / (on_ray.abs().max_element() * f64::EPSILON));
        }
    }
    eprintln!("worst distance from the sphere: {worst} ulps of the point");
    // Measured: 3.7 ulps; the cancelling sign 2.2 million.
    assert!(worst < 16.0, "{worst} ulps of the point");
}

/// The exact torus samples its ray from where the ray enters its box (or the origin), never
/// from `t_min`: so a ray judged with another `t_min` short of the hit (chapter 6's oracle)
/// finds the same root, bit for bit.
#[test]
fn the_exact_torus_root_does_not_depend_on_t_min() {
    use glam::Vec3;
    use smoothray::geometry::surface::Surface;
    use smoothray::trace::exact_shapes;
    let torus = Surface::Torus {
        center: Vec3::ZERO,
        major: 1.0,
        minor: 0.4,
    };
    let mut compared = 0;
    for k in 0..400 {
        let a = k as f32 * 0.173;
        let origin = Vec3::new(3.0 * a.cos(), 1.2 * (a * 0.7).sin(), 3.0 * a.sin());
        let aim = Vec3::new(0.9 * (a * 1.3).cos(), 0.2 * a.cos(), 0.9 * (a * 1.9).sin());
        let ray = Ray::new(origin, aim - origin);
        let Some(hit) = exact_shapes::intersect(&torus, &ray, 0.0, f64::INFINITY) else {
            continue;
        };
        for fraction in [1e-3, 0.37, 0.999] {
            let later =
                exact_shapes::intersect(&torus, &ray, hit.t * fraction, f64::INFINITY).unwrap();
            assert_eq!(later.t, hit.t, "{ray:?} from {}", hit.t * fraction);
        }
        compared += 1;
    }
    assert!(compared > 100, "{compared} rays hit");
}
