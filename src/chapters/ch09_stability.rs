//! Chapter 9 — stability: rays shot exactly through the edges and vertices that triangles
//! share, on closed meshes near and far from the origin, tiny and huge. A ray that passes
//! between two triangles sharing an edge "leaks": the watertight test (Woop, Benthin & Wald
//! 2013) never leaks; Möller–Trumbore, the classic test, does.

use super::goldens::{golden_teapot, Golden, GOLDEN_SIZE, TOLERANCE};
use crate::error::Result;
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::face_normal;
use crate::io::figures::Figures;
use crate::render::scene::Scene;
use crate::trace::bvh::Bvh;
use crate::trace::ray::Ray;
use crate::trace::triangle::{TriangleTest, WatertightRay};
use glam::Vec3;
use rayon::prelude::*;

pub mod picture;
pub use picture::leak_picture;
use std::collections::HashMap;

/// A transform of the test meshes: scaled about the origin, then moved.
#[derive(Debug, Clone, Copy, serde::Serialize)]
pub struct Transform {
    /// A name for the table.
    pub name: &'static str,
    /// Scale factor.
    pub scale: f32,
    /// Translation (after scaling).
    pub offset: [f32; 3],
}

/// The transforms of the leak table: at the origin, far from it, tiny and huge.
pub const TRANSFORMS: [Transform; 5] = [
    Transform {
        name: "origin",
        scale: 1.0,
        offset: [0.0; 3],
    },
    Transform {
        name: "moved_1e3",
        scale: 1.0,
        offset: [1e3, -2e3, 1.5e3],
    },
    Transform {
        name: "moved_1e5",
        scale: 1.0,
        offset: [1e5, -2e5, 1.5e5],
    },
    Transform {
        name: "scaled_1e-3",
        scale: 1e-3,
        offset: [0.0; 3],
    },
    Transform {
        name: "scaled_1e3",
        scale: 1e3,
        offset: [0.0; 3],
    },
];

/// One row of the leak table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct LeakRow {
    /// watertight or moller_trumbore.
    pub method: &'static str,
    /// The mesh.
    pub mesh: String,
    /// The transform's name.
    pub transform: &'static str,
    /// Rays exactly through a vertex or an edge midpoint (along an axis; other coordinates
    /// exact).
    pub rays: usize,
    /// Of those, rays that hit none of the triangles around the point: they slipped between
    /// neighbours.
    pub leaks: usize,
    /// Rays whose aim rounds (tilted, or through an inexact midpoint): they pass within an
    /// ulp of the point, not exactly through it.
    pub near_rays: usize,
    /// Of those, rays that hit none of the triangles around the point.
    pub near_leaks: usize,
    /// Rays that hit a triangle there, but that the BVH (same test) loses: a box culled by
    /// rounding.
    pub bvh_losses: usize,
    /// The points the leaking rays (exact or near) aimed at, for the picture.
    #[serde(skip)]
    pub leaked_at: Vec<Vec3>,
}

/// What the rays aimed at one target found: `LeakRow`'s counts (exact rays first, then near).
#[derive(Default)]
struct Shot {
    rays: [usize; 2],
    leaks: [usize; 2],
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
    let (mut rays, mut leaks, mut losses) = ([0; 2], [0; 2], 0);
    let mut leaked_at = Vec::new();
    for shot in shots {
        for family in 0..2 {
            rays[family] += shot.rays[family];
            leaks[family] += shot.leaks[family];
        }
        losses += shot.losses;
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
        bvh_losses: losses,
        leaked_at,
    }
}

/// The scene of chapter 9's picture: the teapot at the origin, flat, in matte grey, so the
/// red marks stand out.
pub fn picture_scene(mesh: Mesh) -> Scene {
    Scene {
        material: crate::render::material::Phong::matte(Vec3::splat(0.7)),
        ..Scene::standard(mesh)
    }
}

