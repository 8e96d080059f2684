//! The pieces of chapter 6 against exact arithmetic: the error-bound offset, the bend,
//! Hanika's point and its shadow origin, and far spheres hit to a few ulps.

use glam::{DVec3, Vec3};
use proptest::prelude::*;
use smoothray::render::integrator::terminator_point;
use smoothray::render::material::{bend_above, reflect, BENT_MIN_COS};
use smoothray::render::scene::Scene;
use smoothray::trace::props::Sphere;
use smoothray::trace::ray::gamma;
use smoothray::trace::ray::offset_past_error;
use smoothray::trace::ray::Ray;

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
    use smoothray::render::settings::Terminator;
    use smoothray::render::surface_point::Interpolation;
    use smoothray::trace::ray::Ray;
    use smoothray::trace::world::WorldHit;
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
            let WorldHit::Triangle(hit) = sp.hit else {
                continue;
            };
            let (index, barycentric) = (hit.triangle, hit.barycentric);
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
