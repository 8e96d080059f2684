//! The wide hierarchies the traversal walks: the binary tree of the build collapsed so that
//! each node holds the boxes of up to four children ([`Wide`], `Vec4` lanes, 128 bytes) or
//! eight ([`Wide8`], 256 bytes), tested for a ray in one SIMD step. Packets walk the four-wide
//! tree; single rays walk the eight-wide one where the CPU has AVX2 (`traverse8.rs`), the
//! four-wide one elsewhere. Both trees point into the same leaf blocks.
//!
//! A subtree of at most four triangles becomes one leaf, its triangles one [`Block`] tested
//! in one SIMD step too; larger binary leaves take several blocks.
//!
//! Each node remembers, for each octant of ray direction, the order the binary tree would
//! have visited its children in (the nearer side of every split it collapsed first). Every
//! walk takes children in that order, so a ray meets the leaves in the same order whichever
//! path or tree traces it, and finds the same hit, ties included.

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

/// Children per eight-wide node.
pub const WIDTH8: usize = 8;

/// An eight-wide node: its children's boxes by axis (lane k for child k), what each child is,
/// and the visiting orders. Four cache lines.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
#[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
pub(super) struct Wide8 {
    /// `[min x, min y, min z, max x, max y, max z]`; lanes without a child hold an empty box.
    pub bounds: [[f32; WIDTH8]; 6],
    /// Per child: an interior child's node index, or a leaf's first block with its number of
    /// blocks in the top eight bits (`code`).
    pub code: [u32; WIDTH8],
    /// Per octant, the eight lanes in visiting order, three bits each, first in the low bits.
    pub order: [u32; 8],
}

/// An eight-wide child's code: its index in the low 24 bits, a leaf's blocks (1–255) above.
pub(super) const INDEX_BITS: u32 = 24;

/// The most levels of eight-wide nodes the eight-wide walk's stack holds (seven entries per
/// level): deeper trees keep single rays on the four-wide walk.
pub(super) const DEEPEST8: usize = 9;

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

