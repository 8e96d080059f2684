//! The checks of exercise 4: barycentric weights, told apart from the tutorial's u/v
//! projection (chapter 4's lesson), from weights in the wrong corners, and from clamping.

use super::cases::triangles;
use super::{check, BarycentricFn, Cases, Check};
use crate::geometry::barycentric::article_uv;
use glam::Vec3;

/// The weights the tutorial's u/v projection gives (u to a, v to c, the rest to b).
fn article_weights(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> [f32; 3] {
    let uv = article_uv(p, a, b, c);
    [uv.u, 1.0 - uv.u - uv.v, uv.v]
}

/// What a wrong set of weights looks like: the tutorial's u/v, the corners mixed up, a sum
/// that is not 1, or clamping.
fn diagnose_weights(got: [f32; 3], want: [f32; 3], p: Vec3, t: [Vec3; 3]) -> String {
    let close = |x: [f32; 3], y: [f32; 3]| (0..3).all(|k| (x[k] - y[k]).abs() < 1e-3);
    let names = ["a", "b", "c"];
    if close(got, article_weights(p, t[0], t[1], t[2])) {
        return "these are the tutorial's u/v: they agree with barycentrics only where the \
                angle at the middle corner (vb) is 90° (chapter 4's lesson); use the areas of \
                the sub-triangles instead"
            .to_owned();
    }
    for perm in [[0, 2, 1], [1, 0, 2], [2, 1, 0], [1, 2, 0], [2, 0, 1]] {
        if close(got, perm.map(|k| want[k])) {
            let moved: Vec<String> = (0..3)
                .filter(|&k| perm[k] != k)
                .map(|k| format!("{}'s weight sits at {}", names[perm[k]], names[k]))
                .collect();
            return format!(
                "the weights are in the wrong corners ({}): the weight of a is the area of the \
                 sub-triangle opposite a, (p, b, c), over the whole, and [w_a, w_b, w_c] come \
                 in that order",
                moved.join(", ")
            );
        }
    }
    if (0..3).all(|k| (got[k] - want[k].abs()).abs() < 1e-3) {
        return "the weights are the sizes of the sub-triangles' areas, with no sign: outside \
                the triangle a weight is negative, so take signed areas (the cross product \
                dotted with the triangle's normal, not its length)"
            .to_owned();
    }
    if want.iter().any(|w| *w < 0.0) && got.iter().all(|w| *w >= 0.0) {
        return "outside the triangle a weight is negative, and it must stay so (the tracer \
                rebuilds the point from them): don't clamp to [0, 1]"
            .to_owned();
    }
    let sum: f32 = got.iter().sum();
    if (sum - 1.0).abs() > 1e-3 {
        return format!(
            "the weights sum to {sum:.4}, not 1: divide each sub-triangle's area by the whole \
             triangle's"
        );
    }
    format!(
        "expected [{:.3}, {:.3}, {:.3}], got [{:.3}, {:.3}, {:.3}]",
        want[0], want[1], want[2], got[0], got[1], got[2]
    )
}

/// The true weights, the slow way.
fn weights(p: Vec3, [a, b, c]: [Vec3; 3]) -> [f32; 3] {
    let n = (b - a).cross(c - a);
    let w0 = n.dot((c - b).cross(p - b)) / n.length_squared();
    let w1 = n.dot((a - c).cross(p - c)) / n.length_squared();
    [w0, w1, 1.0 - w0 - w1]
}

/// Points on each triangle's plane: inside (weights all positive) or outside.
fn plane_points(seed: u64, inside: bool) -> Vec<(Vec3, [Vec3; 3])> {
    let mut cases = Cases::new(seed);
    triangles(seed, 48)
        .into_iter()
        .map(|t| {
            let (mut u, mut v) = (cases.uniform(0.05, 0.9), cases.uniform(0.05, 0.9));
            if inside && u + v > 0.95 {
                (u, v) = (0.95 - v, 0.95 - u);
            }
            if !inside {
                u += 1.2;
            }
            (t[0] + (t[1] - t[0]) * u + (t[2] - t[0]) * v, t)
        })
        .collect()
}

/// Exercise 4: a weight of 1 at its own corner, weights that rebuild the point, inside and out.
pub fn barycentric_checks(f: BarycentricFn) -> Vec<Check> {
    let test = |points: Vec<(Vec3, [Vec3; 3])>| {
        for (p, t) in points {
            let (got, want) = (f(p, t[0], t[1], t[2]), weights(p, t));
            if (0..3).any(|k| (got[k] - want[k]).abs() > 1e-3) {
                return Err(diagnose_weights(got, want, p, t));
            }
        }
        Ok(())
    };
    let corners = || {
        let names = ["a", "b", "c"];
        for t in triangles(4, 16) {
            // Where each corner's weight of 1 lands, read from all three corners at once.
            let lands: Vec<Option<usize>> = (0..3)
                .map(|j| {
                    let got = f(t[j], t[0], t[1], t[2]);
                    (0..3).find(|&k| (got[k] - 1.0).abs() < 1e-3)
                })
                .collect();
            let moved: Vec<String> = (0..3)
                .filter_map(|j| match lands[j] {
                    Some(k) if k != j => {
                        Some(format!("{}'s weight sits at {}", names[j], names[k]))
                    }
                    _ => None,
                })
                .collect();
            if !moved.is_empty() {
                return Err(format!(
                    "the weights are in the wrong corners ({}): the answer is [w_a, w_b, w_c], \
                     in that order, and at p = a it is [1, 0, 0]",
                    moved.join(", ")
                ));
            }
        }
        test(
            triangles(4, 16)
                .into_iter()
                .flat_map(|t| t.map(|p| (p, t)))
                .collect(),
        )
    };
    vec![
        check("gives each corner weight 1 at itself", corners),
        check("rebuilds points inside the triangle", || {
            test(plane_points(5, true))
        }),
        check("rebuilds points outside it (a weight below 0)", || {
            test(plane_points(6, false))
        }),
    ]
}
