//! The exact surface traced directly: hits lie on the patches, are the nearest roots, and the
//! outline agrees with a very fine mesh's.

use smoothray::geometry::teapot::{teapot, teapot_patches};
use smoothray::render::scene::framing_camera;
use smoothray::trace::bvh::Bvh;
use smoothray::trace::patches::ExactPatches;
use smoothray::trace::ray::Ray;

/// Rays through the pixel centres of a `w × h` view from the standard camera.
fn camera_rays(w: u32, h: u32) -> Vec<Ray> {
    let camera = framing_camera(teapot(8).unwrap().bounds());
    (0..w * h)
        .map(|p| camera.ray((p % w) as f32 + 0.5, (p / w) as f32 + 0.5, w, h))
        .collect()
}

#[test]
fn exact_hits_lie_on_the_surface_with_the_analytic_normal() {
    let exact = ExactPatches::new(teapot_patches());
    let size = teapot(8).unwrap().bounds().extent().length() as f64;
    let mut hits = 0;
    for ray in camera_rays(80, 60) {
        let Some(hit) = exact.intersect(&ray, 0.0, f64::INFINITY) else {
            continue;
        };
        hits += 1;
        let patch = &exact.patches()[hit.patch as usize];
        let (p, su, sv) = patch.evaluate(hit.u, hit.v);
        let on_ray = ray.origin.as_dvec3() + hit.t * ray.direction.as_dvec3();
        assert!(
            (p - on_ray).length() < 1e-5 * size,
            "{hit:?}: {} from the ray",
            (p - on_ray).length()
        );
        let n = patch.normal(hit.u, hit.v);
        assert!((n.length() - 1.0).abs() < 1e-9);
        // The normal is perpendicular to both partial derivatives (where they exist).
        for tangent in [su, sv] {
            if tangent.length() > 1e-9 {
                assert!(n.dot(tangent.normalize()).abs() < 1e-9, "{hit:?}");
            }
        }
    }
    assert!(hits > 500, "{hits} hits");
}

#[test]
fn the_exact_outline_agrees_with_a_fine_mesh_and_coarse_meshes_converge_to_it() {
    let (w, h) = (320, 240);
    let rays = camera_rays(w, h);
    let exact = ExactPatches::new(teapot_patches());
    let mask_exact: Vec<bool> = rays
        .iter()
        .map(|r| exact.intersect(r, 0.0, f64::INFINITY).is_some())
        .collect();
    let object = mask_exact.iter().filter(|&&m| m).count();
    let disagreement = |n: u32| {
        let mesh = teapot(n).unwrap();
        let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
        rays.iter()
            .zip(&mask_exact)
            .filter(|(r, &m)| bvh.intersect(r, f32::INFINITY).is_some() != m)
            .count()
    };
    let fine = disagreement(128);
    eprintln!("{object} object pixels; n = 128 differs on {fine}");
    assert!(
        fine <= object / 500 + 2,
        "n = 128 differs on {fine} of {object}"
    );
    let coarse: Vec<usize> = [4, 8, 16].map(disagreement).into();
    eprintln!("n = 4, 8, 16 differ on {coarse:?}");
    for pair in coarse.windows(2) {
        let ratio = pair[0] as f64 / pair[1].max(1) as f64;
        assert!((3.0..5.5).contains(&ratio), "halving the edge: {coarse:?}");
    }
}

#[test]
fn the_nearest_root_is_found() {
    // A brute-force reference: Newton started in every cell of a 12 × 12 grid of every patch.
    let exact = ExactPatches::new(teapot_patches());
    let rays = camera_rays(24, 18);
    let mut checked = 0;
    for ray in &rays {
        let hit = exact.intersect(ray, 0.0, f64::INFINITY);
        let reference = brute_force(&exact, ray);
        match (hit, reference) {
            (None, None) => {}
            (Some(h), Some(t)) => {
                assert!(h.t <= t + 1e-6, "found t = {} but a root at {t}", h.t);
                checked += 1;
            }
            (None, Some(t)) => panic!("missed a root at t = {t}"),
            (Some(_), None) => checked += 1,
        }
    }
    assert!(checked > 50, "{checked} rays hit");
}

/// The nearest t at which Newton, started at the centre of any cell of a 12 × 12 grid of any
/// patch, converges onto that cell.
fn brute_force(exact: &ExactPatches, ray: &Ray) -> Option<f64> {
    let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
    let mut best: Option<f64> = None;
    for patch in exact.patches() {
        for ci in 0..12 {
            for cj in 0..12 {
                let (mut u, mut v) = ((ci as f64 + 0.5) / 12.0, (cj as f64 + 0.5) / 12.0);
                let mut t = (patch.evaluate(u, v).0 - o).dot(d) / d.length_squared();
                for _ in 0..30 {
                    let (s, su, sv) = patch.evaluate(u, v);
                    let f = s - (o + t * d);
                    let m = glam::DMat3::from_cols(su, sv, -d);
                    if m.determinant().abs() < 1e-14 {
                        break;
                    }
                    let step = m.inverse() * (-f);
                    (u, v, t) = (u + step.x, v + step.y, t + step.z);
                }
                let (s, _, _) = patch.evaluate(u, v);
                let converged = (s - (o + t * d)).length() < 1e-9;
                let inside = (-1e-9..=1.0 + 1e-9).contains(&u) && (-1e-9..=1.0 + 1e-9).contains(&v);
                if converged && inside && t > 0.0 && best.is_none_or(|b| t < b) {
                    best = Some(t);
                }
            }
        }
    }
    best
}

/// The exact teapot is small: 32 patches and their quadtrees in well under a megabyte.
#[test]
fn the_exact_teapot_fits_in_a_megabyte() {
    let exact = ExactPatches::new(teapot_patches());
    assert!(
        exact.memory_bytes() < 1 << 20,
        "{} bytes",
        exact.memory_bytes()
    );
}
