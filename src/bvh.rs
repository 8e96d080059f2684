//! A bounding volume hierarchy over a triangle mesh: binned SAH build, stack traversal.
//!
//! The tutorial tests every triangle for every ray; chapter 8 shows why that cannot scale.
//! Children of an interior node sit next to each other, so a node is 32 bytes; a ray visits
//! first the child on the side it comes from along the node's split axis. The build is
//! parallel (rayon) and deterministic: the tree depends only on the triangles.

use crate::ray::Ray;
use crate::triangle::{intersect_moller_trumbore, intersect_watertight, Hit, WatertightRay};
use glam::{BVec4A, Vec3, Vec4};
use rayon::prelude::*;

/// Which triangle test the traversal calls.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Method {
    /// Woop, Benthin & Wald 2013: no ray slips between triangles that share an edge.
    #[default]
    Watertight,
    /// Möller–Trumbore 1997, kept for comparison.
    MollerTrumbore,
}

/// The nearest hit of a ray with the mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshHit {
    /// Index of the triangle in the mesh.
    pub triangle: u32,
    /// Distance and barycentrics.
    pub hit: Hit,
}

/// A node: its box, with the child or leaf index in `min.w` and the leaf's triangle count in
/// `max.w` (as bit patterns), so a node is two SIMD loads and 32 bytes: two to a cache line.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(32))]
struct Node {
    min: Vec4,
    max: Vec4,
}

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
}

/// No triangle has this id: `skip` for traversals that skip none.
const NO_TRIANGLE: u32 = u32::MAX;

/// Interior nodes keep their split axis in the top two bits of `first`.
const AXIS_SHIFT: u32 = 30;

/// Two sibling nodes in one 64-byte cache line: a traversal step reads one line.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
struct Pair([Node; 2]);

/// A BVH over a fixed set of triangles, with their vertices copied in leaf order.
#[derive(Debug, Clone)]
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

/// A triangle's box during the build, with its mesh index in `bounds.min.w` (bit pattern).
#[derive(Clone, Copy)]
struct Primitive {
    bounds: Aabb,
}

impl Primitive {
    fn id(&self) -> u32 {
        self.bounds.min.w.to_bits()
    }
    /// Twice the box centre (the factor cancels in binning); w is meaningless.
    fn centroid2(&self) -> Vec4 {
        self.bounds.min + self.bounds.max
    }
}

enum BuildNode {
    /// Primitives `start .. start + count` of the reordered array.
    Leaf(u32, u32, Aabb),
    /// Children, bounds, and the axis the split plane is normal to.
    Interior(Box<BuildNode>, Box<BuildNode>, Aabb, u32),
}

/// SAH bins per axis; 16 is the usual quality/speed balance for binned builds.
const BINS: usize = 16;
/// Leaves never hold more than this many triangles (unless their centroids coincide).
const MAX_LEAF: usize = 8;
/// Deeper nodes become leaves, so the traversal stack (64 entries) never overflows.
const MAX_DEPTH: usize = 60;
/// Cost of visiting a node, relative to one triangle test.
const TRAVERSAL_COST: f32 = 1.0;
/// Subtrees at least this large are built on another thread.
const PARALLEL_THRESHOLD: usize = 4096;
/// Nodes at least this large are binned in parallel chunks of this size.
const PARALLEL_BINNING: usize = 32 * 1024;
/// Slab distances are rounded; widening the far one by 2γ₃ (pbrt-v4, after Ize 2013) keeps a
/// triangle lying exactly on a box face from being culled by a rounding error.
const FAR_WIDENING: f32 = 1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);

