//! Christensen's precomputed irradiance (1999): at every few photons of the final-gather
//! map the irradiance is estimated once, from the k nearest photons on surfaces facing the
//! same way, so a final-gather ray that lands on a Lambertian surface reads the nearest
//! stored value (albedo / pi times it) instead of running a k-nearest estimate of its own.

use super::kernel::Kernel;
use super::map::PhotonMap;
use super::map::PhotonTree;
use glam::Vec3;
use kiddo::SquaredEuclidean;
use rayon::prelude::*;
use std::f32::consts::PI;
use std::num::NonZeroUsize;

/// One photon in this many carries a precomputed irradiance (Christensen used four).
pub const STRIDE: usize = 4;

/// Photons whose surface normal is further than this (cosine) from the estimate's normal
/// belong to another surface (a corner, the far side of a thin wall) and are left out.
const SAME_SURFACE_COS: f32 = 0.9;

/// Cached points looked at per lookup, for one whose normal agrees.
const LOOKUP_CANDIDATES: usize = 4;

#[derive(Clone, Copy, Debug)]
struct CachedIrradiance {
    normal: Vec3,
    irradiance: Vec3,
}

#[derive(Default)]
pub struct IrradianceCache {
    points: Vec<CachedIrradiance>,
    tree: Option<PhotonTree>,
    max_radius: f32,
}

impl IrradianceCache {
    /// Estimates the irradiance at every `STRIDE`-th photon of `map` (in parallel).
    pub fn build(map: &PhotonMap, k: usize, max_radius: f32, kernel: Kernel) -> IrradianceCache {
        let chosen: Vec<usize> = (0..map.len()).step_by(STRIDE).collect();
        let points: Vec<CachedIrradiance> = chosen
            .par_iter()
            .map_init(Vec::new, |scratch, &i| {
                let ph = &map.photons[i];
                CachedIrradiance {
                    normal: ph.normal,
                    irradiance: irradiance(
                        map,
                        ph.position,
                        ph.normal,
                        k,
                        max_radius,
                        kernel,
                        scratch,
                    ),
                }
            })
            .collect();
        let positions: Vec<[f32; 3]> =
            chosen.iter().map(|&i| map.photons[i].position.to_array()).collect();
        let tree =
            if positions.is_empty() { None } else { PhotonTree::new_from_slice(&positions).ok() };
        IrradianceCache { points, tree, max_radius }
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The irradiance stored nearest to `p` on a surface facing `n` (unit, on the side the
    /// light is gathered from), within the maximum radius; None when there is none.
    pub fn lookup(&self, p: Vec3, n: Vec3) -> Option<Vec3> {
        let tree = self.tree.as_ref()?;
        let found = tree
            .query(&p.to_array())
            .nearest_n::<SquaredEuclidean<f32>>(NonZeroUsize::new(LOOKUP_CANDIDATES)?)
            .within(self.max_radius * self.max_radius)
            .execute();
        found
            .iter()
            .filter(|r| self.points[r.item as usize].normal.dot(n) >= SAME_SURFACE_COS)
            .min_by(|a, b| a.distance.total_cmp(&b.distance))
            .map(|r| self.points[r.item as usize].irradiance)
    }
}

/// Irradiance at `p` on a surface facing `n` from the k nearest photons of `map` on
/// surfaces facing the same way: sum of flux times kernel weight over the kernel's area.
fn irradiance(
    map: &PhotonMap,
    p: Vec3,
    n: Vec3,
    k: usize,
    max_radius: f32,
    kernel: Kernel,
    scratch: &mut Vec<(u32, f32)>,
) -> Vec3 {
    let r2 = map.nearest(p, k, max_radius, scratch);
    if scratch.is_empty() || r2 <= 0.0 {
        return Vec3::ZERO;
    }
    let mut sum = Vec3::ZERO;
    for &(i, d2) in scratch.iter() {
        let ph = &map.photons[i as usize];
        if ph.normal.dot(n) >= SAME_SURFACE_COS {
            sum += ph.power * kernel.weight(d2, r2);
        }
    }
    sum / (kernel.normalisation() * PI * r2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::integrator::photon::map::Photon;
    use crate::core::math::Pcg32;

    /// Photons spread uniformly over the unit square of the floor with total flux 1, plus
    /// as many on a wall at right angles through the middle: the cached irradiance on the
    /// floor is 1 W/m^2 and the wall's photons must not leak into it.
    #[test]
    fn cached_irradiance_is_the_photon_density_and_ignores_other_surfaces() {
        let n = 200_000;
        let mut rng = Pcg32::new(5, 1);
        let (mut photons, mut wall) = (Vec::new(), Vec::new());
        for _ in 0..n {
            let (u, v) = (rng.next_f32(), rng.next_f32());
            photons.push(Photon {
                position: Vec3::new(u, 0.0, v),
                incoming: Vec3::Y,
                power: Vec3::splat(1.0 / n as f32),
                normal: Vec3::Y,
            });
            let (u, v) = (rng.next_f32(), rng.next_f32());
            wall.push(Photon {
                position: Vec3::new(0.5, u, v),
                incoming: Vec3::X,
                power: Vec3::splat(5.0 / n as f32),
                normal: Vec3::X,
            });
        }
        photons.extend(wall);
        let map = PhotonMap::new(photons);
        let cache = IrradianceCache::build(&map, 200, 0.1, Kernel::Cone);
        assert!(cache.len() >= 2 * n / STRIDE);
        for &(x, z) in &[(0.25f32, 0.5f32), (0.5, 0.5), (0.75, 0.3)] {
            let e = cache.lookup(Vec3::new(x, 0.0, z), Vec3::Y).expect("a floor point");
            assert!((e.x - 1.0).abs() < 0.15, "floor irradiance {e} at ({x}, {z})");
        }
        let wall = cache.lookup(Vec3::new(0.5, 0.5, 0.5), Vec3::X).expect("a wall point");
        assert!((wall.x - 5.0).abs() < 0.75, "wall irradiance {wall}");
        assert!(cache.lookup(Vec3::new(0.5, 0.5, 0.5), -Vec3::Z).is_none());
    }
}
