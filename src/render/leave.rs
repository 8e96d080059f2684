//! Where secondary rays leave a surface (chapter 6): far enough off that they do not hit it
//! again, bent so that interpolated normals do not send them into it, and, for shadow rays,
//! from Hanika's point above a coarse smooth mesh's facets.

use crate::trace::float::next_up;
use crate::trace::ray::offset_ray_origin;
use glam::Vec3;

/// Where shadow rays from a mesh hit start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Terminator {
    /// At the flat hit: coarse smooth meshes get a jagged shadow terminator.
    #[default]
    Flat,
    /// At Hanika's point, lifted towards the smooth surface (Ray Tracing Gems II, 2021).
    Hanika,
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
    /// Wächter & Binder's offset, a fixed 256 ulps of the point: robust, but 20 to 30 times
    /// further off the surface than it needs to be (2 units at 1e5).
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

// ANCHOR: reflect
/// The mirror direction of `d` about the unit normal `n` (`d` need not be unit).
#[inline]
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    crate::ray_path!();
    d - 2.0 * d.dot(n) * n
}
// ANCHOR_END: reflect

/// The smallest cosine a bent reflection keeps with the geometric surface: just above it.
pub const BENT_MIN_COS: f32 = 1e-3;

// ANCHOR: bend_above
/// A reflected unit direction `r` that points below the geometric surface (unit normal `n_g`,
/// on the side the ray came from), bent back to graze just above it; others unchanged.
/// Bending rather than mirroring keeps the reflection continuous with neighbouring pixels
/// (the adaptation Iray makes; Keller et al., "The Iray Light Transport Simulation and
/// Rendering System", 2017).
#[inline]
pub fn bend_above(r: Vec3, n_g: Vec3) -> Vec3 {
    crate::ray_path!();
    let cos = r.dot(n_g);
    if clears_the_bend(cos) {
        return r;
    }
    (r + (BENT_MIN_COS - cos) * n_g)
        .try_normalize()
        .unwrap_or(n_g)
}
// ANCHOR_END: bend_above

/// Whether `bend_above` keeps a reflection with cosine `cos` to the geometric normal as it is
/// (`PathLog::grazing` counts the others).
#[inline]
pub(super) fn clears_the_bend(cos: f32) -> bool {
    crate::ray_path!();
    cos >= BENT_MIN_COS
}

// ANCHOR: terminator_point
/// Hanika's shading point for shadow rays ("Hacking the Shadow Terminator", Ray Tracing Gems
/// II, 2021): the flat hit `p` (barycentrics `bary` of corners `corners`) lifted towards the
/// smooth surface the corner normals describe. Each corner's tangent plane lifts `p` if `p`
/// lies below it; the lifts are blended by the barycentrics. Convex regions move outwards, so
/// shadow rays leave from above the neighbouring facets instead of through them.
#[inline]
pub fn terminator_point(p: Vec3, bary: [f32; 3], corners: [Vec3; 3], normals: [Vec3; 3]) -> Vec3 {
    crate::ray_path!();
    (0..3).fold(p, |lifted, k| {
        let below = (p - corners[k]).dot(normals[k]).min(0.0);
        lifted - bary[k] * below * normals[k]
    })
}
// ANCHOR_END: terminator_point
