//! A scene: one mesh on a ground plane under point lights, seen by a camera, with sphere
//! props for the mirror to show (chapter 6). How a ray's radiance is found.

use crate::bvh::Bvh;
use crate::bvh::MeshHit;
use crate::camera::Camera;
use crate::material::Phong;
use crate::mesh::{Bounds, Mesh};
use crate::normals::{corner_normals, Weighting};
use crate::ray::Ray;
use crate::secondary::{bend_above, reflect, terminator_point, RayOffset};
use crate::shading::{gamma, surface_point, Normals, SurfacePoint};
use glam::Vec3;

/// A point light (no falloff, as in the tutorial).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    /// Where it is.
    pub position: Vec3,
    /// Its colour and strength (linear RGB).
    pub intensity: Vec3,
}

/// An infinite checkered plane `y = height` under the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ground {
    /// Its height.
    pub height: f32,
    /// The side of one checker square.
    pub square: f32,
    /// The two square colours.
    pub colors: [Vec3; 2],
}

/// A pixel's primary hit on the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelHit {
    /// The triangle hit.
    pub triangle: usize,
    /// Weights of its corners 0, 1, 2.
    pub barycentric: [f32; 3],
    /// The hit point, rebuilt from the barycentrics.
    pub position: Vec3,
}

/// How corner normals are blended at a hit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// True barycentric coordinates from the intersection.
    #[default]
    Barycentric,
    /// The tutorial's u/v projection (chapter 4).
    Article,
    /// No blend: the exact surface's normal at the hit (a reference; the teapot, sphere and
    /// torus know theirs, other meshes fall back to flat). Not a flag value.
    #[value(skip)]
    Exact,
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
    /// The mesh.
    pub mesh: Mesh,
    /// Its hierarchy.
    pub bvh: Bvh,
    /// Per-corner shading normals; `None` is flat shading.
    pub corner_normals: Option<Vec<[Vec3; 3]>>,
    /// How corner normals are blended: true barycentrics, or the tutorial's u/v.
    pub interpolation: Interpolation,
    /// The camera.
    pub camera: Camera,
    /// Lights (each casts hard shadows).
    pub lights: Vec<Light>,
    /// The ground, if any.
    pub ground: Option<Ground>,
    /// The mesh's material.
    pub material: Phong,
    /// How mesh hits are coloured.
    pub shader: Shader,
    /// Props beside the mesh (chapter 6), each with its own material.
    pub spheres: Vec<Sphere>,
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
}

/// The most reflections a path follows unless told otherwise.
pub const DEFAULT_DEPTH: u32 = 4;

/// Vertical field of view of the standard camera, in degrees.
const FOV_DEG: f32 = 35.0;

impl Scene {
    /// The chapters' standard scene: the mesh on a checkered ground, framed by a camera in
    /// front, slightly right and above, a key light up-left and a dimmer fill light right.
    pub fn standard(mesh: Mesh) -> Scene {
        let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
        let bounds = mesh.bounds();
        let (center, radius) = (bounds.center(), (bounds.extent().length() * 0.5).max(1e-6));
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
            ground: Some(Ground {
                height: bounds.min.y,
                square: radius * 0.5,
                colors: [Vec3::splat(0.75), Vec3::splat(0.55)],
            }),
            material: Phong::GLAZED,
            shader: Shader::Phong,
            spheres: Vec::new(),
            max_depth: DEFAULT_DEPTH,
            offset: RayOffset::ErrorBound,
            bend_reflections: true,
            terminator: Terminator::Flat,
            exclude_own: false,
            corner_normals: None,
            interpolation: Interpolation::Barycentric,
            mesh,
            bvh,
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
        let corners = corner_normals(&mesh, weighting, crease_deg).normals;
        let mut scene = Scene::standard(mesh);
        scene.corner_normals = Some(corners);
        scene.interpolation = interpolation;
        scene
    }

