//! Curved geometry from vertex normals alone: every triangle refined into `K × K` sub-triangles
//! on a curved patch its corners and corner normals define. Two classic patches:
//!
//! - Phong tessellation (Boubekeur & Alexa, "Phong Tessellation", SIGGRAPH Asia 2008): the
//!   linear point projected onto each corner's tangent plane, the projections blended by the
//!   barycentrics, and the result blended with the linear point by the shape factor α.
//! - PN triangles (Vlachos, Peters, Boyd & Mitchell, "Curved PN Triangles", I3D 2001): a cubic
//!   Bézier triangle whose edge control points lie in the corners' tangent planes, with
//!   quadratically varying normals.
//!
//! Both curve an edge from its two ends alone, so neighbours that share an edge and its corner
//! normals share the curved edge: each edge point is computed once, from the edge's lower
//! vertex, so the refined mesh has no cracks. An edge whose two triangles disagree on a corner
//! normal (a crease, chapter 3) stays straight on both sides and keeps its sharp shading.

use crate::error::{Error, Result};
use crate::geometry::mesh::Mesh;
use crate::geometry::normals::{corner_normals, Weighting};
use crate::geometry::surface::Surface;
use glam::{Vec2, Vec3};
use std::collections::HashMap;

/// Boubekeur & Alexa's default shape factor: 3/4 of the way from flat to fully projected.
pub const DEFAULT_ALPHA: f32 = 0.75;

/// Which curved patch a triangle becomes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Curving {
    /// Phong tessellation with shape factor `alpha` (0 is the flat triangle).
    Phong {
        /// The shape factor α.
        alpha: f32,
    },
    /// PN triangles: cubic positions, quadratic normals.
    PnTriangles,
}

/// A refined mesh and the shading normal at each corner of each of its triangles.
#[derive(Debug, Clone)]
pub struct Curved {
    /// The refined triangles (vertices shared along every edge).
    pub mesh: Mesh,
    /// `corners[t][k]`: the patch's unit normal at corner `k` of triangle `t`.
    pub corners: Vec<[Vec3; 3]>,
}

/// One parent triangle, ready to be evaluated at any barycentric point.
struct Patch {
    p: [Vec3; 3],
    n: [Vec3; 3],
    /// Per edge (k, k+1): whether it is a crease, kept straight.
    straight: [bool; 3],
}

impl Patch {
    /// The point at barycentrics `b` (weights of corners 0, 1, 2).
    fn position(&self, curving: Curving, b: [f32; 3]) -> Vec3 {
        let linear = self.p[0] * b[0] + self.p[1] * b[1] + self.p[2] * b[2];
        match curving {
            Curving::Phong { alpha } => {
                // p* = Σᵢ Σⱼ bᵢ bⱼ πᵢ(pⱼ): the corners' tangent-plane projections, blended.
                let mut projected = Vec3::ZERO;
                for i in 0..3 {
                    for j in 0..3 {
                        projected += b[i] * b[j] * self.projection(i, j);
                    }
                }
                linear.lerp(projected, alpha)
            }
            Curving::PnTriangles => {
                let c = self.control_points();
                let [u, v, w] = b;
                c[0] * (u * u * u)
                    + c[1] * (v * v * v)
                    + c[2] * (w * w * w)
                    + (c[3] * (u * u * v)
                        + c[4] * (u * v * v)
                        + c[5] * (v * v * w)
                        + c[6] * (v * w * w)
                        + c[7] * (w * w * u)
                        + c[8] * (w * u * u))
                        * 3.0
                    + c[9] * (6.0 * u * v * w)
            }
        }
    }

    /// πᵢ(pⱼ): corner `j` projected onto corner `i`'s tangent plane, or `pⱼ` itself along a
    /// straight (creased) edge.
    fn projection(&self, i: usize, j: usize) -> Vec3 {
        let q = self.p[j];
        if i == j || self.edge_is_straight(i, j) {
            return q;
        }
        q - (q - self.p[i]).dot(self.n[i]) * self.n[i]
    }

    fn edge_is_straight(&self, i: usize, j: usize) -> bool {
        // Edge k joins corners k and k + 1.
        let k = if (i + 1) % 3 == j { i } else { j };
        self.straight[k]
    }

