//! Rays against the exact sphere and torus behind `--mesh sphere` and `--mesh torus` (chapter
//! 10): their surfaces are formulas, so they are traced as formulas, in f64.
//!
//! The sphere is a quadratic, solved from the ray's closest approach (no cancellation far from
//! the sphere). The torus is a quartic; rather than the quartic formula, which loses digits,
//! the implicit function f(p) = (|p|² + R² − r²)² − 4R²(x² + z²) is sampled along the part of
//! the ray inside the torus's bounding box, in steps of a quarter of the tube's radius, and each
//! sign change is closed in on by bisection and Newton. A step that small misses a root pair
//! only where the ray's chord through the tube is shorter than the step: where it grazes the
//! tube within 1/128 of the tube's radius.

use crate::geometry::surface::Surface;
use crate::trace::ray::Ray;
use glam::DVec3;

/// Where a ray meets an exact shape: the distance, the point and the outward unit normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShapeHit {
    /// Ray parameter of the hit.
    pub t: f64,
    /// The point on the surface.
    pub point: DVec3,
    /// The outward unit normal there.
    pub normal: DVec3,
}

/// Sample steps per tube radius along the ray.
const STEPS_PER_RADIUS: f64 = 4.0;
/// Bisection and Newton steps closing in on a bracketed root.
const REFINE_STEPS: usize = 60;

/// The nearest hit with `t_min < t < t_max` on the exact sphere or torus `surface` (its
/// numbers taken to f64, where the formulas are solved); `None` for any other surface, which
/// this tracer does not trace (the patches have their own, `trace::patches`).
pub fn intersect(surface: &Surface, ray: &Ray, t_min: f64, t_max: f64) -> Option<ShapeHit> {
    crate::ray_path!();
    let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
    match *surface {
        Surface::Sphere { center, radius } => {
            let (center, radius) = (center.as_dvec3(), radius as f64);
            let length = d.length();
            let dn = d / length;
            let f = o - center;
            let b = -f.dot(dn);
            let disc = radius * radius - (f + b * dn).length_squared();
            // A NaN discriminant (a degenerate ray) is no hit either.
            if disc.is_nan() || disc < 0.0 {
                return None;
            }
            let q = b + b.signum() * disc.sqrt();
            let (t0, t1) = ((f.length_squared() - radius * radius) / q, q);
            let (near, far) = (t0.min(t1) / length, t0.max(t1) / length);
            let t = [near, far].into_iter().find(|&t| t > t_min && t < t_max)?;
            let point = o + t * d;
            let normal = (point - center).normalize();
            // Back onto the sphere: the point is off it by the rounding of t.
            Some(ShapeHit {
                t,
                point: center + normal * radius,
                normal,
            })
        }
        Surface::Torus {
            center,
            major,
            minor,
        } => {
            let center = center.as_dvec3();
            torus_hit(o - center, d, major as f64, minor as f64, t_min, t_max).map(|(t, p, n)| {
                ShapeHit {
                    t,
                    point: p + center,
                    normal: n,
                }
            })
        }
        Surface::Unknown | Surface::Patches { .. } => None,
    }
}

/// The torus's implicit function at `p` (relative to its centre): negative inside the tube.
fn torus_f(p: DVec3, major: f64, minor: f64) -> f64 {
    let s = p.length_squared() + major * major - minor * minor;
    s * s - 4.0 * major * major * (p.x * p.x + p.z * p.z)
}

/// Its gradient.
fn torus_gradient(p: DVec3, major: f64, minor: f64) -> DVec3 {
    let s = p.length_squared() + major * major - minor * minor;
    DVec3::new(
        4.0 * p.x * (s - 2.0 * major * major),
        4.0 * p.y * s,
        4.0 * p.z * (s - 2.0 * major * major),
    )
}

/// The nearest root of the torus along `o + t·d` (relative to its centre) in `(t_min, t_max)`.
fn torus_hit(
    o: DVec3,
    d: DVec3,
    major: f64,
    minor: f64,
    t_min: f64,
    t_max: f64,
) -> Option<(f64, DVec3, DVec3)> {
    // The part of the ray inside the bounding box. The samples start there (or at the origin),
    // never at `t_min`: a ray judged with a different `t_min` (chapter 6's oracle) must see
    // the same samples, and so the same roots.
    let extent = DVec3::new(major + minor, minor, major + minor) * (1.0 + 1e-9);
    let (mut near, mut far) = (0.0f64, t_max);
    for k in 0..3 {
        if d[k] == 0.0 {
            if o[k].abs() > extent[k] {
                return None;
            }
            continue;
        }
        let (a, b) = ((-extent[k] - o[k]) / d[k], (extent[k] - o[k]) / d[k]);
        near = near.max(a.min(b));
        far = far.min(a.max(b));
    }
    if near > far {
        return None;
    }
    let f = |t: f64| torus_f(o + t * d, major, minor);
    let step = minor / STEPS_PER_RADIUS / d.length();
    let (mut t0, mut f0) = (near, f(near));
    while t0 < far {
        let t1 = (t0 + step).min(far);
        let f1 = f(t1);
        if f0 == 0.0 && t0 > t_min {
            return Some(finish(o, d, t0, major, minor));
        }
        if (f0 < 0.0) != (f1 < 0.0) {
            let t = refine(
                &f,
                |t| torus_gradient(o + t * d, major, minor).dot(d),
                t0,
                t1,
            );
            if t > t_min && t < t_max {
                return Some(finish(o, d, t, major, minor));
            }
        }
        (t0, f0) = (t1, f1);
    }
    None
}

/// Closes in on the root bracketed by `[a, b]`: a Newton step where it stays inside the
/// bracket, bisection where it would not.
fn refine(f: &impl Fn(f64) -> f64, df: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let fa_negative = f(a) < 0.0;
    let mut t = 0.5 * (a + b);
    for _ in 0..REFINE_STEPS {
        let ft = f(t);
        if ft == 0.0 {
            return t;
        }
        if (ft < 0.0) == fa_negative {
            a = t;
        } else {
            b = t;
        }
        let newton = t - ft / df(t);
        t = if newton > a && newton < b {
            newton
        } else {
            0.5 * (a + b)
        };
        if (b - a).abs() <= 1e-15 * (1.0 + t.abs()) {
            break;
        }
    }
    t
}

/// The hit at `t`: its point and outward unit normal.
fn finish(o: DVec3, d: DVec3, t: f64, major: f64, minor: f64) -> (f64, DVec3, DVec3) {
    let p = o + t * d;
    let n = torus_gradient(p, major, minor)
        .try_normalize()
        .unwrap_or(DVec3::Y);
    (t, p, n)
}
