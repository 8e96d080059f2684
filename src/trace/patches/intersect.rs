//! A ray's walk of the patches: their hulls nearest first, each patch's quadtree of
//! sub-patch boxes nearest first, and at a leaf the solve: Newton's method where it can be
//! trusted, a split into quarters where it cannot, and many starts on the finest pieces, so
//! that the nearest root is found, not just a root. The collapsed edges' (poles') rule is
//! applied here; the patch is evaluated in `newton.rs`, the walk only splits it.

use super::domain::padded_hull;
use super::{
    newton, Cone, Domain, ExactPatches, PatchHit, Ray64, Root, EXTRA_LEVELS, GROUP, INNER, LEVELS,
    TOLERANCE,
};
use crate::geometry::bezier::BicubicPatch;
use crate::trace::ray::Ray;
use glam::DVec3;

impl ExactPatches {
    /// The nearest hit with `t_min < t < t_max`.
    pub fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<PatchHit> {
        crate::ray_path!();
        self.intersect_excluding(ray, t_min, t_max, None)
    }

    /// The nearest hit with `t_min < t < t_max`, where patch `own.0` (the one a ray leaves)
    /// counts only beyond `own.1`: its own neighbourhood is skipped, the rest of it and every
    /// other patch are not (chapter 6's oracle on the exact surface).
    pub fn intersect_excluding(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        own: Option<(u32, f64)>,
    ) -> Option<PatchHit> {
        crate::ray_path!();
        let Root { patch, u, v, t } = self.nearest_root(ray, t_min, t_max, own, false)?;
        let (point, normal) = newton::surface_at(&self.patches[patch as usize], u, v);
        Some(PatchHit {
            patch,
            u,
            v,
            t,
            point,
            normal,
        })
    }

    /// The nearest root of `intersect_excluding`, the patch not yet evaluated there; with
    /// `any`, the nearest in the first patch that has one (a shadow ray needs no more).
    fn nearest_root(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        own: Option<(u32, f64)>,
        any: bool,
    ) -> Option<Root> {
        crate::ray_path!();
        let ray = Ray64::new(ray);
        self.patches.first()?;
        if !ray.meets32(&self.all, t_min, t_max) {
            return None;
        }
        // Patches nearest first, by where the ray enters their hulls.
        // On the stack for up to 32 patches (the teapot's): no allocation per ray.
        let mut on_stack = [(f64::INFINITY, 0u32); 32];
        let mut on_heap = Vec::new();
        let mut count = 0;
        for (g, group) in self.roots.iter().enumerate() {
            for (k, entry) in ray.enters4(group, t_min, t_max).into_iter().enumerate() {
                if entry == f64::INFINITY {
                    continue;
                }
                let p = (g * GROUP + k) as u32;
                if count < on_stack.len() {
                    on_stack[count] = (entry, p);
                } else {
                    on_heap.push((entry, p));
                }
                count += 1;
            }
        }
        let order: &mut [(f64, u32)] = if on_heap.is_empty() {
            &mut on_stack[..count]
        } else {
            on_heap.extend_from_slice(&on_stack);
            &mut on_heap
        };
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let mut best: Option<Root> = None;
        for &(entry, p) in order.iter() {
            if best.is_some_and(|b| any || b.t < entry) {
                break;
            }
            let domain = Domain {
                u: [0.0, 1.0],
                v: [0.0, 1.0],
            };
            let t_min = match own {
                Some((q, near)) if q == p => t_min.max(near),
                _ => t_min,
            };
            self.visit_node(&ray, p as usize, 0, (0, 0), domain, t_min, &mut best, t_max);
        }
        best
    }

    /// Whether any patch blocks the ray between `t_min` and `t_max`.
    pub fn occluded(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        crate::ray_path!();
        self.nearest_root(ray, t_min, t_max, None, true).is_some()
    }

    /// Visits quadtree node `(level, ij)` of patch `p`, children nearest first.
    #[allow(clippy::too_many_arguments)]
    fn visit_node(
        &self,
        ray: &Ray64,
        p: usize,
        level: u32,
        (i, j): (usize, usize),
        domain: Domain,
        t_min: f64,
        best: &mut Option<Root>,
        t_max: f64,
    ) {
        crate::ray_path!();
        if level == LEVELS {
            let leaf = (p << (2 * LEVELS)) + (i << LEVELS) + j;
            let cone = &self.cones[leaf];
            // Newton's first step from the stored tangent plane, kept inside the leaf.
            let guess = self.tangents[leaf].step(ray).map(|(du, dv, t)| {
                let centre = |r: [f64; 2], x: f64| (0.5 * (r[0] + r[1]) + x).clamp(r[0], r[1]);
                (centre(domain.u, du), centre(domain.v, dv), t)
            });
            self.solve(ray, p, domain, None, (cone, guess), 0, t_min, best, t_max);
            return;
        }
        let children = domain.quarters();
        let limit = best.map_or(t_max, |b| b.t);
        let mut hit = [(f64::INFINITY, 0usize); 4];
        let mut count = 0;
        let entries = ray.enters4(&self.children[p * INNER + node(level, i, j)], t_min, limit);
        for (c, entry) in entries.into_iter().enumerate() {
            if entry != f64::INFINITY {
                hit[count] = (entry, c);
                count += 1;
            }
        }
        let hit = &mut hit[..count];
        nearest_first(hit);
        for &(entry, c) in hit.iter() {
            if best.is_some_and(|b| b.t < entry) {
                break;
            }
            let child = (2 * i + c / 2, 2 * j + c % 2);
            self.visit_node(ray, p, level + 1, child, children[c], t_min, best, t_max);
        }
    }

