//! The Owen-scrambled Sobol sampler: each decision of a path (a 1D or 2D draw) reads the
//! first one or two dimensions of the Sobol sequence, Owen-scrambled with a hash of its own
//! (seed, pixel, decision number), at an index shuffled by the same hash. This is
//! pbrt-v4's padding (its ZSobol and PaddedSobol samplers also read only Sobol dimensions
//! 0 and 1) with Burley's hash-based scrambling and shuffling ("Practical Hash-based Owen
//! Scrambling", JCGT 2020, with the improved Laine-Karras hash of Vegdahl 2021).
//!
//! What that gives: within a pixel the first 2^k samples of every decision form a
//! (0, k, 2)-net, stratified in every elementary interval of the square, for every k and
//! any sample count (progressive rendering never has to know it in advance); decisions are
//! randomly associated with each other, so no correlation runs along the path; pixels are
//! independent. The scrambling is random, so the estimate stays unbiased. Deterministic per
//! (seed, pixel, index), whatever thread draws it.

use super::{PixelSampler, Sampler};
use glam::Vec2;

/// Direction numbers of Sobol dimension 1 (primitive polynomial x + 1), in the bit order
/// where the sample index's bit j selects `SECOND[j]` and bit 31 of the result is 1/2.
const SECOND: [u32; 32] = {
    let mut v = [0u32; 32];
    v[0] = 1 << 31;
    let mut j = 1;
    while j < 32 {
        v[j] = v[j - 1] ^ (v[j - 1] >> 1);
        j += 1;
    }
    v
};

/// Sobol dimension 1 by bytes of the index, bit-reversed (bit 0 is 1/2): entry `b` of
/// table `k` is the XOR of the direction numbers the set bits of byte `k` select. Four
/// lookups instead of a loop over the (shuffled, so full 32-bit) index.
static SECOND_REVERSED_BY_BYTE: [[u32; 256]; 4] = {
    let mut t = [[0u32; 256]; 4];
    let mut k = 0;
    while k < 4 {
        let mut b = 0;
        while b < 256 {
            let mut x = 0u32;
            let mut j = 0;
            while j < 8 {
                if b & (1 << j) != 0 {
                    x ^= SECOND[8 * k + j];
                }
                j += 1;
            }
            t[k][b] = x.reverse_bits();
            b += 1;
        }
        k += 1;
    }
    t
};

/// Sobol dimension 1 of `index`, as 32 fraction bits in reversed order (bit 0 is 1/2).
#[inline]
fn sobol_second_reversed(index: u32) -> u32 {
    let t = &SECOND_REVERSED_BY_BYTE;
    t[0][(index & 0xff) as usize]
        ^ t[1][((index >> 8) & 0xff) as usize]
        ^ t[2][((index >> 16) & 0xff) as usize]
        ^ t[3][(index >> 24) as usize]
}

/// The Laine-Karras style permutation with Vegdahl's constants: each bit of the result
/// depends only on the bits of `x` at or below it, randomly through `seed`.
#[inline]
fn laine_karras(mut x: u32, seed: u32) -> u32 {
    x ^= x.wrapping_mul(0x3d20_adea);
    x = x.wrapping_add(seed);
    x = x.wrapping_mul((seed >> 16) | 1);
    x ^= x.wrapping_mul(0x0552_6c56);
    x ^= x.wrapping_mul(0x53a2_2864);
    x
}

/// Nested uniform (Owen) scrambling of 32 fraction bits given in reversed order (bit 0 is
/// 1/2): each bit is flipped by a random function of the bits above it in value. Returns
/// the bits in the usual order.
#[inline]
fn owen_scramble_reversed(x_reversed: u32, seed: u32) -> u32 {
    laine_karras(x_reversed, seed).reverse_bits()
}

/// The same scramble on an integer sample index (given bit-reversed) shuffles the
/// sequence: the first 2^k shuffled indices are one aligned block of 2^k indices, so every
/// prefix of a power of two keeps the sequence's stratification.
#[inline]
fn shuffle(index_reversed: u32, seed: u32) -> u32 {
    owen_scramble_reversed(index_reversed, seed)
}

