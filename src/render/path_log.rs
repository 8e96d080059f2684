//! The bookkeeping chapter 6 counts by, apart from the integrator's steps: what a path's
//! secondary rays did (`PathLog`), and the acne oracle's exclusions (`own_exclusion`). The
//! integrator enters this file only when a chapter counts (`PathSettings::count_own`) or asks
//! for the oracle (`PathSettings::exclude_own`).

use crate::render::scene::Scene;
use crate::render::surface_point::world_point;
use crate::trace::ray::Ray;
use crate::trace::triangle::{intersect_watertight, WatertightRay};
use crate::trace::world::{Exclude, WorldHit};
use glam::Vec3;

/// What a path's secondary rays did: chapter 6 counts pixels by these.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PathLog {
    /// Reflections whose mirror direction pointed below the geometric surface.
    pub below_surface: u32,
    /// With `PathSettings::count_own`: reflection rays whose first hit was the triangle they
    /// left.
    pub self_hits: u32,
    /// With `PathSettings::count_own`, on a triangle mesh: reflection rays whose nearest mesh
    /// hit is the triangle they left or that hit the sphere they left, and shadow rays the
    /// triangle or sphere they leave blocks. Where it is 0, `exclude_own` changes nothing: a
    /// nearest hit or a blocker that is not the excluded one stays the answer.
    pub own_met: u32,
    /// Reflections within `BENT_MIN_COS` of the geometric surface or below it, bent or not:
    /// the ones `bend_reflections` changes. Where it is 0 the path is the same either way.
    pub grazing: u32,
    /// With `PathSettings::count_own`: how far the offset moves the origin of secondary rays
    /// off the camera ray's hit on the world (mesh or exact surface; `None` where it misses the
    /// world), measured along the geometric normal. Chapter 6's `mean_offset`.
    pub primary_offset: Option<f32>,
}

impl PathLog {
    /// Notes `hit`, what `ray` (leaving `leaving`; `None`: the camera) met first: a return to
    /// the triangle or sphere it leaves, and for a camera ray how far its secondary rays'
    /// origins move off the mesh. For scenes with `count_own`.
    pub fn note_hit(
        &mut self,
        scene: &Scene,
        ray: &Ray,
        leaving: Option<WorldHit>,
        hit: Option<WorldHit>,
    ) {
        crate::ray_path!();
        if leaving.is_none() {
            self.primary_offset = hit
                .filter(WorldHit::on_mesh)
                .map(|hit| primary_offset(scene, ray, &hit));
        }
        match (hit, leaving) {
            (Some(WorldHit::Triangle(h)), Some(WorldHit::Triangle(own)))
                if h.triangle == own.triangle =>
            {
                self.self_hits += 1;
                self.own_met += 1;
            }
            (Some(WorldHit::Sphere { index, .. }), Some(WorldHit::Sphere { index: own, .. }))
                if index == own =>
            {
                self.own_met += 1;
            }
            _ => {}
        }
    }

    /// Notes a shadow ray `ray` that `leaving` itself, a triangle of this mesh or a sphere,
    /// blocks before `distance`: the test the hierarchy or the sphere does, on that one
    /// primitive. For scenes with `count_own`.
    pub fn note_shadow_ray(&mut self, scene: &Scene, ray: &Ray, distance: f32, leaving: WorldHit) {
        crate::ray_path!();
        let blocked = match leaving {
            WorldHit::Triangle(h) if scene.world.bvh().is_some() => {
                let [a, b, c] = scene.mesh().corners(h.triangle as usize);
                let ray = WatertightRay::new(ray);
                intersect_watertight(&ray, h.triangle, a, b, c, distance).is_some()
            }
            WorldHit::Sphere { index, .. } => scene.world.props().spheres[index]
                .intersect(ray, distance)
                .is_some(),
            _ => false,
        };
        self.own_met += blocked as u32;
    }
}

/// How far the offset moves a secondary ray's origin off `hit`, the world hit of camera ray
/// `ray` (`PathLog::primary_offset`).
fn primary_offset(scene: &Scene, ray: &Ray, hit: &WorldHit) -> f32 {
    let sp = world_point(scene.world.mesh_and_props(), hit, ray, &scene.normals);
    let moved = scene
        .integrator
        .offset
        .apply(sp.position, sp.geometric_normal, sp.position_error);
    (moved - sp.position).length()
}

/// What the acne oracle keeps a ray from `origin`, leaving `leaving`, from hitting: the
/// nearest distance it may hit the world at, and a triangle or sphere it may not hit. A flat
/// triangle cannot truly be met again, so it is excluded whole; a curved exact surface can (a
/// concave patch, the spout where it meets the body), so only the start's own neighbourhood on
/// its own patch is: `OWN_NEIGHBOURHOOD` of the object's size, plus a few ulps of the start
/// (other patches are never excluded). For scenes with `exclude_own`.
pub fn own_exclusion(scene: &Scene, origin: Vec3, leaving: Option<WorldHit>) -> (f32, Exclude) {
    crate::ray_path!();
    let none = Exclude::default();
    match leaving {
        Some(WorldHit::Triangle(h)) => (
            0.0,
            Exclude {
                mesh: Some(h.triangle),
                ..none
            },
        ),
        Some(WorldHit::Sphere { index, .. }) => (
            0.0,
            Exclude {
                sphere: Some(index),
                ..none
            },
        ),
        Some(hit @ (WorldHit::Patch(_) | WorldHit::Shape(_))) => {
            let size = scene.world.size();
            let ulps = 2.0 * f32::EPSILON * origin.abs().max_element();
            let patch = match hit {
                WorldHit::Patch(h) => Some(h.patch),
                _ => None,
            };
            (
                OWN_NEIGHBOURHOOD * size + ulps,
                Exclude {
                    mesh: patch,
                    ..none
                },
            )
        }
        _ => (0.0, none),
    }
}

/// The acne oracle's neighbourhood of a point on the exact surface, as a fraction of the
/// object's size: secondary rays that hit the world nearer than this to where they start are
/// ignored. Far above the rounding of a point near the origin (1e-7); a real second crossing
/// this near (where the spout meets the body, a ray leaving within 1e-5 of the seam) is rare.
pub const OWN_NEIGHBOURHOOD: f32 = 1e-5;
