//! A bounding volume hierarchy over a triangle mesh, for closest-hit ray casts:
//! binned surface-area-heuristic build (Wald 2007, "On fast Construction of SAH-based
//! Bounding Volume Hierarchies": 16 bins, traversal cost 1 against intersection cost 1),
//! Möller-Trumbore triangle tests (1997).

use crate::geometry::MeshData;
use glam::Vec3;

/// Where a ray met a triangle: `t` along the ray (the direction need not be
/// unit), the triangle's index and barycentric weights `(1 - u - v, u, v)` of
/// its three corners.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    pub t: f32,
    pub triangle: u32,
    pub u: f32,
    pub v: f32,
}

impl Hit {
    /// The weights of the triangle's corners `[a, b, c]`.
    pub fn weights(&self) -> Vec3 {
        Vec3::new(1.0 - self.u - self.v, self.u, self.v)
    }
}

#[derive(Debug, Clone, Copy)]
struct Aabb {
    min: Vec3,
    max: Vec3,
}

impl Aabb {
    const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };
    fn grow(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }
    fn merge(&mut self, b: &Aabb) {
        self.min = self.min.min(b.min);
        self.max = self.max.max(b.max);
    }
    fn area(&self) -> f32 {
        let d = (self.max - self.min).max(Vec3::ZERO);
        d.x * d.y + d.y * d.z + d.z * d.x
    }
    /// The entry distance of a ray (`inv` = 1 / direction) within `[0, t_max]`, if any.
    fn enter(&self, o: Vec3, inv: Vec3, t_max: f32) -> Option<f32> {
        let a = (self.min - o) * inv;
        let b = (self.max - o) * inv;
        // min/max with NaN (0 · inf, a ray in a slab's plane) keep the other operand.
        let t0 = a.min(b).max_element().max(0.0);
        let t1 = a.max(b).min_element().min(t_max);
        (t0 <= t1).then_some(t0)
    }
}

#[derive(Debug, Clone, Copy)]
struct Node {
    bounds: Aabb,
    /// A leaf: the first of `count` triangles in `order`; an inner node: its first
    /// child's index (the second follows it).
    first: u32,
    count: u32,
}

/// A BVH over a mesh's triangles; it copies the triangles' corners, so the mesh
/// may be dropped.
pub struct Bvh {
    nodes: Vec<Node>,
    /// Triangle indices, leaves' ranges into it.
    order: Vec<u32>,
    corners: Vec<[Vec3; 3]>,
}

const BINS: usize = 16;
const LEAF_MAX: usize = 4;

impl Bvh {
    pub fn new(mesh: &MeshData) -> Self {
        let corners: Vec<[Vec3; 3]> = mesh
            .indices
            .iter()
            .map(|t| t.map(|i| mesh.positions[i as usize]))
            .collect();
        let centroids: Vec<Vec3> = corners.iter().map(|c| (c[0] + c[1] + c[2]) / 3.0).collect();
        // Each triangle's box, grown once: the bins grow by boxes, three times
        // fewer steps than by corners, to the same bounds (min and max are exact).
        let boxes: Vec<Aabb> = corners
            .iter()
            .map(|c| Aabb {
                min: c[0].min(c[1]).min(c[2]),
                max: c[0].max(c[1]).max(c[2]),
            })
            .collect();
        let mut bvh = Bvh {
            nodes: Vec::with_capacity(2 * corners.len().max(1)),
            order: (0..corners.len() as u32).collect(),
            corners,
        };
        // No nodes at all for no triangles: an inner node is one with count 0.
        if !bvh.order.is_empty() {
            bvh.nodes.push(Node {
                bounds: Aabb::EMPTY,
                first: 0,
                count: bvh.order.len() as u32,
            });
            bvh.split(0, &centroids, &boxes);
        }
        bvh
    }

    fn split(&mut self, node: usize, centroids: &[Vec3], boxes: &[Aabb]) {
        let Node { first, count, .. } = self.nodes[node];
        let range = first as usize..(first + count) as usize;
        let mut bounds = Aabb::EMPTY;
        let mut cbounds = Aabb::EMPTY;
        for &t in &self.order[range.clone()] {
            bounds.merge(&boxes[t as usize]);
            cbounds.grow(centroids[t as usize]);
        }
        self.nodes[node].bounds = bounds;
        if range.len() <= LEAF_MAX {
            return;
        }
        let tris = &self.order[range.clone()];
        let Some((axis, plane)) = best_split(tris, centroids, boxes, &bounds, &cbounds) else {
            return;
        };
        let slice = &mut self.order[range.clone()];
        let mut left = 0;
        for i in 0..slice.len() {
            if centroids[slice[i] as usize][axis] < plane {
                slice.swap(i, left);
                left += 1;
            }
        }
        if left == 0 || left == slice.len() {
            return;
        }
        let child = self.nodes.len();
        self.nodes.push(Node {
            bounds: Aabb::EMPTY,
            first,
            count: left as u32,
        });
        self.nodes.push(Node {
            bounds: Aabb::EMPTY,
            first: first + left as u32,
            count: count - left as u32,
        });
        self.nodes[node].first = child as u32;
        self.nodes[node].count = 0;
        self.split(child, centroids, boxes);
        self.split(child + 1, centroids, boxes);
    }

