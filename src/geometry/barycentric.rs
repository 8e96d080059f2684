//! Two ways to find where a point sits in a triangle: true barycentric coordinates, and the
//! tutorial's u/v projection (chapter 4), reproduced faithfully with its special cases visible.
//!
//! The tutorial names the corners va, vb, vc and measures from vb; here they are corners 0, 1
//! and 2 of a triangle, so its u is the weight of corner 0 and its v the weight of corner 2.

use glam::Vec3;

// ANCHOR: barycentric
/// True barycentric coordinates of `p` (projected onto the triangle's plane) by signed areas:
/// weights of `a`, `b`, `c` that sum to 1 and rebuild the point. `None` for a zero-area triangle.
pub fn barycentric(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<[f32; 3]> {
    crate::ray_path!();
    let n = (b - a).cross(c - a);
    let nn = n.length_squared();
    if nn == 0.0 || !nn.is_finite() {
        return None;
    }
    // Each weight is the signed area of the sub-triangle opposite its corner, over the whole.
    let w0 = n.dot((c - b).cross(p - b)) / nn;
    let w1 = n.dot((a - c).cross(p - c)) / nn;
    Some([w0, w1, 1.0 - w0 - w1])
}
// ANCHOR_END: barycentric

/// The tutorial's coordinates of a point, and which of its special cases were met.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ArticleUv {
    /// Weight of va (corner 0): |N| cos t / |U|.
    pub u: f32,
    /// Weight of vc (corner 2): |N| sin t / |V|.
    pub v: f32,
    /// P = vb: N has no direction, so t is undefined; u = v = 0 is returned.
    pub at_vb: bool,
    /// N̂·Û fell outside [0, 1] and was clamped (P is on the far side of vb's perpendicular).
    pub clamped: bool,
    /// u + v > 1: the coordinates place P outside the triangle.
    pub outside: bool,
    /// The triangle has a zero-length edge at vb: u = v = 0 is returned.
    pub degenerate: bool,
}

// ANCHOR: article_uv
/// The tutorial's method, as written: with U = va − vb, V = vc − vb and N = P − vb,
/// t = acos(clamp(N̂·Û, 0, 1)), u = |N|·cos t / |U|, v = |N|·sin t / |V|.
///
/// It treats U and V as perpendicular axes: u is the projection of N on U, v the distance of P
/// from U's line. That is exact only when the angle at vb is 90°.
pub fn article_uv(p: Vec3, va: Vec3, vb: Vec3, vc: Vec3) -> ArticleUv {
    crate::ray_path!();
    let (u_axis, v_axis, n) = (va - vb, vc - vb, p - vb);
    let (len_u, len_v, len_n) = (u_axis.length(), v_axis.length(), n.length());
    if len_u == 0.0 || len_v == 0.0 {
        return ArticleUv {
            degenerate: true,
            ..Default::default()
        };
    }
    if len_n == 0.0 {
        return ArticleUv {
            at_vb: true,
            ..Default::default()
        };
    }
    let cos = n.dot(u_axis) / (len_n * len_u);
    let clamped = !(0.0..=1.0).contains(&cos);
    let t = cos.clamp(0.0, 1.0).acos();
    let u = len_n * t.cos() / len_u;
    let v = len_n * t.sin() / len_v;
    ArticleUv {
        u,
        v,
        clamped,
        outside: u + v > 1.0,
        ..Default::default()
    }
}
// ANCHOR_END: article_uv

/// The tutorial's interpolated normal: (1 − u − v)·n_b + u·n_a + v·n_c, unnormalised.
pub fn article_blend(uv: &ArticleUv, na: Vec3, nb: Vec3, nc: Vec3) -> Vec3 {
    crate::ray_path!();
    (1.0 - uv.u - uv.v) * nb + uv.u * na + uv.v * nc
}
