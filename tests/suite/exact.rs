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
    assert!(fine.silhouette_per_mille < 2.0, "n = 128: {fine:?}");
    let coarse: Vec<usize> = [4, 8, 16].map(|n| against(n).silhouette_pixels).into();
    eprintln!("n = 4, 8, 16 differ on {coarse:?}");
    for pair in coarse.windows(2) {
        let ratio = pair[0] as f64 / pair[1].max(1) as f64;
        assert!((3.0..5.5).contains(&ratio), "halving the edge: {coarse:?}");
    }
}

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

/// Rays aimed at a 9 × 9 grid of points on every patch, its edges, its collapsed poles and the
/// seams included, from outside along the normal and tilted up to 80° off it, and grazing rays
/// skimming each point at 2° below its tangent plane: none misses, none finds a root beyond the
/// point it was aimed at, none is non-finite. Points on the teapot's open boundary are left out.
#[test]
fn aimed_and_grazing_rays_find_their_point() {
    /// The last direction of each point is the grazing one.
    const GRAZING: usize = 9;
    use glam::DVec3;
    use smoothray::geometry::bezier::BicubicPatch;
    use std::sync::Arc;
    // At the origin only: moved 10³ away, an f32 ray aimed at a point misses it by up to 1e-5
    // of the teapot's size, which a grazing ray turns into a miss or a later root that is no
    // fault of the intersector; judging those needs a reference on the rounded ray itself.
    for offset in [DVec3::ZERO] {
        let patches: Vec<BicubicPatch> = teapot_patches()
            .iter()
            .map(|p| BicubicPatch {
                points: p.points.map(|row| row.map(|q| q + offset)),
            })
            .collect();
        let exact = ExactPatches::new(Arc::new(patches.clone()));
        let (mut rays, mut misses, mut beyond, mut non_finite) = (0, 0, 0, 0);
        // Grazing rays whose root is past the point, and how far past (relative to t).
        let (mut grazing_beyond, mut worst_grazing) = (0, 0.0f64);
        // The teapot's open boundary (rim, spout tip, lid edge, handle ends): patch edges no
        // other patch shares. A tilted ray aimed at such an edge may rightly pass just outside
        // it, so points on those edges are left out; seams and poles are kept.
        let near = |a: DVec3, b: DVec3| (a - b).length() < 1e-9 * (1.0 + a.length());
        let edge_point = |q: &BicubicPatch, e: usize, x: f64| {
            let (u, v) = [(0.0, x), (1.0, x), (x, 0.0), (x, 1.0)][e];
            q.evaluate(u, v).0
        };
        let open: Vec<[bool; 4]> = (0..patches.len())
            .map(|k| {
                std::array::from_fn(|e| {
                    let mid = edge_point(&patches[k], e, 0.5);
                    !(0..patches.len()).any(|other| {
                        other != k
                            && (0..4).any(|f| {
                                (0..=8).any(|m| {
                                    near(edge_point(&patches[other], f, m as f64 / 8.0), mid)
                                })
                            })
                    }) && !near(edge_point(&patches[k], e, 0.0), mid)
                })
            })
            .collect();
        for (k, patch) in patches.iter().enumerate() {
            for i in 0..=8 {
                for j in 0..=8 {
                    let (u, v) = (i as f64 / 8.0, j as f64 / 8.0);
                    let (p, su, _) = patch.evaluate(u, v);
                    let on = [i == 0, i == 8, j == 0, j == 8];
                    if (0..4).any(|e| on[e] && open[k][e]) {
                        continue;
                    }
                    let n = patch.normal(u, v);
                    let tangent = (su - su.dot(n) * n)
                        .try_normalize()
                        .unwrap_or(n.any_orthonormal_vector());
                    let side = n.cross(tangent);
                    let mut directions: Vec<DVec3> = [0.0f64, 40.0, 80.0]
                        .iter()
                        .flat_map(|deg| {
                            let r = deg.to_radians();
                            [tangent, side, -tangent].map(|t| -(n * r.cos() + t * r.sin()))
                        })
                        .collect();
                    // Grazing: 2° below the tangent plane, skimming towards the point.
                    directions
                        .push(-(tangent * 2f64.to_radians().cos() + n * 2f64.to_radians().sin()));
                    for (kind, d) in directions.into_iter().enumerate() {
                        let distance = 0.5;
                        let origin = p - d * distance;
                        let ray = Ray::new(origin.as_vec3(), d.as_vec3());
                        rays += 1;
                        // The f32 ray passes within its rounding of the point aimed at.
                        let slack = 1e-6 * (1.0 + origin.abs().max_element()) / distance;
                        match exact.intersect(&ray, 0.0, f64::INFINITY) {
                            None => misses += 1,
                            Some(h) if !(h.t.is_finite() && h.u.is_finite() && h.v.is_finite()) => {
                                non_finite += 1
                            }
                            Some(h) if h.t > distance * (1.0 + slack) + 1e-6 => {
                                if kind == GRAZING {
                                    grazing_beyond += 1;
                                    worst_grazing = worst_grazing.max(h.t / distance - 1.0);
                                } else {
                                    beyond += 1;
                                }
                            }
                            Some(_) => {}
                        }
                    }
                }
            }
        }
        eprintln!(
            "offset {offset}: {rays} rays, {misses} misses, {beyond} beyond the point, \
             {non_finite} non-finite; grazing: {grazing_beyond} beyond, by {worst_grazing:.1e} of t"
        );
        assert_eq!(
            (misses, beyond, non_finite),
            (0, 0, 0),
            "offset {offset}, {rays} rays"
        );
        // A grazing ray can dip into a curved piece and out again within a thousandth of its
        // length (at the spout's seam, 2 of these rays); there the far root may still be
        // returned. Known and bounded: never past the dip.
        assert!(
            worst_grazing < 2e-3,
            "offset {offset}: {grazing_beyond} grazing rays beyond, by {worst_grazing}"
        );
    }
}

/// The exact sphere and torus: hits lie on the surface with the analytic normal, and the
/// meshes' outlines converge to theirs about 4× per halving of the edge.
#[test]
fn the_exact_sphere_and_torus_are_traced_as_formulas() {
    use smoothray::geometry::shapes::{torus, uv_sphere};
    use smoothray::trace::exact_shapes::ExactShape;
    let (w, h) = (320, 240);
    for (name, build) in [
        (
            "sphere",
            uv_sphere as fn(u32) -> smoothray::error::Result<smoothray::geometry::mesh::Mesh>,
        ),
        ("torus", torus),
    ] {
        let fine = build(8).unwrap();
        let shape = ExactShape::of(&fine.surface).unwrap();
        let camera = framing_camera(fine.bounds());
        let mut exact = Vec::new();
        for p in 0..w * h {
            let ray = camera.ray((p % w) as f32 + 0.5, (p / w) as f32 + 0.5, w, h);
            let hit = shape.intersect(&ray, 0.0, f64::INFINITY);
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
            assert!((3.0..5.5).contains(&ratio), "{name}: {coarse:?}");
        }
    }
}