/// The teapot's leaks at the golden size, watertight beside Möller–Trumbore.
pub const GOLDEN: Golden = Golden {
    name: "ch09_leaks",
    scene: || Ok(picture_scene(golden_teapot()?)),
    picture: |scene| leak_picture(scene, GOLDEN_SIZE.0, GOLDEN_SIZE.1),
    tolerance: TOLERANCE,
};

/// The closed meshes of the leak table: the welded teapot body is open at the lid, so its
/// own shared edges are tested; the icosphere and the cube are closed.
pub fn leak_meshes(tessellation: u32) -> Result<Vec<Mesh>> {
    Ok(vec![
        crate::geometry::teapot::teapot(tessellation)?,
        crate::geometry::shapes::icosphere(crate::geometry::registry::icosphere_level(
            tessellation,
        ))?,
        crate::geometry::shapes::cube(tessellation)?,
    ])
}

/// The whole table: method × mesh × transform.
pub fn leak_table(meshes: &[Mesh]) -> Vec<LeakRow> {
    let jobs: Vec<(TriangleTest, usize, Transform)> =
        [TriangleTest::Watertight, TriangleTest::MollerTrumbore]
            .into_iter()
            .flat_map(|m| (0..meshes.len()).flat_map(move |i| TRANSFORMS.map(|t| (m, i, t))))
            .collect();
    jobs.par_iter()
        .map(|(m, i, t)| leak_row(&meshes[*i], t, *m))
        .collect()
}

/// Runs chapter 9: the leak table.
pub fn run(args: &crate::io::cli::CommonArgs) -> Result<Figures> {
    let mut f = Figures::new("ch09_stability");
    let n = args.tessellation_or(8);
    let meshes = match (args.mesh.as_deref(), args.adaptive) {
        // The adaptive teapot in place of the uniform one, beside the same icosphere and cube.
        (None, Some(_)) => {
            let mut meshes = leak_meshes(n)?;
            meshes[0] = super::common::load(args, ("teapot", n))?;
            meshes
        }
        (Some(_), _) => vec![super::common::load(args, ("teapot", n))?],
        (None, None) => leak_meshes(n)?,
    };
    let meshes = meshes
        .into_iter()
        .map(|m| super::common::curved_mesh(m, args, "chapter 9"))
        .collect::<Result<Vec<_>>>()?;
    let rows = leak_table(&meshes);
    let mut table = format!(
        "  {:<16} {:<10} {:<12} {:>7} {:>6} {:>7} {:>6} {:>5}\n",
        "method", "mesh", "transform", "exact", "leaks", "near", "leaks", "lost"
    );
    for r in &rows {
        table.push_str(&format!(
            "  {:<16} {:<10} {:<12} {:>7} {:>6} {:>7} {:>6} {:>5}\n",
            r.method, r.mesh, r.transform, r.rays, r.leaks, r.near_rays, r.near_leaks, r.bvh_losses
        ));
    }
    let total = |m: &str| {
        rows.iter()
            .filter(|r| r.method == m)
            .map(|r| r.leaks)
            .sum::<usize>()
    };
    let near = |m: &str| {
        rows.iter()
            .filter(|r| r.method == m)
            .map(|r| r.near_leaks)
            .sum::<usize>()
    };
    let image = leak_picture(
        &picture_scene(crate::geometry::teapot::teapot(n)?),
        args.width,
        args.height,
    );
    let path = args.out_path("ch09_stability");
    crate::io::files::write_image(&path, &image)?;
    f.set("tessellation", super::common::tessellation_figure(args, 8))
        .set("geometry", args.geometry)
        .set("image", path.display().to_string())
        .set_with_table("leaks", &rows, table)
        .set("watertight_leaks", total("watertight"))
        .set("moller_trumbore_leaks", total("moller_trumbore"))
        .set("watertight_near_leaks", near("watertight"))
        .set("moller_trumbore_near_leaks", near("moller_trumbore"))
        .set(
            "bvh_losses",
            rows.iter().map(|r| r.bvh_losses).sum::<usize>(),
        );
    Ok(f)
}
