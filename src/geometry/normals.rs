//! Face normals from the cross product (chapter 1), and vertex normals summed from them by four
//! weightings, with a crease angle that keeps sharp edges (chapter 3).

use crate::geometry::mesh::Mesh;
use glam::Vec3;

// ANCHOR: face_normal
/// The face normal of triangle (a, b, c): the cross product of the edges `b − a` and `c − a`.
/// Its length is twice the triangle's area; it points towards a viewer who sees a, b, c
/// counter-clockwise.
pub fn face_normal(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    crate::ray_path!();
    (b - a).cross(c - a)
}
// ANCHOR_END: face_normal

/// The same cross product written out component by component, as the tutorial does.
pub fn face_normal_written_out(a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    crate::ray_path!();
    let (ux, uy, uz) = (b.x - a.x, b.y - a.y, b.z - a.z);
    let (vx, vy, vz) = (c.x - a.x, c.y - a.y, c.z - a.z);
    Vec3::new(uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx)
}

/// Unit face normals of every triangle. Meshes hold no zero-area triangles, so each exists;
/// a triangle too small for f32 still gets +y rather than NaN.
pub fn face_normals(mesh: &Mesh) -> Vec<Vec3> {
    crate::ray_path!();
    (0..mesh.triangles.len())
        .map(|i| {
            let [a, b, c] = mesh.corners(i);
            face_normal(a, b, c).try_normalize().unwrap_or(Vec3::Y)
        })
        .collect()
}

/// How face normals are weighted when summed into a vertex normal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "snake_case")]
pub enum Weighting {
    /// The tutorial's plain sum of cross products: each face weighted by its area.
    Area,
    /// Gouraud's sum of unit face normals: every face counts the same.
    Uniform,
    /// Thürmer & Wüthrich 1998: unit face normals weighted by the face's angle at the vertex.
    Angle,
    /// Max 1999: `(e1 × e2) / (|e1|² |e2|²)`; exact for vertices on a sphere.
    Max,
}

impl Weighting {
    /// All weightings, in the order the chapter prints them.
    pub const ALL: [Weighting; 4] = [
        Weighting::Area,
        Weighting::Uniform,
        Weighting::Angle,
        Weighting::Max,
    ];

    /// The name used in tables and JSON.
    pub fn name(self) -> &'static str {
        crate::ray_path!();
        match self {
            Weighting::Area => "area",
            Weighting::Uniform => "uniform",
            Weighting::Angle => "angle",
            Weighting::Max => "max",
        }
    }

    // ANCHOR: contribution
    /// This face's contribution to the normal at corner `k` of triangle `[p0, p1, p2]`.
    pub fn contribution(self, corners: [Vec3; 3], k: usize) -> Vec3 {
        crate::ray_path!();
        let p = corners[k];
        let (e1, e2) = (corners[(k + 1) % 3] - p, corners[(k + 2) % 3] - p);
        let cross = e1.cross(e2);
        match self {
            Weighting::Area => cross,
            Weighting::Uniform => cross.normalize_or_zero(),
            Weighting::Angle => cross.normalize_or_zero() * angle_between(e1, e2),
            Weighting::Max => {
                let d = e1.length_squared() * e2.length_squared();
                if d > 0.0 {
                    cross / d
                } else {
                    Vec3::ZERO
                }
            }
        }
    }
    // ANCHOR_END: contribution
}

/// The angle between two vectors in radians, accurate near 0 and π (atan2, not acos).
pub fn angle_between(a: Vec3, b: Vec3) -> f32 {
    crate::ray_path!();
    a.cross(b).length().atan2(a.dot(b))
}

/// Shading normals for every triangle corner, and how often accumulation had to fall back.
#[derive(Debug, Clone)]
pub struct CornerNormals {
    /// `normals[t][k]`: the unit normal at corner `k` of triangle `t`.
    pub normals: Vec<[Vec3; 3]>,
    /// Corners whose summed normal vanished (faces that cancel, e.g. a two-sided sheet), which
    /// took the normal of their own face instead.
    pub fallbacks: usize,
}

// ANCHOR: vertex_normals
/// One unit normal per vertex: the weighted sum of its faces' normals. A vertex whose sum
/// vanishes (faces that cancel) takes its largest face's normal, and one used by no triangle
/// takes +y; both are counted in the second value.
pub fn vertex_normals(mesh: &Mesh, weighting: Weighting) -> (Vec<Vec3>, usize) {
    crate::ray_path!();
    let mut sums = vec![Vec3::ZERO; mesh.positions.len()];
    let mut largest = vec![(0.0f32, Vec3::ZERO); mesh.positions.len()];
    for (i, t) in mesh.triangles.iter().enumerate() {
        let corners = mesh.corners(i);
        let face = face_normal(corners[0], corners[1], corners[2]);
        for (k, &v) in t.iter().enumerate() {
            sums[v as usize] += weighting.contribution(corners, k);
            if face.length() > largest[v as usize].0 {
                largest[v as usize] = (face.length(), face.normalize());
            }
        }
    }
    let mut fallbacks = 0;
    let normals = sums
        .iter()
        .zip(&largest)
        .map(|(s, &(_, biggest))| {
            s.try_normalize().unwrap_or_else(|| {
                fallbacks += 1;
                if biggest == Vec3::ZERO {
                    Vec3::Y
                } else {
                    biggest
                }
            })
        })
        .collect();
    (normals, fallbacks)
}
// ANCHOR_END: vertex_normals

/// Per-corner normals. Without a crease angle every corner takes its vertex's normal. With one,
/// a corner sums only the faces around its vertex whose normal is within `crease_deg` of its own
/// face's, so a cube's 90° edges stay sharp.
pub fn corner_normals(mesh: &Mesh, weighting: Weighting, crease_deg: Option<f32>) -> CornerNormals {
    crate::ray_path!();
    let Some(crease) = crease_deg else {
        let (per_vertex, fallbacks) = vertex_normals(mesh, weighting);
        let normals = mesh
            .triangles
            .iter()
            .map(|t| t.map(|v| per_vertex[v as usize]))
            .collect();
        return CornerNormals { normals, fallbacks };
    };
    // Faces around each vertex, as (triangle, corner).
    let mut around: Vec<Vec<(u32, u8)>> = vec![Vec::new(); mesh.positions.len()];
    for (i, t) in mesh.triangles.iter().enumerate() {
        for (k, &v) in t.iter().enumerate() {
            around[v as usize].push((i as u32, k as u8));
        }
    }
    let faces = face_normals(mesh);
    let cos_crease = crease.to_radians().cos();
    let mut fallbacks = 0;
    let normals = mesh
        .triangles
        .iter()
        .enumerate()
        .map(|(i, t)| {
            std::array::from_fn(|k| {
                // Sum the faces on this side of the crease (always including this one).
                let sum: Vec3 = around[t[k] as usize]
                    .iter()
                    .filter(|&&(f, _)| faces[f as usize].dot(faces[i]) >= cos_crease)
                    .map(|&(f, c)| weighting.contribution(mesh.corners(f as usize), c as usize))
                    .sum();
                sum.try_normalize().unwrap_or_else(|| {
                    fallbacks += 1;
                    faces[i]
                })
            })
        })
        .collect();
    CornerNormals { normals, fallbacks }
}
