//! Chapter 6: acne, below-surface reflections and the shadow terminator, counted on small
//! renders and snapshotted; and the pieces (offsets, bend, Hanika's point, spheres) checked
//! against exact arithmetic.

use glam::{DVec3, Vec3};
use proptest::prelude::*;
use smoothray::chapters::ch06_reflective::{
    acne_table, below_surface, differing_pixels, oracle_render, render_logged, retraced, scene,
    terminator_table, DEFAULT_REFLECTANCE, TRANSLATIONS,
};
use smoothray::geometry::mesh::Mesh;
use smoothray::measure::image_diff::compare;
use smoothray::render::film::render;
use smoothray::render::integrator::PathLog;
use smoothray::render::leave::{
    bend_above, offset_past_error, reflect, terminator_point, RayOffset, BENT_MIN_COS,
};
use smoothray::render::material::Phong;
use smoothray::render::scene::Scene;
use smoothray::render::settings::DEFAULT_DEPTH;
use smoothray::trace::float::gamma;
use smoothray::trace::props::Sphere;
use smoothray::trace::ray::Ray;
use smoothray::trace::world::Geometry;

const SIZE: (u32, u32) = (160, 120);

fn teapot() -> smoothray::geometry::mesh::Mesh {
    smoothray::geometry::teapot::teapot(8).unwrap()
}

/// Both robust offsets give no acne at any translation; the naive epsilon gives acne far from
/// the origin (so the oracle comparison can fail), and none at the origin.
#[test]
fn robust_offsets_have_no_acne_and_the_naive_one_does() {
    let rows = acne_table(&teapot(), (Geometry::Mesh, 1), SIZE).unwrap();
    assert_eq!(rows.len(), 3 * 2 * TRANSLATIONS.len());
    for r in &rows {
        match (r.offset, r.translation) {
            (RayOffset::Naive, t) if t >= 1e5 => {
                assert!(r.acne_pixels > 100, "naive at {t} shows no acne: {r:?}")
            }
            (RayOffset::Naive, _) => {}
            _ => assert_eq!(r.acne_pixels, 0, "robust offset with acne: {r:?}"),
        }
        if r.translation == 0.0 {
            assert_eq!(r.acne_pixels, 0, "acne at the origin: {r:?}");
        }
    }
    // The error bound is the tighter of the two robust offsets, everywhere.
    for t in TRANSLATIONS {
        let of = |o: RayOffset| {
            rows.iter()
                .find(|r| r.offset == o && r.translation == t)
                .map(|r| r.mean_offset)
                .unwrap()
        };
        assert!(of(RayOffset::ErrorBound) * 10.0 < of(RayOffset::WaechterBinder));
    }
    insta::assert_json_snapshot!("acne_table", rows);
}

/// The acne oracle re-traces only the pixels where a secondary ray met what it left; every
/// other pixel must be what the whole oracle render gives. Checked on every offset, shading
/// and translation (the naive offset far out meets itself in hundreds of pixels), spheres
/// included.
#[test]
fn the_oracle_retraced_where_rays_meet_themselves_is_the_whole_oracle() {
    let (w, h) = (80, 60);
    let mut retraced = 0;
    for offset in [
        RayOffset::Naive,
        RayOffset::WaechterBinder,
        RayOffset::ErrorBound,
    ] {
        for smooth in [false, true] {
            for t in TRANSLATIONS {
                let moved = teapot().transformed(1.0, Vec3::splat(t));
                let mut s = scene(moved, smooth, DEFAULT_REFLECTANCE, DEFAULT_DEPTH);
                s.integrator.offset = offset;
                s.integrator.count_own = true;
                let (image, logs) = render_logged(&s, w, h);
                s.integrator.count_own = false;
                s.integrator.exclude_own = true;
                let (whole, _) = render_logged(&s, w, h);
                let oracle = oracle_render(&s, &image, &logs, (w, h));
                assert!(
                    oracle == whole,
                    "{offset:?}, smooth {smooth}, at {t}: {} pixels differ",
                    differing_pixels(&oracle, &whole)
                );
                retraced += logs.iter().filter(|l| l.own_met > 0).count();
            }
        }
    }
    assert!(retraced > 100, "only {retraced} pixels were traced again");
}

