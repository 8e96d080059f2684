//! What a wide node's children are while the collapse makes it: the binary nodes it opened
//! into (`Children`, at most eight, kept in place so that making a node allocates nothing),
//! and how they came out of the binary tree (`Shape`), from which each octant's visiting
//! order follows.

use super::wide::WIDTH8;
use super::Node;

/// A wide node's children while it is made: at most eight, kept in place, so that making a
/// node allocates nothing.
#[derive(Clone, Copy)]
pub(super) struct Children {
    pub(super) nodes: [Node; WIDTH8],
    pub(super) len: usize,
}

impl Children {
    /// The two children of a binary node.
    pub(super) fn of([l, r]: [Node; 2]) -> Children {
        crate::ray_path!();
        let mut nodes = [l; WIDTH8];
        nodes[1] = r;
        Children { nodes, len: 2 }
    }
    pub(super) fn push(&mut self, node: Node) {
        crate::ray_path!();
        self.nodes[self.len] = node;
        self.len += 1;
    }
    pub(super) fn as_slice(&self) -> &[Node] {
        crate::ray_path!();
        &self.nodes[..self.len]
    }
}

/// How a node's children came out of the binary tree: up to seven splits, each with its
/// axis and two sides; a side is a child slot (0–7) or another split (`SPLIT + index`).
/// Split 0 is the top one. Fixed-size, so collapsing allocates nothing per node.
#[derive(Clone, Copy)]
pub(super) struct Shape {
    splits: [(u8, u8, u8); WIDTH8 - 1],
    count: usize,
}

/// Sides numbered from here are splits.
const SPLIT: u8 = WIDTH8 as u8;

impl Shape {
    /// One split on `axis` between child slots 0 and 1 (axis 3: slot order always).
    pub(super) fn pair(axis: usize) -> Shape {
        crate::ray_path!();
        Shape {
            splits: [(axis as u8, 0, 1); WIDTH8 - 1],
            count: 1,
        }
    }

    /// A single child: no split.
    pub(super) fn single() -> Shape {
        crate::ray_path!();
        Shape {
            splits: [(0, 0, 0); WIDTH8 - 1],
            count: 0,
        }
    }

    /// The children in the binary walk's order for direction signs `octant`, packed `bits`
    /// bits per position.
    pub(super) fn order(&self, octant: usize, bits: usize) -> u32 {
        crate::ray_path!();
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
    pub(super) fn split(&mut self, k: usize, axis: usize, new: usize) {
        crate::ray_path!();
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
