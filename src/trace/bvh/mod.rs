//! A bounding volume hierarchy over a triangle mesh: its memory layout here, and one idea a file:
//!
//! - `sah.rs`: the cost model and the binned search for the cheapest split;
//! - [`build`]: the binned SAH build of a binary tree, parallel and deterministic;
//! - `collapse.rs` and `plan.rs`: the binary tree collapsed four-wide, and eight-wide by an
//!   SAH-optimal plan; `children.rs`: a wide node's children while it is made, and their
//!   visiting orders; `wide.rs`: the two node layouts;
//! - `walk.rs`: what every walk shares (the stack, the children's order, the slab tests, the
//!   leaf step);
//! - [`walk4`]: single rays on the four-wide tree, and every query;
//! - `walk8.rs`: single rays on the eight-wide tree in AVX2;
//! - [`walk_packet`]: coherent rays walking together in SIMD lanes, and their lanes.
//!
//! The tutorial tests every triangle for every ray; chapter 8 shows why that cannot scale.
//! A traversal step tests a node's four child boxes in one SIMD step, and a leaf's triangles,
//! four to a block, in another. Where the CPU has AVX2 the build also collapses the tree
//! eight-wide over the same blocks, for single rays; packets walk the four-wide tree. The build
//! is parallel (rayon) and deterministic: the trees depend only on the triangles (and, for the
//! eight-wide one being there at all, on the CPU).

pub mod build;
mod children;
mod collapse;
mod plan;
mod sah;
mod walk;
pub mod walk4;
#[cfg(target_arch = "x86_64")]
mod walk8;
pub mod walk_packet;
mod wide;

use crate::trace::triangle::Corners4;
use glam::{Vec3, Vec4};

/// A node of the binary tree the build makes (then collapses four-wide): its box, with the child or leaf index in `min.w` and the leaf's triangle count in
/// `max.w` (as bit patterns), so a node is two SIMD loads and 32 bytes: two to a cache line.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
struct Node {
    min: Vec4,
    max: Vec4,
}

/// Interior nodes keep their split axis in the top two bits of `first`.
const AXIS_SHIFT: u32 = 30;

impl Node {
    /// Interior: `first` is the first child (the second follows), `count` is 0.
    /// Leaf: `first` is the first triangle slot, `count` the number of triangles.
    fn new(b: &Aabb, first: u32, count: u32) -> Node {
        crate::ray_path!();
        Node {
            min: b.min.truncate().extend(f32::from_bits(first)),
            max: b.max.truncate().extend(f32::from_bits(count)),
        }
    }
    fn first(&self) -> usize {
        crate::ray_path!();
        (self.min.w.to_bits() & !(3 << AXIS_SHIFT)) as usize
    }
    /// An interior node's split axis (0, 1, 2).
    fn axis(&self) -> usize {
        crate::ray_path!();
        (self.min.w.to_bits() >> AXIS_SHIFT) as usize
    }
    fn count(&self) -> usize {
        crate::ray_path!();
        self.max.w.to_bits() as usize
    }
    fn bounds(&self) -> Aabb {
        crate::ray_path!();
        Aabb {
            min: self.min,
            max: self.max,
        }
    }
}

/// Two sibling nodes in one 64-byte cache line: a traversal step reads one line.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
struct Pair([Node; 2]);

/// A BVH over a fixed set of triangles, with their vertices copied in leaf order, four to a
/// block. Two trees compare equal when every node and every block is the same, bit for bit.
#[derive(Debug, Clone, PartialEq)]
pub struct Bvh {
    /// The four-wide nodes the traversal walks, the root first; none for no triangles.
    nodes: Vec<wide::Wide>,
    /// The leaves' triangles, four to a block, in the order the leaves were laid out.
    blocks: Vec<Block>,
    /// The binary tree's figures, measured when it was built.
    stats: TreeStats,
    /// Levels of wide nodes on the longest path: a walk's stack holds at most three
    /// children per level.
    depth: usize,
    /// The eight-wide nodes single rays walk where the CPU has AVX2 (`walk8.rs`), over
    /// the same blocks; none elsewhere, or for a tree deeper than that walk's stack.
    nodes8: Vec<wide::Wide8>,
}

/// Four triangles of a leaf side by side, so that one SIMD test checks all four; a leaf
/// with fewer leaves lanes empty (NaN corners, which no ray hits).
#[derive(Debug, Clone, Copy)]
#[repr(C, align(16))]
struct Block {
    corners: Corners4,
    /// Each lane's mesh index (`u32::MAX` for an empty lane).
    ids: [u32; 4],
}

