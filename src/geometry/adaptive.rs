//! The teapot tessellated at a rate of its own per patch and per direction (chapter 11's mesh),
//! with no cracks: every edge two patches share is sampled at one rate, the larger of theirs,
//! and a patch whose edges are sampled otherwise than its interior stitches them to it with a
//! ring of triangles (a zipper along each side), so no vertex lies on another triangle's edge.

use crate::error::{Error, Result};
use crate::geometry::bezier::{shared_edges, BicubicPatch};
use crate::geometry::mesh::Mesh;
use crate::geometry::teapot::{teapot_from_samples, teapot_patches, uniform_grid, PatchSamples};
use std::collections::HashMap;

/// Points in a patch's (u, v) parameters, in order along a line.
type Polyline = Vec<(f64, f64)>;

/// A patch's tessellation rates: quads along u and along v.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct Rates {
    /// Quads along u.
    pub u: u32,
    /// Quads along v.
    pub v: u32,
}

/// The largest rate a patch may have along either direction.
pub const MAX_RATE: u32 = 256;

/// A patch's four edges, in the order u = 0, u = 1, v = 0, v = 1.
const EDGES: [Edge; 4] = [Edge::U0, Edge::U1, Edge::V0, Edge::V1];

/// One of a patch's edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Edge {
    U0,
    U1,
    V0,
    V1,
}

impl Edge {
    /// The patch's rate along this edge: u = const edges run along v.
    fn rate(self, r: Rates) -> u32 {
        match self {
            Edge::U0 | Edge::U1 => r.v,
            Edge::V0 | Edge::V1 => r.u,
        }
    }
}

/// Per patch, the rate each edge (u = 0, u = 1, v = 0, v = 1) is sampled at: the largest rate
/// along it of the patches that share it (found by position: an edge shared by two patches
/// passes through the same points, in one direction or the other).
pub fn edge_rates(patches: &[BicubicPatch], rates: &[Rates]) -> Vec<[u32; 4]> {
    crate::ray_path!();
    shared_edges(patches)
        .iter()
        .enumerate()
        .map(|(k, seams)| {
            std::array::from_fn(|e| {
                seams[e]
                    .iter()
                    .map(|&(other, f)| EDGES[f].rate(rates[other]))
                    .fold(EDGES[e].rate(rates[k]), u32::max)
            })
        })
        .collect()
}

/// The teapot with each patch at its own `rates` (one per patch, each 1 to `MAX_RATE`),
/// crack-free. With every patch at (n, n) it is `teapot(n)`, vertex for vertex.
pub fn teapot_adaptive(rates: &[Rates]) -> Result<Mesh> {
    crate::ray_path!();
    let patches = teapot_patches();
    if rates.len() != patches.len() {
        return Err(Error::new(format!(
            "adaptive teapot: {} rates for {} patches",
            rates.len(),
            patches.len()
        )));
    }
    if let Some(r) = rates
        .iter()
        .find(|r| !(1..=MAX_RATE).contains(&r.u) || !(1..=MAX_RATE).contains(&r.v))
    {
        return Err(Error::new(format!(
            "adaptive teapot: rates {} × {} out of range (1 to {MAX_RATE})",
            r.u, r.v
        )));
    }
    let edges = edge_rates(&patches, rates);
    teapot_from_samples(|k| patch_samples(rates[k], edges[k]))
}

/// One patch's samples and triangles: the plain grid when every edge is sampled at the
/// interior's rate; otherwise an inner grid (rates at least 2, so that it has a boundary of its
/// own) and, along each side, a zipper between the side's edge samples and the inner grid's
/// outermost row.
pub fn patch_samples(r: Rates, edges: [u32; 4]) -> PatchSamples {
    crate::ray_path!();
    let (nu, nv) = (r.u as usize, r.v as usize);
    if edges == [r.v, r.v, r.u, r.u] {
        return uniform_grid(nu, nv);
    }
    let (nu, nv) = (nu.max(2), nv.max(2));
    let mut samples: Vec<(f64, f64)> = Vec::new();
    let mut index: HashMap<(u64, u64), usize> = HashMap::new();
    let mut id = |u: f64, v: f64| -> usize {
        *index.entry((u.to_bits(), v.to_bits())).or_insert_with(|| {
            samples.push((u, v));
            samples.len() - 1
        })
    };
    let mut triangles = Vec::new();
    // The inner grid: points (i/nu, j/nv) with 1 ≤ i ≤ nu − 1, 1 ≤ j ≤ nv − 1.
    let inner = |i: usize, j: usize| (i as f64 / nu as f64, j as f64 / nv as f64);
    for i in 1..nu - 1 {
        for j in 1..nv - 1 {
            let [a, b, c, d] = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)].map(|(i, j)| {
                let (u, v) = inner(i, j);
                id(u, v)
            });
            triangles.extend([[a, c, b], [a, d, c]]);
        }
    }
    // Each side: the edge's samples (corner to corner) and the inner grid's row along it.
    let [e_u0, e_u1, e_v0, e_v1] = edges.map(|e| e as usize);
    let sides: [(Polyline, Polyline); 4] = [
        (
            (0..=e_v0).map(|k| (k as f64 / e_v0 as f64, 0.0)).collect(),
            (1..nu).map(|i| inner(i, 1)).collect(),
        ),
        (
            (0..=e_v1).map(|k| (k as f64 / e_v1 as f64, 1.0)).collect(),
            (1..nu).map(|i| inner(i, nv - 1)).collect(),
        ),
        (
            (0..=e_u0).map(|k| (0.0, k as f64 / e_u0 as f64)).collect(),
            (1..nv).map(|j| inner(1, j)).collect(),
        ),
        (
            (0..=e_u1).map(|k| (1.0, k as f64 / e_u1 as f64)).collect(),
            (1..nv).map(|j| inner(nu - 1, j)).collect(),
        ),
    ];
    for (outer, row) in &sides {
        for tri in zipper(outer, row) {
            triangles.push(clockwise(tri).map(|(u, v)| id(u, v)));
        }
    }
    PatchSamples { samples, triangles }
}

// ANCHOR: zipper
/// Triangles joining polyline `outer` (m + 1 points) to polyline `inner` (n + 1 points), both
/// running the same way along one side: each step advances whichever line's next point comes
/// first along the side, so each triangle joins points that are near each other on the patch
/// (a skewed triangle's face normal would tilt the vertex normals around it).
fn zipper(outer: &[(f64, f64)], inner: &[(f64, f64)]) -> Vec<[(f64, f64); 3]> {
    let (m, n) = (outer.len() - 1, inner.len() - 1);
    // The side runs along u when its ends differ in u more than in v.
    let along_u = (outer[m].0 - outer[0].0).abs() > (outer[m].1 - outer[0].1).abs();
    let along = |p: (f64, f64)| if along_u { p.0 } else { p.1 };
    let (mut i, mut j) = (0, 0);
    let mut out = Vec::with_capacity(m + n);
    while i < m || j < n {
        let advance_outer = j == n || (i < m && along(outer[i + 1]) <= along(inner[j + 1]));
        if advance_outer {
            out.push([outer[i], outer[i + 1], inner[j]]);
            i += 1;
        } else {
            out.push([outer[i], inner[j + 1], inner[j]]);
            j += 1;
        }
    }
    out
}
// ANCHOR_END: zipper

/// Triangle `t` wound clockwise in the (u, v) plane, as the teapot's outward faces are.
fn clockwise(t: [(f64, f64); 3]) -> [(f64, f64); 3] {
    let [a, b, c] = t;
    let area = (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0);
    if area > 0.0 {
        [a, c, b]
    } else {
        t
    }
}
