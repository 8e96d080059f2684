//! A scene: one mesh on a ground plane under point lights, seen by a camera. Nothing more.

use crate::bvh::Bvh;
use crate::camera::Camera;
use crate::material::Phong;
use crate::mesh::{Bounds, Mesh};
use crate::normals::{corner_normals, Weighting};
use crate::ray::{offset_ray_origin, Ray};
use crate::shading::{surface_point, Normals, SurfacePoint};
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
}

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
        let mesh_hit = self.bvh.intersect(ray, f32::INFINITY);
        let ground_t = self.ground.and_then(|g| ground_distance(&g, ray));
        match (mesh_hit, ground_t) {
            (Some(h), g) if g.is_none_or(|g| h.hit.t <= g) => {
                let sp = surface_point(&self.mesh, &h, ray, self.normals());
                match self.shader {
                    Shader::FaceNormalColor => {
                        // The raw face normal, unflipped: inward faces show their true colour.
                        let n = if sp.front_face {
                            sp.geometric_normal
                        } else {
                            -sp.geometric_normal
                        };
                        (n + Vec3::ONE) * 0.5
                    }
                    Shader::Phong => self.shade(&sp, ray, &self.material),
                }
            }
            (_, Some(t)) if self.shader == Shader::Phong => {
                let g = self.ground.expect("a ground distance comes from a ground");
                let p = ray.at(t);
                let checker = ((p.x / g.square).floor() + (p.z / g.square).floor()) as i64 & 1;
                let material = Phong {
                    color: g.colors[checker as usize],
                    specular: 0.0,
                    ..Phong::GLAZED
                };
                let sp = SurfacePoint {
                    position: Vec3::new(p.x, g.height, p.z),
                    geometric_normal: Vec3::Y,
                    shading_normal: Vec3::Y,
                    triangle: u32::MAX,
                    barycentric: [1.0, 0.0, 0.0],
                    front_face: ray.direction.y < 0.0,
                };
                self.shade(&sp, ray, &material)
            }
            _ => sky(ray.direction),
        }
    }

    /// Phong lighting at a surface point: ambient plus each light it can see.
    fn shade(&self, sp: &SurfacePoint, ray: &Ray, m: &Phong) -> Vec3 {
        let to_eye = -ray.direction.normalize();
        let mut color = m.ambient * m.color;
        // Shadow rays leave from just above the geometric surface (never the shading one).
        let origin = offset_ray_origin(sp.position, sp.geometric_normal);
        for light in &self.lights {
            let to_light = light.position - origin;
            let distance = to_light.length();
            let l = to_light / distance;
            if sp.shading_normal.dot(l) <= 0.0 {
                continue;
            }
            if self.occluded(&Ray::new(origin, l), distance) {
                continue;
            }
            color += m.direct(sp.shading_normal, l, to_eye) * light.intensity;
        }
        color
    }

    /// Whether the mesh or the ground blocks `ray` before `distance`.
    pub fn occluded(&self, ray: &Ray, distance: f32) -> bool {
        let ground = self
            .ground
            .and_then(|g| ground_distance(&g, ray))
            .is_some_and(|t| t < distance && ray.origin.y > self.ground.unwrap().height + 1e-4);
        ground || self.bvh.occluded(ray, distance)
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
