//! Floating-point utilities for robust tracing, kept in one place as pbrt-v4 keeps its own:
//! the error bound of n rounded operations, the next float up, and the slab test's widening.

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
