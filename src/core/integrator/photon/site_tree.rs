//! A static kd-tree over points that each reach a distance of their own (a cached
//! estimate's disc), for the one query a cache lookup makes: the nearest point whose reach
//! covers a position and that a predicate accepts. The points are reordered so that every
//! subtree is a contiguous range with its splitting point in the middle (no node records,
//! no pointers), each range knows the longest reach in it, and a query walks it with a
//! small stack, skipping ranges that cannot reach the position. It replaced kiddo's
//! `nearest_n(1..4).within(max_radius)`: next to a caustic, thousands of sites lie within
//! the maximum radius and none reaches, and that query looked at every one.

use glam::Vec3;

/// Ranges at most this long are scanned instead of split.
const LEAF: usize = 16;

/// One point in kd-tree order, with what the range whose middle it is needs (for ranges
/// longer than a leaf): one cache line per visit.
#[derive(Clone, Copy)]
struct Entry {
    p: Vec3,
    /// Squared reach of the point.
    reach2: f32,
    /// The range's bounding box.
    lo: Vec3,
    /// The caller's index of the point.
    index: u32,
    hi: Vec3,
    /// The longest squared reach in the range.
    range_reach2: f32,
    /// The range's splitting axis.
    axis: u8,
}

#[derive(Default)]
pub struct SiteTree {
    entries: Vec<Entry>,
}

impl SiteTree {
    /// A tree over `points`, point i reaching squared distance `reach2[i]`.
    pub fn new(points: &[Vec3], reach2: &[f32]) -> SiteTree {
        let mut entries: Vec<Entry> = points
            .iter()
            .zip(reach2)
            .enumerate()
            .map(|(i, (&p, &r2))| Entry {
                p,
                reach2: r2,
                lo: p,
                index: i as u32,
                hi: p,
                range_reach2: r2,
                axis: 0,
            })
            .collect();
        build(&mut entries);
        SiteTree { entries }
    }

    /// The caller's index of the nearest point to `p` that reaches it and that
    /// `accept(index)` takes, if any. `accept` is asked only about points nearer than any
    /// taken so far.
    pub fn nearest(&self, p: Vec3, mut accept: impl FnMut(u32) -> bool) -> Option<u32> {
        let mut best = (f32::INFINITY, None);
        let mut stack = [(0u32, 0u32, 0.0f32); 64];
        let mut top = 1;
        stack[0] = (0, self.entries.len() as u32, 0.0);
        while top > 0 {
            top -= 1;
            let (lo, hi, plane_d2) = stack[top];
            let (lo, hi) = (lo as usize, hi as usize);
            if plane_d2 > best.0 {
                continue;
            }
            if hi - lo <= LEAF {
                for e in &self.entries[lo..hi] {
                    consider(e, p, &mut accept, &mut best);
                }
                continue;
            }
            let mid = lo + (hi - lo) / 2;
            let e = &self.entries[mid];
            // No point of the range is nearer than its box, nor reaches further than its
            // longest reach.
            let box_d2 = (e.lo - p).max(p - e.hi).max(Vec3::ZERO).length_squared();
            if box_d2 > best.0 || box_d2 > e.range_reach2 {
                continue;
            }
            consider(e, p, &mut accept, &mut best);
            let axis = e.axis as usize;
            let diff = p[axis] - e.p[axis];
            let (near, far) =
                if diff < 0.0 { ((lo, mid), (mid + 1, hi)) } else { ((mid + 1, hi), (lo, mid)) };
            // The far side first on the stack, so the near side is searched first.
            if far.0 < far.1 && top < stack.len() {
                stack[top] = (far.0 as u32, far.1 as u32, diff * diff);
                top += 1;
            }
            if near.0 < near.1 && top < stack.len() {
                stack[top] = (near.0 as u32, near.1 as u32, 0.0);
                top += 1;
            }
        }
        best.1
    }
}

#[inline]
fn consider(
    e: &Entry,
    p: Vec3,
    accept: &mut impl FnMut(u32) -> bool,
    best: &mut (f32, Option<u32>),
) {
    let d2 = (e.p - p).length_squared();
    if d2 < best.0 && d2 <= e.reach2 && accept(e.index) {
        *best = (d2, Some(e.index));
    }
}

/// Orders `entries` so that each range's middle splits it along its widest axis,
/// recursively, recording the range at its middle entry. Ranges halve whatever the
/// coordinates, so the depth is log2(n / LEAF) even for equal points.
fn build(entries: &mut [Entry]) {
    if entries.len() <= LEAF {
        return;
    }
    let mid = entries.len() / 2;
    let (lo, hi, reach2) =
        entries.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY, 0.0f32), |(lo, hi, r2), e| {
            (lo.min(e.p), hi.max(e.p), r2.max(e.reach2))
        });
    let extent = hi - lo;
    let axis = if extent.x >= extent.y && extent.x >= extent.z {
        0
    } else if extent.y >= extent.z {
        1
    } else {
        2
    };
    entries.select_nth_unstable_by(mid, |a, b| a.p[axis].total_cmp(&b.p[axis]));
    let e = &mut entries[mid];
    (e.lo, e.hi, e.range_reach2, e.axis) = (lo, hi, reach2, axis as u8);
    let (left, right) = entries.split_at_mut(mid);
    build(left);
    build(&mut right[1..]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;

    /// Against a brute-force scan: the nearest accepted point that reaches the query, or
    /// none; with reaches from very short to longer than the scene, and many equal points.
    #[test]
    fn nearest_reaching_accepted_point_matches_brute_force() {
        let mut rng = Pcg32::new(3, 7);
        let mut points: Vec<Vec3> = (0..5000)
            .map(|_| Vec3::new(rng.next_f32(), rng.next_f32() * 0.1, rng.next_f32()))
            .collect();
        points.extend(std::iter::repeat_n(Vec3::splat(0.5), 300));
        let reach2: Vec<f32> =
            (0..points.len()).map(|_| 10f32.powf(-6.0 + 4.0 * rng.next_f32())).collect();
        let tree = SiteTree::new(&points, &reach2);
        let accept = |i: u32| !i.is_multiple_of(3);
        let mut found = 0;
        for _ in 0..3000 {
            let p = Vec3::new(rng.next_f32(), rng.next_f32() * 0.1, rng.next_f32()) * 1.2
                - Vec3::splat(0.1);
            let want = (0..points.len())
                .filter(|&i| accept(i as u32) && (points[i] - p).length_squared() <= reach2[i])
                .min_by(|&a, &b| {
                    (points[a] - p).length_squared().total_cmp(&(points[b] - p).length_squared())
                })
                .map(|i| i as u32);
            let got = tree.nearest(p, accept);
            let d2 = |i: Option<u32>| i.map(|i| (points[i as usize] - p).length_squared());
            assert_eq!(d2(got), d2(want), "at {p}");
            found += usize::from(got.is_some());
        }
        assert!(found > 300 && found < 2900, "{found} of 3000 lookups found a point");
        assert_eq!(SiteTree::new(&[], &[]).nearest(Vec3::ZERO, |_| true), None);
    }
}
