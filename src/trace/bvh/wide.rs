//! The four-wide hierarchy the traversal walks: the binary tree of the build collapsed so that
//! each node holds up to four children's boxes side by side (`Vec4` lanes), tested for a ray
//! in one SIMD step. A node is 128 bytes, two cache lines. The collapse is written for any
//! node layout ([`Layout`]) up to eight wide.
//!
//! A subtree of at most four triangles becomes one leaf, its triangles one [`Block`] tested
//! in one SIMD step too; larger binary leaves take several blocks.
//!
//! Each node remembers, for each octant of ray direction, the order the binary tree would
//! have visited its children in (the nearer side of every split it collapsed first). Single
//! rays and packets take children in that order, so a ray meets the leaves in the same order
//! whichever path traces it, and finds the same hit, ties included.

use super::{Aabb, Block, Node, Pair};
use glam::{Vec3, Vec4};
use rayon::prelude::*;

/// Children per node.
pub const WIDTH: usize = 4;
/// Triangles per block.
pub const BLOCK: usize = 4;

/// A node: its children's boxes by axis, what each child is, and the visiting orders.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub(super) struct Wide {
    /// `[min x, min y, min z, max x, max y, max z]`, lane k for child k. Lanes without a
    /// child hold an empty box, which no ray enters.
    pub bounds: [Vec4; 6],
    /// Per child: a leaf's first block, or an interior child's node index.
    pub child: [u32; WIDTH],
    /// Per child: a leaf's number of blocks; 0 for an interior child.
    pub blocks: [u16; WIDTH],
    /// Per octant (bit k set: direction component k negative), the four lanes in visiting
    /// order, two bits each, first in the low bits; lanes without a child come last.
    pub order: [u8; 8],
}

impl Wide {
    /// Child `k`'s box, as `(min, max)`.
    pub fn child_bounds(&self, k: usize) -> ([f32; 3], [f32; 3]) {
        let lane = |axis: usize| self.bounds[axis].to_array()[k];
        ([lane(0), lane(1), lane(2)], [lane(3), lane(4), lane(5)])
    }
}

/// The widest node a collapse makes (the size of its `Shape`s).
pub const WIDTH8: usize = 8;

/// What the collapse needs of a node layout.
pub(super) trait Layout: Sized {
    /// Children per node.
    const WIDTH: usize;
    /// The most blocks one leaf child can name.
    const MAX_BLOCKS: usize;
    /// The node over `boxes` (empty lanes after the children) with `order(octant)`, the
    /// visiting order for each octant (`position_bits` bits per position).
    fn shell(boxes: &[Aabb], order: impl Fn(usize) -> u32) -> Self;
    /// Child `k` is node `child` (`blocks` 0) or a leaf of `blocks` blocks from `child`.
    fn set_child(&mut self, k: usize, child: u32, blocks: u16);
}

impl Layout for Wide {
    const WIDTH: usize = WIDTH;
    const MAX_BLOCKS: usize = u16::MAX as usize;
    fn shell(boxes: &[Aabb], order: impl Fn(usize) -> u32) -> Wide {
        Wide {
            bounds: planes::<WIDTH>(boxes).map(Vec4::from_array),
            child: [0; WIDTH],
            blocks: [0; WIDTH],
            order: std::array::from_fn(|octant| order(octant) as u8),
        }
    }
    fn set_child(&mut self, k: usize, child: u32, blocks: u16) {
        self.child[k] = child;
        self.blocks[k] = blocks;
    }
}

/// Plane p of every box, lane k for box k: min x, y, z, then max x, y, z; empty boxes after.
fn planes<const W: usize>(boxes: &[Aabb]) -> [[f32; W]; 6] {
    let boxes: [Aabb; W] = std::array::from_fn(|k| boxes.get(k).copied().unwrap_or(Aabb::EMPTY));
    std::array::from_fn(|p| boxes.map(|b| if p < 3 { b.min[p] } else { b.max[p - 3] }))
}

/// The most triangles a leaf child holds (its count of blocks is a `u16`); larger leaves
/// (only ever made at the build's depth limit) are split in four, in slot order, until each
/// run fits.
pub(super) const MAX_LEAF: usize = u16::MAX as usize * BLOCK;

