//! The checks of exercises 1, 3 and 5: the face normal, vertex normals and the shading normal.
//! Each failing check says which mistake its numbers look like.

use super::cases::triangles;
use super::{check, near, show, Cases, Check, FaceNormalFn, ShadingNormalFn, VertexNormalsFn};
use glam::Vec3;

/// Exercise 1: perpendicular, on the counter-clockwise side, of length 1, zero without area.
pub fn face_normal_checks(f: FaceNormalFn) -> Vec<Check> {
    let cases = triangles(1, 64);
    let want = |[a, b, c]: [Vec3; 3]| (b - a).cross(c - a).normalize();
    vec![
        check("is perpendicular to the triangle", || {
            for &t in &cases {
                let got = f(t[0], t[1], t[2]);
                if got.normalize_or_zero().dot(want(t)).abs() < 0.9999 {
                    return Err(format!(
                        "for a = {}, b = {}, c = {} it gives {}, which is not perpendicular to \
                         the edges b − a and c − a: the normal is the cross product of two edges \
                         (not of two corners' positions)",
                        show(t[0]),
                        show(t[1]),
                        show(t[2]),
                        show(got)
                    ));
                }
            }
            Ok(())
        }),
        check(
            "points to the side that sees a, b, c counter-clockwise",
            || {
                let wrong = cases
                    .iter()
                    .filter(|&&t| f(t[0], t[1], t[2]).dot(want(t)) < 0.0);
                match wrong.count() {
                    0 => Ok(()),
                    n => Err(format!(
                    "{n} of {} normals point the other way: (c − a) × (b − a) is the reverse of \
                     (b − a) × (c − a); the order of the cross product decides the side \
                     (chapter 1, the winding)",
                    cases.len()
                )),
                }
            },
        ),
        check("has length 1", || {
            for &t in &cases {
                let length = f(t[0], t[1], t[2]).length();
                if (length - 1.0).abs() > 1e-4 {
                    return Err(format!(
                        "a normal of length {length:.4}: the cross product's length is twice the \
                         triangle's area; divide by it (normalize) to get a unit normal"
                    ));
                }
            }
            Ok(())
        }),
        check("is zero for a triangle with no area", || {
            let (a, b) = (Vec3::new(0.5, 1.0, -2.0), Vec3::new(1.5, -1.0, 0.25));
            for t in [[a, b, a + (b - a) * 2.0], [a, a, b]] {
                let got = f(t[0], t[1], t[2]);
                if !got.is_finite() {
                    return Err(format!(
                        "it is {} for three corners on one line: normalising a zero vector \
                         divides by zero; give Vec3::ZERO when the cross product has no length \
                         (glam's normalize_or_zero)",
                        show(got)
                    ));
                }
                if got.length() > 1e-6 {
                    return Err(format!(
                        "it is {} for three corners on one line: a triangle with no area has \
                         no side to point to, so its normal is zero",
                        show(got)
                    ));
                }
            }
            Ok(())
        }),
    ]
}

/// A closed octahedron (faces counter-clockwise from outside) and a fan whose faces differ in
/// size, with the tutorial's normals worked out the slow way.
fn vertex_normal_meshes() -> Vec<(Vec<Vec3>, Vec<[u32; 3]>)> {
    let o = vec![
        Vec3::X,
        -Vec3::X,
        Vec3::Y * 1.5,
        -Vec3::Y,
        Vec3::Z * 0.7,
        -Vec3::Z,
    ];
    let octahedron = vec![
        [0, 2, 4],
        [4, 2, 1],
        [1, 2, 5],
        [5, 2, 0],
        [4, 3, 0],
        [1, 3, 4],
        [5, 3, 1],
        [0, 3, 5],
    ];
    let fan = vec![
        Vec3::ZERO,
        Vec3::new(3.0, 0.0, 0.4),
        Vec3::new(0.0, 1.0, 0.1),
        Vec3::new(-1.0, 0.2, 0.9),
        Vec3::new(0.1, -2.5, -0.6),
    ];
    let fan_triangles = vec![[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 1]];
    vec![(o, octahedron), (fan, fan_triangles)]
}

/// The tutorial's vertex normals, or its two usual slips: every face counted once (`Equal`),
/// or only the last face around each vertex kept (`Last`).
#[derive(Clone, Copy, PartialEq)]
enum Sum {
    Area,
    Equal,
    Last,
}

fn summed(positions: &[Vec3], triangles: &[[u32; 3]], how: Sum) -> Vec<Vec3> {
    let mut sums = vec![Vec3::ZERO; positions.len()];
    for t in triangles {
        let [a, b, c] = t.map(|v| positions[v as usize]);
        let face = (b - a).cross(c - a);
        for &v in t {
            match how {
                Sum::Area => sums[v as usize] += face,
                Sum::Equal => sums[v as usize] += face.normalize(),
                Sum::Last => sums[v as usize] = face,
            }
        }
    }
    sums.iter().map(|s| s.normalize_or_zero()).collect()
}

/// A test of one mesh's normals: its positions, its triangles, the answer's normals.
type VertexTest<'a> = &'a dyn Fn(&[Vec3], &[[u32; 3]], &[Vec3]) -> Result<(), String>;

