//! Indexed triangle meshes: positions, shared vertices, and what is known of the true surface.

use crate::error::{Error, Result};
use crate::geometry::bounds::Bounds;
use crate::geometry::surface::Surface;
use glam::{DVec3, Vec3};
use std::collections::HashMap;

/// A triangle mesh. Triangles share vertices by index (vertex normals need shared vertices).
#[derive(Debug, Clone)]
pub struct Mesh {
    /// A short name for tables: `teapot`, `sphere`, a file name.
    pub name: String,
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Counter-clockwise index triples (seen from outside, for outward-facing normals).
    pub triangles: Vec<[u32; 3]>,
    /// The exact surface normal at each vertex, when the mesh samples a known surface.
    pub true_normals: Option<Vec<Vec3>>,
    /// The surface the mesh approximates, for exact normals at any hit.
    pub surface: Surface,
    /// Zero-area triangles removed while building (e.g. at the teapot's poles).
    pub dropped_degenerate: usize,
    /// The diffuse colour its file gives (an OBJ's `Kd`), linear RGB; `None` for built meshes.
    pub color: Option<Vec3>,
}

impl Mesh {
    /// A mesh from raw parts, checked: indices in range and coordinates finite.
    /// Zero-area triangles are dropped and counted.
    pub fn new(name: &str, positions: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Result<Mesh> {
        crate::ray_path!();
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(Error::new(format!(
                "{name}: vertex {} has a non-finite coordinate {:?}",
                i + 1,
                positions[i]
            )));
        }
        let n = positions.len();
        for (f, t) in triangles.iter().enumerate() {
            if let Some(&bad) = t.iter().find(|&&v| v as usize >= n) {
                return Err(Error::new(format!(
                    "{name}: triangle {} uses vertex {} but there are {n} vertices",
                    f + 1,
                    bad as usize + 1
                )));
            }
        }
        let mut mesh = Mesh {
            name: name.to_string(),
            positions,
            triangles,
            true_normals: None,
            surface: Surface::Unknown,
            dropped_degenerate: 0,
            color: None,
        };
        mesh.drop_degenerate();
        Ok(mesh)
    }

    /// Removes triangles with a repeated vertex or zero area, keeping per-triangle surface data
    /// in step, and counts them in `dropped_degenerate`. Returns which triangles were kept
    /// (by their old index), for callers with per-triangle data of their own.
    pub fn drop_degenerate(&mut self) -> Vec<bool> {
        crate::ray_path!();
        let keep: Vec<bool> = self
            .triangles
            .iter()
            .map(|t| {
                let distinct = t[0] != t[1] && t[1] != t[2] && t[0] != t[2];
                distinct && self.double_area(t) > 0.0
            })
            .collect();
        let dropped = keep.iter().filter(|k| !**k).count();
        if dropped > 0 {
            let mut k = keep.iter();
            self.triangles.retain(|_| *k.next().unwrap());
            self.surface.retain_triangles(&keep);
        }
        self.dropped_degenerate += dropped;
        keep
    }

    /// Twice the area of a triangle, in f64 so that needles are not rounded to zero.
    fn double_area(&self, t: &[u32; 3]) -> f64 {
        let [a, b, c] = t.map(|i| self.positions[i as usize].as_dvec3());
        (b - a).cross(c - a).length()
    }

    /// The mesh scaled by `scale` about the origin, then moved by `offset` (positions in f32,
    /// as a file far from the origin would store them). The exact surface moves with it.
    pub fn transformed(&self, scale: f32, offset: Vec3) -> Mesh {
        crate::ray_path!();
        Mesh {
            name: self.name.clone(),
            positions: self.positions.iter().map(|p| *p * scale + offset).collect(),
            triangles: self.triangles.clone(),
            true_normals: self.true_normals.clone(),
            surface: self.surface.transformed(scale, offset),
            dropped_degenerate: self.dropped_degenerate,
            color: self.color,
        }
    }

    /// The three corners of triangle `i`.
    pub fn corners(&self, i: usize) -> [Vec3; 3] {
        crate::ray_path!();
        self.triangles[i].map(|v| self.positions[v as usize])
    }

    /// Total area of the triangles (f64 sum).
    pub fn surface_area(&self) -> f64 {
        crate::ray_path!();
        self.triangles
            .iter()
            .map(|t| 0.5 * self.double_area(t))
            .sum()
    }

    /// The bounds a camera frames: the exact surface's when it is known, so the view does not
    /// move with the tessellation (a mesh's vertices lie on its surface, inside those bounds);
    /// otherwise the mesh's own.
    pub fn framing_bounds(&self) -> Bounds {
        crate::ray_path!();
        self.surface.exact_bounds().unwrap_or_else(|| self.bounds())
    }

    /// The triangles whose face normal is more than 90° from the exact normal at their
    /// centroid: folds, which a budget on the p95 allows and a reader sees at once. None when
    /// the surface is unknown.
    pub fn folded_triangles(&self) -> Vec<usize> {
        crate::ray_path!();
        (0..self.triangles.len())
            .filter(|&t| {
                let [a, b, c] = self.triangles[t].map(|v| self.positions[v as usize]);
                let exact = self.surface.normal_at(t, [1.0 / 3.0; 3], (a + b + c) / 3.0);
                exact.is_some_and(|e| (b - a).cross(c - a).dot(e) < 0.0)
            })
            .collect()
    }

    /// Axis-aligned bounds of the vertices that triangles use.
    pub fn bounds(&self) -> Bounds {
        crate::ray_path!();
        let mut min = Vec3::splat(f32::INFINITY);
        let mut max = Vec3::splat(f32::NEG_INFINITY);
        for t in &self.triangles {
            for &v in t {
                min = min.min(self.positions[v as usize]);
                max = max.max(self.positions[v as usize]);
            }
        }
        if self.triangles.is_empty() {
            (min, max) = (Vec3::ZERO, Vec3::ZERO);
        }
        Bounds { min, max }
    }
}

/// Collects vertices and merges those that coincide, so that triangles from different patches
/// or faces share indices along their seams.
#[derive(Debug, Default)]
pub struct Welder {
    /// Welded positions.
    pub positions: Vec<Vec3>,
    /// First true normal seen for each welded vertex.
    pub normals: Vec<Vec3>,
    index: HashMap<(u8, [i64; 3]), u32>,
    /// Positions closer than this (in scene units) count as the same vertex.
    tolerance: f64,
}

impl Welder {
    /// A welder merging points that round to the same multiple of `tolerance`.
    pub fn new(tolerance: f64) -> Self {
        crate::ray_path!();
        Welder {
            tolerance,
            ..Default::default()
        }
    }

    /// The index of `p` (with true normal `n`), adding it if no welded vertex is there yet.
    pub fn vertex(&mut self, p: DVec3, n: Vec3) -> u32 {
        crate::ray_path!();
        self.vertex_in(0, p, n)
    }

    /// Like [`Welder::vertex`], but only merges with vertices of the same `part`: separate
    /// surfaces that merely touch (the teapot's handle and body) keep separate vertices.
    pub fn vertex_in(&mut self, part: u8, p: DVec3, n: Vec3) -> u32 {
        crate::ray_path!();
        let key = (part, (p / self.tolerance).round().as_i64vec3().to_array());
        *self.index.entry(key).or_insert_with(|| {
            self.positions.push(p.as_vec3());
            self.normals.push(n);
            (self.positions.len() - 1) as u32
        })
    }
}
