//! Hashed uniform grids (Teschner et al. 2003) for the two range searches of the
//! progressive integrators, with cells hashed into as many buckets as there are items and
//! the items sorted by bucket (a counting sort), so a build is two passes and no tree:
//! - [`HashGrid`] over points, for the points within a fixed radius of a query (VCM's
//!   merging, SmallVCM's grid; the sparse queries of the final gather's photon map): cells
//!   twice the radius wide, so the ball around a query lies in the 2 x 2 x 2 cells nearest
//!   to it;
//! - [`BallGrid`] over balls of their own radii, for the balls that contain a point (SPPM's
//!   visible points, which photons splat into, as in pbrt-v4; the sites of the photon
//!   integrator's irradiance caches): per octave of radius, cells as wide as the octave's
//!   largest diameter, so a ball overlaps at most 2 x 2 x 2 of them. Buckets hold the balls
//!   themselves (centre, squared radius, index), so a scan reads one stream of memory.

use glam::{IVec3, Vec3};
use std::ops::ControlFlow;

#[derive(Default)]
pub struct HashGrid {
    inv_cell: f32,
    radius2: f32,
    /// Bucket b holds `indices[starts[b]..starts[b + 1]]`.
    starts: Vec<u32>,
    indices: Vec<u32>,
}

impl HashGrid {
    /// A grid over `points` for queries of `radius`.
    pub fn build(points: &[Vec3], radius: f32) -> HashGrid {
        if points.is_empty() || radius.is_nan() || radius <= 0.0 {
            return HashGrid::default();
        }
        let inv_cell = 1.0 / (2.0 * radius);
        let buckets = points.len();
        let mut grid = HashGrid {
            inv_cell,
            radius2: radius * radius,
            starts: Vec::new(),
            indices: Vec::new(),
        };
        let pairs: Vec<(u32, u32)> = points
            .iter()
            .enumerate()
            .map(|(i, &p)| (hash_cell(grid.cell_of(p), buckets) as u32, i as u32))
            .collect();
        (grid.starts, grid.indices) = counting_sort(&pairs, buckets);
        grid
    }

    fn cell_of(&self, p: Vec3) -> IVec3 {
        cell_of(p, self.inv_cell)
    }

    fn bucket(&self, c: IVec3) -> usize {
        hash_cell(c, self.starts.len() - 1)
    }

    /// Calls `visit(i)` once for every point `i` of `points` (the slice the grid was built
    /// over) within the radius of `p`.
    pub fn for_each_within(&self, points: &[Vec3], p: Vec3, mut visit: impl FnMut(usize)) {
        let _ = self.try_for_each_within(points, p, |i, _| {
            visit(i);
            ControlFlow::Continue(())
        });
    }

    /// Like `for_each_within`, with each point's squared distance, until `visit` breaks
    /// (then returns `Break`).
    pub fn try_for_each_within(
        &self,
        points: &[Vec3],
        p: Vec3,
        mut visit: impl FnMut(usize, f32) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        if self.indices.is_empty() {
            return ControlFlow::Continue(());
        }
        let f = in_cells(p, self.inv_cell);
        let c = f.floor();
        let frac = f - c;
        let c = c.as_ivec3();
        // The neighbour on the side of the cell the query is nearer to, on each axis.
        let step = IVec3::new(
            if frac.x < 0.5 { -1 } else { 1 },
            if frac.y < 0.5 { -1 } else { 1 },
            if frac.z < 0.5 { -1 } else { 1 },
        );
        let mut seen = [usize::MAX; 8];
        for (k, slot) in (0..8).zip(0..) {
            let cell = c + IVec3::new(k & 1, (k >> 1) & 1, (k >> 2) & 1) * step;
            let b = self.bucket(cell);
            // Two cells may hash to one bucket: visit it once.
            if seen[..slot].contains(&b) {
                continue;
            }
            seen[slot] = b;
            for &i in &self.indices[self.starts[b] as usize..self.starts[b + 1] as usize] {
                let d2 = (points[i as usize] - p).length_squared();
                if d2 <= self.radius2 {
                    visit(i as usize, d2)?;
                }
            }
        }
        ControlFlow::Continue(())
    }
}

