//! The integrator: the radiance arriving along a ray (`Scene::trace`). A camera ray meets the
//! world (the mesh, the props or the ground: one `WorldHit`); the hit becomes a surface point, lit by each
//! light its shadow ray reaches (`shadow.rs`), blended with a mirror reflection traced the same
//! way, leaving the surface past its rounding error (`trace/ray.rs`). `tile.rs` traces 4 × 4 tiles of camera rays
//! as packets through the same steps.

use crate::render::looks::sky;
use crate::render::material::Phong;
use crate::render::material::{bend_above, clears_the_bend};
use crate::render::scene::{Scene, Shader};
use crate::render::surface_point::{world_point, Prim, SurfacePoint};
use crate::trace::ray::Ray;
use crate::trace::world::{Exclude, WorldHit};
use glam::Vec3;

/// What a path's secondary rays did: chapter 6 counts pixels by these.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PathLog {
    /// Reflections whose mirror direction pointed below the geometric surface.
    pub below_surface: u32,
    /// Reflection rays whose first hit was the triangle they left.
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

impl Scene {
    /// The radiance (linear RGB) arriving along `ray`.
    pub fn trace(&self, ray: &Ray) -> Vec3 {
        crate::ray_path!();
        self.trace_logged(ray, &mut PathLog::default())
    }

    /// `trace`, recording what its secondary rays did in `log`.
    pub fn trace_logged(&self, ray: &Ray, log: &mut PathLog) -> Vec3 {
        crate::ray_path!();
        self.radiance(ray, 0, None, log)
    }

    /// The radiance along `ray`, which leaves `leaving` (`None`: the camera) after `depth`
    /// reflections.
    fn radiance(&self, ray: &Ray, depth: u32, leaving: Option<Prim>, log: &mut PathLog) -> Vec3 {
        let nearest = self.nearest(ray, leaving, log);
        self.radiance_at(ray, depth, nearest, log)
    }

    /// What `ray` shows where it meets `hit`: a colour (the sky, or a shader that is not
    /// lit), or a surface point to light and its material.
    #[inline]
    pub fn surface(&self, ray: &Ray, hit: Option<WorldHit>) -> Seen {
        crate::ray_path!();
        let Some(hit) = hit else {
            return Seen::Colour(sky(ray.direction));
        };
        let sp = world_point(&self.world, &hit, ray, &self.normals);
        let material = match hit {
            WorldHit::Sphere { index, .. } => self.looks.sphere_materials[index],
            WorldHit::Ground { .. } => self.looks.checker.material_at(sp.position),
            _ => self.material,
        };
        if self.shader == Shader::FaceNormalColor {
            // The raw face normal, unflipped: inward faces show their true colour.
            let n = if sp.front_face {
                sp.geometric_normal
            } else {
                -sp.geometric_normal
            };
            return Seen::Colour((n + Vec3::ONE) * 0.5);
        }
        Seen::Surface(sp, material)
    }

    /// The radiance along camera ray `ray` given what it meets first, `hit`: `trace` with the
    /// nearest hit found elsewhere (an exercise's own ray test).
    pub fn trace_from_hit(&self, ray: &Ray, hit: Option<WorldHit>) -> Vec3 {
        crate::ray_path!();
        self.radiance_at(ray, 0, hit, &mut PathLog::default())
    }

    /// The radiance along camera ray `ray` given what it shows, `seen` (from `surface`, then
    /// changed: an exercise's own barycentrics or shading normal).
    pub fn trace_from_seen(&self, ray: &Ray, seen: Seen) -> Vec3 {
        crate::ray_path!();
        self.radiance_seen(ray, 0, seen, &mut PathLog::default())
    }

    /// `radiance` once the first thing the ray meets is known.
    #[inline]
    fn radiance_at(&self, ray: &Ray, depth: u32, hit: Option<WorldHit>, log: &mut PathLog) -> Vec3 {
        let seen = self.surface(ray, hit);
        self.radiance_seen(ray, depth, seen, log)
    }

    /// `radiance` once what the ray shows is known.
    #[inline]
    fn radiance_seen(&self, ray: &Ray, depth: u32, seen: Seen, log: &mut PathLog) -> Vec3 {
        let origin = match &seen {
            Seen::Surface(sp, _) => self.shadow_origin(sp),
            Seen::Colour(_) => Vec3::ZERO,
        };
        self.radiance_of(
            ray,
            depth,
            &seen,
            log,
            |sp, light| self.shadow_ray(sp, origin, &self.lights[light]),
            |sp, _, shadow| self.occluded(&shadow.ray, shadow.distance, sp.prim),
        )
    }

