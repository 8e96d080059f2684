//! The exact surface traced directly: hits lie on the patches, are the nearest roots, and the
//! outline agrees with a very fine mesh's.

use smoothray::geometry::teapot::{teapot, teapot_patches};
use smoothray::measure::position_error::max_distance_to_patches;
use smoothray::measure::silhouette::{exact_mask, mesh_mask, silhouette_error};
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
    let camera = framing_camera(teapot(8).unwrap().bounds());
    let exact = exact_mask(&ExactPatches::new(teapot_patches()), &camera, w, h);
    let against = |n: u32| {
        let mesh = teapot(n).unwrap();
        let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
        silhouette_error(&exact, &mesh_mask(&bvh, &camera, w, h))
    };
    assert_eq!(silhouette_error(&exact, &exact).silhouette_pixels, 0);
    let fine = against(128);
    eprintln!("n = 128: {fine:?}");
    // Measured: 0 of 15534 object pixels differ at n = 128. 0.5‰ leaves room for another
    // platform's rounding to flip a few outline pixels (about 8), as the golden tolerance does.
    assert!(fine.silhouette_per_mille < 0.5, "n = 128: {fine:?}");
    let coarse: Vec<usize> = [4, 8, 16].map(|n| against(n).silhouette_pixels).into();
    eprintln!("n = 4, 8, 16 differ on {coarse:?}");
    for pair in coarse.windows(2) {
        let ratio = pair[0] as f64 / pair[1].max(1) as f64;
        assert!(
            CHORD_HALVING.contains(&ratio),
            "halving the edge: {coarse:?}"
        );
    }
}

/// How much halving a mesh's edge shrinks its outline's error: a chord's distance from its
/// curve is quadratic in its length, so 4×. Measured: 3.79 and 3.92 for the teapot (n = 4 → 8
/// → 16 at 320 × 240), 3.77 and 3.94 for the sphere; the torus's first step is 5.44 (at n = 4
/// its tube's cross-section is a square, whose outline is off more than quadratically), 3.89
/// the next. The range holds them all with pixel counts' quantisation around them.
const CHORD_HALVING: std::ops::Range<f64> = 3.0..5.5;

/// A mesh's distance from its patches shrinks about 4× per halving of the edge (the chord
/// error of a curve is quadratic in its length), and a PN-triangle refinement of a coarse mesh
/// lies closer to the surface than the coarse mesh itself.
#[test]
fn meshes_approach_the_exact_surface() {
    use smoothray::geometry::curved::{refine, Curving};
    use smoothray::geometry::normals::{corner_normals, Weighting};
    let height = teapot(8).unwrap().bounds().extent().y as f64;
    let errors: Vec<f64> = [2, 4, 8]
        .map(|n| max_distance_to_patches(&teapot(n).unwrap()).unwrap() / height)
        .into();
    eprintln!("largest distance / height at n = 2, 4, 8: {errors:?}");
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((2.5..6.0).contains(&ratio), "{errors:?}");
    }
    let coarse = teapot(2).unwrap();
    let corners = corner_normals(&coarse, Weighting::Area, None).normals;
    let pn = refine(&coarse, &corners, Curving::PnTriangles, 4).unwrap();
    let curved = max_distance_to_patches(&pn.mesh).unwrap() / height;
    eprintln!("PN triangles from n = 2, k = 4: {curved}");
    assert!(curved < errors[0], "PN {curved} against flat {}", errors[0]);
    // A mesh that does not know its patches has no such figure.
    assert!(max_distance_to_patches(&smoothray::geometry::shapes::cube(1).unwrap()).is_none());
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

/// Chapter 10's table: the exact render is its own reference; every rung's outline converges
/// to it, curved meshes beat the flat-sided mesh at the same tessellation, and the exact
/// surface's hits are on the surface.
#[test]
fn chapter_10_rungs_converge_to_the_exact_outline() {
    use smoothray::chapters::ch10_curved_silhouettes::{reference_scene, table};
    use smoothray::trace::world::Geometry;
    let rows = table(&reference_scene().unwrap(), &[2, 4, 8], 4, (160, 120)).unwrap();
    let find = |g: Geometry, shading: &str, n: u32| {
        rows.iter()
            .find(|r| r.geometry == g && r.shading == shading && r.tessellation == Some(n))
            .unwrap()
    };
    let exact = rows.last().unwrap();
    assert_eq!(exact.geometry, Geometry::Exact);
    assert_eq!(exact.silhouette_pixels, 0);
    assert!(exact.max_position_error < 1e-5, "{exact:?}");
    assert!(exact.max_deg < 1e-3, "{exact:?}");
    for (g, shading) in [
        (Geometry::Mesh, "smooth"),
        (Geometry::Phong, "smooth"),
        (Geometry::Pn, "smooth"),
    ] {
        let [a, b, c] = [2, 4, 8].map(|n| find(g, shading, n));
        assert!(
            a.silhouette_pixels > b.silhouette_pixels && b.silhouette_pixels > c.silhouette_pixels,
            "{g:?}: {} {} {}",
            a.silhouette_pixels,
            b.silhouette_pixels,
            c.silhouette_pixels
        );
        assert!(a.max_position_error > c.max_position_error, "{g:?}");
    }
    for n in [2, 4, 8] {
        let mesh = find(Geometry::Mesh, "smooth", n);
        assert_eq!(
            mesh.silhouette_pixels,
            find(Geometry::Mesh, "flat", n).silhouette_pixels
        );
        for g in [Geometry::Phong, Geometry::Pn] {
            let curved = find(g, "smooth", n);
            assert!(
                curved.silhouette_pixels < mesh.silhouette_pixels,
                "{g:?} at n = {n}: {} against the mesh's {}",
                curved.silhouette_pixels,
                mesh.silhouette_pixels
            );
            assert_eq!(curved.triangles, mesh.triangles.map(|t| t * 16));
        }
    }
    // The coarse smooth mesh's terminator shows on lit samples; the exact surface keeps only
    // real contact shadows.
    assert!(find(Geometry::Mesh, "smooth", 2).terminator_percent > exact.terminator_percent + 1.0);
}

