//! The binned SAH build (Wald 2007): at each node, triangles are binned by centroid along each
//! axis and split at the plane of least expected cost. Large subtrees are built on other
//! threads; min, max and counts do not depend on order, so the tree is the same for any thread
//! count.

use super::sah::{best_split, lanes_tested, Binning, Primitive};
use super::walk::MAX_DEPTH;
use super::{binary_stats, Aabb, Bvh, Node, Pair, TreeStats, AXIS_SHIFT};
use super::{collapse, wide};
use glam::Vec3;
use rayon::prelude::*;

/// The build's tree above `PARALLEL_THRESHOLD`; below it each subtree is built on one thread
/// straight into its final layout (`Flat`), so the build makes a few hundred boxes, not one
/// per node (a boxed node per node cost memory the allocator kept: see
/// the performance notes (book/src/performance.md, "What the code's comments measured")).
enum BuildNode {
    /// Primitives `start .. start + count` of the reordered array.
    Leaf(u32, u32, Aabb),
    /// Children, bounds, and the axis the split plane is normal to.
    Interior(Box<BuildNode>, Box<BuildNode>, Aabb, u32),
    /// A subtree already laid out: its root, and its pairs in depth-first order, the roots'
    /// and interior nodes' pair indices counted from the start of the vector.
    Flat(Node, Vec<Pair>),
}

impl BuildNode {
    /// Pairs the subtree will have once flattened.
    fn pair_count(&self) -> usize {
        match self {
            BuildNode::Leaf(..) => 0,
            BuildNode::Interior(l, r, ..) => 1 + l.pair_count() + r.pair_count(),
            BuildNode::Flat(_, pairs) => pairs.len(),
        }
    }
}

/// Leaves never hold more than this many triangles (unless their centroids coincide).
const MAX_LEAF: usize = 8;
/// Subtrees at least this large are built on another thread.
const PARALLEL_THRESHOLD: usize = 4096;

impl Bvh {
    /// Builds the hierarchy. Triangles are given by vertex positions and index triples.
    pub fn build(positions: &[Vec3], triangles: &[[u32; 3]]) -> Bvh {
        crate::ray_path!();
        Bvh::build_with_leaf_size(positions, triangles, wide::MAX_LEAF)
    }

    /// `build`, with leaves of at most `max_leaf` triangles (at least 1): larger ones are
    /// split in four until they fit. Only the depth limit makes leaves too large for a node's
    /// count of blocks (`u16`); tests call this with 1 to exercise that split on any mesh.
    #[doc(hidden)]
    pub fn build_with_leaf_size(
        positions: &[Vec3],
        triangles: &[[u32; 3]],
        max_leaf: usize,
    ) -> Bvh {
        crate::ray_path!();
        let mut prims: Vec<Primitive> = triangles
            .par_iter()
            .enumerate()
            .map(|(i, t)| {
                let mut bounds = Aabb::EMPTY;
                for &v in t {
                    bounds.grow_point(positions[v as usize].extend(0.0));
                }
                bounds.min.w = f32::from_bits(i as u32);
                Primitive { bounds }
            })
            .collect();
        let mut bvh = Bvh {
            nodes: Vec::new(),
            stats: TreeStats {
                interior_nodes: 0,
                leaves: 0,
                max_depth: 0,
                sah_cost: 0.0,
            },
            blocks: Vec::new(),
            depth: 0,
            nodes8: Vec::new(),
        };
        if prims.is_empty() {
            return bvh;
        }
        let (bounds, centroids) = bounds_of(&prims);
        let root = build_node(&mut prims, 0, 0, bounds, centroids);
        // The mesh index in each slot is all that is left to know of the primitives.
        let ids: Vec<u32> = prims.iter().map(Primitive::id).collect();
        drop(prims);
        // Flatten depth-first: the layout depends only on the tree, not on thread timing.
        let mut binary = Binary {
            pairs: Vec::with_capacity(root.pair_count()),
        };
        let root = binary.flatten(root);
        bvh.stats = binary_stats(&root, &binary.pairs);
        let max_leaf = max_leaf.clamp(1, wide::MAX_LEAF);
        // Both collapses at once: each is one pass over the binary tree.
        let (four, eight) = rayon::join(
            || collapse::collapse(&root, &binary.pairs, max_leaf),
            || eight_wide().then(|| collapse::collapse8(&root, &binary.pairs, max_leaf)),
        );
        let runs;
        (bvh.nodes, runs, bvh.depth) = four;
        if let Some((nodes8, runs8, _)) = eight.filter(|e| e.2 <= wide::DEEPEST8) {
            bvh.nodes8 = collapse::share_blocks(nodes8, &runs8, &runs).unwrap_or_default();
        }
        drop(binary);
        bvh.blocks = collapse::fill_blocks(&runs, |s| {
            let id = ids[s];
            (id, triangles[id as usize].map(|v| positions[v as usize]))
        });
        bvh
    }
}

