//! An 8-wide BVH: the binary SAH tree of [`super::bvh`] collapsed so that every node holds
//! up to eight children, whose boxes are tested against a ray at once in SIMD
//! (`wide::f32x8`, one AVX register). Traversal visits the hit children nearest first and
//! drops a stacked child whose entry distance lies beyond the closest hit found since it was
//! pushed. Measured against 4-wide (same leaves): bunny 13.6 -> 16.0, bunny_100k 14.0 -> 17.3
//! Mrays/s, primary rays, one thread.

use super::bvh::Bvh;
use crate::core::geometry::Aabb;
use crate::core::math::Ray;
use glam::Vec3;
use wide::f32x8 as Lanes;

/// Children per node: one AVX register of boxes.
pub const WIDTH: usize = 8;

/// Eight children's boxes, axis by axis (`bounds[0..3]` the minima in x, y, z, `bounds[3..6]`
/// the maxima), and what each child is: an inner node's index, [`LEAF`] plus a leaf's
/// index, or [`EMPTY`]. Four cache lines.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
struct Node {
    bounds: [Lanes; 6],
    child: [u32; WIDTH],
}

const _: () = assert!(std::mem::size_of::<Node>() == 256);

const LEAF: u32 = 1 << 31;
const EMPTY: u32 = u32::MAX;
/// Depth of the binary tree is bounded (see `bvh::MAX_DEPTH`) and the wide tree is no deeper;
/// a node visit pushes its hit children, at most `WIDTH`, and pops one at once, so each
/// level leaves at most `WIDTH - 1` entries on the stack.
const STACK_SIZE: usize = (WIDTH - 1) * super::bvh::MAX_DEPTH + WIDTH;

/// `1 + 2 gamma(3)`: the far slab distance is scaled by it so rounding never culls a box
/// the ray touches (pbrt-v4).
const ROBUST_FAR: f32 = 1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);

/// A run of primitives in leaf order: `first..first + count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct LeafRange {
    pub first: u32,
    pub count: u32,
}

pub struct WideBvh {
    nodes: Vec<Node>,
    leaves: Vec<LeafRange>,
    /// The root: an inner node, a leaf, or EMPTY when there are no primitives.
    root: u32,
    /// Primitive `i` of the input is `order[j]` for the leaf slot `j` that holds it.
    order: Vec<u32>,
}

/// Per-ray constants of the slab test: origin, reciprocal direction, and for each axis
/// which of `bounds` is the near plane and which the far.
struct SlabRay {
    o: [Lanes; 3],
    inv_d: [Lanes; 3],
    near: [usize; 3],
    far: [usize; 3],
}

/// `a.max(b)` where only `a` may be NaN, which then yields `b`. On x86 one `maxps`, whose
/// rule (the second operand when either is NaN) is exactly that.
#[inline(always)]
fn max_skip_nan(a: Lanes, b: Lanes) -> Lanes {
    if cfg!(target_feature = "avx") { a.fast_max(b) } else { a.max(b) }
}

/// `a.min(b)` where only `a` may be NaN, which then yields `b`.
#[inline(always)]
fn min_skip_nan(a: Lanes, b: Lanes) -> Lanes {
    if cfg!(target_feature = "avx") { a.fast_min(b) } else { a.min(b) }
}

impl SlabRay {
    #[inline(always)]
    fn new(ray: &Ray) -> SlabRay {
        let inv = Vec3::ONE / ray.d;
        // The sign of 1/d, not of d: d = -0 gives 1/d = -inf, whose near plane is the max.
        let neg = [0, 1, 2].map(|a| usize::from(inv[a].is_sign_negative()));
        SlabRay {
            o: [0, 1, 2].map(|a| Lanes::splat(ray.o[a])),
            inv_d: [0, 1, 2].map(|a| Lanes::splat(inv[a])),
            near: [0, 1, 2].map(|a| a + 3 * neg[a]),
            far: [0, 1, 2].map(|a| a + 3 * (1 - neg[a])),
        }
    }

    /// Entry distances of the eight boxes and a bit mask of those the ray meets in
    /// `[0, t_max]`. An empty slot (min +inf, max -inf) never meets. A plane distance is
    /// `(plane - o) / d`, whose error is relative (the fused `plane / d - o / d` is not,
    /// and culls boxes near an origin far from zero; it measured no faster); the NaN of
    /// `0 * inf` (a ray in a box's face plane) is skipped, so such a ray is not culled.
    #[inline(always)]
    fn hit(&self, node: &Node, t_max: f32) -> (Lanes, u32) {
        let b = &node.bounds;
        let slab = |plane: usize, axis: usize| (b[plane] - self.o[axis]) * self.inv_d[axis];
        let t_near = max_skip_nan(
            slab(self.near[0], 0),
            max_skip_nan(slab(self.near[1], 1), max_skip_nan(slab(self.near[2], 2), Lanes::ZERO)),
        );
        let t_far = min_skip_nan(
            slab(self.far[0], 0),
            min_skip_nan(
                slab(self.far[1], 1),
                min_skip_nan(slab(self.far[2], 2), Lanes::splat(t_max)),
            ),
        ) * Lanes::splat(ROBUST_FAR);
        (t_near, t_near.simd_le(t_far).to_bitmask())
    }
}