    // ANCHOR: control_points
    /// The ten control points, in the order b300 b030 b003 b210 b120 b021 b012 b102 b201 b111
    /// (corners 0, 1, 2 are the 3s).
    fn control_points(&self) -> [Vec3; 10] {
        // The edge point a third of the way from corner i to j, in i's tangent plane.
        let third = |i: usize, j: usize| {
            let (pi, pj) = (self.p[i], self.p[j]);
            let w = if self.edge_is_straight(i, j) {
                0.0
            } else {
                (pj - pi).dot(self.n[i])
            };
            (2.0 * pi + pj - w * self.n[i]) / 3.0
        };
        let edges = [
            third(0, 1),
            third(1, 0),
            third(1, 2),
            third(2, 1),
            third(2, 0),
            third(0, 2),
        ];
        let e = edges.iter().copied().sum::<Vec3>() / 6.0;
        let v = (self.p[0] + self.p[1] + self.p[2]) / 3.0;
        [
            self.p[0],
            self.p[1],
            self.p[2],
            edges[0],
            edges[1],
            edges[2],
            edges[3],
            edges[4],
            edges[5],
            e + (e - v) * 0.5,
        ]
    }
    // ANCHOR_END: control_points

    /// The unit shading normal at barycentrics `b`.
    fn normal(&self, curving: Curving, b: [f32; 3]) -> Vec3 {
        let linear = self.n[0] * b[0] + self.n[1] * b[1] + self.n[2] * b[2];
        let n = match curving {
            // Phong tessellation shades with Phong's interpolated normal.
            Curving::Phong { .. } => linear,
            Curving::PnTriangles => {
                // The middle normal of edge (i, j): the ends' mean mirrored in the plane normal
                // to the edge, so that an S-shaped edge gets an inflected normal.
                let mid = |i: usize, j: usize| {
                    let (d, s) = (self.p[j] - self.p[i], self.n[i] + self.n[j]);
                    let v = 2.0 * d.dot(s) / d.length_squared().max(f32::MIN_POSITIVE);
                    (s - v * d).try_normalize().unwrap_or(s)
                };
                let [u, v, w] = b;
                self.n[0] * (u * u)
                    + self.n[1] * (v * v)
                    + self.n[2] * (w * w)
                    + mid(0, 1) * (u * v)
                    + mid(1, 2) * (v * w)
                    + mid(2, 0) * (w * u)
            }
        };
        // Opposite corner normals can cancel: fall back to the linear blend, then the face.
        n.try_normalize()
            .or_else(|| linear.try_normalize())
            .unwrap_or_else(|| {
                let [a, b, c] = self.p;
                (b - a).cross(c - a).normalize_or(Vec3::Y)
            })
    }
}

/// Two corner normals are the same normal (both sides of a smooth edge) when they agree to
/// this cosine; anything less is a crease.
const SAME_NORMAL_COS: f32 = 0.999_999;

/// `refine` from the mesh's own angle-weighted vertex normals, with no crease: for meshes that
/// come without corner normals (flat-shaded scenes, the chapters that measure triangles).
pub fn refine_by_vertex_normals(mesh: &Mesh, curving: Curving, k: u32) -> Result<Curved> {
    crate::ray_path!();
    let corners = corner_normals(mesh, Weighting::Angle, None).normals;
    refine(mesh, &corners, curving, k)
}

