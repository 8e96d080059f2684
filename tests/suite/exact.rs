//! The exact surface traced directly: hits lie on the patches, are the nearest roots, and the
//! outline agrees with a very fine mesh's. One part a file:
//!
//! - `teapot.rs`: the exact teapot's hits (on the patches, the nearest root, at the poles, for
//!   aimed and grazing rays, in chapter 6's mirror) and its size;
//! - `convergence.rs`: meshes converging to the exact surface (outline, position error,
//!   chapter 10's table), and the measures themselves;
//! - `sphere_and_torus.rs`: the exact sphere and torus, traced as formulas.
//!
//! What they share is here: how fast an outline's error shrinks.

mod convergence;
mod sphere_and_torus;
mod teapot;

/// How much halving a mesh's edge shrinks its outline's error: a chord's distance from its
/// curve is quadratic in its length, so 4×. Measured: 3.79 and 3.92 for the teapot (n = 4 → 8
/// → 16 at 320 × 240), 3.77 and 3.94 for the sphere; the torus's first step is 5.44 (at n = 4
/// its tube's cross-section is a square, whose outline is off more than quadratically), 3.89
/// the next. The range holds them all with pixel counts' quantisation around them.
const CHORD_HALVING: std::ops::Range<f64> = 3.0..5.5;
