//! Rays meeting geometry, and nothing about colour.
//!
//! - [`ray`]: a half-line.
//! - [`triangle`]: the watertight and Möller–Trumbore ray–triangle tests, and the hit record.
//! - [`bvh`]: the bounding volume hierarchy: node layout, binned SAH build, traversal.
//! - [`world`]: a mesh and its hierarchy, built together so they can never disagree.

pub mod bvh;
pub mod ray;
pub mod triangle;
pub mod world;