/// Smooth normals reflect some rays into the surface; bending fixes every one. Flat normals
/// never do it.
#[test]
fn bending_removes_every_below_surface_reflection() {
    let smooth = scene(teapot(), true, DEFAULT_REFLECTANCE, DEFAULT_DEPTH);
    let flat = scene(teapot(), false, DEFAULT_REFLECTANCE, DEFAULT_DEPTH);
    let (s, before, after) = below_surface(&smooth, SIZE);
    let (f, _, _) = below_surface(&flat, SIZE);
    assert!(s.before_pixels > 0, "{s:?}");
    assert_eq!(s.after_pixels, 0, "{s:?}");
    assert!(
        s.changed_pixels > 0 && s.changed_pixels <= s.before_pixels,
        "{s:?}"
    );
    assert_eq!(differing_pixels(&before, &after), s.changed_pixels);
    assert_eq!((f.before_pixels, f.changed_pixels), (0, 0), "{f:?}");
    insta::assert_json_snapshot!("below_surface", [f, s]);
}

/// Bending changes only paths with a grazing reflection, so chapter 6 traces only those again
/// for its bent image: the rest of the unbent render must be what the whole bent render gives.
#[test]
fn the_bent_image_retraced_where_reflections_graze_is_the_whole_bent_render() {
    let mut retraced_pixels = 0;
    for smooth in [false, true] {
        for t in [0.0, 1e5] {
            let moved = teapot().transformed(1.0, Vec3::splat(t));
            let mut s = scene(moved, smooth, DEFAULT_REFLECTANCE, DEFAULT_DEPTH);
            s.integrator.bend_reflections = false;
            let (unbent, logs) = render_logged(&s, SIZE.0, SIZE.1);
            s.integrator.bend_reflections = true;
            let (whole, _) = render_logged(&s, SIZE.0, SIZE.1);
            let bent = retraced(&s, &unbent, &logs, SIZE, |l| l.grazing > 0);
            assert!(
                bent == whole,
                "smooth {smooth}, at {t}: {} pixels differ",
                differing_pixels(&bent, &whole)
            );
            retraced_pixels += logs.iter().filter(|l| l.grazing > 0).count();
        }
    }
    assert!(retraced_pixels > 0, "no pixel was traced again");
}

