//! The leak count: rays shot exactly through (and within an ulp of) the edges and vertices
//! that triangles share, each judged against the triangles around its target.

use super::{LeakRow, Transform};
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::face_normal;
use crate::trace::bvh::Bvh;
use crate::trace::ray::Ray;
use crate::trace::triangle::{crosses_in_f64, TriangleTest, WatertightRay};
use glam::Vec3;
use rayon::prelude::*;
use std::collections::HashMap;

/// What the rays aimed at one target found: `LeakRow`'s counts (exact rays first, then near).
#[derive(Default)]
struct Shot {
    rays: [usize; 2],
    leaks: [usize; 2],
    passed_outside: usize,
    losses: usize,
    leaked_at: Vec<Vec3>,
}

/// Where each ray aims (a shared edge's midpoint or a shared vertex), the triangles that touch
/// it, and the outward direction there.
struct Target {
    point: Vec3,
    /// The edge's ends, for an edge.
    ends: Option<(Vec3, Vec3)>,
    /// The triangles around the point (for an edge: around both its ends).
    triangles: Vec<u32>,
    /// The triangles that contain the point (2 for an edge; the fan for a vertex).
    owners: Vec<u32>,
    outward: Vec3,
}

/// Every edge shared by exactly two triangles (its midpoint), and every vertex whose edges all
/// are (so that its triangles surround it).
fn targets(mesh: &Mesh) -> Vec<Target> {
    let normals: Vec<Vec3> = (0..mesh.triangles.len())
        .map(|i| {
            let [a, b, c] = mesh.corners(i);
            face_normal(a, b, c)
        })
        .collect();
    let mut edges: HashMap<(u32, u32), Vec<u32>> = HashMap::new();
    let mut fans: HashMap<u32, Vec<u32>> = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (tri[k], tri[(k + 1) % 3]);
            edges
                .entry((a.min(b), a.max(b)))
                .or_default()
                .push(t as u32);
            fans.entry(a).or_default().push(t as u32);
        }
    }
    let outward = |tris: &[u32]| {
        tris.iter()
            .map(|&t| normals[t as usize])
            .sum::<Vec3>()
            .normalize_or_zero()
    };
    let mut shared: Vec<((u32, u32), Vec<u32>)> = edges
        .iter()
        .filter(|(_, t)| t.len() == 2)
        .map(|(e, t)| (*e, t.clone()))
        .collect();
    shared.sort_unstable_by_key(|(e, _)| *e);
    let mut open: Vec<bool> = vec![false; mesh.positions.len()];
    for ((a, b), tris) in &edges {
        if tris.len() != 2 {
            (open[*a as usize], open[*b as usize]) = (true, true);
        }
    }
    let mut vertices: Vec<u32> = fans
        .keys()
        .copied()
        .filter(|v| !open[*v as usize])
        .collect();
    vertices.sort_unstable();
    let mut out: Vec<Target> = shared
        .iter()
        .map(|((a, b), tris)| {
            let (pa, pb) = (mesh.positions[*a as usize], mesh.positions[*b as usize]);
            let mut around: Vec<u32> = fans[a].iter().chain(&fans[b]).copied().collect();
            around.sort_unstable();
            around.dedup();
            Target {
                point: (pa + pb) * 0.5,
                ends: Some((pa, pb)),
                outward: outward(tris),
                triangles: around,
                owners: tris.clone(),
            }
        })
        .collect();
    out.extend(vertices.iter().map(|v| Target {
        point: mesh.positions[*v as usize],
        ends: None,
        outward: outward(&fans[v]),
        triangles: fans[v].clone(),
        owners: fans[v].clone(),
    }));
    out.retain(|t| t.outward != Vec3::ZERO);
    out
}

/// Tilted directions per target, as offsets along two tangents.
const TILTS: [[f32; 2]; 4] = [[0.0, 0.0], [0.6, 0.1], [-0.3, 0.5], [0.2, -0.7]];

