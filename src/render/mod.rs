//! From a camera ray to a pixel's colour.
//!
//! - [`camera`]: the pinhole camera (rays through the image, points projected into it) and its
//!   film: the framebuffer, sRGB, and the pixel and tile loops (`render`), one writer per pixel.
//! - [`scene`]: what a render needs: the world, camera, lights, props, material, normals.
//! - [`settings`]: the integrator's settings: depth, offsets, bending, where shadow rays start,
//!   the oracles.
//! - [`integrator`]: the radiance along a camera ray, step by step: nearest hit, surface
//!   point, direct light and its shadow rays (where they start: Hanika's point), the mirror;
//!   ray by ray or as a tile of packets, bit for bit the same.
//! - [`path_log`]: what chapter 6 counts of a path's secondary rays, and the acne oracle.
//! - [`surface_point`]: a hit made a surface point with two normals (geometric and shading),
//!   and what a ray shows there (`Seen`).
//! - [`material`]: Phong's model with a mirror reflectance, the mirror's direction and its
//!   bend, and the formulas an exercise may hand in.
//! - [`looks`]: how the props look: the spheres' materials, the checkered ground, the sky.

pub mod camera;
pub mod integrator;
pub mod looks;
pub mod material;
pub mod path_log;
pub mod scene;
pub mod settings;
pub mod surface_point;
