//! Piecewise-constant densities on [0, 1) and [0, 1)^2, sampled by inverting their
//! cumulative sums (pbrt-v4's `PiecewiseConstant1D` and `2D`): the 2D one is a marginal over
//! rows and a conditional over each row's columns, the tool an image-based light samples its
//! texels with (weights of luminance times the row's solid angle). A function that is zero
//! everywhere is sampled uniformly, so a black image still has a density.

use glam::Vec2;

/// A density proportional to non-negative `weights` on n equal bins of [0, 1).
#[derive(Clone, Debug)]
pub struct Piecewise1D {
    /// The density in each bin (integrates to 1).
    density: Vec<f32>,
    /// Cumulative probability at each bin's start, and 1 at the end: n + 1 values.
    cdf: Vec<f32>,
    /// The weights' integral over [0, 1) (their mean): what the 2D marginal reads per row.
    integral: f32,
}

impl Piecewise1D {
    /// The density of `weights` (at least one; negative and non-finite weights count as 0).
    pub fn new(weights: &[f32]) -> Piecewise1D {
        assert!(!weights.is_empty(), "a piecewise density needs a bin");
        let n = weights.len();
        let clean: Vec<f64> = weights
            .iter()
            .map(|&w| if w.is_finite() && w > 0.0 { w as f64 } else { 0.0 })
            .collect();
        let total: f64 = clean.iter().sum();
        let uniform = total <= 0.0;
        let mut cdf = Vec::with_capacity(n + 1);
        let mut running = 0.0f64;
        cdf.push(0.0);
        for &w in &clean {
            running += if uniform { 1.0 } else { w };
            cdf.push((running / if uniform { n as f64 } else { total }) as f32);
        }
        cdf[n] = 1.0;
        let density = clean
            .iter()
            .map(|&w| if uniform { 1.0 } else { (w * n as f64 / total) as f32 })
            .collect();
        Piecewise1D { density, cdf, integral: (total / n as f64) as f32 }
    }

    pub fn bins(&self) -> usize {
        self.density.len()
    }

    /// The weights' mean, the function's integral over [0, 1).
    pub fn integral(&self) -> f32 {
        self.integral
    }

    /// The point for `u` in [0, 1), its density and its bin.
    pub fn sample(&self, u: f32) -> (f32, f32, usize) {
        let n = self.bins();
        let u = u.min(1.0f32.next_down());
        // The last bin whose start is at or below u, past bins of no probability.
        let i = (self.cdf.partition_point(|&c| c <= u).max(1) - 1).min(n - 1);
        let (lo, hi) = (self.cdf[i], self.cdf[i + 1]);
        let within = if hi > lo { ((u - lo) / (hi - lo)).clamp(0.0, 1.0) } else { 0.5 };
        // Kept inside its bin where the division rounds up to the next bin's start.
        let x = ((i as f32 + within) / n as f32).min(((i + 1) as f32 / n as f32).next_down());
        (x, self.density[i], i)
    }

    /// The density at `x` in [0, 1).
    pub fn pdf(&self, x: f32) -> f32 {
        let n = self.bins();
        self.density[((x * n as f32) as usize).min(n - 1)]
    }
}

/// A density proportional to the non-negative `weights` of a `width` x `height` grid over
/// [0, 1)^2 (row-major, row 0 at v in [0, 1 / height)).
#[derive(Clone, Debug)]
pub struct Piecewise2D {
    rows: Vec<Piecewise1D>,
    marginal: Piecewise1D,
}

impl Piecewise2D {
    pub fn new(weights: &[f32], width: usize, height: usize) -> Piecewise2D {
        assert!(width > 0 && height > 0 && weights.len() == width * height, "a grid's weights");
        let rows: Vec<Piecewise1D> = weights.chunks(width).map(Piecewise1D::new).collect();
        let marginal = Piecewise1D::new(&rows.iter().map(|r| r.integral()).collect::<Vec<_>>());
        Piecewise2D { rows, marginal }
    }

