//! Bicubic Bézier patches: position, tangents and the exact normal at any (u, v).

use glam::DVec3;

/// A bicubic Bézier patch: 4×4 control points, `points[i][j]` weighted by `B_i(u) B_j(v)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BicubicPatch {
    /// Control points, row `i` along u.
    pub points: [[DVec3; 4]; 4],
}

/// A cubic Bézier curve split at `t` into its two halves (de Casteljau).
fn split(c: [DVec3; 4], t: f64) -> ([DVec3; 4], [DVec3; 4]) {
    let ab = c[0].lerp(c[1], t);
    let bc = c[1].lerp(c[2], t);
    let cd = c[2].lerp(c[3], t);
    let abc = ab.lerp(bc, t);
    let bcd = bc.lerp(cd, t);
    let mid = abc.lerp(bcd, t);
    ([c[0], ab, abc, mid], [mid, bcd, cd, c[3]])
}

/// The cubic Bézier curve with control points `c` restricted to `[t0, t1]`: split at `t1`,
/// keep the left part, split that at `t0 / t1`, keep the right part.
fn restrict(c: [DVec3; 4], t0: f64, t1: f64) -> [DVec3; 4] {
    let left = if t1 < 1.0 { split(c, t1).0 } else { c };
    if t0 <= 0.0 {
        return left;
    }
    split(left, if t1 > 0.0 { t0 / t1 } else { 0.0 }).1
}

/// The four cubic Bernstein polynomials and their derivatives at `t`.
fn bernstein(t: f64) -> ([f64; 4], [f64; 4]) {
    let s = 1.0 - t;
    (
        [s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t],
        [
            -3.0 * s * s,
            3.0 * s * (s - 2.0 * t),
            3.0 * t * (2.0 * s - t),
            3.0 * t * t,
        ],
    )
}

impl BicubicPatch {
    /// Position and the two partial derivatives (∂S/∂u, ∂S/∂v) at `(u, v)`.
    pub fn evaluate(&self, u: f64, v: f64) -> (DVec3, DVec3, DVec3) {
        crate::ray_path!();
        let (bu, du) = bernstein(u);
        let (bv, dv) = bernstein(v);
        // Each row (fixed i) as a curve in v and its v-derivative, then those along u: 44
        // vector multiply-adds instead of 48 and as many scalar products (the intersector's
        // Newton steps spend most of their time here).
        let (mut p, mut su, mut sv) = (DVec3::ZERO, DVec3::ZERO, DVec3::ZERO);
        for i in 0..4 {
            let row = &self.points[i];
            let at_v = row[0] * bv[0] + row[1] * bv[1] + row[2] * bv[2] + row[3] * bv[3];
            let along_v = row[0] * dv[0] + row[1] * dv[1] + row[2] * dv[2] + row[3] * dv[3];
            p += bu[i] * at_v;
            su += du[i] * at_v;
            sv += bu[i] * along_v;
        }
        (p, su, sv)
    }

    /// The unnormalised normal ∂S/∂v × ∂S/∂u (the orientation the teapot data needs for
    /// outward normals).
    fn raw_normal(&self, u: f64, v: f64) -> DVec3 {
        let (_, su, sv) = self.evaluate(u, v);
        sv.cross(su)
    }

    /// The exact unit normal at `(u, v)`. Where a patch edge collapses to a point (the teapot's
    /// lid top and bottom centre) one derivative vanishes and the cross product is zero; the
    /// normal there is the limit from inside the patch, taken a tiny step towards its centre.
    pub fn normal(&self, u: f64, v: f64) -> DVec3 {
        crate::ray_path!();
        /// Relative size below which the cross product counts as vanished.
        const DEGENERATE: f64 = 1e-10;
        /// Parameter step towards the centre for the limit normal: error about 1e-6 rad.
        const STEP: f64 = 1e-6;
        let n = self.raw_normal(u, v);
        let scale = self.scale();
        if n.length() > DEGENERATE * scale * scale {
            return n.normalize();
        }
        let (u2, v2) = (u + (0.5 - u).signum() * STEP, v + (0.5 - v).signum() * STEP);
        let n = self.raw_normal(u2, v2);
        n.try_normalize().unwrap_or(DVec3::Z)
    }

    /// The patch restricted to `[u0, u1] × [v0, v1]`, as a Bézier patch of its own: its control
    /// hull bounds that piece of the surface (the convex hull property).
    pub fn sub_patch(&self, [u0, u1]: [f64; 2], [v0, v1]: [f64; 2]) -> BicubicPatch {
        crate::ray_path!();
        let mut rows = self.points;
        // Restrict each row (along v), then each column (along u).
        for row in rows.iter_mut() {
            *row = restrict(*row, v0, v1);
        }
        let columns: [[DVec3; 4]; 4] =
            std::array::from_fn(|j| restrict([0, 1, 2, 3].map(|i| rows[i][j]), u0, u1));
        BicubicPatch {
            points: std::array::from_fn(|i| std::array::from_fn(|j| columns[j][i])),
        }
    }

