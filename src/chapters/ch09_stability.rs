//! Chapter 9 — stability: rays shot exactly through the edges and vertices that triangles
//! share, on closed meshes near and far from the origin, tiny and huge. A ray that passes
//! between two triangles sharing an edge "leaks": the watertight test (Woop, Benthin & Wald
//! 2013) never leaks; Möller–Trumbore, the classic test, does.

use super::goldens::{golden_teapot, Golden, GOLDEN_SIZE, TOLERANCE};
use crate::error::Result;
use crate::geometry::mesh::Mesh;
use crate::io::figures::Figures;
use crate::render::scene::Scene;
use crate::trace::triangle::TriangleTest;
use glam::Vec3;
use rayon::prelude::*;

pub mod picture;
pub use picture::leak_picture;
mod leaks;
pub use leaks::leak_row;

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
    /// Of those, rays that cross one of the triangles around the point (judged in f64) but
    /// hit none of them: they slipped between neighbours.
    pub near_leaks: usize,
    /// Near rays that truly pass outside the triangles around the point (judged in f64): an
    /// ulp far from the origin can be wider than a sliver triangle. Neither a hit nor a leak.
    pub near_outside: usize,
    /// Rays that hit a triangle there, but that the BVH (same test) loses: a box culled by
    /// rounding.
    pub bvh_losses: usize,
    /// The points the leaking rays (exact or near) aimed at, for the picture.
    #[serde(skip)]
    pub leaked_at: Vec<Vec3>,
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
    super::common::refuse_export(
        args,
        "chapter 9",
        "export one with chapter 2 and the same flags",
    )?;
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
        "  {:<16} {:<10} {:<12} {:>7} {:>6} {:>7} {:>6} {:>8} {:>5}\n",
        "method", "mesh", "transform", "exact", "leaks", "near", "leaks", "outside", "lost"
    );
    for r in &rows {
        table.push_str(&format!(
            "  {:<16} {:<10} {:<12} {:>7} {:>6} {:>7} {:>6} {:>8} {:>5}\n",
            r.method,
            r.mesh,
            r.transform,
            r.rays,
            r.leaks,
            r.near_rays,
            r.near_leaks,
            r.near_outside,
            r.bvh_losses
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
        &picture_scene(crate::geometry::teapot::teapot(n)?).seen_from(args.view),
        args.width,
        args.height,
    );
    let path = args.out_path("ch09_stability");
    crate::io::files::write_image(&path, &image)?;
    f.set("tessellation", super::common::tessellation_figure(args, 8))
        .set("view", args.view)
        .set("geometry", args.geometry)
        .set("image", path.display().to_string())
        .set_with_table("leaks", &rows, table)
        .set("watertight_leaks", total("watertight"))
        .set("moller_trumbore_leaks", total("moller_trumbore"))
        .set("watertight_near_leaks", near("watertight"))
        .set("moller_trumbore_near_leaks", near("moller_trumbore"))
        .set(
            "near_rays_outside",
            rows.iter().map(|r| r.near_outside).sum::<usize>(),
        )
        .set(
            "bvh_losses",
            rows.iter().map(|r| r.bvh_losses).sum::<usize>(),
        );
    Ok(f)
}