/// Whether single rays on this CPU walk an eight-wide tree (AVX2, `walk8.rs`).
fn eight_wide() -> bool {
    #[cfg(target_arch = "x86_64")]
    return super::walk8::available();
    #[cfg(not(target_arch = "x86_64"))]
    return false;
}

/// The binary tree, laid out: interior nodes' children by pair.
struct Binary {
    pairs: Vec<Pair>,
}

impl Binary {
    /// The node for `node`, with its descendants' pairs appended.
    fn flatten(&mut self, node: BuildNode) -> Node {
        match node {
            BuildNode::Leaf(start, count, b) => Node::new(&b, start, count),
            BuildNode::Interior(left, right, b, axis) => {
                let pair = self.pairs.len();
                self.pairs.push(Pair([Node::new(&Aabb::EMPTY, 0, 0); 2]));
                self.pairs[pair] = Pair([self.flatten(*left), self.flatten(*right)]);
                Node::new(&b, pair as u32 | axis << AXIS_SHIFT, 0)
            }
            BuildNode::Flat(root, pairs) => {
                let base = self.pairs.len() as u32;
                self.pairs
                    .extend(pairs.iter().map(|p| Pair(p.0.map(|n| n.rebased(base)))));
                root.rebased(base)
            }
        }
    }
}

impl Node {
    /// An interior node whose pair index moves `base` pairs on (a flattened subtree placed
    /// in the whole array); a leaf, whose index is a triangle slot, as it is.
    fn rebased(self, base: u32) -> Node {
        if self.count() > 0 {
            return self;
        }
        let axis = self.axis() as u32;
        Node::new(
            &self.bounds(),
            (self.first() as u32 + base) | axis << AXIS_SHIFT,
            0,
        )
    }
}

/// The bounds of the primitives and of their (doubled) centroids.
fn bounds_of(prims: &[Primitive]) -> (Aabb, Aabb) {
    let mut b = Aabb::EMPTY;
    let mut c = Aabb::EMPTY;
    for p in prims {
        b.grow(&p.bounds);
        c.grow_point(p.centroid2());
    }
    (b, c)
}

/// How a node over some primitives is made: a leaf, or an interior node whose first `mid`
/// primitives (after reordering) go left, with each side's bounds and centroid bounds.
enum Choice {
    Leaf,
    Split {
        axis: u32,
        mid: usize,
        sides: [(Aabb, Aabb); 2],
    },
}

