//! The integrator: the radiance arriving along a camera ray, its steps in the order a ray takes
//! them. The ray meets the world (the mesh, a sphere or the ground: one `WorldHit`); the hit
//! becomes a surface point; each light adds what its shadow ray reaches; a mirror's reflection
//! is traced the same way. Rays in rows of four (a pixel's 2 × 2 samples, or a tile of pixels:
//! `trace_rows`) take the same steps, their hits and shadow rays found as packets, bit for bit.
//! The acne counts and oracle are `path_log.rs`'s, entered only when a chapter asks.

use crate::render::camera::{Camera, Radiance};
use crate::render::looks::sky;
use crate::render::material::{bend_above, clears_the_bend, Phong};
use crate::render::path_log::{own_exclusion, PathLog};
use crate::render::scene::{Light, Scene, Shader};
use crate::render::settings::Terminator;
use crate::render::surface_point::{world_point, Seen, SurfacePoint};
use crate::trace::bvh::Bvh;
use crate::trace::ray::{gamma, Ray};
use crate::trace::world::{Exclude, WorldHit};
use glam::Vec3;

/// What the film asks of a scene (`camera.rs`): its camera, and the radiance above.
impl Radiance for Scene {
    fn camera(&self) -> &Camera {
        crate::ray_path!();
        &self.camera
    }

    fn trace(&self, ray: &Ray) -> Vec3 {
        crate::ray_path!();
        Scene::trace(self, ray)
    }

    fn trace_rows<const G: usize>(&self, rows: &[[Ray; 4]; G]) -> [[Vec3; 4]; G] {
        crate::ray_path!();
        Scene::trace_rows(self, rows)
    }
}

/// A shadow ray toward one light (`Scene::shadow_ray`): the ray from the shadow origin, its
/// distance to the light, and the unit direction to the light from the hit itself.
#[derive(Clone, Copy)]
struct ShadowRay {
    ray: Ray,
    distance: f32,
    to_light: Vec3,
}

/// The most lights whose shadow rays a tile traces as packets (scenes here have one or two).
const MAX_PACKED_LIGHTS: usize = 4;

impl Scene {
    /// The radiance (linear RGB) arriving along camera ray `ray`.
    pub fn trace(&self, ray: &Ray) -> Vec3 {
        crate::ray_path!();
        self.trace_logged(ray, &mut PathLog::default())
    }

    /// `trace`, recording what its secondary rays did in `log`.
    pub fn trace_logged(&self, ray: &Ray, log: &mut PathLog) -> Vec3 {
        crate::ray_path!();
        self.radiance(ray, 0, None, log)
    }

    /// The radiance along `ray`, leaving `leaving` (`None`: the camera) after `depth` bounces.
    fn radiance(
        &self,
        ray: &Ray,
        depth: u32,
        leaving: Option<WorldHit>,
        log: &mut PathLog,
    ) -> Vec3 {
        let hit = self.nearest(ray, leaving, log);
        let seen = self.surface(ray, hit);
        self.radiance_seen(ray, depth, seen, log)
    }

    /// The first thing `ray` meets. With `exclude_own`, never `leaving` itself (the acne oracle).
    #[inline]
    fn nearest(&self, ray: &Ray, leaving: Option<WorldHit>, log: &mut PathLog) -> Option<WorldHit> {
        let (t_min, exclude) = match self.integrator.exclude_own {
            true => own_exclusion(self, ray.origin, leaving),
            false => (0.0, Exclude::default()),
        };
        let hit = self.world.intersect(ray, t_min, f32::INFINITY, exclude);
        if self.integrator.count_own {
            log.note_hit(self, ray, leaving, hit);
        }
        hit
    }

    /// What `ray` shows where it meets `hit`: a colour (the sky, or a shader that is not
    /// lit), or a surface point to light and its material.
    #[inline]
    pub fn surface(&self, ray: &Ray, hit: Option<WorldHit>) -> Seen {
        crate::ray_path!();
        let Some(hit) = hit else {
            return Seen::Colour(sky(ray.direction));
        };
        let sp = world_point(self.world.mesh_and_props(), &hit, ray, &self.normals);
        let material = match hit {
            WorldHit::Sphere { index, .. } => self.looks.sphere_materials[index],
            WorldHit::Ground { .. } => self.looks.checker.material_at(sp.position),
            _ => self.material,
        };
        if self.shader == Shader::FaceNormalColor {
            // The raw face normal, unflipped: inward faces show their true colour.
            let n = sp.geometric_normal * if sp.front_face { 1.0 } else { -1.0 };
            return Seen::Colour((n + Vec3::ONE) * 0.5);
        }
        Seen::Surface(sp, material)
    }