/// 32 fraction bits to a float in [0, 1): the top 24 bits, exactly representable.
#[inline]
fn to_unit(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

/// SplitMix64's finaliser: a 64-bit hash with every input bit reaching every output bit.
#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[derive(Clone, Debug)]
pub struct SobolSampler {
    seed: u64,
    /// Hash of (seed, pixel, the index's bits above 32).
    sample_hash: u64,
    /// The sample index's low 32 bits, bit-reversed (what the shuffle reads).
    index_reversed: u32,
    /// Decisions drawn so far in this sample.
    decision: u64,
}

impl SobolSampler {
    /// A sampler for the stream `seed` (the scene's seed mixed with a salt from `streams`).
    pub fn new(seed: u64) -> SobolSampler {
        SobolSampler { seed, sample_hash: mix64(seed), index_reversed: 0, decision: 0 }
    }

    /// The hash of the next decision: 64 bits for its shuffle and its scrambles.
    #[inline]
    fn next_hash(&mut self) -> u64 {
        self.decision += 1;
        mix64(self.sample_hash ^ self.decision.wrapping_mul(0x9e37_79b9_7f4a_7c15))
    }
}

impl Sampler for SobolSampler {
    #[inline]
    fn get_1d(&mut self) -> f32 {
        let h = self.next_hash();
        let i = shuffle(self.index_reversed, h as u32);
        // Sobol dimension 0 is the bit-reversed index: in reversed order, the index itself.
        to_unit(owen_scramble_reversed(i, (h >> 32) as u32))
    }

    #[inline]
    fn get_2d(&mut self) -> Vec2 {
        let h = self.next_hash();
        let i = shuffle(self.index_reversed, h as u32);
        // A third seed from all 64 bits of the hash: the high half of one more product.
        let second_seed = (h.wrapping_mul(0xd1b5_4a32_d192_ed03) >> 32) as u32;
        Vec2::new(
            to_unit(owen_scramble_reversed(i, (h >> 32) as u32)),
            to_unit(owen_scramble_reversed(sobol_second_reversed(i), second_seed)),
        )
    }
}

impl PixelSampler for SobolSampler {
    fn start_pixel_sample(&mut self, pixel: u64, index: u64) {
        // Indices past 2^32 start a fresh, independent sequence per 2^32 samples.
        self.sample_hash = mix64(mix64(self.seed ^ mix64(pixel)) ^ (index >> 32));
        self.index_reversed = (index as u32).reverse_bits();
        self.decision = 0;
    }

    fn get_pixel_2d(&mut self) -> Vec2 {
        self.get_2d()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Nested uniform (Owen) scrambling of 32 fraction bits.
    fn owen_scramble(x: u32, seed: u32) -> u32 {
        owen_scramble_reversed(x.reverse_bits(), seed)
    }

    #[test]
    fn the_unscrambled_sequence_is_sobol() {
        // Known answers: the first points of Sobol dimensions 0 and 1.
        let d0: Vec<f32> = (0..8).map(|i| to_unit((i as u32).reverse_bits())).collect();
        let d1: Vec<f32> =
            (0..8).map(|i| to_unit(sobol_second_reversed(i).reverse_bits())).collect();
        assert_eq!(d0, [0.0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875]);
        assert_eq!(d1, [0.0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875]);
        // Its direction numbers are pbrt-v4's (SobolMatrices32, dimension 1).
        assert_eq!(SECOND[..5], [0x8000_0000, 0xc000_0000, 0xa000_0000, 0xf000_0000, 0x8800_0000]);
        // The byte tables agree with the direction numbers on a full 32-bit index.
        let i = 0x9e37_79b9u32;
        let direct = (0..32).filter(|j| i & (1 << j) != 0).fold(0, |x, j| x ^ SECOND[j]);
        assert_eq!(sobol_second_reversed(i).reverse_bits(), direct);
    }

    #[test]
    fn owen_scrambling_is_a_permutation_that_keeps_the_top_bits_nested() {
        let seed = 0x1234_5678;
        // Two values sharing their top k bits still share them after scrambling.
        for k in 1..12 {
            let a = 0xdead_beefu32;
            let b = (a & !(u32::MAX >> k)) | (0x0bad_f00d & (u32::MAX >> k));
            let (sa, sb) = (owen_scramble(a, seed), owen_scramble(b, seed));
            assert_eq!(sa >> (32 - k), sb >> (32 - k), "k = {k}");
        }
        // On 16 values of 4 bits (the rest zero) it permutes the 16 top-bit patterns.
        let mut seen = [false; 16];
        for v in 0..16u32 {
            seen[(owen_scramble(v << 28, seed) >> 28) as usize] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }

    /// The first `n` points of sample `pixel` of the 2D decision number `decision`.
    fn points(seed: u64, pixel: u64, decision: usize, n: u64) -> Vec<Vec2> {
        let mut s = SobolSampler::new(seed);
        (0..n)
            .map(|i| {
                s.start_pixel_sample(pixel, i);
                for _ in 0..decision {
                    s.get_2d();
                }
                s.get_2d()
            })
            .collect()
    }

    #[test]
    fn every_power_of_two_prefix_is_a_net_in_every_decision() {
        // 2^k points: one in each of the 2^k boxes of every shape 2^-a x 2^-(k-a).
        for decision in [0, 1, 5] {
            for pixel in [0, 77] {
                for k in [2u32, 4, 6, 8] {
                    let p = points(3, pixel, decision, 1 << k);
                    for a in 0..=k {
                        let (nx, ny) = (1u32 << a, 1u32 << (k - a));
                        let mut seen = vec![false; 1 << k];
                        for q in &p {
                            let (x, y) = ((q.x * nx as f32) as u32, (q.y * ny as f32) as u32);
                            seen[(y * nx + x) as usize] = true;
                        }
                        assert!(seen.iter().all(|&s| s), "decision {decision} k {k} a {a}");
                    }
                }
            }
        }
    }

    #[test]
    fn one_dimensional_prefixes_are_stratified() {
        let mut s = SobolSampler::new(9);
        let mut seen = [false; 64];
        for i in 0..64 {
            s.start_pixel_sample(5, i);
            s.get_2d();
            let u = s.get_1d();
            assert!((0.0..1.0).contains(&u));
            seen[(u * 64.0) as usize] = true;
        }
        assert!(seen.iter().all(|&s| s));
    }

    #[test]
    fn samples_repeat_and_pixels_decisions_and_seeds_differ() {
        assert_eq!(points(1, 4, 2, 16), points(1, 4, 2, 16));
        assert_ne!(points(1, 4, 2, 16), points(1, 5, 2, 16));
        assert_ne!(points(1, 4, 2, 16), points(1, 4, 3, 16));
        assert_ne!(points(1, 4, 2, 16), points(2, 4, 2, 16));
    }

    #[test]
    fn smooth_integrals_converge_faster_than_with_independent_numbers() {
        // f(x, y) = exp(x) sin(3y) + x y over the unit square, at 256 samples, averaged
        // over 64 pixels (independent scrambles): RMS error against the exact value.
        let f = |p: Vec2| (p.x.exp() * (3.0 * p.y).sin() + p.x * p.y) as f64;
        let exact = (std::f64::consts::E - 1.0) * (1.0 - 3f64.cos()) / 3.0 + 0.25;
        let rms = |estimates: Vec<f64>| {
            (estimates.iter().map(|e| (e - exact).powi(2)).sum::<f64>() / estimates.len() as f64)
                .sqrt()
        };
        let n = 256;
        let sobol = rms((0..64)
            .map(|px| points(11, px, 1, n).into_iter().map(f).sum::<f64>() / n as f64)
            .collect());
        let independent = rms((0..64)
            .map(|px| {
                let mut s = super::super::IndependentSampler::new(11);
                (0..n)
                    .map(|i| {
                        s.start_pixel_sample(px, i);
                        s.get_1d();
                        s.get_2d()
                    })
                    .map(f)
                    .sum::<f64>()
                    / n as f64
            })
            .collect());
        // Owen-scrambled nets: error ~ n^-1.5 for smooth integrands, against n^-0.5.
        assert!(sobol * 10.0 < independent, "sobol {sobol:.2e} independent {independent:.2e}");
    }
}
