//! Rays, and where a secondary ray starts so that it does not hit the surface it leaves: the
//! offsets chapter 6 compares (the error bound, Wächter & Binder's ulps, a fixed epsilon), with
//! the floating-point bounds they and the slab tests rest on (γ(n), the next float up, the far
//! plane's widening), kept beside the ray as pbrt-v4 keeps `OffsetRayOrigin`.

use glam::Vec3;

/// A half-line `origin + t * direction`, `t >= 0`. The direction need not be unit length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Where the ray starts.
    pub origin: Vec3,
    /// Where it goes.
    pub direction: Vec3,
}

impl Ray {
    /// A ray from `origin` along `direction`.
    pub fn new(origin: Vec3, direction: Vec3) -> Self {
        crate::ray_path!();
        Ray { origin, direction }
    }

    /// The point at parameter `t`.
    pub fn at(&self, t: f32) -> Vec3 {
        crate::ray_path!();
        self.origin + t * self.direction
    }
}

/// Moves a hit point off its surface along the geometric normal `n` (unit, on the side the new
/// ray leaves from), so that a ray starting there cannot re-hit the same triangle.
///
/// Wächter & Binder, "A Fast and Robust Method for Avoiding Self-Intersection" (Ray Tracing Gems,
/// 2019): the offset is a fixed number of ulps of the point's own coordinates, so it scales with
/// the point's magnitude (a fixed epsilon is too small far from the origin and too large near it).
pub fn offset_ray_origin(p: Vec3, n: Vec3) -> Vec3 {
    crate::ray_path!();
    /// Below this magnitude ulps are tiny, so a small absolute offset is used instead.
    const ORIGIN: f32 = 1.0 / 32.0;
    /// The absolute offset near the origin, in scene units.
    const FLOAT_SCALE: f32 = 1.0 / 65536.0;
    /// The offset elsewhere, in ulps of the coordinate per unit of normal.
    const INT_SCALE: f32 = 256.0;

    let offset_axis = |p: f32, n: f32| -> f32 {
        if p.abs() < ORIGIN {
            return p + FLOAT_SCALE * n;
        }
        // Step the bit pattern: positive floats grow with their bits, negative ones shrink.
        let ulps = (INT_SCALE * n) as i32;
        let signed = if p < 0.0 { -ulps } else { ulps };
        f32::from_bits((p.to_bits() as i32).wrapping_add(signed) as u32)
    };
    Vec3::new(
        offset_axis(p.x, n.x),
        offset_axis(p.y, n.y),
        offset_axis(p.z, n.z),
    )
}

/// The naive comparison's fixed offset, in scene units: right at the origin, far too small at 1e5.
pub const NAIVE_EPSILON: f32 = 1e-4;

/// How far a secondary ray's origin is moved off the surface it leaves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum RayOffset {
    /// pbrt-v4's offset (Pharr, Jakob & Humphreys, §6.8.6): just past a bound on the hit
    /// point's rounding error, projected on the normal. Robust, and the tightest here.
    #[default]
    ErrorBound,
    /// Wächter & Binder's offset, a fixed 256 ulps of the point: robust, but many times
    /// further off the surface than it needs to be (chapter 6 measures it; the figures are in
    /// the performance notes).
    WaechterBinder,
    /// A fixed `NAIVE_EPSILON` along the normal, as most first ray tracers (and the tutorial) do.
    Naive,
}

impl RayOffset {
    /// Moves `p` off its surface to the side of the unit geometric normal `n`; `error`
    /// bounds the rounding error of each coordinate of `p` (used by `ErrorBound`).
    #[inline]
    pub fn apply(self, p: Vec3, n: Vec3, error: Vec3) -> Vec3 {
        crate::ray_path!();
        match self {
            RayOffset::WaechterBinder => offset_ray_origin(p, n),
            RayOffset::ErrorBound => offset_past_error(p, n, error),
            RayOffset::Naive => p + NAIVE_EPSILON * n,
        }
    }
}

// ANCHOR: offset_past_error
/// pbrt-v4's `OffsetRayOrigin`: move `p` along `n` by the error box's extent in that
/// direction, then one more float away on each axis so the rounding of the sum cannot undo it.
#[inline]
pub fn offset_past_error(p: Vec3, n: Vec3, error: Vec3) -> Vec3 {
    crate::ray_path!();
    let offset = n * n.abs().dot(error);
    let moved = p + offset;
    let away = |x: f32, o: f32| -> f32 {
        if o > 0.0 {
            next_up(x)
        } else if o < 0.0 {
            -next_up(-x)
        } else {
            x
        }
    };
    Vec3::new(
        away(moved.x, offset.x),
        away(moved.y, offset.y),
        away(moved.z, offset.z),
    )
}
// ANCHOR_END: offset_past_error

/// Higham's γ(n) = nε / (1 − nε): the relative error bound of n rounded f32 operations.
#[inline]
pub const fn gamma(n: u32) -> f32 {
    let e = n as f32 * f32::EPSILON * 0.5;
    e / (1.0 - e)
}

/// Slab distances are rounded; widening the far one by 2γ₃ (pbrt-v4, after Ize 2013) keeps a
/// triangle lying exactly on a box face, or a box the ray only touches, from being culled by a
/// rounding error.
pub const FAR_WIDENING: f32 = 1.0 + 2.0 * gamma(3);

/// The smallest f32 above `x` (finite `x`; the crate's Rust version predates `f32::next_up`).
#[inline]
pub fn next_up(x: f32) -> f32 {
    crate::ray_path!();
    if x == 0.0 {
        return f32::from_bits(1);
    }
    let bits = x.to_bits();
    f32::from_bits(if x > 0.0 { bits + 1 } else { bits - 1 })
}
