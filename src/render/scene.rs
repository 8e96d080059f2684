//! A scene: the world (one mesh and its hierarchy) on a ground plane among props, under point
//! lights, seen by a camera; its material, its shading normals, and the integrator's settings.
//! How a ray's radiance is found is the integrator's (`render::integrator`).

use crate::error::Result;
use crate::geometry::bounds::Bounds;
use crate::geometry::curved;
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::Weighting;
use crate::render::camera::Camera;
use crate::render::looks::{Checker, PropLooks};
use crate::render::material::{Formulas, Phong};
use crate::render::settings::PathSettings;
use crate::render::surface_point::{world_point, Interpolation, ShadingNormals, SurfacePoint};
use crate::trace::bvh::Bvh;
use crate::trace::props::{Ground, Props, Sphere};
use crate::trace::ray::Ray;
use crate::trace::world::{TracedAs, World, WorldHit};
use glam::Vec3;
use std::sync::Arc;

/// A point light (no falloff, as in the tutorial).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    /// Where it is.
    pub position: Vec3,
    /// Its colour and strength (linear RGB).
    pub intensity: Vec3,
}

/// How a mesh hit becomes a colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Shader {
    /// Chapter 1: the face normal as a colour, `(n + 1) / 2`, unlit.
    FaceNormalColor,
    /// Phong lighting with hard shadows.
    #[default]
    Phong,
}

/// Everything a render needs.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The mesh and its hierarchy.
    pub world: World,
    /// Where the mesh's shading normals come from.
    pub normals: ShadingNormals,
    /// The mesh's material.
    pub material: Phong,
    /// How mesh hits are coloured.
    pub shader: Shader,
    /// The camera.
    pub camera: Camera,
    /// Lights (each casts hard shadows).
    pub lights: Vec<Light>,
    /// How the world's spheres and ground look.
    pub looks: PropLooks,
    /// How paths are followed: depth, offsets, the terminator fix.
    pub integrator: PathSettings,
    /// Phong's light and the mirror's direction (an exercise's picture hands in its own).
    pub formulas: Formulas,
}

/// Vertical field of view of the standard camera, in degrees.
const FOV_DEG: f32 = 35.0;

impl Scene {
    /// The chapters' standard scene: the mesh, flat-shaded in its own colour (the teapot's
    /// glazed red unless its file gave one), on a checkered ground, framed by a camera in
    /// front, slightly right and above, a key light up-left and a dimmer fill light right.
    pub fn standard(mesh: Mesh) -> Scene {
        crate::ray_path!();
        Scene::standard_around(World::new(mesh))
    }

    /// `standard` for a world made already (its mesh, and the hierarchy the mesh is traced by).
    fn standard_around(world: World) -> Scene {
        crate::ray_path!();
        let mesh = world.mesh();
        let bounds = mesh.framing_bounds();
        let (center, radius) = (bounds.center(), (bounds.extent().length() * 0.5).max(1e-6));
        let material = Phong {
            color: mesh.color.unwrap_or(Phong::GLAZED.color),
            ..Phong::GLAZED
        };
        Scene {
            camera: framing_camera(bounds),
            lights: vec![
                Light {
                    position: center + Vec3::new(-2.5, 4.0, 3.0) * radius,
                    intensity: Vec3::splat(0.9),
                },
                Light {
                    position: center + Vec3::new(3.0, 1.5, 2.0) * radius,
                    intensity: Vec3::splat(0.3),
                },
            ],
            looks: PropLooks {
                sphere_materials: Vec::new(),
                checker: Checker {
                    square: radius * 0.5,
                    colors: [Vec3::splat(0.75), Vec3::splat(0.55)],
                },
            },
            material,
            shader: Shader::Phong,
            integrator: PathSettings::default(),
            formulas: Formulas::default(),
            normals: ShadingNormals::Flat,
            world: world.with_props(Props {
                spheres: Vec::new(),
                ground: Some(Ground {
                    height: bounds.min.y,
                }),
            }),
        }
    }

    /// The standard scene smooth-shaded: corner normals summed by `weighting` (kept apart at
    /// edges sharper than `crease_deg`, if given), blended by `interpolation`.
    pub fn smooth(
        mesh: Mesh,
        weighting: Weighting,
        crease_deg: Option<f32>,
        interpolation: Interpolation,
    ) -> Scene {
        crate::ray_path!();
        // The normals and the hierarchy do not depend on each other: made side by side.
        let (normals, bvh) = rayon::join(
            || ShadingNormals::smooth(&mesh, weighting, crease_deg, interpolation),
            || Bvh::build(&mesh.positions, &mesh.triangles),
        );
        Scene {
            normals,
            ..Scene::standard_around(World::with_hierarchy(mesh, bvh))
        }
    }

    /// The mesh.
    pub fn mesh(&self) -> &Mesh {
        crate::ray_path!();
        self.world.mesh()
    }

    /// A sphere beside the mesh, wearing `material`.
    pub fn add_sphere(&mut self, sphere: Sphere, material: Phong) {
        crate::ray_path!();
        self.world.props_mut().spheres.push(sphere);
        self.looks.sphere_materials.push(material);
    }

