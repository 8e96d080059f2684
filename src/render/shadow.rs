//! Shadow rays and direct light: where a shadow ray starts (just off the geometric surface, or
//! at Hanika's lifted point), whether anything blocks it, and Phong's sum over the lights.

use crate::render::integrator::{PathLog, Seen};
use crate::render::material::Phong;
use crate::render::scene::{Light, Scene};
use crate::render::settings::Terminator;
use crate::render::surface_point::{Prim, SurfacePoint};
use crate::trace::float::gamma;
use crate::trace::ray::Ray;
use crate::trace::triangle::{intersect_watertight, WatertightRay};
use glam::Vec3;

impl Scene {
    /// What `seen` shows along `ray` at `depth`: its colour, or its lit colour (each light's
    /// shadow ray from `shadow(sp, light)`, blocked where `occluded(sp, light, shadow ray)`)
    /// blended with what its mirror sees. The one step after the hit for ray-by-ray tracing
    /// and for tiles, which give it the shadow rays their packets traced.
    #[inline]
    pub(super) fn radiance_of(
        &self,
        ray: &Ray,
        depth: u32,
        seen: &Seen,
        log: &mut PathLog,
        shadow: impl Fn(&SurfacePoint, usize) -> Option<ShadowRay>,
        occluded: impl Fn(&SurfacePoint, usize, &ShadowRay) -> bool,
    ) -> Vec3 {
        crate::ray_path!();
        match seen {
            Seen::Colour(colour) => *colour,
            Seen::Surface(sp, material) => {
                let d = ray.direction.normalize();
                let local = self.shade_given(
                    sp,
                    d,
                    material,
                    log,
                    |light| shadow(sp, light),
                    |light, s| occluded(sp, light, s),
                );
                self.mirrored(d, depth, sp, material, local, log)
            }
        }
    }

    /// Phong lighting at a surface point seen along the unit direction `d`: ambient plus each
    /// light it can see, given `shadow(light)`, the shadow ray toward light number `light`
    /// (`shadow_ray`), and `occluded(light, shadow ray)`, whether it is blocked.
    pub(super) fn shade_given(
        &self,
        sp: &SurfacePoint,
        d: Vec3,
        m: &Phong,
        log: &mut PathLog,
        shadow: impl Fn(usize) -> Option<ShadowRay>,
        occluded: impl Fn(usize, &ShadowRay) -> bool,
    ) -> Vec3 {
        crate::ray_path!();
        let to_eye = -d;
        let mut color = m.ambient * m.color;
        for (i, light) in self.lights.iter().enumerate() {
            let Some(s) = shadow(i) else {
                continue;
            };
            if self.integrator.count_own && self.blocks_itself(&s.ray, s.distance, sp.prim) {
                log.own_met += 1;
            }
            if occluded(i, &s) {
                continue;
            }
            color += self
                .formulas
                .direct(sp.shading_normal, s.to_light, to_eye, m)
                * light.intensity;
        }
        color
    }

    /// The shadow ray from `origin` (`shadow_origin(sp)`) to `light`; `None` where the surface
    /// faces away from the light, which then adds nothing.
    #[inline]
    pub(super) fn shadow_ray(
        &self,
        sp: &SurfacePoint,
        origin: Vec3,
        light: &Light,
    ) -> Option<ShadowRay> {
        crate::ray_path!();
        let l = (light.position - sp.position).normalize();
        if sp.shading_normal.dot(l) <= 0.0 || self.self_shadowed(sp, l) {
            return None;
        }
        let to_light = light.position - origin;
        let distance = to_light.length();
        Some(ShadowRay {
            ray: Ray::new(origin, to_light / distance),
            distance,
            to_light: l,
        })
    }

