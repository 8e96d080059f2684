//! Camera rays in 4 × 4 tiles: one packet walk of the hierarchy for their hits, and one per
//! light for their shadow rays, then each ray lit and mirrored by the integrator's own steps.
//! The same colours as ray-by-ray tracing, bit for bit.

use crate::render::integrator::{PathLog, Seen};
use crate::render::scene::Scene;
use crate::render::shadow::ShadowRay;
use crate::render::surface_point::{Prim, SurfacePoint};
use crate::trace::bvh::Bvh;
use crate::trace::ray::Ray;
use glam::Vec3;

impl Scene {
    /// The radiance (linear RGB) along each of four camera rays, traced as one packet
    /// (`trace_rows`): the same as four calls of `trace`, bit for bit. Worlds that are not a
    /// triangle mesh trace the rays one by one.
    pub fn trace4(&self, rays: &[Ray; 4]) -> [Vec3; 4] {
        crate::ray_path!();
        let [colours] = self.trace_rows(std::array::from_ref(rays));
        colours
    }

    /// `trace4` for `G` rows of four camera rays (a 4 × 4 tile: `G` = 4): one walk for all
    /// their hits, and one per light for the shadow rays from those hits
    /// (`Bvh::occluded_rows`). The same as calls of `trace`, bit for bit.
    pub fn trace_rows<const G: usize>(&self, rows: &[[Ray; 4]; G]) -> [[Vec3; 4]; G] {
        crate::ray_path!();
        self.trace_rows_logged(rows)
            .map(|row| row.map(|(colour, _)| colour))
    }

    /// `trace_rows`, with what each ray's secondary rays did: the same as calls of
    /// `trace_logged`.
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
        // Plain loops over the tile: nested array closures were left as calls (see
        // `tile_rays`).
        let mut out = [[(Vec3::ZERO, PathLog::default()); 4]; G];
        let mut surfaces = [[Seen::Colour(Vec3::ZERO); 4]; G];
        let mut origins = [[Vec3::ZERO; 4]; G];
        // Each lit hit's shadow rays, made once for the packets and the lighting alike (with
        // more lights than that, made where they are used).
        let packed = self.lights.len() <= MAX_PACKED_LIGHTS;
        let mut shadows = [[[None; MAX_PACKED_LIGHTS]; 4]; G];
        for g in 0..G {
            for r in 0..4 {
                let (ray, log) = (&rows[g][r], &mut out[g][r].1);
                // A camera ray leaves nothing, so nothing is excluded: `nearest`'s hit.
                let hit = self.logged(ray, None, log, hits[g][r]);
                surfaces[g][r] = self.surface(ray, hit);
                if let Seen::Surface(sp, _) = &surfaces[g][r] {
                    let origin = self.shadow_origin(sp);
                    origins[g][r] = origin;
                    if packed {
                        for (light, shadow) in self.lights.iter().zip(&mut shadows[g][r]) {
                            *shadow = self.shadow_ray(sp, origin, light);
                        }
                    }
                }
            }
        }
        let blocked = self.mesh_shadows(bvh, &surfaces, &shadows);
        for g in 0..G {
            for r in 0..4 {
                let (ray, (colour, log)) = (&rows[g][r], &mut out[g][r]);
                let shadow = |sp: &SurfacePoint, light: usize| match packed {
                    true => shadows[g][r][light],
                    false => self.shadow_ray(sp, origins[g][r], &self.lights[light]),
                };
                let occluded = |sp: &SurfacePoint, light: usize, s: &ShadowRay| match &blocked {
                    Some(blocked) => {
                        // The oracle's exclusions never reach here: no sphere is skipped.
                        self.world.props_block(&s.ray, s.distance, None)
                            || blocked[light][g] & (1 << r) != 0
                    }
                    None => self.occluded(&s.ray, s.distance, sp.prim),
                };
                *colour = self.radiance_of(ray, 0, &surfaces[g][r], log, shadow, occluded);
            }
        }
        out
    }

    /// For each light (bit `r` of row `g`), whether the mesh blocks the shadow ray from the
    /// surface `surfaces[g][r]` to it, the rays toward one light traced as one packet; `None`
    /// where shadow rays are not traced this way (more lights than `MAX_PACKED_LIGHTS`, the
    /// acne oracle's exclusions, or lit hits on more than one primitive).
    fn mesh_shadows<const G: usize>(
        &self,
        bvh: &Bvh,
        surfaces: &[[Seen; 4]; G],
        shadows: &[[[Option<ShadowRay>; MAX_PACKED_LIGHTS]; 4]; G],
    ) -> Option<[[u32; G]; MAX_PACKED_LIGHTS]> {
        if self.lights.len() > MAX_PACKED_LIGHTS || self.integrator.exclude_own {
            return None;
        }
        // Shadow rays leaving different primitives start from a patch of surface which, on a
        // fine mesh, overlaps many small leaves: bounded together, the packet would enter all
        // of them (slower than single rays: see the performance notes). Rays leaving one
        // triangle, sphere or the ground share a walk.
        let mut lit = surfaces.as_flattened().iter().filter_map(|s| match s {
            Seen::Surface(sp, _) => Some(sp.prim),
            Seen::Colour(_) => None,
        });
        let first = lit.next()?;
        if !lit.all(|p| same_primitive(&p, &first)) {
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
}

/// Whether `a` and `b` are points of the same triangle, sphere or ground.
fn same_primitive(a: &Prim, b: &Prim) -> bool {
    match (a, b) {
        (Prim::Triangle { index: i, .. }, Prim::Triangle { index: j, .. }) => i == j,
        (Prim::Sphere(i), Prim::Sphere(j)) => i == j,
        (Prim::Ground, Prim::Ground) => true,
        _ => false,
    }
}

/// The most lights whose shadow rays a tile traces as packets (scenes here have one or two).
const MAX_PACKED_LIGHTS: usize = 4;
