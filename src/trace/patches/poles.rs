//! The collapsed edges of a patch (the lid's knob top, the bottom's centre): where one side of
//! the parameter square is a single point, Newton is ill-conditioned and the polynomial goes on
//! past the edge as a mirror image of the surface. Both are handled here, at the pole itself.

use super::{Domain, ExactPatches, Ray64, RAY_ROUNDING};
use crate::geometry::bezier::BicubicPatch;
use glam::DVec3;

/// Which edges of `patch` (u = 0, u = 1, v = 0, v = 1) collapse to one point.
pub(super) fn collapsed_edges(patch: &BicubicPatch, scale: f64) -> [bool; 4] {
    crate::ray_path!();
    let edge = |k: usize| -> [DVec3; 4] {
        std::array::from_fn(|m| match k {
            0 => patch.points[0][m],
            1 => patch.points[3][m],
            2 => patch.points[m][0],
            _ => patch.points[m][3],
        })
    };
    std::array::from_fn(|k| {
        let e = edge(k);
        e.iter().all(|p| (*p - e[0]).length() <= 1e-12 * scale)
    })
}

impl ExactPatches {
    /// Where the ray passes within its own rounding of a pole of patch `p` on an edge of
    /// `domain`: `(u, v, t)` at the pole.
    pub(super) fn pole_hit(
        &self,
        ray: &Ray64,
        p: usize,
        domain: &Domain,
    ) -> Option<(f64, f64, f64)> {
        crate::ray_path!();
        let [u0, u1, v0, v1] = self.poles[p];
        let (um, vm) = (
            0.5 * (domain.u[0] + domain.u[1]),
            0.5 * (domain.v[0] + domain.v[1]),
        );
        let at = [
            (u0 && domain.u[0] == 0.0, (0.0, vm)),
            (u1 && domain.u[1] == 1.0, (1.0, vm)),
            (v0 && domain.v[0] == 0.0, (um, 0.0)),
            (v1 && domain.v[1] == 1.0, (um, 1.0)),
        ];
        let (_, (u, v)) = at.into_iter().find(|(pole, _)| *pole)?;
        let point = self.patches[p].evaluate(u, v).0;
        let (o, d) = (ray.origin, ray.direction);
        let t = (point - o).dot(d) / d.length_squared();
        let miss = (o + t * d - point).length();
        let rounding = RAY_ROUNDING * (o.abs().max_element() + (t * d).abs().max_element());
        (miss <= rounding).then_some((u, v, t))
    }

    /// A root just past a collapsed edge of patch `p`, moved onto that edge (the pole): within
    /// a tenth of the domain's width, and only across an edge of the patch that is a pole.
    pub(super) fn onto_pole(
        &self,
        p: usize,
        domain: &Domain,
        u: f64,
        v: f64,
        t: f64,
    ) -> (f64, f64, f64) {
        crate::ray_path!();
        let reach = 0.1 * (domain.u[1] - domain.u[0]).max(domain.v[1] - domain.v[0]);
        let [u0, u1, v0, v1] = self.poles[p];
        let past = |x: f64, edge: f64| (x - edge).abs() <= reach;
        match () {
            _ if u0 && u < 0.0 && past(u, 0.0) && domain.u[0] == 0.0 => (0.0, v.clamp(0.0, 1.0), t),
            _ if u1 && u > 1.0 && past(u, 1.0) && domain.u[1] == 1.0 => (1.0, v.clamp(0.0, 1.0), t),
            _ if v0 && v < 0.0 && past(v, 0.0) && domain.v[0] == 0.0 => (u.clamp(0.0, 1.0), 0.0, t),
            _ if v1 && v > 1.0 && past(v, 1.0) && domain.v[1] == 1.0 => (u.clamp(0.0, 1.0), 1.0, t),
            _ => (u, v, t),
        }
    }
}