/// A traversal stack that is not zeroed on creation (2.5 kB per ray otherwise, 5% of the
/// time in perf). Only slots below `len` are ever read, and each was written first.
struct Stack<T: Copy> {
    items: [std::mem::MaybeUninit<T>; STACK_SIZE],
    len: usize,
}

impl<T: Copy> Stack<T> {
    #[inline(always)]
    fn new() -> Self {
        Stack { items: [const { std::mem::MaybeUninit::uninit() }; STACK_SIZE], len: 0 }
    }

    #[inline(always)]
    fn push(&mut self, item: T) {
        self.items[self.len] = std::mem::MaybeUninit::new(item);
        self.len += 1;
    }

    #[inline(always)]
    fn pop(&mut self) -> Option<T> {
        self.len = self.len.checked_sub(1)?;
        // SAFETY: every slot below the old `len` was written by `push`.
        Some(unsafe { self.items[self.len].assume_init() })
    }

    /// Pushes `item` below the entries from `base` up that rank after it, so that the run
    /// from `base` stays sorted with the entry to visit first on top.
    #[inline(always)]
    fn insert_sorted(&mut self, base: usize, item: T, goes_deeper: impl Fn(&T, &T) -> bool) {
        let mut k = self.len;
        while k > base {
            // SAFETY: k - 1 < len, written by push.
            let above = unsafe { self.items[k - 1].assume_init() };
            if !goes_deeper(&item, &above) {
                break;
            }
            self.items[k] = std::mem::MaybeUninit::new(above);
            k -= 1;
        }
        self.items[k] = std::mem::MaybeUninit::new(item);
        self.len += 1;
    }
}

impl WideBvh {
    /// Builds the binary SAH tree over the boxes and collapses it eight-wide.
    pub fn build(boxes: &[Aabb]) -> WideBvh {
        let bvh = Bvh::build(boxes);
        let mut wide = WideBvh {
            nodes: Vec::with_capacity(bvh.node_count() / 3 + 1),
            leaves: Vec::with_capacity(bvh.node_count() / 2 + 1),
            root: EMPTY,
            order: Vec::new(),
        };
        if bvh.node_count() > 0 {
            wide.root = wide.collapse(&bvh, 0);
        }
        wide.order = bvh.into_order();
        wide
    }

    /// Input index of each leaf slot.
    pub fn order(&self) -> &[u32] {
        &self.order
    }