/// `p` in units of a grid's cells (`1 / inv_cell` wide), whose cell boundaries lie half a
/// cell off the world's origin. The origin is the world's, not a corner of the points' box:
/// photons and sites land far out on infinite planes (3e7 m out on
/// scenes/frosted_caustic.toml), and measured from such a corner, a position near the scene
/// rounded to a multiple of 2 m, so that every point within a metre of it fell in one cell
/// (a final-gather lookup there scanned 320 sites to find 9). The half cell keeps walls at
/// round coordinates (a box's x = -1 in cells of 0.2) inside cells rather than on their
/// boundaries, where their balls would fill two cells each (box_glass_mirror's lookups took
/// 29% of a photon render so, 24-27% with the half cell).
fn in_cells(p: Vec3, inv_cell: f32) -> Vec3 {
    p * inv_cell + Vec3::splat(0.5)
}

/// The cell of a grid with cells `1 / inv_cell` wide that holds `p` (see [`in_cells`]).
pub fn cell_of(p: Vec3, inv_cell: f32) -> IVec3 {
    in_cells(p, inv_cell).floor().as_ivec3()
}

/// The bucket of cell `c` among `buckets`.
fn hash_cell(c: IVec3, buckets: usize) -> usize {
    let h = (c.x as u32).wrapping_mul(73_856_093)
        ^ (c.y as u32).wrapping_mul(19_349_663)
        ^ (c.z as u32).wrapping_mul(83_492_791);
    h as usize % buckets
}

/// Sorts `(bucket, item)` pairs into bucket starts and items (a counting sort).
fn counting_sort(pairs: &[(u32, u32)], buckets: usize) -> (Vec<u32>, Vec<u32>) {
    let mut starts = vec![0u32; buckets + 1];
    for &(b, _) in pairs {
        starts[b as usize + 1] += 1;
    }
    for b in 0..buckets {
        starts[b + 1] += starts[b];
    }
    let mut next = starts.clone();
    let mut items = vec![0u32; pairs.len()];
    for &(b, i) in pairs {
        items[next[b as usize] as usize] = i;
        next[b as usize] += 1;
    }
    (starts, items)
}

/// A grid over balls (centres and radii) for the balls that contain a point: one level per
/// octave of radius, each with cells as wide as its largest diameter, so that a few large
/// balls (visible points far away, or seen through glass) do not make the cells of the small
/// ones huge. On scenes/glass_dragon.toml one level took SPPM from 268 to 26 iterations in
/// 30 s.
#[derive(Default)]
pub struct BallGrid {
    levels: Vec<BallLevel>,
}

/// The balls of one octave of radius.
#[derive(Default)]
struct BallLevel {
    /// The box around the level's balls: a point outside it, a photon far from every
    /// visible point, costs no hash.
    lower: Vec3,
    upper: Vec3,
    inv_cell: f32,
    /// Bucket b holds `balls[starts[b]..starts[b + 1]]`, each ball at most once.
    starts: Vec<u32>,
    /// The balls themselves, not indices: a bucket is scanned as one stream of memory.
    balls: Vec<Ball>,
}

/// A ball as a bucket stores it.
#[derive(Clone, Copy, Default)]
struct Ball {
    center: Vec3,
    radius2: f32,
    /// The caller's index of the ball.
    index: u32,
}

/// Octaves of radius kept apart; smaller balls share the last level.
const BALL_LEVELS: usize = 12;

impl BallGrid {
    /// A grid over the balls of `centers` and `radii` (those of radius 0 or less, or not
    /// finite, are left out).
    pub fn build(centers: &[Vec3], radii: &[f32]) -> BallGrid {
        let valid = |r: f32| r > 0.0 && r.is_finite();
        let max_r = radii.iter().copied().filter(|&r| valid(r)).fold(0.0f32, f32::max);
        if max_r <= 0.0 {
            return BallGrid::default();
        }
        let mut members: Vec<Vec<u32>> = vec![Vec::new(); BALL_LEVELS];
        for (i, &r) in radii.iter().enumerate().take(centers.len()) {
            if valid(r) {
                let octave = (max_r / r).log2().floor().max(0.0) as usize;
                members[octave.min(BALL_LEVELS - 1)].push(i as u32);
            }
        }
        let levels = members
            .iter()
            .filter(|m| !m.is_empty())
            .map(|m| BallLevel::build(centers, radii, m))
            .collect();
        BallGrid { levels }
    }

