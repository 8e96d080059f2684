//! The checks of exercises 8 and 9: where a ray enters a box, and where it meets a triangle,
//! with chapter 9's question last: does the test let rays slip between two triangles?

use super::{check, show, Cases, Check, RayBoxFn, RayTriangleFn};
use crate::geometry::bounds::Bounds;
use glam::Vec3;

/// A box and a ray from outside aimed at a point inside it, with its direction's signs chosen
/// by `sign(axis)`.
fn box_shots(seed: u64, sign: impl Fn(usize) -> f32) -> Vec<(Bounds, Vec3, Vec3)> {
    let mut cases = Cases::new(seed);
    (0..48)
        .map(|_| {
            let min = cases.point(4.0);
            let b = Bounds {
                min,
                max: min
                    + Vec3::new(
                        cases.uniform(0.5, 3.0),
                        cases.uniform(0.5, 3.0),
                        cases.uniform(0.5, 3.0),
                    ),
            };
            let target = b.min + b.extent() * Vec3::splat(cases.uniform(0.2, 0.8));
            let d = Vec3::from_array([0, 1, 2].map(|k| sign(k) * cases.uniform(0.2, 1.0)));
            let d = d.normalize();
            (b, target - d * 20.0, d)
        })
        .collect()
}

/// Exercise 8: entries with every sign of direction, 0 from inside, misses, `t_max`, and rays
/// along an axis.
pub fn ray_box_checks(f: RayBoxFn) -> Vec<Check> {
    let shoot = |b: &Bounds, o: Vec3, d: Vec3, t_max: f32| f(o, d.recip(), b.min, b.max, t_max);
    let entries = |shots: Vec<(Bounds, Vec3, Vec3)>| -> Result<(), String> {
        for (b, o, d) in shots {
            let want = b.entry(o, d.recip(), f32::INFINITY);
            let got = shoot(&b, o, d, f32::INFINITY);
            match (got, want) {
                (Some(g), Some(w)) if (g - w).abs() <= 1e-3 * w.max(1.0) => {}
                _ => {
                    return Err(format!(
                        "a ray from {} along {} enters the box {} to {} at {:?}, got {:?}",
                        show(o),
                        show(d),
                        show(b.min),
                        show(b.max),
                        want,
                        got
                    ))
                }
            }
        }
        Ok(())
    };
    let unit = Bounds {
        min: Vec3::splat(-1.0),
        max: Vec3::splat(1.0),
    };
    let positive = check(
        "enters a box ahead, the ray's direction all positive",
        || entries(box_shots(21, |_| 1.0)),
    );
    let negative = check("enters a box ahead, some of its direction negative", || {
        entries(box_shots(22, |k| if k == 1 { 1.0 } else { -1.0 })).map_err(|e| {
            if positive.passed {
                format!(
                    "{e}: it fails only for negative direction components; where 1/d < 0 the \
                     ray meets the slab's max plane first, so take the smaller of the two \
                     distances as the near one (swap them, or min and max)"
                )
            } else {
                e
            }
        })
    });
    vec![
        positive.clone(),
        negative,
        check("enters at 0 when the ray starts inside", || {
            let got = shoot(
                &unit,
                Vec3::new(0.2, -0.3, 0.1),
                Vec3::new(1.0, 0.5, -0.2),
                100.0,
            );
            match got {
                Some(0.0) => Ok(()),
                other => Err(format!(
                    "{other:?} for a ray from inside the box: it is already in, so the entry \
                     is 0 (clamp the near distance to 0; a negative one is behind the origin)"
                )),
            }
        }),
        check("misses a box beside the ray or behind it", || {
            let beside = shoot(&unit, Vec3::new(-5.0, 2.5, 0.0), Vec3::X, 100.0);
            let behind = shoot(&unit, Vec3::new(5.0, 0.0, 0.0), Vec3::X, 100.0);
            match (beside, behind) {
                (None, None) => Ok(()),
                (Some(t), _) => Err(format!(
                    "Some({t}) for a ray that passes beside the box: the ray is in the box \
                     only where it is inside all three slabs at once (near ≤ far)"
                )),
                (_, Some(t)) => Err(format!(
                    "Some({t}) for a box behind the ray's origin: an exit before 0 is behind \
                     the ray, not a hit"
                )),
            }
        }),
        check("misses a box that begins past t_max", || {
            let o = Vec3::new(-6.0, 0.1, 0.2);
            match (
                shoot(&unit, o, Vec3::X, 3.0),
                shoot(&unit, o, Vec3::X, 10.0),
            ) {
                (None, Some(t)) if (t - 5.0).abs() < 1e-4 => Ok(()),
                (Some(_), _) => Err(
                    "a box that begins at 5 was hit with t_max = 3: a box past the nearest \
                     hit so far holds nothing nearer, so the walk skips it (far = min(far, \
                     t_max))"
                        .to_owned(),
                ),
                (none, hit) => Err(format!(
                    "expected None with t_max = 3 and Some(5.0) with t_max = 10, got {none:?} \
                     and {hit:?}"
                )),
            }
        }),
        check("handles a ray parallel to an axis (1/d infinite)", || {
            let inside = shoot(&unit, Vec3::new(-5.0, 0.5, -0.5), Vec3::X, 100.0);
            let outside = shoot(&unit, Vec3::new(-5.0, 1.5, -0.5), Vec3::X, 100.0);
            match (inside, outside) {
                (Some(t), None) if (t - 4.0).abs() < 1e-4 => Ok(()),
                (i, o) => Err(format!(
                    "along +x, {i:?} inside the y and z slabs and {o:?} outside them: with a \
                     zero direction component 1/d is ±∞, and the distances to that slab's \
                     planes are ±∞ (inside: it never leaves it) or both +∞ or −∞ (outside)"
                )),
            }
        }),
    ]
}

