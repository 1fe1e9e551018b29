//! A binary bounding volume hierarchy built with the binned surface area heuristic, stored
//! as a flat depth-first array of 32-byte nodes; [`super::wide_bvh`] collapses it eight-wide
//! for traversal.

use crate::core::geometry::Aabb;
use glam::{Vec3, Vec3A};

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
const MAX_LEAF: usize = crate::core::geometry::triangle_pack::PACK;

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

/// Subtrees over more primitives than this are built on another thread (rayon).
const PARALLEL_MIN: usize = 16 * 1024;

/// A primitive as the builder moves it: its box and its input index, 32 bytes, so that
/// binning and partitioning stream through one contiguous array instead of gathering.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
struct Prim {
    min: Vec3,
    id: u32,
    max: Vec3,
    _pad: u32,
}

impl Prim {
    #[inline(always)]
    fn bounds(&self) -> BoxA {
        BoxA { min: self.min.into(), max: self.max.into() }
    }

    /// Twice the centroid (the factor is folded into the bin scale).
    #[inline(always)]
    fn center2(&self) -> Vec3A {
        Vec3A::from(self.min) + Vec3A::from(self.max)
    }
}

/// A range's box and the box of its doubled centroids, carried down from the split that
/// made it so no node rescans its primitives for them.
#[derive(Clone, Copy, Debug)]
struct RangeBounds {
    bounds: BoxA,
    centers: BoxA,
}

impl RangeBounds {
    const EMPTY: RangeBounds = RangeBounds { bounds: BoxA::EMPTY, centers: BoxA::EMPTY };

    #[inline(always)]
    fn add(&mut self, p: &Prim) {
        self.bounds = self.bounds.union(p.bounds());
        let c = p.center2();
        self.centers = self.centers.union(BoxA { min: c, max: c });
    }

    fn of(prims: &[Prim]) -> RangeBounds {
        let mut r = RangeBounds::EMPTY;
        prims.iter().for_each(|p| r.add(p));
        r
    }
}

impl Bvh {
    /// Builds a BVH over primitives given by their boxes. Primitive `i` of the input is
    /// `order()[j]` for the leaf slot `j` that holds it.
    pub fn build(boxes: &[Aabb]) -> Bvh {
        let mut prims: Vec<Prim> = boxes
            .iter()
            .enumerate()
            .map(|(i, b)| Prim { min: b.min, id: i as u32, max: b.max, _pad: 0 })
            .collect();
        let nodes = if prims.is_empty() {
            Vec::new()
        } else {
            let range = RangeBounds::of(&prims);
            build_subtree(&mut prims, 0, 0, range)
        };
        Bvh { nodes, order: prims.iter().map(|p| p.id).collect() }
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
        Aabb { min: node.min, max: node.max }
    }

    pub fn into_order(self) -> Vec<u32> {
        self.order
    }
}

/// The nodes of the subtree over `prims` (leaf slots `start..start + prims.len()`), its
/// root first, child links relative to the returned vector.
fn build_subtree(prims: &mut [Prim], start: usize, depth: usize, range: RangeBounds) -> Vec<Node> {
    let mut nodes = Vec::with_capacity(prims.len() / 2 + 1);
    build_node(prims, start, depth, range, &mut nodes, &mut Bins::new());
    nodes
}

/// Appends the subtree over `prims` to `nodes` and returns its root's index.
fn build_node(
    prims: &mut [Prim],
    start: usize,
    depth: usize,
    range: RangeBounds,
    nodes: &mut Vec<Node>,
    scratch: &mut [Bins; 2],
) -> usize {
    let index = nodes.len();
    let n = prims.len();
    let (min, max) = (range.bounds.min.into(), range.bounds.max.into());
    let leaf = Node { min, offset: start as u32, max, count: n as u32 };
    nodes.push(leaf);
    // One pack or fewer: a leaf without a split search. SAH split such ranges only when the
    // two halves' areas sum to under half the node's (dragon_res2: 27987 -> 27963 leaves),
    // and the search was a fifth of the build.
    if n <= MAX_LEAF {
        return index;
    }
    let sah = if depth < MAX_SAH_DEPTH { sah_split(prims, &range, scratch) } else { None };
    let (mid, left, right) = match sah {
        Some(split) => split,
        // No useful split (all centroids coincide, or the tree is already deep) but
        // too many to keep together: halve by index, which bounds the depth.
        None => {
            let mid = n / 2;
            (mid, RangeBounds::of(&prims[..mid]), RangeBounds::of(&prims[mid..]))
        }
    };
    let (lo, hi) = prims.split_at_mut(mid);
    let right = if n >= PARALLEL_MIN {
        let (l, r) = rayon::join(
            || build_subtree(lo, start, depth + 1, left),
            || build_subtree(hi, start + mid, depth + 1, right),
        );
        append_shifted(nodes, l);
        let right_index = nodes.len();
        append_shifted(nodes, r);
        right_index
    } else {
        build_node(lo, start, depth + 1, left, nodes, scratch);
        build_node(hi, start + mid, depth + 1, right, nodes, scratch)
    };
    nodes[index] = Node { count: 0, offset: right as u32, ..leaf };
    index
}