impl Bvh {
    /// Builds the hierarchy. Triangles are given by vertex positions and index triples.
    pub fn build(positions: &[Vec3], triangles: &[[u32; 3]]) -> Bvh {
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
            root: Node::new(&Aabb::EMPTY, 0, 0),
            pairs: Vec::with_capacity(triangles.len() / 2),
            vertices: Vec::with_capacity(triangles.len()),
            triangle_ids: Vec::with_capacity(triangles.len()),
        };
        if prims.is_empty() {
            return bvh;
        }
        let (bounds, centroids) = bounds_of(&prims);
        let root = build_node(&mut prims, 0, 0, bounds, centroids);
        // Flatten depth-first: the layout depends only on the tree, not on thread timing.
        bvh.root = bvh.flatten(&root);
        for p in &prims {
            let t = triangles[p.id() as usize];
            bvh.vertices.push(t.map(|v| positions[v as usize]));
            bvh.triangle_ids.push(p.id());
        }
        bvh
    }

    /// The node for `node`, with its descendants' pairs appended.
    fn flatten(&mut self, node: &BuildNode) -> Node {
        match node {
            BuildNode::Leaf(start, count, b) => Node::new(b, *start, *count),
            BuildNode::Interior(left, right, b, axis) => {
                let pair = self.pairs.len();
                self.pairs.push(Pair([self.root; 2]));
                self.pairs[pair] = Pair([self.flatten(left), self.flatten(right)]);
                Node::new(b, pair as u32 | axis << AXIS_SHIFT, 0)
            }
        }
    }

    /// Bytes held: nodes, the reordered vertices and their mesh ids.
    pub fn memory_bytes(&self) -> usize {
        (self.pairs.len() * std::mem::size_of::<Pair>() + std::mem::size_of::<Node>())
            + self.vertices.len() * std::mem::size_of::<[Vec3; 3]>()
            + self.triangle_ids.len() * 4
    }

    /// The nearest hit with `t < t_max`, using the watertight test.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<MeshHit> {
        self.intersect_with(ray, t_max, Method::Watertight)
    }

    /// The nearest hit with `t < t_max`, using the given triangle test.
    pub fn intersect_with(&self, ray: &Ray, t_max: f32, method: Method) -> Option<MeshHit> {
        self.nearest(ray, t_max, method, NO_TRIANGLE)
    }

    /// Whether anything blocks the ray before `t_max` (shadow rays).
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        self.any_hit(ray, t_max, NO_TRIANGLE)
    }

    /// The nearest hit on any triangle but `skip`, and whether anything but `skip` blocks the
    /// ray: chapter 6's acne oracle (a ray leaving a flat triangle cannot truly meet it again).
    pub fn intersect_excluding(&self, ray: &Ray, t_max: f32, skip: u32) -> Option<MeshHit> {
        self.nearest(ray, t_max, Method::Watertight, skip)
    }

    /// Whether any triangle but `skip` blocks the ray before `t_max` (see `intersect_excluding`).
    pub fn occluded_excluding(&self, ray: &Ray, t_max: f32, skip: u32) -> bool {
        self.any_hit(ray, t_max, skip)
    }

    fn nearest(&self, ray: &Ray, t_max: f32, method: Method, skip: u32) -> Option<MeshHit> {
        let mut best: Option<MeshHit> = None;
        let mut t_max = t_max;
        self.traverse(ray, &mut t_max, method, |slot, hit| {
            let triangle = self.triangle_ids[slot];
            if triangle == skip {
                return Visit::Continue;
            }
            best = Some(MeshHit { triangle, hit });
            Visit::Shrink
        });
        best
    }

    fn any_hit(&self, ray: &Ray, t_max: f32, skip: u32) -> bool {
        let mut found = false;
        let mut t_max = t_max;
        self.traverse(ray, &mut t_max, Method::Watertight, |slot, _| {
            if self.triangle_ids[slot] == skip {
                return Visit::Continue;
            }
            found = true;
            Visit::Stop
        });
        found
    }

    /// How many triangles the ray crosses (all of them, not just the nearest): for
    /// inside/outside parity tests.
    pub fn count_hits(&self, ray: &Ray) -> usize {
        let mut n = 0;
        let mut t_max = f32::INFINITY;
        self.traverse(ray, &mut t_max, Method::Watertight, |_, _| {
            n += 1;
            Visit::Continue
        });
        n
    }

    /// Visits every leaf the ray reaches before `t_max`, nearer child first, and calls `on_hit`
    /// for each triangle hit; its answer says whether to stop, shrink `t_max` to the hit, or go on.
    /// Cost per node: six multiply-adds and a few min/max on the slab distances.
    #[inline]
    fn traverse(
        &self,
        ray: &Ray,
        t_max: &mut f32,
        method: Method,
        mut on_hit: impl FnMut(usize, Hit) -> Visit,
    ) {
        if self.vertices.is_empty() {
            return;
        }
        let prepared = WatertightRay::new(ray);
        let d = ray.direction;
        let inv_dir = Vec4::new(d.x, d.y, d.z, 1.0).recip();
        // w lanes: origin 0 and inverse 0 make lane w of t0 and t1 zero, which clamps `near`
        // at the ray's start; `far` takes t_max in that lane instead.
        let inv_dir = inv_dir * Vec4::new(1.0, 1.0, 1.0, 0.0);
        let origin = ray.origin.extend(0.0);
        let xyz = BVec4A::new(true, true, true, false);
        // A ray with a zero direction component (axis-aligned, common in tests) would make
        // 0 × ∞ = NaN on a slab plane through its origin; it takes an exact scalar path.
        let axis_parallel = d.cmpeq(Vec3::ZERO).any();
        let dir_is_neg = [d.x < 0.0, d.y < 0.0, d.z < 0.0];
        let slab = |n: &Node, t_max: f32| -> Option<f32> {
            if axis_parallel {
                return slab_axis_parallel(n, ray, t_max);
            }
            let t0 = (n.min - origin) * inv_dir;
            let t1 = (n.max - origin) * inv_dir;
            let near = t0.min(t1).max_element();
            let far = Vec4::select(xyz, t0.max(t1), Vec4::splat(t_max)).min_element();
            (near <= far * FAR_WIDENING).then_some(near)
        };
        let Some(root_near) = slab(&self.root, *t_max) else {
            return;
        };
        // Nodes still to visit, with their entry distance: skipped once a hit is nearer.
        // An entry names a node by its pair and side: `2 * pair + side`.
        let mut stack = [0u32; MAX_DEPTH + 4];
        let _ = root_near;
        let mut depth = 0usize;
        let mut node = &self.root;
        loop {
            if node.count() > 0 {
                let first = node.first();
                for slot in first..first + node.count() {
                    let [p0, p1, p2] = self.vertices[slot];
                    let hit = match method {
                        Method::Watertight => intersect_watertight(&prepared, p0, p1, p2, *t_max),
                        Method::MollerTrumbore => {
                            intersect_moller_trumbore(ray, p0, p1, p2, *t_max)
                        }
                    };
                    if let Some(hit) = hit {
                        match on_hit(slot, hit) {
                            Visit::Stop => return,
                            Visit::Shrink => *t_max = hit.t,
                            Visit::Continue => {}
                        }
                    }
                }
            } else {
                // Go to the nearer child; remember the farther one.
                let pair = node.first();
                let [left, right] = &self.pairs[pair].0;
                match (slab(left, *t_max), slab(right, *t_max)) {
                    (Some(_), Some(_)) => {
                        // The child on the side the ray comes from first (pbrt's choice): a
                        // branch coherent rays agree on, where comparing entry distances is
                        // a coin toss for the branch predictor.
                        let (near, far) = if !dir_is_neg[node.axis()] {
                            (left, 2 * pair as u32 + 1)
                        } else {
                            (right, 2 * pair as u32)
                        };
                        stack[depth] = far;
                        depth += 1;
                        node = near;
                        continue;
                    }
                    (Some(_), None) => {
                        node = left;
                        continue;
                    }
                    (None, Some(_)) => {
                        node = right;
                        continue;
                    }
                    (None, None) => {}
                }
            }
            // Pop the next node that is still in front of the nearest hit.
            loop {
                if depth == 0 {
                    return;
                }
                depth -= 1;
                let entry = stack[depth] as usize;
                let candidate = &self.pairs[entry / 2].0[entry % 2];
                if slab(candidate, *t_max).is_some() {
                    node = candidate;
                    break;
                }
            }
        }
    }
}