/// Exercise 3: one unit normal per vertex, outward, the area-weighted sum of its faces.
pub fn vertex_normals_checks(f: VertexNormalsFn) -> Vec<Check> {
    let meshes = vertex_normal_meshes();
    let each = |test: VertexTest| meshes.iter().try_for_each(|(p, t)| test(p, t, &f(p, t)));
    vec![
        check("gives one normal per vertex", || {
            each(&|p, _, got| match got.len() == p.len() {
                true => Ok(()),
                false => Err(format!(
                    "{} normals for {} vertices: one per position, in the positions' order \
                     (not one per triangle or per corner)",
                    got.len(),
                    p.len()
                )),
            })
        }),
        check("gives normals of length 1", || {
            each(
                &|_, _, got| match got.iter().find(|n| (n.length() - 1.0).abs() > 1e-4) {
                    None => Ok(()),
                    Some(n) => Err(format!(
                        "a normal of length {:.4}: normalise each vertex's sum once every face \
                     has been added",
                        n.length()
                    )),
                },
            )
        }),
        check("points outward on a closed counter-clockwise mesh", || {
            let (p, t) = &meshes[0];
            let got = f(p, t);
            match p
                .iter()
                .zip(&got)
                .filter(|(v, n)| v.dot(**n) <= 0.0)
                .count()
            {
                0 => Ok(()),
                n => Err(format!(
                    "{n} of {} normals point into the octahedron: each face's normal is \
                     (b − a) × (c − a), in that order (chapter 1)",
                    p.len()
                )),
            }
        }),
        check("sums every face around a vertex, each by its area", || {
            each(&|p, t, got| {
                let want = summed(p, t, Sum::Area);
                let Some(v) = (0..p.len()).find(|&v| !near(got[v], want[v], 1e-3)) else {
                    return Ok(());
                };
                let like = |how| near(got[v], summed(p, t, how)[v], 1e-3);
                Err(if like(Sum::Equal) {
                    "each face counts the same: the tutorial adds the faces' cross products as \
                     they are, so a larger face counts more; normalise after summing, not \
                     before (chapter 3)"
                        .to_owned()
                } else if like(Sum::Last) {
                    "only the last face around a vertex counts: add each face's normal to the \
                     vertex's sum (+=), don't overwrite it (=)"
                        .to_owned()
                } else {
                    format!(
                        "vertex {v}: expected {}, got {}: each face adds (b − a) × (c − a) to \
                         its three vertices",
                        show(want[v]),
                        show(got[v])
                    )
                })
            })
        }),
    ]
}

/// Exercise 5: a corner's own normal at the corner, unit length, and the weights followed.
pub fn shading_normal_checks(f: ShadingNormalFn) -> Vec<Check> {
    let mut cases = Cases::new(7);
    let normals: Vec<[Vec3; 3]> = (0..32)
        .map(|_| {
            let up = cases.direction();
            [0; 3].map(|_| (up + cases.point(0.6)).normalize())
        })
        .collect();
    let blend = |n: [Vec3; 3], w: [f32; 3]| (n[0] * w[0] + n[1] * w[1] + n[2] * w[2]).normalize();
    let mut weights = Vec::new();
    for _ in 0..32 {
        let (u, v) = (cases.uniform(0.0, 1.0), cases.uniform(0.0, 1.0));
        let (u, v) = if u + v > 1.0 {
            (1.0 - u, 1.0 - v)
        } else {
            (u, v)
        };
        weights.push([1.0 - u - v, u, v]);
    }
    vec![
        check("gives each corner's own normal at that corner", || {
            for n in &normals {
                for k in 0..3 {
                    let mut w = [0.0; 3];
                    w[k] = 1.0;
                    let got = f(*n, w);
                    if let Some(j) = (0..3).find(|&j| j != k && near(got, n[j], 1e-3)) {
                        return Err(format!(
                            "with all the weight on corner {k} it gives corner {j}'s normal: \
                             barycentric[k] weighs corners[k]"
                        ));
                    }
                    if !near(got.normalize_or_zero(), n[k], 1e-3) {
                        return Err(format!(
                            "with all the weight on corner {k} it gives {}, not {}",
                            show(got),
                            show(n[k])
                        ));
                    }
                }
            }
            Ok(())
        }),
        check("gives a normal of length 1", || {
            let length = f(normals[0], [1.0 / 3.0; 3]).length();
            match (length - 1.0).abs() < 1e-4 {
                true => Ok(()),
                false => Err(format!(
                    "length {length:.4} at the triangle's centre: a blend of unit normals is \
                     shorter than 1 where they differ; normalise it (chapter 5)"
                )),
            }
        }),
        check("follows the weights across the triangle", || {
            for (n, w) in normals.iter().zip(&weights) {
                let got = f(*n, *w).normalize_or_zero();
                if !near(got, blend(*n, *w), 1e-3) {
                    let same = near(got, blend(*n, [1.0; 3]), 1e-3);
                    return Err(if same {
                        "it gives the corners' average wherever the point is: the weights are \
                         ignored, which is flat shading again"
                            .to_owned()
                    } else {
                        format!(
                            "at weights [{:.2}, {:.2}, {:.2}] expected {}, got {}",
                            w[0],
                            w[1],
                            w[2],
                            show(blend(*n, *w)),
                            show(got)
                        )
                    });
                }
            }
            Ok(())
        }),
    ]
}
