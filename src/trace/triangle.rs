//! Ray–triangle intersection, and nothing else: a ray and three points in, a hit out.
//!
//! The default test is watertight (Woop, Benthin & Wald, "Watertight Ray/Triangle Intersection",
//! JCGT 2013): a ray through a shared edge or vertex hits at least one of the triangles that
//! share it. Möller–Trumbore, the classic test, is kept beside it for comparison (chapter 9).

use crate::trace::ray::Ray;
use glam::{Vec3, Vec4};

/// Where a ray meets a triangle: which one, the distance `t` along the ray, and the
/// barycentric coordinates, so that the hit point is `b[0] * p0 + b[1] * p1 + b[2] * p2`.
/// The tests below and the hierarchy return this one record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleHit {
    /// The triangle's index in its mesh.
    pub triangle: u32,
    /// Ray parameter of the hit.
    pub t: f32,
    /// Weights of the corners `p0`, `p1`, `p2`.
    pub barycentric: [f32; 3],
}

/// Which ray–triangle test a traversal calls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TriangleTest {
    /// Woop, Benthin & Wald 2013: no ray slips between triangles that share an edge.
    #[default]
    Watertight,
    /// Möller–Trumbore 1997, kept for comparison.
    MollerTrumbore,
}

impl TriangleTest {
    /// The name used in tables and JSON: `watertight`, `moller_trumbore`.
    pub fn name(self) -> &'static str {
        crate::ray_path!();
        match self {
            TriangleTest::Watertight => "watertight",
            TriangleTest::MollerTrumbore => "moller_trumbore",
        }
    }

    /// Tests triangle number `triangle` with this test (`prepared` is `ray` made ready for the
    /// watertight test).
    #[inline]
    pub fn intersect(
        self,
        ray: &Ray,
        prepared: &WatertightRay,
        triangle: u32,
        [p0, p1, p2]: [Vec3; 3],
        t_max: f32,
    ) -> Option<TriangleHit> {
        crate::ray_path!();
        match self {
            TriangleTest::Watertight => intersect_watertight(prepared, triangle, p0, p1, p2, t_max),
            TriangleTest::MollerTrumbore => {
                intersect_moller_trumbore(ray, triangle, p0, p1, p2, t_max)
            }
        }
    }
}

/// A ray prepared once for the watertight test: a permutation and shear that map its
/// direction onto +z, so that each triangle test is a 2D edge-function test.
#[derive(Debug, Clone, Copy)]
pub struct WatertightRay {
    origin: Vec3,
    kx: usize,
    ky: usize,
    kz: usize,
    sx: f32,
    sy: f32,
    sz: f32,
}

impl WatertightRay {
    /// Prepares `ray` (its direction must be non-zero).
    pub fn new(ray: &Ray) -> Self {
        crate::ray_path!();
        // The axis where the direction is largest becomes z; swap x and y to keep the winding.
        let kz = ray.direction.abs().max_position();
        // An array, not the Vec3: indexing a Vec3 at run time is a three-way branch.
        let d = ray.direction.to_array();
        let mut kx = (kz + 1) % 3;
        let mut ky = (kx + 1) % 3;
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        WatertightRay {
            origin: ray.origin,
            kx,
            ky,
            kz,
            sx: d[kx] / d[kz],
            sy: d[ky] / d[kz],
            sz: 1.0 / d[kz],
        }
    }
}

// ANCHOR: intersect_watertight
/// The watertight test of triangle number `triangle`: a hit with `0 < t < t_max`, either side.
/// Cost: three 2D cross products, and one division for a hit.
#[inline]
pub fn intersect_watertight(
    ray: &WatertightRay,
    triangle: u32,
    p0: Vec3,
    p1: Vec3,
    p2: Vec3,
    t_max: f32,
) -> Option<TriangleHit> {
    crate::ray_path!();
    // The axis order is fixed per ray; naming it at compile time keeps the vertices in
    // registers (an indexed Vec3 would go through memory). The branch is always predicted.
    match (ray.kx, ray.ky) {
        (0, 1) => sheared::<0, 1, 2>(ray, triangle, p0, p1, p2, t_max),
        (1, 0) => sheared::<1, 0, 2>(ray, triangle, p0, p1, p2, t_max),
        (1, 2) => sheared::<1, 2, 0>(ray, triangle, p0, p1, p2, t_max),
        (2, 1) => sheared::<2, 1, 0>(ray, triangle, p0, p1, p2, t_max),
        (2, 0) => sheared::<2, 0, 1>(ray, triangle, p0, p1, p2, t_max),
        _ => sheared::<0, 2, 1>(ray, triangle, p0, p1, p2, t_max),
    }
}
// ANCHOR_END: intersect_watertight

