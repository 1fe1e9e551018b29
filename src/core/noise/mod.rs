//! The error a render measures of itself, with no reference. A pixel's samples are numbered
//! (uniform sample k, iteration k), and the sequence is cut into blocks that double:
//! sample 0, then [1, 2), [2, 4), [4, 8)..., so that each block holds as many samples as all
//! the blocks before it. The film keeps the sums of the last three blocks apart, and the
//! difference between a block's mean and the mean of the samples before it measures the
//! error of the pixel's mean. Under the Owen-scrambled, shuffled Sobol sampler every block
//! is itself a stratified set in every dimension of the path (the shuffle maps each aligned
//! block of indices to an aligned block of Sobol points), so the two sides see the
//! quasi-Monte Carlo error, where a variance from the samples' second moment assumes
//! independent samples and read 20x too high on the default scene. Cycles' split into
//! alternate "class A" samples (Christensen et al. 2018) is stratified for a sequence
//! shuffled once per pixel; ours is shuffled per decision, and on a step edge that split
//! read 2.3 to 3.7 times the true error where the blocks read 1.1 to 1.5 times it. Where
//! the error falls faster than 1/n the two sides, each of half the samples, read high (7x
//! on a linear ramp under Sobol, 1.5x on the photon-mapped box and diffuse dragon, where
//! independent samples read 1.0x): the variance of a mean of n samples falls as C n^-alpha,
//! and two equal halves differ by 2^alpha - 1 times the whole's error. So the estimate is
//! scaled by the image's rate (`rate_factor`), read from the two balanced splits below the
//! top block: their ratio is 2^alpha. SPPM's and VCM's iterations, whose bias shrinks as
//! they go, are also split into alternate ones (`alternate_variance`), and the smaller
//! estimate is taken.
//!
//! What it cannot see: error that both sides share. That is the bias of a consistent
//! estimator (the photon map's, SPPM's and VCM's blur), and noise in state that every sample
//! reads (one set of photon maps between refreshes). What it reads too high: a sub-pixel
//! highlight that Sobol's stratification hits a fixed number of times, but in one side more
//! than the other (the lamp seen through the glass dragon: up to 0.2% of its pixels).

use crate::core::film::{Film, PixelSum};
use crate::core::metrics::{RELATIVE_EPSILON, trimmed_mean};
use glam::Vec3;
use rate::rate_factor;
use rayon::prelude::*;

mod rate;

/// The block of a pixel's sequence that sample `index` belongs to: 0 for sample 0, and L
/// for the samples [2^(L-1), 2^L).
#[inline]
pub fn block_of(index: u32) -> u32 {
    32 - index.leading_zeros()
}

/// The variance of the pixel's mean, per channel. With means a and b of n_a and n_b samples
/// on the two sides, E[(a - b)^2] = s^2 (1/n_a + 1/n_b) for samples of variance s^2, and
/// the mean of all n has variance s^2 / n = E[(a - b)^2] n_a n_b / n^2. The sides are the top
/// block and the samples before it while the top block is at least half full; else the
/// block below it and the samples before that, scaled from their count to n. None before
/// two samples and when the sums are not finite.
pub fn pixel_variance(p: &PixelSum) -> Option<Vec3> {
    if !(p.sum.is_finite() && p.top.sum.is_finite() && p.below_top.sum.is_finite()) {
        return None;
    }
    let split = |total: Vec3, n: u32, side: Vec3, nb: u32| -> Option<Vec3> {
        let (d2, na) = halves(total, n, side, nb)?;
        Some(d2 * (na as f32 * nb as f32 / (n as f32 * n as f32)))
    };
    let before_top = p.count.checked_sub(p.top.count)?;
    if 2 * p.top.count >= before_top {
        return split(p.sum, p.count, p.top.sum, p.top.count);
    }
    if p.below_top.level + 1 != p.top.level {
        return None;
    }
    let v = split(p.sum - p.top.sum, before_top, p.below_top.sum, p.below_top.count)?;
    Some(v * (before_top as f32 / p.count as f32))
}

