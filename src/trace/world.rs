//! The world a ray meets: a mesh and what traces it, built together in one step and never
//! changed apart, so that a hit always names the mesh's own triangle or patch. What traces it is
//! the `--geometry` choice: the mesh's triangles under a BVH, or the exact surface behind the
//! mesh (Bézier patches or a formula), for which the mesh only frames the scene (chapter 10).
//! Here too is the orientation check that needs a mesh and its hierarchy (chapter 1).

use crate::error::{Error, Result};
use crate::geometry::curved::{Curving, DEFAULT_ALPHA};
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::face_normals;
use crate::geometry::surface::Surface;
use crate::trace::bvh::Bvh;
use crate::trace::exact_shapes::{self, ShapeHit};
use crate::trace::patches::{ExactPatches, PatchHit};
use crate::trace::ray::{offset_ray_origin, Ray};
use crate::trace::triangle::Hit;
use glam::Vec3;
use rayon::prelude::*;

/// What a mesh is traced as: `--geometry` on every chapter that renders a mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Geometry {
    /// Its triangles as they are.
    #[default]
    Mesh,
    /// Each triangle refined and curved by Phong tessellation (`geometry::curved`).
    Phong,
    /// Each triangle refined and curved as a PN triangle (`geometry::curved`).
    Pn,
    /// The exact surface the mesh approximates, traced directly (teapot, sphere, torus).
    Exact,
}

impl Geometry {
    /// The curved patch each triangle becomes, for phong and pn.
    pub fn curving(self) -> Option<Curving> {
        crate::ray_path!();
        match self {
            Geometry::Phong => Some(Curving::Phong {
                alpha: DEFAULT_ALPHA,
            }),
            Geometry::Pn => Some(Curving::PnTriangles),
            Geometry::Mesh | Geometry::Exact => None,
        }
    }
}

/// What traces the world's rays.
#[derive(Debug, Clone)]
enum Tracer {
    /// The mesh's triangles under a BVH.
    Triangles(Bvh),
    /// The teapot's Bézier patches.
    Patches(ExactPatches),
    /// A sphere or torus, as a formula: the numbers are the mesh's surface.
    Shape,
}

/// Where a ray meets the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum WorldHit {
    /// A mesh triangle.
    Triangle(Hit),
    /// A Bézier patch.
    Patch(PatchHit),
    /// The exact sphere or torus.
    Shape(ShapeHit),
}

impl WorldHit {
    /// Ray parameter of the hit.
    pub fn t(&self) -> f32 {
        crate::ray_path!();
        match self {
            WorldHit::Triangle(h) => h.t,
            WorldHit::Patch(h) => h.t as f32,
            WorldHit::Shape(h) => h.t as f32,
        }
    }
}

/// A mesh with what traces it. To change the mesh, build a new world from it.
#[derive(Debug, Clone)]
pub struct World {
    mesh: Mesh,
    tracer: Tracer,
    /// The diagonal of the mesh's bounds, kept for what secondary rays ask per ray.
    size: f32,
}

impl World {
    /// Builds the hierarchy over `mesh` and keeps both.
    pub fn new(mesh: Mesh) -> World {
        crate::ray_path!();
        let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
        World::with(mesh, Tracer::Triangles(bvh))
    }

    /// `mesh` traced by `tracer`.
    fn with(mesh: Mesh, tracer: Tracer) -> World {
        let size = mesh.bounds().extent().length();
        World { mesh, tracer, size }
    }

    /// The exact surface behind `mesh`, traced directly; the mesh is kept to frame the scene.
    /// A mesh without one (an OBJ file, the cube) is an error.
    pub fn exact(mesh: Mesh) -> Result<World> {
        crate::ray_path!();
        let tracer = match &mesh.surface {
            Surface::Patches { patches, .. } => Tracer::Patches(ExactPatches::new(patches.clone())),
            Surface::Sphere { .. } | Surface::Torus { .. } => Tracer::Shape,
            Surface::Unknown => {
                return Err(Error::new(format!(
                    "--geometry exact: mesh '{}' has no exact surface (only teapot, sphere, \
                     icosphere and torus do)",
                    mesh.name
                )))
            }
        };
        Ok(World::with(mesh, tracer))
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        crate::ray_path!();
        &self.mesh
    }

