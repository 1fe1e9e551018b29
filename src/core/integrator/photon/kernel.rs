//! Density-estimation kernels over the gather disk, each normalised to integrate to one
//! over the disk of radius r, so a uniform photon disk of density rho gives back rho. The
//! [`Kernel`] choice itself is part of the scene (`scene::kernel`), re-exported here.

pub use crate::core::scene::kernel::Kernel;

/// Jensen's Gaussian filter constants (Jensen, "Realistic Image Synthesis Using Photon
/// Mapping", 2001; the original project's seed).
pub const GAUSS_ALPHA: f32 = 0.918;
pub const GAUSS_BETA: f32 = 1.953;

/// The weights of the kernels the scene layer names (inherent methods: the enum is this
/// crate's own).
impl Kernel {
    /// Unnormalised weight of a photon at squared distance `d2` in a disk of squared radius
    /// `r2`.
    #[inline]
    pub fn weight(self, d2: f32, r2: f32) -> f32 {
        match self {
            Kernel::Uniform => 1.0,
            Kernel::Cone => (1.0 - (d2 / r2).sqrt()).max(0.0),
            Kernel::Gaussian => {
                GAUSS_ALPHA
                    * (1.0
                        - (1.0 - (-GAUSS_BETA * d2 / (2.0 * r2)).exp())
                            / (1.0 - (-GAUSS_BETA).exp()))
            }
        }
    }

    /// The integral of `weight` over the unit-radius disk divided by pi: dividing the
    /// weighted sum by `normalisation() * pi * r^2` makes the kernel integrate to one.
    pub fn normalisation(self) -> f32 {
        match self {
            Kernel::Uniform => 1.0,
            // integral of (1 - s) 2 pi s ds over [0, 1] = pi / 3
            Kernel::Cone => 1.0 / 3.0,
            // alpha (1 - (1 - (2/beta)(1 - exp(-beta/2))) / (1 - exp(-beta))), in closed form
            Kernel::Gaussian => {
                let b = GAUSS_BETA as f64;
                let inner = 1.0 - (2.0 / b) * (1.0 - (-b / 2.0).exp());
                (GAUSS_ALPHA as f64 * (1.0 - inner / (1.0 - (-b).exp()))) as f32
            }
        }
    }
}

/// Entries of each kernel's table of [`Kernel::share_before_chord`].
const CHORD_TABLE: usize = 64;

impl Kernel {
    /// The share of the kernel's weight over the unit disk that lies on the centre's side of
    /// a chord at distance `t` (0..1) from the centre: 1/2 at 0, 1 at 1 and beyond. A disc
    /// that crosses the edge of its surface (a corner, a crease) covers only that share of
    /// the kernel, so an estimate's normalisation is scaled by it.
    pub fn share_before_chord(self, t: f32) -> f32 {
        static TABLES: std::sync::OnceLock<[[f32; CHORD_TABLE + 1]; 3]> =
            std::sync::OnceLock::new();
        let tables = TABLES.get_or_init(|| Kernel::ALL.map(|k| k.chord_table()));
        let table = &tables[Kernel::ALL.iter().position(|&k| k == self).unwrap_or(0)];
        let x = t.clamp(0.0, 1.0) * CHORD_TABLE as f32;
        let i = (x as usize).min(CHORD_TABLE - 1);
        let f = x - i as f32;
        table[i] * (1.0 - f) + table[i + 1] * f
    }

