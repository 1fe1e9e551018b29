//! Christensen's precomputed irradiance (1999): at every few photons of a map (the final
//! gather's, the caustic map) the irradiance is estimated once, from the k nearest photons
//! on surfaces facing the same way, so a ray that lands on a diffuse surface reads the
//! nearest stored value instead of running a k-nearest estimate of its own.
//!
//! The photons that carry an estimate (the sites) are not counted in any estimate: a
//! lookup reads the nearest site, so a site in a sparse patch of photons serves more
//! lookups, and if its own neighbours made its estimate, that estimate would be low
//! exactly where it is read most (1.4% too dark in a uniform field at k = 64). Sites
//! chosen at random and estimates from the other photons (their power scaled up to make
//! up for the sites) are independent, and the lookup is unbiased.

use super::kernel::Kernel;
use super::map::{Photon, PhotonMap, sort_by_morton_code};
use super::site_grid::SiteGrid;
use crate::core::color::luminance;
use glam::Vec3;
use rayon::prelude::*;
use std::f32::consts::PI;
use std::ops::RangeInclusive;

/// One photon in this many carries a precomputed irradiance (Christensen used four). At
/// eight, reaching one radius, a uniform field had points no site reached (a site's disc holds
/// k photons and sites are sqrt(STRIDE / density) apart).
pub const STRIDE: usize = 4;

/// How far a caustic site serves lookups, in radii of its estimate's disc (k photons, while
/// sites are about sqrt(STRIDE / density) apart: at 0.75 a point of a uniform field finds
/// no site in about 1e-4 of lookups, at 0.6 in 3e-3, at 0.5 in 2%, and reads no caustic
/// then). Further, a caustic spreads past its edge and brightens. On
/// scenes/quadric_ring.toml against Mitsuba twins of 8192 spp, the image mean over the
/// reference's at 150 spp was 1.0071 at 1.0 (relMSE 0.0067), 1.0033 at 0.75 (0.0035) and
/// 0.9981 at 0.5 (0.0015, darker from its misses); 21% too bright with no limit and no
/// visibility test. Once gather rays took direct light by shadow rays (which had darkened
/// the ring by about as much), 0.75 read 1.0025-1.0041 over six seeds at 15 s; 0.6 reads
/// 1.0000-1.0003 (three seeds, raw relMSE 0.0049 against 0.0062), and the box 0.9999
/// against 1.0002 (relMSE 0.00449 against 0.00472, 20 s).
pub const CAUSTIC_REACH: f32 = 0.6;

/// How far a site of the final gather's cache serves lookups: indirect light has no sharp
/// edges to spread, and a lookup no site reaches falls back to a k-nearest estimate, which
/// costs as much as a hundred lookups (on the default scene's preview, 17% of the samples
/// at 0.75).
pub const GATHER_REACH: f32 = 1.0;

/// Splits photons into the cache's sites (every `STRIDE`-th) and the photons that estimate
/// irradiance there (the others, their power scaled by STRIDE / (STRIDE - 1) so that they
/// carry all the flux, in a map built with [`estimator_map`]). The photons must be in the
/// order they were traced, so that which become sites has nothing to do with where they are.
pub fn split_sites(photons: Vec<Photon>) -> (Vec<Photon>, Vec<Photon>) {
    let scale = STRIDE as f32 / (STRIDE - 1) as f32;
    let mut sites = Vec::with_capacity(photons.len() / STRIDE + 1);
    let mut estimators = Vec::with_capacity(photons.len());
    for (i, mut ph) in photons.into_iter().enumerate() {
        if i % STRIDE == 0 {
            sites.push(ph);
        } else {
            ph.power *= scale;
            estimators.push(ph);
        }
    }
    (sites, estimators)
}

/// The map of the photons `split_sites` left for the estimates, in Morton order (the
/// precompute queries it in that order), each counting for the sites taken out.
pub fn estimator_map(estimators: Vec<Photon>) -> PhotonMap {
    let mut map = PhotonMap::new_spatially_sorted(estimators);
    map.stands_for = STRIDE as f32 / (STRIDE - 1) as f32;
    map
}