/// The mean's (a - b)^2 of a pixel's samples summing to `total` (n of them) split into the
/// `nb` that sum to `side` and the rest, with the rest's count; None when a side is empty.
pub(crate) fn halves(total: Vec3, n: u32, side: Vec3, nb: u32) -> Option<(Vec3, u32)> {
    let na = n.checked_sub(nb).filter(|&na| na > 0 && nb > 0)?;
    let d = (total - side) / na as f32 - side / nb as f32;
    Some((d * d, na))
}

/// Every pixel's share of the image's relMSE (row-major; None where `pixel_variance` has
/// none): its mean's variance over (m^2 + 0.01), the mean of the three channels, as
/// `metrics::compare` weighs a pixel's error against a reference r. The variance is the
/// blocks' (`pixel_variance`) times the image's `rate_factor`, or for SPPM's and VCM's
/// iterations that of alternate ones (`alternate_variance`). Here m is the mean of the
/// means of the pixel's eight neighbours, per channel, not its own:
/// - a pixel's own mean divided its own firefly away (a firefly that lifts a dark pixel's
///   mean tenfold lowered its share a hundredfold), and the estimate read half the true
///   error on the path-traced box;
/// - the median of the nine read 2.4-2.6 times the true error on the path-traced ring at
///   10 s, where the neighbours' mean reads 1.10-1.21 times it (against a 60-s photon
///   render; the same on the frosted ball and the box, 0.81-1.45 either way): where a
///   pixel's samples are skewed, a few rare bright paths carrying its light (a caustic
///   found by chance), most pixels read below their true value, and the median of nine
///   lies further below it than their mean.
pub fn pixel_errors(film: &Film) -> Vec<Option<f32>> {
    let (w, h) = (film.width as usize, film.height as usize);
    let means: Vec<Vec3> = film.pixels.iter().map(PixelSum::mean).collect();
    let weights: Vec<Vec3> = (0..w * h)
        .into_par_iter()
        .map(|i| {
            let m = neighbours_mean(&means, w, h, i).max(own_floor(&film.pixels[i]));
            Vec3::ONE / (m * m + Vec3::splat(RELATIVE_EPSILON))
        })
        .collect();
    let errors = |variance: fn(&PixelSum) -> Option<Vec3>| -> Vec<Option<f32>> {
        film.pixels
            .par_iter()
            .zip(&weights)
            .map(|(p, w)| Some((variance(p)? * *w).element_sum() / 3.0))
            .collect()
    };
    let blocks = errors(pixel_variance);
    let factor = rate_factor(film, &weights, &blocks) as f32;
    let blocks: Vec<Option<f32>> = blocks.into_iter().map(|e| e.map(|e| e * factor)).collect();
    if !film.iterations {
        return blocks;
    }
    // Iterations: the blocks read high where the bias shrinks between their sides, the
    // alternate split where the camera samples' stratification is split apart; the smaller.
    let alternate = errors(alternate_variance);
    match (rel_mse_of(&blocks), rel_mse_of(&alternate)) {
        (Some(b), Some(a)) if b < a => blocks,
        _ => alternate,
    }
}

/// The variance of the pixel's mean, per channel, from its even and odd samples (the
/// iterations of SPPM and VCM, `Film::iterations`): alternate iterations share the
/// shrinking radius, so their means differ by noise alone, where the blocks' sides (the
/// top block against the iterations before it) also differ by how much the bias shrank
/// between them. On the glass dragon at 30 s the blocks read 9 (SPPM) and 7 (VCM) times
/// the error between two seeds, the alternate split 1.05 and 1.15 times. But each half
/// loses the camera samples' stratification (our sampler shuffles each decision's index on
/// its own): on the box and the diffuse dragon, where the blocks read VCM at 1.02-1.06, the
/// alternate split read 1.4-1.6. So `pixel_errors` takes the smaller of the two.
fn alternate_variance(p: &PixelSum) -> Option<Vec3> {
    if !(p.sum.is_finite() && p.odd.sum.is_finite()) {
        return None;
    }
    let (d2, evens) = halves(p.sum, p.count, p.odd.sum, p.odd.count)?;
    let n = p.count as f32;
    Some(d2 * (evens as f32 * p.odd.count as f32 / (n * n)))
}