    /// The patch's four quarters, `[0, ½]²`, `[0, ½] × [½, 1]`, `[½, 1] × [0, ½]` and `[½, 1]²`
    /// (u first), each a patch of its own: one de Casteljau split at ½ per row and column.
    pub fn quarters(&self) -> [BicubicPatch; 4] {
        crate::ray_path!();
        // Along v, row by row; then along u, column by column.
        let mut halves = [[[DVec3::ZERO; 4]; 4]; 2];
        for (i, row) in self.points.iter().enumerate() {
            (halves[0][i], halves[1][i]) = split(*row, 0.5);
        }
        let along_u = |p: &[[DVec3; 4]; 4]| {
            let (mut low, mut high) = ([[DVec3::ZERO; 4]; 4], [[DVec3::ZERO; 4]; 4]);
            for j in 0..4 {
                let (a, b) = split([p[0][j], p[1][j], p[2][j], p[3][j]], 0.5);
                for i in 0..4 {
                    (low[i][j], high[i][j]) = (a[i], b[i]);
                }
            }
            (low, high)
        };
        let ((ll, hl), (lh, hh)) = (along_u(&halves[0]), along_u(&halves[1]));
        [ll, lh, hl, hh].map(|points| BicubicPatch { points })
    }

    /// The bounds of the control points: a box around the patch.
    pub fn hull_bounds(&self) -> (DVec3, DVec3) {
        crate::ray_path!();
        let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        for row in &self.points {
            for &p in row {
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        (lo, hi)
    }

    /// The size of the control hull (largest extent), for relative tolerances.
    pub fn scale(&self) -> f64 {
        crate::ray_path!();
        let (lo, hi) = self.hull_bounds();
        (hi - lo).max_element().max(f64::MIN_POSITIVE)
    }

    /// Exact area, ∫∫ |∂S/∂u × ∂S/∂v| du dv, by 8-point Gauss–Legendre on a `cells`² grid.
    pub fn area(&self, cells: usize) -> f64 {
        crate::ray_path!();
        const X: [f64; 4] = [
            0.183_434_642_495_649_8,
            0.525_532_409_916_329,
            0.796_666_477_413_626_7,
            0.960_289_856_497_536_3,
        ];
        const W: [f64; 4] = [
            0.362_683_783_378_362,
            0.313_706_645_877_887_3,
            0.222_381_034_453_374_5,
            0.101_228_536_290_376_3,
        ];
        let nodes: Vec<(f64, f64)> = X
            .iter()
            .zip(W)
            .flat_map(|(&x, w)| [(0.5 - 0.5 * x, 0.5 * w), (0.5 + 0.5 * x, 0.5 * w)])
            .collect();
        let h = 1.0 / cells as f64;
        let mut sum = 0.0;
        for ci in 0..cells {
            for cj in 0..cells {
                for &(x, wx) in &nodes {
                    for &(y, wy) in &nodes {
                        let (u, v) = ((ci as f64 + x) * h, (cj as f64 + y) * h);
                        sum += wx * wy * self.raw_normal(u, v).length();
                    }
                }
            }
        }
        sum * h * h
    }
}

/// The point at `x` along edge `e` of a patch, edges in the order u = 0, u = 1, v = 0, v = 1.
pub fn edge_point(patch: &BicubicPatch, e: usize, x: f64) -> DVec3 {
    crate::ray_path!();
    let (u, v) = [(0.0, x), (1.0, x), (x, 0.0), (x, 1.0)][e];
    patch.evaluate(u, v).0
}

/// For each patch and each of its edges (u = 0, u = 1, v = 0, v = 1), the other patches' edges
/// `(patch, edge)` that run through the same points, in either direction: the seams. Found by
/// position, at a quarter, half and three quarters along.
pub fn shared_edges(patches: &[BicubicPatch]) -> Vec<[Vec<(usize, usize)>; 4]> {
    crate::ray_path!();
    let probes: Vec<[[DVec3; 3]; 4]> = patches
        .iter()
        .map(|p| std::array::from_fn(|e| [0.25, 0.5, 0.75].map(|x| edge_point(p, e, x))))
        .collect();
    let near = |a: DVec3, b: DVec3| (a - b).length() <= 1e-9 * (1.0 + a.length());
    let same = |a: &[DVec3; 3], b: &[DVec3; 3]| {
        (near(a[0], b[0]) && near(a[1], b[1]) && near(a[2], b[2]))
            || (near(a[0], b[2]) && near(a[1], b[1]) && near(a[2], b[0]))
    };
    (0..patches.len())
        .map(|k| {
            std::array::from_fn(|e| {
                let mut with = Vec::new();
                for (other, theirs) in probes.iter().enumerate() {
                    for (f, edge) in theirs.iter().enumerate() {
                        if (other, f) != (k, e) && same(&probes[k][e], edge) {
                            with.push((other, f));
                        }
                    }
                }
                with
            })
        })
        .collect()
}
