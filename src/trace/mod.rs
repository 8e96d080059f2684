//! Rays meeting geometry, and nothing about colour.
//!
//! - [`ray`]: a half-line.
//! - [`float`]: floating-point utilities for robust tests: γ(n), the next float up, widening.
//! - [`triangle`]: the watertight and Möller–Trumbore ray–triangle tests, and the hit record.
//! - [`bvh`]: the bounding volume hierarchy: node layout, binned SAH build, traversal.
//! - [`exact_shapes`]: the exact sphere and torus, traced as formulas.
//! - [`patches`]: the exact Bézier patches, traced directly: hull quadtrees and Newton.
//! - [`world`]: a mesh and what traces it (its hierarchy, or the exact surface behind it), built
//!   together so they can never disagree; `Geometry`, the `--geometry` choice.

pub mod bvh;
pub mod exact_shapes;
pub mod float;
pub mod patches;
pub mod ray;
pub mod triangle;
pub mod world;