    pub fn leaves(&self) -> &[LeafRange] {
        &self.leaves
    }

    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bytes of the nodes, leaf table and primitive order.
    pub fn memory_bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<Node>()
            + self.leaves.len() * std::mem::size_of::<LeafRange>()
            + self.order.len() * 4
    }

    /// Encodes the binary subtree at `index` as a wide child: a leaf, or a node whose
    /// children are found by opening the largest-area inner child until there are eight.
    fn collapse(&mut self, bvh: &Bvh, index: usize) -> u32 {
        let Some((left, right)) = bvh.children(index) else {
            let (first, count) = bvh.leaf_range(index).expect("a node is a leaf or inner");
            self.leaves.push(LeafRange { first, count });
            return LEAF | (self.leaves.len() - 1) as u32;
        };
        let mut kids = [0usize; WIDTH];
        let mut area = [0f32; WIDTH];
        (kids[0], kids[1]) = (left, right);
        let mut len = 2;
        let inner_area = |k: usize| bvh.children(k).map_or(-1.0, |_| bvh.bounds(k).area());
        area[0] = inner_area(left);
        area[1] = inner_area(right);
        while len < WIDTH {
            let (slot, &a) = area[..len]
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(b.1))
                .expect("two or more children");
            if a < 0.0 {
                break;
            }
            let (l, r) = bvh.children(kids[slot]).expect("only inner nodes have an area");
            (kids[slot], kids[len]) = (l, r);
            (area[slot], area[len]) = (inner_area(l), inner_area(r));
            len += 1;
        }
        let kids = &kids[..len];
        let node_index = self.nodes.len();
        self.nodes.push(Node {
            bounds: [
                Lanes::splat(f32::INFINITY),
                Lanes::splat(f32::INFINITY),
                Lanes::splat(f32::INFINITY),
                Lanes::splat(f32::NEG_INFINITY),
                Lanes::splat(f32::NEG_INFINITY),
                Lanes::splat(f32::NEG_INFINITY),
            ],
            child: [EMPTY; WIDTH],
        });
        let mut bounds = [[f32::INFINITY; WIDTH]; 6];
        bounds[3..].fill([f32::NEG_INFINITY; WIDTH]);
        let mut child = [EMPTY; WIDTH];
        for (slot, &k) in kids.iter().enumerate() {
            let b = bvh.bounds(k);
            for axis in 0..3 {
                bounds[axis][slot] = b.min[axis];
                bounds[3 + axis][slot] = b.max[axis];
            }
            child[slot] = self.collapse(bvh, k);
        }
        let node = &mut self.nodes[node_index];
        for (plane, values) in bounds.into_iter().enumerate() {
            node.bounds[plane] = Lanes::new(values);
        }
        node.child = child;
        node_index as u32
    }

    /// Asks the cache for an inner node that traversal will visit soon.
    #[inline(always)]
    fn prefetch(&self, child: u32) {
        #[cfg(target_arch = "x86_64")]
        if child & LEAF == 0 {
            let p = self.nodes.as_ptr().wrapping_add(child as usize) as *const i8;
            for line in 0..4 {
                // SAFETY: a prefetch never faults, whatever the address.
                unsafe {
                    std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
                        p.wrapping_add(64 * line),
                    )
                };
            }
        }
    }

    /// Front-to-back closest-hit traversal. `leaf(index, t_max)` tests leaf `index` (see
    /// [`WideBvh::leaves`]) and returns the distance of a hit closer than `t_max`.
    #[inline]
    pub fn intersect<F: FnMut(u32, f32) -> Option<f32>>(
        &self,
        ray: &Ray,
        mut t_max: f32,
        mut leaf: F,
    ) {
        if self.root == EMPTY {
            return;
        }
        let slab = SlabRay::new(ray);
        let mut stack = Stack::<(u32, f32)>::new();
        let mut current = self.root;
        loop {
            if current & LEAF != 0 {
                if let Some(t) = leaf(current & !LEAF, t_max) {
                    t_max = t;
                }
            } else {
                let node = &self.nodes[current as usize];
                let (t_near, mut mask) = slab.hit(node, t_max);
                if mask != 0 {
                    let first = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    if mask == 0 {
                        current = node.child[first];
                        continue;
                    }
                    // Two or more children: stack them farthest deepest, go to the nearest.
                    let t_near = t_near.to_array();
                    let base = stack.len;
                    for lane in std::iter::once(first).chain(BitLanes(mask)) {
                        let entry = (node.child[lane], t_near[lane]);
                        self.prefetch(entry.0);
                        stack.insert_sorted(base, entry, |new, above| new.1 > above.1);
                    }
                    current = stack.pop().expect("just pushed").0;
                    continue;
                }
            }
            loop {
                let Some((child, t_enter)) = stack.pop() else {
                    return;
                };
                if t_enter <= t_max {
                    current = child;
                    break;
                }
            }
        }
    }

    /// Any-hit traversal: true as soon as `leaf(index, t_max)` reports a hit.
    #[inline]
    pub fn any_hit<F: FnMut(u32) -> bool>(&self, ray: &Ray, t_max: f32, mut leaf: F) -> bool {
        if self.root == EMPTY {
            return false;
        }
        let slab = SlabRay::new(ray);
        let mut stack = Stack::<u32>::new();
        let mut current = self.root;
        loop {
            if current & LEAF != 0 {
                if leaf(current & !LEAF) {
                    return true;
                }
            } else {
                let node = &self.nodes[current as usize];
                let (_, mask) = slab.hit(node, t_max);
                if mask != 0 {
                    for lane in BitLanes(mask & (mask - 1)) {
                        stack.push(node.child[lane]);
                    }
                    current = node.child[mask.trailing_zeros() as usize];
                    continue;
                }
            }
            match stack.pop() {
                Some(child) => current = child,
                None => return false,
            }
        }
    }
}

/// The set bits of a lane mask, lowest first.
struct BitLanes(u32);

