//! From a hit to a surface point with two normals: the geometric normal (the face's cross
//! product) and the shading normal (flat: the same; smooth: blended from the corners; exact:
//! the true surface's). Which shading normal a scene uses is one value, `ShadingNormals`.
//! What a ray shows where it meets something (a colour, or the point and its material) is `Seen`.

use crate::geometry::barycentric::{article_blend, article_uv};
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::{corner_normals, Weighting};
use crate::render::material::Phong;
use crate::trace::patches::PatchHit;
use crate::trace::props::{Props, Sphere};
use crate::trace::ray::gamma;
use crate::trace::ray::Ray;
use crate::trace::triangle::TriangleHit;
use crate::trace::world::WorldHit;
use glam::{DVec3, Vec3};
use std::sync::Arc;

/// How corner normals are blended across a triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    /// True barycentric coordinates from the intersection.
    #[default]
    Barycentric,
    /// The tutorial's u/v projection (chapter 4).
    Article,
}

/// Where the shading normal comes from: the one choice a scene makes about normals.
#[derive(Debug, Clone, Default)]
pub enum ShadingNormals {
    /// One normal per triangle, its face's (chapter 2).
    #[default]
    Flat,
    /// Per-corner normals `corners[triangle][k]` blended across each triangle (chapters 3–5).
    Smooth {
        /// The corner normals (shared: scenes that differ only in lights share them).
        corners: Arc<Vec<[Vec3; 3]>>,
        /// How they are blended.
        interpolation: Interpolation,
    },
    /// The exact surface's normal at the hit, where the mesh knows its surface (the teapot,
    /// sphere and torus; other meshes fall back to flat): chapter 7's reference.
    Exact,
}

impl ShadingNormals {
    /// Corner normals summed by `weighting` (kept apart at edges sharper than `crease_deg`, if
    /// given), blended by `interpolation`.
    pub fn smooth(
        mesh: &Mesh,
        weighting: Weighting,
        crease_deg: Option<f32>,
        interpolation: Interpolation,
    ) -> ShadingNormals {
        crate::ray_path!();
        ShadingNormals::Smooth {
            corners: Arc::new(corner_normals(mesh, weighting, crease_deg).normals),
            interpolation,
        }
    }

    /// The corner normals, when smooth.
    pub fn corners(&self) -> Option<&[[Vec3; 3]]> {
        crate::ray_path!();
        match self {
            ShadingNormals::Smooth { corners, .. } => Some(corners),
            _ => None,
        }
    }

    /// The same corner normals blended by `interpolation` (flat and exact stay as they are).
    pub fn blended_by(&self, interpolation: Interpolation) -> ShadingNormals {
        crate::ray_path!();
        match self {
            ShadingNormals::Smooth { corners, .. } => ShadingNormals::Smooth {
                corners: corners.clone(),
                interpolation,
            },
            other => other.clone(),
        }
    }
}

/// The three corners of the triangle `hit` names.
pub fn hit_corners(mesh: &Mesh, hit: &TriangleHit) -> [Vec3; 3] {
    crate::ray_path!();
    mesh.triangles[hit.triangle as usize].map(|v| mesh.positions[v as usize])
}

/// The hit point rebuilt from the barycentrics: exact on the triangle's plane, unlike
/// origin + t·d.
pub fn hit_position(corners: [Vec3; 3], hit: &TriangleHit) -> Vec3 {
    crate::ray_path!();
    let b = hit.barycentric;
    corners[0] * b[0] + corners[1] * b[1] + corners[2] * b[2]
}

/// The unit geometric normal (chapter 1's face normal, normalised) and the unit shading normal
/// at `position` on the triangle `hit` names, both on the side the face normal points to.
/// Cost: one cross product and one normalisation, plus the blend.
pub fn normals_at(
    mesh: &Mesh,
    hit: &TriangleHit,
    position: Vec3,
    normals: &ShadingNormals,
) -> [Vec3; 2] {
    crate::ray_path!();
    let [a, b, c] = hit_corners(mesh, hit);
    // A triangle too small for f32 still gets a direction rather than NaN.
    let geometric = (b - a).cross(c - a).try_normalize().unwrap_or(Vec3::Y);
    [
        geometric,
        shading_normal(mesh, hit, position, geometric, normals),
    ]
}

// ANCHOR: shading_normal
/// The unit shading normal at `position` on the triangle `hit` names, on the side its unit
/// face normal `geometric` points to.
pub fn shading_normal(
    mesh: &Mesh,
    hit: &TriangleHit,
    position: Vec3,
    geometric: Vec3,
    normals: &ShadingNormals,
) -> Vec3 {
    crate::ray_path!();
    let (tri, bary) = (hit.triangle as usize, hit.barycentric);
    let blend = match normals {
        ShadingNormals::Flat => return geometric,
        ShadingNormals::Smooth {
            corners,
            interpolation: Interpolation::Barycentric,
        } => barycentric_blend(corners[tri], bary),
        ShadingNormals::Smooth {
            corners,
            interpolation: Interpolation::Article,
        } => {
            let [na, nb, nc] = corners[tri];
            let [a, b, c] = hit_corners(mesh, hit);
            article_blend(&article_uv(position, a, b, c), na, nb, nc)
        }
        ShadingNormals::Exact => mesh
            .surface
            .normal_at(tri, bary, position)
            .unwrap_or(geometric),
    };
    // A zero-length blend (opposite corner normals) has no direction: use the face's.
    blend.try_normalize().unwrap_or(geometric)
}
// ANCHOR_END: shading_normal

