//! Chapter 3 — vertex normals by accumulation: four weightings measured against exact normals,
//! the fallback where face normals cancel, and the crease angle that keeps a cube's edges.

use super::common::{load_named, note_geometry, with_flags_geometry_and_view};
use super::goldens::{golden_render, Golden, TOLERANCE};
use crate::error::Result;
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::{face_normals, vertex_normals, Weighting};
use crate::geometry::shapes;
use crate::io::cli::CommonArgs;
use crate::io::figures::Figures;
use crate::io::picture::side_by_side;
use crate::measure::stats::{angle_deg, AngleStats};
use crate::render::camera::render;
use crate::render::scene::Scene;
use crate::render::surface_point::Interpolation;
use glam::Vec3;

/// One line of the accuracy table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    /// teapot, sphere, icosphere or torus.
    pub surface: String,
    /// The `--tessellation` that built it.
    pub tessellation: u32,
    /// Its triangle count.
    pub triangles: usize,
    /// The weighting measured.
    pub weighting: Weighting,
    /// Angle between accumulated and exact vertex normals, all vertices.
    #[serde(flatten)]
    pub error: AngleStats,
    /// The same over interior vertices only: on an open boundary (the teapot's rim, spout lip
    /// and lid edge) faces exist on one side only, so every weighting leans.
    pub interior: AngleStats,
    /// Vertices whose accumulated normal vanished and fell back.
    pub fallbacks: usize,
}

/// The surfaces and tessellations the table sweeps.
pub const SWEEP: &[(&str, &[u32])] = &[
    ("teapot", &[2, 4, 8, 16]),
    ("sphere", &[2, 4, 8, 16]),
    ("icosphere", &[2, 4, 8, 16]),
    ("torus", &[2, 4, 8, 16]),
];

/// Error of a weighting's vertex normals against the mesh's exact normals: over all vertices
/// that triangles use, over the interior ones (not on an open edge), and the fallback count.
pub fn vertex_errors(mesh: &Mesh, weighting: Weighting) -> Option<(AngleStats, AngleStats, usize)> {
    let truth = mesh.true_normals.as_ref()?;
    let (normals, fallbacks) = vertex_normals(mesh, weighting);
    // 0 = unused, 1 = interior, 2 = on an edge that only one triangle has.
    let mut kind = vec![0u8; mesh.positions.len()];
    let mut edges = std::collections::HashMap::new();
    for t in &mesh.triangles {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            *edges.entry((a.min(b), a.max(b))).or_insert(0) += 1;
            kind[a as usize] = kind[a as usize].max(1);
        }
    }
    for ((a, b), _) in edges.iter().filter(|(_, &count)| count == 1) {
        (kind[*a as usize], kind[*b as usize]) = (2, 2);
    }
    let errors = |keep: &dyn Fn(u8) -> bool| -> AngleStats {
        let e: Vec<f64> = (0..normals.len())
            .filter(|&v| keep(kind[v]))
            .map(|v| angle_deg(normals[v], truth[v]))
            .collect();
        AngleStats::of(&e)
    };
    Some((errors(&|k| k > 0), errors(&|k| k == 1), fallbacks))
}

/// The whole table: every surface and tessellation of `SWEEP`, every weighting.
pub fn accuracy_table() -> Result<Vec<Row>> {
    let mut rows = Vec::new();
    for &(surface, tessellations) in SWEEP {
        for &n in tessellations {
            let mesh = load_named(surface, n)?;
            for w in Weighting::ALL {
                if let Some((error, interior, fallbacks)) = vertex_errors(&mesh, w) {
                    let triangles = mesh.triangles.len();
                    rows.push(Row {
                        surface: surface.into(),
                        tessellation: n,
                        triangles,
                        weighting: w,
                        error,
                        interior,
                        fallbacks,
                    });
                }
            }
        }
    }
    Ok(rows)
}

/// A two-sided sheet: one triangle twice, once per winding. Its face normals cancel at every
/// vertex, so accumulation has nothing to normalise: the fallback must step in.
pub fn two_sided_sheet() -> Mesh {
    let p = vec![Vec3::ZERO, Vec3::X, Vec3::Z];
    Mesh::new("two_sided_sheet", p, vec![[0, 1, 2], [0, 2, 1]]).expect("a valid mesh")
}

/// The cube at tessellation 1 (12 triangles) shows the crease best: every vertex is a corner.
pub const CUBE_TESSELLATION: u32 = 1;
/// Faces meeting at more than this many degrees keep separate normals.
pub const DEFAULT_CREASE_DEG: f32 = 30.0;