/// Photons whose surface normal is further than this (cosine) from the estimate's normal
/// belong to another surface (a corner, the far side of a thin wall) and are left out; the
/// nearest of them marks where the estimate's own surface ends. At 0.9 (25 degrees) the
/// curved parts of a mesh lost photons of their own surface and the diffuse dragon's mean was
/// 0.7% low; with no limit it was 0.5% high (light from the walls at corners); at 0.5 with the
/// whole disc's area counted, 0.45% low (three seeds at 15 s against Mitsuba twins).
const SAME_SURFACE_COS: f32 = 0.5;

/// What a lookup reads: the irradiance and the mean direction it arrived from (weighted by
/// the photons' power; the surface normal where none arrived).
#[derive(Clone, Copy, Debug)]
pub struct Irradiance {
    pub value: Vec3,
    pub direction: Vec3,
}

#[derive(Clone, Copy, Debug)]
struct CachedIrradiance {
    position: Vec3,
    normal: Vec3,
    irradiance: Irradiance,
    /// Squared radius of the disc the estimate counted photons in: a lookup further away
    /// than the cache's reach times that does not read it (outside a caustic's sharp edge,
    /// say).
    radius2: f32,
}

#[derive(Default)]
pub struct IrradianceCache {
    points: Vec<CachedIrradiance>,
    /// The most bounces of any photon the estimates counted.
    deepest: u32,
    /// For each site, `deepest` values: the irradiance from the photons of at most 0, 1, ..,
    /// `deepest - 1` bounces (a lookup allowed `deepest` or more reads the whole estimate).
    shallow: Vec<Vec3>,
    /// The sites, each reaching as far as its estimate's disc.
    grid: SiteGrid,
}

impl IrradianceCache {
    /// Estimates the irradiance at every site from the photons of `map` (in parallel, the
    /// sites in Morton order so that neighbouring queries run together); each site serves
    /// lookups `reach` times its disc's radius away.
    pub fn build(
        mut sites: Vec<Photon>,
        map: &PhotonMap,
        k: usize,
        max_radius: f32,
        kernel: Kernel,
        reach: f32,
    ) -> IrradianceCache {
        sort_by_morton_code(&mut sites);
        let deepest = map.photons.iter().map(|p| u32::from(p.bounces)).max().unwrap_or(0);
        let levels = deepest as usize;
        let parts: Vec<(Vec<CachedIrradiance>, Vec<Vec3>)> = sites
            .par_chunks(SITES_PER_TASK)
            .map(|chunk| {
                let mut scratch = Vec::new();
                let mut by_bounces = vec![Vec3::ZERO; levels + 1];
                let mut points = Vec::with_capacity(chunk.len());
                let mut shallow = Vec::with_capacity(chunk.len() * levels);
                for site in chunk {
                    let (irradiance, radius2) = irradiance(
                        map,
                        site.position,
                        site.normal,
                        (k, max_radius, kernel),
                        &mut scratch,
                        &mut by_bounces,
                    );
                    let mut below = Vec3::ZERO;
                    for &e in &by_bounces[..levels] {
                        below += e;
                        shallow.push(below);
                    }
                    points.push(CachedIrradiance {
                        position: site.position,
                        normal: site.normal,
                        irradiance,
                        radius2,
                    });
                }
                (points, shallow)
            })
            .collect();
        let mut points = Vec::with_capacity(sites.len());
        let mut shallow = Vec::with_capacity(sites.len() * levels);
        for (p, s) in parts {
            points.extend(p);
            shallow.extend(s);
        }
        let positions: Vec<Vec3> = sites.iter().map(|s| s.position).collect();
        let reach2: Vec<f32> = points.iter().map(|c| reach * reach * c.radius2).collect();
        IrradianceCache { grid: SiteGrid::new(&positions, &reach2), points, deepest, shallow }
    }