/// The best binned-SAH split of the range: the partition point of `prims` after
/// partitioning them, with both sides' bounds; or None if the centroids cannot be split.
/// One pass bins all three axes at once; a range of `n` primitives gets at most `n` bins.
fn sah_split(
    prims: &mut [Prim],
    range: &RangeBounds,
    scratch: &mut [Bins; 2],
) -> Option<(usize, RangeBounds, RangeBounds)> {
    let n = prims.len();
    // 16 bins below 256 primitives: there the sweep over 32 bins cost more than the binning
    // (dragon_res2 8-wide build -6%, leaves +1%, ray speeds within noise).
    let bins = n.clamp(2, if n < 256 { BINS / 2 } else { BINS });
    let extent = range.centers.max - range.centers.min;
    let lo = range.centers.min;
    // Axes of zero extent get scale 0: every centroid in bin 0, no split found there.
    let scale =
        Vec3A::select(extent.cmpgt(Vec3A::ZERO), Vec3A::splat(bins as f32) / extent, Vec3A::ZERO);
    let last = bins as f32 - 1.0;
    // Two sets of bins, alternate primitives to each: neighbours in a range (the mesh's
    // own order is spatially coherent) often share a bin, and one set would chain every
    // read-modify-write of a bin on the store before it.
    let [one, two] = scratch;
    for set in [&mut *one, &mut *two] {
        for axis in 0..3 {
            set.counts[axis][..bins].fill(0);
            set.boxes[axis][..bins].fill(BoxA::EMPTY);
        }
    }
    let mut pairs = prims.chunks_exact(2);
    for pair in &mut pairs {
        one.add(&pair[0], bin_index(pair[0].center2(), lo, scale, last));
        two.add(&pair[1], bin_index(pair[1].center2(), lo, scale, last));
    }
    for p in pairs.remainder() {
        one.add(p, bin_index(p.center2(), lo, scale, last));
    }
    // Sweeps from the right for suffix areas and counts, then from the left for the cost of
    // each split, all three axes in one loop (three independent chains); the second set of
    // bins is folded in on the first sweep.
    let mut right_area = [[0.0f32; BINS]; 3];
    let mut right_count = [[0u32; BINS]; 3];
    let (mut acc, mut cnt) = ([BoxA::EMPTY; 3], [0u32; 3]);
    for b in (0..bins).rev() {
        for axis in 0..3 {
            one.counts[axis][b] += two.counts[axis][b];
            one.boxes[axis][b] = one.boxes[axis][b].union(two.boxes[axis][b]);
            acc[axis] = acc[axis].union(one.boxes[axis][b]);
            cnt[axis] += one.counts[axis][b];
            right_area[axis][b] = acc[axis].area();
            right_count[axis][b] = cnt[axis];
        }
    }
    let mut costs = [[f32::INFINITY; BINS]; 3];
    let (mut acc, mut cnt) = ([BoxA::EMPTY; 3], [0u32; 3]);
    for b in 0..bins - 1 {
        for axis in 0..3 {
            acc[axis] = acc[axis].union(one.boxes[axis][b]);
            cnt[axis] += one.counts[axis][b];
            let right = right_count[axis][b + 1];
            if cnt[axis] != 0 && right != 0 {
                costs[axis][b] =
                    acc[axis].area() * packs(cnt[axis]) + right_area[axis][b + 1] * packs(right);
            }
        }
    }
    // (cost, axis, last bin on the left): the first least, axis by axis.
    let mut best: Option<(f32, usize, usize)> = None;
    for (axis, costs) in costs.iter().enumerate() {
        if scale[axis] == 0.0 {
            continue;
        }
        for (b, &cost) in costs[..bins - 1].iter().enumerate() {
            if cost < f32::INFINITY && best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, b));
            }
        }
    }
    let (_, axis, bin) = best?;
    // Hoare partition, gathering each side's centroid bounds on the way.
    let (mut left, mut right) = (RangeBounds::EMPTY, RangeBounds::EMPTY);
    // `bin_of(p)[axis] <= bin` on the one axis: the same float operations, and for the
    // non-negative product truncating to at most `bin` is being below `bin + 1`.
    let (lo_a, scale_a, limit) = (lo[axis], scale[axis], (bin + 1) as f32);
    let goes_left = |p: &Prim| (p.min[axis] + p.max[axis] - lo_a) * scale_a < limit;
    let (mut i, mut j) = (0, n);
    loop {
        while i < j && goes_left(&prims[i]) {
            left.add(&prims[i]);
            i += 1;
        }
        while i < j && !goes_left(&prims[j - 1]) {
            right.add(&prims[j - 1]);
            j -= 1;
        }
        if i >= j {
            break;
        }
        prims.swap(i, j - 1);
    }
    if i == 0 || i == n {
        return None;
    }
    Some((i, left, right))
}

