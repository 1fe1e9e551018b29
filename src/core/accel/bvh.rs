//! A bounding volume hierarchy built with the binned surface area heuristic, stored as a
//! flat depth-first array of 32-byte nodes and traversed front to back.

use crate::core::geometry::Aabb;
use crate::core::math::Ray;
use glam::Vec3;

/// One node: a box, and either two children (the first right after this node, the second
/// at `offset`) or a run of `count` primitives starting at `offset`.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
pub struct Node {
    min: Vec3,
    offset: u32,
    max: Vec3,
    count: u16,
    axis: u16,
}

const _: () = assert!(std::mem::size_of::<Node>() == 32);

pub struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

const BINS: usize = 16;
const MAX_LEAF: usize = 4;
/// Cost of visiting a node relative to testing one primitive.
const TRAVERSAL_COST: f32 = 0.5;
/// Below this depth SAH chooses splits; deeper, ranges are halved, so the depth never exceeds
/// `MAX_SAH_DEPTH + 32` and the traversal stack cannot overflow.
const MAX_SAH_DEPTH: usize = 64;
const STACK_SIZE: usize = MAX_SAH_DEPTH + 40;

struct Builder<'a> {
    boxes: &'a [Aabb],
    centroids: Vec<Vec3>,
    order: Vec<u32>,
    nodes: Vec<Node>,
}

impl Bvh {
    /// Builds a BVH over primitives given by their boxes. Primitive `i` of the input is
    /// `order()[j]` for the leaf slot `j` that holds it.
    pub fn build(boxes: &[Aabb]) -> Bvh {
        let mut b = Builder {
            boxes,
            centroids: boxes.iter().map(|b| b.centroid()).collect(),
            order: (0..boxes.len() as u32).collect(),
            nodes: Vec::with_capacity(boxes.len().max(1) * 2 / MAX_LEAF.max(1) + 1),
        };
        if !boxes.is_empty() {
            b.build_node(0, boxes.len(), 0);
        }
        Bvh {
            nodes: b.nodes,
            order: b.order,
        }
    }

    pub fn order(&self) -> &[u32] {
        &self.order
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bytes used by the nodes and the primitive order.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node>() + self.order.len() * 4
    }

    /// Front-to-back closest-hit traversal. `leaf(slot, t_max)` tests the primitive in leaf
    /// slot `slot` and returns its hit distance if it is closer than `t_max`.
    #[inline]
    pub fn intersect<F: FnMut(u32, f32) -> Option<f32>>(
        &self,
        ray: &Ray,
        mut t_max: f32,
        mut leaf: F,
    ) {
        if self.nodes.is_empty() {
            return;
        }
        let inv_d = Vec3::ONE / ray.d;
        let neg = [ray.d.x < 0.0, ray.d.y < 0.0, ray.d.z < 0.0];
        let mut stack = [0u32; STACK_SIZE];
        let mut sp = 0usize;
        let mut current = 0u32;
        loop {
            let node = &self.nodes[current as usize];
            let b = Aabb {
                min: node.min,
                max: node.max,
            };
            if b.hit(ray.o, inv_d, t_max).is_some() {
                if node.count > 0 {
                    let first = node.offset;
                    for slot in first..first + node.count as u32 {
                        if let Some(t) = leaf(slot, t_max) {
                            t_max = t;
                        }
                    }
                } else {
                    let (near, far) = if neg[node.axis as usize] {
                        (node.offset, current + 1)
                    } else {
                        (current + 1, node.offset)
                    };
                    stack[sp] = far;
                    sp += 1;
                    current = near;
                    continue;
                }
            }
            if sp == 0 {
                return;
            }
            sp -= 1;
            current = stack[sp];
        }
    }

    /// Any-hit traversal: returns true as soon as `leaf(slot)` reports a hit.
    #[inline]
    pub fn any_hit<F: FnMut(u32) -> bool>(&self, ray: &Ray, t_max: f32, mut leaf: F) -> bool {
        if self.nodes.is_empty() {
            return false;
        }
        let inv_d = Vec3::ONE / ray.d;
        let mut stack = [0u32; STACK_SIZE];
        let mut sp = 0usize;
        let mut current = 0u32;
        loop {
            let node = &self.nodes[current as usize];
            let b = Aabb {
                min: node.min,
                max: node.max,
            };
            if b.hit(ray.o, inv_d, t_max).is_some() {
                if node.count > 0 {
                    let first = node.offset;
                    if (first..first + node.count as u32).any(&mut leaf) {
                        return true;
                    }
                } else {
                    stack[sp] = node.offset;
                    sp += 1;
                    current += 1;
                    continue;
                }
            }
            if sp == 0 {
                return false;
            }
            sp -= 1;
            current = stack[sp];
        }
    }
}