/// Rays aimed at points of triangles, with the true distance and weights.
type Shot = (Vec3, Vec3, [Vec3; 3], f32, [f32; 3]);

/// Rays from the side the triangles face (`front`) or from behind, aimed at inside points.
fn triangle_shots(seed: u64, front: bool) -> Vec<Shot> {
    let mut cases = Cases::new(seed);
    let mut out = Vec::new();
    while out.len() < 48 {
        let t = [cases.point(3.0), cases.point(3.0), cases.point(3.0)];
        let n = (t[1] - t[0]).cross(t[2] - t[0]);
        if n.length() < 0.5 {
            continue;
        }
        let (u, v) = (cases.uniform(0.05, 0.45), cases.uniform(0.05, 0.45));
        let w = [1.0 - u - v, u, v];
        let p = t[0] * w[0] + t[1] * w[1] + t[2] * w[2];
        let d = cases.direction() * 0.5 - n.normalize() * if front { 1.0 } else { -1.0 };
        let distance = cases.uniform(1.0, 10.0);
        out.push((p - d.normalize() * distance, d.normalize(), t, distance, w));
    }
    out
}

/// Exercise 9: distance and weights from either side, misses, nothing behind, and the leak
/// test of chapter 9 (rays exactly through shared edges and vertices).
pub fn ray_triangle_checks(f: RayTriangleFn) -> Vec<Check> {
    let hits = |shots: Vec<Shot>, culled: &str| -> Result<(), String> {
        for (o, d, t, distance, w) in shots {
            match f(o, d, t[0], t[1], t[2]) {
                None => {
                    return Err(format!(
                        "a ray aimed at the triangle's inside missed it{culled}"
                    ))
                }
                Some((got, weights)) => {
                    if (got - distance).abs() > 1e-3 * distance {
                        return Err(format!("distance {got:.4}, expected {distance:.4}"));
                    }
                    if (0..3).any(|k| (weights[k] - w[k]).abs() > 1e-3) {
                        return Err(format!(
                            "weights [{:.3}, {:.3}, {:.3}], expected [{:.3}, {:.3}, {:.3}]: \
                             the weights of a, b, c come in that order, and the hit point is \
                             w_a a + w_b b + w_c c",
                            weights[0], weights[1], weights[2], w[0], w[1], w[2]
                        ));
                    }
                }
            }
        }
        Ok(())
    };
    let front = check("finds the distance and the weights of a hit", || {
        hits(triangle_shots(31, true), "")
    });
    let passes_alone = front.passed;
    let back = check("hits a triangle from behind too", || {
        hits(
            triangle_shots(32, false),
            ": it culls back faces, and the tracer's triangles are two-sided (a negative \
             determinant is a hit too)",
        )
    });
    vec![
        front,
        back,
        check("misses beside the triangle", || {
            let t = [Vec3::ZERO, Vec3::X, Vec3::Y];
            for target in [
                Vec3::new(0.6, 0.6, 0.0),
                Vec3::new(-0.1, 0.5, 0.0),
                Vec3::new(0.5, -0.1, 0.0),
            ] {
                if let Some(hit) = f(target + Vec3::Z * 3.0, -Vec3::Z, t[0], t[1], t[2]) {
                    return Err(format!(
                        "{hit:?} for a ray through {}, outside the triangle: a hit needs all \
                         three weights ≥ 0",
                        show(target)
                    ));
                }
            }
            Ok(())
        }),
        check("finds nothing behind the ray's origin", || {
            let t = [Vec3::ZERO, Vec3::X, Vec3::Y];
            match f(Vec3::new(0.2, 0.2, -2.0), -Vec3::Z, t[0], t[1], t[2]) {
                None => Ok(()),
                Some(hit) => Err(format!(
                    "{hit:?} for a triangle behind the ray: only t > 0 is ahead of it"
                )),
            }
        }),
        check("lets no ray slip between two triangles (chapter 9)", || {
            let (leaks, rays) = leaks(f);
            match leaks {
                0 => Ok(()),
                n if passes_alone => Err(format!(
                    "correct on every single triangle, yet {n} of {rays} rays aimed exactly at \
                     shared edges and vertices hit neither triangle: rounding decides each \
                     triangle's edge on its own (Möller–Trumbore's way). Chapter 9's \
                     watertight test shears to the ray's frame, so two triangles compute a \
                     shared edge identically and never both miss"
                )),
                n => Err(format!("{n} of {rays} rays through shared edges leaked")),
            }
        }),
    ]
}