    /// Whether the flat facet itself faces away from the light `l`: then a shadow ray from
    /// the facet cannot reach it. Hanika's lifted point is above the facet, so it is traced.
    #[inline]
    pub fn self_shadowed(&self, sp: &SurfacePoint, l: Vec3) -> bool {
        crate::ray_path!();
        self.integrator.terminator == Terminator::Flat && sp.geometric_normal.dot(l) <= 0.0
    }

    /// Where shadow rays from `sp` start: just above the geometric surface (never the shading
    /// one), at the flat hit or, with `Terminator::Hanika`, at the point lifted towards the
    /// smooth surface.
    #[inline]
    pub fn shadow_origin(&self, sp: &SurfacePoint) -> Vec3 {
        crate::ray_path!();
        let p = match (self.integrator.terminator, self.normals.corners(), sp.prim) {
            (Terminator::Hanika, Some(corners), Prim::Triangle { index, barycentric }) => {
                let side = if sp.front_face { 1.0 } else { -1.0 };
                let normals = corners[index as usize].map(|n| n * side);
                let triangle = self.mesh().corners(index as usize);
                terminator_point(sp.position, barycentric, triangle, normals)
            }
            _ => sp.position,
        };
        // The hit's bound (γ₇ of its barycentric sum) is spent on the hit itself; the lift adds
        // its own rounding, γ₃ of its size (a product and two sums a coordinate), so both count.
        self.integrator.offset.apply(
            p,
            sp.geometric_normal,
            sp.position_error + gamma(3) * (p - sp.position).abs(),
        )
    }

    /// Whether `leaving` itself, a triangle of this mesh or a sphere, blocks `ray` before
    /// `distance`: the test the hierarchy or the sphere does, on that one primitive.
    #[inline]
    fn blocks_itself(&self, ray: &Ray, distance: f32, leaving: Prim) -> bool {
        match leaving {
            Prim::Triangle { index, .. } if self.world.bvh().is_some() => {
                let [a, b, c] = self.mesh().corners(index as usize);
                intersect_watertight(&WatertightRay::new(ray), index, a, b, c, distance).is_some()
            }
            Prim::Sphere(i) => self.world.props().spheres[i]
                .intersect(ray, distance)
                .is_some(),
            _ => false,
        }
    }

    /// Whether the mesh, a sphere or the ground blocks `ray` (leaving `leaving`) before
    /// `distance`. With `exclude_own`, `leaving` itself never does.
    #[inline]
    pub fn occluded(&self, ray: &Ray, distance: f32, leaving: Prim) -> bool {
        crate::ray_path!();
        let (t_min, exclude) = self.own_exclusion(ray.origin, Some(leaving));
        self.world.occluded(ray, t_min, distance, exclude)
    }
}

/// A shadow ray toward one light (`Scene::shadow_ray`).
#[derive(Clone, Copy)]
pub(super) struct ShadowRay {
    /// From the shadow origin toward the light.
    pub(super) ray: Ray,
    /// From the origin to the light.
    pub(super) distance: f32,
    /// The unit direction from the hit itself to the light: what the lighting uses (only the
    /// shadow ray leaves from the offset origin).
    pub(super) to_light: Vec3,
}

// ANCHOR: terminator_point
/// Hanika's shading point for shadow rays ("Hacking the Shadow Terminator", Ray Tracing Gems
/// II, 2021): the flat hit `p` (barycentrics `bary` of corners `corners`) lifted towards the
/// smooth surface the corner normals describe. Each corner's tangent plane lifts `p` if `p`
/// lies below it; the lifts are blended by the barycentrics. Convex regions move outwards, so
/// shadow rays leave from above the neighbouring facets instead of through them.
#[inline]
pub fn terminator_point(p: Vec3, bary: [f32; 3], corners: [Vec3; 3], normals: [Vec3; 3]) -> Vec3 {
    crate::ray_path!();
    (0..3).fold(p, |lifted, k| {
        let below = (p - corners[k]).dot(normals[k]).min(0.0);
        lifted - bary[k] * below * normals[k]
    })
}
// ANCHOR_END: terminator_point
