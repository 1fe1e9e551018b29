//! Sites that each reach a distance of their own (a cached estimate's disc), indexed for the
//! one query a cache lookup makes: the nearest site whose reach covers a position and that a
//! predicate accepts. The sites are balls in a [`BallGrid`] (one hashed grid per octave of
//! reach), so a query reads one bucket per occupied octave, and the predicate (a shadow ray,
//! for the caustic cache) is asked nearest first, usually once. It replaced a kd-tree whose
//! ranges carried their longest reach: that walk asked the predicate of every point nearer
//! than the best so far, in tree order (the caustic's visibility rays were 6.5% of the
//! default scene's photon preview, 2.5% now).

use crate::core::integrator::hash_grid::BallGrid;
use glam::Vec3;

#[derive(Default)]
pub struct SiteGrid {
    grid: BallGrid,
}

/// Candidates a query sorts on the stack; more go to the heap.
const ON_STACK: usize = 64;

impl SiteGrid {
    /// An index over `points`, point i reaching squared distance `reach2[i]`.
    pub fn new(points: &[Vec3], reach2: &[f32]) -> SiteGrid {
        let reach: Vec<f32> = reach2.iter().map(|r2| r2.sqrt()).collect();
        SiteGrid { grid: BallGrid::build(points, &reach) }
    }

    /// The caller's index of the nearest point to `p` that reaches it and that
    /// `accept(index)` takes, if any. `accept` is asked in order of distance, nearest first,
    /// and only until it takes one.
    pub fn nearest(&self, p: Vec3, mut accept: impl FnMut(u32) -> bool) -> Option<u32> {
        let mut stack = [(0.0f32, 0u32); ON_STACK];
        let mut heap = Vec::new();
        let mut n = 0;
        self.grid.for_each_containing(p, |i, d2| {
            let c = (d2, i as u32);
            if n < ON_STACK {
                stack[n] = c;
            } else {
                heap.push(c);
            }
            n += 1;
        });
        let candidates: &mut [(f32, u32)] = if n <= ON_STACK {
            &mut stack[..n]
        } else {
            heap.extend_from_slice(&stack);
            &mut heap
        };
        // Selection, nearest first: the first candidate is almost always taken.
        for k in 0..candidates.len() {
            let mut best = k;
            for j in k + 1..candidates.len() {
                if candidates[j].0 < candidates[best].0 {
                    best = j;
                }
            }
            candidates.swap(k, best);
            if accept(candidates[k].1) {
                return Some(candidates[k].1);
            }
        }
        None
    }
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
        let grid = SiteGrid::new(&points, &reach2);
        let accept = |i: u32| !i.is_multiple_of(3);
        let mut found = 0;
        let mut asked = Vec::new();
        for _ in 0..3000 {
            let p = Vec3::new(rng.next_f32(), rng.next_f32() * 0.1, rng.next_f32()) * 1.2
                - Vec3::splat(0.1);
            let want = (0..points.len())
                .filter(|&i| accept(i as u32) && (points[i] - p).length_squared() <= reach2[i])
                .min_by(|&a, &b| {
                    (points[a] - p).length_squared().total_cmp(&(points[b] - p).length_squared())
                })
                .map(|i| i as u32);
            asked.clear();
            let got = grid.nearest(p, |i| {
                asked.push((points[i as usize] - p).length_squared());
                accept(i)
            });
            assert!(asked.is_sorted(), "asked nearest first at {p}");
            let d2 = |i: Option<u32>| i.map(|i| (points[i as usize] - p).length_squared());
            assert_eq!(d2(got), d2(want), "at {p}");
            found += usize::from(got.is_some());
        }
        assert!(found > 300 && found < 2900, "{found} of 3000 lookups found a point");
        assert_eq!(SiteGrid::new(&[], &[]).nearest(Vec3::ZERO, |_| true), None);
    }
}
