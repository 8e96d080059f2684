//! The exact intersector at a leaf: Newton's method where it can be trusted, a split into
//! quarters where it cannot, and many starts on the finest pieces, so that the nearest root is
//! found, not just a root.

use super::{
    nearest_first, newton, padded_hull, Cone, Domain, ExactPatches, Ray64, Root, EXTRA_LEVELS,
    TOLERANCE,
};
use crate::geometry::bezier::BicubicPatch;

impl ExactPatches {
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
        if let Some(pole) = self.pole_hit(ray, p, &domain) {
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
}