/// The wide nodes for a binary tree (`root` and its `pairs`), depth first, the root's node
/// first; the slots each block will hold (first slot, count), in block order; and the levels
/// of nodes on the longest path.
pub(super) fn collapse<L: Layout>(
    root: &Node,
    pairs: &[Pair],
    max_leaf: usize,
) -> (Vec<L>, Vec<(u32, u8)>, usize) {
    // Triangles under each side of each pair; a pair's children's pairs come after it.
    let mut sizes = vec![[0u32; 2]; pairs.len()];
    for p in (0..pairs.len()).rev() {
        sizes[p] = pairs[p].0.map(|n| match n.count() {
            0 => sizes[n.first()].iter().sum(),
            count => count as u32,
        });
    }
    let mut c = Collapse {
        pairs,
        sizes,
        nodes: Vec::with_capacity(pairs.len() / 3 + 1),
        runs: Vec::with_capacity(pairs.len() / 2 + 1),
        depth: 0,
        max_leaf: max_leaf.min(L::MAX_BLOCKS * BLOCK),
    };
    if c.is_leaf(root) {
        c.place(&[*root], &Shape::single(), 1);
    } else {
        let (children, shape) = c.widen(root);
        c.place(&children, &shape, 1);
    }
    let (mut nodes, mut runs) = (c.nodes, c.runs);
    nodes.shrink_to_fit();
    runs.shrink_to_fit();
    (nodes, runs, c.depth)
}

/// The blocks over `runs` (first slot, count), in order, built in parallel; `slot(s)` is the
/// mesh index and corners of the triangle in slot `s`.
pub(super) fn fill_blocks(
    runs: &[(u32, u8)],
    slot: impl Fn(usize) -> (u32, [Vec3; 3]) + Sync,
) -> Vec<Block> {
    runs.par_iter()
        .map(|&(start, count)| {
            let mut corners = [[[f32::NAN; BLOCK]; 3]; 3];
            let mut ids = [u32::MAX; BLOCK];
            for lane in 0..count as usize {
                let (id, p) = slot(start as usize + lane);
                ids[lane] = id;
                for (c, p) in p.iter().enumerate() {
                    for (axis, x) in p.to_array().into_iter().enumerate() {
                        corners[c][axis][lane] = x;
                    }
                }
            }
            Block {
                corners: corners.map(|c| c.map(Vec4::from_array)),
                ids,
            }
        })
        .collect()
}

struct Collapse<'a, L> {
    pairs: &'a [Pair],
    sizes: Vec<[u32; 2]>,
    nodes: Vec<L>,
    /// Per block, its first slot and its number of triangles.
    runs: Vec<(u32, u8)>,
    /// Levels of nodes on the longest path from the root.
    depth: usize,
    /// The most triangles a leaf child has (`MAX_LEAF`, or fewer in tests).
    max_leaf: usize,
}

impl<L: Layout> Collapse<'_, L> {
    /// Triangles under `node`.
    fn size(&self, node: &Node) -> usize {
        match node.count() {
            0 => self.sizes[node.first()].iter().sum::<u32>() as usize,
            count => count,
        }
    }

    /// Whether `node` becomes a leaf: a binary leaf, or a subtree that fits one block.
    fn is_leaf(&self, node: &Node) -> bool {
        node.count() > 0 || self.size(node) <= BLOCK
    }

    /// The first slot under `node` (its triangles are one run of slots).
    fn first_slot(&self, node: &Node) -> usize {
        let mut n = *node;
        while n.count() == 0 {
            n = self.pairs[n.first()].0[0];
        }
        n.first()
    }

    /// The children of interior node `node`, its interior children opened into theirs, the
    /// largest first, until there are as many as a node holds; and how they came out of
    /// the binary tree.
    fn widen(&self, node: &Node) -> (Vec<Node>, Shape) {
        let [l, r] = self.pairs[node.first()].0;
        let mut children = Vec::with_capacity(L::WIDTH);
        children.extend([l, r]);
        let mut shape = Shape::pair(node.axis());
        while children.len() < L::WIDTH {
            let widest = children
                .iter()
                .enumerate()
                .filter(|(_, c)| !self.is_leaf(c))
                .max_by(|(i, a), (j, b)| {
                    let (a, b) = (a.bounds().half_area(), b.bounds().half_area());
                    a.total_cmp(&b).then(j.cmp(i))
                })
                .map(|(i, _)| i);
            let Some(k) = widest else { break };
            let opened = children[k];
            let [l, r] = self.pairs[opened.first()].0;
            children[k] = l;
            children.push(r);
            shape.split(k, opened.axis(), children.len() - 1);
        }
        (children, shape)
    }

    /// Appends the node over `children` at `level` (the root's is 1), and after it their
    /// subtrees; returns its index.
    fn place(&mut self, children: &[Node], shape: &Shape, level: usize) -> u32 {
        let index = self.nodes.len();
        self.depth = self.depth.max(level);
        self.nodes.push(shell(children, shape));
        for (k, c) in children.iter().enumerate() {
            let (child, blocks) = if self.is_leaf(c) {
                self.place_leaf(&c.bounds(), self.first_slot(c), self.size(c), level + 1)
            } else {
                let (grandchildren, shape) = self.widen(c);
                (self.place(&grandchildren, &shape, level + 1), 0)
            };
            self.nodes[index].set_child(k, child, blocks);
        }
        index as u32
    }

    /// The child for a leaf over `count` slots from `first`: its first block and number of
    /// blocks, or, for a leaf too large for one count, a node over its runs at `level` (and 0).
    fn place_leaf(
        &mut self,
        bounds: &Aabb,
        first: usize,
        count: usize,
        level: usize,
    ) -> (u32, u16) {
        let blocks = count.div_ceil(BLOCK);
        if count <= self.max_leaf {
            let start = self.runs.len() as u32;
            for run in (first..first + count).step_by(BLOCK) {
                let end = (first + count).min(run + BLOCK);
                self.runs.push((run as u32, (end - run) as u8));
            }
            return (start, blocks as u16);
        }
        // A node's width of runs in slot order whatever the ray's direction (splits on no
        // axis, 3), each a leaf or split again: the levels this adds grow with the log of the
        // leaf's size.
        let run = count.div_ceil(L::WIDTH);
        let runs: Vec<(usize, usize)> = (first..first + count)
            .step_by(run)
            .map(|start| (start, (start + run).min(first + count)))
            .collect();
        let mut shape = Shape::single();
        for k in 1..runs.len() {
            if k == 1 {
                shape = Shape::pair(3);
            } else {
                shape.split(k - 1, 3, k);
            }
        }
        let index = self.nodes.len();
        self.depth = self.depth.max(level);
        self.nodes
            .push(shell(&vec![Node::new(bounds, 0, 1); runs.len()], &shape));
        for (k, &(start, end)) in runs.iter().enumerate() {
            let (child, blocks) = self.place_leaf(bounds, start, end - start, level + 1);
            self.nodes[index].set_child(k, child, blocks);
        }
        (index as u32, 0)
    }
}