impl Builder<'_> {
    fn range_bounds(&self, start: usize, end: usize) -> (Aabb, Aabb) {
        let mut bounds = Aabb::EMPTY;
        let mut cbounds = Aabb::EMPTY;
        for &i in &self.order[start..end] {
            bounds = bounds.union(self.boxes[i as usize]);
            cbounds = cbounds.grow(self.centroids[i as usize]);
        }
        (bounds, cbounds)
    }

    fn push_leaf(&mut self, index: usize, bounds: Aabb, start: usize, end: usize) {
        self.nodes[index] = Node {
            min: bounds.min,
            offset: start as u32,
            max: bounds.max,
            count: (end - start) as u16,
            axis: 0,
        };
    }

    /// Builds the subtree over `order[start..end]` and returns its node index.
    fn build_node(&mut self, start: usize, end: usize, depth: usize) -> usize {
        let index = self.nodes.len();
        self.nodes.push(Node {
            min: Vec3::ZERO,
            offset: 0,
            max: Vec3::ZERO,
            count: 0,
            axis: 0,
        });
        let (bounds, cbounds) = self.range_bounds(start, end);
        let n = end - start;
        if n <= 1 {
            self.push_leaf(index, bounds, start, end);
            return index;
        }
        let sah = if depth < MAX_SAH_DEPTH {
            self.sah_split(start, end, &bounds, &cbounds)
        } else {
            None
        };
        let (axis, mid) = match sah {
            Some(split) => split,
            None if n <= MAX_LEAF => {
                self.push_leaf(index, bounds, start, end);
                return index;
            }
            None => {
                // No useful split (all centroids coincide, or the tree is already deep)
                // but too many to keep together: halve by index, which bounds the depth.
                let axis = cbounds.extent().max_position();
                (axis, start + n / 2)
            }
        };
        self.build_node(start, mid, depth + 1);
        let right = self.build_node(mid, end, depth + 1);
        self.nodes[index] = Node {
            min: bounds.min,
            offset: right as u32,
            max: bounds.max,
            count: 0,
            axis: axis as u16,
        };
        index
    }

    /// The best binned-SAH split of the range: (axis, partition point), or None if keeping
    /// a leaf is cheaper (only when the range is small) or the centroids cannot be split.
    fn sah_split(
        &mut self,
        start: usize,
        end: usize,
        bounds: &Aabb,
        cbounds: &Aabb,
    ) -> Option<(usize, usize)> {
        let n = end - start;
        let extent = cbounds.extent();
        let mut best: Option<(f32, usize, usize)> = None; // (cost, axis, bin)
        for axis in 0..3 {
            if extent[axis] <= 0.0 {
                continue;
            }
            let scale = BINS as f32 / extent[axis];
            let lo = cbounds.min[axis];
            let mut counts = [0u32; BINS];
            let mut boxes = [Aabb::EMPTY; BINS];
            for &i in &self.order[start..end] {
                let b = (((self.centroids[i as usize][axis] - lo) * scale) as usize).min(BINS - 1);
                counts[b] += 1;
                boxes[b] = boxes[b].union(self.boxes[i as usize]);
            }
            // Sweep from the right to get suffix areas, then from the left.
            let mut right_area = [0.0f32; BINS];
            let mut right_count = [0u32; BINS];
            let mut acc = Aabb::EMPTY;
            let mut cnt = 0;
            for b in (1..BINS).rev() {
                acc = acc.union(boxes[b]);
                cnt += counts[b];
                right_area[b] = acc.area();
                right_count[b] = cnt;
            }
            let mut acc = Aabb::EMPTY;
            let mut cnt = 0;
            for b in 0..BINS - 1 {
                acc = acc.union(boxes[b]);
                cnt += counts[b];
                if cnt == 0 || right_count[b + 1] == 0 {
                    continue;
                }
                let cost = acc.area() * cnt as f32 + right_area[b + 1] * right_count[b + 1] as f32;
                if best.is_none_or(|(c, _, _)| cost < c) {
                    best = Some((cost, axis, b));
                }
            }
        }
        let (cost, axis, bin) = best?;
        let area = bounds.area();
        let split_cost = TRAVERSAL_COST + if area > 0.0 { cost / area } else { n as f32 };
        if n <= MAX_LEAF && split_cost >= n as f32 {
            return None;
        }
        let scale = BINS as f32 / extent[axis];
        let lo = cbounds.min[axis];
        let centroids = &self.centroids;
        let slice = &mut self.order[start..end];
        let mut left = 0;
        for k in 0..slice.len() {
            let i = slice[k] as usize;
            let b = (((centroids[i][axis] - lo) * scale) as usize).min(BINS - 1);
            if b <= bin {
                slice.swap(left, k);
                left += 1;
            }
        }
        if left == 0 || left == n {
            return None;
        }
        Some((axis, start + left))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_primitive_is_in_exactly_one_leaf() {
        let boxes: Vec<Aabb> = (0..1000)
            .map(|i| {
                let p = Vec3::new((i % 10) as f32, ((i / 10) % 10) as f32, (i / 100) as f32);
                Aabb {
                    min: p,
                    max: p + 0.5,
                }
            })
            .collect();
        let bvh = Bvh::build(&boxes);
        let mut seen = vec![0; boxes.len()];
        for &i in bvh.order() {
            seen[i as usize] += 1;
        }
        assert!(seen.iter().all(|&c| c == 1));
        let leaf_slots: usize = bvh
            .nodes
            .iter()
            .filter(|n| n.count > 0)
            .map(|n| n.count as usize)
            .sum();
        assert_eq!(leaf_slots, boxes.len());
    }

    #[test]
    fn coincident_centroids_still_build() {
        let boxes = vec![
            Aabb {
                min: Vec3::ZERO,
                max: Vec3::ONE
            };
            100
        ];
        let bvh = Bvh::build(&boxes);
        assert_eq!(bvh.order().len(), 100);
    }
}