    /// The shading normals in use.
    pub fn normals(&self) -> Normals<'_> {
        match (&self.corner_normals, self.interpolation) {
            (Some(c), Interpolation::Barycentric) => Normals::Interpolated(c),
            (Some(c), Interpolation::Article) => Normals::ArticleUv(c),
            (_, Interpolation::Exact) => Normals::Exact,
            (None, _) => Normals::Flat,
        }
    }

    /// Where the ray through the centre of pixel (`x`, `y`) first meets the mesh (the ground
    /// ignored): for per-pixel measurements.
    pub fn primary_hit(&self, x: u32, y: u32, width: u32, height: u32) -> Option<PixelHit> {
        let ray = self
            .camera
            .ray(x as f32 + 0.5, y as f32 + 0.5, width, height);
        let hit = self.bvh.intersect(&ray, f32::INFINITY)?;
        let triangle = hit.triangle as usize;
        let [a, b, c] = self.mesh.corners(triangle);
        let barycentric = [hit.hit.b0, hit.hit.b1, hit.hit.b2];
        let position = a * barycentric[0] + b * barycentric[1] + c * barycentric[2];
        Some(PixelHit {
            triangle,
            barycentric,
            position,
        })
    }

    /// The radiance (linear RGB) arriving along `ray`.
    pub fn trace(&self, ray: &Ray) -> Vec3 {
        self.trace_logged(ray, &mut PathLog::default())
    }

    /// `trace`, recording what its secondary rays did in `log`.
    pub fn trace_logged(&self, ray: &Ray, log: &mut PathLog) -> Vec3 {
        self.radiance(ray, 0, Prim::Camera, log)
    }

    /// The radiance along `ray`, which leaves `leaving` after `depth` reflections.
    fn radiance(&self, ray: &Ray, depth: u32, leaving: Prim, log: &mut PathLog) -> Vec3 {
        let Some(nearest) = self.nearest(ray, leaving, log) else {
            return sky(ray.direction);
        };
        let (sp, material, prim) = match nearest {
            Nearest::Mesh(h) => {
                let sp = surface_point(&self.mesh, &h, ray, self.normals());
                if self.shader == Shader::FaceNormalColor {
                    // The raw face normal, unflipped: inward faces show their true colour.
                    let n = if sp.front_face {
                        sp.geometric_normal
                    } else {
                        -sp.geometric_normal
                    };
                    return (n + Vec3::ONE) * 0.5;
                }
                (sp, self.material, Prim::Triangle(h.triangle))
            }
            Nearest::Sphere(i, t) => {
                let s = &self.spheres[i];
                let n = (ray.at(t) - s.center).normalize_or(Vec3::Y);
                let front_face = n.dot(ray.direction) < 0.0;
                let n = if front_face { n } else { -n };
                // Back onto the sphere: ray.at(t) is off it by the rounding of t.
                let p = s.center + n * s.radius;
                let sp = exact_point(p, n, front_face, gamma(5) * (s.center.abs() + s.radius));
                (sp, s.material, Prim::Sphere(i))
            }
            Nearest::Ground(t) => {
                let g = self.ground.expect("a ground distance comes from a ground");
                let p = ray.at(t);
                let checker = ((p.x / g.square).floor() + (p.z / g.square).floor()) as i64 & 1;
                let material = Phong {
                    color: g.colors[checker as usize],
                    specular: 0.0,
                    ..Phong::GLAZED
                };
                let sp = exact_point(
                    Vec3::new(p.x, g.height, p.z),
                    Vec3::Y,
                    ray.direction.y < 0.0,
                    // On the plane exactly (y = height); x and z only say where on it.
                    Vec3::ZERO,
                );
                (sp, material, Prim::Ground)
            }
        };
        let local = self.shade(&sp, ray, &material, prim);
        if material.reflectance <= 0.0 {
            return local;
        }
        // Past the depth limit the mirror shows nothing: black, not a guess.
        let mut reflected = Vec3::ZERO;
        if depth < self.max_depth {
            let r = reflect(ray.direction.normalize(), sp.shading_normal);
            if r.dot(sp.geometric_normal) <= 0.0 {
                log.below_surface += 1;
            }
            let r = if self.bend_reflections {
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
            let origin = self.offset.apply(sp.position, side, sp.position_error);
            reflected = self.radiance(&Ray::new(origin, r), depth + 1, prim, log);
        }
        local.lerp(reflected, material.reflectance)
    }

    /// The first thing `ray` meets. With `exclude_own`, never `leaving` itself (the acne oracle).
    fn nearest(&self, ray: &Ray, leaving: Prim, log: &mut PathLog) -> Option<Nearest> {
        let own_triangle = match leaving {
            Prim::Triangle(t) => Some(t),
            _ => None,
        };
        let mesh_hit = match own_triangle {
            Some(t) if self.exclude_own => self.bvh.intersect_excluding(ray, f32::INFINITY, t),
            _ => self.bvh.intersect(ray, f32::INFINITY),
        };
        if mesh_hit.is_some_and(|h| Some(h.triangle) == own_triangle) {
            log.self_hits += 1;
        }
        let mut best = mesh_hit.map(|h| (h.hit.t, Nearest::Mesh(h)));
        if self.shader != Shader::Phong {
            return best.map(|(_, n)| n);
        }
        for (i, sphere) in self.spheres.iter().enumerate() {
            if self.exclude_own && leaving == Prim::Sphere(i) {
                continue;
            }
            if let Some(t) = sphere.intersect(ray, best.map_or(f32::INFINITY, |b| b.0)) {
                best = Some((t, Nearest::Sphere(i, t)));
            }
        }
        if let Some(t) = self.ground.and_then(|g| ground_distance(&g, ray)) {
            // The mesh wins a tie: the teapot stands on the ground.
            if best.is_none_or(|b| t < b.0) {
                best = Some((t, Nearest::Ground(t)));
            }
        }
        best.map(|(_, n)| n)
    }

    /// Phong lighting at a surface point of `prim`: ambient plus each light it can see.
    fn shade(&self, sp: &SurfacePoint, ray: &Ray, m: &Phong, prim: Prim) -> Vec3 {
        let to_eye = -ray.direction.normalize();
        let mut color = m.ambient * m.color;
        let origin = self.shadow_origin(sp, prim);
        for light in &self.lights {
            // Lit as seen from the hit itself; only the shadow ray leaves from `origin`.
            let l = (light.position - sp.position).normalize();
            if sp.shading_normal.dot(l) <= 0.0 || self.self_shadowed(sp, l) {
                continue;
            }
            let to_light = light.position - origin;
            let distance = to_light.length();
            if self.occluded(&Ray::new(origin, to_light / distance), distance, prim) {
                continue;
            }
            color += m.direct(sp.shading_normal, l, to_eye) * light.intensity;
        }
        color
    }

    /// Whether the flat facet itself faces away from the light `l`: then a shadow ray from
    /// the facet cannot reach it. Hanika's lifted point is above the facet, so it is traced.
    pub fn self_shadowed(&self, sp: &SurfacePoint, l: Vec3) -> bool {
        self.terminator == Terminator::Flat && sp.geometric_normal.dot(l) <= 0.0
    }

    /// Where shadow rays from `sp` start: just above the geometric surface (never the shading
    /// one), at the flat hit or, with `Terminator::Hanika`, at the point lifted towards the
    /// smooth surface.
    pub fn shadow_origin(&self, sp: &SurfacePoint, prim: Prim) -> Vec3 {
        let p = match (self.terminator, &self.corner_normals, prim) {
            (Terminator::Hanika, Some(corners), Prim::Triangle(t)) => {
                let side = if sp.front_face { 1.0 } else { -1.0 };
                let normals = corners[t as usize].map(|n| n * side);
                terminator_point(
                    sp.position,
                    sp.barycentric,
                    self.mesh.corners(t as usize),
                    normals,
                )
            }
            _ => sp.position,
        };
        // Hanika's point is a blend of exact-ish terms; bound it like the hit itself.
        self.offset.apply(
            p,
            sp.geometric_normal,
            sp.position_error + gamma(3) * (p - sp.position).abs(),
        )
    }

    /// Whether the mesh, a sphere or the ground blocks `ray` (leaving `leaving`) before
    /// `distance`. With `exclude_own`, `leaving` itself never does.
    pub fn occluded(&self, ray: &Ray, distance: f32, leaving: Prim) -> bool {
        let ground = self.ground.is_some_and(|g| {
            ray.origin.y > g.height && ground_distance(&g, ray).is_some_and(|t| t < distance)
        });
        let sphere = self.spheres.iter().enumerate().any(|(i, s)| {
            !(self.exclude_own && leaving == Prim::Sphere(i))
                && s.intersect(ray, distance).is_some()
        });
        ground
            || sphere
            || match leaving {
                Prim::Triangle(t) if self.exclude_own => {
                    self.bvh.occluded_excluding(ray, distance, t)
                }
                _ => self.bvh.occluded(ray, distance),
            }
    }
}

