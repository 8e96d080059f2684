//! Meshes converge to the exact surface: the outline agrees with a very fine mesh's, coarse
//! meshes' outlines and distances shrink as the edge halves, chapter 10's rungs close in, and
//! the measures (silhouette error, position error) are what they say.

use super::CHORD_HALVING;
use smoothray::geometry::teapot::{teapot, teapot_patches};
use smoothray::measure::position_error::max_distance_to_patches;
use smoothray::measure::silhouette::{exact_mask, mesh_mask, silhouette_error};
use smoothray::render::scene::framing_camera;
use smoothray::trace::bvh::Bvh;
use smoothray::trace::patches::ExactPatches;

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

/// Chapter 10's table: the exact render is its own reference; every rung's outline converges
/// to it, curved meshes beat the flat-sided mesh at the same tessellation, and the exact
/// surface's hits are on the surface.
#[test]
fn chapter_10_rungs_converge_to_the_exact_outline() {
    use smoothray::chapters::ch10_curved_silhouettes::{reference_scene, table};
    use smoothray::trace::world::TracedAs;
    let rows = table(&reference_scene().unwrap(), &[2, 4, 8], 4, (160, 120)).unwrap();
    let find = |g: TracedAs, shading: &str, n: u32| {
        rows.iter()
            .find(|r| r.geometry == g && r.shading == shading && r.tessellation == Some(n))
            .unwrap()
    };
    let exact = rows.last().unwrap();
    assert_eq!(exact.geometry, TracedAs::Exact);
    assert_eq!(exact.silhouette_pixels, 0);
    assert!(exact.max_position_error < 1e-5, "{exact:?}");
    assert!(exact.max_deg < 1e-3, "{exact:?}");
    for (g, shading) in [
        (TracedAs::Mesh, "smooth"),
        (TracedAs::Phong, "smooth"),
        (TracedAs::Pn, "smooth"),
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
        let mesh = find(TracedAs::Mesh, "smooth", n);
        assert_eq!(
            mesh.silhouette_pixels,
            find(TracedAs::Mesh, "flat", n).silhouette_pixels
        );
        for g in [TracedAs::Phong, TracedAs::Pn] {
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
    assert!(find(TracedAs::Mesh, "smooth", 2).terminator_percent > exact.terminator_percent + 1.0);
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

/// The largest distance skips the samples whose start is no farther than the largest so far
/// (they cannot raise it): the same figure, to the bit, as searching every sample.
#[test]
fn skipping_samples_leaves_the_largest_distance_unchanged() {
    use smoothray::geometry::curved::{refine, Curving};
    use smoothray::geometry::normals::{corner_normals, Weighting};
    use smoothray::measure::position_error::max_distance_to_patches_every_sample;
    let coarse = teapot(2).unwrap();
    let corners = corner_normals(&coarse, Weighting::Area, None).normals;
    let pn = refine(&coarse, &corners, Curving::PnTriangles, 2).unwrap();
    for mesh in [teapot(1).unwrap(), teapot(4).unwrap(), pn.mesh] {
        let (skipped, every) = (
            max_distance_to_patches(&mesh).unwrap(),
            max_distance_to_patches_every_sample(&mesh).unwrap(),
        );
        assert_eq!(
            skipped.to_bits(),
            every.to_bits(),
            "{skipped} against {every}"
        );
    }
}