/// The cube smooth-shaded with the tutorial's area weighting, with or without a crease angle.
pub fn cube_scene(crease_deg: Option<f32>) -> Result<Scene> {
    let mesh = shapes::cube(CUBE_TESSELLATION)?;
    Ok(Scene::smooth(
        mesh,
        Weighting::Area,
        crease_deg,
        Interpolation::Barycentric,
    ))
}

/// The cube smooth-shaded without a crease: one blob.
pub const CUBE_NO_CREASE: Golden = Golden {
    name: "ch03_cube_no_crease",
    scene: || cube_scene(None),
    picture: golden_render,
    tolerance: TOLERANCE,
};

/// The cube with the default crease angle: sharp edges, smooth nowhere.
pub const CUBE_CREASE: Golden = Golden {
    name: "ch03_cube_crease",
    scene: || cube_scene(Some(DEFAULT_CREASE_DEG)),
    picture: golden_render,
    tolerance: TOLERANCE,
};

/// The largest angle between a corner's normal and its own face's normal, in degrees: 0 for a
/// cube kept sharp by the crease, 54.7° (the corner's diagonal) without it.
pub fn max_corner_deviation(scene: &Scene) -> f64 {
    let faces = face_normals(scene.mesh());
    let corners = scene.normals.corners().unwrap_or_default();
    corners
        .iter()
        .zip(&faces)
        .flat_map(|(c, f)| c.iter().map(move |n| angle_deg(*n, *f)))
        .fold(0.0, f64::max)
}

/// Runs chapter 3: the table, the fallback count, the cube without and with the crease.
pub fn run(args: &CommonArgs, crease_deg: f32) -> Result<Figures> {
    let mut f = Figures::new("ch03_vertex_normals");
    let rows = accuracy_table()?;
    let (_, sheet_fallbacks) = vertex_normals(&two_sided_sheet(), Weighting::Area);
    f.set_with_table("rows", &rows, table(&rows))
        .set("two_sided_sheet_fallbacks", sheet_fallbacks);

    // The cube: a blob without the crease, sharp with it.
    let (blob, sharp) = (cube_scene(None)?, cube_scene(Some(crease_deg))?);
    f.set("crease_deg", crease_deg)
        .set(
            "cube_corner_deviation_deg_without_crease",
            max_corner_deviation(&blob),
        )
        .set(
            "cube_corner_deviation_deg_with_crease",
            max_corner_deviation(&sharp),
        );
    // Rendered as --geometry asks: the crease keeps a curved cube's edges straight too.
    let (blob, sharp) = (
        with_flags_geometry_and_view(blob, args)?,
        with_flags_geometry_and_view(sharp, args)?,
    );
    note_geometry(&mut f, args, &sharp);
    super::common::export_obj(&mut f, args, &sharp)?;
    // Each half keeps the image's aspect ratio (the camera frames for it): half width, half height.
    let (w, h) = ((args.width / 2).max(1), (args.height / 2).max(1));
    let crease = format!("crease {crease_deg}°");
    let pair = side_by_side(&[
        (&render(&blob, w, h, args.samples).to_rgb8(), "no crease"),
        (&render(&sharp, w, h, args.samples).to_rgb8(), &crease),
    ]);
    let path = args.out_path("ch03_vertex_normals");
    crate::io::files::write_image(&path, &pair)?;
    f.set("image", path.display().to_string());

    // The chosen mesh, when it is not the default sweep's: its own errors.
    if args.mesh.is_some() || args.adaptive.is_some() {
        let mesh = super::common::load(args, ("teapot", 8))?;
        let own: Vec<_> = Weighting::ALL
            .iter()
            .filter_map(|&w| vertex_errors(&mesh, w).map(|(e, i, fb)| (w, e, i, fb)))
            .collect();
        f.set("mesh", &mesh.name).set("mesh_rows", own);
    }
    Ok(f)
}

/// The human table: one line per surface, tessellation and weighting.
pub fn table(rows: &[Row]) -> String {
    let mut out = format!(
        "  {:<10} {:>4} {:>7} {:<8} {:>9} {:>9} {:>9} {:>12} {:>9}\n",
        "surface",
        "n",
        "tris",
        "weight",
        "mean_deg",
        "p95_deg",
        "max_deg",
        "interior_max",
        "fallback"
    );
    for r in rows {
        out += &format!(
            "  {:<10} {:>4} {:>7} {:<8} {:>9.4} {:>9.4} {:>9.4} {:>12.4} {:>9}\n",
            r.surface,
            r.tessellation,
            r.triangles,
            r.weighting.name(),
            r.error.mean_deg,
            r.error.p95_deg,
            r.error.max_deg,
            r.interior.max_deg,
            r.fallbacks
        );
    }
    out
}