    /// Calls `visit(i, d2)` once for every ball `i` (of the slices the grid was built over)
    /// that contains `p`, `d2` the squared distance from its centre.
    pub fn for_each_containing(&self, p: Vec3, mut visit: impl FnMut(usize, f32)) {
        for level in &self.levels {
            if p.cmplt(level.lower).any() || p.cmpgt(level.upper).any() {
                continue;
            }
            let b = hash_cell(level.cell_of(p), level.starts.len() - 1);
            for ball in &level.balls[level.starts[b] as usize..level.starts[b + 1] as usize] {
                let d2 = (ball.center - p).length_squared();
                if d2 <= ball.radius2 {
                    visit(ball.index as usize, d2);
                }
            }
        }
    }
}

#[cfg(test)]
impl BallGrid {
    /// How many balls a query at `p` reads (those of its buckets), for the tests.
    fn scanned_at(&self, p: Vec3) -> usize {
        self.levels
            .iter()
            .filter(|l| !(p.cmplt(l.lower).any() || p.cmpgt(l.upper).any()))
            .map(|l| {
                let b = hash_cell(l.cell_of(p), l.starts.len() - 1);
                (l.starts[b + 1] - l.starts[b]) as usize
            })
            .sum()
    }
}

impl BallLevel {
    fn build(centers: &[Vec3], radii: &[f32], members: &[u32]) -> BallLevel {
        let max_r = members.iter().map(|&i| radii[i as usize]).fold(0.0f32, f32::max);
        let lower = members.iter().fold(Vec3::INFINITY, |a, &i| {
            a.min(centers[i as usize] - Vec3::splat(radii[i as usize]))
        });
        let upper = members.iter().fold(Vec3::NEG_INFINITY, |a, &i| {
            a.max(centers[i as usize] + Vec3::splat(radii[i as usize]))
        });
        let mut level =
            BallLevel { lower, upper, inv_cell: 1.0 / (2.0 * max_r), ..Default::default() };
        let buckets = members.len();
        let mut pairs = Vec::with_capacity(2 * members.len());
        let mut seen = Vec::with_capacity(27);
        for &i in members {
            let (c, r) = (centers[i as usize], radii[i as usize]);
            let (lo, hi) = (level.cell_of(c - Vec3::splat(r)), level.cell_of(c + Vec3::splat(r)));
            // Two cells per axis, or three where the ball is tiny beside its distance from
            // the world's origin and rounding widens it (a visible point far away through
            // glass, late in a long SPPM render).
            seen.clear();
            for z in lo.z..=hi.z {
                for y in lo.y..=hi.y {
                    for x in lo.x..=hi.x {
                        let b = hash_cell(IVec3::new(x, y, z), buckets);
                        // Two cells may hash to one bucket: the ball goes in once.
                        if !seen.contains(&b) {
                            seen.push(b);
                            pairs.push((b as u32, i));
                        }
                    }
                }
            }
        }
        let indices;
        (level.starts, indices) = counting_sort(&pairs, buckets);
        level.balls = indices
            .into_iter()
            .map(|i| {
                let r = radii[i as usize];
                Ball { center: centers[i as usize], radius2: r * r, index: i }
            })
            .collect();
        level
    }