/// What a ray leaves or meets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Prim {
    /// The camera: a primary ray.
    Camera,
    /// A mesh triangle.
    Triangle(u32),
    /// One of the scene's spheres.
    Sphere(usize),
    /// The ground plane.
    Ground,
}

/// The first thing a ray meets, and where.
#[derive(Clone, Copy)]
enum Nearest {
    Mesh(MeshHit),
    Sphere(usize, f32),
    Ground(f32),
}

/// What a path's secondary rays did: chapter 6 counts pixels by these.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PathLog {
    /// Reflections whose mirror direction pointed below the geometric surface.
    pub below_surface: u32,
    /// Reflection rays whose first hit was the triangle they left.
    pub self_hits: u32,
}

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

/// A sphere prop, exact, so the mirror has something round to show.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    /// Its centre.
    pub center: Vec3,
    /// Its radius.
    pub radius: f32,
    /// Its material.
    pub material: Phong,
}

impl Sphere {
    /// The nearest `t` in `(0, t_max)` where `ray` meets the sphere. The discriminant is
    /// taken from the ray's closest approach, which does not cancel far from the sphere
    /// (Haines et al., "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems 2019).
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        let length = ray.direction.length();
        let d = ray.direction / length;
        let f = ray.origin - self.center;
        let b = -f.dot(d);
        let r2 = self.radius * self.radius;
        let discriminant = r2 - (f + b * d).length_squared();
        if discriminant.is_nan() || discriminant < 0.0 {
            return None;
        }
        let q = b + b.signum() * discriminant.sqrt();
        let (t0, t1) = ((f.length_squared() - r2) / q, q);
        let (near, far) = (t0.min(t1), t0.max(t1));
        let t = if near > 0.0 { near } else { far } / length;
        (t > 0.0 && t < t_max).then_some(t)
    }
}

