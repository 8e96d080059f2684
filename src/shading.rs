//! From a hit to a surface point with two normals: the geometric normal (the face's cross
//! product) and the shading normal (flat: the same; smooth: interpolated from the corners).

use crate::barycentric::{article_blend, article_uv};
use crate::bvh::MeshHit;
use crate::mesh::Mesh;
use crate::normals::face_normal;
use crate::ray::Ray;
use glam::Vec3;

/// Where the shading normal comes from.
#[derive(Debug, Clone, Copy, Default)]
pub enum Normals<'a> {
    /// One normal per triangle (chapter 2).
    #[default]
    Flat,
    /// Blended from per-corner normals `corner[triangle][k]` with the hit's barycentrics.
    Interpolated(&'a [[Vec3; 3]]),
    /// Blended from the same corner normals with the tutorial's u/v (chapter 4).
    ArticleUv(&'a [[Vec3; 3]]),
    /// The exact surface's normal at the hit, where the mesh knows its surface: the
    /// reference chapter 7 measures images against.
    Exact,
}

/// The unit shading normal at a point of triangle `tri`, on the side its face normal points to.
/// `bary` are the hit's barycentrics; `position` is used by the tutorial's method.
pub fn shading_normal(
    mesh: &Mesh,
    tri: usize,
    bary: [f32; 3],
    position: Vec3,
    normals: Normals,
) -> Vec3 {
    let [a, b, c] = mesh.corners(tri);
    let geometric = face_normal(a, b, c).try_normalize().unwrap_or(Vec3::Y);
    let blend = match normals {
        Normals::Flat => return geometric,
        Normals::Interpolated(corners) => {
            let [na, nb, nc] = corners[tri];
            na * bary[0] + nb * bary[1] + nc * bary[2]
        }
        Normals::ArticleUv(corners) => {
            let [na, nb, nc] = corners[tri];
            article_blend(&article_uv(position, a, b, c), na, nb, nc)
        }
        Normals::Exact => mesh
            .surface
            .normal_at(tri, bary, position)
            .unwrap_or(geometric),
    };
    // A zero-length blend (opposite corner normals) has no direction: use the face's.
    blend.try_normalize().unwrap_or(geometric)
}

/// A shaded point of a mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// Where the ray met the surface.
    pub position: Vec3,
    /// Unit face normal, turned to the side the ray came from.
    pub geometric_normal: Vec3,
    /// Unit normal used for lighting, on the same side as `geometric_normal`.
    pub shading_normal: Vec3,
    /// The triangle hit.
    pub triangle: u32,
    /// The hit's barycentrics (weights of the triangle's corners 0, 1, 2).
    pub barycentric: [f32; 3],
    /// Whether the ray hit the side the face normal points to.
    pub front_face: bool,
    /// A bound on the rounding error of each coordinate of `position` (pbrt-v4's, §6.8).
    pub position_error: Vec3,
}

/// Higham's γ(n) = nε / (1 − nε): the relative error bound of n rounded f32 operations.
pub fn gamma(n: u32) -> f32 {
    let e = n as f32 * f32::EPSILON * 0.5;
    e / (1.0 - e)
}

/// Builds the surface point for `hit`, seen along `ray`.
pub fn surface_point(mesh: &Mesh, hit: &MeshHit, ray: &Ray, normals: Normals) -> SurfacePoint {
    let tri = hit.triangle as usize;
    let [a, b, c] = mesh.corners(tri);
    let bary = [hit.hit.b0, hit.hit.b1, hit.hit.b2];
    // The hit point from the barycentrics: exact on the triangle's plane, unlike origin + t·d.
    let position = a * bary[0] + b * bary[1] + c * bary[2];
    let geometric = face_normal(a, b, c).try_normalize().unwrap_or(Vec3::Y);
    let shading = shading_normal(mesh, tri, bary, position, normals);
    // Two-sided: both normals face the viewer's side of the triangle.
    let front_face = geometric.dot(ray.direction) < 0.0;
    let side = if front_face { 1.0 } else { -1.0 };
    SurfacePoint {
        position,
        geometric_normal: geometric * side,
        shading_normal: shading * side,
        triangle: hit.triangle,
        barycentric: bary,
        front_face,
        // b0·a + b1·b + b2·c in f32: seven roundings per coordinate.
        position_error: gamma(7)
            * ((bary[0] * a).abs() + (bary[1] * b).abs() + (bary[2] * c).abs()),
    }
}