    /// The closest hit of the ray `origin + t dir` with `t` in `[0, t_max]`.
    /// Both faces of a triangle are hit.
    pub fn intersect(&self, origin: Vec3, dir: Vec3, t_max: f32) -> Option<Hit> {
        let inv = dir.recip();
        let mut best: Option<Hit> = None;
        let mut limit = t_max;
        let mut stack = [0u32; 64];
        let mut top = 0;
        if self.nodes.is_empty() || self.nodes[0].bounds.enter(origin, inv, limit).is_none() {
            return None;
        }
        stack[0] = 0;
        top += 1;
        while top > 0 {
            top -= 1;
            let node = &self.nodes[stack[top] as usize];
            if node.bounds.enter(origin, inv, limit).is_none() {
                continue;
            }
            if node.count > 0 {
                for &t in &self.order[node.first as usize..(node.first + node.count) as usize] {
                    if let Some((d, u, v)) = triangle(&self.corners[t as usize], origin, dir) {
                        if d <= limit {
                            limit = d;
                            best = Some(Hit {
                                t: d,
                                triangle: t,
                                u,
                                v,
                            });
                        }
                    }
                }
                continue;
            }
            // Nearer child last, so it is visited first.
            let (a, b) = (node.first, node.first + 1);
            let ta = self.nodes[a as usize].bounds.enter(origin, inv, limit);
            let tb = self.nodes[b as usize].bounds.enter(origin, inv, limit);
            let (far, near) = match (ta, tb) {
                (Some(x), Some(y)) if x <= y => (Some(b), Some(a)),
                (Some(_), Some(_)) => (Some(a), Some(b)),
                (Some(_), None) => (None, Some(a)),
                (None, Some(_)) => (None, Some(b)),
                (None, None) => (None, None),
            };
            for n in [far, near].into_iter().flatten() {
                stack[top] = n;
                top += 1;
            }
        }
        best
    }

    /// The closest hit by testing every triangle: the oracle of the BVH's tests.
    pub fn intersect_brute(&self, origin: Vec3, dir: Vec3, t_max: f32) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for (i, c) in self.corners.iter().enumerate() {
            if let Some((t, u, v)) = triangle(c, origin, dir) {
                if t <= t_max && best.is_none_or(|b| t < b.t) {
                    best = Some(Hit {
                        t,
                        triangle: i as u32,
                        u,
                        v,
                    });
                }
            }
        }
        best
    }

    /// The deepest path from the root, for the tests (the traversal stack holds 64).
    pub fn depth(&self) -> usize {
        fn go(nodes: &[Node], i: usize) -> usize {
            let n = &nodes[i];
            if n.count > 0 {
                1
            } else {
                1 + go(nodes, n.first as usize).max(go(nodes, n.first as usize + 1))
            }
        }
        if self.nodes.is_empty() {
            0
        } else {
            go(&self.nodes, 0)
        }
    }
}

/// The SAH-cheapest of the bin boundaries on the three axes of the triangles
/// `tris` (their boxes `bounds`, their centroids `cb`), if cheaper than a leaf.
fn best_split(
    tris: &[u32],
    centroids: &[Vec3],
    boxes: &[Aabb],
    bounds: &Aabb,
    cb: &Aabb,
) -> Option<(usize, f32)> {
    let mut best: Option<(f32, usize, f32)> = None;
    let axes = cb.min.to_array().into_iter().zip(cb.max.to_array());
    for (axis, (lo, hi)) in axes.enumerate() {
        if hi - lo <= f32::EPSILON * hi.abs().max(lo.abs()) {
            continue;
        }
        let scale = BINS as f32 / (hi - lo);
        let mut bins = [(Aabb::EMPTY, 0usize); BINS];
        for &t in tris {
            let b = ((centroids[t as usize][axis] - lo) * scale) as usize;
            let bin = &mut bins[if b < BINS { b } else { BINS - 1 }];
            bin.1 += 1;
            bin.0.merge(&boxes[t as usize]);
        }
        // Sweep from the right for the right-hand sides, then from the left.
        let mut right = [(0f32, 0usize); BINS];
        let (mut acc, mut n) = (Aabb::EMPTY, 0);
        for b in (1..BINS).rev() {
            acc.merge(&bins[b].0);
            n += bins[b].1;
            right[b] = (acc.area(), n);
        }
        let (mut acc, mut n) = (Aabb::EMPTY, 0);
        for b in 0..BINS - 1 {
            acc.merge(&bins[b].0);
            n += bins[b].1;
            let (ra, rn) = right[b + 1];
            if n == 0 || rn == 0 {
                continue;
            }
            let cost = acc.area() * n as f32 + ra * rn as f32;
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, lo + (b + 1) as f32 / scale));
            }
        }
    }
    let leaf = bounds.area() * tris.len() as f32;
    best.filter(|(c, _, _)| *c < leaf || tris.len() > 4 * LEAF_MAX)
        .map(|(_, a, p)| (a, p))
}

/// Möller-Trumbore: `(t, u, v)` with `t >= 0`, or `None` (parallel, outside, behind).
fn triangle(c: &[Vec3; 3], o: Vec3, d: Vec3) -> Option<(f32, f32, f32)> {
    let e1 = c[1] - c[0];
    let e2 = c[2] - c[0];
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - c[0];
    // A ray through a shared edge or vertex can, by rounding, fall outside every
    // triangle around it; a margin of a few ulps of the barycentrics closes the gap
    // (at the cost of weights a few ulps below 0).
    const EPS: f32 = 1e-6;
    let u = s.dot(p) * inv;
    if !(-EPS..=1.0 + EPS).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if v < -EPS || u + v > 1.0 + EPS {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t >= 0.0).then_some((t, u, v))
}