/// A square sheet of side 2 in the plane y = 0, centred on the origin, facing up.
fn sheet() -> Mesh {
    let positions = vec![
        Vec3::new(-1.0, 0.0, -1.0),
        Vec3::new(1.0, 0.0, -1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(-1.0, 0.0, 1.0),
    ];
    Mesh::new("sheet", positions, vec![[0, 2, 1], [0, 3, 2]]).unwrap()
}

/// A reflection just above the surface, closer to it than `BENT_MIN_COS`, is one the bend
/// changes: it is logged as grazing though it is not below the surface (the retrace above
/// rests on this; such rays are too rare for the teapot's pixels to find).
#[test]
fn a_reflection_closer_than_the_bend_is_logged_as_grazing() {
    // A chrome sheet in the plane y = 0, nothing else in the scene.
    let mut s = Scene::standard(sheet());
    s.material = Phong::CHROME;
    let s = s.without_props();
    let logged = |cos: f32| {
        // Onto the sheet's centre from half a unit above it, at incidence cosine `cos`: the
        // mirror ray leaves at `cos` too.
        let d = Vec3::new(0.0, -cos, (1.0 - cos * cos).sqrt());
        let mut log = PathLog::default();
        s.trace_logged(&Ray::new(-d * (0.5 / cos), d), &mut log);
        (log.below_surface, log.grazing)
    };
    assert_eq!(logged(0.5 * BENT_MIN_COS), (0, 1));
    assert_eq!(logged(2.0 * BENT_MIN_COS), (0, 0));
    assert_eq!(logged(0.5), (0, 0));
}

/// Hanika's point shadows fewer lit-side samples near their start, at every tessellation,
/// and the terminator shrinks as the mesh gets finer.
#[test]
fn hanikas_point_shrinks_the_terminator() {
    let rows = terminator_table(SIZE).unwrap();
    for pair in rows.chunks(2) {
        let (flat, hanika) = (&pair[0], &pair[1]);
        assert_eq!(flat.lit_samples, hanika.lit_samples);
        assert!(hanika.locally_blocked < flat.locally_blocked, "{pair:?}");
    }
    let flat: Vec<f64> = rows.iter().step_by(2).map(|r| r.blocked_percent).collect();
    assert!(flat.windows(2).all(|w| w[1] < w[0]), "{flat:?}");
    insta::assert_json_snapshot!("terminator_table", rows);
}

/// Recursion converges: each doubling of the depth changes fewer pixels than the one before
/// (paths trapped between spout, handle and body need more than 4 bounces, but few do).
#[test]
fn reflections_converge_with_depth() {
    let at = |depth| render_logged(&scene(teapot(), true, 0.8, depth), SIZE.0, SIZE.1).0;
    let images: Vec<_> = [0, 1, 2, 4, 8, 16].map(at).into_iter().collect();
    let changed: Vec<f64> = images
        .windows(2)
        .map(|w| compare(&w[0], &w[1]).unwrap().changed_fraction)
        .collect();
    eprintln!("changed fraction per doubling: {changed:?}");
    // Measured: the first reflection changes 8.8% of the pixels (the teapot's mirror shows the
    // ground and the props); 5% is well above what depth 1 -> 2 changes (0.9%).
    assert!(
        changed[0] > 0.05,
        "the first reflection changes little: {changed:?}"
    );
    assert!(changed.windows(2).all(|w| w[1] < w[0]), "{changed:?}");
    assert!(
        changed[3] < changed[0] / 20.0,
        "depth 4 -> 8 changes a lot: {changed:?}"
    );
}

/// Reflectance blends Phong with the mirror: a pixel is `(1 − r)·phong + r·mirror`. With the
/// depth limit at 0 the mirror term is black, so reflectance 0.8 must give exactly 0.2 of the
/// reflectance-0 image on the teapot (and the same props and ground elsewhere); reflectance 0
/// takes no reflection at all. And 1 shows no Phong colour where the mirror sees sky.
#[test]
fn reflectance_blends_phong_and_mirror() {
    let (w, h) = SIZE;
    let phong = render(&scene(teapot(), true, 0.0, DEFAULT_DEPTH), w, h, 1);
    let mirror_cut = render(&scene(teapot(), true, 0.8, 0), w, h, 1);
    let s = scene(teapot(), true, 0.0, DEFAULT_DEPTH);
    let (mut teapot_pixels, mut worst) = (0, 0.0f32);
    for (i, (p, m)) in phong.pixels.iter().zip(&mirror_cut.pixels).enumerate() {
        let (x, y) = (i as u32 % w, i as u32 / w);
        let ray = s.camera.ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
        // The teapot is the nearest thing (no prop in front of it).
        let on_teapot = s
            .world
            .intersect(&ray, 0.0, f32::INFINITY, Default::default())
            .is_some_and(|hit| hit.on_mesh());
        let expected = if on_teapot { *p * 0.2 } else { *p };
        teapot_pixels += on_teapot as usize;
        worst = worst.max((expected - *m).abs().max_element() / p.max_element().max(1e-3));
    }
    assert!(teapot_pixels > 1000, "{teapot_pixels} teapot pixels");
    assert!(
        worst < 1e-5,
        "reflectance 0.8 at depth 0 is not 0.2 of Phong: {worst}"
    );

    let s = scene(teapot(), true, 1.0, DEFAULT_DEPTH);
    let ray = Ray::new(Vec3::new(0.0, 10.0, 0.0), Vec3::NEG_Y);
    // Straight down onto the lid's knob: a perfect mirror sends the ray straight up, to the sky.
    let c = s.trace(&ray);
    let sky = smoothray::render::props::sky(Vec3::Y);
    assert!((c - sky).abs().max_element() < 0.05, "{c} vs sky {sky}");
}

/// The signed distance of `q` from the plane of (a, b, c), in f64.
fn signed_distance(q: Vec3, a: Vec3, b: Vec3, c: Vec3) -> f64 {
    let (a, b, c, q) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3(), q.as_dvec3());
    let n: DVec3 = (b - a).cross(c - a).normalize();
    (q - a).dot(n)
}

fn coordinate() -> impl Strategy<Value = f32> {
    -1.0f32..1.0
}

