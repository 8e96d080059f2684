//! The integrator: the radiance arriving along a ray (`Scene::trace`). A camera ray meets the
//! nearest of the mesh, the props and the ground; the hit becomes a surface point, lit by each
//! light its shadow ray reaches, blended with a mirror reflection traced the same way. Here too
//! is where those secondary rays leave the surface (chapter 6): far enough off that they do not
//! hit it again, and bent so that interpolated normals do not send them into it.

use crate::render::material::Phong;
use crate::render::props::sky;
use crate::render::scene::{Light, Scene, Shader};
use crate::render::surface_point::{gamma, world_point, Prim, SurfacePoint};
use crate::trace::bvh::Bvh;
use crate::trace::ray::{offset_ray_origin, Ray};
use crate::trace::triangle::{intersect_watertight, WatertightRay};
use crate::trace::world::WorldHit;
use glam::Vec3;

/// The most reflections a path follows unless told otherwise.
pub const DEFAULT_DEPTH: u32 = 4;

/// How paths are followed: the integrator's settings, apart from the scene's contents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Integrator {
    /// The most reflections a path follows (`--depth`).
    pub max_depth: u32,
    /// How secondary rays leave a surface.
    pub offset: RayOffset,
    /// Bend reflections that point below the geometric surface back above it.
    pub bend_reflections: bool,
    /// Where shadow rays from mesh hits start.
    pub terminator: Terminator,
    /// Never let a secondary ray hit what it leaves: the oracle chapter 6's acne count
    /// compares against (a flat triangle or a convex sphere cannot truly be met again).
    pub exclude_own: bool,
    /// Count in the path log the secondary rays that meet the triangle or sphere they leave
    /// (`PathLog::own_met`): the oracle traces the same path wherever none does, so chapter 6
    /// re-traces only the other pixels. Costs one triangle or sphere test per shadow ray.
    pub count_own: bool,
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator {
            max_depth: DEFAULT_DEPTH,
            offset: RayOffset::ErrorBound,
            bend_reflections: true,
            terminator: Terminator::Flat,
            exclude_own: false,
            count_own: false,
        }
    }
}

/// What a path's secondary rays did: chapter 6 counts pixels by these.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PathLog {
    /// Reflections whose mirror direction pointed below the geometric surface.
    pub below_surface: u32,
    /// Reflection rays whose first hit was the triangle they left.
    pub self_hits: u32,
    /// With `Integrator::count_own`, on a triangle mesh: reflection rays whose nearest mesh
    /// hit is the triangle they left or that hit the sphere they left, and shadow rays the
    /// triangle or sphere they leave blocks. Where it is 0, `exclude_own` changes nothing: a
    /// nearest hit or a blocker that is not the excluded one stays the answer.
    pub own_met: u32,
    /// Reflections within `BENT_MIN_COS` of the geometric surface or below it, bent or not:
    /// the ones `bend_reflections` changes. Where it is 0 the path is the same either way.
    pub grazing: u32,
    /// With `Integrator::count_own`: how far the offset moves the origin of secondary rays
    /// off the camera ray's hit on the world (mesh or exact surface; `None` where it misses the
    /// world), measured along the geometric normal. Chapter 6's `mean_offset`.
    pub primary_offset: Option<f32>,
}

/// The first thing a ray meets, and where.
#[derive(Clone, Copy)]
enum Nearest {
    World(WorldHit),
    Sphere(usize, f32),
    Ground(f32),
}

impl Scene {
    /// The radiance (linear RGB) arriving along `ray`.
    pub fn trace(&self, ray: &Ray) -> Vec3 {
        self.trace_logged(ray, &mut PathLog::default())
    }

    /// `trace`, recording what its secondary rays did in `log`.
    pub fn trace_logged(&self, ray: &Ray, log: &mut PathLog) -> Vec3 {
        self.radiance(ray, 0, None, log)
    }