/// The bin of a doubled centroid `c` on each axis: `(c - lo) * scale` truncated, at most
/// `last` (clamping before truncating is the same as after, `last` being whole). The
/// product is never negative (`lo` is the least centroid), so truncating in SIMD is exact.
#[inline(always)]
fn bin_index(c: Vec3A, lo: Vec3A, scale: Vec3A, last: f32) -> [usize; 3] {
    let f = ((c - lo) * scale).min(Vec3A::splat(last));
    #[cfg(target_arch = "x86_64")]
    let k: [i32; 4] = {
        use std::arch::x86_64::{__m128, __m128i, _mm_cvttps_epi32};
        // SAFETY: SSE2 is part of x86-64.
        unsafe { std::mem::transmute::<__m128i, [i32; 4]>(_mm_cvttps_epi32(__m128::from(f))) }
    };
    #[cfg(not(target_arch = "x86_64"))]
    let k: [i32; 4] = {
        let u = f.as_uvec3();
        [u.x as i32, u.y as i32, u.z as i32, 0]
    };
    // `& (BINS - 1)` changes nothing (k < BINS) but lets the compiler drop bounds checks.
    [0, 1, 2].map(|a| k[a] as usize & (BINS - 1))
}

/// The bins of one split search on each axis: primitive counts and boxes. A subtree's
/// nodes reuse one scratch set; a node resets only the bins it uses.
struct Bins {
    counts: [[u32; BINS]; 3],
    boxes: [[BoxA; BINS]; 3],
}

impl Bins {
    fn new() -> Box<[Bins; 2]> {
        let empty = || Bins { counts: [[0; BINS]; 3], boxes: [[BoxA::EMPTY; BINS]; 3] };
        Box::new([empty(), empty()])
    }

    #[inline(always)]
    fn add(&mut self, p: &Prim, k: [usize; 3]) {
        let pb = p.bounds();
        for (axis, &k) in k.iter().enumerate() {
            self.counts[axis][k] += 1;
            self.boxes[axis][k] = self.boxes[axis][k].union(pb);
        }
    }
}

/// A box in SIMD registers, for binning.
#[derive(Clone, Copy, Debug)]
struct BoxA {
    min: Vec3A,
    max: Vec3A,
}

impl BoxA {
    const EMPTY: BoxA = BoxA { min: Vec3A::INFINITY, max: Vec3A::NEG_INFINITY };

    #[inline(always)]
    fn union(self, o: BoxA) -> BoxA {
        BoxA { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    #[inline(always)]
    fn area(self) -> f32 {
        let e = (self.max - self.min).max(Vec3A::ZERO);
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }
}

/// Appends a subtree built apart, moving its child links by where it now starts.
fn append_shifted(nodes: &mut Vec<Node>, subtree: Vec<Node>) {
    let base = nodes.len() as u32;
    nodes.extend(subtree.into_iter().map(|mut node| {
        if node.count == 0 {
            node.offset += base;
        }
        node
    }));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_primitive_is_in_exactly_one_leaf() {
        let boxes: Vec<Aabb> = (0..1000)
            .map(|i| {
                let p = Vec3::new((i % 10) as f32, ((i / 10) % 10) as f32, (i / 100) as f32);
                Aabb { min: p, max: p + 0.5 }
            })
            .collect();
        let bvh = Bvh::build(&boxes);
        let mut seen = vec![0; boxes.len()];
        for &i in bvh.order() {
            seen[i as usize] += 1;
        }
        assert!(seen.iter().all(|&c| c == 1));
        let leaf_slots: usize =
            bvh.nodes.iter().filter(|n| n.count > 0).map(|n| n.count as usize).sum();
        assert_eq!(leaf_slots, boxes.len());
    }

    #[test]
    fn coincident_centroids_still_build() {
        let boxes = vec![Aabb { min: Vec3::ZERO, max: Vec3::ONE }; 100];
        let bvh = Bvh::build(&boxes);
        assert_eq!(bvh.order().len(), 100);
    }
}
