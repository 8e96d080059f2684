//! The collapse of the build's binary tree into wide nodes: four-wide by opening the largest
//! child until a node is full, eight-wide by the SAH-optimal `Plan`; the leaves' triangles
//! laid out in blocks that both trees share.

use super::children::{Children, Shape};
use super::plan::Plan;
use super::wide::{Layout, Wide8, BLOCK, INDEX_BITS, WIDTH8};
use super::{Aabb, Block, Node, Pair};
use glam::{Vec3, Vec4};
use rayon::prelude::*;

/// The wide nodes for a binary tree (`root` and its `pairs`), depth first, the root's node
/// first; the slots each block will hold (first slot, count), in block order; and the levels
/// of nodes on the longest path.
pub(super) fn collapse<L: Layout>(
    root: &Node,
    pairs: &[Pair],
    max_leaf: usize,
) -> (Vec<L>, Vec<(u32, u8)>, usize) {
    crate::ray_path!();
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
        c.place(children.as_slice(), &shape, 1);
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
    crate::ray_path!();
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
    crate::ray_path!();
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
    crate::ray_path!();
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
    fn widen(&self, node: &Node) -> (Children, Shape) {
        let mut children = Children::of(self.pairs[node.first()].0);
        let mut shape = Shape::pair(node.axis());
        if let Some(plan) = &self.plan {
            // Each child with the number of lanes the plan gives its subtree.
            let split = plan.opened(node.first());
            let mut lanes = [0; WIDTH8];
            (lanes[0], lanes[1]) = (split, L::WIDTH - split);
            let mut k = 0;
            while k < children.len {
                let c = children.nodes[k];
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
                children.nodes[k] = cl;
                children.push(cr);
                lanes[children.len - 1] = lanes[k] - left;
                lanes[k] = left;
                shape.split(k, c.axis(), children.len - 1);
            }
            return (children, shape);
        }
        while children.len < L::WIDTH {
            let widest = children
                .as_slice()
                .iter()
                .enumerate()
                .filter(|(_, c)| !self.is_leaf(c))
                .max_by(|(i, a), (j, b)| {
                    let (a, b) = (a.bounds().half_area(), b.bounds().half_area());
                    a.total_cmp(&b).then(j.cmp(i))
                })
                .map(|(i, _)| i);
            let Some(k) = widest else { break };
            let opened = children.nodes[k];
            let [l, r] = self.pairs[opened.first()].0;
            children.nodes[k] = l;
            children.push(r);
            shape.split(k, opened.axis(), children.len - 1);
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
                (self.place(grandchildren.as_slice(), &shape, level + 1), 0)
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
    let mut boxes = [Aabb::EMPTY; WIDTH8];
    for (b, c) in boxes.iter_mut().zip(children) {
        *b = c.bounds();
    }
    let boxes = &boxes[..children.len()];
    let bits = position_bits(L::WIDTH);
    L::shell(boxes, |octant| {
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