    /// The spheres and the ground of `other`, with how they look (both together: a sphere
    /// needs its material).
    pub fn take_props_of(&mut self, other: &Scene) {
        crate::ray_path!();
        *self.world.props_mut() = other.world.props().clone();
        self.looks = other.looks.clone();
    }

    /// The same scene with no spheres and no ground.
    pub fn without_props(mut self) -> Scene {
        crate::ray_path!();
        *self.world.props_mut() = Props::default();
        self.looks.sphere_materials.clear();
        self
    }

    /// Where `ray` first meets the mesh (props and ground ignored), and its surface point.
    pub fn first_hit(&self, ray: &Ray) -> Option<(WorldHit, SurfacePoint)> {
        crate::ray_path!();
        let hit = self.world.intersect_mesh(ray, 0.0, f32::INFINITY, None)?;
        Some((
            hit,
            world_point(self.world.mesh_and_props(), &hit, ray, &self.normals),
        ))
    }

    /// The same scene with its mesh traced as `geometry` (`--geometry`): as it is; refined
    /// into `refine × refine` sub-triangles per triangle and curved by Phong tessellation or
    /// PN triangles, from the scene's own corner normals (a flat scene curves by its
    /// angle-weighted vertex normals, and stays flat-shaded); or the exact surface behind it.
    pub fn with_geometry(self, geometry: TracedAs, refine: u32) -> Result<Scene> {
        crate::ray_path!();
        if geometry == TracedAs::Exact {
            let (mesh, props) = self.world.into_parts();
            let world = World::exact(mesh)?.with_props(props);
            return Ok(Scene { world, ..self });
        }
        let Some(curving) = geometry.curving() else {
            return Ok(self);
        };
        let mesh = self.world.mesh();
        let curved = match self.normals.corners() {
            Some(corners) => curved::refine(mesh, corners, curving, refine)?,
            None => curved::refine_by_vertex_normals(mesh, curving, refine)?,
        };
        let normals = match &self.normals {
            ShadingNormals::Smooth { interpolation, .. } => ShadingNormals::Smooth {
                corners: Arc::new(curved.corners),
                interpolation: *interpolation,
            },
            other => other.clone(),
        };
        let props = self.world.props().clone();
        Ok(Scene {
            world: World::new(curved.mesh).with_props(props),
            normals,
            ..self
        })
    }

    /// The same scene seen from `view`: the camera orbits its target, keeping its distance,
    /// so the framing holds; the standard view leaves the scene exactly as it was.
    pub fn seen_from(self, view: Viewpoint) -> Scene {
        crate::ray_path!();
        match view {
            Viewpoint::Standard => self,
            other => Scene {
                camera: self.camera.orbit(other.direction()),
                ..self
            },
        }
    }

    /// The same scene around another mesh (its hierarchy built anew), everything else kept.
    pub fn with_mesh(self, mesh: Mesh) -> Scene {
        crate::ray_path!();
        let props = self.world.props().clone();
        Scene {
            world: World::new(mesh).with_props(props),
            ..self
        }
    }
}

/// The standard camera for a mesh with these bounds: in front, slightly right and above.
pub fn framing_camera(bounds: Bounds) -> Camera {
    crate::ray_path!();
    framing_camera_from(bounds, STANDARD_DIRECTION)
}

/// Where the standard camera looks from, seen from the mesh's centre.
pub const STANDARD_DIRECTION: Vec3 = Vec3::new(0.25, 0.5, 1.0);

/// Where a chapter looks from (`--view`): the standard camera or one of two others that show
/// what it hides (the spout's far side from low left, the lid and back from high behind).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Viewpoint {
    /// In front, slightly right and above.
    #[default]
    Standard,
    /// From the left, low down.
    #[value(name = "left_low")]
    LeftLow,
    /// From behind, high up.
    #[value(name = "high_back")]
    HighBack,
}

impl Viewpoint {
    /// Every viewpoint, the standard one first.
    pub const ALL: [Viewpoint; 3] = [Viewpoint::Standard, Viewpoint::LeftLow, Viewpoint::HighBack];

    /// From the framed centre towards the eye.
    pub fn direction(self) -> Vec3 {
        crate::ray_path!();
        match self {
            Viewpoint::Standard => STANDARD_DIRECTION,
            Viewpoint::LeftLow => Vec3::new(-1.0, 0.2, 0.5),
            Viewpoint::HighBack => Vec3::new(0.6, 1.4, -0.8),
        }
    }

    /// The name `--view` takes and the figures report.
    pub fn name(self) -> &'static str {
        crate::ray_path!();
        match self {
            Viewpoint::Standard => "standard",
            Viewpoint::LeftLow => "left_low",
            Viewpoint::HighBack => "high_back",
        }
    }
}

/// A camera framing a mesh with these bounds from `direction` (from the centre to the eye).
pub fn framing_camera_from(bounds: Bounds, direction: Vec3) -> Camera {
    crate::ray_path!();
    let (center, radius) = (bounds.center(), (bounds.extent().length() * 0.5).max(1e-6));
    // Back off until the bounding sphere nearly fits the field of view: a box's corners
    // are never all in view at once, so 0.8 of the sphere's distance still frames it.
    let distance = radius / (FOV_DEG.to_radians() * 0.5).sin() * 0.8;
    let eye = center + direction.normalize() * distance;
    Camera::look_at(eye, center, Vec3::Y, FOV_DEG)
}