    /// The diagonal of the mesh's bounds: the object's size.
    pub fn size(&self) -> f32 {
        crate::ray_path!();
        self.size
    }

    /// Its hierarchy, when the triangles are traced.
    pub fn bvh(&self) -> Option<&Bvh> {
        crate::ray_path!();
        match &self.tracer {
            Tracer::Triangles(bvh) => Some(bvh),
            _ => None,
        }
    }

    /// The exact patches, when they are traced.
    pub fn patches(&self) -> Option<&ExactPatches> {
        crate::ray_path!();
        match &self.tracer {
            Tracer::Patches(p) => Some(p),
            _ => None,
        }
    }

    /// Whether the exact surface is traced rather than triangles.
    pub fn is_exact(&self) -> bool {
        crate::ray_path!();
        self.bvh().is_none()
    }

    /// The mesh, giving up what traced it.
    pub fn into_mesh(self) -> Mesh {
        crate::ray_path!();
        self.mesh
    }

    /// The nearest hit with `t_min < t < t_max`. Triangles ignore `t_min` (their hits are
    /// trusted from zero: the offset keeps secondary rays off their own face). `exclude` is
    /// what the ray leaves, for chapter 6's oracle: a triangle's index is never hit; a patch's
    /// index is hit only beyond `t_min`, and then every other patch from zero.
    pub fn intersect(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        exclude: Option<u32>,
    ) -> Option<WorldHit> {
        crate::ray_path!();
        match &self.tracer {
            Tracer::Triangles(bvh) => match exclude {
                Some(t) => bvh.intersect_excluding(ray, t_max, t),
                None => bvh.intersect(ray, t_max),
            }
            .map(WorldHit::Triangle),
            Tracer::Patches(p) => match exclude {
                Some(own) => {
                    p.intersect_excluding(ray, 0.0, t_max as f64, Some((own, t_min as f64)))
                }
                None => p.intersect(ray, t_min as f64, t_max as f64),
            }
            .map(WorldHit::Patch),
            Tracer::Shape => {
                exact_shapes::intersect(&self.mesh.surface, ray, t_min as f64, t_max as f64)
                    .map(WorldHit::Shape)
            }
        }
    }

    /// Whether anything blocks `ray` with `t_min < t < t_max` (`exclude` as in `intersect`).
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32, exclude: Option<u32>) -> bool {
        crate::ray_path!();
        match &self.tracer {
            Tracer::Triangles(bvh) => match exclude {
                Some(t) => bvh.occluded_excluding(ray, t_max, t),
                None => bvh.occluded(ray, t_max),
            },
            Tracer::Patches(p) => match exclude {
                Some(own) => p
                    .intersect_excluding(ray, 0.0, t_max as f64, Some((own, t_min as f64)))
                    .is_some(),
                None => p.occluded(ray, t_min as f64, t_max as f64),
            },
            Tracer::Shape => {
                exact_shapes::intersect(&self.mesh.surface, ray, t_min as f64, t_max as f64)
                    .is_some()
            }
        }
    }

    /// Bytes the tracer holds beyond the mesh: the BVH's nodes, or the patches' quadtrees.
    pub fn tracer_bytes(&self) -> usize {
        crate::ray_path!();
        match &self.tracer {
            Tracer::Triangles(bvh) => bvh.memory_bytes(),
            Tracer::Patches(p) => p.memory_bytes(),
            // The formula's numbers are the mesh's surface: nothing beyond it.
            Tracer::Shape => 0,
        }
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
    crate::ray_path!();
    let mesh = world.mesh();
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
    // An exact world keeps no hierarchy over its mesh: build one for the parity rays.
    let built;
    let bvh = match world.bvh() {
        Some(bvh) => bvh,
        None => {
            built = Bvh::build(&mesh.positions, &mesh.triangles);
            &built
        }
    };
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
