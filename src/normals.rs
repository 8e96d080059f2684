//! Face normals from the cross product, and the orientation they reveal (chapters 1 and 2).

use crate::bvh::Bvh;
use crate::mesh::Mesh;
use crate::ray::{offset_ray_origin, Ray};
use glam::Vec3;
use rayon::prelude::*;

/// The face normal of triangle (a, b, c): the cross product of the edges `b − a` and `c − a`.
/// Its length is twice the triangle's area; it points towards a viewer who sees a, b, c
/// counter-clockwise.
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    (b - a).cross(c - a)
}

/// The same cross product written out component by component, as the tutorial does.
pub fn face_normal_written_out(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let (ux, uy, uz) = (b.x - a.x, b.y - a.y, b.z - a.z);
    let (vx, vy, vz) = (c.x - a.x, c.y - a.y, c.z - a.z);
    Vec3::new(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
}

/// Unit face normals of every triangle. Meshes hold no zero-area triangles, so each exists;
/// a triangle too small for f32 still gets +y rather than NaN.
pub fn face_normals(mesh: &Mesh) -> Vec<Vec3> {
    (0..mesh.triangles.len())
        .map(|i| {
            let [a, b, c] = mesh.corners(i);
            face_normal(a, b, c).try_normalize().unwrap_or(Vec3::Y)
        })
        .collect()
}

/// How the orientation of faces was judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OrientationCheck {
    /// Against the exact surface normals at the triangle's corners.
    ExactNormals,
    /// A ray from the face along its normal crosses the mesh an odd number of times
    /// (for closed meshes).
    RayParity,
}

/// A small vector with no symmetry, added to parity rays' directions.
const PARITY_TILT: Vec3 = Vec3::new(0.0123, 0.0171, 0.0089);

/// The number of faces whose normal points into the object, and how that was decided.
pub fn inward_faces(mesh: &Mesh, bvh: &Bvh) -> (usize, OrientationCheck) {
    let normals = face_normals(mesh);
    if let Some(truth) = &mesh.true_normals {
        let inward = mesh
            .triangles
            .iter()
            .zip(&normals)
            .filter(|(t, n)| {
                let exact: Vec3 = t.iter().map(|&v| truth[v as usize]).sum();
                n.dot(exact) < 0.0
            })
            .count();
        return (inward, OrientationCheck::ExactNormals);
    }
    let inward = (0..mesh.triangles.len())
        .into_par_iter()
        .filter(|&i| {
            let [a, b, c] = mesh.corners(i);
            let n = normals[i];
            // Tilt off the normal by a generic small vector, so that a symmetric mesh's
            // ray does not run exactly through a shared edge (counted once per triangle).
            let direction = (n + PARITY_TILT).normalize();
            let ray = Ray::new(offset_ray_origin((a + b + c) / 3.0, n), direction);
            bvh.count_hits(&ray) % 2 == 1
        })
        .count();
    (inward, OrientationCheck::RayParity)
}