    /// The point (u across a row, v down the rows) for `u` in [0, 1)^2, and its density.
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (v, pdf_v, row) = self.marginal.sample(u.y);
        let (x, pdf_u, _) = self.rows[row].sample(u.x);
        (Vec2::new(x, v), pdf_v * pdf_u)
    }

    /// The density at `p` in [0, 1)^2.
    pub fn pdf(&self, p: Vec2) -> f32 {
        let h = self.rows.len();
        let row = ((p.y * h as f32) as usize).min(h - 1);
        self.marginal.pdf(p.y) * self.rows[row].pdf(p.x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;

    /// Sampled points fall in each bin as often as its weight says (a chi-square statistic
    /// over the bins, within what 6 bins allow at a 1e-4 chance), each sample's density is
    /// the density at its point, and bins of weight 0 (and a negative and a NaN weight)
    /// are never drawn.
    #[test]
    fn one_dimensional_samples_follow_the_weights() {
        let weights = [1.0, 0.0, 3.0, 0.5, -2.0, 2.5, f32::NAN, 1.0];
        let d = Piecewise1D::new(&weights);
        let total = 8.0;
        let mut counts = [0usize; 8];
        let mut rng = Pcg32::new(9, 9);
        let n = 200_000;
        for _ in 0..n {
            let (x, pdf, i) = d.sample(rng.next_f32());
            assert!((0.0..1.0).contains(&x) && (x * 8.0) as usize == i, "{x} in bin {i}");
            assert_eq!(pdf, d.pdf(x));
            counts[i] += 1;
        }
        let mut chi2 = 0.0;
        for (i, &w) in weights.iter().enumerate() {
            let w = if w.is_finite() && w > 0.0 { w } else { 0.0 };
            let expected = n as f64 * w as f64 / total;
            if expected == 0.0 {
                assert_eq!(counts[i], 0, "bin {i} has no weight");
            } else {
                chi2 += (counts[i] as f64 - expected).powi(2) / expected;
            }
        }
        assert!(chi2 < 25.7, "chi-square {chi2} over 5 degrees of freedom");
        assert!((d.integral() as f64 - total / 8.0).abs() < 1e-6);
        let mass: f32 = (0..8).map(|i| d.pdf((i as f32 + 0.5) / 8.0) / 8.0).sum();
        assert!((mass - 1.0).abs() < 1e-6, "the density integrates to {mass}");
    }

    /// All-zero weights are sampled uniformly; u near 1 stays inside [0, 1).
    #[test]
    fn zero_weights_sample_uniformly_and_the_ends_hold() {
        let d = Piecewise1D::new(&[0.0; 4]);
        assert_eq!(d.pdf(0.3), 1.0);
        assert_eq!(d.sample(0.625).0, 0.625);
        let d = Piecewise1D::new(&[1.0, 2.0]);
        let (x, _, i) = d.sample(1.0 - f32::EPSILON);
        assert!(x < 1.0 && i == 1, "{x} {i}");
        assert_eq!(d.sample(0.0).0, 0.0);
    }

    /// The 2D density integrates to 1, its samples' densities are the density at their
    /// points, and the share of samples in each cell is the cell's share of the weights
    /// (chi-square over the 12 cells of a 4 x 3 grid, one of them empty).
    #[test]
    fn two_dimensional_samples_follow_the_grid() {
        let (w, h) = (4, 3);
        let weights = [0.5, 1.0, 2.0, 0.0, 3.0, 0.25, 1.0, 1.0, 0.0, 0.0, 0.0, 4.0];
        let d = Piecewise2D::new(&weights, w, h);
        let total: f32 = weights.iter().sum();
        let mass: f32 = (0..w * h)
            .map(|c| {
                let p =
                    Vec2::new(((c % w) as f32 + 0.5) / w as f32, ((c / w) as f32 + 0.5) / h as f32);
                d.pdf(p) / (w * h) as f32
            })
            .sum();
        assert!((mass - 1.0).abs() < 1e-5, "the density integrates to {mass}");
        let mut counts = vec![0usize; w * h];
        let mut rng = Pcg32::new(4, 2);
        let n = 240_000;
        for _ in 0..n {
            let (p, pdf) = d.sample(Vec2::new(rng.next_f32(), rng.next_f32()));
            assert!((pdf - d.pdf(p)).abs() <= 1e-5 * pdf, "{p}: {pdf} against {}", d.pdf(p));
            let cell = ((p.y * h as f32) as usize) * w + (p.x * w as f32) as usize;
            counts[cell] += 1;
        }
        let mut chi2 = 0.0;
        for (c, &wt) in weights.iter().enumerate() {
            let expected = n as f64 * (wt / total) as f64;
            if expected == 0.0 {
                assert_eq!(counts[c], 0, "cell {c} has no weight");
            } else {
                chi2 += (counts[c] as f64 - expected).powi(2) / expected;
            }
        }
        assert!(chi2 < 31.8, "chi-square {chi2} over 8 degrees of freedom (a 1e-4 chance)");
    }
}
