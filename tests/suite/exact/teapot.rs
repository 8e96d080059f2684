//! The exact teapot traced directly: hits lie on the patches with the analytic normal, are the
//! nearest roots (aimed, grazing and at the poles too), and leave no acne in chapter 6's
//! mirror; and the whole fits in a megabyte.

use smoothray::geometry::teapot::{teapot, teapot_patches};
use smoothray::render::scene::framing_camera;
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

/// The exact teapot is small: 32 patches and their quadtrees in well under a megabyte, and
/// `memory_bytes` says what it really holds: the heap the build kept (counted by the suite's
/// allocator), the struct itself and the shared patches, within 2% (vectors' spare capacity).
#[test]
fn the_exact_teapot_fits_in_a_megabyte() {
    let patches = teapot_patches();
    let shared = patches.len() * std::mem::size_of_val(&patches[0]);
    let (exact, held) = crate::heap::held_by(|| ExactPatches::new(patches));
    let counted = exact.memory_bytes();
    let real = held + std::mem::size_of::<ExactPatches>() + shared;
    eprintln!("memory_bytes {counted}, really held {real}");
    assert!(counted < 1 << 20, "{counted} bytes");
    assert!(
        (real as f64 / counted as f64 - 1.0).abs() < 0.02,
        "memory_bytes says {counted}, the build holds {real}"
    );
}

/// Rays aimed at a 9 × 9 grid of points on every patch (edges, collapsed poles and seams
/// included) along the normal, tilted up to 80° and grazing 2° below the tangent plane, judged
/// against a reference root on the f32 ray as traced: at the origin and moved 1e3 away, none
/// misses, none is non-finite, and none returns a root beyond the nearest.
#[test]
fn aimed_and_grazing_rays_find_the_nearest_root() {
    use smoothray::measure::exact_stability::aimed_ray_counts;
    for offset in [0.0, 1e3] {
        let c = aimed_ray_counts(&teapot_patches(), offset);
        eprintln!("{c:?}");
        assert_eq!(
            c.rays, 24480,
            "every grid point of every patch, open edges left out"
        );
        // Two grazing rays along the spout's seam dip in at a leaf's corner and out 8e-4 later
        // in t: they found the exit until the finest pieces tried Newton from their corners.
        assert_eq!((c.misses, c.wrong_roots, c.non_finite), (0, 0, 0), "{c:?}");
        // The reference must judge nearly every ray, or the counts say little.
        assert!(c.unjudged * 50 < c.rays, "{c:?}");
    }
}

/// Chapter 6's mirror on the exact surface: no acne against the oracle at the origin, 1e3 and
/// 1e5 with either robust offset; the naive offset's acne at 1e5 shows the oracle can fail.
#[test]
fn the_exact_mirror_has_no_acne() {
    use smoothray::chapters::ch06_reflective::acne_row;
    use smoothray::trace::ray::RayOffset;
    use smoothray::trace::world::TracedAs;
    let mesh = teapot(8).unwrap();
    let row = |offset, translation| {
        acne_row(
            &mesh,
            true,
            (TracedAs::Exact, 1),
            offset,
            translation,
            (96, 72),
        )
        .unwrap()
        .0
    };
    for offset in [RayOffset::ErrorBound, RayOffset::WaechterBinder] {
        for translation in [0.0, 1e3, 1e5] {
            let r = row(offset, translation);
            assert_eq!(r.acne_pixels, 0, "{r:?}");
        }
    }
    let naive = row(RayOffset::Naive, 1e5);
    assert!(naive.acne_pixels > 100, "{naive:?}");
}

/// Every leaf's cone holds all of the leaf's normals, not just the 5 × 5 it was built from:
/// sampled 17 × 17 per leaf, each normal lies inside, by a margin. The grazing test's proof
/// (a ray steeper than the cone crosses the leaf once) rests on it. Measured: 0.0218 rad (the
/// widening); with no widening a normal lies 9.3e-6 rad outside.
#[test]
fn each_leaf_cone_holds_its_normals() {
    let margin = ExactPatches::new(teapot_patches()).cone_margin(17);
    eprintln!("least cone margin: {margin} rad");
    assert!(
        margin > 0.0,
        "a normal lies {margin} rad outside its leaf's cone"
    );
}

