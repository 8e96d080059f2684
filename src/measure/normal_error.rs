//! Per hit pixel, a shading normal against the exact surface's: the measurement chapters 4, 5
//! and 7 make, written once; and the exact surface's own errors (chapters 7 and 10). One ray
//! through each pixel centre; props and ground are ignored.

use crate::measure::stats::{angle_deg, AngleStats};
use crate::render::camera::par_pixels;
use crate::render::scene::Scene;
use crate::render::surface_point::{hit_corners, hit_position, normals_at, ShadingNormals};
use crate::trace::triangle::TriangleHit;
use crate::trace::world::WorldHit;
use glam::Vec3;

/// For every pixel centre whose ray meets a triangle of the mesh (none, when the world traces
/// the exact surface), `f(hit, position)` with the hit point
/// rebuilt from the barycentrics; `None` where the ray misses. In parallel, one writer per pixel.
pub fn per_hit_pixel<T: Send + Clone>(
    scene: &Scene,
    width: u32,
    height: u32,
    label: &str,
    f: impl Fn(&TriangleHit, Vec3) -> Option<T> + Sync,
) -> Vec<Option<T>> {
    let mesh = scene.mesh();
    par_pixels(width, height, label, |x, y| {
        let ray = scene
            .camera
            .ray(x as f32 + 0.5, y as f32 + 0.5, width, height);
        let Some(WorldHit::Triangle(hit)) =
            scene.world.intersect_mesh(&ray, 0.0, f32::INFINITY, None)
        else {
            return None;
        };
        f(&hit, hit_position(hit_corners(mesh, &hit), &hit))
    })
}

/// The unit shading normal `normals` give at a hit (on the face normal's side).
pub fn shading_normal_at(
    scene: &Scene,
    hit: &TriangleHit,
    position: Vec3,
    normals: &ShadingNormals,
) -> Vec3 {
    normals_at(scene.mesh(), hit, position, normals)[1]
}

/// The angle, in degrees, between each shading normal in `normals` and the exact normal at
/// every hit pixel where the surface is known.
pub fn normal_errors<const N: usize>(
    scene: &Scene,
    width: u32,
    height: u32,
    normals: [&ShadingNormals; N],
) -> Vec<[f64; N]> {
    let mesh = scene.mesh();
    let per_pixel = per_hit_pixel(scene, width, height, "accuracy", |hit, p| {
        let truth = mesh
            .surface
            .normal_at(hit.triangle as usize, hit.barycentric, p)?;
        Some(normals.map(|n| angle_deg(shading_normal_at(scene, hit, p, n), truth)))
    });
    per_pixel.into_iter().flatten().collect()
}

/// The statistics of `normal_errors` for one kind of normals.
pub fn normal_error(
    scene: &Scene,
    width: u32,
    height: u32,
    normals: &ShadingNormals,
) -> AngleStats {
    let errors: Vec<f64> = normal_errors(scene, width, height, [normals])
        .into_iter()
        .map(|[e]| e)
        .collect();
    AngleStats::of(&errors)
}

/// The exact surface's own errors, measured rather than assumed: per hit pixel, the distance
/// from the surface point the intersector names (a patch's S(u, v), a formula's point) to the
/// ray, and the angle between the rendered normal (rounded to f32) and the analytic one (in
/// f64). Zero hits (a world of triangles) give zeros.
pub fn exact_surface_error(scene: &Scene, width: u32, height: u32) -> (f64, AngleStats) {
    let per_pixel = par_pixels(width, height, "exact accuracy", |x, y| {
        let ray = scene
            .camera
            .ray(x as f32 + 0.5, y as f32 + 0.5, width, height);
        let (hit, sp) = scene.first_hit(&ray)?;
        let (point, truth) = match hit {
            WorldHit::Patch(h) => (h.point, h.normal),
            WorldHit::Shape(h) => (h.point, h.normal),
            // first_hit meets the mesh alone: no prop.
            WorldHit::Triangle(_) | WorldHit::Sphere { .. } | WorldHit::Ground { .. } => {
                return None
            }
        };
        let on_ray = ray.origin.as_dvec3() + hit.t() as f64 * ray.direction.as_dvec3();
        let n = if sp.front_face {
            sp.shading_normal
        } else {
            -sp.shading_normal
        };
        // In f64, so that the f32 rounding of the rendered normal is what is measured.
        let n = n.as_dvec3();
        let angle = n.cross(truth).length().atan2(n.dot(truth)).to_degrees();
        Some(((point - on_ray).length(), angle))
    });
    let hits: Vec<(f64, f64)> = per_pixel.into_iter().flatten().collect();
    let distance = hits.iter().map(|h| h.0).fold(0.0, f64::max);
    let angles: Vec<f64> = hits.iter().map(|h| h.1).collect();
    (distance, AngleStats::of(&angles))
}
