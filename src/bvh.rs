//! A bounding volume hierarchy over a triangle mesh: binned SAH build, stack traversal.
//!
//! The tutorial tests every triangle for every ray; chapter 8 shows why that cannot scale.
//! Children of an interior node sit next to each other, so a node is 32 bytes.

use crate::ray::Ray;
use crate::triangle::{intersect_moller_trumbore, intersect_watertight, Hit, WatertightRay};
use glam::Vec3;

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

#[derive(Debug, Clone, Copy)]
struct Node {
    min: Vec3,
    /// Interior: index of the first child (the second follows). Leaf: first triangle slot.
    first: u32,
    max: Vec3,
    /// 0 for an interior node, else the number of triangles in the leaf.
    count: u32,
}

/// A BVH over a fixed set of triangles, with their vertices copied in leaf order.
#[derive(Debug, Clone)]
pub struct Bvh {
    nodes: Vec<Node>,
    /// Triangle vertices in leaf order, so a leaf reads one contiguous run.
    vertices: Vec<[Vec3; 3]>,
    /// Mesh index of each slot.
    triangle_ids: Vec<u32>,
}

#[derive(Clone, Copy)]
struct Aabb {
    min: Vec3,
    max: Vec3,
}

impl Aabb {
    const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };
    fn grow(&mut self, b: &Aabb) {
        self.min = self.min.min(b.min);
        self.max = self.max.max(b.max);
    }
    fn grow_point(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    fn half_area(&self) -> f32 {
        let e = (self.max - self.min).max(Vec3::ZERO);
        e.x * e.y + e.y * e.z + e.z * e.x
    }
}

#[derive(Clone, Copy)]
struct Primitive {
    bounds: Aabb,
    centroid: Vec3,
    id: u32,
}

enum BuildNode {
    Leaf(Vec<u32>, Aabb),
    Interior(Box<BuildNode>, Box<BuildNode>, Aabb),
}

/// SAH bins per axis; 16 is the usual quality/speed balance for binned builds.
const BINS: usize = 16;
/// Leaves never hold more than this many triangles (unless their centroids coincide).
const MAX_LEAF: usize = 8;
/// Cost of visiting a node, relative to one triangle test.
const TRAVERSAL_COST: f32 = 1.0;
/// Subtrees at least this large are built on another thread.
const PARALLEL_THRESHOLD: usize = 4096;