/// A reflection just above the surface but below the bend's margin (cos 5e-4 < 1e-3) is
/// bent up to the margin; one at the margin or above is left alone.
#[test]
fn reflections_below_the_margin_are_bent_to_it() {
    let n = Vec3::Y;
    let low = Vec3::new((1.0f32 - 25e-8).sqrt(), 5e-4, 0.0);
    assert!((low.dot(n) - 5e-4).abs() < 1e-7);
    let bent = bend_above(low, n);
    assert!(
        (bent.dot(n) - BENT_MIN_COS).abs() < 1e-5,
        "cos after bending: {}",
        bent.dot(n)
    );
    assert!((bent.length() - 1.0).abs() < 1e-6);
    let high = Vec3::new(0.6, 0.8, 0.0);
    assert_eq!(bend_above(high, n), high);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// pbrt-v4's offset always lands strictly on the normal's side of the triangle's exact
    /// plane, for any triangle at any distance from the origin up to 1e6.
    #[test]
    fn error_bound_offset_leaves_the_exact_plane(
        corners in prop::array::uniform9(coordinate()),
        bary in (0.0f32..1.0, 0.0f32..1.0),
        exponent in 0i32..7,
    ) {
        let shift = Vec3::splat(10f32.powi(exponent));
        let [a, b, c] = [0, 3, 6].map(|i| Vec3::new(corners[i], corners[i + 1], corners[i + 2]) + shift);
        let n = (b - a).cross(c - a);
        prop_assume!(n.length() > 1e-3);
        let n = n.normalize();
        let (u, v) = if bary.0 + bary.1 > 1.0 { (1.0 - bary.0, 1.0 - bary.1) } else { bary };
        let w = [1.0 - u - v, u, v];
        let p = a * w[0] + b * w[1] + c * w[2];
        let error = gamma(7) * ((w[0] * a).abs() + (w[1] * b).abs() + (w[2] * c).abs());
        let above = offset_past_error(p, n, error);
        let below = offset_past_error(p, -n, error);
        prop_assert!(signed_distance(above, a, b, c) > 0.0, "above {above} from {p}");
        prop_assert!(signed_distance(below, a, b, c) < 0.0, "below {below} from {p}");
    }

    /// A bent reflection is unit length and above the geometric surface; one already above
    /// it is untouched.
    #[test]
    fn bent_reflections_stay_above(d in prop::array::uniform3(coordinate()), s in prop::array::uniform3(coordinate())) {
        let (d, s) = (Vec3::from(d), Vec3::from(s));
        prop_assume!(d.length() > 1e-2 && s.length() > 1e-2);
        let n_g = Vec3::Y;
        let r = reflect(d.normalize(), s.normalize());
        let bent = bend_above(r, n_g);
        prop_assert!((bent.length() - 1.0).abs() < 1e-5);
        prop_assert!(bent.dot(n_g) >= BENT_MIN_COS * 0.99, "{bent}");
        if r.dot(n_g) >= BENT_MIN_COS {
            prop_assert_eq!(bent, r);
        }
    }

    /// Hanika's point: unchanged where the corner normals are the face normal, and never
    /// below the facet where they lean outwards (a convex patch).
    #[test]
    fn hanikas_point_lifts_convex_patches(bary in (0.0f32..1.0, 0.0f32..1.0), lean in 0.0f32..0.5) {
        let corners = [Vec3::ZERO, Vec3::X, Vec3::Z];
        let (u, v) = if bary.0 + bary.1 > 1.0 { (1.0 - bary.0, 1.0 - bary.1) } else { bary };
        let w = [1.0 - u - v, u, v];
        let p = corners[0] * w[0] + corners[1] * w[1] + corners[2] * w[2];
        let flat = terminator_point(p, w, corners, [Vec3::Y; 3]);
        prop_assert!((flat - p).length() < 1e-6);
        let centroid = Vec3::new(1.0, 0.0, 1.0) / 3.0;
        let outward = corners.map(|c| (Vec3::Y + (c - centroid) * lean).normalize());
        let lifted = terminator_point(p, w, corners, outward);
        prop_assert!(lifted.y >= -1e-7, "{lifted}");
    }

    /// Spheres far from the origin are hit where they are: the distance is right to a few
    /// ulps of the distance travelled, and a ray that passes beside is a miss.
    #[test]
    fn far_spheres_are_hit_precisely(exponent in 0i32..6, offset in -0.9f32..0.9) {
        let far = 10f32.powi(exponent);
        let sphere = Sphere { center: Vec3::ZERO, radius: 1.0 };
        let ray = Ray::new(Vec3::new(offset, 0.0, far + 2.0), Vec3::NEG_Z);
        let t = sphere.intersect(&ray, f32::INFINITY).expect("a hit");
        let exact = far as f64 + 2.0 - (1.0 - (offset as f64).powi(2)).sqrt();
        prop_assert!(((t as f64) - exact).abs() <= 4.0 * (far as f64 + 2.0) * f32::EPSILON as f64, "t {t} vs {exact}");
        let beside = Ray::new(Vec3::new(1.01, 0.0, far + 2.0), Vec3::NEG_Z);
        prop_assert!(sphere.intersect(&beside, f32::INFINITY).is_none());
    }
}

