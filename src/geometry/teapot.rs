//! Newell's Utah teapot: the original 32 bicubic Bézier patches, tessellated on demand.
//!
//! The data (`teapot.bpt`, 306 control points) is z-up; the world here is y-up, so every point
//! is turned by −90° about x on loading: (x, y, z) → (x, z, −y). Extents keep their values.

use crate::error::{Error, Result};
use crate::geometry::bezier::BicubicPatch;
use crate::geometry::mesh::{Mesh, Welder};
use crate::geometry::surface::Surface;
use glam::{DVec3, Vec2};
use std::sync::{Arc, OnceLock};

/// The patch file shipped with the crate.
const TEAPOT_BPT: &str = include_str!("teapot.bpt");

/// Points closer than this are welded into one vertex (the data's unit; the teapot is ~6 wide).
const WELD_TOLERANCE: f64 = 1e-6;

/// The teapot's separate surfaces, by patch: rim, body and bottom are one (their seams are
/// smooth); handle, spout and lid are others. The handle touches the body at one control point
/// (its normals there differ by 114°), so vertices are welded only within a part.
pub fn part_of_patch(patch: usize) -> u8 {
    crate::ray_path!();
    match patch {
        0..=11 | 28..=31 => 0,
        12..=15 => 1,
        16..=19 => 2,
        _ => 3,
    }
}

/// The 32 patches in world coordinates, parsed once.
pub fn teapot_patches() -> Arc<Vec<BicubicPatch>> {
    crate::ray_path!();
    static PATCHES: OnceLock<Arc<Vec<BicubicPatch>>> = OnceLock::new();
    PATCHES
        .get_or_init(|| Arc::new(parse_bpt(TEAPOT_BPT).expect("teapot.bpt ships with the crate")))
        .clone()
}

/// Parses Newell's text format: a patch count, one line of 16 one-based indices per patch,
/// a point count, one `x,y,z` per point. Lines starting with `#` are comments.
pub fn parse_bpt(text: &str) -> Result<Vec<BicubicPatch>> {
    crate::ray_path!();
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let mut next = |what: &str| {
        lines
            .next()
            .ok_or_else(|| Error::new(format!("teapot.bpt: ended before {what}")))
    };
    let numbers = |(n, line): (usize, &str)| -> Result<Vec<f64>> {
        line.split(',')
            .map(|s| {
                s.trim().parse::<f64>().map_err(|_| {
                    Error::new(format!(
                        "teapot.bpt: line {}: '{}' is not a number",
                        n + 1,
                        s
                    ))
                })
            })
            .collect()
    };
    let patch_count = numbers(next("the patch count")?)?[0] as usize;
    let mut indices = Vec::with_capacity(patch_count);
    for _ in 0..patch_count {
        let (n, line) = next("all patches")?;
        let row = numbers((n, line))?;
        if row.len() != 16 {
            return Err(Error::new(format!(
                "teapot.bpt: line {}: a patch needs 16 indices, found {}",
                n + 1,
                row.len()
            )));
        }
        indices.push(row);
    }
    let point_count = numbers(next("the point count")?)?[0] as usize;
    let mut points = Vec::with_capacity(point_count);
    for _ in 0..point_count {
        let p = numbers(next("all points")?)?;
        // z-up data to the y-up world.
        points.push(DVec3::new(p[0], p[2], -p[1]));
    }
    indices
        .iter()
        .map(|row| {
            let mut cp = [[DVec3::ZERO; 4]; 4];
            for (k, &i) in row.iter().enumerate() {
                let i = i as usize;
                if i == 0 || i > points.len() {
                    return Err(Error::new(format!(
                        "teapot.bpt: point index {i} out of range"
                    )));
                }
                cp[k / 4][k % 4] = points[i - 1];
            }
            Ok(BicubicPatch { points: cp })
        })
        .collect()
}

/// The teapot as triangles: each patch cut into `n × n` quads, two triangles each, vertices
/// welded across patch seams within each part, zero-area triangles (at the lid's top and the
/// bottom's centre, where a patch edge is a single point; at n = 1 also the flattened spout lip)
/// dropped and counted. Each vertex keeps its exact normal
/// and each triangle its patch and corner (u, v).
pub fn teapot(n: u32) -> Result<Mesh> {
    crate::ray_path!();
    if n == 0 {
        return Err(Error::new("teapot: tessellation must be at least 1"));
    }
    let n = n as usize;
    teapot_from_samples(|_| uniform_grid(n, n))
}

/// A patch's `nu × nv` grid: the (u, v) samples, u-major, and two triangles per quad, wound so
/// that the face normal is ∂S/∂v × ∂S/∂u (outward): clockwise in the (u, v) plane.
pub fn uniform_grid(nu: usize, nv: usize) -> PatchSamples {
    crate::ray_path!();
    let mut samples = Vec::with_capacity((nu + 1) * (nv + 1));
    for i in 0..=nu {
        for j in 0..=nv {
            samples.push((i as f64 / nu as f64, j as f64 / nv as f64));
        }
    }
    let mut triangles = Vec::with_capacity(nu * nv * 2);
    for i in 0..nu {
        for j in 0..nv {
            let at = |di: usize, dj: usize| (i + di) * (nv + 1) + j + dj;
            let (a, b, c, d) = (at(0, 0), at(1, 0), at(1, 1), at(0, 1));
            triangles.extend([[a, c, b], [a, d, c]]);
        }
    }
    PatchSamples { samples, triangles }
}

/// One patch's share of a teapot mesh: points in its parameters, and triangles over them
/// (indices into `samples`, wound outward).
#[derive(Debug, Clone, PartialEq)]
pub struct PatchSamples {
    /// (u, v) of each point.
    pub samples: Vec<(f64, f64)>,
    /// Triangles, by index into `samples`.
    pub triangles: Vec<[usize; 3]>,
}

/// The teapot mesh from each patch's samples (`of(patch)`): points evaluated on the patches
/// and welded across seams within each part, zero-area triangles dropped, each vertex with its
/// exact normal and each triangle with its patch and corner (u, v). Patches that sample a
/// shared edge at the same parameters share its vertices, so the mesh has no cracks there.
pub fn teapot_from_samples(of: impl Fn(usize) -> PatchSamples) -> Result<Mesh> {
    crate::ray_path!();
    let patches = teapot_patches();
    let mut welder = Welder::new(WELD_TOLERANCE);
    let (mut triangles, mut triangle_patch, mut corner_uv) = (Vec::new(), Vec::new(), Vec::new());
    for (pi, patch) in patches.iter().enumerate() {
        let PatchSamples {
            samples,
            triangles: local,
        } = of(pi);
        let ids: Vec<(u32, Vec2)> = samples
            .iter()
            .map(|&(u, v)| {
                let (p, _, _) = patch.evaluate(u, v);
                let id = welder.vertex_in(part_of_patch(pi), p, patch.normal(u, v).as_vec3());
                (id, Vec2::new(u as f32, v as f32))
            })
            .collect();
        for tri in local {
            let tri = tri.map(|k| ids[k]);
            triangles.push(tri.map(|(id, _)| id));
            corner_uv.push(tri.map(|(_, uv)| uv));
            triangle_patch.push(pi as u16);
        }
    }
    let mut mesh = Mesh::new("teapot", welder.positions, Vec::new())?;
    mesh.triangles = triangles;
    mesh.true_normals = Some(welder.normals);
    mesh.surface = Surface::Patches {
        patches,
        triangle_patch,
        corner_uv,
    };
    mesh.drop_degenerate();
    Ok(mesh)
}
