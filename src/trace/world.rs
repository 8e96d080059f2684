//! The world a ray meets: a mesh and what traces it, built together in one step and never
//! changed apart, so that a hit always names the mesh's own triangle or patch, and the props
//! around it (spheres for the mirror to show, the ground it stands on). What traces the mesh is
//! the `--geometry` choice: its triangles under a BVH, or the exact surface behind it (Bézier
//! patches or a formula), for which the mesh only frames the scene (chapter 10). Every ray gets
//! one answer, a `WorldHit`, whatever it met.

use crate::error::{Error, Result};
use crate::geometry::curved::{Curving, DEFAULT_ALPHA};
use crate::geometry::mesh::Mesh;
use crate::geometry::surface::Surface;
use crate::trace::bvh::Bvh;
use crate::trace::exact_shapes::{self, ShapeHit};
use crate::trace::patches::{ExactPatches, PatchHit};
use crate::trace::props::Props;
use crate::trace::ray::Ray;
use crate::trace::triangle::TriangleHit;

/// What a mesh is traced as: `--geometry` on every chapter that renders a mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum TracedAs {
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

impl TracedAs {
    /// The curved patch each triangle becomes, for phong and pn.
    pub fn curving(self) -> Option<Curving> {
        crate::ray_path!();
        match self {
            TracedAs::Phong => Some(Curving::Phong {
                alpha: DEFAULT_ALPHA,
            }),
            TracedAs::Pn => Some(Curving::PnTriangles),
            TracedAs::Mesh | TracedAs::Exact => None,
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
    Triangle(TriangleHit),
    /// A Bézier patch.
    Patch(PatchHit),
    /// The exact sphere or torus.
    Shape(ShapeHit),
    /// Prop sphere number `index`, at `t`.
    Sphere {
        /// Which of the props' spheres.
        index: usize,
        /// Ray parameter of the hit.
        t: f32,
    },
    /// The ground, at `t`.
    Ground {
        /// Ray parameter of the hit.
        t: f32,
    },
}

impl WorldHit {
    /// Ray parameter of the hit.
    pub fn t(&self) -> f32 {
        crate::ray_path!();
        match self {
            WorldHit::Triangle(h) => h.t,
            WorldHit::Patch(h) => h.t as f32,
            WorldHit::Shape(h) => h.t as f32,
            WorldHit::Sphere { t, .. } | WorldHit::Ground { t } => *t,
        }
    }

    /// Whether `self` and `other` lie on the same triangle, sphere or ground, wherever on it
    /// (hits on the exact surface never share a packet: only triangles are walked so).
    pub fn same_primitive(&self, other: &WorldHit) -> bool {
        crate::ray_path!();
        match (self, other) {
            (WorldHit::Triangle(a), WorldHit::Triangle(b)) => a.triangle == b.triangle,
            (WorldHit::Sphere { index: i, .. }, WorldHit::Sphere { index: j, .. }) => i == j,
            (WorldHit::Ground { .. }, WorldHit::Ground { .. }) => true,
            _ => false,
        }
    }

    /// Whether the hit is on the mesh's surface (a triangle, patch or exact shape), not a prop.
    pub fn on_mesh(&self) -> bool {
        crate::ray_path!();
        !matches!(self, WorldHit::Sphere { .. } | WorldHit::Ground { .. })
    }
}

/// What a ray may not meet again, for chapter 6's oracle (`World::intersect`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Exclude {
    /// A triangle never hit, or the patch hit only beyond `t_min` (`World::intersect_mesh`).
    pub mesh: Option<u32>,
    /// A prop sphere never hit.
    pub sphere: Option<usize>,
}

/// A mesh with what traces it. To change the mesh, build a new world from it.
#[derive(Debug, Clone)]
pub struct World {
    mesh: Mesh,
    tracer: Tracer,
    /// The diagonal of the mesh's bounds, kept for what secondary rays ask per ray.
    size: f32,
    /// The spheres and the ground around the mesh.
    props: Props,
}

impl World {
    /// Builds the hierarchy over `mesh` and keeps both.
    pub fn new(mesh: Mesh) -> World {
        crate::ray_path!();
        let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
        World::with_hierarchy(mesh, bvh)
    }

    /// `mesh` traced through `bvh`, its hierarchy built already (`Bvh::build` on it).
    pub fn with_hierarchy(mesh: Mesh, bvh: Bvh) -> World {
        crate::ray_path!();
        World::with(mesh, Tracer::Triangles(bvh))
    }