/// A bumpy sheet of triangles far from the origin (every one facing +z, where rounding is
/// coarse, as chapter 9 moves its meshes), and the rays aimed down at its interior vertices and
/// edge midpoints, straight and tilted, that hit none of the triangles around their target:
/// (leaks, rays). A watertight test has none: each ray crosses the union of those triangles.
pub fn leaks(f: RayTriangleFn) -> (usize, usize) {
    const N: usize = 20;
    const FAR: Vec3 = Vec3::new(0.0, 0.0, 0.0);
    let at = |i: usize, j: usize| {
        let (x, y) = (i as f32 * 0.173 + 0.011, j as f32 * 0.129 - 0.007);
        FAR + Vec3::new(
            x,
            y,
            0.3 * x + 0.7 * y + 0.05 * (3.1 * x).sin() * (2.3 * y).cos(),
        )
    };
    let cell = |i: usize, j: usize| {
        let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
        [[a, b, c], [a, c, d]]
    };
    let directions = [
        -Vec3::Z,
        Vec3::new(0.3, -0.2, -1.0).normalize(),
        Vec3::new(-0.4, 0.5, -1.0).normalize(),
    ];
    let (mut leaks, mut rays) = (0, 0);
    for i in 1..N - 1 {
        for j in 1..N - 1 {
            let v = at(i, j);
            let around: Vec<[Vec3; 3]> = (i - 1..=i)
                .flat_map(|ci| (j - 1..=j).flat_map(move |cj| cell(ci, cj)))
                .chain(cell(i, j))
                .collect();
            for p in [
                v,
                (v + at(i + 1, j)) * 0.5,
                (v + at(i, j + 1)) * 0.5,
                (v + at(i + 1, j + 1)) * 0.5,
            ] {
                for d in directions {
                    let origin = p - d * 4.0;
                    let hit = around
                        .iter()
                        .any(|t| f(origin, d, t[0], t[1], t[2]).is_some());
                    rays += 1;
                    leaks += usize::from(!hit);
                }
            }
        }
    }
    (leaks, rays)
}
