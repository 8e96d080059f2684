//! The surface area heuristic: what a node or a leaf is expected to cost a ray, and the
//! binned search (Wald 2007) for the split plane of least cost. The build chooses its splits
//! with it, the eight-wide collapse its plan, and `TreeStats` reports a tree's cost by it.

use super::{wide, Aabb};
use glam::Vec4;
use rayon::prelude::*;

/// A triangle's box during the build, with its mesh index in `bounds.min.w` (bit pattern).
#[derive(Clone, Copy)]
pub(super) struct Primitive {
    pub(super) bounds: Aabb,
}

impl Primitive {
    pub(super) fn id(&self) -> u32 {
        crate::ray_path!();
        self.bounds.min.w.to_bits()
    }
    /// Twice the box centre (the factor cancels in binning); w is meaningless.
    pub(super) fn centroid2(&self) -> Vec4 {
        crate::ray_path!();
        self.bounds.min + self.bounds.max
    }
}

/// SAH bins per axis; 16 is the usual quality/speed balance for binned builds.
pub(super) const BINS: usize = 16;
// `Binning::bins` masks an index with BINS - 1.
const _: () = assert!(BINS.is_power_of_two());
/// Cost of visiting a node, relative to one triangle test: larger leaves fill their four-wide
/// blocks, so the build is faster and the tree smaller at no cost to the walk. Chosen by
/// measurement against other values: see the performance notes (book/src/performance.md, "What the code's comments measured").
pub const TRAVERSAL_COST: f32 = 4.0;

/// The triangle tests a leaf of `triangles` costs: a block tests its four lanes at once,
/// filled or not, so the SAH counts whole blocks (a smaller tree and faster rays than
/// counting triangles one by one: see the performance notes (book/src/performance.md, "What the code's comments measured")).
pub(super) fn lanes_tested(triangles: usize) -> usize {
    crate::ray_path!();
    triangles.div_ceil(wide::BLOCK) * wide::BLOCK
}

/// Nodes at least this large are binned in parallel chunks of this size.
pub(super) const PARALLEL_BINNING: usize = 32 * 1024;

/// Maps a primitive's centroid to its bin on each axis.
pub(super) struct Binning {
    lo: Vec4,
    scale: Vec4,
}

impl Binning {
    pub(super) fn new(centroids: &Aabb) -> Binning {
        crate::ray_path!();
        let extent = centroids.max - centroids.min;
        let scale = Vec4::select(
            extent.cmpgt(Vec4::ZERO),
            Vec4::splat(BINS as f32) / extent,
            Vec4::ZERO,
        );
        Binning {
            lo: centroids.min,
            scale,
        }
    }
    /// The side of the plane after bin `bin` on `axis` (below the last bin): the binning's
    /// own arithmetic, compared with the plane instead of rounded to a bin.
    pub(super) fn left_of(&self, axis: usize, bin: usize) -> LeftOf {
        crate::ray_path!();
        LeftOf {
            axis,
            lo: self.lo[axis],
            scale: self.scale[axis],
            plane: (bin + 1) as f32,
        }
    }
    #[inline]
    pub(super) fn bins(&self, p: &Primitive) -> [usize; 3] {
        crate::ray_path!();
        // Clamped before the conversion (NaN clamps to 0), so one SIMD truncation is exact
        // for every lane; `as i32` per lane would check each for NaN and overflow again.
        let b = ((p.centroid2() - self.lo) * self.scale)
            .max(Vec4::ZERO)
            .min(Vec4::splat((BINS - 1) as f32));
        let b = ::wide::f32x4::from(b.to_array())
            .fast_trunc_int()
            .to_array();
        // Already 0..BINS; the mask says so to the compiler, which then checks no index.
        [b[0], b[1], b[2]].map(|x| x as usize & (BINS - 1))
    }
}

/// Which primitives fall in a bin at or before a split plane's.
pub(super) struct LeftOf {
    pub(super) axis: usize,
    lo: f32,
    scale: f32,
    plane: f32,
}

impl LeftOf {
    /// Whether `p`'s bin is at or before the plane's: `floor(x) <= bin` is `x < bin + 1`, and
    /// a NaN or negative `x` is bin 0, as `Binning::bins` rounds them.
    #[inline]
    pub(super) fn holds(&self, p: &Primitive) -> bool {
        crate::ray_path!();
        let c = p.bounds.min[self.axis] + p.bounds.max[self.axis];
        let x = (c - self.lo) * self.scale;
        x < self.plane || x.is_nan()
    }
}