/// Refines every triangle of `mesh` into `k × k` sub-triangles on its `curving` patch, with
/// `corners[t][i]` the normal at corner `i` of triangle `t` (chapter 3's corner normals; a
/// crease angle there keeps creased edges straight). The exact surface of the teapot's
/// patches is kept (each sub-triangle maps into its parent's patch); a sphere's or torus's too.
pub fn refine(mesh: &Mesh, corners: &[[Vec3; 3]], curving: Curving, k: u32) -> Result<Curved> {
    crate::ray_path!();
    if corners.len() != mesh.triangles.len() {
        return Err(Error::new(format!(
            "{}: {} corner normals for {} triangles",
            mesh.name,
            corners.len(),
            mesh.triangles.len()
        )));
    }
    if !(1..=64).contains(&k) {
        return Err(Error::new(format!("refine {k} is out of range (1 to 64)")));
    }
    let straight = crease_edges(mesh, corners);
    let patch = |t: usize| Patch {
        p: mesh.corners(t),
        n: corners[t],
        straight: [0, 1, 2].map(|e| straight.contains_key(&edge_key(mesh.triangles[t], e))),
    };
    let kf = k as f32;
    let mut positions: Vec<Vec3> = mesh.positions.clone();
    let mut shared: HashMap<(u32, u32, u32), u32> = HashMap::new();
    let (mut triangles, mut normals, mut uvs) = (Vec::new(), Vec::new(), Vec::new());
    let patch_uv = match &mesh.surface {
        Surface::Patches { corner_uv, .. } => Some(corner_uv),
        _ => None,
    };
    for t in 0..mesh.triangles.len() {
        let tri = mesh.triangles[t];
        let p = patch(t);
        let mut interior: HashMap<[u32; 3], u32> = HashMap::new();
        // The vertex at integer barycentrics (a, b, c), a + b + c = k: a corner is the mesh's
        // own vertex; an edge point is made once, from the edge's lower vertex; an interior
        // point belongs to this triangle alone.
        let mut vertex = |abc: [u32; 3]| -> u32 {
            let on_edge =
                (0..3).find(|&e| abc[(e + 2) % 3] == 0 && abc[e] != 0 && abc[(e + 1) % 3] != 0);
            if let Some(c) = (0..3).find(|&c| abc[c] == k) {
                return tri[c];
            }
            let b = abc.map(|x| x as f32 / kf);
            match on_edge {
                Some(e) => {
                    let (i, j) = (e, (e + 1) % 3);
                    let (lo, hi, steps) = if tri[i] < tri[j] {
                        (i, j, abc[j])
                    } else {
                        (j, i, abc[i])
                    };
                    *shared.entry((tri[lo], tri[hi], steps)).or_insert_with(|| {
                        // Evaluated as seen from the lower vertex, whichever side asks first.
                        let mut canonical = [0.0; 3];
                        canonical[lo] = (k - steps) as f32 / kf;
                        canonical[hi] = steps as f32 / kf;
                        positions.push(p.position(curving, canonical));
                        (positions.len() - 1) as u32
                    })
                }
                None => *interior.entry(abc).or_insert_with(|| {
                    positions.push(p.position(curving, b));
                    (positions.len() - 1) as u32
                }),
            }
        };
        let mut emit = |corner_abc: [[u32; 3]; 3]| {
            triangles.push(corner_abc.map(&mut vertex));
            let bs = corner_abc.map(|abc| abc.map(|x| x as f32 / kf));
            normals.push(bs.map(|b| p.normal(curving, b)));
            if let Some(uv) = patch_uv {
                let [u0, u1, u2] = uv[t];
                uvs.push(bs.map(|b| u0 * b[0] + u1 * b[1] + u2 * b[2]));
            }
        };
        // Rows of the sub-triangle grid: steps i towards corner 1, j towards corner 2.
        for i in 0..k {
            for j in 0..k - i {
                let at = |i: u32, j: u32| [k - i - j, i, j];
                emit([at(i, j), at(i + 1, j), at(i, j + 1)]);
                if i + j + 1 < k {
                    emit([at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)]);
                }
            }
        }
    }
    finish(mesh, positions, triangles, normals, uvs)
}

/// The refined mesh, its exact surface carried over.
fn finish(
    mesh: &Mesh,
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    mut normals: Vec<[Vec3; 3]>,
    uvs: Vec<[Vec2; 3]>,
) -> Result<Curved> {
    let parents_per_child = triangles.len() / mesh.triangles.len().max(1);
    let mut refined = Mesh::new(&mesh.name, positions, Vec::new())?;
    refined.color = mesh.color;
    refined.triangles = triangles;
    refined.surface = match &mesh.surface {
        Surface::Patches {
            patches,
            triangle_patch,
            ..
        } => Surface::Patches {
            patches: patches.clone(),
            triangle_patch: (0..refined.triangles.len())
                .map(|t| triangle_patch[t / parents_per_child])
                .collect(),
            corner_uv: uvs,
        },
        other => other.clone(),
    };
    // Sub-triangles that curving squashed to nothing are dropped, with their normals.
    let keep = refined.drop_degenerate();
    let mut kept = keep.iter();
    normals.retain(|_| *kept.next().unwrap_or(&true));
    Ok(Curved {
        mesh: refined,
        corners: normals,
    })
}

/// The edge from corner `e` to corner `e + 1` of `tri`, by its two vertex indices.
fn edge_key(tri: [u32; 3], e: usize) -> (u32, u32) {
    let (a, b) = (tri[e], tri[(e + 1) % 3]);
    (a.min(b), a.max(b))
}

/// Every edge two triangles share whose corner normals disagree at either end: a crease.
fn crease_edges(mesh: &Mesh, corners: &[[Vec3; 3]]) -> HashMap<(u32, u32), ()> {
    // For each edge, the first triangle's normals at its two vertices (by vertex index).
    let mut seen: HashMap<(u32, u32), [Vec3; 2]> = HashMap::new();
    let mut creases = HashMap::new();
    for (t, tri) in mesh.triangles.iter().enumerate() {
        for e in 0..3 {
            let key = edge_key(*tri, e);
            let (i, j) = (e, (e + 1) % 3);
            let ends = if tri[i] < tri[j] {
                [corners[t][i], corners[t][j]]
            } else {
                [corners[t][j], corners[t][i]]
            };
            match seen.get(&key) {
                None => {
                    seen.insert(key, ends);
                }
                Some(first) => {
                    let same = (0..2).all(|k| first[k].dot(ends[k]) >= SAME_NORMAL_COS);
                    if !same {
                        creases.insert(key, ());
                    }
                }
            }
        }
    }
    creases
}