/// Renders trace camera rays in packets (4 × 4 tiles of pixel centres; 2 × 2 blocks of a
/// pixel's samples), their shadow rays toward each light too: the image must be the one
/// traced ray by ray, bit for bit, on scenes with a mirror, props, a ground, the acne
/// oracle's exclusions and the face-colour shader, at sizes that leave partial tiles.
#[test]
fn packet_renders_are_the_ray_by_ray_image() {
    use smoothray::render::scene::{Scene, Shader};
    let one_by_one = |s: &Scene, w: u32, h: u32, samples: u32| -> Vec<glam::Vec3> {
        let n = samples as f32;
        (0..w * h)
            .map(|p| {
                let (x, y) = (p % w, p / w);
                let mut sum = glam::Vec3::ZERO;
                for i in 0..samples {
                    for j in 0..samples {
                        let (sx, sy) = (
                            x as f32 + (j as f32 + 0.5) / n,
                            y as f32 + (i as f32 + 0.5) / n,
                        );
                        sum += s.trace(&s.camera.ray(sx, sy, w, h));
                    }
                }
                sum * (1.0 / (samples * samples) as f32)
            })
            .collect()
    };
    let mut oracle = scene(teapot(), false, 0.5, DEFAULT_DEPTH);
    oracle.integrator.exclude_own = true;
    let mut face_colours = Scene::standard(teapot());
    face_colours.shader = Shader::FaceNormalColor;
    let scenes = [
        (
            "mirror teapot, props",
            scene(teapot(), true, 0.8, DEFAULT_DEPTH),
        ),
        ("flat teapot", Scene::standard(teapot())),
        ("acne oracle", oracle),
        ("face colours", face_colours),
    ];
    for (name, s) in &scenes {
        for (w, h, samples) in [(37, 29, 1), (18, 13, 2)] {
            let image = render(s, w, h, samples);
            let expected = one_by_one(s, w, h, samples);
            let differ = image
                .pixels
                .iter()
                .zip(&expected)
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(
                differ, 0,
                "{name}, {w}x{h}, {samples} samples: pixels differ"
            );
        }
    }
}

/// Hanika's shadow origin lies past the lifted point's rounding: the lift (three tangent-plane
/// corrections, blended) is computed in f32, and the origin must still lie on the outer side of
/// the lifted point computed exactly (in f64 from the same f32 inputs), along the geometric
/// normal. Tested where rounding is relatively largest: hits near the origin, in the middle of
/// a coarse sphere's triangle, where the lift is largest. Without the offset the origin lies
/// 2.6e-8 below the lifted point. (Dropping the bound's γ₃ term alone changes nothing here: the
/// hit's own bound, γ₇ over its corners, already exceeds it, as a lift never exceeds the
/// triangle.)
#[test]
fn hanikas_shadow_origin_clears_the_lifted_points_rounding() {
    use glam::{DVec3, Vec3};
    use smoothray::geometry::normals::Weighting;
    use smoothray::geometry::shapes::uv_sphere;
    use smoothray::render::leave::Terminator;
    use smoothray::render::surface_point::{Interpolation, Prim};
    use smoothray::trace::ray::Ray;
    // A coarse sphere moved so that the centre of a front triangle, where the lift is largest,
    // sits at the origin: hits there have tiny coordinates.
    let sphere = uv_sphere(2).unwrap();
    let front = (0..sphere.triangles.len())
        .map(|t| sphere.corners(t).iter().sum::<Vec3>() / 3.0)
        .max_by(|a, b| (a.z - a.x.abs() - a.y.abs()).total_cmp(&(b.z - b.x.abs() - b.y.abs())))
        .unwrap();
    let mesh = sphere.transformed(1.0, -front);
    let mut scene = Scene::smooth(mesh, Weighting::Angle, None, Interpolation::Barycentric);
    scene.integrator.terminator = Terminator::Hanika;
    let corners = scene.normals.corners().unwrap().to_vec();
    let (mut checked, mut worst) = (0, f64::INFINITY);
    for i in 0..41 {
        for j in 0..41 {
            let aim = Vec3::new((i as f32 - 20.0) * 1e-3, (j as f32 - 20.0) * 1e-3, 0.0);
            let ray = Ray::new(aim + Vec3::Z * 3.0, -Vec3::Z);
            let Some((_, sp)) = scene.first_hit(&ray) else {
                continue;
            };
            let Prim::Triangle { index, barycentric } = sp.prim else {
                continue;
            };
            // The lifted point in f64, from the same f32 corners, normals and hit.
            let triangle = scene.mesh().corners(index as usize).map(|c| c.as_dvec3());
            let side = if sp.front_face { 1.0 } else { -1.0 };
            let normals = corners[index as usize].map(|n| n.as_dvec3() * side);
            let p = sp.position.as_dvec3();
            let lifted = (0..3).fold(p, |lifted: DVec3, k| {
                let below = (p - triangle[k]).dot(normals[k]).min(0.0);
                lifted - barycentric[k] as f64 * below * normals[k]
            });
            let origin = scene.shadow_origin(&sp).as_dvec3();
            let clearance = (origin - lifted).dot(sp.geometric_normal.as_dvec3());
            worst = worst.min(clearance);
            checked += 1;
        }
    }
    assert!(checked > 500, "{checked} hits");
    assert!(
        worst > 0.0,
        "a shadow origin lies {worst} below the lifted point"
    );
}

