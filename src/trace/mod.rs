//! Rays meeting geometry, and nothing about colour.
//!
//! - [`ray`]: a half-line, where secondary rays start (the offsets), and the floating-point
//!   bounds robust tests rest on: γ(n), the next float up, the slab test's widening.
//! - [`triangle`]: the watertight and Möller–Trumbore ray–triangle tests, and the hit record.
//! - [`bvh`]: the bounding volume hierarchy: node layout, binned SAH build, traversal.
//! - [`exact_shapes`]: the exact sphere and torus, traced as formulas.
//! - [`patches`]: the exact Bézier patches, traced directly: hull quadtrees and Newton.
//! - [`props`]: the spheres and the ground around the mesh, as shapes.
//! - [`world`]: a mesh and what traces it (its hierarchy, or the exact surface behind it), built
//!   together so they can never disagree, among the props; one `WorldHit` per ray; `TracedAs`,
//!   the `--geometry` choice.

pub mod bvh;
pub mod exact_shapes;
pub mod patches;
pub mod props;
pub mod ray;
pub mod triangle;
pub mod world;