/// Corner normals `[na, nb, nc]` blended by the barycentric weights: not yet of unit length.
pub fn barycentric_blend([na, nb, nc]: [Vec3; 3], weights: [f32; 3]) -> Vec3 {
    crate::ray_path!();
    na * weights[0] + nb * weights[1] + nc * weights[2]
}

/// A shaded point of a surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// Where the ray met the surface.
    pub position: Vec3,
    /// Unit face normal, turned to the side the ray came from.
    pub geometric_normal: Vec3,
    /// Unit normal used for lighting, on the same side as `geometric_normal`.
    pub shading_normal: Vec3,
    /// The hit the point was made from: what it lies on, and where on it.
    pub hit: WorldHit,
    /// Whether the ray hit the side the face normal points to.
    pub front_face: bool,
    /// A bound on the rounding error of each coordinate of `position` (pbrt-v4's, §6.8).
    pub position_error: Vec3,
}

/// What a ray shows where it meets something: a colour already, or a surface point to light.
#[derive(Debug, Clone, Copy)]
pub enum Seen {
    /// A colour that is not lit (the sky, chapter 1's face normals).
    Colour(Vec3),
    /// A surface point, to light with its material.
    Surface(SurfacePoint, Phong),
}

impl SurfacePoint {
    /// A point of an exact shape (sphere, ground), where both normals are `n`.
    pub fn exact(position: Vec3, n: Vec3, hit: WorldHit, front_face: bool, error: Vec3) -> Self {
        crate::ray_path!();
        SurfacePoint {
            position,
            geometric_normal: n,
            shading_normal: n,
            hit,
            front_face,
            position_error: error,
        }
    }
}

/// Builds the surface point for `hit` on `mesh`, seen along `ray`.
pub fn surface_point(
    mesh: &Mesh,
    hit: &TriangleHit,
    ray: &Ray,
    normals: &ShadingNormals,
) -> SurfacePoint {
    crate::ray_path!();
    let corners = hit_corners(mesh, hit);
    let position = hit_position(corners, hit);
    let [geometric, shading] = normals_at(mesh, hit, position, normals);
    // Two-sided: both normals face the viewer's side of the triangle.
    let front_face = geometric.dot(ray.direction) < 0.0;
    let side = if front_face { 1.0 } else { -1.0 };
    let b = hit.barycentric;
    SurfacePoint {
        position,
        geometric_normal: geometric * side,
        shading_normal: shading * side,
        hit: WorldHit::Triangle(*hit),
        front_face,
        // b0·a + b1·b + b2·c in f32: seven roundings per coordinate.
        position_error: gamma(7)
            * ((b[0] * corners[0]).abs() + (b[1] * corners[1]).abs() + (b[2] * corners[2]).abs()),
    }
}

/// Builds the surface point for any hit in a world of `mesh` among `props`: a triangle's as
/// `surface_point`; on the exact surface, both normals are the true one; on a prop, its own.
pub fn world_point(
    (mesh, props): (&Mesh, &Props),
    hit: &WorldHit,
    ray: &Ray,
    normals: &ShadingNormals,
) -> SurfacePoint {
    crate::ray_path!();
    match hit {
        WorldHit::Triangle(h) => surface_point(mesh, h, ray, normals),
        WorldHit::Patch(h) => patch_point(h, ray),
        WorldHit::Shape(h) => exact_point(h.point, h.normal, *hit, ray),
        WorldHit::Sphere { index, t } => sphere_point(&props.spheres[*index], ray, *t, *index),
        WorldHit::Ground { t } => {
            let height = props.ground.map_or(0.0, |g| g.height);
            ground_point(ray, *t, height)
        }
    }
}

/// The surface point where `ray` meets `sphere`, prop number `index`, at `t`.
pub fn sphere_point(sphere: &Sphere, ray: &Ray, t: f32, index: usize) -> SurfacePoint {
    crate::ray_path!();
    let n = (ray.at(t) - sphere.center).normalize_or(Vec3::Y);
    let front_face = n.dot(ray.direction) < 0.0;
    let n = if front_face { n } else { -n };
    // Back onto the sphere: ray.at(t) is off it by the rounding of t.
    let p = sphere.center + n * sphere.radius;
    let error = gamma(5) * (sphere.center.abs() + sphere.radius);
    SurfacePoint::exact(p, n, WorldHit::Sphere { index, t }, front_face, error)
}

/// The surface point where `ray` meets the ground, the plane `y = height`, at `t`.
pub fn ground_point(ray: &Ray, t: f32, height: f32) -> SurfacePoint {
    crate::ray_path!();
    let p = ray.at(t);
    let front_face = ray.direction.y < 0.0;
    // On the plane exactly (y = height); x and z only say where on it.
    let on_plane = Vec3::new(p.x, height, p.z);
    let hit = WorldHit::Ground { t };
    SurfacePoint::exact(on_plane, Vec3::Y, hit, front_face, Vec3::ZERO)
}

/// The surface point of a patch hit: the point and exact normal the hit carries.
pub fn patch_point(hit: &PatchHit, ray: &Ray) -> SurfacePoint {
    crate::ray_path!();
    exact_point(hit.point, hit.normal, WorldHit::Patch(*hit), ray)
}

/// The surface point at `p` (in f64, on the surface to its precision) with outward unit normal
/// `n`, turned to the side `ray` came from.
fn exact_point(p: DVec3, n: DVec3, hit: WorldHit, ray: &Ray) -> SurfacePoint {
    let (position, n) = (p.as_vec3(), n.as_vec3());
    let front_face = n.dot(ray.direction) < 0.0;
    let n = if front_face { n } else { -n };
    // Rounding the f64 point to f32 is the only error left: the solve is far tighter.
    SurfacePoint::exact(position, n, hit, front_face, gamma(2) * position.abs())
}
