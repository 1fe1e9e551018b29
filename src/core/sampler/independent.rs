//! The independent sampler: every dimension of every sample an independent uniform number
//! from a PCG32 stream of its own per (pixel, sample index); the position in the pixel is
//! stratified over a 4 x 4 grid. Deterministic per seed, whatever the thread count.

use super::{PixelSampler, Sampler, streams};
use crate::core::math::Pcg32;
use crate::core::math::sampling::{PIXEL_STRATA, stratified_jitter};
use glam::Vec2;

#[derive(Clone, Debug)]
pub struct IndependentSampler {
    seed: u64,
    pixel: u64,
    index: u64,
    rng: Pcg32,
}

impl IndependentSampler {
    /// A sampler for the stream `seed` (the scene's seed mixed with a salt from `streams`).
    pub fn new(seed: u64) -> IndependentSampler {
        IndependentSampler { seed, pixel: 0, index: 0, rng: Pcg32::for_sample(seed, 0, 0) }
    }
}

impl Sampler for IndependentSampler {
    #[inline]
    fn get_1d(&mut self) -> f32 {
        self.rng.next_f32()
    }

    #[inline]
    fn get_2d(&mut self) -> Vec2 {
        self.rng.next_2d()
    }
}

/// A bare stream is a sampler too: the photon passes draw each chunk of photons from one.
impl Sampler for Pcg32 {
    #[inline]
    fn get_1d(&mut self) -> f32 {
        self.next_f32()
    }

    #[inline]
    fn get_2d(&mut self) -> Vec2 {
        self.next_2d()
    }
}

impl PixelSampler for IndependentSampler {
    fn start_pixel_sample(&mut self, pixel: u64, index: u64) {
        self.pixel = pixel;
        self.index = index;
        self.rng = Pcg32::for_sample(self.seed, pixel, index);
    }

    fn get_pixel_2d(&mut self) -> Vec2 {
        let mut order = Pcg32::for_sample(
            self.seed ^ streams::STRATA_ORDER,
            self.pixel,
            self.index / PIXEL_STRATA,
        );
        let u = self.rng.next_2d();
        stratified_jitter(&mut order, self.index, u)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_repeats_and_neighbours_differ() {
        let draw = |pixel, index| {
            let mut s = IndependentSampler::new(7);
            s.start_pixel_sample(pixel, index);
            (s.get_pixel_2d(), s.get_1d(), s.get_2d())
        };
        assert_eq!(draw(3, 5), draw(3, 5));
        assert_ne!(draw(3, 5), draw(4, 5));
        assert_ne!(draw(3, 5), draw(3, 6));
    }

    #[test]
    fn sixteen_samples_cover_the_sixteen_strata() {
        let mut s = IndependentSampler::new(1);
        let mut seen = [false; 16];
        for k in 0..16 {
            s.start_pixel_sample(42, k);
            let p = s.get_pixel_2d();
            assert!((0.0..1.0).contains(&p.x) && (0.0..1.0).contains(&p.y), "{p}");
            seen[((p.y * 4.0) as usize) * 4 + (p.x * 4.0) as usize] = true;
        }
        assert!(seen.iter().all(|&s| s), "{seen:?}");
    }
}
