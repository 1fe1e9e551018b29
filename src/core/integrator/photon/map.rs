//! A photon map: the stored photons and a `kiddo` kd-tree over their positions, built once
//! per photon pass and queried for the k nearest photons within a maximum radius.

use crate::core::integrator::hash_grid::HashGrid;
use glam::Vec3;
use kiddo::SquaredEuclidean;
use rayon::slice::ParallelSliceMut;
use std::num::NonZeroUsize;
use std::ops::ControlFlow;
use std::sync::OnceLock;

/// kiddo's immutable kd-tree with leaves of 8 photons instead of its default 32: measured
/// with `caustic bench photons scenes/caustic_glass.toml` (k = 64), caustic-map estimates
/// 0.18 -> 0.23 M/s and global-map 1.05 -> 1.20 M/s per thread (16: 0.20 / 1.21, 4: 0.21 /
/// 1.18). The irradiance cache and the shadow-photon map use it too.
pub type PhotonTree = kiddo::kd_tree::KdTree<
    f32,
    u32,
    kiddo::Eytzinger,
    kiddo::VecOfArenas<f32, u32, 3, LEAF_PHOTONS>,
    3,
    LEAF_PHOTONS,
>;
const LEAF_PHOTONS: usize = 8;

/// A photon stored on a diffuse surface.
#[derive(Clone, Copy, Debug)]
pub struct Photon {
    pub position: Vec3,
    /// Unit direction the photon came from (pointing away from the surface).
    pub incoming: Vec3,
    /// Flux the photon carries (W), already divided by the number emitted for its map.
    pub power: Vec3,
    /// Geometric normal of the surface it landed on, on the side it arrived from.
    pub normal: Vec3,
    /// How many times it scattered before landing here (0: straight from the light). A
    /// vertex with `s` scattering events of the camera path before it may read only photons
    /// with `bounces <= max_depth - 1 - s`, so that no path is longer than `max_depth`,
    /// as in the path tracer (see [`photon_budget`]).
    pub bounces: u16,
}

/// The most bounces a photon read at a vertex may have had when `scatterings` events of the
/// camera path (or gather ray) precede that vertex: the vertex is one more event, and the
/// whole path may have `max_depth`. None when the vertex has no event left. Without the
/// limit the glass dragon (max_depth 12) was 1.8% brighter than its depth-12 reference
/// (rendered at depth 40, that reference is 3.1% brighter).
pub fn photon_budget(max_depth: u32, scatterings: u32) -> Option<u32> {
    max_depth.checked_sub(scatterings + 1)
}

/// A photon map's positions in a hashed grid built for one maximum radius.
struct SparseGrid {
    grid: HashGrid,
    positions: Vec<Vec3>,
    /// The radius the grid was built for: a query with another goes to the tree.
    radius: f32,
}

pub struct PhotonMap {
    pub photons: Vec<Photon>,
    /// How many photons of the pass each stored one stands for in a count: more than one in
    /// a map that gave some of its photons to an irradiance cache as sites (their power is
    /// already scaled).
    pub stands_for: f32,
    /// Built by `new`, or on the first query for a map made by `new_lazy`.
    tree: OnceLock<Option<PhotonTree>>,
    /// For a map queried mostly where photons are sparse (`with_sparse_grid`): a grid of
    /// the photon positions at the maximum radius, which answers a query with at most
    /// `GRID_SELECT_LIMIT` photons within it without the tree.
    sparse: Option<SparseGrid>,
}

impl PhotonMap {
    /// Builds the tree over the photons as given.
    pub fn new(photons: Vec<Photon>) -> PhotonMap {
        let map = PhotonMap::new_lazy(photons);
        map.tree();
        map
    }

    /// Stores the photons in Morton (Z-curve) order of their positions first, so that a
    /// run of them is a neighbourhood: for the maps an irradiance precompute reads, whose
    /// queries (its sites, sorted the same way) come in spatial order. Measured when the
    /// sites were this map's own photons: cornell's precompute 550 -> 315 ms; the sort costs
    /// 10-20 ms, and gained nothing on maps queried in pixel order.
    pub fn new_spatially_sorted(mut photons: Vec<Photon>) -> PhotonMap {
        sort_by_morton_code(&mut photons);
        PhotonMap::new(photons)
    }

    /// A map whose tree is built only if it is ever queried (a map the current settings do
    /// not read, kept for an edit that may): no sort, no tree until then.
    pub fn new_lazy(photons: Vec<Photon>) -> PhotonMap {
        PhotonMap { photons, stands_for: 1.0, tree: OnceLock::new(), sparse: None }
    }