/// Per axis, per bin: the bounds and the number of primitives.
/// (Bounds and counts apart: a pair would pad each count to 16 bytes.)
pub(super) struct Bins {
    pub(super) bounds: [[Aabb; BINS]; 3],
    counts: [[u32; BINS]; 3],
}

impl Bins {
    const EMPTY: Bins = Bins {
        bounds: [[Aabb::EMPTY; BINS]; 3],
        counts: [[0; BINS]; 3],
    };
}

pub(super) fn bin_primitives(prims: &[Primitive], binning: &Binning) -> Bins {
    crate::ray_path!();
    let mut bins = Bins::EMPTY;
    add_to_bins(prims, binning, &mut bins);
    bins
}

pub(super) fn add_to_bins(prims: &[Primitive], binning: &Binning, bins: &mut Bins) {
    crate::ray_path!();
    for p in prims {
        for (axis, bin) in binning.bins(p).into_iter().enumerate() {
            bins.bounds[axis][bin].grow(&p.bounds);
            bins.counts[axis][bin] += 1;
        }
    }
}

pub(super) fn merge_bins(mut a: Bins, b: Bins) -> Bins {
    crate::ray_path!();
    for axis in 0..3 {
        for bin in 0..BINS {
            a.bounds[axis][bin].grow(&b.bounds[axis][bin]);
            a.counts[axis][bin] += b.counts[axis][bin];
        }
    }
    a
}

/// A SAH split plane: after bin `bin` on `axis`, with the two sides' bounds.
pub(super) struct Split {
    pub(super) axis: usize,
    pub(super) bin: usize,
    pub(super) cost: f32,
    pub(super) left: Aabb,
    pub(super) right: Aabb,
}

/// The best binned SAH plane, its cost in triangle tests, and the bounds either side.
pub(super) fn best_split(prims: &[Primitive], bounds: &Aabb, centroids: &Aabb) -> Option<Split> {
    crate::ray_path!();
    let binning = Binning::new(centroids);
    // Min, max and counts do not depend on order: parallel binning gives the same bins.
    // Binned where it stays (a Bins is 1.7 kB, and small nodes are most of the calls).
    let mut bins = Bins::EMPTY;
    if prims.len() >= PARALLEL_BINNING {
        bins = prims
            .par_chunks(PARALLEL_BINNING)
            .map(|chunk| bin_primitives(chunk, &binning))
            .reduce(|| Bins::EMPTY, merge_bins);
    } else {
        add_to_bins(prims, &binning, &mut bins);
    }
    let mut best: Option<Split> = None;
    for (axis, (bins, counts)) in bins.bounds.iter().zip(&bins.counts).enumerate() {
        if binning.scale[axis] == 0.0 {
            continue;
        }
        // Only planes after a filled bin: one after an empty bin splits the primitives as
        // the one after the filled bin before it does, at the same cost, and the first of
        // equal costs wins. Small nodes fill few of their bins.
        let mut filled = [0usize; BINS];
        let mut m = 0;
        for (i, &count) in counts.iter().enumerate() {
            filled[m] = i;
            m += (count > 0) as usize;
        }
        let filled = &filled[..m];
        // Sweep from the right for the bounds and count right of each filled bin's plane.
        let mut right = [(Aabb::EMPTY, 0u32); BINS];
        for j in (1..m).rev() {
            let (b, n) = if j + 1 < m {
                right[j + 1]
            } else {
                (Aabb::EMPTY, 0)
            };
            right[j] = (b.union(&bins[filled[j]]), n + counts[filled[j]]);
        }
        let (mut left, mut n) = (Aabb::EMPTY, 0);
        for j in 0..m.saturating_sub(1) {
            left.grow(&bins[filled[j]]);
            n += counts[filled[j]];
            let (right_bounds, right_count) = right[j + 1];
            // The sides' areas times their tests; normalised by the parent's area below.
            let cost = left.half_area() * lanes_tested(n as usize) as f32
                + right_bounds.half_area() * lanes_tested(right_count as usize) as f32;
            if best.as_ref().is_none_or(|b| cost < b.cost) {
                best = Some(Split {
                    axis,
                    bin: filled[j],
                    cost,
                    left,
                    right: right_bounds,
                });
            }
        }
    }
    let parent_area = bounds.half_area().max(f32::MIN_POSITIVE);
    best.map(|b| Split {
        cost: TRAVERSAL_COST + b.cost / parent_area,
        ..b
    })
}
