//! PCG32 (O'Neill 2014): a small, fast, statistically good generator whose streams are
//! seeded per pixel and per sample, so that renders are deterministic for a seed whatever
//! the thread count.

/// Permuted congruential generator, 64-bit state, 32-bit output.
#[derive(Clone, Debug)]
pub struct Pcg32 {
    state: u64,
    inc: u64,
}

const MULT: u64 = 6364136223846793005;

/// SplitMix64 finaliser: turns structured seeds (pixel index, sample index) into
/// well-mixed 64-bit values.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e3779b97f4a7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58476d1ce4e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d049bb133111eb);
    z ^ (z >> 31)
}

impl Pcg32 {
    /// A generator for stream `stream` started from `seed`.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut rng = Pcg32 { state: 0, inc: (stream << 1) | 1 };
        rng.next_u32();
        rng.state = rng.state.wrapping_add(seed);
        rng.next_u32();
        rng
    }

    /// The generator for one sample of one pixel of a render seeded with `seed`.
    pub fn for_sample(seed: u64, pixel: u64, sample: u64) -> Self {
        let key = mix64(seed ^ mix64(pixel ^ mix64(sample.wrapping_add(0x51ed27))));
        Pcg32::new(key, mix64(key ^ 0xda3e39cb94b95bdb))
    }

    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(MULT).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// Uniform float in [0, 1): 24 random mantissa bits, never 1.0.
    #[inline]
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 * (1.0 / 16_777_216.0)
    }

    /// Two uniform floats in [0, 1).
    #[inline]
    pub fn next_2d(&mut self) -> glam::Vec2 {
        glam::Vec2::new(self.next_f32(), self.next_f32())
    }
}

/// The mean of `f` over `n` draws from one generator: for the statistical tests here and in
/// `sampling`.
#[cfg(test)]
pub(crate) fn mean_of(mut r: Pcg32, n: usize, mut f: impl FnMut(&mut Pcg32) -> f64) -> f64 {
    let mut sum = 0.0f64;
    for _ in 0..n {
        sum += f(&mut r);
    }
    sum / n as f64
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_are_in_unit_interval_with_mean_one_half() {
        let mean = mean_of(Pcg32::new(42, 7), 100_000, |r| {
            let x = r.next_f32();
            assert!((0.0..1.0).contains(&x));
            x as f64
        });
        assert!((mean - 0.5).abs() < 0.005, "mean {mean}");
    }

    #[test]
    fn sample_streams_differ_and_repeat() {
        let a: Vec<u32> = (0..4)
            .map(|_| 0)
            .scan(Pcg32::for_sample(1, 10, 0), |r, _: u32| Some(r.next_u32()))
            .collect();
        let b: Vec<u32> = (0..4)
            .map(|_| 0)
            .scan(Pcg32::for_sample(1, 10, 0), |r, _: u32| Some(r.next_u32()))
            .collect();
        let c: Vec<u32> = (0..4)
            .map(|_| 0)
            .scan(Pcg32::for_sample(1, 11, 0), |r, _: u32| Some(r.next_u32()))
            .collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
    }
}