    /// Adds a grid at `max_radius` for the queries that find few photons: the final
    /// gather's map is queried only where no cached site reaches (and at its rays' ends on
    /// glossy surfaces), and on the default scene
    /// 55% of those queries found no photon and 43% fewer than 16 (k = 64), each a tree
    /// descent before. The global map read without a final gather has it too: on the
    /// default scene the one-sample frame took 0.93x the time the tree alone did.
    pub fn with_sparse_grid(mut self, max_radius: f32) -> PhotonMap {
        let positions: Vec<Vec3> = self.photons.iter().map(|p| p.position).collect();
        let grid = HashGrid::build(&positions, max_radius);
        self.sparse = Some(SparseGrid { grid, positions, radius: max_radius });
        self
    }

    /// Whether the tree has been built.
    pub fn has_tree(&self) -> bool {
        self.tree.get().is_some()
    }

    fn tree(&self) -> Option<&PhotonTree> {
        self.tree
            .get_or_init(|| {
                let points: Vec<[f32; 3]> =
                    self.photons.iter().map(|p| p.position.to_array()).collect();
                if points.is_empty() { None } else { PhotonTree::new_from_slice(&points).ok() }
            })
            .as_ref()
    }

    pub fn len(&self) -> usize {
        self.photons.len()
    }

    pub fn is_empty(&self) -> bool {
        self.photons.is_empty()
    }

    /// Bytes held by the photons (the tree adds about as much again).
    pub fn memory_bytes(&self) -> usize {
        self.photons.len() * std::mem::size_of::<Photon>()
    }

    /// Every photon within `radius` of `p`, unsorted, as (index, squared distance).
    pub fn within(&self, p: Vec3, radius: f32, out: &mut Vec<(u32, f32)>) {
        out.clear();
        let Some(tree) = self.tree() else { return };
        let found = tree
            .query(&p.to_array())
            .within::<SquaredEuclidean<f32>>(radius * radius)
            .unsorted()
            .execute();
        out.extend(found.iter().map(|r| (r.item, r.distance)));
    }

    /// The `k` nearest photons to `p` within `max_radius`, as (index, squared distance), and
    /// the squared radius of the disc they are counted in: the distance of the (k+1)-th
    /// nearest when there is one within `max_radius`, else `max_radius`^2.
    ///
    /// The disc ends at the next photon out, not at the k-th: counting the photon on the edge
    /// of its own disc makes every estimate too large by about one photon in k (for a uniform
    /// density rho, E[k / (pi r_k^2)] = rho k / (k - 1), while E[k / (pi r_(k+1)^2)] = rho).
    pub fn nearest(&self, p: Vec3, k: usize, max_radius: f32, out: &mut Vec<(u32, f32)>) -> f32 {
        out.clear();
        let max_r2 = max_radius * max_radius;
        if k == 0 {
            return max_r2;
        }
        if let Some(sparse) = &self.sparse
            && sparse.radius == max_radius
        {
            // Every photon within the maximum radius, unless there are more than the grid
            // should sort through: then the tree.
            let limit = GRID_SELECT_LIMIT.max(k + 1);
            let flow = sparse.grid.try_for_each_within(&sparse.positions, p, |i, d2| {
                out.push((i as u32, d2));
                if out.len() > limit { ControlFlow::Break(()) } else { ControlFlow::Continue(()) }
            });
            if flow.is_continue() {
                if out.len() <= k {
                    return max_r2; // at most k within the maximum radius: all of them
                }
                return nearest_of(out, k);
            }
            out.clear();
        }
        let Some(tree) = self.tree() else {
            return max_r2;
        };
        let wanted = NonZeroUsize::MIN.saturating_add(k);
        let found = tree
            .query(&p.to_array())
            .nearest_n::<SquaredEuclidean<f32>>(wanted)
            .within(max_r2)
            .unsorted()
            .execute();
        out.extend(found.iter().map(|r| (r.item, r.distance)));
        if out.len() <= k {
            return max_r2;
        }
        nearest_of(out, k)
    }
}

/// Keeps the `k` nearest of `found` (more than `k` photons, with squared distances) and
/// returns the squared distance of the (k+1)-th, which marks the disc's edge.
fn nearest_of(found: &mut Vec<(u32, f32)>, k: usize) -> f32 {
    found.select_nth_unstable_by(k, |a, b| a.1.total_cmp(&b.1));
    let r2 = found[k].1;
    found.truncate(k);
    r2
}