    pub fn len(&self) -> usize {
        self.points.len()
    }

    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }

    /// The irradiance stored nearest to `p` on a surface facing `n` (unit, on the side the
    /// light is gathered from), within the cache's reach times the radius of that point's own
    /// estimate and that `visible(position, normal)` of the site accepts, from the photons
    /// whose bounce count is in `bounces`; None when there is none.
    pub fn lookup(
        &self,
        p: Vec3,
        n: Vec3,
        bounces: RangeInclusive<u32>,
        mut visible: impl FnMut(Vec3, Vec3) -> bool,
    ) -> Option<Irradiance> {
        let found = self.grid.nearest(p, |i| {
            let c = &self.points[i as usize];
            c.normal.dot(n) >= SAME_SURFACE_COS && visible(c.position, c.normal)
        })? as usize;
        let mut e = self.points[found].irradiance;
        // The irradiance from photons of at most b bounces.
        let up_to = |b: u32| {
            if b < self.deepest {
                self.shallow[found * self.deepest as usize + b as usize]
            } else {
                e.value
            }
        };
        let (lo, hi) = (*bounces.start(), *bounces.end());
        e.value = if lo > hi {
            Vec3::ZERO
        } else if lo == 0 {
            up_to(hi)
        } else {
            (up_to(hi) - up_to(lo - 1)).max(Vec3::ZERO)
        };
        Some(e)
    }
}

/// Sites one parallel task of the precompute estimates.
const SITES_PER_TASK: usize = 256;

