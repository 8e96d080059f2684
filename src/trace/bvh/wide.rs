//! The four-wide hierarchy the traversal walks: the binary tree of the build collapsed so that
//! each node holds up to four children's boxes side by side (`Vec4` lanes), tested for a ray
//! in one SIMD step. A node is 128 bytes, two cache lines, and there are about a third as
//! many as binary nodes.
//!
//! Each node remembers, for each octant of ray direction, the order the binary tree would
//! have visited its children in (the nearer side of every split it collapsed first), so the
//! wide walk meets the leaves in the binary walk's order and finds the same hit, ties
//! included.

use super::{Aabb, Node, Pair};
use glam::Vec4;

/// Children per node.
pub const WIDTH: usize = 4;

/// A node: its children's boxes by axis, what each child is, and the visiting orders.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub(super) struct Wide {
    /// `[min x, min y, min z, max x, max y, max z]`, lane k for child k.
    pub bounds: [Vec4; 6],
    /// Per child: a leaf's first triangle slot, or an interior child's node index.
    pub child: [u32; WIDTH],
    /// Per child: a leaf's triangle count; 0 for an interior child.
    pub count: [u8; WIDTH],
    /// Children in use: the first `used`.
    pub used: u8,
    /// Per octant (bit k set: direction component k negative), the children in visiting
    /// order, two bits each, first in the low bits.
    pub order: [u8; 8],
}

impl Wide {
    /// Child `k`'s box.
    pub fn child_bounds(&self, k: usize) -> ([f32; 3], [f32; 3]) {
        let lane = |v: Vec4| v.to_array()[k];
        let b = &self.bounds;
        (
            [lane(b[0]), lane(b[1]), lane(b[2])],
            [lane(b[3]), lane(b[4]), lane(b[5])],
        )
    }
}

/// The most triangles a child's count holds; larger leaves (only ever made at the build's
/// depth limit) become a chain of nodes over runs of it, in slot order.
const MAX_COUNT: usize = u8::MAX as usize;

/// A node over leaf `leaf`'s triangles in runs of at most `MAX_COUNT`, every child with the
/// leaf's box, visited in slot order; a fourth run too long continues in another such node.
fn place_big_leaf(nodes: &mut Vec<Wide>, leaf: &Node) -> u32 {
    let (first, count) = (leaf.first(), leaf.count());
    let runs: Vec<Node> = (0..WIDTH)
        .map(|k| k * MAX_COUNT)
        .take_while(|&start| start < count)
        .map(|start| {
            let rest = count - start;
            let n = if rest > MAX_COUNT && start + MAX_COUNT * 2 > WIDTH * MAX_COUNT {
                rest // the fourth run keeps the rest: a chain node of its own below
            } else {
                rest.min(MAX_COUNT)
            };
            Node::new(&leaf.bounds(), (first + start) as u32, n as u32)
        })
        .collect();
    // Runs in slot order whatever the ray's direction: a chain of splits on no axis (3).
    let mut shape = Shape::single();
    for k in 1..runs.len() {
        if k == 1 {
            shape = Shape::pair(3);
        } else {
            shape.split(k - 1, 3, k);
        }
    }
    place(nodes, &runs, &shape, &[])
}

/// How a node's children came out of the binary tree: up to three splits, each with its
/// axis and two sides; a side is a child slot (0–3) or another split (`SPLIT + index`).
/// Split 0 is the top one. Fixed-size, so collapsing allocates nothing per node.
#[derive(Clone, Copy)]
struct Shape {
    splits: [(u8, u8, u8); WIDTH - 1],
    count: usize,
}

/// Sides numbered from here are splits.
const SPLIT: u8 = 4;

impl Shape {
    /// One split on `axis` between child slots 0 and 1.
    fn pair(axis: usize) -> Shape {
        Shape {
            splits: [(axis as u8, 0, 1); WIDTH - 1],
            count: 1,
        }
    }

