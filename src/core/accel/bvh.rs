//! A binary bounding volume hierarchy built with the binned surface area heuristic, stored
//! as a flat depth-first array of 32-byte nodes; [`super::wide_bvh`] collapses it four-wide
//! for traversal.

use crate::core::geometry::Aabb;
use glam::Vec3;

/// One node: a box, and either two children (the first right after this node, the second
/// at `offset`) or a run of `count` primitives starting at `offset`.
#[derive(Clone, Copy, Debug)]
#[repr(C)]
pub struct Node {
    min: Vec3,
    offset: u32,
    max: Vec3,
    count: u32,
}

const _: () = assert!(std::mem::size_of::<Node>() == 32);

pub struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

const BINS: usize = 32;
/// Leaves hold up to one SIMD pack of primitives.
const MAX_LEAF: usize = 4;
/// Cost of visiting a node relative to testing one pack of `MAX_LEAF` primitives.
const TRAVERSAL_COST: f32 = 0.5;

/// SIMD packs needed for `n` primitives: the cost of a leaf of `n`.
#[inline]
fn packs(n: u32) -> f32 {
    n.div_ceil(MAX_LEAF as u32) as f32
}
/// Below this depth SAH chooses splits; deeper, ranges are halved, so the depth never exceeds
/// `MAX_SAH_DEPTH + 32` and the traversal stack cannot overflow.
const MAX_SAH_DEPTH: usize = 64;
/// A bound on the depth of the tree.
pub const MAX_DEPTH: usize = MAX_SAH_DEPTH + 40;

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

    /// Children (first, second) of an inner node, or None for a leaf.
    pub fn children(&self, index: usize) -> Option<(usize, usize)> {
        let node = &self.nodes[index];
        (node.count == 0).then_some((index + 1, node.offset as usize))
    }

    /// The run of leaf slots (first, count) of a leaf, or None for an inner node.
    pub fn leaf_range(&self, index: usize) -> Option<(u32, u32)> {
        let node = &self.nodes[index];
        (node.count > 0).then_some((node.offset, node.count))
    }

    pub fn bounds(&self, index: usize) -> Aabb {
        let node = &self.nodes[index];
        Aabb {
            min: node.min,
            max: node.max,
        }
    }

    pub fn into_order(self) -> Vec<u32> {
        self.order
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
            count: (end - start) as u32,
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
        let mid = match sah {
            Some((_, mid)) => mid,
            None if n <= MAX_LEAF => {
                self.push_leaf(index, bounds, start, end);
                return index;
            }
            // No useful split (all centroids coincide, or the tree is already deep) but
            // too many to keep together: halve by index, which bounds the depth.
            None => start + n / 2,
        };
        self.build_node(start, mid, depth + 1);
        let right = self.build_node(mid, end, depth + 1);
        self.nodes[index] = Node {
            min: bounds.min,
            offset: right as u32,
            max: bounds.max,
            count: 0,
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
                let cost = acc.area() * packs(cnt) + right_area[b + 1] * packs(right_count[b + 1]);
                if best.is_none_or(|(c, _, _)| cost < c) {
                    best = Some((cost, axis, b));
                }
            }
        }
        let (cost, axis, bin) = best?;
        let area = bounds.area();
        let leaf_cost = packs(n as u32);
        let split_cost = TRAVERSAL_COST + if area > 0.0 { cost / area } else { leaf_cost };
        if n <= MAX_LEAF && split_cost >= leaf_cost {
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
