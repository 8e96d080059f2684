//! The exact surface a mesh approximates, so that any hit can be compared with the truth.

use crate::geometry::bezier::BicubicPatch;
use crate::geometry::bounds::Bounds;
use glam::{Vec2, Vec3};
use std::f64::consts::PI;
use std::sync::{Arc, Mutex, Weak};

/// What is known of the surface behind a mesh.
#[derive(Debug, Clone, Default)]
pub enum Surface {
    /// A mesh from a file: no exact normals.
    #[default]
    Unknown,
    /// A sphere.
    Sphere {
        /// Its centre.
        center: Vec3,
        /// Its radius.
        radius: f32,
    },
    /// A torus around the y axis through `center`.
    Torus {
        /// Its centre.
        center: Vec3,
        /// Distance from the centre to the tube's centre line.
        major: f32,
        /// The tube's radius.
        minor: f32,
    },
    /// Bézier patches: each triangle comes from one patch, with (u, v) at its corners.
    Patches {
        /// The patches, in world coordinates.
        patches: Arc<Vec<BicubicPatch>>,
        /// The patch of each triangle.
        triangle_patch: Vec<u16>,
        /// Patch parameters at each triangle's corners.
        corner_uv: Vec<[Vec2; 3]>,
    },
}

impl Surface {
    /// The exact unit normal at a hit on `triangle` with barycentrics `b` at point `p`, or `None`
    /// when the surface is unknown. Patches use the barycentric blend of the corners' (u, v).
    pub fn normal_at(&self, triangle: usize, b: [f32; 3], p: Vec3) -> Option<Vec3> {
        crate::ray_path!();
        match self {
            Surface::Unknown => None,
            Surface::Sphere { center, .. } => (p - *center).try_normalize(),
            Surface::Torus { center, major, .. } => {
                let q = p - *center;
                let ring = Vec3::new(q.x, 0.0, q.z).try_normalize()? * *major;
                (q - ring).try_normalize()
            }
            Surface::Patches {
                patches,
                triangle_patch,
                corner_uv,
            } => {
                let uv = corner_uv[triangle];
                let at = uv[0] * b[0] + uv[1] * b[1] + uv[2] * b[2];
                let patch = &patches[triangle_patch[triangle] as usize];
                Some(patch.normal(at.x as f64, at.y as f64).as_vec3())
            }
        }
    }

    /// The surface scaled by `scale` about the origin, then moved by `offset` (`scale` > 0).
    pub fn transformed(&self, scale: f32, offset: Vec3) -> Surface {
        crate::ray_path!();
        match self {
            Surface::Unknown => Surface::Unknown,
            Surface::Sphere { center, radius } => Surface::Sphere {
                center: *center * scale + offset,
                radius: radius * scale,
            },
            Surface::Torus {
                center,
                major,
                minor,
            } => Surface::Torus {
                center: *center * scale + offset,
                major: major * scale,
                minor: minor * scale,
            },
            Surface::Patches {
                patches,
                triangle_patch,
                corner_uv,
            } => {
                let (s, o) = (scale as f64, offset.as_dvec3());
                let moved = patches
                    .iter()
                    .map(|p| BicubicPatch {
                        points: p.points.map(|row| row.map(|q| q * s + o)),
                    })
                    .collect();
                Surface::Patches {
                    patches: Arc::new(moved),
                    triangle_patch: triangle_patch.clone(),
                    corner_uv: corner_uv.clone(),
                }
            }
        }
    }

    /// The exact area of the surface, when it is known (the limit the meshes' areas approach).
    pub fn exact_area(&self) -> Option<f64> {
        crate::ray_path!();
        match self {
            Surface::Unknown => None,
            Surface::Sphere { radius, .. } => Some(4.0 * PI * (*radius as f64).powi(2)),
            Surface::Torus { major, minor, .. } => {
                Some(4.0 * PI * PI * *major as f64 * *minor as f64)
            }
            Surface::Patches { patches, .. } => Some(patches.iter().map(|p| p.area(8)).sum()),
        }
    }

    /// The exact surface's bounds: a sphere's and a torus's (about the y axis) in closed form,
    /// the patches' sampled 64 × 64 each; `None` when the surface is unknown.
    pub fn exact_bounds(&self) -> Option<Bounds> {
        crate::ray_path!();
        let patches = match self {
            Surface::Unknown => return None,
            Surface::Sphere { center, radius } => {
                let r = Vec3::splat(*radius);
                return Some(Bounds {
                    min: *center - r,
                    max: *center + r,
                });
            }
            Surface::Torus {
                center,
                major,
                minor,
            } => {
                let r = Vec3::new(major + minor, *minor, major + minor);
                return Some(Bounds {
                    min: *center - r,
                    max: *center + r,
                });
            }
            Surface::Patches { patches, .. } => patches,
        };
        // Every scene framing a patch surface asks (chapter 11's planner builds hundreds on one
        // teapot, and sampling took a third of its time): the last set's bounds are kept, keyed
        // by its allocation, which the weak pointer keeps from being reused.
        static LAST: Mutex<Option<(Weak<Vec<BicubicPatch>>, Bounds)>> = Mutex::new(None);
        let mut last = LAST.lock().unwrap_or_else(|e| e.into_inner());
        match &*last {
            Some((set, bounds)) if std::ptr::eq(set.as_ptr(), Arc::as_ptr(patches)) => {
                Some(*bounds)
            }
            _ => {
                let bounds = sampled_bounds(patches);
                *last = Some((Arc::downgrade(patches), bounds));
                Some(bounds)
            }
        }
    }

    /// Keeps the per-triangle data of the triangles marked `true`.
    pub fn retain_triangles(&mut self, keep: &[bool]) {
        crate::ray_path!();
        if let Surface::Patches {
            triangle_patch,
            corner_uv,
            ..
        } = self
        {
            let mut k = keep.iter();
            triangle_patch.retain(|_| *k.next().unwrap());
            let mut k = keep.iter();
            corner_uv.retain(|_| *k.next().unwrap());
        }
    }
}

/// The bounds of patches sampled on a 65 × 65 grid each.
fn sampled_bounds(patches: &[BicubicPatch]) -> Bounds {
    let (mut min, mut max) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
    for patch in patches {
        for i in 0..=64 {
            for j in 0..=64 {
                let p = patch.evaluate(i as f64 / 64.0, j as f64 / 64.0).0.as_vec3();
                (min, max) = (min.min(p), max.max(p));
            }
        }
    }
    Bounds { min, max }
}