    /// A single child: no split.
    fn single() -> Shape {
        Shape {
            splits: [(0, 0, 0); WIDTH - 1],
            count: 0,
        }
    }

    /// The children in the binary walk's order for direction signs `octant`, packed two bits
    /// per position.
    fn order(&self, octant: usize) -> u8 {
        if self.count == 0 {
            return 0;
        }
        let (mut packed, mut position) = (0u8, 0);
        let mut pending = [0u8; 2 * WIDTH];
        let mut top = 1;
        pending[0] = SPLIT;
        while top > 0 {
            top -= 1;
            let side = pending[top];
            if side < SPLIT {
                packed |= side << (2 * position);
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

/// The wide nodes for a binary tree (`root` and its `pairs`), depth first, the root's first.
pub(super) fn collapse(root: &Node, pairs: &[Pair]) -> Vec<Wide> {
    let mut nodes = Vec::with_capacity(pairs.len() / 2 + 1);
    if root.count() > 0 {
        // A tree that is one leaf: a node with one child.
        place(&mut nodes, &[*root], &Shape::single(), pairs);
    } else {
        let (children, shape) = widen(root, pairs);
        place(&mut nodes, &children, &shape, pairs);
    }
    nodes
}

/// The children of interior node `node`, its interior children opened into theirs, the
/// largest first, until there are four; and how they came out of the binary tree.
fn widen(node: &Node, pairs: &[Pair]) -> (Vec<Node>, Shape) {
    let [l, r] = pairs[node.first()].0;
    let mut children = Vec::with_capacity(WIDTH);
    children.extend([l, r]);
    let mut shape = Shape::pair(node.axis());
    while children.len() < WIDTH {
        let widest = children
            .iter()
            .enumerate()
            .filter(|(_, c)| c.count() == 0)
            .max_by(|(i, a), (j, b)| {
                let (a, b) = (a.bounds().half_area(), b.bounds().half_area());
                a.total_cmp(&b).then(j.cmp(i))
            })
            .map(|(i, _)| i);
        let Some(k) = widest else { break };
        let opened = children[k];
        let [l, r] = pairs[opened.first()].0;
        children[k] = l;
        children.push(r);
        shape.split(k, opened.axis(), children.len() - 1);
    }
    (children, shape)
}

/// Appends the node over `children` (and, after it, their subtrees); returns its index.
fn place(nodes: &mut Vec<Wide>, children: &[Node], shape: &Shape, pairs: &[Pair]) -> u32 {
    let index = nodes.len();
    let mut wide = Wide {
        bounds: [Vec4::ZERO; 6],
        child: [0; WIDTH],
        count: [0; WIDTH],
        used: children.len() as u8,
        order: [0; 8],
    };
    let mut lanes = [[0.0f32; WIDTH]; 6];
    for k in 0..WIDTH {
        // Unused lanes hold an empty box; `used` keeps them out of every test.
        let b = children.get(k).map_or(Aabb::EMPTY, |c| c.bounds());
        let (lo, hi) = (b.min.to_array(), b.max.to_array());
        for axis in 0..3 {
            lanes[axis][k] = lo[axis];
            lanes[3 + axis][k] = hi[axis];
        }
    }
    wide.bounds = lanes.map(Vec4::from_array);
    for (octant, order) in wide.order.iter_mut().enumerate() {
        *order = shape.order(octant);
    }
    nodes.push(wide);
    for (k, c) in children.iter().enumerate() {
        if c.count() > MAX_COUNT {
            nodes[index].child[k] = place_big_leaf(nodes, c);
        } else if c.count() > 0 {
            nodes[index].child[k] = c.first() as u32;
            nodes[index].count[k] = c.count() as u8;
        } else {
            let (grandchildren, shape) = widen(c, pairs);
            nodes[index].child[k] = place(nodes, &grandchildren, &shape, pairs);
        }
    }
    index as u32
}