/// Woop et al.'s test with the ray's axes `KX, KY, KZ` (the ray runs along `KZ`).
#[inline(always)]
fn sheared<const KX: usize, const KY: usize, const KZ: usize>(
    ray: &WatertightRay,
    triangle: u32,
    p0: Vec3,
    p1: Vec3,
    p2: Vec3,
    t_max: f32,
) -> Option<TriangleHit> {
    let axis = |v: Vec3, k: usize| match k {
        0 => v.x,
        1 => v.y,
        _ => v.z,
    };
    // ANCHOR: watertight_edges
    // Vertices relative to the origin, sheared so that the ray runs along +z.
    let a = p0 - ray.origin;
    let b = p1 - ray.origin;
    let c = p2 - ray.origin;
    let (az, bz, cz) = (axis(a, KZ), axis(b, KZ), axis(c, KZ));
    let ax = axis(a, KX) - ray.sx * az;
    let ay = axis(a, KY) - ray.sy * az;
    let bx = axis(b, KX) - ray.sx * bz;
    let by = axis(b, KY) - ray.sy * bz;
    let cx = axis(c, KX) - ray.sx * cz;
    let cy = axis(c, KY) - ray.sy * cz;

    // Scaled barycentrics: the 2D edge functions of the projected triangle.
    let mut u = cx * by - cy * bx;
    let mut v = ax * cy - ay * cx;
    let mut w = bx * ay - by * ax;
    // Exactly on an edge in f32: decide it in f64 so that neighbouring triangles agree.
    if u == 0.0 || v == 0.0 || w == 0.0 {
        let (ax, ay, bx, by, cx, cy) = (
            ax as f64, ay as f64, bx as f64, by as f64, cx as f64, cy as f64,
        );
        u = (cx * by - cy * bx) as f32;
        v = (ax * cy - ay * cx) as f32;
        w = (bx * ay - by * ax) as f32;
    }
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    // ANCHOR_END: watertight_edges
    let det = u + v + w;
    if det == 0.0 {
        return None; // The ray lies in the triangle's plane, or the triangle has no area.
    }

    // Distance along the ray, still scaled by det.
    let scaled_t = u * ray.sz * az + v * ray.sz * bz + w * ray.sz * cz;
    let inv_det = 1.0 / det;
    let t = scaled_t * inv_det;
    if !(t > 0.0 && t < t_max) {
        return None;
    }
    Some(TriangleHit {
        triangle,
        t,
        barycentric: [u * inv_det, v * inv_det, w * inv_det],
    })
}

/// Four triangles side by side, for the hierarchy's leaves: corner `c`'s coordinate on axis
/// `k` is lane `j` of `corners[c][k]` for triangle `j`. Lanes without a triangle hold NaN,
/// which no test hits.
pub type Corners4 = [[Vec4; 3]; 3];

/// What the four-wide test found: a bit per lane that hit, and each lane's `t` and
/// barycentrics (meaningless where the bit is clear).
pub struct Hits4 {
    /// Bit `j` set: triangle `j` is hit with `0 < t < t_max`.
    pub mask: u32,
    /// Ray parameters.
    pub t: [f32; 4],
    /// Weights of the corners, per corner.
    pub barycentric: [[f32; 4]; 3],
}

/// The watertight test of four triangles at once, one per SIMD lane. Each lane does the
/// scalar test's operations in the same order, so a lane's answer is `intersect_watertight`'s
/// bit for bit (its f64 edge fallback included).
#[inline(always)]
pub fn intersect_watertight4(ray: &WatertightRay, corners: &Corners4, t_max: f32) -> Hits4 {
    crate::ray_path!();
    let (kx, ky, kz) = (ray.kx, ray.ky, ray.kz);
    let origin = ray.origin.to_array();
    let (sx, sy, sz) = (
        Vec4::splat(ray.sx),
        Vec4::splat(ray.sy),
        Vec4::splat(ray.sz),
    );
    // Corner c relative to the origin, sheared so that the ray runs along +z: (x, y, z).
    let sheared = |c: &[Vec4; 3]| {
        let z = c[kz] - Vec4::splat(origin[kz]);
        let x = (c[kx] - Vec4::splat(origin[kx])) - sx * z;
        let y = (c[ky] - Vec4::splat(origin[ky])) - sy * z;
        (x, y, z)
    };
    let (ax, ay, az) = sheared(&corners[0]);
    let (bx, by, bz) = sheared(&corners[1]);
    let (cx, cy, cz) = sheared(&corners[2]);
    let mut u = cx * by - cy * bx;
    let mut v = ax * cy - ay * cx;
    let mut w = bx * ay - by * ax;
    let zero = u.cmpeq(Vec4::ZERO) | v.cmpeq(Vec4::ZERO) | w.cmpeq(Vec4::ZERO);
    if zero.any() {
        // Exactly on an edge in f32, in some lane: that lane decides in f64, as the scalar test.
        (u, v, w) = edges_in_f64(zero.bitmask(), [ax, ay, bx, by, cx, cy], [u, v, w]);
    }
    let negative = u.cmplt(Vec4::ZERO) | v.cmplt(Vec4::ZERO) | w.cmplt(Vec4::ZERO);
    let positive = u.cmpgt(Vec4::ZERO) | v.cmpgt(Vec4::ZERO) | w.cmpgt(Vec4::ZERO);
    let det = u + v + w;
    let inside = !(negative & positive) & det.cmpne(Vec4::ZERO);
    if !inside.any() {
        // No lane can hit (the ray passes outside, or lies in the plane): no distance.
        return Hits4 {
            mask: 0,
            t: [0.0; 4],
            barycentric: [[0.0; 4]; 3],
        };
    }
    let scaled_t = u * sz * az + v * sz * bz + w * sz * cz;
    let inv_det = Vec4::ONE / det;
    let t = scaled_t * inv_det;
    let hit = inside & t.cmpgt(Vec4::ZERO) & t.cmplt(Vec4::splat(t_max));
    Hits4 {
        mask: hit.bitmask(),
        t: t.to_array(),
        barycentric: [u * inv_det, v * inv_det, w * inv_det].map(|x| x.to_array()),
    }
}

