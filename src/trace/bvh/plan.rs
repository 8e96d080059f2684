//! The SAH-optimal plan for collapsing the binary tree eight-wide: which children a node
//! opens, chosen by a dynamic programme over the tree.

use super::wide::{Layout, BLOCK, WIDTH8};
use super::{Node, Pair};

/// The SAH-optimal collapse of the binary tree (after Ylitie, Karras & Laine 2017, "Efficient
/// incoherent ray traversal on GPUs through compressed wide BVHs"): for each interior binary
/// node (by its pair) and each number of lanes j, whether its subtree takes one lane or is
/// opened, and then how many of the j lanes its first child's subtree takes. One pass from the
/// last pair to the first, `WIDTH8²` steps per node.
///
/// It gives fewer nodes than opening the largest child until a node is full (as the four-wide
/// collapse does), and no slower a walk: see the performance notes (book/src/performance.md, "What the code's comments measured").
pub(super) struct Plan {
    /// Per pair, per lanes j (index j - 1): lanes its first child takes when opened with j
    /// lanes, 0 when it takes one lane unopened.
    splits: Vec<[u8; WIDTH8]>,
}

impl Plan {
    pub(super) fn new<L: Layout>(root: &Node, pairs: &[Pair], sizes: &[[u32; 2]]) -> Plan {
        crate::ray_path!();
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
                    let leaf = area * super::sah::lanes_tested(triangles) as f32;
                    cost[p][side] = [leaf; WIDTH8];
                    continue;
                }
                let q = n.first();
                // As one lane: a wide node over its subtree in all `width` lanes.
                let node = area * super::sah::TRAVERSAL_COST + opened(q, width, &cost).0;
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
    pub(super) fn opened(&self, pair: usize) -> usize {
        crate::ray_path!();
        (self.splits[pair][WIDTH8 - 1] as usize).max(1)
    }

    /// Lanes the first child of pair `pair`'s subtree takes within `lanes`, or 0 when the
    /// subtree takes one lane (a wide node of its own).
    pub(super) fn split(&self, pair: usize, lanes: usize) -> usize {
        crate::ray_path!();
        self.splits[pair][lanes - 1] as usize
    }
}
