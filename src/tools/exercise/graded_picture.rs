//! The golden picture made with the learner's function in the library's place, compared with
//! the golden by the golden's own tolerance; the learner's image and the difference map are
//! written where the learner can open them.
//!
//! Where the function is a formula the renderer calls (Phong's light, the mirror) the scene
//! takes it; where it is data (vertex normals) the scene is built from it; otherwise each
//! camera ray's first step is taken with it (its hit, its barycentrics, its shading normal)
//! and the library traces the rest. With the library's own function, the golden's pixels.

use super::{Answer, RayTriangleFn};
use crate::chapters::goldens::{all, golden_render, Golden, GOLDEN_SAMPLES, GOLDEN_SIZE};
use crate::error::{Error, Result};
use crate::geometry::bounds::Bounds;
use crate::io::files::{read_png, write_image};
use crate::io::picture::difference_heatmap;
use crate::measure::image_diff::compare;
use crate::render::camera::render_rays;
use crate::render::scene::Scene;
use crate::render::surface_point::Seen;
use crate::render::surface_point::{Interpolation, ShadingNormals};
use crate::tools::golden::golden_path;
use crate::trace::ray::Ray;
use crate::trace::triangle::{intersect_watertight, TriangleHit, WatertightRay};
use crate::trace::world::{Exclude, WorldHit};
use glam::Vec3;
use image::RgbImage;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;

/// The learner's picture against its golden.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PictureReport {
    /// The golden's name.
    pub golden: String,
    /// The learner's picture.
    pub image: String,
    /// Where it differs from the golden, as a heat map.
    pub difference: String,
    /// Structural similarity to the golden (1 = the same).
    pub ssim: f64,
    /// Root-mean-square difference of the channels, 0 to 1.
    pub rms: f64,
    /// Mean FLIP difference.
    pub flip_mean: f64,
    /// Share of pixels that differ, in percent.
    pub changed_percent: f64,
    /// The golden's tolerance: the least SSIM it accepts.
    pub min_ssim: f64,
    /// The most RMS it accepts.
    pub max_rms: f64,
    /// The most mean FLIP it accepts.
    pub max_flip_mean: f64,
    /// Whether the picture is within the golden's tolerance.
    pub passed: bool,
}

/// Renders `answer`'s picture, compares it with its golden and writes both images under `out`.
pub fn picture_report(answer: Answer, out: &Path) -> Result<PictureReport> {
    let exercise = answer.exercise();
    let golden = all()
        .into_iter()
        .find(|g| g.name == exercise.golden)
        .ok_or_else(|| Error::new(format!("no golden named {}", exercise.golden)))?;
    let image = render_answer(answer, golden)?;
    let expected = read_png(&golden_path(golden.name))?;
    let m = compare(&expected, &image)?;
    let image_path = out.join(format!("{}.png", exercise.id));
    let difference_path = out.join(format!("{}.difference.png", exercise.id));
    write_image(&image_path, &image)?;
    write_image(&difference_path, &difference_heatmap(&expected, &image))?;
    let t = golden.tolerance;
    Ok(PictureReport {
        golden: golden.name.to_owned(),
        image: image_path.display().to_string(),
        difference: difference_path.display().to_string(),
        ssim: m.ssim,
        rms: m.rms,
        flip_mean: m.flip_mean,
        changed_percent: m.changed_fraction * 100.0,
        min_ssim: t.min_ssim,
        max_rms: t.max_rms,
        max_flip_mean: t.max_flip_mean,
        passed: m.within(&t),
    })
}