/// `intersect_watertight4`'s edge functions again in f64, in the lanes of `lanes` (the rare
/// case of an edge function exactly zero in f32).
#[cold]
fn edges_in_f64(lanes: u32, sheared: [Vec4; 6], [u, v, w]: [Vec4; 3]) -> (Vec4, Vec4, Vec4) {
    let (mut u, mut v, mut w) = (u.to_array(), v.to_array(), w.to_array());
    let sheared = sheared.map(|x| x.to_array());
    for j in (0..4).filter(|&j| lanes & (1 << j) != 0) {
        let [ax, ay, bx, by, cx, cy] = sheared.map(|x| x[j] as f64);
        u[j] = (cx * by - cy * bx) as f32;
        v[j] = (ax * cy - ay * cx) as f32;
        w[j] = (bx * ay - by * ax) as f32;
    }
    (
        Vec4::from_array(u),
        Vec4::from_array(v),
        Vec4::from_array(w),
    )
}

/// Möller & Trumbore, "Fast, Minimum Storage Ray/Triangle Intersection" (1997): the classic test
/// of triangle number `triangle`, not watertight (rays through shared edges can slip between triangles).
#[inline]
pub fn intersect_moller_trumbore(
    ray: &Ray,
    triangle: u32,
    p0: Vec3,
    p1: Vec3,
    p2: Vec3,
    t_max: f32,
) -> Option<TriangleHit> {
    crate::ray_path!();
    /// Determinants below this are treated as a ray parallel to the triangle.
    const PARALLEL_EPSILON: f32 = 1e-12;
    let e1 = p1 - p0;
    let e2 = p2 - p0;
    let pvec = ray.direction.cross(e2);
    let det = e1.dot(pvec);
    if det.abs() < PARALLEL_EPSILON {
        return None;
    }
    let inv_det = 1.0 / det;
    let tvec = ray.origin - p0;
    let b1 = tvec.dot(pvec) * inv_det;
    if !(0.0..=1.0).contains(&b1) {
        return None;
    }
    let qvec = tvec.cross(e1);
    let b2 = ray.direction.dot(qvec) * inv_det;
    if b2 < 0.0 || b1 + b2 > 1.0 {
        return None;
    }
    let t = e2.dot(qvec) * inv_det;
    if !(t > 0.0 && t < t_max) {
        return None;
    }
    Some(TriangleHit {
        triangle,
        t,
        barycentric: [1.0 - b1 - b2, b1, b2],
    })
}

/// Whether the ray meets the triangle at some t > 0, judged in f64 from the f32 inputs: a
/// reference for the f32 tests, whose rounding (about 1e-16 of the coordinates) is far below
/// theirs. Chapter 9 asks it whether a ray that missed truly passed outside. Edges count as
/// inside.
pub fn crosses_in_f64(ray: &Ray, corners: [Vec3; 3]) -> bool {
    crate::ray_path!();
    let [p0, p1, p2] = corners.map(|p| p.as_dvec3());
    let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
    let (e1, e2) = (p1 - p0, p2 - p0);
    let pvec = d.cross(e2);
    let det = e1.dot(pvec);
    if det == 0.0 {
        return false;
    }
    let tvec = o - p0;
    let b1 = tvec.dot(pvec) / det;
    let qvec = tvec.cross(e1);
    let b2 = d.dot(qvec) / det;
    let t = e2.dot(qvec) / det;
    b1 >= 0.0 && b2 >= 0.0 && b1 + b2 <= 1.0 && t > 0.0
}
