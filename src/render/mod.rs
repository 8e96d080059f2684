//! From a camera ray to a pixel's colour.
//!
//! - [`camera`]: the pinhole camera and its film: the pixel loop, one writer per pixel.
//! - [`scene`]: what a render needs: the world, camera, lights, props, material, normals.
//! - [`integrator`]: the radiance along a ray: nearest hit, direct light, mirror recursion.
//! - [`surface_point`]: a hit made a surface point with two normals, and where rays leave it.
//! - [`material`]: Phong's model with a mirror reflectance, and the mirror's direction.
//! - [`props`]: the sphere props, the checkered ground, the sky.

pub mod camera;
pub mod integrator;
pub mod material;
pub mod props;
pub mod scene;
pub mod surface_point;