    /// The lit colour `local` at `sp`, seen along the unit direction `d`, blended with what
    /// the mirror reflection sees.
    #[inline]
    pub(super) fn mirrored(
        &self,
        d: Vec3,
        depth: u32,
        sp: &SurfacePoint,
        material: &Phong,
        local: Vec3,
        log: &mut PathLog,
    ) -> Vec3 {
        crate::ray_path!();
        if material.reflectance <= 0.0 {
            return local;
        }
        // Past the depth limit the mirror shows nothing: black, not a guess.
        let mut reflected = Vec3::ZERO;
        if depth < self.integrator.max_depth {
            let r = self.formulas.reflect(d, sp.shading_normal);
            let cos = r.dot(sp.geometric_normal);
            if cos <= 0.0 {
                log.below_surface += 1;
            }
            if !clears_the_bend(cos) {
                log.grazing += 1;
            }
            let r = if self.integrator.bend_reflections {
                bend_above(r, sp.geometric_normal)
            } else {
                r
            };
            // An unbent ray that points into the surface leaves from its other side.
            let side = if r.dot(sp.geometric_normal) >= 0.0 {
                sp.geometric_normal
            } else {
                -sp.geometric_normal
            };
            let origin = self
                .integrator
                .offset
                .apply(sp.position, side, sp.position_error);
            reflected = self.radiance(&Ray::new(origin, r), depth + 1, Some(sp.prim), log);
        }
        local.lerp(reflected, material.reflectance)
    }

    /// The first thing `ray` meets. With `exclude_own`, never `leaving` itself (the acne oracle).
    #[inline]
    fn nearest(&self, ray: &Ray, leaving: Option<Prim>, log: &mut PathLog) -> Option<WorldHit> {
        let (t_min, exclude) = self.own_exclusion(ray.origin, leaving);
        let hit = self.world.intersect(ray, t_min, f32::INFINITY, exclude);
        self.logged(ray, leaving, log, hit)
    }

    /// `hit`, what `ray` (leaving `leaving`) met first, noted in `log`: a return to the
    /// triangle or sphere it leaves, and for a camera ray how far its secondary rays' origins
    /// move off the mesh.
    #[inline]
    pub(super) fn logged(
        &self,
        ray: &Ray,
        leaving: Option<Prim>,
        log: &mut PathLog,
        hit: Option<WorldHit>,
    ) -> Option<WorldHit> {
        crate::ray_path!();
        if leaving.is_none() && self.integrator.count_own {
            log.primary_offset = hit
                .filter(WorldHit::on_mesh)
                .map(|hit| self.primary_offset(ray, &hit));
        }
        match (hit, leaving) {
            (Some(WorldHit::Triangle(h)), Some(Prim::Triangle { index, .. }))
                if h.triangle == index =>
            {
                log.self_hits += 1;
                log.own_met += self.integrator.count_own as u32;
            }
            (Some(WorldHit::Sphere { index, .. }), Some(Prim::Sphere(i))) if index == i => {
                log.own_met += self.integrator.count_own as u32;
            }
            _ => {}
        }
        hit
    }

    /// How far the offset moves a secondary ray's origin off `hit`, the world hit of camera
    /// ray `ray` (`PathLog::primary_offset`).
    fn primary_offset(&self, ray: &Ray, hit: &WorldHit) -> f32 {
        let sp = world_point(&self.world, hit, ray, &self.normals);
        let moved =
            self.integrator
                .offset
                .apply(sp.position, sp.geometric_normal, sp.position_error);
        (moved - sp.position).length()
    }

    /// What the acne oracle keeps a ray from `origin`, leaving `leaving`, from hitting: the
    /// nearest distance it may hit the world at, and a triangle or sphere it may not hit. A flat triangle
    /// cannot truly be met again, so it is excluded whole; a curved exact surface can (a
    /// concave patch, the spout where it meets the body), so only the start's own
    /// neighbourhood on its own patch is: `OWN_NEIGHBOURHOOD` of the object's size, plus a
    /// few ulps of the start (other patches are never excluded).
    #[inline]
    pub(super) fn own_exclusion(&self, origin: Vec3, leaving: Option<Prim>) -> (f32, Exclude) {
        crate::ray_path!();
        let none = Exclude::default();
        if !self.integrator.exclude_own {
            return (0.0, none);
        }
        match leaving {
            Some(Prim::Triangle { index, .. }) => (
                0.0,
                Exclude {
                    mesh: Some(index),
                    ..none
                },
            ),
            Some(Prim::Sphere(index)) => (
                0.0,
                Exclude {
                    sphere: Some(index),
                    ..none
                },
            ),
            Some(prim @ (Prim::Patch { .. } | Prim::Shape)) => {
                let size = self.world.size();
                let ulps = 2.0 * f32::EPSILON * origin.abs().max_element();
                let patch = match prim {
                    Prim::Patch { index, .. } => Some(index),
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
}

/// What a ray shows where it meets something: a colour already, or a surface point to light.
#[derive(Debug, Clone, Copy)]
pub enum Seen {
    /// A colour that is not lit (the sky, chapter 1's face normals).
    Colour(Vec3),
    /// A surface point, to light with its material.
    Surface(SurfacePoint, Phong),
}

/// The acne oracle's neighbourhood of a point on the exact surface, as a fraction of the
/// object's size: secondary rays that hit the world nearer than this to where they start are
/// ignored. Far above the rounding of a point near the origin (1e-7); a real second crossing
/// this near (where the spout meets the body, a ray leaving within 1e-5 of the seam) is rare.
pub const OWN_NEIGHBOURHOOD: f32 = 1e-5;