impl Iterator for BitLanes {
    type Item = usize;
    #[inline(always)]
    fn next(&mut self) -> Option<usize> {
        if self.0 == 0 {
            return None;
        }
        let lane = self.0.trailing_zeros() as usize;
        self.0 &= self.0 - 1;
        Some(lane)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid_boxes(n: usize) -> Vec<Aabb> {
        (0..n)
            .map(|i| {
                let p = Vec3::new((i % 10) as f32, ((i / 10) % 10) as f32, (i / 100) as f32);
                Aabb { min: p, max: p + 0.5 }
            })
            .collect()
    }

    #[test]
    fn every_primitive_is_in_exactly_one_leaf_and_nodes_are_full() {
        let boxes = grid_boxes(1000);
        let bvh = WideBvh::build(&boxes);
        let mut seen = vec![0; boxes.len()];
        for leaf in bvh.leaves() {
            for slot in leaf.first..leaf.first + leaf.count {
                seen[bvh.order()[slot as usize] as usize] += 1;
            }
        }
        assert!(seen.iter().all(|&c| c == 1));
        // A binary tree has an inner node per leaf; eight-wide needs far fewer.
        assert!(
            bvh.node_count() * 3 < bvh.leaves().len() * 2,
            "{} nodes for {} leaves",
            bvh.node_count(),
            bvh.leaves().len()
        );
    }

    /// The closest box entry along random rays, through the wide traversal with a leaf
    /// test of the leaf's boxes, equals testing every box.
    #[test]
    fn closest_and_any_hit_agree_with_testing_every_box() {
        let boxes = grid_boxes(1000);
        let bvh = WideBvh::build(&boxes);
        let mut rng = crate::core::math::Pcg32::new(5, 1);
        for _ in 0..2000 {
            let o = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 30.0 - 10.0;
            let d = Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
            let ray = Ray::new(o, d.normalize());
            let inv = Vec3::ONE / ray.d;
            let entry = |i: usize, t_max: f32| boxes[i].hit(ray.o, inv, t_max).filter(|&t| t > 0.0);
            let brute =
                (0..boxes.len()).filter_map(|i| entry(i, f32::INFINITY)).min_by(f32::total_cmp);
            let mut best = None::<f32>;
            bvh.intersect(&ray, f32::INFINITY, |leaf, t_max| {
                let r = bvh.leaves()[leaf as usize];
                let t = (r.first..r.first + r.count)
                    .filter_map(|s| entry(bvh.order()[s as usize] as usize, t_max))
                    .min_by(f32::total_cmp)?;
                best = Some(t);
                Some(t)
            });
            assert_eq!(best, brute);
            let any = bvh.any_hit(&ray, f32::INFINITY, |leaf| {
                let r = bvh.leaves()[leaf as usize];
                (r.first..r.first + r.count)
                    .any(|s| entry(bvh.order()[s as usize] as usize, f32::INFINITY).is_some())
            });
            assert_eq!(any, brute.is_some());
        }
    }

    /// Axis-parallel rays lying exactly in the boxes' face planes (0 * inf = NaN in the slab
    /// test) and directions with -0 components still find the boxes they touch.
    #[test]
    fn rays_in_face_planes_and_signed_zero_directions_are_not_culled() {
        let boxes = grid_boxes(1000);
        let bvh = WideBvh::build(&boxes);
        for d in [Vec3::Z, -Vec3::Z, Vec3::new(-0.0, 0.0, 1.0), Vec3::new(0.0, -0.0, -1.0)] {
            for (x, y) in [(3.0, 4.25), (3.5, 4.25), (3.25, 4.0), (3.0, 4.0), (3.5, 4.5)] {
                let o = Vec3::new(x, y, if d.z > 0.0 { -5.0 } else { 20.0 });
                let ray = Ray::new(o, d);
                let mut hits = 0;
                let mut best = None::<f32>;
                bvh.intersect(&ray, f32::INFINITY, |leaf, t_max| {
                    hits += 1;
                    let r = bvh.leaves()[leaf as usize];
                    let inv = Vec3::ONE / ray.d;
                    let t = (r.first..r.first + r.count)
                        .filter_map(|s| boxes[bvh.order()[s as usize] as usize].hit(o, inv, t_max))
                        .min_by(f32::total_cmp)?;
                    best = Some(t);
                    Some(t)
                });
                let near = if d.z > 0.0 { 5.0 } else { 20.0 - 9.5 };
                assert_eq!(best, Some(near), "o {o:?} d {d:?} ({hits} leaves)");
                assert!(bvh.any_hit(&ray, f32::INFINITY, |_| true), "o {o:?} d {d:?}");
            }
        }
    }

    #[test]
    fn no_boxes_and_one_box() {
        let ray = Ray::new(Vec3::new(0.25, 0.25, -5.0), Vec3::Z);
        let empty = WideBvh::build(&[]);
        assert!(!empty.any_hit(&ray, 10.0, |_| true));
        let one = WideBvh::build(&grid_boxes(1));
        assert!(one.any_hit(&ray, 10.0, |_| true));
        assert_eq!(one.leaves().len(), 1);
    }
}
