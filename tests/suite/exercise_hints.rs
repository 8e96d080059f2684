//! The exercises' typical wrong answers, at least three each: every one fails the check that
//! names its mistake, with that mistake's hint (a check that lets one through fails here).

use glam::Vec3;
use smoothray::geometry::barycentric::{article_uv, barycentric};
use smoothray::render::surface_point::barycentric_blend;
use smoothray::tools::exercise::{grade, Answer, Status};
use smoothray::trace::ray::Ray;
use smoothray::trace::triangle::{intersect_moller_trumbore, intersect_watertight, WatertightRay};
use std::path::PathBuf;

fn out(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("exercises")
        .join(name)
}

/// Grades `answer` and returns the first failing check, which must be `check` with a hint
/// containing `hint`; the others may fail too, as long as the named one says why.
fn fails_with(answer: Answer, check: &str, hint: &str) {
    let r = grade(answer, &out("wrong"));
    assert_eq!(
        r.status,
        Status::Fails,
        "{}: {check} passed everything",
        r.exercise
    );
    let c = r
        .checks
        .iter()
        .find(|c| c.name.contains(check))
        .unwrap_or_else(|| panic!("{}: no check named {check}", r.exercise));
    assert!(
        !c.passed,
        "{}: `{check}` let the wrong answer through",
        r.exercise
    );
    assert!(
        c.hint.contains(hint),
        "{}: `{check}` says {:?}, not {hint:?}",
        r.exercise,
        c.hint
    );
}

#[test]
fn wrong_face_normals_fail_with_their_hint() {
    fails_with(
        Answer::FaceNormal(|a, b, c| (c - a).cross(b - a).normalize_or_zero()),
        "counter-clockwise",
        "order of the cross product",
    );
    fails_with(
        Answer::FaceNormal(|a, b, c| (b - a).cross(c - a)),
        "length 1",
        "normalize",
    );
    fails_with(
        Answer::FaceNormal(|a, b, c| (b - a).cross(c - a).normalize()),
        "no area",
        "normalize_or_zero",
    );
    fails_with(
        Answer::FaceNormal(|a, b, _| a.cross(b).normalize_or_zero()),
        "perpendicular",
        "two edges",
    );
}

#[test]
fn wrong_phong_light_fails_with_its_hint() {
    fails_with(
        Answer::FlatShading(|n, l, _, m| m.diffuse * n.dot(l) * m.color),
        "below the horizon",
        "takes light away",
    );
    fails_with(
        Answer::FlatShading(|n, l, e, m| m.direct(n, l.dot(n).signum() * l, e)),
        "below the horizon",
        "still lights it",
    );
    fails_with(
        Answer::FlatShading(|n, l, _, m| m.diffuse * m.color * f32::from(n.dot(l) > 0.0)),
        "cosine",
        "n · l",
    );
    fails_with(
        Answer::FlatShading(|n, l, e, m| {
            let cos = n.dot(l).max(0.0);
            let blinn = n.dot((l + e).normalize()).max(0.0).powf(m.shininess);
            m.diffuse * cos * m.color + Vec3::splat(m.specular * blinn * f32::from(cos > 0.0))
        }),
        "highlight around",
        "Blinn",
    );
    fails_with(
        Answer::FlatShading(|n, l, e, m| m.direct(n, l, e) * (Vec3::ONE * 0.0 + m.color)),
        "highlight around",
        "tinted",
    );
    fails_with(
        Answer::FlatShading(|n, l, e, m| {
            let cos = n.dot(l);
            if cos <= 0.0 {
                return Vec3::ZERO;
            }
            let r = 2.0 * cos * n - l;
            m.diffuse * cos * m.color + Vec3::splat(m.specular * r.dot(e).powf(m.shininess))
        }),
        "faces away",
        "NaN",
    );
}

/// Each face's `f(cross product)` added to its vertices (or, `keep_last`, put in their place).
fn sum(p: &[Vec3], t: &[[u32; 3]], f: fn(Vec3) -> Vec3, keep_last: bool) -> Vec<Vec3> {
    let mut s = vec![Vec3::ZERO; p.len()];
    for tri in t {
        let [a, b, c] = tri.map(|v| p[v as usize]);
        for &v in tri {
            let face = f((b - a).cross(c - a));
            s[v as usize] = if keep_last {
                face
            } else {
                s[v as usize] + face
            };
        }
    }
    s
}

#[test]
fn wrong_vertex_normals_fail_with_their_hint() {
    fails_with(
        Answer::VertexNormals(|p, t| {
            sum(p, t, |f| f.normalize(), false)
                .iter()
                .map(|n| n.normalize())
                .collect()
        }),
        "by its area",
        "counts the same",
    );
    fails_with(
        Answer::VertexNormals(|p, t| {
            sum(p, t, |f| f, true)
                .iter()
                .map(|n| n.normalize())
                .collect()
        }),
        "by its area",
        "last face",
    );
    fails_with(
        Answer::VertexNormals(|p, t| {
            sum(p, t, |f| -f, false)
                .iter()
                .map(|n| n.normalize())
                .collect()
        }),
        "outward",
        "point into",
    );
    fails_with(
        Answer::VertexNormals(|p, t| sum(p, t, |f| f, false)),
        "length 1",
        "normalise",
    );
    fails_with(
        Answer::VertexNormals(|_, t| vec![Vec3::Z; t.len()]),
        "one normal per vertex",
        "one per position",
    );
}