    /// Finds the nearest root in `domain` of patch `p`: Newton from the centre, trusted when it
    /// converges inside the domain on a ray that does not graze; otherwise the domain is split
    /// (up to `EXTRA_LEVELS` times) and its quarters whose hulls the ray meets are solved.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn solve(
        &self,
        ray: &Ray64,
        p: usize,
        domain: Domain,
        piece: Option<&BicubicPatch>,
        (cone, guess): (&Cone, Option<(f64, f64, f64)>),
        extra: u32,
        t_min: f64,
        best: &mut Option<Root>,
        t_max: f64,
    ) {
        crate::ray_path!();
        let patch = &self.patches[p];
        let limit = best.map_or(t_max, |b| b.t);
        let accept = |(u, v, t): (f64, f64, f64), best: &mut Option<Root>| {
            if t > t_min && t < best.map_or(t_max, |b| b.t) {
                let patch = p as u32;
                *best = Some(Root { patch, u, v, t });
            }
        };
        // A collapsed edge has no normal to judge by; the pole is one point.
        if let Some(pole) = newton::pole_hit(patch, self.poles[p], ray, &domain) {
            accept(pole, best);
        }
        let tolerance = self.scales[p] * TOLERANCE;
        let root = newton(patch, ray, &domain, (0.5, 0.5), guess, tolerance);
        // `steep`: the ray is steeper than the leaf's normal cone, so it crosses this piece (a
        // part of the leaf, whose normals lie in the same cone) at most once.
        let steep = cone.is_steep(ray);
        let root = root.map(|(u, v, t, _)| ((u, v, t), steep));
        // Near a pole the patch's polynomial continues past the collapsed edge as a mirror image
        // of the surface, and a ray passing within rounding of the pole can converge there. That
        // point is the pole itself, as far as the ray can tell: it is taken at the pole.
        let root = root.map(|((u, v, t), steep)| (self.onto_pole(p, &domain, u, v, t), steep));
        match root {
            Some(((u, v, t), true)) => {
                // A steep crossing inside the domain is its only root; one outside it belongs
                // to a neighbour, and leaves this piece without one.
                if domain.contains(u, v) {
                    accept((u, v, t), best);
                }
                return;
            }
            root if extra == EXTRA_LEVELS => {
                // As fine as it goes, and still grazing (or Newton failed from the centre):
                // the ray may dip in and out of this piece. Newton from each quarter's centre
                // and each corner too (a grazing ray that enters at the piece's edge draws a
                // centre start to its exit, or away); the nearest root wins.
                let starts = [
                    (0.25, 0.25),
                    (0.25, 0.75),
                    (0.75, 0.25),
                    (0.75, 0.75),
                    (0.0, 0.0),
                    (0.0, 1.0),
                    (1.0, 0.0),
                    (1.0, 1.0),
                ];
                // Where the centre start failed, the corners are what is left to try.
                let starts = if root.is_some() {
                    &starts[..]
                } else {
                    &starts[4..]
                };
                let others = starts
                    .iter()
                    .filter_map(|&s| newton(patch, ray, &domain, s, None, tolerance))
                    .map(|(u, v, t, _)| self.onto_pole(p, &domain, u, v, t));
                for (u, v, t) in root.map(|r| r.0).into_iter().chain(others) {
                    if domain.contains(u, v) {
                        accept((u, v, t), best);
                    }
                }
                return;
            }
            _ => {}
        }
        // The quarters' control points, split from this piece's (itself restricted once, at
        // the first split), and their hulls.
        let scale = self.scales[p];
        let restricted;
        let own = match piece {
            Some(piece) => piece,
            None => {
                restricted = patch.sub_patch(domain.u, domain.v);
                &restricted
            }
        };
        let pieces = own.quarters();
        let mut quarters = [(f64::INFINITY, 0usize); 4];
        let mut count = 0;
        for (k, piece) in pieces.iter().enumerate() {
            if let Some(entry) = ray.enters(&padded_hull(piece, scale), t_min, limit) {
                quarters[count] = (entry, k);
                count += 1;
            }
        }
        let quarters = &mut quarters[..count];
        nearest_first(quarters);
        let domains = domain.quarters();
        for &(entry, k) in quarters.iter() {
            if best.is_some_and(|b| b.t < entry) {
                break;
            }
            // A quarter's normals lie in its leaf's cone: the leaf's judgement holds.
            let q = domains[k];
            self.solve(
                ray,
                p,
                q,
                Some(&pieces[k]),
                (cone, None),
                extra + 1,
                t_min,
                best,
                t_max,
            );
        }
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

/// Sorts up to four `(entry, child)` pairs by entry: insertion sort, cheaper than the
/// library's at this size.
pub(super) fn nearest_first(hits: &mut [(f64, usize)]) {
    crate::ray_path!();
    for a in 1..hits.len() {
        let mut b = a;
        while b > 0 && hits[b].0 < hits[b - 1].0 {
            hits.swap(b, b - 1);
            b -= 1;
        }
    }
}

/// Index of sub-patch `(i, j)` of quadtree level `level` among a patch's boxes.
pub(super) fn node(level: u32, i: usize, j: usize) -> usize {
    crate::ray_path!();
    (4usize.pow(level) - 1) / 3 + (i << level) + j
}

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
