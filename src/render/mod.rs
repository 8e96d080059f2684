//! From a camera ray to a pixel's colour.
//!
//! - [`camera`]: the pinhole camera: rays through the image, points projected into it.
//! - [`film`]: the framebuffer, sRGB, and the pixel and tile loops, one writer per pixel.
//! - [`scene`]: what a render needs: the world, camera, lights, props, material, normals.
//! - [`settings`]: the integrator's settings: depth, offsets, bending, where shadow rays start,
//!   the oracles.
//! - [`integrator`]: the radiance along a ray: nearest hit, direct light, mirror recursion.
//! - [`tile`]: camera rays traced as 4 × 4 packets through the same steps, bit for bit.
//! - [`shadow`]: shadow rays and direct light: where they start (Hanika's point), what blocks
//!   them.
//! - [`surface_point`]: a hit made a surface point with two normals (geometric and shading).
//! - [`material`]: Phong's model with a mirror reflectance, the mirror's direction and its
//!   bend, and the formulas an exercise may hand in.
//! - [`looks`]: how the props look: the spheres' materials, the checkered ground, the sky.

pub mod camera;
pub mod film;
pub mod integrator;
pub mod looks;
pub mod material;
pub mod scene;
pub mod settings;
pub mod shadow;
pub mod surface_point;
pub mod tile;