/// Blocks are equal when their bits are: empty lanes' NaN corners compare equal.
impl PartialEq for Block {
    fn eq(&self, other: &Block) -> bool {
        crate::ray_path!();
        let bits = |b: &Block| b.corners.map(|c| c.map(|v| v.to_array().map(f32::to_bits)));
        self.ids == other.ids && bits(self) == bits(other)
    }
}

impl Block {
    /// Triangle `lane`'s corners.
    fn corners(&self, lane: usize) -> [Vec3; 3] {
        crate::ray_path!();
        self.corners.map(|c| {
            Vec3::new(
                c[0].to_array()[lane],
                c[1].to_array()[lane],
                c[2].to_array()[lane],
            )
        })
    }
}

/// A box; the w lanes are ignored.
#[derive(Clone, Copy)]
struct Aabb {
    min: Vec4,
    max: Vec4,
}

impl Aabb {
    const EMPTY: Aabb = Aabb {
        min: Vec4::splat(f32::INFINITY),
        max: Vec4::splat(f32::NEG_INFINITY),
    };
    fn grow(&mut self, b: &Aabb) {
        crate::ray_path!();
        self.min = self.min.min(b.min);
        self.max = self.max.max(b.max);
    }
    fn grow_point(&mut self, p: Vec4) {
        crate::ray_path!();
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    fn union(mut self, b: &Aabb) -> Aabb {
        crate::ray_path!();
        self.grow(b);
        self
    }
    fn half_area(&self) -> f32 {
        crate::ray_path!();
        let e = (self.max - self.min).truncate().max(Vec3::ZERO);
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

/// What a tree looks like, for tests and chapter 8: its size and its SAH cost.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TreeStats {
    /// Interior nodes.
    pub interior_nodes: usize,
    /// Leaves.
    pub leaves: usize,
    /// The deepest leaf's depth (the root is 0).
    pub max_depth: usize,
    /// The surface area heuristic's expected cost of a ray through the root, in triangle
    /// tests: each node's area relative to the root's, times one traversal step for an
    /// interior node or, for a leaf, its triangles rounded up to whole blocks of four (a
    /// block's lanes are tested together).
    pub sah_cost: f64,
}

impl Bvh {
    /// Bytes held: nodes, and the blocks of reordered vertices and their mesh ids.
    pub fn memory_bytes(&self) -> usize {
        crate::ray_path!();
        self.nodes.len() * std::mem::size_of::<wide::Wide>()
            + self.nodes8.len() * std::mem::size_of::<wide::Wide8>()
            + self.blocks.len() * std::mem::size_of::<Block>()
    }

    /// The binary tree's size, depth and SAH cost (`sah::TRAVERSAL_COST` per interior
    /// node), as built, before it was collapsed four-wide.
    pub fn stats(&self) -> TreeStats {
        crate::ray_path!();
        self.stats
    }

    /// Levels of four-wide nodes on the tree's longest path (the root's is 1): how deep a
    /// walk's stack may grow.
    pub fn levels(&self) -> usize {
        crate::ray_path!();
        self.depth
    }

    /// The same tree with single rays on the four-wide walk, as on a CPU without AVX2: what
    /// the eight-wide walk must agree with, and what it gains.
    pub fn four_wide_only(mut self) -> Bvh {
        crate::ray_path!();
        self.nodes8 = Vec::new();
        self
    }
}

/// The figures of the binary tree `root` over `pairs`, in one pass from the last pair to
/// the first (a pair's children's pairs come after it).
fn binary_stats(root: &Node, pairs: &[Pair]) -> TreeStats {
    crate::ray_path!();
    let root_area = root.bounds().half_area().max(f32::MIN_POSITIVE) as f64;
    let cost = |n: &Node| {
        let area = n.bounds().half_area() as f64 / root_area;
        area * match n.count() {
            0 => sah::TRAVERSAL_COST as f64,
            count => sah::lanes_tested(count) as f64,
        }
    };
    // Per pair, the height of the taller of its two subtrees (a leaf's is 0).
    let mut heights = vec![0usize; pairs.len()];
    let height = |n: &Node, heights: &[usize]| match n.count() {
        0 => 1 + heights[n.first()],
        _ => 0,
    };
    let mut sah_cost = 0.0;
    for p in (0..pairs.len()).rev() {
        let [l, r] = &pairs[p].0;
        heights[p] = height(l, &heights).max(height(r, &heights));
        sah_cost += cost(l) + cost(r);
    }
    TreeStats {
        interior_nodes: pairs.len(),
        leaves: pairs.len() + 1,
        max_depth: height(root, &heights),
        sah_cost: sah_cost + cost(root),
    }
}