    /// `mesh` traced by `tracer`.
    fn with(mesh: Mesh, tracer: Tracer) -> World {
        let size = mesh.bounds().extent().length();
        let props = Props::default();
        World {
            mesh,
            tracer,
            size,
            props,
        }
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

    /// The mesh and the props, giving up what traced the mesh.
    pub fn into_parts(self) -> (Mesh, Props) {
        crate::ray_path!();
        (self.mesh, self.props)
    }

    /// The same world among `props`. Crate-only, as `props_mut`: a sphere needs its material.
    pub(crate) fn with_props(self, props: Props) -> World {
        crate::ray_path!();
        World { props, ..self }
    }

    /// The mesh and the props: all a hit's surface point is read from.
    pub fn mesh_and_props(&self) -> (&Mesh, &Props) {
        crate::ray_path!();
        (&self.mesh, &self.props)
    }

    /// The spheres and the ground.
    pub fn props(&self) -> &Props {
        crate::ray_path!();
        &self.props
    }

    /// The spheres and the ground, to change. Crate-only: every sphere needs a material from
    /// the scene, so outside the crate a sphere is added by `Scene::add_sphere`.
    pub(crate) fn props_mut(&mut self) -> &mut Props {
        crate::ray_path!();
        &mut self.props
    }

    /// The nearest thing `ray` meets with `t_min < t < t_max`: the mesh (as `intersect_mesh`,
    /// `exclude.mesh` excluded), or a prop in front of it (never `exclude.sphere`).
    pub fn intersect(
        &self,
        ray: &Ray,
        t_min: f32,
        t_max: f32,
        exclude: Exclude,
    ) -> Option<WorldHit> {
        crate::ray_path!();
        let hit = self.intersect_mesh(ray, t_min, t_max, exclude.mesh);
        self.nearer_props(ray, hit, t_max, exclude.sphere)
    }

    /// `intersect` for `G` rows of four rays from the camera, the mesh's hits found in one
    /// packet walk; `None` when the mesh is not traced as triangles.
    pub fn intersect_rows<const G: usize>(
        &self,
        rows: &[[Ray; 4]; G],
    ) -> Option<[[Option<WorldHit>; 4]; G]> {
        crate::ray_path!();
        let hits = self.bvh()?.intersect_rows(rows, f32::INFINITY);
        let mut out = [[None; 4]; G];
        for ((out, hits), rays) in out.iter_mut().zip(&hits).zip(rows) {
            for ((out, hit), ray) in out.iter_mut().zip(hits).zip(rays) {
                *out = self.nearer_props(ray, hit.map(WorldHit::Triangle), f32::INFINITY, None);
            }
        }
        Some(out)
    }

    /// `hit`, or the prop `ray` meets in front of it (before `t_max`; never sphere `skip`).
    /// The mesh wins a tie with the ground: the teapot stands on it.
    pub fn nearer_props(
        &self,
        ray: &Ray,
        hit: Option<WorldHit>,
        t_max: f32,
        skip: Option<usize>,
    ) -> Option<WorldHit> {
        crate::ray_path!();
        let mut best = hit;
        let limit = |best: &Option<WorldHit>| best.map_or(t_max, |b| b.t());
        for (index, sphere) in self.props.spheres.iter().enumerate() {
            if skip == Some(index) {
                continue;
            }
            if let Some(t) = sphere.intersect(ray, limit(&best)) {
                best = Some(WorldHit::Sphere { index, t });
            }
        }
        if let Some(t) = self
            .props
            .ground
            .and_then(|g| g.intersect(ray, limit(&best)))
        {
            best = Some(WorldHit::Ground { t });
        }
        best
    }

    /// Whether the ground or a prop sphere (never sphere `skip`) blocks `ray` before `distance`.
    pub fn props_block(&self, ray: &Ray, distance: f32, skip: Option<usize>) -> bool {
        crate::ray_path!();
        let ground = self
            .props
            .ground
            .is_some_and(|g| ray.origin.y > g.height && g.intersect(ray, distance).is_some());
        ground
            || self
                .props
                .spheres
                .iter()
                .enumerate()
                .any(|(i, s)| skip != Some(i) && s.intersect(ray, distance).is_some())
    }

    /// Whether anything blocks `ray` with `t_min < t < t_max`: a prop, or the mesh (as
    /// `occluded_mesh`).
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32, exclude: Exclude) -> bool {
        crate::ray_path!();
        self.props_block(ray, t_max, exclude.sphere)
            || self.occluded_mesh(ray, t_min, t_max, exclude.mesh)
    }

    /// The nearest hit on the mesh's surface alone (the props left out: what the figures
    /// measure), with `t_min < t < t_max`. Triangles ignore `t_min` (their hits are
    /// trusted from zero: the offset keeps secondary rays off their own face). `exclude` is
    /// what the ray leaves, for chapter 6's oracle: a triangle's index is never hit; a patch's
    /// index is hit only beyond `t_min`, and then every other patch from zero.
    pub fn intersect_mesh(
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

    /// Whether the mesh blocks `ray` with `t_min < t < t_max` (`exclude` as in
    /// `intersect_mesh`).
    pub fn occluded_mesh(&self, ray: &Ray, t_min: f32, t_max: f32, exclude: Option<u32>) -> bool {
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