/// The rays of `RAYS` aimed at `pole` from every direction (from inside the teapot as well as
/// outside), each off the pole by `off(origin, direction, uniform)`, that do not meet the
/// surface by the pole: a miss, or a first hit beyond `REACH` past the aim point (a ray passing
/// just outside a cap descends onto it a little later: 1.2e-3 later for the most grazing ray
/// here, under the nearly flat bottom).
fn aimed_at_pole_misses(
    pole: glam::Vec3,
    off: impl Fn(glam::Vec3, glam::Vec3, &mut dyn FnMut() -> f32) -> glam::Vec3,
) -> Vec<(Ray, Option<f64>, f32)> {
    use glam::Vec3;
    let exact = ExactPatches::new(teapot_patches());
    let mut state = 12345u64;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f32 / (1u64 << 53) as f32
    };
    let mut misses = Vec::new();
    for _ in 0..RAYS {
        let (angle, z) = (uniform() * std::f32::consts::TAU, uniform() * 2.0 - 1.0);
        let r = (1.0 - z * z).sqrt();
        let d = Vec3::new(r * angle.cos(), z, r * angle.sin());
        let distance = 0.5 + 8.0 * uniform();
        let origin = pole - d * distance;
        let ray = Ray::new(origin + off(origin, d * distance, &mut uniform), d);
        match exact.intersect(&ray, 0.0, f64::INFINITY) {
            Some(hit) if hit.t <= (distance + REACH) as f64 => {}
            other => misses.push((ray, other.map(|h| h.t), distance)),
        }
    }
    misses
}

/// Rays aimed at each pole in `aimed_at_pole_misses`.
const RAYS: usize = 40_000;
/// How far past its aim point a ray may first meet the surface and still meet it by the pole:
/// far below the teapot's other surfaces near its poles (0.1 and more away).
const REACH: f32 = 0.01;

/// At the two poles (the lid knob's top, the bottom's centre), rays that miss the pole by at
/// most half the rounding the pole rule allows a ray (`RAY_ROUNDING`: 4 ulps of its largest
/// coordinates) meet the surface there, as the rule promises: Newton cannot turn v at a pole.
/// With the rule cut to 0.4 ulps, 93 of the 40 000 aimed at the knob missed.
#[test]
fn rays_within_the_pole_rule_meet_the_poles() {
    for pole in [glam::Vec3::new(0.0, 3.15, 0.0), glam::Vec3::ZERO] {
        let misses = aimed_at_pole_misses(pole, |origin, travel, uniform| {
            let allowed =
                4.0 * f32::EPSILON * (origin.abs().max_element() + travel.abs().max_element());
            let towards = glam::Vec3::new(uniform(), uniform(), uniform()) - 0.5;
            towards.normalize_or_zero() * 0.5 * allowed * uniform()
        });
        assert!(
            misses.is_empty(),
            "{pole}: {} missed, e.g. {:?}",
            misses.len(),
            &misses[..misses.len().min(3)]
        );
    }
}

/// Rays aimed up to 3.2e-6 off the bottom's centre on each axis (8 steps of 4e-7; beyond the
/// pole rule for most of them) meet the bottom there (none of 200 000 such rays missed in a
/// longer run): the boxes' early entry (`ENTRY_SLACK`) keeps them. With the entry moved later by
/// the same amount instead, 76 of these 40 000 missed.
#[test]
fn rays_aimed_near_the_bottom_centre_meet_it() {
    let misses = aimed_at_pole_misses(glam::Vec3::ZERO, |_, _, uniform| {
        let steps = uniform() * 16.0 - 8.0;
        (glam::Vec3::new(uniform(), uniform(), uniform()) - 0.5) * steps * 4e-7
    });
    assert!(
        misses.is_empty(),
        "{} missed, e.g. {:?}",
        misses.len(),
        &misses[..misses.len().min(3)]
    );
}
