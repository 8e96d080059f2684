//! The wide hierarchies the traversal walks: the binary tree of the build collapsed so that
//! each node holds the boxes of up to four children ([`Wide`], `Vec4` lanes, 128 bytes) or
//! eight ([`Wide8`], 256 bytes), tested for a ray in one SIMD step. Packets walk the four-wide
//! tree; single rays walk the eight-wide one where the CPU has AVX2 (`walk8.rs`), the
//! four-wide one elsewhere. Both trees point into the same leaf blocks.
//!
//! A subtree of at most four triangles becomes one leaf, its triangles one [`Block`] tested
//! in one SIMD step too; larger binary leaves take several blocks.
//!
//! Each node remembers, for each octant of ray direction, the order the binary tree would
//! have visited its children in (the nearer side of every split it collapsed first). Every
//! walk takes children in that order, so a ray meets the leaves in the same order whichever
//! path or tree traces it, and finds the same hit, ties included.

use super::Aabb;
use glam::Vec4;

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
        crate::ray_path!();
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
        crate::ray_path!();
        Wide {
            bounds: planes::<WIDTH>(boxes).map(Vec4::from_array),
            child: [0; WIDTH],
            blocks: [0; WIDTH],
            order: std::array::from_fn(|octant| order(octant) as u8),
        }
    }
    fn set_child(&mut self, k: usize, child: u32, blocks: u16) {
        crate::ray_path!();
        self.child[k] = child;
        self.blocks[k] = blocks;
    }
}

impl Layout for Wide8 {
    const WIDTH: usize = WIDTH8;
    const MAX_BLOCKS: usize = 255;
    fn shell(boxes: &[Aabb], order: impl Fn(usize) -> u32) -> Wide8 {
        crate::ray_path!();
        Wide8 {
            bounds: planes::<WIDTH8>(boxes),
            code: [0; WIDTH8],
            order: std::array::from_fn(order),
        }
    }
    fn set_child(&mut self, k: usize, child: u32, blocks: u16) {
        crate::ray_path!();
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
