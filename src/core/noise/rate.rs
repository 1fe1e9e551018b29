//! The quasi-Monte Carlo rate correction of the noise estimate: where a mean's variance
//! falls as C n^-alpha with alpha > 1 (Owen-scrambled Sobol on smooth integrands), two
//! halves of a pixel's samples differ by (2^alpha - 1) times the whole's error, and the
//! blocks' estimate is scaled by the rate the image's error falls at (docs/rendering.md).

use super::halves;
use crate::core::film::{Block, Film, PixelSum};
use crate::core::metrics::trimmed_limit;
use glam::Vec3;

/// The fewest samples before a pixel's top block for the rate correction to read it. With
/// fewer the rate between 4 and 8 samples is not yet the rate further on: on a step edge
/// under Sobol the corrected estimate read 1.7 times the true error at 12 and 16 samples,
/// and 0.7 times at 24 and 32 (the blocks alone 1.2-1.5 times there).
const RATE_FROM_SAMPLES: u32 = 32;

/// What the quasi-Monte Carlo correction reads of one pixel: its count, the top split
/// ((a - b)^2 of the P samples before the top block and the top block's n_b), and the
/// variances (d^2 / 4) of the means of the P and the P / 2 samples before the top block from
/// their two equal halves (the blocks below the top against the samples before each).
#[derive(Clone, Copy, Debug)]
struct RateSplits {
    count: u32,
    top_d2: Vec3,
    before_top: u32,
    below: Vec3,
    two_below: Option<Vec3>,
}

impl RateSplits {
    fn of(p: &PixelSum) -> Option<RateSplits> {
        let finite = [p.sum, p.top.sum, p.below_top.sum, p.two_below_top.sum];
        if !finite.iter().all(|v| v.is_finite()) {
            return None;
        }
        let (top_d2, before_top) = halves(p.sum, p.count, p.top.sum, p.top.count)?;
        if before_top < RATE_FROM_SAMPLES {
            return None;
        }
        let balanced = |b: &Block, below: u32, of: u32| {
            (b.level + below == p.top.level && 2 * b.count == of).then_some(())
        };
        balanced(&p.below_top, 1, before_top)?;
        let below = halves(p.sum - p.top.sum, before_top, p.below_top.sum, p.below_top.count)?.0;
        let rest = p.sum - p.top.sum - p.below_top.sum;
        let two_below = balanced(&p.two_below_top, 2, before_top / 2).and_then(|_| {
            halves(rest, before_top / 2, p.two_below_top.sum, p.two_below_top.count)
                .map(|h| h.0 * 0.25)
        });
        Some(RateSplits { count: p.count, top_d2, before_top, below: below * 0.25, two_below })
    }

    /// The variance of the pixel's mean for a rate alpha: the mean of P samples has
    /// V_A = below / (2^alpha - 1) (two equal halves of a set whose mean's variance falls as
    /// C m^-alpha differ by E[d^2] / 4 = C m^-alpha (2^alpha - 1)); the top block's n_b
    /// samples covary with them by kappa = V_A (2^(1 - alpha) - 1), the same for each of its
    /// samples (so that the two full halves of 2P give C (2P)^-alpha); the top block's own
    /// variance V_B = E[d^2] - V_A + 2 kappa; and the mean of all n = P + n_b has
    /// (P^2 V_A + n_b^2 V_B + 2 P n_b kappa) / n^2.
    fn variance(&self, alpha: f64) -> Vec3 {
        let (p, nb, n) =
            (self.before_top as f32, (self.count - self.before_top) as f32, self.count as f32);
        let a = alpha as f32;
        let v_a = self.below / (a.exp2() - 1.0);
        let c = (1.0 - a).exp2() - 1.0;
        (v_a * (p * p - nb * nb + 2.0 * c * nb * (nb + p)) + self.top_d2 * (nb * nb)) / (n * n)
    }
}

/// The factor that turns the blocks' estimate (which assumes independent samples) into
/// the quasi-Monte Carlo error: the rate alpha at which the mean's variance falls, from the
/// pixels' two balanced splits at P and P / 2 samples (their variances' ratio is 2^alpha),
/// then the error `RateSplits::variance` implies at that rate over the one it implies for
/// independent samples, summed over the pixels (relMSE weights, the largest 0.1% left
/// out). 1 where no pixel has the splits. The rate is at least 1: a rate below it would
/// raise the estimate, and what gave one were not samples sharing their error but rare
/// bright paths, which fewer samples have met less often (the path-traced box at 4 s read
/// 2.3 times the error between two seeds with it, 1.5 times without).
pub fn rate_factor(film: &Film, weights: &[Vec3], blocks: &[Option<f32>]) -> f64 {
    let splits: Vec<Option<RateSplits>> = film.pixels.iter().map(RateSplits::of).collect();
    let kept = trimmed_limit(blocks.iter().flatten().copied().collect());
    let rel = |v: Vec3, w: Vec3| (v * w).element_sum() / 3.0;
    // Each pixel's relative variances at P and at P / 2 samples, the largest 0.1% of each
    // left out.
    let pairs: Vec<(f32, f32)> = splits
        .iter()
        .zip(weights)
        .filter_map(|(s, w)| Some((rel(s.as_ref()?.below, *w), rel(s.as_ref()?.two_below?, *w))))
        .collect();
    let limit_p = trimmed_limit(pairs.iter().map(|p| p.0).collect());
    let limit_half = trimmed_limit(pairs.iter().map(|p| p.1).collect());
    let (mut at_p, mut at_half) = (0.0f64, 0.0f64);
    for &(p, half) in &pairs {
        if p <= limit_p && half <= limit_half {
            at_p += p as f64;
            at_half += half as f64;
        }
    }
    if at_p <= 0.0 || at_half <= 0.0 {
        return 1.0;
    }
    let alpha = (at_half / at_p).log2().clamp(1.0, 3.0);
    // The model at alpha over the model at 1 (independent samples), pixel by pixel on the
    // same splits: where a top block of few samples met a rare bright path, both carry it
    // alike. Against the blocks' own reading instead, such a pixel's top split (in the model)
    // and block below the top (read while the top block is less than half full) disagreed,
    // and the glass dragon's photon render at 30 s read 60-280 times the truth.
    let models: Vec<(f32, f32)> = splits
        .iter()
        .zip(weights)
        .zip(blocks)
        .filter_map(|((s, w), b)| {
            let s = s.as_ref()?;
            (b.is_some_and(|b| b <= kept))
                .then(|| (rel(s.variance(1.0), *w), rel(s.variance(alpha), *w)))
        })
        .collect();
    let limit = trimmed_limit(models.iter().map(|m| m.0).collect());
    let (mut independent, mut at_rate) = (0.0f64, 0.0f64);
    for &(one, rate) in models.iter().filter(|m| m.0 <= limit) {
        independent += one as f64;
        at_rate += rate as f64;
    }
    if independent > 0.0 && at_rate > 0.0 { at_rate / independent } else { 1.0 }
}