/// The most photons within the maximum radius that a query sorts through from the grid
/// (more go to the tree): a dense caustic's thousands are the tree's.
const GRID_SELECT_LIMIT: usize = 512;

/// Sorts photons along the Z-order curve through their bounding box (21 bits per axis).
pub fn sort_by_morton_code(photons: &mut Vec<Photon>) {
    let (lo, hi) = photons.iter().fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
        (lo.min(p.position), hi.max(p.position))
    });
    let scale =
        Vec3::splat((1u32 << 21) as f32 - 1.0) / (hi - lo).max(Vec3::splat(f32::MIN_POSITIVE));
    let mut keys: Vec<(u64, u32)> = photons
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let q = ((p.position - lo) * scale).as_uvec3();
            let code = spread_bits(q.x) | spread_bits(q.y) << 1 | spread_bits(q.z) << 2;
            (code, i as u32)
        })
        .collect();
    // (code, index) pairs are all distinct: the order does not depend on the sort.
    keys.par_sort_unstable();
    *photons = keys.iter().map(|&(_, i)| photons[i as usize]).collect();
}

/// The low 21 bits of `v` spread to every third bit of a u64.
fn spread_bits(v: u32) -> u64 {
    let mut x = (v & 0x1f_ffff) as u64;
    x = (x | x << 32) & 0x001f_0000_0000_ffff;
    x = (x | x << 16) & 0x001f_0000_ff00_00ff;
    x = (x | x << 8) & 0x100f_00f0_0f00_f00f;
    x = (x | x << 4) & 0x10c3_0c30_c30c_30c3;
    x = (x | x << 2) & 0x1249_2492_4924_9249;
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spread_bits_interleaves() {
        assert_eq!(spread_bits(0b1), 0b1);
        assert_eq!(spread_bits(0b11), 0b1001);
        assert_eq!(spread_bits(0x1f_ffff), 0x1249_2492_4924_9249);
        let code = |x, y, z| spread_bits(x) | spread_bits(y) << 1 | spread_bits(z) << 2;
        assert_eq!(code(1, 0, 0), 1);
        assert_eq!(code(0, 1, 0), 2);
        assert_eq!(code(0, 0, 1), 4);
        assert_eq!(code(2, 0, 0), 8);
    }

    /// A map with the sparse grid answers every query as the tree alone does: in an empty
    /// region, among a few photons (fewer than k, or a few more, which the grid sorts), and
    /// in a dense cluster (more than `GRID_SELECT_LIMIT`: the tree's).
    #[test]
    fn the_sparse_grid_gives_the_trees_nearest_photons() {
        let mut rng = crate::core::math::Pcg32::new(2, 5);
        let photon = |p: Vec3| Photon {
            position: p,
            incoming: Vec3::Y,
            power: Vec3::ONE,
            normal: Vec3::Y,
            bounces: 0,
        };
        let mut photons = Vec::new();
        for i in 0..6000 {
            let (u, v) = (rng.next_f32(), rng.next_f32());
            // A dense cluster near the origin; over 3 x 3 beside it, about k within the
            // maximum radius (67 per unit area); the rest thin over 10 x 10.
            let p = match i % 10 {
                0..5 => Vec3::new(u, 0.0, v) * 0.2,
                5 => Vec3::new(u, 0.0, v) * 3.0 + Vec3::new(12.0, 0.0, 0.0),
                _ => Vec3::new(u, 0.0, v) * 10.0,
            };
            photons.push(photon(p));
        }
        let (k, max_radius) = (16, 0.3);
        let plain = PhotonMap::new(photons.clone());
        let gridded = PhotonMap::new(photons).with_sparse_grid(max_radius);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        let mut counts = [0usize; 3];
        for q in 0..2000 {
            let (u, v) = (rng.next_f32(), rng.next_f32());
            let p = match q % 4 {
                0 => Vec3::new(u, 0.01, v) * 0.3,
                1 => Vec3::new(u, 0.01, v) * 3.0 + Vec3::new(12.0, 0.0, 0.0),
                _ => Vec3::new(u, 0.01, v) * 12.0,
            };
            let ra = plain.nearest(p, k, max_radius, &mut a);
            let rb = gridded.nearest(p, k, max_radius, &mut b);
            a.sort_by_key(|x| x.0);
            b.sort_by_key(|x| x.0);
            assert_eq!((ra, &a), (rb, &b), "at {p}");
            counts[if a.is_empty() {
                0
            } else if a.len() < k {
                1
            } else {
                2
            }] += 1;
        }
        assert!(counts.iter().all(|&c| c > 50), "empty, sparse, dense queries: {counts:?}");
    }
}