/// Irradiance at `p` on a surface facing `n` from the k nearest photons of `map` on
/// surfaces facing the same way (sum of flux times kernel weight over the kernel's area),
/// with the mean direction it came from, and the squared radius of the disc; `by_bounces[b]`
/// is set to the part of the irradiance that photons of `b` bounces brought.
///
/// Where the disc reaches past the edge of its surface (a corner, a crease: photons of
/// another surface in it), only part of it is surface, and counting its whole area made the
/// estimate low there. The edge is taken where the nearest other surface's plane (through its
/// photon, across its normal) meets this one; only the photons on `p`'s side of that plane
/// count, and the kernel's area is scaled by the share of it before that chord.
fn irradiance(
    map: &PhotonMap,
    p: Vec3,
    n: Vec3,
    (k, max_radius, kernel): (usize, f32, Kernel),
    scratch: &mut Vec<(u32, f32)>,
    by_bounces: &mut [Vec3],
) -> (Irradiance, f32) {
    let r2 = map.nearest(p, k, max_radius, scratch);
    let same_surface = |ph: &Photon| ph.normal.dot(n) >= SAME_SURFACE_COS;
    // The nearest edge: the distance, in this surface, to the line where another surface's
    // plane meets it (no nearer than that surface's photon), and that plane.
    let mut edge = (r2, None);
    for &(i, d2) in scratch.iter() {
        let ph = &map.photons[i as usize];
        if !same_surface(ph) {
            let sin2 = 1.0 - ph.normal.dot(n).powi(2);
            let across = ph.normal.dot(p - ph.position);
            let e2 = d2.min(if sin2 > 0.0 { across * across / sin2 } else { d2 });
            if e2 < edge.0 {
                edge = (e2, Some((ph.position, ph.normal, across >= 0.0)));
            }
        }
    }
    // Past the edge this surface ends (a corner), or goes on beyond the other surface (a
    // wall standing on a floor): either way only the photons on this side count.
    let this_side =
        |ph: &Photon| edge.1.is_none_or(|(q, nq, front)| (nq.dot(ph.position - q) >= 0.0) == front);
    by_bounces.fill(Vec3::ZERO);
    let mut direction = Vec3::ZERO;
    for &(i, d2) in scratch.iter() {
        let ph = &map.photons[i as usize];
        if same_surface(ph) && this_side(ph) {
            let flux = ph.power * kernel.weight(d2, r2);
            by_bounces[ph.bounces as usize] += flux;
            direction += ph.incoming * luminance(flux);
        }
    }
    let edge2 = edge.0;
    let share = if edge2 < r2 { kernel.share_before_chord((edge2 / r2).sqrt()) } else { 1.0 };
    let scale = if r2 > 0.0 { 1.0 / (kernel.normalisation() * PI * r2 * share) } else { 0.0 };
    let mut value = Vec3::ZERO;
    for e in by_bounces.iter_mut() {
        *e *= scale;
        value += *e;
    }
    (Irradiance { value, direction: direction.try_normalize().unwrap_or(n) }, r2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;

    fn floor_photon(rng: &mut Pcg32, power: f32) -> Photon {
        Photon {
            position: Vec3::new(rng.next_f32(), 0.0, rng.next_f32()),
            incoming: Vec3::Y,
            power: Vec3::splat(power),
            normal: Vec3::Y,
            bounces: 0,
        }
    }

    fn cache_of(photons: Vec<Photon>, k: usize, kernel: Kernel) -> IrradianceCache {
        let (sites, estimators) = split_sites(photons);
        IrradianceCache::build(sites, &PhotonMap::new(estimators), k, 0.1, kernel, CAUSTIC_REACH)
    }

    /// Photons spread uniformly over the unit square of the floor with total flux 1, plus
    /// as many on a wall at right angles through the middle: the cached irradiance on the
    /// floor is 1 W/m^2 and the wall's photons must not leak into it.
    #[test]
    fn cached_irradiance_is_the_photon_density_and_ignores_other_surfaces() {
        let n = 200_000;
        let mut rng = Pcg32::new(5, 1);
        let (mut photons, mut wall) = (Vec::new(), Vec::new());
        for _ in 0..n {
            photons.push(floor_photon(&mut rng, 1.0 / n as f32));
            let (u, v) = (rng.next_f32(), rng.next_f32());
            wall.push(Photon {
                position: Vec3::new(0.5, u, v),
                incoming: Vec3::X,
                power: Vec3::splat(5.0 / n as f32),
                normal: Vec3::X,
                bounces: 0,
            });
        }
        photons.extend(wall);
        let cache = cache_of(photons, 200, Kernel::Cone);
        assert!(cache.len() >= 2 * n / STRIDE);
        for &(x, z) in &[(0.25f32, 0.5f32), (0.5, 0.5), (0.75, 0.3)] {
            let e = cache
                .lookup(Vec3::new(x, 0.0, z), Vec3::Y, 0..=u32::MAX, |_, _| true)
                .expect("a floor point");
            assert!((e.value.x - 1.0).abs() < 0.15, "floor irradiance {e:?} at ({x}, {z})");
            assert!(e.direction.dot(Vec3::Y) > 0.999, "floor light's direction {e:?}");
        }
        let wall = cache
            .lookup(Vec3::new(0.5, 0.5, 0.5), Vec3::X, 0..=u32::MAX, |_, _| true)
            .expect("a wall point");
        assert!((wall.value.x - 5.0).abs() < 0.75, "wall irradiance {wall:?}");
        assert!(wall.direction.dot(Vec3::X) > 0.999, "wall light's direction {wall:?}");
        assert!(
            cache.lookup(Vec3::new(0.5, 0.5, 0.5), -Vec3::Z, 0..=u32::MAX, |_, _| true).is_none()
        );
    }

    /// Lookups at random points of a uniformly lit floor read 1 W/m^2 on average (the noise
    /// of this mean is about 0.2%). With every photon in the estimates, each site counting
    /// itself, the Gaussian kernel's mean was 0.65% high; with sites left out of their own
    /// estimates only, a simulation of the same field gave 1.4% low (the nearest-site
    /// bias).
    #[test]
    fn lookups_of_a_uniform_field_are_unbiased() {
        let n = 400_000;
        let mut rng = Pcg32::new(9, 2);
        let photons: Vec<Photon> = (0..n).map(|_| floor_photon(&mut rng, 1.0 / n as f32)).collect();
        for kernel in [Kernel::Gaussian, Kernel::Uniform] {
            let cache = cache_of(photons.clone(), 64, kernel);
            let lookups = 200_000;
            let (mut sum, mut misses) = (0.0f64, 0);
            for _ in 0..lookups {
                let p = Vec3::new(0.05 + 0.9 * rng.next_f32(), 0.0, 0.05 + 0.9 * rng.next_f32());
                match cache.lookup(p, Vec3::Y, 0..=u32::MAX, |_, _| true) {
                    Some(e) => sum += e.value.x as f64,
                    None => misses += 1,
                }
            }
            assert!(misses < lookups / 1000, "{misses} of {lookups} lookups found no site");
            let mean = sum / lookups as f64;
            assert!((mean - 1.0).abs() < 0.006, "{}: mean lookup {mean}", kernel.name());
        }
    }

    /// A lookup allowed b bounces reads only the photons of at most b: a uniform field whose
    /// photons bounced 0, 1 and 2 times in turn reads a third of it at b = 0, two thirds at
    /// b = 1 and all of it from b = 2 on.
    #[test]
    fn lookups_count_only_photons_within_their_bounce_budget() {
        let n = 300_000;
        let mut rng = Pcg32::new(3, 7);
        let photons: Vec<Photon> = (0..n)
            .map(|i| Photon { bounces: (i % 3) as u16, ..floor_photon(&mut rng, 1.0 / n as f32) })
            .collect();
        let cache = cache_of(photons, 64, Kernel::Uniform);
        for (budget, want) in [(0, 1.0 / 3.0), (1, 2.0 / 3.0), (2, 1.0), (7, 1.0)] {
            let mut sum = 0.0f64;
            let lookups = 20_000;
            for _ in 0..lookups {
                let p = Vec3::new(0.05 + 0.9 * rng.next_f32(), 0.0, 0.05 + 0.9 * rng.next_f32());
                sum += cache.lookup(p, Vec3::Y, 0..=budget, |_, _| true).map_or(0.0, |e| e.value.x)
                    as f64;
            }
            let mean = sum / lookups as f64;
            assert!((mean - want).abs() < 0.02 * want, "budget {budget}: {mean}, want {want}");
        }
    }

    /// A floor meeting a wall at x = 0, both uniformly lit: floor points within two disc
    /// radii of the corner read the floor's irradiance. Counting the whole disc there, half
    /// of which lies beyond the floor's edge next to the corner, read it about 10% low.
    #[test]
    fn irradiance_next_to_a_corner_is_not_darkened() {
        let n = 200_000;
        let mut rng = Pcg32::new(9, 4);
        // Floor photons first, then the wall's: which become sites must not depend on
        // where they are.
        let (mut photons, mut wall) = (Vec::new(), Vec::new());
        for _ in 0..n {
            photons.push(floor_photon(&mut rng, 1.0 / n as f32));
            let (u, v) = (rng.next_f32(), rng.next_f32());
            wall.push(Photon {
                position: Vec3::new(0.0, u, v),
                incoming: Vec3::X,
                power: Vec3::splat(1.0 / n as f32),
                normal: Vec3::X,
                bounces: 0,
            });
        }
        photons.extend(wall);
        let k = 64;
        let cache = cache_of(photons, k, Kernel::Gaussian);
        // The disc holding k photons of a density of n per unit area.
        let r = (k as f32 / (std::f32::consts::PI * n as f32)).sqrt();
        let (mut sum, mut count) = (0.0, 0);
        for _ in 0..4000 {
            let p = Vec3::new(2.0 * r * rng.next_f32(), 0.0, 0.1 + 0.8 * rng.next_f32());
            if let Some(e) = cache.lookup(p, Vec3::Y, 0..=u32::MAX, |_, _| true) {
                sum += e.value.x;
                count += 1;
            }
        }
        assert!(count > 3900, "{count} of 4000 lookups found a site");
        let mean = sum / count as f32;
        assert!((mean - 1.0).abs() < 0.03, "mean floor irradiance {mean} next to the corner");
    }
}