/// Chapter 6's mirror on the exact surface: no acne against the oracle at the origin, 1e3 and
/// 1e5 with either robust offset; the naive offset's acne at 1e5 shows the oracle can fail.
#[test]
fn the_exact_mirror_has_no_acne() {
    use smoothray::chapters::ch06_reflective::acne_row;
    use smoothray::render::leave::RayOffset;
    use smoothray::trace::world::Geometry;
    let mesh = teapot(8).unwrap();
    let row = |offset, translation| {
        acne_row(
            &mesh,
            true,
            (Geometry::Exact, 1),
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

/// `silhouette_per_mille` is the disagreeing pixels per thousand of the reference object's.
#[test]
fn silhouette_error_counts_per_thousand_object_pixels() {
    let reference: Vec<bool> = (0..1000).map(|i| i < 400).collect();
    let mut mask = reference.clone();
    for i in [3, 399, 400, 950] {
        mask[i] = !mask[i];
    }
    let e = silhouette_error(&reference, &mask);
    assert_eq!((e.object_pixels, e.silhouette_pixels), (400, 4));
    assert_eq!(e.silhouette_per_mille, 10.0);
}

/// The distance from a mesh to its patches (chapter 10's position error) is the true nearest
/// distance: Newton's answer agrees with a brute-force search of each sample point's patch
/// near its parameters (a 33 × 33 grid over ±0.25, then 17 × 17 over ±1/32 around the best)
/// to within 0.1% at n = 2. A Newton step that went the wrong way would leave the distance
/// from the starting parameters, too far.
#[test]
fn the_position_error_is_the_nearest_distance() {
    use glam::{DVec2, DVec3};
    use smoothray::geometry::surface::Surface;
    let mesh = teapot(2).unwrap();
    let Surface::Patches {
        patches,
        triangle_patch,
        corner_uv,
    } = &mesh.surface
    else {
        panic!("the teapot knows its patches");
    };
    let k = 6;
    let mut brute = 0.0f64;
    for t in 0..mesh.triangles.len() {
        let corners = mesh.triangles[t].map(|v| mesh.positions[v as usize].as_dvec3());
        let uv = corner_uv[t].map(|c| c.as_dvec2());
        let patch = &patches[triangle_patch[t] as usize];
        for i in 0..=k {
            for j in 0..=k - i {
                let b = [(k - i - j) as f64, i as f64, j as f64].map(|x| x / k as f64);
                let p: DVec3 = corners[0] * b[0] + corners[1] * b[1] + corners[2] * b[2];
                let mut centre: DVec2 = uv[0] * b[0] + uv[1] * b[1] + uv[2] * b[2];
                let mut best = f64::INFINITY;
                for (half, n) in [(0.25, 33), (1.0 / 32.0, 17)] {
                    let mut found = centre;
                    for a in 0..n {
                        for c in 0..n {
                            let step = |m: usize| 2.0 * half * m as f64 / (n - 1) as f64 - half;
                            let at = (centre + DVec2::new(step(a), step(c)))
                                .clamp(DVec2::ZERO, DVec2::ONE);
                            let d = (patch.evaluate(at.x, at.y).0 - p).length();
                            if d < best {
                                (best, found) = (d, at);
                            }
                        }
                    }
                    centre = found;
                }
                brute = brute.max(best);
            }
        }
    }
    let newton = max_distance_to_patches(&mesh).unwrap();
    eprintln!("largest distance: Newton {newton}, brute force {brute}");
    // Measured: they agree to 1.4e-7 (Newton stops at 12 steps or a step of 1e-12); the
    // reversed step gives 0.352 against 0.296.
    assert!(
        (newton / brute - 1.0).abs() < 1e-3,
        "{newton} against {brute}"
    );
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