    /// The radiance along `ray`, which leaves `leaving` (`None`: the camera) after `depth`
    /// reflections.
    fn radiance(&self, ray: &Ray, depth: u32, leaving: Option<Prim>, log: &mut PathLog) -> Vec3 {
        let nearest = self.nearest(ray, leaving, log);
        self.radiance_at(ray, depth, nearest, log)
    }

    /// The radiance (linear RGB) along each of four camera rays, traced as one packet
    /// (`trace_rows`): the same as four calls of `trace`, bit for bit. Worlds that are not a
    /// triangle mesh trace the rays one by one.
    pub fn trace4(&self, rays: &[Ray; 4]) -> [Vec3; 4] {
        let [colours] = self.trace_rows(std::array::from_ref(rays));
        colours
    }

    /// `trace4` for `G` rows of four camera rays (a 4 × 4 tile: `G` = 4): one walk for all
    /// their hits, and one per light for the shadow rays from those hits
    /// (`Bvh::occluded_rows`). The same as calls of `trace`, bit for bit.
    pub fn trace_rows<const G: usize>(&self, rows: &[[Ray; 4]; G]) -> [[Vec3; 4]; G] {
        self.trace_rows_logged(rows)
            .map(|row| row.map(|(colour, _)| colour))
    }

    /// `trace_rows`, with what each ray's secondary rays did: the same as calls of
    /// `trace_logged`.
    pub fn trace_rows_logged<const G: usize>(
        &self,
        rows: &[[Ray; 4]; G],
    ) -> [[(Vec3, PathLog); 4]; G] {
        let Some(bvh) = self.world.bvh() else {
            return rows.each_ref().map(|row| {
                row.each_ref().map(|r| {
                    let mut log = PathLog::default();
                    (self.trace_logged(r, &mut log), log)
                })
            });
        };
        let hits = bvh.intersect_rows(rows, f32::INFINITY);
        // Plain loops over the tile: nested array closures were left as calls (see
        // `tile_rays`).
        let mut out = [[(Vec3::ZERO, PathLog::default()); 4]; G];
        let mut surfaces = [[Surface::Shown(Vec3::ZERO); 4]; G];
        let mut origins = [[Vec3::ZERO; 4]; G];
        // Each lit hit's shadow rays, made once for the packets and the lighting alike (with
        // more lights than that, made where they are used).
        let packed = self.lights.len() <= MAX_PACKED_LIGHTS;
        let mut shadows = [[[None; MAX_PACKED_LIGHTS]; 4]; G];
        for g in 0..G {
            for r in 0..4 {
                let (ray, log) = (&rows[g][r], &mut out[g][r].1);
                // A camera ray leaves nothing, so nothing is excluded: `nearest`'s hit.
                let mesh_hit = hits[g][r].map(WorldHit::Triangle);
                let nearest = self.nearest_given(ray, None, log, mesh_hit);
                surfaces[g][r] = self.surface(ray, nearest);
                if let Surface::Lit(sp, _) = &surfaces[g][r] {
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
                *colour = match &surfaces[g][r] {
                    Surface::Shown(colour) => *colour,
                    Surface::Lit(sp, m) => {
                        let shadow = |light: usize| match packed {
                            true => shadows[g][r][light],
                            false => self.shadow_ray(sp, origins[g][r], &self.lights[light]),
                        };
                        let occluded = |light: usize, s: &ShadowRay| match &blocked {
                            Some(blocked) => {
                                self.props_block(&s.ray, s.distance, sp.prim)
                                    || blocked[light][g] & (1 << r) != 0
                            }
                            None => self.occluded(&s.ray, s.distance, sp.prim),
                        };
                        let d = ray.direction.normalize();
                        let local = self.shade_given(sp, d, m, log, shadow, occluded);
                        self.mirrored(d, 0, sp, m, local, log)
                    }
                };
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
        surfaces: &[[Surface; 4]; G],
        shadows: &[[[Option<ShadowRay>; MAX_PACKED_LIGHTS]; 4]; G],
    ) -> Option<[[u32; G]; MAX_PACKED_LIGHTS]> {
        if self.lights.len() > MAX_PACKED_LIGHTS || self.integrator.exclude_own {
            return None;
        }
        // Shadow rays leaving different primitives start from a patch of surface which, on a
        // fine mesh, overlaps many small leaves: bounded together, the packet would enter all
        // of them (17.6 leaves per packet against 0.73 per ray on the teapot at n = 64, twice
        // as slow as single rays). Rays leaving one triangle, sphere or the ground share a walk.
        let mut lit = surfaces.as_flattened().iter().filter_map(|s| match s {
            Surface::Lit(sp, _) => Some(sp.prim),
            Surface::Shown(_) => None,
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

    /// What `ray` shows where it meets `nearest`: a colour (the sky, or a shader that is not
    /// lit), or a surface point to light and its material.
    fn surface(&self, ray: &Ray, nearest: Option<Nearest>) -> Surface {
        let Some(nearest) = nearest else {
            return Surface::Shown(sky(ray.direction));
        };
        match nearest {
            Nearest::World(hit) => {
                let sp = world_point(&self.world, &hit, ray, &self.normals);
                if self.shader == Shader::FaceNormalColor {
                    // The raw face normal, unflipped: inward faces show their true colour.
                    let n = if sp.front_face {
                        sp.geometric_normal
                    } else {
                        -sp.geometric_normal
                    };
                    return Surface::Shown((n + Vec3::ONE) * 0.5);
                }
                Surface::Lit(sp, self.material)
            }
            Nearest::Sphere(i, t) => {
                let s = &self.props.spheres[i];
                Surface::Lit(s.surface_point(ray, t, i), s.material)
            }
            Nearest::Ground(t) => {
                let g = self
                    .props
                    .ground
                    .expect("a ground distance comes from a ground");
                let (sp, m) = g.surface_point(ray, t);
                Surface::Lit(sp, m)
            }
        }
    }

    /// `radiance` once the first thing the ray meets is known.
    fn radiance_at(
        &self,
        ray: &Ray,
        depth: u32,
        nearest: Option<Nearest>,
        log: &mut PathLog,
    ) -> Vec3 {
        match self.surface(ray, nearest) {
            Surface::Shown(colour) => colour,
            Surface::Lit(sp, material) => {
                let d = ray.direction.normalize();
                let local = self.shade(&sp, d, &material, log);
                self.mirrored(d, depth, &sp, &material, local, log)
            }
        }
    }

    /// The lit colour `local` at `sp`, seen along the unit direction `d`, blended with what
    /// the mirror reflection sees.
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
            let r = reflect(d, sp.shading_normal);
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
    fn nearest(&self, ray: &Ray, leaving: Option<Prim>, log: &mut PathLog) -> Option<Nearest> {
        let (t_min, exclude) = self.own_exclusion(ray.origin, leaving);
        let mesh_hit = self.world.intersect(ray, t_min, f32::INFINITY, exclude);
        self.nearest_given(ray, leaving, log, mesh_hit)
    }

    /// `nearest`, given what the ray meets in the world: the props may still be nearer.
    fn nearest_given(
        &self,
        ray: &Ray,
        leaving: Option<Prim>,
        log: &mut PathLog,
        mesh_hit: Option<WorldHit>,
    ) -> Option<Nearest> {
        if leaving.is_none() && self.integrator.count_own {
            log.primary_offset = mesh_hit.map(|hit| self.primary_offset(ray, &hit));
        }
        if let Some(WorldHit::Triangle(h)) = mesh_hit {
            if Some(h.triangle) == leaving.and_then(|p| p.triangle()) {
                log.self_hits += 1;
                log.own_met += self.integrator.count_own as u32;
            }
        }
        let mut best = mesh_hit.map(|h| (h.t(), Nearest::World(h)));
        if self.shader != Shader::Phong {
            return best.map(|(_, n)| n);
        }
        for (i, sphere) in self.props.spheres.iter().enumerate() {
            if self.integrator.exclude_own && leaving == Some(Prim::Sphere(i)) {
                continue;
            }
            if let Some(t) = sphere.intersect(ray, best.map_or(f32::INFINITY, |b| b.0)) {
                if leaving == Some(Prim::Sphere(i)) {
                    log.own_met += self.integrator.count_own as u32;
                }
                best = Some((t, Nearest::Sphere(i, t)));
            }
        }
        if let Some(t) = self.props.ground.and_then(|g| g.distance(ray)) {
            // The mesh wins a tie: the teapot stands on the ground.
            if best.is_none_or(|b| t < b.0) {
                best = Some((t, Nearest::Ground(t)));
            }
        }
        best.map(|(_, n)| n)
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
    /// nearest distance it may hit the world at, and a triangle it may not hit. A flat triangle
    /// cannot truly be met again, so it is excluded whole; a curved exact surface can (a
    /// concave patch, the spout where it meets the body), so only the start's own
    /// neighbourhood on its own patch is: `OWN_NEIGHBOURHOOD` of the object's size, plus a
    /// few ulps of the start (other patches are never excluded).
    fn own_exclusion(&self, origin: Vec3, leaving: Option<Prim>) -> (f32, Option<u32>) {
        if !self.integrator.exclude_own {
            return (0.0, None);
        }
        match leaving {
            Some(Prim::Triangle { index, .. }) => (0.0, Some(index)),
            Some(prim @ (Prim::Patch { .. } | Prim::Shape)) => {
                let size = self.world.size();
                let ulps = 2.0 * f32::EPSILON * origin.abs().max_element();
                let patch = match prim {
                    Prim::Patch { index, .. } => Some(index),
                    _ => None,
                };
                (OWN_NEIGHBOURHOOD * size + ulps, patch)
            }
            _ => (0.0, None),
        }
    }

    /// Phong lighting at a surface point seen along the unit direction `d`: ambient plus each
    /// light it can see.
    fn shade(&self, sp: &SurfacePoint, d: Vec3, m: &Phong, log: &mut PathLog) -> Vec3 {
        let origin = self.shadow_origin(sp);
        self.shade_given(
            sp,
            d,
            m,
            log,
            |light| self.shadow_ray(sp, origin, &self.lights[light]),
            |_, shadow| self.occluded(&shadow.ray, shadow.distance, sp.prim),
        )
    }

    /// `shade`, given `shadow(light)`, the shadow ray toward light number `light`
    /// (`shadow_ray`), and `occluded(light, shadow ray)`, whether it is blocked.
    fn shade_given(
        &self,
        sp: &SurfacePoint,
        d: Vec3,
        m: &Phong,
        log: &mut PathLog,
        shadow: impl Fn(usize) -> Option<ShadowRay>,
        occluded: impl Fn(usize, &ShadowRay) -> bool,
    ) -> Vec3 {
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
            color += m.direct(sp.shading_normal, s.to_light, to_eye) * light.intensity;
        }
        color
    }

    /// The shadow ray from `origin` (`shadow_origin(sp)`) to `light`; `None` where the surface
    /// faces away from the light, which then adds nothing.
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
    pub fn self_shadowed(&self, sp: &SurfacePoint, l: Vec3) -> bool {
        self.integrator.terminator == Terminator::Flat && sp.geometric_normal.dot(l) <= 0.0
    }

    /// Where shadow rays from `sp` start: just above the geometric surface (never the shading
    /// one), at the flat hit or, with `Terminator::Hanika`, at the point lifted towards the
    /// smooth surface.
    pub fn shadow_origin(&self, sp: &SurfacePoint) -> Vec3 {
        let p = match (self.integrator.terminator, self.normals.corners(), sp.prim) {
            (Terminator::Hanika, Some(corners), Prim::Triangle { index, barycentric }) => {
                let side = if sp.front_face { 1.0 } else { -1.0 };
                let normals = corners[index as usize].map(|n| n * side);
                let triangle = self.mesh().corners(index as usize);
                terminator_point(sp.position, barycentric, triangle, normals)
            }
            _ => sp.position,
        };
        // Hanika's point is a blend of exact-ish terms; bound it like the hit itself.
        self.integrator.offset.apply(
            p,
            sp.geometric_normal,
            sp.position_error + gamma(3) * (p - sp.position).abs(),
        )
    }

    /// Whether `leaving` itself, a triangle of this mesh or a sphere, blocks `ray` before
    /// `distance`: the test the hierarchy or the sphere does, on that one primitive.
    fn blocks_itself(&self, ray: &Ray, distance: f32, leaving: Prim) -> bool {
        match leaving {
            Prim::Triangle { index, .. } if self.world.bvh().is_some() => {
                let [a, b, c] = self.mesh().corners(index as usize);
                intersect_watertight(&WatertightRay::new(ray), index, a, b, c, distance).is_some()
            }
            Prim::Sphere(i) => self.props.spheres[i].intersect(ray, distance).is_some(),
            _ => false,
        }
    }

    /// Whether the mesh, a sphere or the ground blocks `ray` (leaving `leaving`) before
    /// `distance`. With `exclude_own`, `leaving` itself never does.
    pub fn occluded(&self, ray: &Ray, distance: f32, leaving: Prim) -> bool {
        let (t_min, exclude) = self.own_exclusion(ray.origin, Some(leaving));
        self.props_block(ray, distance, leaving)
            || self.world.occluded(ray, t_min, distance, exclude)
    }

    /// Whether the ground or a sphere blocks `ray` (leaving `leaving`) before `distance`.
    fn props_block(&self, ray: &Ray, distance: f32, leaving: Prim) -> bool {
        let exclude_own = self.integrator.exclude_own;
        let ground = self.props.ground.is_some_and(|g| {
            ray.origin.y > g.height && g.distance(ray).is_some_and(|t| t < distance)
        });
        ground
            || self.props.spheres.iter().enumerate().any(|(i, s)| {
                !(exclude_own && leaving == Prim::Sphere(i)) && s.intersect(ray, distance).is_some()
            })
    }
}

/// A shadow ray toward one light (`Scene::shadow_ray`).
#[derive(Clone, Copy)]
struct ShadowRay {
    /// From the shadow origin toward the light.
    ray: Ray,
    /// From the origin to the light.
    distance: f32,
    /// The unit direction from the hit itself to the light: what the lighting uses (only the
    /// shadow ray leaves from the offset origin).
    to_light: Vec3,
}

/// What a ray shows where it meets something: a colour already, or a surface point to light.
#[derive(Clone, Copy)]
enum Surface {
    Shown(Vec3),
    Lit(SurfacePoint, Phong),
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

/// The acne oracle's neighbourhood of a point on the exact surface, as a fraction of the
/// object's size: secondary rays that hit the world nearer than this to where they start are
/// ignored. Far above the rounding of a point near the origin (1e-7); a real second crossing
/// this near (where the spout meets the body, a ray leaving within 1e-5 of the seam) is rare.
pub const OWN_NEIGHBOURHOOD: f32 = 1e-5;

/// Where shadow rays from a mesh hit start.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Terminator {
    /// At the flat hit: coarse smooth meshes get a jagged shadow terminator.
    #[default]
    Flat,
    /// At Hanika's point, lifted towards the smooth surface (Ray Tracing Gems II, 2021).
    Hanika,
}

/// The naive comparison's fixed offset, in scene units: right at the origin, far too small at 1e5.
pub const NAIVE_EPSILON: f32 = 1e-4;

/// How far a secondary ray's origin is moved off the surface it leaves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum RayOffset {
    /// pbrt-v4's offset (Pharr, Jakob & Humphreys, §6.8.6): just past a bound on the hit
    /// point's rounding error, projected on the normal. Robust, and the tightest here.
    #[default]
    ErrorBound,
    /// Wächter & Binder's offset, a fixed 256 ulps of the point: robust, but 20 to 30 times
    /// further off the surface than it needs to be (2 units at 1e5).
    WaechterBinder,
    /// A fixed `NAIVE_EPSILON` along the normal, as most first ray tracers (and the tutorial) do.
    Naive,
}

impl RayOffset {
    /// Moves `p` off its surface to the side of the unit geometric normal `n`; `error`
    /// bounds the rounding error of each coordinate of `p` (used by `ErrorBound`).
    pub fn apply(self, p: Vec3, n: Vec3, error: Vec3) -> Vec3 {
        match self {
            RayOffset::WaechterBinder => offset_ray_origin(p, n),
            RayOffset::ErrorBound => offset_past_error(p, n, error),
            RayOffset::Naive => p + NAIVE_EPSILON * n,
        }
    }
}

/// pbrt-v4's `OffsetRayOrigin`: move `p` along `n` by the error box's extent in that
/// direction, then one more float away on each axis so the rounding of the sum cannot undo it.
pub fn offset_past_error(p: Vec3, n: Vec3, error: Vec3) -> Vec3 {
    let offset = n * n.abs().dot(error);
    let moved = p + offset;
    let away = |x: f32, o: f32| -> f32 {
        if o > 0.0 {
            next_float_up(x)
        } else if o < 0.0 {
            -next_float_up(-x)
        } else {
            x
        }
    };
    Vec3::new(
        away(moved.x, offset.x),
        away(moved.y, offset.y),
        away(moved.z, offset.z),
    )
}

/// The smallest f32 greater than `x` (finite `x`).
fn next_float_up(x: f32) -> f32 {
    if x == 0.0 {
        return f32::from_bits(1);
    }
    let bits = x.to_bits();
    f32::from_bits(if x > 0.0 { bits + 1 } else { bits - 1 })
}

/// The mirror direction of `d` about the unit normal `n` (`d` need not be unit).
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    d - 2.0 * d.dot(n) * n
}

/// The smallest cosine a bent reflection keeps with the geometric surface: just above it.
pub const BENT_MIN_COS: f32 = 1e-3;

/// A reflected unit direction `r` that points below the geometric surface (unit normal `n_g`,
/// on the side the ray came from), bent back to graze just above it; others unchanged.
/// Bending rather than mirroring keeps the reflection continuous with neighbouring pixels
/// (the adaptation Iray makes; Keller et al., "The Iray Light Transport Simulation and
/// Rendering System", 2017).
pub fn bend_above(r: Vec3, n_g: Vec3) -> Vec3 {
    let cos = r.dot(n_g);
    if clears_the_bend(cos) {
        return r;
    }
    (r + (BENT_MIN_COS - cos) * n_g)
        .try_normalize()
        .unwrap_or(n_g)
}

/// Whether `bend_above` keeps a reflection with cosine `cos` to the geometric normal as it is
/// (`PathLog::grazing` counts the others).
fn clears_the_bend(cos: f32) -> bool {
    cos >= BENT_MIN_COS
}

/// Hanika's shading point for shadow rays ("Hacking the Shadow Terminator", Ray Tracing Gems
/// II, 2021): the flat hit `p` (barycentrics `bary` of corners `corners`) lifted towards the
/// smooth surface the corner normals describe. Each corner's tangent plane lifts `p` if `p`
/// lies below it; the lifts are blended by the barycentrics. Convex regions move outwards, so
/// shadow rays leave from above the neighbouring facets instead of through them.
pub fn terminator_point(p: Vec3, bary: [f32; 3], corners: [Vec3; 3], normals: [Vec3; 3]) -> Vec3 {
    (0..3).fold(p, |lifted, k| {
        let below = (p - corners[k]).dot(normals[k]).min(0.0);
        lifted - bary[k] * below * normals[k]
    })
}