/// Chooses how to make the node over `prims` (with these bounds and centroid bounds) at
/// `depth`, reordering `prims` so that each side is one run.
fn choose(prims: &mut [Primitive], depth: usize, bounds: &Aabb, centroids: &Aabb) -> Choice {
    // A node that fits one block is a leaf: split, it would cost a traversal step more and
    // still a block test per side (`lanes_tested`), so the SAH never splits it. Not binned.
    if prims.len() <= wide::BLOCK || depth >= MAX_DEPTH {
        return Choice::Leaf;
    }
    let Some(split) = best_split(prims, bounds, centroids) else {
        // All centroids coincide: no plane separates them; split the list in half.
        if prims.len() <= MAX_LEAF {
            return Choice::Leaf;
        }
        return median_split(prims, centroids);
    };
    if split.cost >= lanes_tested(prims.len()) as f32 && prims.len() <= MAX_LEAF {
        return Choice::Leaf;
    }
    // Partition by bin, left of the plane first (the same arithmetic as the binning).
    // Each side's centroid bounds are gathered on the way (one pass, not three).
    let left = Binning::new(centroids).left_of(split.axis, split.bin);
    let (mut lo, mut hi) = (0, prims.len());
    let (mut lc, mut rc) = (Aabb::EMPTY, Aabb::EMPTY);
    while lo < hi {
        let c = prims[lo].centroid2();
        if left.holds(&prims[lo]) {
            lc.grow_point(c);
            lo += 1;
        } else {
            rc.grow_point(c);
            hi -= 1;
            prims.swap(lo, hi);
        }
    }
    // Both sides of a SAH plane hold primitives (empty bins are never chosen), so each child
    // is smaller than its parent and the build ends. A partition that disagrees with the
    // binning would break that: in tests it fails here at once; elsewhere the node is split
    // in the middle, which always makes progress.
    debug_assert!(
        lo > 0 && lo < prims.len(),
        "the partition left a side empty ({lo} of {})",
        prims.len()
    );
    if lo == 0 || lo == prims.len() {
        return median_split(prims, centroids);
    }
    Choice::Split {
        axis: split.axis as u32,
        mid: lo,
        sides: [(split.left, lc), (split.right, rc)],
    }
}

/// Splits `prims` in the middle of the list, as it stands: each half is smaller, so the build
/// makes progress whatever the primitives.
fn median_split(prims: &[Primitive], centroids: &Aabb) -> Choice {
    let mid = prims.len() / 2;
    let (l, r) = prims.split_at(mid);
    Choice::Split {
        axis: 0,
        mid,
        sides: [(bounds_of(l).0, *centroids), (bounds_of(r).0, *centroids)],
    }
}

/// Builds the subtree over `prims`, which start at slot `offset` of the whole array and have
/// these bounds and centroid bounds. Reorders `prims` so that every leaf is one run. Large
/// subtrees split on two threads; small ones are laid out on this one.
fn build_node(
    prims: &mut [Primitive],
    offset: usize,
    depth: usize,
    bounds: Aabb,
    centroids: Aabb,
) -> BuildNode {
    if prims.len() < PARALLEL_THRESHOLD {
        let mut pairs = Vec::new();
        let root = build_flat(prims, offset, depth, bounds, centroids, &mut pairs);
        // Growth by doubling leaves a quarter spare on average; give it back.
        pairs.shrink_to_fit();
        return BuildNode::Flat(root, pairs);
    }
    match choose(prims, depth, &bounds, &centroids) {
        Choice::Leaf => BuildNode::Leaf(offset as u32, prims.len() as u32, bounds),
        Choice::Split {
            axis,
            mid,
            sides: [(lb, lc), (rb, rc)],
        } => {
            let (l, r) = prims.split_at_mut(mid);
            let (a, b) = rayon::join(
                || build_node(l, offset, depth + 1, lb, lc),
                || build_node(r, offset + mid, depth + 1, rb, rc),
            );
            BuildNode::Interior(Box::new(a), Box::new(b), bounds, axis)
        }
    }
}

/// `build_node` on one thread, straight into `pairs` depth-first (a node's pair, then its
/// left subtree's, then its right's: the order `Bvh::flatten` lays out), returning the root.
fn build_flat(
    prims: &mut [Primitive],
    offset: usize,
    depth: usize,
    bounds: Aabb,
    centroids: Aabb,
    pairs: &mut Vec<Pair>,
) -> Node {
    match choose(prims, depth, &bounds, &centroids) {
        Choice::Leaf => Node::new(&bounds, offset as u32, prims.len() as u32),
        Choice::Split {
            axis,
            mid,
            sides: [(lb, lc), (rb, rc)],
        } => {
            let pair = pairs.len();
            let placeholder = Node::new(&Aabb::EMPTY, 0, 0);
            pairs.push(Pair([placeholder; 2]));
            let (l, r) = prims.split_at_mut(mid);
            let a = build_flat(l, offset, depth + 1, lb, lc, pairs);
            let b = build_flat(r, offset + mid, depth + 1, rb, rc, pairs);
            pairs[pair] = Pair([a, b]);
            Node::new(&bounds, pair as u32 | axis << AXIS_SHIFT, 0)
        }
    }
}
