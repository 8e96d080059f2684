//! A bounding volume hierarchy over a triangle mesh: its memory layout here, the binned SAH
//! build in [`build`], the traversal and every query in [`traverse`].
//!
//! The tutorial tests every triangle for every ray; chapter 8 shows why that cannot scale.
//! Children of an interior node sit next to each other, so a node is 32 bytes and a traversal
//! step reads one 64-byte cache line. The build is parallel (rayon) and deterministic: the
//! tree depends only on the triangles.

pub mod build;
pub mod packet;
pub mod traverse;

use glam::{Vec3, Vec4};

/// A node: its box, with the child or leaf index in `min.w` and the leaf's triangle count in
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
        Node {
            min: b.min.truncate().extend(f32::from_bits(first)),
            max: b.max.truncate().extend(f32::from_bits(count)),
        }
    }
    fn first(&self) -> usize {
        (self.min.w.to_bits() & !(3 << AXIS_SHIFT)) as usize
    }
    /// An interior node's split axis (0, 1, 2).
    fn axis(&self) -> usize {
        (self.min.w.to_bits() >> AXIS_SHIFT) as usize
    }
    fn count(&self) -> usize {
        self.max.w.to_bits() as usize
    }
    fn bounds(&self) -> Aabb {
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

/// A BVH over a fixed set of triangles, with their vertices copied in leaf order. Two trees
/// compare equal when every node and every leaf slot is the same.
#[derive(Debug, Clone, PartialEq)]
pub struct Bvh {
    root: Node,
    /// Interior nodes' children, by pair: a node's `first` names its pair.
    pairs: Vec<Pair>,
    /// Triangle vertices in leaf order, so a leaf reads one contiguous run.
    vertices: Vec<[Vec3; 3]>,
    /// Mesh index of each slot.
    triangle_ids: Vec<u32>,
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
        self.min = self.min.min(b.min);
        self.max = self.max.max(b.max);
    }
    fn grow_point(&mut self, p: Vec4) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    fn union(mut self, b: &Aabb) -> Aabb {
        self.grow(b);
        self
    }
    fn half_area(&self) -> f32 {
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
    /// interior node or its triangle count for a leaf.
    pub sah_cost: f64,
}

impl Bvh {
    /// Bytes held: nodes, the reordered vertices and their mesh ids.
    pub fn memory_bytes(&self) -> usize {
        (self.pairs.len() * std::mem::size_of::<Pair>() + std::mem::size_of::<Node>())
            + self.vertices.len() * std::mem::size_of::<[Vec3; 3]>()
            + self.triangle_ids.len() * 4
    }

    /// The tree's size, depth and SAH cost (`build::TRAVERSAL_COST` per interior node).
    pub fn stats(&self) -> TreeStats {
        let mut stats = TreeStats {
            interior_nodes: 0,
            leaves: 0,
            max_depth: 0,
            sah_cost: 0.0,
        };
        if self.vertices.is_empty() {
            return stats;
        }
        let root_area = self.root.bounds().half_area().max(f32::MIN_POSITIVE) as f64;
        let mut stack = vec![(self.root, 0usize)];
        while let Some((node, depth)) = stack.pop() {
            let area = node.bounds().half_area() as f64 / root_area;
            if node.count() > 0 {
                stats.leaves += 1;
                stats.max_depth = stats.max_depth.max(depth);
                stats.sah_cost += area * node.count() as f64;
            } else {
                stats.interior_nodes += 1;
                stats.sah_cost += area * build::TRAVERSAL_COST as f64;
                let [l, r] = self.pairs[node.first()].0;
                stack.extend([(l, depth + 1), (r, depth + 1)]);
            }
        }
        stats
    }
}
