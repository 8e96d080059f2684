//! The world a ray meets: a mesh and its hierarchy, built together in one step and never
//! changed apart, so that a hit's triangle index always names the mesh's triangle; and the
//! orientation check that needs both (chapter 1).

use crate::geometry::mesh::Mesh;
use crate::geometry::normals::face_normals;
use crate::trace::bvh::Bvh;
use crate::trace::ray::{offset_ray_origin, Ray};
use glam::Vec3;
use rayon::prelude::*;

/// A mesh with its hierarchy. To change the mesh, build a new world from it.
#[derive(Debug, Clone)]
pub struct World {
    mesh: Mesh,
    bvh: Bvh,
}

impl World {
    /// Builds the hierarchy over `mesh` and keeps both.
    pub fn new(mesh: Mesh) -> World {
        let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
        World { mesh, bvh }
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    /// Its hierarchy.
    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    /// The mesh, giving up the hierarchy.
    pub fn into_mesh(self) -> Mesh {
        self.mesh
    }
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
pub fn inward_faces(world: &World) -> (usize, OrientationCheck) {
    let (mesh, bvh) = (world.mesh(), world.bvh());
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
