//! A hashed uniform grid over points for fixed-radius range queries (SmallVCM's, after
//! Teschner et al. 2003): cells twice the radius wide, so the ball around a query lies in
//! the 2 x 2 x 2 cells nearest to it; cells are hashed into as many buckets as there are
//! points and the points sorted by bucket (a counting sort), so a build is two passes.

use glam::{IVec3, Vec3};

#[derive(Default)]
pub struct HashGrid {
    origin: Vec3,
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
        let origin = points.iter().fold(Vec3::INFINITY, |a, &p| a.min(p));
        let inv_cell = 1.0 / (2.0 * radius);
        let buckets = points.len();
        let mut grid = HashGrid {
            origin,
            inv_cell,
            radius2: radius * radius,
            starts: vec![0; buckets + 1],
            indices: vec![0; points.len()],
        };
        let keys: Vec<u32> = points.iter().map(|&p| grid.bucket(grid.cell_of(p)) as u32).collect();
        for &k in &keys {
            grid.starts[k as usize + 1] += 1;
        }
        for b in 0..buckets {
            grid.starts[b + 1] += grid.starts[b];
        }
        let mut next = grid.starts.clone();
        for (i, &k) in keys.iter().enumerate() {
            grid.indices[next[k as usize] as usize] = i as u32;
            next[k as usize] += 1;
        }
        grid
    }

    fn cell_of(&self, p: Vec3) -> IVec3 {
        ((p - self.origin) * self.inv_cell).floor().as_ivec3()
    }

    fn bucket(&self, c: IVec3) -> usize {
        let h = (c.x as u32).wrapping_mul(73_856_093)
            ^ (c.y as u32).wrapping_mul(19_349_663)
            ^ (c.z as u32).wrapping_mul(83_492_791);
        h as usize % (self.starts.len() - 1)
    }

    /// Calls `visit(i)` once for every point `i` of `points` (the slice the grid was built
    /// over) within the radius of `p`.
    pub fn for_each_within(&self, points: &[Vec3], p: Vec3, mut visit: impl FnMut(usize)) {
        if self.indices.is_empty() {
            return;
        }
        let f = (p - self.origin) * self.inv_cell;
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
                if (points[i as usize] - p).length_squared() <= self.radius2 {
                    visit(i as usize);
                }
            }
        }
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
}