/// What a pixel's own samples say it is at least, with no one firefly lifting it: the
/// smaller of its top block's mean and the mean of the samples before it, per channel (0
/// when either is empty or not finite). It keeps a pixel that is bright in every block
/// (a one-pixel highlight seen through the glass dragon, dark around it) from being
/// measured against its dark neighbours: there the neighbours' mean alone read the photon
/// render at 200 spp 15 times the error between two seeds.
fn own_floor(p: &PixelSum) -> Vec3 {
    let before = p.count.saturating_sub(p.top.count);
    if p.top.count == 0 || before == 0 {
        return Vec3::ZERO;
    }
    let floor = (p.top.sum / p.top.count as f32).min((p.sum - p.top.sum) / before as f32);
    if floor.is_finite() { floor.max(Vec3::ZERO) } else { Vec3::ZERO }
}

/// The per-channel mean of the finite means of pixel `i`'s neighbours (of its own where it
/// has none: a 1 x 1 image).
fn neighbours_mean(means: &[Vec3], w: usize, h: usize, i: usize) -> Vec3 {
    let (x, y) = (i % w, i / w);
    let (mut sum, mut n) = (Vec3::ZERO, 0u32);
    for ny in y.saturating_sub(1)..(y + 2).min(h) {
        for nx in x.saturating_sub(1)..(x + 2).min(w) {
            let m = means[ny * w + nx];
            if ny * w + nx != i && m.is_finite() {
                sum += m;
                n += 1;
            }
        }
    }
    if n == 0 { means[i] } else { sum / n as f32 }
}

/// The relMSE the image is expected to have against the true one: the mean of the pixels'
/// `pixel_errors`, the largest 0.1% left out as `metrics::compare` leaves them out, so that
/// the two figures compare. None while no pixel has two samples.
pub fn estimated_rel_mse(film: &Film) -> Option<f64> {
    rel_mse_of(&pixel_errors(film))
}

