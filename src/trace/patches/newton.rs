//! The numerical core of the exact intersector, where the walk meets the surface: Newton's
//! method on one sub-patch, the bound on how far a leaf's normals turn that says when its root
//! can be trusted, the pole met as one point, and the point and normal at the root found.

use super::{Domain, Ray64, CONE_SAMPLES, CONE_WIDENING, MAX_ITERATIONS, RAY_ROUNDING};
use crate::geometry::bezier::BicubicPatch;
use glam::{DVec3, Vec3};

/// The cone that holds a leaf's normals: its axis and the sine of its half-angle.
///
/// A ray steeper than the half-angle to the axis's plane crosses the leaf at most once: over
/// that plane the leaf is a graph whose slope is below the ray's, so the ray's height above
/// the leaf only grows (or only falls) along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Cone {
    /// The mean of the leaf's sampled normals, unit (rounded to f32; the widening covers it).
    axis: Vec3,
    /// The sine of the half-angle: the largest angle of a sampled normal from the axis,
    /// widened to bound the unsampled ones (1 where the normals do not fit in a half-space).
    sine: f32,
}

impl Cone {
    /// How far the unit normal `n` lies inside the cone, in radians (negative: outside).
    pub(super) fn margin(&self, n: DVec3) -> f64 {
        crate::ray_path!();
        let half_angle = (self.sine as f64).min(1.0).asin();
        half_angle - n.dot(self.axis.as_dvec3()).clamp(-1.0, 1.0).acos()
    }

    /// Whether `ray` is steep enough to cross the leaf at most once.
    #[inline]
    pub(super) fn is_steep(&self, ray: &Ray64) -> bool {
        crate::ray_path!();
        let d = ray.direction;
        let len = d.length();
        len > 0.0 && (self.axis.as_dvec3().dot(d) / len).abs() > self.sine as f64
    }
}

/// The cone of the normals sampled on leaf `(i, j)` of a patch cut into `n × n` leaves.
pub(super) fn cone(patch: &BicubicPatch, i: usize, j: usize, n: usize) -> Cone {
    crate::ray_path!();
    let mut normals = Vec::with_capacity(CONE_SAMPLES * CONE_SAMPLES);
    for a in 0..CONE_SAMPLES {
        for b in 0..CONE_SAMPLES {
            let s =
                |k: usize, x: usize| (k as f64 + x as f64 / (CONE_SAMPLES - 1) as f64) / n as f64;
            normals.push(patch.normal(s(i, a), s(j, b)));
        }
    }
    let mean = normals.iter().sum::<DVec3>().normalize_or_zero();
    if mean == DVec3::ZERO {
        return Cone {
            axis: Vec3::Z,
            sine: 1.0,
        };
    }
    let spread = normals
        .iter()
        .map(|n| n.dot(mean).clamp(-1.0, 1.0).acos())
        .fold(0.0, f64::max);
    let half_angle = (spread * CONE_WIDENING.0 + CONE_WIDENING.1).min(std::f64::consts::FRAC_PI_2);
    Cone {
        axis: mean.as_vec3(),
        // Rounded up, so the test stays on the safe side.
        sine: (half_angle.sin() as f32).min(1.0) * (1.0 + f32::EPSILON),
    }
}

/// A leaf's tangent plane at its centre: the point and the two partial derivatives there (in
/// f32: it only gives Newton's method its start).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Tangent {
    centre: Vec3,
    su: Vec3,
    sv: Vec3,
}

impl Tangent {
    /// The tangent plane of `patch` at `(u, v)`.
    pub(super) fn at(patch: &BicubicPatch, u: f64, v: f64) -> Tangent {
        crate::ray_path!();
        let (p, su, sv) = patch.evaluate(u, v);
        Tangent {
            centre: p.as_vec3(),
            su: su.as_vec3(),
            sv: sv.as_vec3(),
        }
    }

    /// Where `ray` meets the plane, as `(Δu, Δv, t)` from the centre: the first Newton step,
    /// with no evaluation of the patch. `None` when the ray runs along the plane.
    #[inline]
    pub(super) fn step(&self, ray: &Ray64) -> Option<(f64, f64, f64)> {
        crate::ray_path!();
        let (su, sv, d) = (self.su.as_dvec3(), self.sv.as_dvec3(), ray.direction);
        let g = ray.origin - self.centre.as_dvec3();
        // su·Δu + sv·Δv − d·t = o − c, by Cramer's rule.
        let m = sv.cross(-d);
        let det = su.dot(m);
        if det.abs() <= 1e-9 * su.length() * sv.length() * d.length() {
            return None;
        }
        Some((
            g.dot(m) / det,
            su.dot(g.cross(-d)) / det,
            su.dot(sv.cross(g)) / det,
        ))
    }
}