/// The world answers each ray with the one nearest thing it meets: the mesh, a prop sphere in
/// front of it, or the ground; the mesh wins a tie with the ground it stands on, and a sphere a
/// ray is told to skip is never the answer.
#[test]
fn the_world_answers_with_the_nearest_of_mesh_and_props() {
    use smoothray::trace::world::{Exclude, WorldHit};
    // The sheet lies at y = 0, the ground's own height (the standard scene's ground is at the
    // bottom of the mesh's bounds).
    let mut scene = Scene::standard(sheet());
    let sphere = Sphere {
        center: Vec3::new(0.0, 2.0, 0.0),
        radius: 0.5,
    };
    scene.add_sphere(sphere, Phong::GLAZED);
    let world = &scene.world;
    let none = Exclude::default();
    let down = |x: f32| Ray::new(Vec3::new(x, 5.0, 0.0), Vec3::NEG_Y);
    // Straight down through the sphere: the sphere, at its top.
    let hit = world.intersect(&down(0.0), 0.0, f32::INFINITY, none);
    assert!(
        matches!(hit, Some(WorldHit::Sphere { index: 0, t }) if (t - 2.5).abs() < 1e-5),
        "{hit:?}"
    );
    // Beside the sphere onto the sheet, which lies on the ground: the sheet wins the tie.
    let hit = world.intersect(&down(0.7), 0.0, f32::INFINITY, none);
    assert!(
        matches!(hit, Some(WorldHit::Triangle(h)) if (h.t - 5.0).abs() < 1e-5),
        "{hit:?}"
    );
    // Past the sheet's edge: the ground.
    let hit = world.intersect(&down(3.0), 0.0, f32::INFINITY, none);
    assert!(
        matches!(hit, Some(WorldHit::Ground { t }) if (t - 5.0).abs() < 1e-5),
        "{hit:?}"
    );
    // Told to skip the sphere, the ray through it meets the sheet.
    let skip = Exclude {
        sphere: Some(0),
        ..none
    };
    let hit = world.intersect(&down(0.0), 0.0, f32::INFINITY, skip);
    assert!(matches!(hit, Some(WorldHit::Triangle(_))), "{hit:?}");
    // The mesh alone, for the figures: the sheet even under the sphere.
    let hit = world.intersect_mesh(&down(0.0), 0.0, f32::INFINITY, None);
    assert!(matches!(hit, Some(WorldHit::Triangle(_))), "{hit:?}");
    // Blocking agrees: the sphere blocks a shadow ray up from the sheet, the ground does not
    // block one that starts on it.
    let up = Ray::new(Vec3::new(0.0, 1e-3, 0.0), Vec3::Y);
    assert!(world.occluded(&up, 0.0, 10.0, none));
    assert!(!world.occluded(&up, 0.0, 10.0, skip));
}