impl Layout for Wide8 {
    const WIDTH: usize = WIDTH8;
    const MAX_BLOCKS: usize = 255;
    fn shell(boxes: &[Aabb], order: impl Fn(usize) -> u32) -> Wide8 {
        Wide8 {
            bounds: planes::<WIDTH8>(boxes),
            code: [0; WIDTH8],
            order: std::array::from_fn(order),
        }
    }
    fn set_child(&mut self, k: usize, child: u32, blocks: u16) {
        self.code[k] = child | (blocks as u32) << INDEX_BITS;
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
    collapse_with::<L>(root, pairs, max_leaf, false)
}

/// `collapse`, the wide nodes chosen by the SAH-optimal `Plan` when `planned`.
fn collapse_with<L: Layout>(
    root: &Node,
    pairs: &[Pair],
    max_leaf: usize,
    planned: bool,
) -> (Vec<L>, Vec<(u32, u8)>, usize) {
    // Triangles under each side of each pair; a pair's children's pairs come after it.
    let mut sizes = vec![[0u32; 2]; pairs.len()];
    for p in (0..pairs.len()).rev() {
        sizes[p] = pairs[p].0.map(|n| match n.count() {
            0 => sizes[n.first()].iter().sum(),
            count => count as u32,
        });
    }
    let plan = planned.then(|| Plan::new::<L>(root, pairs, &sizes));
    let mut c = Collapse {
        plan,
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

/// The eight-wide nodes for a binary tree, chosen by the SAH-optimal `Plan`, and like
/// `collapse` the runs of slots their leaves hold and their levels.
pub(super) fn collapse8(
    root: &Node,
    pairs: &[Pair],
    max_leaf: usize,
) -> (Vec<Wide8>, Vec<(u32, u8)>, usize) {
    collapse_with::<Wide8>(root, pairs, max_leaf, true)
}

/// The eight-wide `nodes` (whose leaves hold `runs8`) pointing into the blocks over `runs`,
/// the four-wide collapse's: both trees then share one copy of the triangles. None where
/// some leaf's runs differ (only leaves split at the build's depth limit can: into a node's
/// width of runs each) or an index would not fit in `INDEX_BITS`: single rays then walk the
/// four-wide tree.
pub(super) fn share_blocks(
    mut nodes: Vec<Wide8>,
    runs8: &[(u32, u8)],
    runs: &[(u32, u8)],
) -> Option<Vec<Wide8>> {
    if nodes.len().max(runs.len()) >= 1 << INDEX_BITS {
        return None;
    }
    // The block that starts at each slot.
    let slots = runs.iter().map(|&(s, n)| (s + n as u32) as usize).max()?;
    let mut block_at = vec![u32::MAX; slots];
    for (b, &(first, _)) in runs.iter().enumerate() {
        block_at[first as usize] = b as u32;
    }
    for code in nodes.iter_mut().flat_map(|n| &mut n.code) {
        let blocks = (*code >> INDEX_BITS) as usize;
        if blocks > 0 {
            let first8 = (*code & ((1 << INDEX_BITS) - 1)) as usize;
            let first = block_at[runs8[first8].0 as usize] as usize;
            if runs.get(first..first + blocks) != Some(&runs8[first8..first8 + blocks]) {
                return None;
            }
            *code = first as u32 | (blocks as u32) << INDEX_BITS;
        }
    }
    Some(nodes)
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
    /// Which binary nodes each wide node opens, when planned (`Plan`); else the largest
    /// child is opened until the node is full.
    plan: Option<Plan>,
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
        if let Some(plan) = &self.plan {
            // Each child with the number of lanes the plan gives its subtree.
            let split = plan.opened(node.first());
            let mut lanes = vec![split, L::WIDTH - split];
            let mut k = 0;
            while k < children.len() {
                let c = children[k];
                if lanes[k] < 2 || self.is_leaf(&c) {
                    k += 1;
                    continue;
                }
                let left = plan.split(c.first(), lanes[k]);
                if left == 0 {
                    k += 1;
                    continue;
                }
                let [cl, cr] = self.pairs[c.first()].0;
                children[k] = cl;
                children.push(cr);
                lanes.push(lanes[k] - left);
                lanes[k] = left;
                shape.split(k, c.axis(), children.len() - 1);
            }
            return (children, shape);
        }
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

/// The SAH-optimal collapse of the binary tree (after Ylitie, Karras & Laine 2017, "Efficient
/// incoherent ray traversal on GPUs through compressed wide BVHs"): for each interior binary
/// node (by its pair) and each number of lanes j, whether its subtree takes one lane or is
/// opened, and then how many of the j lanes its first child's subtree takes. One pass from the
/// last pair to the first, `WIDTH8²` steps per node.
///
/// Against opening the largest child until a node is full (as the four-wide collapse does),
/// the 10⁶-triangle torus's eight-wide tree has 21% fewer nodes (44113 → 34927: 11.3 → 8.9
/// bytes per triangle) and primary rays visit 4.78 nodes rather than 4.81; single rays ran
/// 1–4% faster.
struct Plan {
    /// Per pair, per lanes j (index j - 1): lanes its first child takes when opened with j
    /// lanes, 0 when it takes one lane unopened.
    splits: Vec<[u8; WIDTH8]>,
}

impl Plan {
    fn new<L: Layout>(root: &Node, pairs: &[Pair], sizes: &[[u32; 2]]) -> Plan {
        let width = L::WIDTH;
        let root_area = root.bounds().half_area().max(f32::MIN_POSITIVE);
        // Per pair and side: the least cost of its subtree in at most j lanes.
        let mut cost = vec![[[0f32; WIDTH8]; 2]; pairs.len()];
        let mut splits = vec![[0u8; WIDTH8]; pairs.len()];
        // The least cost of the subtree of interior node `n` (of pair `p`) opened into at most
        // j lanes, and the lanes its first child takes.
        let opened = |p: usize, j: usize, cost: &[[[f32; WIDTH8]; 2]]| {
            let [l, r] = &cost[p];
            (1..j)
                .map(|a| (l[a - 1] + r[j - a - 1], a))
                .fold(
                    (f32::INFINITY, 0),
                    |best, c| if c.0 < best.0 { c } else { best },
                )
        };
        for p in (0..pairs.len()).rev() {
            for (side, n) in pairs[p].0.iter().enumerate() {
                let area = n.bounds().half_area() / root_area;
                let triangles = sizes[p][side] as usize;
                if n.count() > 0 || triangles <= BLOCK {
                    let leaf = area * super::build::lanes_tested(triangles) as f32;
                    cost[p][side] = [leaf; WIDTH8];
                    continue;
                }
                let q = n.first();
                // As one lane: a wide node over its subtree in all `width` lanes.
                let node = area * super::build::TRAVERSAL_COST + opened(q, width, &cost).0;
                let mut best = [node; WIDTH8];
                for j in 2..=width {
                    let (open, a) = opened(q, j, &cost);
                    if open < node {
                        best[j - 1] = open;
                        splits[q][j - 1] = a as u8;
                    }
                }
                cost[p][side] = best;
            }
        }
        // The root's own pair is always opened in all `width` lanes.
        if let Some(split) = (root.count() == 0).then(|| opened(root.first(), width, &cost).1) {
            splits[root.first()][width - 1] = split as u8;
        }
        Plan { splits }
    }

    /// Lanes the first child of interior node `pair` takes when it is opened into all of a
    /// node's lanes.
    fn opened(&self, pair: usize) -> usize {
        (self.splits[pair][WIDTH8 - 1] as usize).max(1)
    }

    /// Lanes the first child of pair `pair`'s subtree takes within `lanes`, or 0 when the
    /// subtree takes one lane (a wide node of its own).
    fn split(&self, pair: usize, lanes: usize) -> usize {
        self.splits[pair][lanes - 1] as usize
    }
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