/// Newton's method (Gauss–Newton, lightly damped for the poles where ∂S/∂v vanishes) on
/// S(u, v) − o − t·d = 0 from `start` in `domain` (or from `guess`, an absolute `(u, v, t)`). Returns `(u, v, t)` when the point is
/// within `tolerance` of the ray, inside the domain or near it (the caller checks which), with
/// the unnormalised normal ∂S/∂v × ∂S/∂u there.
pub(super) fn newton(
    patch: &BicubicPatch,
    ray: &Ray64,
    domain: &Domain,
    start: (f64, f64),
    guess: Option<(f64, f64, f64)>,
    tolerance: f64,
) -> Option<(f64, f64, f64, DVec3)> {
    crate::ray_path!();
    let (o, d) = (ray.origin, ray.direction);
    let width = (domain.u[1] - domain.u[0]).max(domain.v[1] - domain.v[0]);
    let (mut u, mut v, mut t) = match guess {
        Some(g) => g,
        None => {
            // `start` is a place in the domain, (0, 0) to (1, 1).
            let (u, v) = (
                domain.u[0] + start.0 * (domain.u[1] - domain.u[0]),
                domain.v[0] + start.1 * (domain.v[1] - domain.v[0]),
            );
            (
                u,
                v,
                (patch.evaluate(u, v).0 - o).dot(d) / d.length_squared(),
            )
        }
    };
    for _ in 0..MAX_ITERATIONS {
        let (s, su, sv) = patch.evaluate(u, v);
        let f = s - (o + t * d);
        if f.length_squared() <= tolerance * tolerance {
            return Some((u, v, t, sv.cross(su)));
        }
        // J = [∂S/∂u, ∂S/∂v, −d] is square: solve J δ = −f by Cramer's rule with triple
        // products. Where J is nearly singular (at a pole, ∂S/∂v vanishes), the normal
        // equations JᵀJ δ = −Jᵀf, damped by 1e-12 of their trace, still give a step.
        let columns = [su, sv, -d];
        let det = su.dot(sv.cross(-d));
        let conditioned = det.abs() > 1e-9 * su.length() * sv.length() * d.length();
        let step = if conditioned {
            let g = -f;
            [
                g.dot(sv.cross(-d)) / det,
                su.dot(g.cross(-d)) / det,
                su.dot(sv.cross(g)) / det,
            ]
        } else {
            let mut a = [[0.0f64; 3]; 3];
            let mut b = [0.0f64; 3];
            for r in 0..3 {
                for c in 0..3 {
                    a[r][c] = columns[r].dot(columns[c]);
                }
                b[r] = -columns[r].dot(f);
            }
            let damping = 1e-12 * (a[0][0] + a[1][1] + a[2][2]);
            for (k, row) in a.iter_mut().enumerate() {
                row[k] += damping;
            }
            solve3(a, b)?
        };
        (u, v, t) = (u + step[0], v + step[1], t + step[2]);
        // Far outside the sub-patch: the root, if any, is another sub-patch's.
        let (cu, cv) = (
            u.clamp(domain.u[0], domain.u[1]),
            v.clamp(domain.v[0], domain.v[1]),
        );
        if (u - cu).abs() > width || (v - cv).abs() > width || !t.is_finite() {
            return None;
        }
    }
    None
}

/// The point and outward unit normal of `patch` at a root `(u, v)`: the walk finds the
/// nearest root before the patch is evaluated there, so this runs once per hit.
pub(super) fn surface_at(patch: &BicubicPatch, u: f64, v: f64) -> (DVec3, DVec3) {
    crate::ray_path!();
    (patch.evaluate(u, v).0, patch.normal(u, v))
}

/// Where the ray passes within its own rounding of a pole of `patch` (its collapsed edges
/// `poles`, as `ExactPatches::poles`) on an edge of `domain`: `(u, v, t)` at the pole. No
/// Newton step can be trusted there, so the pole is met as one point.
pub(super) fn pole_hit(
    patch: &BicubicPatch,
    poles: [bool; 4],
    ray: &Ray64,
    domain: &Domain,
) -> Option<(f64, f64, f64)> {
    crate::ray_path!();
    let [u0, u1, v0, v1] = poles;
    let (um, vm) = (
        0.5 * (domain.u[0] + domain.u[1]),
        0.5 * (domain.v[0] + domain.v[1]),
    );
    let at = [
        (u0 && domain.u[0] == 0.0, (0.0, vm)),
        (u1 && domain.u[1] == 1.0, (1.0, vm)),
        (v0 && domain.v[0] == 0.0, (um, 0.0)),
        (v1 && domain.v[1] == 1.0, (um, 1.0)),
    ];
    let (_, (u, v)) = at.into_iter().find(|(pole, _)| *pole)?;
    let point = patch.evaluate(u, v).0;
    let (o, d) = (ray.origin, ray.direction);
    let t = (point - o).dot(d) / d.length_squared();
    let miss = (o + t * d - point).length();
    let rounding = RAY_ROUNDING * (o.abs().max_element() + (t * d).abs().max_element());
    (miss <= rounding).then_some((u, v, t))
}

/// Solves the 3 × 3 system `a x = b` by Cramer's rule; `None` when it is singular.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let mut x = [0.0; 3];
    for (k, xk) in x.iter_mut().enumerate() {
        let mut m = a;
        for r in 0..3 {
            m[r][k] = b[r];
        }
        *xk = det(m) / d;
    }
    Some(x)
}