    /// `radiance` once what the ray shows is known: each light's shadow ray traced on its own.
    #[inline]
    fn radiance_seen(&self, ray: &Ray, depth: u32, seen: Seen, log: &mut PathLog) -> Vec3 {
        let origin = match &seen {
            Seen::Surface(sp, _) => self.shadow_origin(sp),
            Seen::Colour(_) => Vec3::ZERO,
        };
        self.lit(
            ray,
            depth,
            &seen,
            log,
            |sp, light| self.shadow_ray(sp, origin, &self.lights[light]),
            |sp, _, shadow| self.occluded(&shadow.ray, shadow.distance, sp.hit),
        )
    }

    /// Where shadow rays from `sp` start: just above the geometric surface (never the shading
    /// one), at the flat hit or, with `Terminator::Hanika`, at the point lifted towards the
    /// smooth surface.
    #[inline]
    pub fn shadow_origin(&self, sp: &SurfacePoint) -> Vec3 {
        crate::ray_path!();
        crate::ray_path!(shadow_rays);
        let p = match (self.integrator.terminator, self.normals.corners(), sp.hit) {
            (Terminator::Hanika, Some(corners), WorldHit::Triangle(h)) => {
                let side = if sp.front_face { 1.0 } else { -1.0 };
                let normals = corners[h.triangle as usize].map(|n| n * side);
                let triangle = self.mesh().corners(h.triangle as usize);
                terminator_point(sp.position, h.barycentric, triangle, normals)
            }
            _ => sp.position,
        };
        // The hit's bound (γ₇ of its barycentric sum) is spent on the hit itself; the lift adds
        // its own rounding, γ₃ of its size (a product and two sums a coordinate), so both count.
        let error = sp.position_error + gamma(3) * (p - sp.position).abs();
        self.integrator.offset.apply(p, sp.geometric_normal, error)
    }