/// The slab test for a ray parallel to an axis: on that axis the ray is inside the slab for
/// every t (if its origin is between the planes, boundaries included) or for none.
fn slab_axis_parallel(n: &Node, ray: &Ray, t_max: f32) -> Option<f32> {
    let (lo, hi) = (n.min.truncate().to_array(), n.max.truncate().to_array());
    let (o, d) = (ray.origin.to_array(), ray.direction.to_array());
    let (mut near, mut far) = (0.0f32, t_max);
    for k in 0..3 {
        if d[k] == 0.0 {
            if o[k] < lo[k] || o[k] > hi[k] {
                return None;
            }
        } else {
            let (a, b) = ((lo[k] - o[k]) / d[k], (hi[k] - o[k]) / d[k]);
            near = near.max(a.min(b));
            far = far.min(a.max(b));
        }
    }
    (near <= far * FAR_WIDENING).then_some(near)
}

enum Visit {
    Stop,
    Shrink,
    Continue,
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

/// Builds the subtree over `prims`, which start at slot `offset` of the whole array and have
/// these bounds and centroid bounds. Reorders `prims` so that every leaf is one run.
fn build_node(
    prims: &mut [Primitive],
    offset: usize,
    depth: usize,
    bounds: Aabb,
    centroids: Aabb,
) -> BuildNode {
    let leaf = BuildNode::Leaf(offset as u32, prims.len() as u32, bounds);
    if prims.len() <= 2 || depth >= MAX_DEPTH {
        return leaf;
    }
    let Some(split) = best_split(prims, &bounds, &centroids) else {
        // All centroids coincide: no plane separates them; split the list in half.
        if prims.len() <= MAX_LEAF {
            return leaf;
        }
        let mid = prims.len() / 2;
        let (l, r) = prims.split_at_mut(mid);
        let (lb, rb) = (bounds_of(l).0, bounds_of(r).0);
        return interior(
            0,
            l,
            r,
            offset,
            depth,
            [(lb, centroids), (rb, centroids)],
            bounds,
        );
    };
    if split.cost >= prims.len() as f32 && prims.len() <= MAX_LEAF {
        return leaf;
    }
    // Partition by bin, left of the plane first (the same arithmetic as the binning).
    let binning = Binning::new(&centroids);
    let (mut lo, mut hi) = (0, prims.len());
    while lo < hi {
        if binning.bin(&prims[lo], split.axis) <= split.bin {
            lo += 1;
        } else {
            hi -= 1;
            prims.swap(lo, hi);
        }
    }
    let (l, r) = prims.split_at_mut(lo);
    let centroid_bounds = |p: &[Primitive]| {
        p.iter().fold(Aabb::EMPTY, |mut c, p| {
            c.grow_point(p.centroid2());
            c
        })
    };
    let (lc, rc) = (centroid_bounds(l), centroid_bounds(r));
    interior(
        split.axis as u32,
        l,
        r,
        offset,
        depth,
        [(split.left, lc), (split.right, rc)],
        bounds,
    )
}

fn interior(
    axis: u32,
    l: &mut [Primitive],
    r: &mut [Primitive],
    offset: usize,
    depth: usize,
    [(lb, lc), (rb, rc)]: [(Aabb, Aabb); 2],
    bounds: Aabb,
) -> BuildNode {
    let right_offset = offset + l.len();
    let (a, b) = if l.len() + r.len() >= PARALLEL_THRESHOLD {
        rayon::join(
            || build_node(l, offset, depth + 1, lb, lc),
            || build_node(r, right_offset, depth + 1, rb, rc),
        )
    } else {
        (
            build_node(l, offset, depth + 1, lb, lc),
            build_node(r, right_offset, depth + 1, rb, rc),
        )
    };
    BuildNode::Interior(Box::new(a), Box::new(b), bounds, axis)
}

/// Maps a primitive's centroid to its bin on each axis.
struct Binning {
    lo: Vec4,
    scale: Vec4,
}

impl Binning {
    fn new(centroids: &Aabb) -> Binning {
        let extent = centroids.max - centroids.min;
        let scale = Vec4::select(
            extent.cmpgt(Vec4::ZERO),
            Vec4::splat(BINS as f32) / extent,
            Vec4::ZERO,
        );
        Binning {
            lo: centroids.min,
            scale,
        }
    }
    #[inline]
    fn bin(&self, p: &Primitive, axis: usize) -> usize {
        let c = p.bounds.min.to_array()[axis] + p.bounds.max.to_array()[axis];
        let x = (c - self.lo.to_array()[axis]) * self.scale.to_array()[axis];
        (x.max(0.0) as usize).min(BINS - 1)
    }
    #[inline]
    fn bins(&self, p: &Primitive) -> [usize; 3] {
        let b = ((p.centroid2() - self.lo) * self.scale).max(Vec4::ZERO);
        [b.x, b.y, b.z].map(|x| (x as usize).min(BINS - 1))
    }
}

/// Per axis, per bin: the bounds and the number of primitives.
type Bins = [[(Aabb, u32); BINS]; 3];

fn bin_primitives(prims: &[Primitive], binning: &Binning) -> Bins {
    let mut bins = [[(Aabb::EMPTY, 0u32); BINS]; 3];
    for p in prims {
        for (axis, bin) in binning.bins(p).into_iter().enumerate() {
            let slot = &mut bins[axis][bin];
            slot.0.grow(&p.bounds);
            slot.1 += 1;
        }
    }
    bins
}

fn merge_bins(mut a: Bins, b: Bins) -> Bins {
    for (axis, bins) in b.iter().enumerate() {
        for (bin, (bounds, count)) in bins.iter().enumerate() {
            a[axis][bin].0.grow(bounds);
            a[axis][bin].1 += count;
        }
    }
    a
}

/// A SAH split plane: after bin `bin` on `axis`, with the two sides' bounds.
struct Split {
    axis: usize,
    bin: usize,
    cost: f32,
    left: Aabb,
    right: Aabb,
}

/// The best binned SAH plane, its cost in triangle tests, and the bounds either side.
fn best_split(prims: &[Primitive], bounds: &Aabb, centroids: &Aabb) -> Option<Split> {
    let binning = Binning::new(centroids);
    // Min, max and counts do not depend on order: parallel binning gives the same bins.
    let bins = if prims.len() >= PARALLEL_BINNING {
        prims
            .par_chunks(PARALLEL_BINNING)
            .map(|chunk| bin_primitives(chunk, &binning))
            .reduce(|| [[(Aabb::EMPTY, 0); BINS]; 3], merge_bins)
    } else {
        bin_primitives(prims, &binning)
    };
    let mut best: Option<Split> = None;
    for (axis, bins) in bins.iter().enumerate() {
        if binning.scale[axis] == 0.0 {
            continue;
        }
        // Sweep from the right for the bounds and count right of each plane.
        let mut right = [(Aabb::EMPTY, 0u32); BINS];
        for i in (1..BINS).rev() {
            let next = if i + 1 < BINS {
                right[i + 1]
            } else {
                (Aabb::EMPTY, 0)
            };
            right[i] = (next.0.union(&bins[i].0), next.1 + bins[i].1);
        }
        let (mut left, mut n) = (Aabb::EMPTY, 0);
        for i in 0..BINS - 1 {
            left.grow(&bins[i].0);
            n += bins[i].1;
            let (right_bounds, right_count) = right[i + 1];
            if n == 0 || right_count == 0 {
                continue;
            }
            // The sides' areas times their counts; normalised by the parent's area below.
            let cost = left.half_area() * n as f32 + right_bounds.half_area() * right_count as f32;
            if best.as_ref().is_none_or(|b| cost < b.cost) {
                best = Some(Split {
                    axis,
                    bin: i,
                    cost,
                    left,
                    right: right_bounds,
                });
            }
        }
    }
    let parent_area = bounds.half_area().max(f32::MIN_POSITIVE);
    best.map(|b| Split {
        cost: TRAVERSAL_COST + b.cost / parent_area,
        ..b
    })
}