/// Shoots rays through every shared edge (its midpoint) and vertex of `mesh` from outside and
/// counts leaks: rays that hit none of the triangles around the point. Rays run along the
/// coordinate axes (exact through a vertex: the other two coordinates do not round) and in
/// four tilted directions; a ray is shot only where the point's triangles all face it, so
/// that it must cross the surface there.
pub fn leak_row(mesh: &Mesh, transform: &Transform, method: TriangleTest) -> LeakRow {
    let mesh = mesh.transformed(transform.scale, Vec3::from(transform.offset));
    let bvh = Bvh::build(&mesh.positions, &mesh.triangles);
    let size = mesh.bounds().extent().length();
    let normals: Vec<Vec3> = (0..mesh.triangles.len())
        .map(|i| {
            let [a, b, c] = mesh.corners(i);
            face_normal(a, b, c).normalize_or_zero()
        })
        .collect();
    // Each target's rays on their own (in parallel), summed in target order.
    let shoot = |target: &Target| {
        let mut shot = Shot::default();
        let is_vertex = target.ends.is_none();
        let n = target.outward;
        let (u, v) = (
            n.any_orthonormal_vector(),
            n.cross(n.any_orthonormal_vector()),
        );
        let axes = (0..3).filter(|&k| n[k].abs() >= 0.05).map(|k| {
            let mut d = Vec3::ZERO;
            d[k] = -n[k].signum();
            (d, true)
        });
        let tilted = TILTS.map(|[a, b]| (-(n + a * u + b * v).normalize(), false));
        for (direction, exact) in axes.chain(tilted) {
            // The triangles that own the point must face the ray (all of them: no silhouette),
            // so that it crosses the surface there. A ray along an axis through a vertex is
            // exact, so there one facing triangle is enough.
            let facing = |t: &u32| normals[*t as usize].dot(-direction) > 0.05;
            let aimed = if is_vertex && exact {
                target.owners.iter().any(facing)
            } else {
                target.owners.iter().all(facing)
            };
            if !aimed {
                continue;
            }
            let origin = target.point - direction * (0.2 * size);
            let ray = Ray::new(origin, direction);
            // Exact: along an axis, through a vertex or an edge midpoint whose two other
            // coordinates are exact in f32 (the f64 sum of two f32s is exact).
            let exact = exact
                && target.ends.is_none_or(|(a, b)| {
                    (0..3)
                        .filter(|&k| direction[k] == 0.0)
                        .all(|k| 2.0 * target.point[k] as f64 == a[k] as f64 + b[k] as f64)
                });
            let family = (!exact) as usize;
            shot.rays[family] += 1;
            let prepared = WatertightRay::new(&ray);
            let local = target
                .triangles
                .iter()
                .filter_map(|&t| {
                    method.intersect(&ray, &prepared, t, mesh.corners(t as usize), f32::INFINITY)
                })
                .map(|h| h.t)
                .reduce(f32::min);
            match local {
                // A near ray may truly pass outside the triangles around its target (an ulp is
                // 0.008 at 1e5, wider than the slivers at the teapot's poles): that is no leak.
                None if !exact
                    && !target
                        .triangles
                        .iter()
                        .any(|&t| crosses_in_f64(&ray, mesh.corners(t as usize))) =>
                {
                    shot.passed_outside += 1;
                }
                None => {
                    shot.leaks[family] += 1;
                    shot.leaked_at.push(target.point);
                }
                Some(t) => {
                    let found = bvh.intersect_with(&ray, f32::INFINITY, method);
                    if found.is_none_or(|h| h.t > t) {
                        shot.losses += 1;
                    }
                }
            }
        }
        shot
    };
    let shots: Vec<Shot> = targets(&mesh).par_iter().map(shoot).collect();
    let (mut rays, mut leaks, mut losses, mut outside) = ([0; 2], [0; 2], 0, 0);
    let mut leaked_at = Vec::new();
    for shot in shots {
        for family in 0..2 {
            rays[family] += shot.rays[family];
            leaks[family] += shot.leaks[family];
        }
        losses += shot.losses;
        outside += shot.passed_outside;
        leaked_at.extend(shot.leaked_at);
    }
    LeakRow {
        method: method.name(),
        mesh: mesh.name.clone(),
        transform: transform.name,
        rays: rays[0],
        leaks: leaks[0],
        near_rays: rays[1],
        near_leaks: leaks[1],
        near_outside: outside,
        bvh_losses: losses,
        leaked_at,
    }
}