    fn cell_of(&self, p: Vec3) -> IVec3 {
        cell_of(p, self.inv_cell)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;

    /// Every query finds exactly the points a brute-force scan finds, each once.
    #[test]
    fn range_queries_match_brute_force() {
        let mut rng = Pcg32::new(4, 4);
        let mut v = || Vec3::new(rng.next_f32(), rng.next_f32() * 0.2, rng.next_f32()) * 3.0 - 1.0;
        let points: Vec<Vec3> = (0..5000).map(|_| v()).collect();
        let queries: Vec<Vec3> = (0..500).map(|_| v()).collect();
        for radius in [0.01f32, 0.07, 0.4] {
            let grid = HashGrid::build(&points, radius);
            for &q in &queries {
                let mut found = Vec::new();
                grid.for_each_within(&points, q, |i| found.push(i));
                found.sort_unstable();
                let want: Vec<usize> = (0..points.len())
                    .filter(|&i| (points[i] - q).length_squared() <= radius * radius)
                    .collect();
                assert_eq!(found, want, "radius {radius} at {q}");
            }
        }
    }

    /// Every point finds exactly the balls a brute-force scan finds, each once, with radii
    /// a hundredfold apart.
    #[test]
    fn ball_queries_match_brute_force() {
        let mut rng = Pcg32::new(8, 2);
        let mut v = || Vec3::new(rng.next_f32(), rng.next_f32() * 0.3, rng.next_f32()) * 2.0;
        let centers: Vec<Vec3> = (0..3000).map(|_| v()).collect();
        let points: Vec<Vec3> = (0..2000).map(|_| v()).collect();
        let mut r = Pcg32::new(1, 9);
        let radii: Vec<f32> = (0..3000)
            .map(|i| if i % 97 == 0 { 0.0 } else { 0.002 + 0.2 * r.next_f32().powi(3) })
            .collect();
        let grid = BallGrid::build(&centers, &radii);
        for &p in &points {
            let mut found = Vec::new();
            grid.for_each_containing(p, |i, _| found.push(i));
            found.sort_unstable();
            let want: Vec<usize> = (0..centers.len())
                .filter(|&i| {
                    radii[i] > 0.0 && (centers[i] - p).length_squared() <= radii[i] * radii[i]
                })
                .collect();
            assert_eq!(found, want, "at {p}");
        }
    }

    /// Balls a micrometre wide scattered over twenty metres, where rounding widens a ball's
    /// cell range to three cells an axis, still go in (this once overflowed an array of
    /// eight).
    #[test]
    fn tiny_far_balls_are_found() {
        let mut rng = Pcg32::new(3, 3);
        let n = 20_000;
        let centers: Vec<Vec3> = (0..n)
            .map(|_| Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 20.0)
            .collect();
        let radii: Vec<f32> = (0..n).map(|_| 1e-6 * (1.0 + 0.9 * rng.next_f32())).collect();
        let grid = BallGrid::build(&centers, &radii);
        for (i, &c) in centers.iter().enumerate() {
            let mut found = Vec::new();
            grid.for_each_containing(c, |j, _| found.push(j));
            assert!(found.contains(&i), "ball {i} not found at its own centre");
        }
    }

    /// A few balls far out on an infinite plane (3e7 m away, as photons land on
    /// scenes/frosted_caustic.toml's floor) leave the lookups near the scene as cheap as
    /// without them: with the grid's origin at the balls' lower corner, positions near the
    /// scene rounded to 2 m and a lookup read every ball within a metre.
    #[test]
    fn far_balls_leave_near_lookups_cheap() {
        let mut rng = Pcg32::new(6, 1);
        let mut floor = || Vec3::new(rng.next_f32(), 0.0, rng.next_f32());
        let mut centers: Vec<Vec3> = (0..20_000).map(|_| floor()).collect();
        let queries: Vec<Vec3> = (0..1000).map(|_| floor()).collect();
        let near = BallGrid::build(&centers, &vec![0.01; centers.len()]);
        centers.extend([Vec3::new(-3e7, 0.0, 5e6), Vec3::new(2e7, 0.0, -3e7)]);
        let far = BallGrid::build(&centers, &vec![0.01; centers.len()]);
        let mean = |g: &BallGrid| {
            queries.iter().map(|&q| g.scanned_at(q)).sum::<usize>() as f64 / queries.len() as f64
        };
        let (a, b) = (mean(&near), mean(&far));
        assert!(a < 40.0, "{a} balls read a lookup");
        assert!(b < 1.5 * a, "{b} balls read a lookup with far balls, {a} without");
        // And the answers stay exact.
        for &q in &queries[..100] {
            let mut found = Vec::new();
            far.for_each_containing(q, |i, _| found.push(i));
            found.sort_unstable();
            let want: Vec<usize> =
                (0..centers.len()).filter(|&i| (centers[i] - q).length_squared() <= 1e-4).collect();
            assert_eq!(found, want, "at {q}");
        }
    }
}
