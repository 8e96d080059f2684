//! How far a mesh lies from the surface it approximates (chapter 10): the distance from points
//! sampled densely on each triangle to the nearest point of the triangle's own Bézier patch,
//! found by Newton's method on the squared distance from the patch parameters the triangle
//! carries. For the teapot (and meshes refined from it), whose triangles know their patch.

use crate::geometry::mesh::Mesh;
use crate::geometry::surface::Surface;
use glam::{DVec2, DVec3};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// Sample points per triangle edge: (k + 1)(k + 2)/2 points on each triangle.
const SAMPLES_PER_EDGE: usize = 6;

/// The largest distance from the mesh to its patches, over points sampled on every triangle;
/// `None` when the mesh does not know its patches.
pub fn max_distance_to_patches(mesh: &Mesh) -> Option<f64> {
    largest_distance(mesh, true)
}

/// `max_distance_to_patches` with every sample searched (the suite checks the skip against it).
#[doc(hidden)]
pub fn max_distance_to_patches_every_sample(mesh: &Mesh) -> Option<f64> {
    largest_distance(mesh, false)
}

/// The largest sampled distance; with `skip`, samples that cannot raise it are not searched.
fn largest_distance(mesh: &Mesh, skip: bool) -> Option<f64> {
    let Surface::Patches {
        patches,
        triangle_patch,
        corner_uv,
    } = &mesh.surface
    else {
        return None;
    };
    let k = SAMPLES_PER_EDGE;
    // In parallel over triangles, the largest distance so far shared (as bits: for distances,
    // which are not negative, the bits order as the values do). A sample whose start is
    // already no farther than that cannot raise it, so its Newton search is skipped: the
    // largest distance is the same one, found with far fewer evaluations of the patch.
    let worst = AtomicU64::new(0.0f64.to_bits());
    (0..mesh.triangles.len()).into_par_iter().for_each(|t| {
        let corners = mesh.triangles[t].map(|v| mesh.positions[v as usize].as_dvec3());
        let uv = corner_uv[t].map(|c| c.as_dvec2());
        let patch = &patches[triangle_patch[t] as usize];
        for i in 0..=k {
            for j in 0..=k - i {
                let b = [(k - i - j) as f64, i as f64, j as f64].map(|x| x / k as f64);
                let p = corners[0] * b[0] + corners[1] * b[1] + corners[2] * b[2];
                let start = uv[0] * b[0] + uv[1] * b[1] + uv[2] * b[2];
                let so_far = f64::from_bits(worst.load(Ordering::Relaxed));
                if skip && start_distance(patch, p, start) <= so_far {
                    continue;
                }
                let d = closest_distance(patch, p, start);
                if d > so_far {
                    worst.fetch_max(d.to_bits(), Ordering::Relaxed);
                }
            }
        }
    });
    let worst = f64::from_bits(worst.into_inner());
    Some(worst)
}

/// The distance from `p` to the point of `patch` at `start` (kept in the unit square), where
/// `closest_distance` begins: no less than what it finds.
fn start_distance(patch: &crate::geometry::bezier::BicubicPatch, p: DVec3, start: DVec2) -> f64 {
    let uv = start.clamp(DVec2::ZERO, DVec2::ONE);
    (patch.evaluate(uv.x, uv.y).0 - p).length()
}

/// The distance from `p` to the nearest point of `patch` near parameters `start` (kept in the
/// unit square): Newton on the gradient of |S(u, v) − p|², with the Gauss–Newton Hessian.
fn closest_distance(patch: &crate::geometry::bezier::BicubicPatch, p: DVec3, start: DVec2) -> f64 {
    let mut uv = start.clamp(DVec2::ZERO, DVec2::ONE);
    let mut best = f64::INFINITY;
    for _ in 0..12 {
        let (s, su, sv) = patch.evaluate(uv.x, uv.y);
        let r = s - p;
        best = best.min(r.length());
        // Solve [su·su su·sv; su·sv sv·sv] δ = −[su·r; sv·r].
        let (a, b, c) = (su.dot(su), su.dot(sv), sv.dot(sv));
        let (g1, g2) = (su.dot(r), sv.dot(r));
        let det = a * c - b * b;
        if det.abs() < 1e-18 * (a * c).max(f64::MIN_POSITIVE) {
            break; // At a pole: the distance found so far stands.
        }
        let step = DVec2::new(-(c * g1 - b * g2) / det, -(a * g2 - b * g1) / det);
        uv = (uv + step).clamp(DVec2::ZERO, DVec2::ONE);
        if step.length() < 1e-12 {
            break;
        }
    }
    let (s, _, _) = patch.evaluate(uv.x, uv.y);
    best.min((s - p).length())
}