    /// `share_before_chord` at CHORD_TABLE + 1 even steps of t, integrated in polar
    /// coordinates: at radius s the arc beyond the chord spans 2 acos(t / s).
    fn chord_table(self) -> [f32; CHORD_TABLE + 1] {
        let steps = 4096;
        let ring = |i: usize| {
            let s = (i as f64 + 0.5) / steps as f64;
            (s, self.weight((s * s) as f32, 1.0) as f64 * s / steps as f64)
        };
        let total: f64 = (0..steps).map(|i| 2.0 * std::f64::consts::PI * ring(i).1).sum();
        std::array::from_fn(|j| {
            let t = j as f64 / CHORD_TABLE as f64;
            let beyond: f64 = (0..steps)
                .map(ring)
                .filter(|&(s, _)| s > t)
                .map(|(s, w)| 2.0 * (t / s).acos() * w)
                .sum();
            (1.0 - beyond / total) as f32
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::integrator::photon::map::{Photon, PhotonMap};
    use glam::Vec3;
    use std::f32::consts::PI;

    /// Photons on a square lattice of spacing h (density 1/h^2), each of unit power; the
    /// kernel estimate at the centre with a fixed radius must be that density.
    #[test]
    fn every_kernel_returns_the_density_of_a_uniform_photon_disk() {
        let h = 0.002f32;
        let n = 400i32;
        let mut photons = Vec::new();
        for i in -n..=n {
            for j in -n..=n {
                photons.push(Photon {
                    position: Vec3::new(i as f32 * h + 0.3 * h, 0.0, j as f32 * h + 0.7 * h),
                    incoming: Vec3::Y,
                    power: Vec3::ONE,
                    normal: Vec3::Y,
                    bounces: 0,
                });
            }
        }
        let map = PhotonMap::new(photons);
        let radius = 0.5f32; // 250 lattice spacings
        let mut found = Vec::new();
        let r2 = map.nearest(Vec3::ZERO, 10_000_000, radius, &mut found);
        assert_eq!(r2, radius * radius);
        let density = 1.0 / (h * h);
        for kernel in Kernel::ALL {
            let sum: f32 = found.iter().map(|&(_, d2)| kernel.weight(d2, r2)).sum();
            let estimate = sum / (kernel.normalisation() * PI * r2);
            assert!(
                (estimate / density - 1.0).abs() < 0.005,
                "{}: {estimate} vs {density}",
                kernel.name()
            );
        }
    }

    #[test]
    fn gaussian_normalisation_matches_numeric_integration() {
        let n = 100_000;
        let mut sum = 0.0f64;
        for i in 0..n {
            let s = (i as f64 + 0.5) / n as f64;
            sum += Kernel::Gaussian.weight((s * s) as f32, 1.0) as f64 * 2.0 * s / n as f64;
        }
        assert!((sum as f32 - Kernel::Gaussian.normalisation()).abs() < 1e-5);
        // And it is not 1: dividing by pi r^2 alone, as the original project did, under-counts.
        assert!((Kernel::Gaussian.normalisation() - 0.531).abs() < 0.002);
    }

    /// Photons of a Poisson process of density rho on the unit square: the k-nearest
    /// estimate, averaged over many points away from the edges, is rho, for each kernel and
    /// a small and a large k. Counting the photon on the disc's edge, as the estimate once
    /// did, is 1/(k-1) too bright (6.7% at k = 16, 1.6% at k = 64 for the uniform kernel);
    /// the noise of these means is about 0.2%.
    #[test]
    fn k_nearest_estimates_of_a_poisson_density_are_unbiased() {
        use crate::core::math::Pcg32;
        let n = 400_000;
        let mut rng = Pcg32::new(11, 3);
        let photons: Vec<Photon> = (0..n)
            .map(|_| Photon {
                position: Vec3::new(rng.next_f32(), 0.0, rng.next_f32()),
                incoming: Vec3::Y,
                power: Vec3::ONE,
                normal: Vec3::Y,
                bounces: 0,
            })
            .collect();
        let map = PhotonMap::new(photons);
        let rho = n as f32;
        let mut found = Vec::new();
        for kernel in Kernel::ALL {
            for k in [16usize, 64] {
                let queries = 25_000;
                let mut sum = 0.0f64;
                for _ in 0..queries {
                    let p =
                        Vec3::new(0.05 + 0.9 * rng.next_f32(), 0.0, 0.05 + 0.9 * rng.next_f32());
                    let r2 = map.nearest(p, k, 0.5, &mut found);
                    assert_eq!(found.len(), k);
                    assert!(found.iter().all(|&(_, d2)| d2 <= r2));
                    let w: f32 = found.iter().map(|&(_, d2)| kernel.weight(d2, r2)).sum();
                    sum += (w / (kernel.normalisation() * PI * r2)) as f64;
                }
                let ratio = sum / queries as f64 / rho as f64;
                assert!(
                    (ratio - 1.0).abs() < 0.006,
                    "{} k = {k}: mean estimate / density = {ratio}",
                    kernel.name()
                );
            }
        }
    }

    /// Against a brute-force count on a fine grid over the unit disk.
    #[test]
    fn share_before_chord_matches_a_grid_count() {
        let n = 800;
        for kernel in Kernel::ALL {
            for t in [0.0f32, 0.3, 0.71, 0.95, 1.0] {
                let (mut before, mut all) = (0.0f64, 0.0f64);
                for i in 0..n {
                    for j in 0..n {
                        let x = -1.0 + 2.0 * (i as f32 + 0.5) / n as f32;
                        let y = -1.0 + 2.0 * (j as f32 + 0.5) / n as f32;
                        let d2 = x * x + y * y;
                        if d2 <= 1.0 {
                            let w = kernel.weight(d2, 1.0) as f64;
                            all += w;
                            if x <= t {
                                before += w;
                            }
                        }
                    }
                }
                let want = (before / all) as f32;
                let got = kernel.share_before_chord(t);
                assert!((got - want).abs() < 2e-3, "{} at {t}: {got} vs {want}", kernel.name());
            }
            assert!((kernel.share_before_chord(0.0) - 0.5).abs() < 1e-3);
        }
    }
}