/// The node over `children` with their boxes and visiting orders; what each child is comes
/// when it is placed.
fn shell<L: Layout>(children: &[Node], shape: &Shape) -> L {
    let boxes: Vec<Aabb> = children.iter().map(Node::bounds).collect();
    let bits = position_bits(L::WIDTH);
    L::shell(&boxes, |octant| {
        // Lanes without a child follow, so every lane appears once.
        (children.len()..L::WIDTH).fold(shape.order(octant, bits), |packed, k| {
            packed | (k as u32) << (bits * k)
        })
    })
}

/// Bits per position in a node's packed visiting order: two for four lanes, three for eight.
const fn position_bits(width: usize) -> usize {
    width.trailing_zeros() as usize
}

/// How a node's children came out of the binary tree: up to seven splits, each with its
/// axis and two sides; a side is a child slot (0–7) or another split (`SPLIT + index`).
/// Split 0 is the top one. Fixed-size, so collapsing allocates nothing per node.
#[derive(Clone, Copy)]
struct Shape {
    splits: [(u8, u8, u8); WIDTH8 - 1],
    count: usize,
}

/// Sides numbered from here are splits.
const SPLIT: u8 = WIDTH8 as u8;

impl Shape {
    /// One split on `axis` between child slots 0 and 1 (axis 3: slot order always).
    fn pair(axis: usize) -> Shape {
        Shape {
            splits: [(axis as u8, 0, 1); WIDTH8 - 1],
            count: 1,
        }
    }

    /// A single child: no split.
    fn single() -> Shape {
        Shape {
            splits: [(0, 0, 0); WIDTH8 - 1],
            count: 0,
        }
    }

    /// The children in the binary walk's order for direction signs `octant`, packed `bits`
    /// bits per position.
    fn order(&self, octant: usize, bits: usize) -> u32 {
        if self.count == 0 {
            return 0;
        }
        let (mut packed, mut position) = (0u32, 0);
        let mut pending = [0u8; 2 * WIDTH8];
        let mut top = 1;
        pending[0] = SPLIT;
        while top > 0 {
            top -= 1;
            let side = pending[top];
            if side < SPLIT {
                packed |= (side as u32) << (bits * position);
                position += 1;
                continue;
            }
            let (axis, left, right) = self.splits[(side - SPLIT) as usize];
            let (first, second) = if octant >> axis & 1 == 0 {
                (left, right)
            } else {
                (right, left)
            };
            // Second below first: first is visited first.
            pending[top] = second;
            pending[top + 1] = first;
            top += 2;
        }
        packed
    }

    /// Replaces child slot `k` by a split on `axis` into slots `k` and `new`.
    fn split(&mut self, k: usize, axis: usize, new: usize) {
        let index = SPLIT + self.count as u8;
        for s in &mut self.splits[..self.count] {
            if s.1 == k as u8 {
                s.1 = index;
            } else if s.2 == k as u8 {
                s.2 = index;
            }
        }
        self.splits[self.count] = (axis as u8, k as u8, new as u8);
        self.count += 1;
    }
}