/// `estimated_rel_mse` from the pixels' errors already computed (`pixel_errors`).
pub fn rel_mse_of(errors: &[Option<f32>]) -> Option<f64> {
    trimmed_mean(errors.iter().flatten().copied().collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::rng::Pcg32;
    use crate::core::metrics::compare;
    use crate::core::sampler::{AnySampler, PixelSampler, Sampler, SamplerKind};

    #[test]
    fn blocks_double() {
        let blocks: Vec<u32> = (0..9).map(block_of).collect();
        assert_eq!(blocks, vec![0, 1, 2, 2, 3, 3, 3, 3, 4]);
    }

    /// Samples added one by one, or as sums of runs merged in any grouping, keep the same
    /// blocks.
    #[test]
    fn merged_runs_keep_the_blocks() {
        let mut one = PixelSum::default();
        for i in 0..37 {
            one.add_numbered(Vec3::splat(i as f32), i);
        }
        for cuts in [vec![0, 5, 16, 17, 37], vec![0, 1, 2, 3, 30, 37], vec![0, 37]] {
            let mut merged = PixelSum::default();
            for w in cuts.windows(2) {
                let mut run = PixelSum::default();
                for i in w[0]..w[1] {
                    run.add_numbered(Vec3::splat(i as f32), i);
                }
                merged.merge(&run);
            }
            assert_eq!(merged, one, "{cuts:?}");
        }
        assert_eq!((one.top.level, one.top.count, one.below_top.count), (6, 5, 16));
        assert_eq!((one.two_below_top.level, one.two_below_top.count), (4, 8));
    }

    /// Pixels whose samples are the value of `f` at the sampler's 2D points, `k` each: the
    /// film, and the true image (f's integral everywhere).
    fn film_of(kind: SamplerKind, k: u32, f: impl Fn(f32, f32) -> f32) -> Film {
        film_sized(kind, k, f, 40)
    }

    /// `film_of`, `side` x `side` pixels.
    fn film_sized(kind: SamplerKind, k: u32, f: impl Fn(f32, f32) -> f32, side: u32) -> Film {
        let mut film = Film::new(side, side);
        let mut sampler = AnySampler::new(kind, 99);
        for (i, p) in film.pixels.iter_mut().enumerate() {
            for s in 0..k {
                sampler.start_pixel_sample(i as u64, s as u64);
                let u = sampler.get_2d();
                let v = sampler.get_2d();
                p.add_numbered(Vec3::new(f(u.x, u.y), f(v.x, v.y), f(u.y, v.x)), s);
            }
        }
        film
    }

    /// Independent samples of a known variance: the estimate is the expected relMSE, and the
    /// relMSE against the true image, each within a band of a few standard deviations of
    /// their mean over 14 400 pixels x 3 channels (about 2.5%). Over 1600 pixels the fitted
    /// rate alone spread by 0.06 about 1 (twelve seeds), and the estimate by 7%.
    #[test]
    fn independent_samples_of_a_known_variance_are_measured() {
        let k = 64;
        let film = film_sized(SamplerKind::Independent, k, |x, _| x, 120);
        // A uniform variable on [0, 1): variance 1/12 a sample, mean 0.5.
        let expected = (1.0 / (12.0 * k as f64)) / (0.25 + RELATIVE_EPSILON as f64);
        let estimate = estimated_rel_mse(&film).unwrap();
        assert!((estimate / expected - 1.0).abs() < 0.08, "{estimate} against {expected}");
        let truth = vec![Vec3::splat(0.5); film.pixels.len()];
        let actual = compare(&film.image(), &truth).unwrap().rel_mse;
        assert!((estimate / actual - 1.0).abs() < 0.1, "{estimate} against {actual}");
    }

    /// Under the Sobol sampler a pixel's mean is far better than independent samples give:
    /// the blocks measure that error (a step edge across the square, whose error falls as
    /// n^-1.5), where the second moment reads as if the samples were independent.
    #[test]
    fn sobol_samples_are_measured_by_their_blocks() {
        let step = |x: f32, y: f32| if x + 0.7 * y < 0.8 { 1.0 } else { 0.2 };
        let truth_value = {
            // The exact mean: area below the line x + 0.7 y = 0.8 in the unit square.
            let area: f64 = 0.8 - 0.35; // integral of (0.8 - 0.7 y) over y in [0, 1]
            (area + 0.2 * (1.0 - area)) as f32
        };
        for k in [16, 64, 256] {
            let film = film_of(SamplerKind::Sobol, k, step);
            let truth = vec![Vec3::splat(truth_value); film.pixels.len()];
            let actual = compare(&film.image(), &truth).unwrap().rel_mse;
            let estimate = estimated_rel_mse(&film).unwrap();
            let ratio = estimate / actual;
            assert!((0.67..1.5).contains(&ratio), "{k} spp: {estimate} against {actual}");
            // The second moment, as if independent: several times too high.
            let naive: f64 = film
                .pixels
                .iter()
                .map(|p| {
                    let v = p.mean_variance().unwrap();
                    let m = p.mean();
                    let e = v / (m * m + Vec3::splat(RELATIVE_EPSILON));
                    ((e.x + e.y + e.z) / 3.0) as f64
                })
                .sum::<f64>()
                / film.pixels.len() as f64;
            assert!(naive > 2.0 * actual, "{k} spp: the second moment {naive} against {actual}");
        }
    }

    /// A smooth integrand (a linear ramp) under Sobol, whose mean's variance falls as about
    /// n^-3: the difference of two halves reads 2^3 - 1 = 7 times the error of the whole at
    /// a power of two (and about twice it in between, where the top block is a partial
    /// set), and the rate correction reads the error itself, once 32 samples lie before the
    /// top block. Measured here: at 40, 64, 100, 200 and 256 samples 0.83, 1.28, 1.37, 1.40 and
    /// 1.05 times the error (the blocks alone 1.9, 7.3, 1.8, 1.8 and 7.2); at 48 0.71; at 128
    /// it reads 0.40 (the rate between 32 and 64 samples, 2.9, is not the one between 64 and
    /// 128).
    #[test]
    fn smooth_integrands_under_sobol_are_measured_at_their_rate() {
        let ramp = |x: f32, y: f32| 0.2 + 0.5 * x + 0.3 * y;
        for k in [40, 64, 100, 200, 256] {
            let film = film_of(SamplerKind::Sobol, k, ramp);
            let truth = vec![Vec3::splat(0.6); film.pixels.len()];
            let actual = compare(&film.image(), &truth).unwrap().rel_mse;
            let estimate = estimated_rel_mse(&film).unwrap();
            let ratio = estimate / actual;
            assert!((0.67..1.5).contains(&ratio), "{k} spp: {estimate} against {actual}");
        }
    }

    /// Iterations whose bias shrinks as they go (SPPM's and VCM's radii): sample k is
    /// 1 + (k + 1)^(-1/3) plus noise. The blocks' sides differ by the drift as well, and read
    /// several times the noise's error; alternate iterations share the drift, and read the
    /// error that differs between two seeds (the noise's, sigma^2 / n). Neighbouring
    /// iterations still differ by the first iterations' fast drift: with a quarter of this
    /// noise the alternate estimate read 1.4 times the noise's error.
    #[test]
    fn alternate_iterations_leave_a_shrinking_bias_out() {
        let (n, sigma) = (200u32, 0.2f32);
        let mut rng = Pcg32::new(8, 2);
        let mut film = Film::new(60, 60);
        for p in &mut film.pixels {
            for k in 0..n {
                let noise = sigma * 3f32.sqrt() * (2.0 * rng.next_f32() - 1.0);
                p.add_numbered(Vec3::splat(1.0 + (k as f32 + 1.0).powf(-1.0 / 3.0) + noise), k);
            }
        }
        let mean = film.pixels[0].mean().x as f64;
        let expected = (sigma * sigma) as f64 / n as f64 / (mean * mean + RELATIVE_EPSILON as f64);
        let blocks = estimated_rel_mse(&film).unwrap();
        film.iterations = true;
        let alternate = estimated_rel_mse(&film).unwrap();
        assert!((0.8..1.25).contains(&(alternate / expected)), "{alternate} against {expected}");
        assert!(blocks > 3.0 * expected, "the blocks read the drift: {blocks} against {expected}");
    }

    /// Iterations whose camera samples are stratified across them (a step edge under
    /// Sobol): the alternate split reads high there, the blocks do not, and the estimate
    /// takes the smaller.
    #[test]
    fn stratified_iterations_are_read_by_their_blocks() {
        let step = |x: f32, y: f32| if x + 0.7 * y < 0.8 { 1.0 } else { 0.2 };
        let mut film = film_of(SamplerKind::Sobol, 64, step);
        let truth = vec![Vec3::splat(0.56); film.pixels.len()];
        let actual = compare(&film.image(), &truth).unwrap().rel_mse;
        film.iterations = true;
        let estimate = estimated_rel_mse(&film).unwrap();
        assert!((0.67..1.5).contains(&(estimate / actual)), "{estimate} against {actual}");
        let weight = 1.0 / (0.56 * 0.56 + RELATIVE_EPSILON);
        let alone: Vec<Option<f32>> = film
            .pixels
            .iter()
            .map(|p| Some(alternate_variance(p)?.element_sum() / 3.0 * weight))
            .collect();
        let alternate = rel_mse_of(&alone).unwrap();
        assert!(
            alternate > 1.5 * actual,
            "the alternate split alone: {alternate} against {actual}"
        );
    }

    /// A 60 x 60 film of `k` grey samples a pixel, each `sample()`.
    fn grey_film(k: u32, mut sample: impl FnMut() -> f32) -> Film {
        let mut film = Film::new(60, 60);
        for p in &mut film.pixels {
            for s in 0..k {
                p.add_numbered(Vec3::splat(sample()), s);
            }
        }
        film
    }

    /// One-pixel highlights in a dark image, hit by every twelfth sample as a stratified
    /// sampler hits a sub-pixel feature a fixed number of times (but unevenly between the
    /// two sides: 3 of the first 32 samples, 2 of the next 32): measured against its own
    /// floor, not its dark neighbours, a highlight barely moves the image's estimate.
    #[test]
    fn stratified_highlights_are_measured_against_themselves() {
        let mut rng = Pcg32::new(4, 4);
        let mut film = grey_film(64, || 0.5 + 0.1 * (rng.next_f32() - 0.5));
        let plain = estimated_rel_mse(&film).unwrap();
        for i in [400, 900, 1700, 2500, 3300] {
            let p = &mut film.pixels[i];
            *p = PixelSum::default();
            for k in 0..64 {
                let hit = if k % 12 == 5 { 40.0 } else { 0.0 };
                p.add_numbered(Vec3::splat(0.5 + hit + 0.1 * (rng.next_f32() - 0.5)), k);
            }
        }
        let with = estimated_rel_mse(&film).unwrap();
        assert!(with < 1.5 * plain, "{with} against {plain} without the highlights");
    }

    /// Fireflies in under 0.1% of the pixels: compare leaves them out, and so does the
    /// estimate; one sample a pixel says nothing.
    #[test]
    fn fireflies_are_left_out_and_one_sample_says_nothing() {
        let mut rng = Pcg32::new(3, 7);
        let film = grey_film(16, || rng.next_f32());
        let estimate = estimated_rel_mse(&film).unwrap();
        let mut fireflies = film.clone();
        for i in [5, 700, 2900] {
            fireflies.pixels[i].sum += Vec3::splat(1e4);
            fireflies.pixels[i].top.sum += Vec3::splat(1e4);
        }
        let with = estimated_rel_mse(&fireflies).unwrap();
        assert!((with / estimate - 1.0).abs() < 0.02, "{with} against {estimate}");
        let mut single = Film::new(2, 2);
        single.pixels.iter_mut().for_each(|p| p.add_numbered(Vec3::ONE, 0));
        assert_eq!(estimated_rel_mse(&single), None);
    }

    /// Light found only by rare bright paths (a caustic path-traced by chance): each sample
    /// is 1/c with chance c, else 0, so the true value is 1 and at 1.3 bright samples a
    /// pixel on average many pixels have met one or none. The estimate reads the error
    /// within its band (1.34, 1.06 and 1.18 times it here); with the median of the nine
    /// pixels' means as the denominator it read 4.6, 1.16 and 1.36 times it. Still too high
    /// where pixels meet 0.6 bright samples on average (c = 0.01 at 64 samples: 2.4 times;
    /// the median, 40 times).
    #[test]
    fn rare_bright_paths_are_measured() {
        for (chance, n) in [(0.02f32, 64u32), (0.05, 64), (0.01, 256)] {
            let mut rng = Pcg32::new(11, 4);
            let mut film = Film::new(60, 60);
            for p in &mut film.pixels {
                for s in 0..n {
                    let bright = rng.next_f32() < chance;
                    p.add_numbered(Vec3::splat(if bright { 1.0 / chance } else { 0.0 }), s);
                }
            }
            let truth = vec![Vec3::ONE; film.pixels.len()];
            let actual = compare(&film.image(), &truth).unwrap().rel_mse;
            let estimate = estimated_rel_mse(&film).unwrap();
            let ratio = estimate / actual;
            assert!(
                (0.67..1.5).contains(&ratio),
                "c {chance}, {n} spp: {estimate} against {actual}"
            );
        }
    }
}