impl Bvh {
    /// Builds the hierarchy. Triangles are given by vertex positions and index triples.
    pub fn build(positions: &[Vec3], triangles: &[[u32; 3]]) -> Bvh {
        let mut prims: Vec<Primitive> = triangles
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let mut bounds = Aabb::EMPTY;
                for &v in t {
                    bounds.grow_point(positions[v as usize]);
                }
                Primitive {
                    bounds,
                    centroid: (bounds.min + bounds.max) * 0.5,
                    id: i as u32,
                }
            })
            .collect();
        let mut bvh = Bvh {
            nodes: Vec::with_capacity(2 * triangles.len().max(1)),
            vertices: Vec::with_capacity(triangles.len()),
            triangle_ids: Vec::with_capacity(triangles.len()),
        };
        if prims.is_empty() {
            bvh.nodes.push(Node {
                min: Vec3::ZERO,
                first: 0,
                max: Vec3::ZERO,
                count: 0,
            });
            return bvh;
        }
        let root = build_node(&mut prims);
        // Flatten depth-first: the layout depends only on the tree, not on thread timing.
        bvh.nodes.push(Node {
            min: Vec3::ZERO,
            first: 0,
            max: Vec3::ZERO,
            count: 0,
        });
        bvh.flatten(&root, 0, positions, triangles);
        bvh
    }

    fn flatten(&mut self, node: &BuildNode, slot: usize, pos: &[Vec3], tris: &[[u32; 3]]) {
        match node {
            BuildNode::Leaf(ids, b) => {
                self.nodes[slot] = Node {
                    min: b.min,
                    first: self.vertices.len() as u32,
                    max: b.max,
                    count: ids.len() as u32,
                };
                for &id in ids {
                    let t = tris[id as usize];
                    self.vertices.push([
                        pos[t[0] as usize],
                        pos[t[1] as usize],
                        pos[t[2] as usize],
                    ]);
                    self.triangle_ids.push(id);
                }
            }
            BuildNode::Interior(left, right, b) => {
                let first = self.nodes.len();
                self.nodes[slot] = Node {
                    min: b.min,
                    first: first as u32,
                    max: b.max,
                    count: 0,
                };
                let empty = self.nodes[slot];
                self.nodes.push(empty);
                self.nodes.push(empty);
                self.flatten(left, first, pos, tris);
                self.flatten(right, first + 1, pos, tris);
            }
        }
    }

    /// The nearest hit with `t < t_max`, using the watertight test.
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<MeshHit> {
        self.intersect_with(ray, t_max, Method::Watertight)
    }

    /// The nearest hit with `t < t_max`, using the given triangle test.
    pub fn intersect_with(&self, ray: &Ray, t_max: f32, method: Method) -> Option<MeshHit> {
        let mut best: Option<MeshHit> = None;
        let mut t_max = t_max;
        self.traverse(ray, &mut t_max, method, |slot, hit| {
            best = Some(MeshHit {
                triangle: self.triangle_ids[slot],
                hit,
            });
            Visit::Shrink
        });
        best
    }

    /// Whether anything blocks the ray before `t_max` (shadow rays).
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        let mut found = false;
        let mut t_max = t_max;
        self.traverse(ray, &mut t_max, Method::Watertight, |_, _| {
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
        let inv_dir = ray.direction.recip();
        let origin_scaled = ray.origin * inv_dir;
        let slab = |n: &Node, t_max: f32| -> Option<f32> {
            let t0 = n.min * inv_dir - origin_scaled;
            let t1 = n.max * inv_dir - origin_scaled;
            // f32::max/min ignore a NaN (0 * inf when the origin lies on a slab plane).
            let near = t0.min(t1).max_element().max(0.0);
            let far = t0.max(t1).min_element().min(t_max);
            (near <= far).then_some(near)
        };
        let root = &self.nodes[0];
        if slab(root, *t_max).is_none() {
            return;
        }
        let mut stack = [0u32; 64];
        let mut depth = 0usize;
        let mut current = 0usize;
        loop {
            let node = &self.nodes[current];
            if node.count > 0 {
                let first = node.first as usize;
                for slot in first..first + node.count as usize {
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
                let left = node.first as usize;
                let (hl, hr) = (
                    slab(&self.nodes[left], *t_max),
                    slab(&self.nodes[left + 1], *t_max),
                );
                match (hl, hr) {
                    (Some(a), Some(b)) => {
                        let (near, far) = if a <= b {
                            (left, left + 1)
                        } else {
                            (left + 1, left)
                        };
                        stack[depth] = far as u32;
                        depth += 1;
                        current = near;
                        continue;
                    }
                    (Some(_), None) => {
                        current = left;
                        continue;
                    }
                    (None, Some(_)) => {
                        current = left + 1;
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
                let candidate = stack[depth] as usize;
                if slab(&self.nodes[candidate], *t_max).is_some() {
                    current = candidate;
                    break;
                }
            }
        }
    }
}

enum Visit {
    Stop,
    Shrink,
    Continue,
}

fn bounds_of(prims: &[Primitive]) -> (Aabb, Aabb) {
    let mut b = Aabb::EMPTY;
    let mut c = Aabb::EMPTY;
    for p in prims {
        b.grow(&p.bounds);
        c.grow_point(p.centroid);
    }
    (b, c)
}

fn build_node(prims: &mut [Primitive]) -> BuildNode {
    let (bounds, centroids) = bounds_of(prims);
    let leaf = |prims: &[Primitive]| BuildNode::Leaf(prims.iter().map(|p| p.id).collect(), bounds);
    if prims.len() <= 2 {
        return leaf(prims);
    }
    let Some((axis, split_bin, cost)) = best_split(prims, &centroids) else {
        // All centroids coincide: no plane separates them; split the list in half.
        if prims.len() <= MAX_LEAF {
            return leaf(prims);
        }
        let mid = prims.len() / 2;
        let (l, r) = prims.split_at_mut(mid);
        return interior(l, r, bounds);
    };
    let leaf_cost = prims.len() as f32;
    if cost >= leaf_cost && prims.len() <= MAX_LEAF {
        return leaf(prims);
    }
    // Partition by bin: left of the plane first.
    let (lo, extent) = (
        centroids.min[axis],
        centroids.max[axis] - centroids.min[axis],
    );
    let scale = BINS as f32 / extent;
    let mut mid = 0;
    for i in 0..prims.len() {
        let bin = (((prims[i].centroid[axis] - lo) * scale) as usize).min(BINS - 1);
        if bin <= split_bin {
            prims.swap(i, mid);
            mid += 1;
        }
    }
    let mid = mid.clamp(1, prims.len() - 1);
    let (l, r) = prims.split_at_mut(mid);
    interior(l, r, bounds)
}

fn interior(l: &mut [Primitive], r: &mut [Primitive], bounds: Aabb) -> BuildNode {
    let (a, b) = if l.len() + r.len() >= PARALLEL_THRESHOLD {
        rayon::join(|| build_node(l), || build_node(r))
    } else {
        (build_node(l), build_node(r))
    };
    BuildNode::Interior(Box::new(a), Box::new(b), bounds)
}

/// The best binned SAH plane: (axis, last bin on the left, cost in triangle tests).
fn best_split(prims: &[Primitive], centroids: &Aabb) -> Option<(usize, usize, f32)> {
    let mut best: Option<(usize, usize, f32)> = None;
    let parent_area = bounds_of(prims).0.half_area().max(f32::MIN_POSITIVE);
    for axis in 0..3 {
        let (lo, extent) = (
            centroids.min[axis],
            centroids.max[axis] - centroids.min[axis],
        );
        if extent <= 0.0 {
            continue;
        }
        let scale = BINS as f32 / extent;
        let mut bins = [(Aabb::EMPTY, 0usize); BINS];
        for p in prims {
            let bin = (((p.centroid[axis] - lo) * scale) as usize).min(BINS - 1);
            bins[bin].0.grow(&p.bounds);
            bins[bin].1 += 1;
        }
        // Sweep from the right to get the area and count right of each plane.
        let mut right_area = [0.0f32; BINS];
        let mut right_count = [0usize; BINS];
        let (mut acc, mut n) = (Aabb::EMPTY, 0);
        for i in (1..BINS).rev() {
            acc.grow(&bins[i].0);
            n += bins[i].1;
            right_area[i] = acc.half_area();
            right_count[i] = n;
        }
        let (mut acc, mut n) = (Aabb::EMPTY, 0);
        for i in 0..BINS - 1 {
            acc.grow(&bins[i].0);
            n += bins[i].1;
            if n == 0 || right_count[i + 1] == 0 {
                continue;
            }
            let cost = TRAVERSAL_COST
                + (acc.half_area() * n as f32 + right_area[i + 1] * right_count[i + 1] as f32)
                    / parent_area;
            if best.is_none_or(|b| cost < b.2) {
                best = Some((axis, i, cost));
            }
        }
    }
    best
}