    /// The shadow ray from `origin` (`shadow_origin(sp)`) to `light`; `None` where the surface
    /// faces away from the light, which then adds nothing.
    #[inline]
    fn shadow_ray(&self, sp: &SurfacePoint, origin: Vec3, light: &Light) -> Option<ShadowRay> {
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

    /// Whether the mesh, a sphere or the ground blocks `ray` (leaving `leaving`) before
    /// `distance`. With `exclude_own`, `leaving` itself never does.
    #[inline]
    pub fn occluded(&self, ray: &Ray, distance: f32, leaving: WorldHit) -> bool {
        crate::ray_path!();
        let (t_min, exclude) = match self.integrator.exclude_own {
            true => own_exclusion(self, ray.origin, Some(leaving)),
            false => (0.0, Exclude::default()),
        };
        self.world.occluded(ray, t_min, distance, exclude)
    }

    /// What `seen` shows along `ray`: its colour, or Phong's light from each light whose shadow
    /// ray (`shadow`) nothing blocks (`occluded`: traced here, or read from a tile's packets),
    /// blended with what its mirror sees.
    #[inline]
    fn lit(
        &self,
        ray: &Ray,
        depth: u32,
        seen: &Seen,
        log: &mut PathLog,
        shadow: impl Fn(&SurfacePoint, usize) -> Option<ShadowRay>,
        occluded: impl Fn(&SurfacePoint, usize, &ShadowRay) -> bool,
    ) -> Vec3 {
        let (sp, m) = match seen {
            Seen::Colour(colour) => return *colour,
            Seen::Surface(sp, material) => (sp, material),
        };
        // Phong: ambient, plus each light the point sees.
        let d = ray.direction.normalize();
        let mut local = m.ambient * m.color;
        for (i, light) in self.lights.iter().enumerate() {
            let Some(s) = shadow(sp, i) else {
                continue;
            };
            if self.integrator.count_own {
                log.note_shadow_ray(self, &s.ray, s.distance, sp.hit);
            }
            if occluded(sp, i, &s) {
                continue;
            }
            local += self.formulas.direct(sp.shading_normal, s.to_light, -d, m) * light.intensity;
        }
        self.mirrored(d, depth, sp, m, local, log)
    }

    /// The lit colour `local` at `sp`, seen along the unit direction `d`, blended with what
    /// the mirror reflection sees.
    #[inline]
    fn mirrored(
        &self,
        d: Vec3,
        depth: u32,
        sp: &SurfacePoint,
        material: &Phong,
        local: Vec3,
        log: &mut PathLog,
    ) -> Vec3 {
        if material.reflectance <= 0.0 {
            return local;
        }
        // Past the depth limit the mirror shows nothing: black, not a guess.
        let mut reflected = Vec3::ZERO;
        if depth < self.integrator.max_depth {
            let r = self.formulas.reflect(d, sp.shading_normal);
            let cos = r.dot(sp.geometric_normal);
            log.below_surface += (cos <= 0.0) as u32;
            log.grazing += !clears_the_bend(cos) as u32;
            let r = match self.integrator.bend_reflections {
                true => bend_above(r, sp.geometric_normal),
                false => r,
            };
            // An unbent ray that points into the surface leaves from its other side.
            let above = r.dot(sp.geometric_normal) >= 0.0;
            let side = sp.geometric_normal * if above { 1.0 } else { -1.0 };
            let origin = self
                .integrator
                .offset
                .apply(sp.position, side, sp.position_error);
            reflected = self.radiance(&Ray::new(origin, r), depth + 1, Some(sp.hit), log);
        }
        local.lerp(reflected, material.reflectance)
    }

    // The same steps for rows of four rays, as packets.
    /// `trace` for `G` rows of four camera rays, bit for bit: one packet walk for their hits, one
    /// per light for shadow rays leaving one primitive; a world without a BVH, ray by ray.
    pub fn trace_rows<const G: usize>(&self, rows: &[[Ray; 4]; G]) -> [[Vec3; 4]; G] {
        crate::ray_path!();
        self.trace_rows_logged(rows)
            .map(|row| row.map(|(colour, _)| colour))
    }

    /// `trace_rows`, with what each ray's secondary rays did: as `trace_logged`.
    pub fn trace_rows_logged<const G: usize>(
        &self,
        rows: &[[Ray; 4]; G],
    ) -> [[(Vec3, PathLog); 4]; G] {
        crate::ray_path!();
        let (Some(bvh), Some(hits)) = (self.world.bvh(), self.world.intersect_rows(rows)) else {
            return rows.each_ref().map(|row| {
                row.each_ref().map(|r| {
                    let mut log = PathLog::default();
                    (self.trace_logged(r, &mut log), log)
                })
            });
        };
        // Plain loops over the tile: nested array closures were left as calls.
        let mut out = [[(Vec3::ZERO, PathLog::default()); 4]; G];
        let mut seen = [[Seen::Colour(Vec3::ZERO); 4]; G];
        let mut origins = [[Vec3::ZERO; 4]; G];
        // Each lit hit's shadow rays, made once for the packets and the lighting alike (with
        // more lights than that, made where they are used).
        let packed = self.lights.len() <= MAX_PACKED_LIGHTS;
        let mut shadows = [[[None; MAX_PACKED_LIGHTS]; 4]; G];
        for g in 0..G {
            for r in 0..4 {
                let (ray, log) = (&rows[g][r], &mut out[g][r].1);
                if self.integrator.count_own {
                    log.note_hit(self, ray, None, hits[g][r]);
                }
                seen[g][r] = self.surface(ray, hits[g][r]);
                if let Seen::Surface(sp, _) = &seen[g][r] {
                    origins[g][r] = self.shadow_origin(sp);
                    if packed {
                        for (light, shadow) in self.lights.iter().zip(&mut shadows[g][r]) {
                            *shadow = self.shadow_ray(sp, origins[g][r], light);
                        }
                    }
                }
            }
        }
        let blocked = self.shadow_packets(bvh, &seen, &shadows);
        for g in 0..G {
            for r in 0..4 {
                let (ray, (colour, log)) = (&rows[g][r], &mut out[g][r]);
                let shadow = |sp: &SurfacePoint, light: usize| match packed {
                    true => shadows[g][r][light],
                    false => self.shadow_ray(sp, origins[g][r], &self.lights[light]),
                };
                let occluded = |sp: &SurfacePoint, light: usize, s: &ShadowRay| match &blocked {
                    // The oracle's exclusions never reach here: no sphere is skipped.
                    Some(blocked) => {
                        self.world.props_block(&s.ray, s.distance, None)
                            || blocked[light][g] & (1 << r) != 0
                    }
                    None => self.occluded(&s.ray, s.distance, sp.hit),
                };
                *colour = self.lit(ray, 0, &seen[g][r], log, shadow, occluded);
            }
        }
        out
    }

    /// Per light, whether the mesh blocks the shadow ray from `seen[g][r]` (bit `r` of row `g`),
    /// one packet a light; `None` past `MAX_PACKED_LIGHTS` lights, under the acne oracle's
    /// exclusions, or for lit hits on more than one primitive (then each goes on its own).
    fn shadow_packets<const G: usize>(
        &self,
        bvh: &Bvh,
        seen: &[[Seen; 4]; G],
        shadows: &[[[Option<ShadowRay>; MAX_PACKED_LIGHTS]; 4]; G],
    ) -> Option<[[u32; G]; MAX_PACKED_LIGHTS]> {
        if self.lights.len() > MAX_PACKED_LIGHTS || self.integrator.exclude_own {
            return None;
        }
        // Shadow rays from one primitive share a walk; from several, they start from a patch
        // of surface that, on a fine mesh, overlaps many small leaves, all of which the packet
        // would enter (see the performance notes).
        let mut lit = seen.as_flattened().iter().filter_map(|s| match s {
            Seen::Surface(sp, _) => Some(sp.hit),
            Seen::Colour(_) => None,
        });
        let first = lit.next()?;
        if !lit.all(|p| p.same_primitive(&first)) {
            return None;
        }
        let mut blocked = [[0; G]; MAX_PACKED_LIGHTS];
        for (light, blocked) in blocked.iter_mut().enumerate().take(self.lights.len()) {
            let mut rays = [[Ray::new(Vec3::ZERO, Vec3::Z); 4]; G];
            let mut distances = [[0.0; 4]; G];
            let mut active = [0; G];
            for g in 0..G {
                for r in 0..4 {
                    if let Some(s) = &shadows[g][r][light] {
                        (rays[g][r], distances[g][r]) = (s.ray, s.distance);
                        active[g] |= 1 << r;
                    }
                }
            }
            *blocked = bvh.occluded_rows(&rays, &distances, active);
        }
        Some(blocked)
    }

    // Where an exercise's picture hands in the first hit, or what the ray shows.
    /// The radiance along camera ray `ray` given what it meets first, `hit`: `trace` with the
    /// nearest hit found elsewhere (an exercise's own ray test).
    pub fn trace_from_hit(&self, ray: &Ray, hit: Option<WorldHit>) -> Vec3 {
        crate::ray_path!();
        self.trace_from_seen(ray, self.surface(ray, hit))
    }

    /// The radiance along camera ray `ray` given what it shows, `seen` (from `surface`, then
    /// changed: an exercise's own barycentrics or shading normal).
    pub fn trace_from_seen(&self, ray: &Ray, seen: Seen) -> Vec3 {
        crate::ray_path!();
        self.radiance_seen(ray, 0, seen, &mut PathLog::default())
    }
}

/// Hanika's shading point for shadow rays (Ray Tracing Gems II, 2021): the flat hit `p` lifted
/// by each corner's tangent plane it lies below, blended by the barycentrics `bary`, so that on
/// convex parts shadow rays leave from above the neighbouring facets, not through them.
#[inline]
pub fn terminator_point(p: Vec3, bary: [f32; 3], corners: [Vec3; 3], normals: [Vec3; 3]) -> Vec3 {
    crate::ray_path!();
    (0..3).fold(p, |lifted, k| {
        let below = (p - corners[k]).dot(normals[k]).min(0.0);
        lifted - bary[k] * below * normals[k]
    })
}