/// A surface point of an exact shape (sphere, ground), where both normals are `n`.
fn exact_point(position: Vec3, n: Vec3, front_face: bool, position_error: Vec3) -> SurfacePoint {
    SurfacePoint {
        position_error,
        position,
        geometric_normal: n,
        shading_normal: n,
        triangle: u32::MAX,
        barycentric: [1.0, 0.0, 0.0],
        front_face,
    }
}

/// The standard camera for a mesh with these bounds: in front, slightly right and above.
pub fn framing_camera(bounds: Bounds) -> Camera {
    let (center, radius) = (bounds.center(), (bounds.extent().length() * 0.5).max(1e-6));
    // Back off until the bounding sphere nearly fits the field of view: a box's corners
    // are never all in view at once, so 0.8 of the sphere's distance still frames it.
    let distance = radius / (FOV_DEG.to_radians() * 0.5).sin() * 0.8;
    let eye = center + Vec3::new(0.25, 0.5, 1.0).normalize() * distance;
    Camera::look_at(eye, center, Vec3::Y, FOV_DEG)
}

/// Ray parameter where `ray` meets the ground, if it does in front of its origin.
fn ground_distance(g: &Ground, ray: &Ray) -> Option<f32> {
    let t = (g.height - ray.origin.y) / ray.direction.y;
    (t.is_finite() && t > 0.0).then_some(t)
}

/// A soft blue sky, brighter towards the horizon.
pub fn sky(direction: Vec3) -> Vec3 {
    let up = direction.normalize_or_zero().y.clamp(0.0, 1.0);
    Vec3::new(0.78, 0.85, 0.95).lerp(Vec3::new(0.32, 0.45, 0.72), up)
}