/// The golden's scene rendered with the learner's function in its one place.
pub fn render_answer(answer: Answer, golden: &Golden) -> Result<RgbImage> {
    let mut scene = (golden.scene)()?;
    let rays = |scene: &Scene, radiance: &(dyn Fn(&Ray) -> Vec3 + Sync)| {
        let (w, h) = GOLDEN_SIZE;
        render_rays(scene, w, h, GOLDEN_SAMPLES, radiance).to_rgb8()
    };
    let first_hit = |scene: &Scene, ray: &Ray| {
        scene
            .world
            .intersect(ray, 0.0, f32::INFINITY, Exclude::default())
    };
    Ok(match answer {
        Answer::FlatShading(f) => {
            scene.formulas.direct = Some(f);
            golden_render(&scene)
        }
        Answer::Reflect(f) => {
            scene.formulas.reflect = Some(f);
            golden_render(&scene)
        }
        Answer::VertexNormals(f) => {
            let mesh = scene.mesh();
            let normals = f(&mesh.positions, &mesh.triangles);
            if normals.len() != mesh.positions.len() {
                return Err(Error::new(format!(
                    "{} normals for the teapot's {} vertices",
                    normals.len(),
                    mesh.positions.len()
                )));
            }
            let corners = mesh
                .triangles
                .iter()
                .map(|t| t.map(|v| normals[v as usize]))
                .collect();
            scene.normals = ShadingNormals::Smooth {
                corners: Arc::new(corners),
                interpolation: Interpolation::Barycentric,
            };
            golden_render(&scene)
        }
        Answer::FaceNormal(f) => rays(&scene, &|ray| match first_hit(&scene, ray) {
            Some(WorldHit::Triangle(h)) => {
                let [a, b, c] = scene.mesh().corners(h.triangle as usize);
                (f(a, b, c) + Vec3::ONE) * 0.5
            }
            other => scene.trace_from_hit(ray, other),
        }),
        Answer::Barycentric(f) => rays(&scene, &|ray| match first_hit(&scene, ray) {
            Some(WorldHit::Triangle(mut h)) => {
                let [a, b, c] = scene.mesh().corners(h.triangle as usize);
                h.barycentric = f(ray.at(h.t), a, b, c);
                scene.trace_from_hit(ray, Some(WorldHit::Triangle(h)))
            }
            other => scene.trace_from_hit(ray, other),
        }),
        Answer::ShadingNormal(f) => rays(&scene, &|ray| {
            let mut seen = scene.surface(ray, first_hit(&scene, ray));
            if let (Seen::Surface(sp, _), Some(corners)) = (&mut seen, scene.normals.corners()) {
                if let WorldHit::Triangle(h) = sp.hit {
                    let side = if sp.front_face { 1.0 } else { -1.0 };
                    sp.shading_normal = f(corners[h.triangle as usize], h.barycentric) * side;
                }
            }
            scene.trace_from_seen(ray, seen)
        }),
        Answer::RayBox(f) => {
            let chunks = Chunks::of(&scene);
            rays(&scene, &|ray| {
                let hit =
                    chunks.nearest(&scene, ray, |o, inv, b, t| f(o, inv, b.min, b.max, t), None);
                scene.trace_from_hit(ray, hit)
            })
        }
        Answer::RayTriangle(f) => {
            let chunks = Chunks::of(&scene);
            rays(&scene, &|ray| {
                let hit = chunks.nearest(&scene, ray, |o, inv, b, t| b.entry(o, inv, t), Some(f));
                scene.trace_from_hit(ray, hit)
            })
        }
    })
}

/// The mesh's triangles in runs of `CHUNK`, each with its bounds: a hierarchy of one level,
/// simple enough that the learner's box or triangle test is the only one it calls.
struct Chunks(Vec<(Bounds, std::ops::Range<usize>)>);

/// Triangles per chunk (the teapot's are in patch order, so a run is a small piece of it).
const CHUNK: usize = 16;

impl Chunks {
    fn of(scene: &Scene) -> Chunks {
        let mesh = scene.mesh();
        let runs = (0..mesh.triangles.len()).step_by(CHUNK).map(|start| {
            let range = start..(start + CHUNK).min(mesh.triangles.len());
            let corners = range.clone().flat_map(|i| mesh.corners(i));
            let (min, max) = corners.fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(p), hi.max(p))
            });
            (Bounds { min, max }, range)
        });
        Chunks(runs.collect())
    }

    /// The nearest thing `ray` meets: the mesh through `enters` (a box test) and `triangle`
    /// (the learner's, or the library's watertight test), then the props in front of it.
    fn nearest(
        &self,
        scene: &Scene,
        ray: &Ray,
        enters: impl Fn(Vec3, Vec3, &Bounds, f32) -> Option<f32>,
        triangle: Option<RayTriangleFn>,
    ) -> Option<WorldHit> {
        let mesh = scene.mesh();
        let watertight = WatertightRay::new(ray);
        let inverse = ray.direction.recip();
        let mut best: Option<TriangleHit> = None;
        for (bounds, range) in &self.0 {
            let t_max = best.map_or(f32::INFINITY, |h| h.t);
            if enters(ray.origin, inverse, bounds, t_max).is_none() {
                continue;
            }
            for i in range.clone() {
                let t_max = best.map_or(f32::INFINITY, |h| h.t);
                let [a, b, c] = mesh.corners(i);
                let hit = match triangle {
                    None => intersect_watertight(&watertight, i as u32, a, b, c, t_max),
                    Some(f) => f(ray.origin, ray.direction, a, b, c)
                        .filter(|(t, _)| *t > 0.0 && *t < t_max)
                        .map(|(t, barycentric)| TriangleHit {
                            triangle: i as u32,
                            t,
                            barycentric,
                        }),
                };
                best = hit.or(best);
            }
        }
        scene
            .world
            .nearer_props(ray, best.map(WorldHit::Triangle), f32::INFINITY, None)
    }
}