fn right(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> [f32; 3] {
    barycentric(p, a, b, c).unwrap()
}

#[test]
fn wrong_barycentrics_fail_with_their_hint() {
    fails_with(
        Answer::Barycentric(|p, a, b, c| {
            let uv = article_uv(p, a, b, c);
            [uv.u, 1.0 - uv.u - uv.v, uv.v]
        }),
        "rebuilds points inside",
        "tutorial's u/v",
    );
    fails_with(
        Answer::Barycentric(|p, a, b, c| {
            let w = right(p, a, b, c);
            [w[0], w[2], w[1]]
        }),
        "weight 1 at itself",
        "wrong corners",
    );
    fails_with(
        Answer::Barycentric(|p, a, b, c| right(p, a, b, c).map(|w| w * 2.0)),
        "rebuilds points inside",
        "sum to",
    );
    fails_with(
        Answer::Barycentric(|p, a, b, c| right(p, a, b, c).map(|w| w.clamp(0.0, 1.0))),
        "outside",
        "don't clamp",
    );
    fails_with(
        Answer::Barycentric(|p, a, b, c| right(p, a, b, c).map(f32::abs)),
        "outside",
        "signed areas",
    );
    fails_with(
        Answer::Barycentric(|p, a, b, c| {
            let w = right(p, a, b, c);
            [w[1], w[2], w[0]]
        }),
        "weight 1 at itself",
        "a's weight sits at c, b's weight sits at a, c's weight sits at b",
    );
}

#[test]
fn wrong_shading_normals_fail_with_their_hint() {
    fails_with(
        Answer::ShadingNormal(barycentric_blend),
        "length 1",
        "normalise",
    );
    fails_with(
        Answer::ShadingNormal(|n, w| barycentric_blend([n[1], n[0], n[2]], w).normalize()),
        "own normal",
        "barycentric[k] weighs corners[k]",
    );
    fails_with(
        Answer::ShadingNormal(|n, _| (n[0] + n[1] + n[2]).normalize()),
        "follows the weights",
        "ignored",
    );
}

#[test]
fn wrong_reflections_fail_with_their_hint() {
    fails_with(Answer::Reflect(|d, n| d - d.dot(n) * n), "length", "twice");
    fails_with(
        Answer::Reflect(|d, n| d + 2.0 * d.dot(n) * n),
        "leaves the surface",
        "minus",
    );
    fails_with(
        Answer::Reflect(|d, n| -(d - 2.0 * d.dot(n) * n)),
        "off a floor",
        "back where the ray came from",
    );
    fails_with(
        Answer::Reflect(|d, _| Vec3::new(d.x, -d.y, d.z)),
        "any normal",
        "not one coordinate",
    );
}

/// The slab test, with or without the swap for negative directions and the clamp to 0.
fn slab(
    o: Vec3,
    inv: Vec3,
    min: Vec3,
    max: Vec3,
    t_max: f32,
    swap: bool,
    clamp: bool,
) -> Option<f32> {
    let (t0, t1) = ((min - o) * inv, (max - o) * inv);
    let (n, f) = if swap {
        (t0.min(t1), t0.max(t1))
    } else {
        (t0, t1)
    };
    let near = if clamp {
        n.max_element().max(0.0)
    } else {
        n.max_element()
    };
    let far = f.min_element().min(t_max);
    (near <= far).then_some(near)
}

#[test]
fn wrong_box_tests_fail_with_their_hint() {
    fails_with(
        Answer::RayBox(|o, i, a, b, t| slab(o, i, a, b, t, false, true)),
        "some of its direction negative",
        "only for negative direction components",
    );
    fails_with(
        Answer::RayBox(|o, i, a, b, t| slab(o, i, a, b, t, true, false)),
        "starts inside",
        "entry is 0",
    );
    fails_with(
        Answer::RayBox(|o, i, a, b, _| slab(o, i, a, b, f32::INFINITY, true, true)),
        "past t_max",
        "t_max",
    );
    fails_with(
        Answer::RayBox(|o, inv, min, max, t_max| {
            let d = inv.recip();
            let (t0, t1) = ((min - o) / d, (max - o) / d);
            let near = t0.min(t1).max_element().max(0.0);
            let far = t0.max(t1).min_element().min(t_max);
            (near <= far && d.min_element().abs() > 0.0).then_some(near)
        }),
        "parallel to an axis",
        "±∞",
    );
}

fn mt(o: Vec3, d: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<(f32, [f32; 3])> {
    intersect_moller_trumbore(&Ray::new(o, d), 0, a, b, c, f32::INFINITY)
        .map(|h| (h.t, h.barycentric))
}

fn watertight(o: Vec3, d: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<(f32, [f32; 3])> {
    let ray = WatertightRay::new(&Ray::new(o, d));
    intersect_watertight(&ray, 0, a, b, c, f32::INFINITY).map(|h| (h.t, h.barycentric))
}

#[test]
fn wrong_triangle_tests_fail_with_their_hint() {
    fails_with(Answer::RayTriangle(mt), "slip between", "Möller–Trumbore");
    fails_with(
        Answer::RayTriangle(|o, d: Vec3, a: Vec3, b: Vec3, c: Vec3| {
            watertight(o, d, a, b, c).filter(|_| (b - a).cross(c - a).dot(d) < 0.0)
        }),
        "from behind",
        "culls back faces",
    );
    fails_with(
        Answer::RayTriangle(|o, d, a, b, c| {
            watertight(o, d, a, b, c).map(|(t, w)| (t, [w[1], w[0], w[2]]))
        }),
        "distance and the weights",
        "in that order",
    );
    fails_with(
        Answer::RayTriangle(|o, d, a, b, c| {
            watertight(o, d, a, b, c).or_else(|| watertight(o, -d, a, b, c).map(|(t, w)| (-t, w)))
        }),
        "behind the ray's origin",
        "t > 0",
    );
}
