//! The flaw smooth shading leaves behind (chapter 10): the outline. Which pixels' centre rays
//! meet the object, for a mesh or for the exact surface, and how many pixels two such masks
//! disagree on, absolute and per 1000 object pixels of the reference.

use crate::render::camera::par_pixels;
use crate::render::camera::Camera;
use crate::trace::bvh::Bvh;
use crate::trace::patches::ExactPatches;
use crate::trace::world::World;

/// Per pixel, whether the ray through its centre meets the object.
pub type Mask = Vec<bool>;

/// The mask of a triangle mesh's hierarchy, seen by `camera` at `width × height`.
pub fn mesh_mask(bvh: &Bvh, camera: &Camera, width: u32, height: u32) -> Mask {
    par_pixels(width, height, "mesh mask", |x, y| {
        let ray = camera.ray(x as f32 + 0.5, y as f32 + 0.5, width, height);
        bvh.intersect(&ray, f32::INFINITY).is_some()
    })
}

/// The mask of whatever `world` traces (triangles or the exact surface), seen by `camera`.
pub fn world_mask(world: &World, camera: &Camera, width: u32, height: u32) -> Mask {
    par_pixels(width, height, "mask", |x, y| {
        let ray = camera.ray(x as f32 + 0.5, y as f32 + 0.5, width, height);
        world
            .intersect_mesh(&ray, 0.0, f32::INFINITY, None)
            .is_some()
    })
}

/// The mask of the exact patches, seen by `camera` at `width × height`.
pub fn exact_mask(exact: &ExactPatches, camera: &Camera, width: u32, height: u32) -> Mask {
    par_pixels(width, height, "exact mask", |x, y| {
        let ray = camera.ray(x as f32 + 0.5, y as f32 + 0.5, width, height);
        exact.intersect(&ray, 0.0, f64::INFINITY).is_some()
    })
}

/// How a mask's outline differs from a reference's.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Silhouette {
    /// Pixels the reference's object covers.
    pub object_pixels: usize,
    /// Pixels where the two masks disagree (hit against miss).
    pub silhouette_pixels: usize,
    /// `silhouette_pixels` per 1000 object pixels.
    pub silhouette_per_mille: f64,
}

/// The disagreement of `mask` with `reference` (masks of the same size).
pub fn silhouette_error(reference: &[bool], mask: &[bool]) -> Silhouette {
    let object_pixels = reference.iter().filter(|&&r| r).count();
    let silhouette_pixels = reference.iter().zip(mask).filter(|(r, m)| r != m).count();
    Silhouette {
        object_pixels,
        silhouette_pixels,
        silhouette_per_mille: 1e3 * silhouette_pixels as f64 / object_pixels.max(1) as f64,
    }
}
