//! Image error metrics against a reference: relMSE (with the top 0.1% of per-pixel errors
//! discarded, as is usual for Monte Carlo images with fireflies), RMSE, MAPE, and a
//! false-colour per-pixel error map. A reference is itself noisy: given two independent
//! references the noise of their mean is estimated per pixel and reported, so that what
//! is left (relMSE less that noise) measures the error against the true image.

use crate::core::color::false_colour;
use glam::Vec3;

/// Added to r^2 (relMSE) and |r| (MAPE) so that black reference pixels do not divide by
/// zero.
pub const RELATIVE_EPSILON: f32 = 0.01;
/// Fraction of the largest per-pixel relMSE values left out of the mean.
pub const DISCARD_FRACTION: f64 = 0.001;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorMetrics {
    /// Mean over pixels and channels of (x - r)^2 / (r^2 + 0.01), the largest 0.1% of
    /// per-pixel values discarded.
    pub rel_mse: f64,
    /// Root mean square error over pixels and channels.
    pub rmse: f64,
    /// Mean absolute percentage error: mean of |x - r| / (|r| + 0.01).
    pub mape: f64,
    /// Pixels of the image that are NaN or infinite (left out of the other figures).
    pub non_finite: usize,
    /// The part of `rel_mse` that the reference's own noise accounts for, over the same
    /// pixels (0 when no noise estimate was given): `rel_mse - reference_noise` estimates
    /// the relMSE against the noiseless image.
    pub reference_noise: f64,
}

/// The mean of two independent references of equal sample counts and the per-pixel
/// variance of that mean, ((a - b) / 2)^2 (unbiased, per channel).
pub fn twin_reference(a: &[Vec3], b: &[Vec3]) -> Result<(Vec<Vec3>, Vec<Vec3>), String> {
    if a.len() != b.len() {
        return Err(format!(
            "the two references differ in size: {} pixels against {}",
            a.len(),
            b.len()
        ));
    }
    Ok(a.iter()
        .zip(b)
        .map(|(&x, &y)| {
            let h = 0.5 * (x - y);
            (0.5 * (x + y), h * h)
        })
        .unzip())
}

/// The per-pixel values relMSE averages: all but the largest `DISCARD_FRACTION` of them (by
/// `key`), moved to the front of `v` and returned.
fn kept<T>(v: &mut [T], key: impl Fn(&T) -> f32) -> &[T] {
    let keep = v.len() - ((v.len() as f64 * DISCARD_FRACTION).floor() as usize);
    if keep > 0 && keep < v.len() {
        v.select_nth_unstable_by(keep - 1, |a, b| key(a).total_cmp(&key(b)));
    }
    &v[..keep]
}

/// Per-pixel relMSE (mean over the three channels).
pub fn pixel_rel_mse(x: Vec3, r: Vec3) -> f32 {
    let d = x - r;
    let e = d * d / (r * r + Vec3::splat(RELATIVE_EPSILON));
    (e.x + e.y + e.z) / 3.0
}

/// Compares `image` with `reference` (same size, linear RGB).
pub fn compare(image: &[Vec3], reference: &[Vec3]) -> Result<ErrorMetrics, String> {
    compare_with_noise(image, reference, None)
}

/// Compares `image` with a noisy `reference` whose per-pixel variance is `noise`.
pub fn compare_with_noise(
    image: &[Vec3],
    reference: &[Vec3],
    noise: Option<&[Vec3]>,
) -> Result<ErrorMetrics, String> {
    if noise.is_some_and(|v| v.len() != reference.len()) {
        return Err("the noise estimate and the reference differ in size".into());
    }
    if image.len() != reference.len() {
        return Err(format!(
            "images differ in size: {} pixels against {}",
            image.len(),
            reference.len()
        ));
    }
    if image.is_empty() {
        return Err("images are empty".into());
    }
    // (pixel relMSE, the reference noise's share of it)
    let mut rel: Vec<(f32, f32)> = Vec::with_capacity(image.len());
    let (mut se, mut ape, mut n) = (0.0f64, 0.0f64, 0usize);
    let mut non_finite = 0;
    for (i, (&x, &r)) in image.iter().zip(reference).enumerate() {
        if !x.is_finite() {
            non_finite += 1;
            continue;
        }
        let r = if r.is_finite() { r } else { Vec3::ZERO };
        let share = noise.map_or(0.0, |v| {
            let e = v[i] / (r * r + Vec3::splat(RELATIVE_EPSILON));
            (e.x + e.y + e.z) / 3.0
        });
        rel.push((pixel_rel_mse(x, r), share));
        let d = x - r;
        se += d.length_squared() as f64;
        let a = d.abs() / (r.abs() + Vec3::splat(RELATIVE_EPSILON));
        ape += (a.x + a.y + a.z) as f64;
        n += 1;
    }
    if n == 0 {
        return Ok(ErrorMetrics {
            rel_mse: f64::INFINITY,
            rmse: f64::INFINITY,
            mape: f64::INFINITY,
            non_finite,
            reference_noise: 0.0,
        });
    }
    let rel = kept(&mut rel, |e| e.0);
    let mean =
        |f: fn(&(f32, f32)) -> f32| rel.iter().map(|e| f(e) as f64).sum::<f64>() / rel.len() as f64;
    Ok(ErrorMetrics {
        rel_mse: mean(|e| e.0),
        rmse: (se / (3 * n) as f64).sqrt(),
        mape: ape / (3 * n) as f64,
        non_finite,
        reference_noise: mean(|e| e.1),
    })
}

/// A false-colour map of per-pixel relMSE on a log scale from 1e-4 (dark blue) to 1
/// (yellow-white); non-finite pixels are magenta. Returns RGB8 pixels.
pub fn heatmap(image: &[Vec3], reference: &[Vec3]) -> Vec<u8> {
    image
        .iter()
        .zip(reference)
        .flat_map(|(&x, &r)| {
            if !x.is_finite() {
                return [255, 0, 255];
            }
            let e = pixel_rel_mse(x, r).max(1e-12);
            let t = ((e.log10() + 4.0) / 4.0).clamp(0.0, 1.0);
            false_colour(t)
        })
        .collect()
}

/// The mean of `values` with the largest `DISCARD_FRACTION` of them left out, as `compare`
/// averages per-pixel relMSE (None when there are none).
pub fn trimmed_mean(mut values: Vec<f32>) -> Option<f64> {
    let kept = kept(&mut values, |&e| e);
    (!kept.is_empty()).then(|| kept.iter().map(|&e| e as f64).sum::<f64>() / kept.len() as f64)
}

/// The largest of `values` that `trimmed_mean` keeps (infinity when there are none), the
/// cut a trimmed sum over other figures of the same pixels uses.
pub fn trimmed_limit(mut values: Vec<f32>) -> f32 {
    if values.is_empty() {
        return f32::INFINITY;
    }
    kept(&mut values, |&e| e).iter().copied().fold(f32::NEG_INFINITY, f32::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_images_have_zero_error() {
        let a = vec![Vec3::new(0.5, 1.0, 2.0); 100];
        let m = compare(&a, &a).unwrap();
        assert_eq!((m.rel_mse, m.rmse, m.mape, m.non_finite), (0.0, 0.0, 0.0, 0));
    }

    /// Noisy references of a flat image: the relMSE of the exact image against their mean
    /// is all reference noise, and the twin estimate accounts for it.
    #[test]
    fn twin_references_account_for_their_own_noise() {
        let mut rng = crate::core::math::Pcg32::new(1, 2);
        let truth = vec![Vec3::ONE; 20_000];
        let mut noisy = || -> Vec<Vec3> {
            truth.iter().map(|&t| t + Vec3::splat(0.2 * (rng.next_f32() - 0.5))).collect()
        };
        let (a, b) = (noisy(), noisy());
        let (mean, var) = twin_reference(&a, &b).unwrap();
        let m = compare_with_noise(&truth, &mean, Some(&var)).unwrap();
        // Each reference has variance 0.04/12 per channel; their mean half that.
        let expected = 0.02 / 12.0 / 1.01;
        assert!((m.rel_mse / expected - 1.0).abs() < 0.05, "{}", m.rel_mse);
        assert!(
            (m.rel_mse - m.reference_noise).abs() < 0.05 * expected,
            "{} against noise {}",
            m.rel_mse,
            m.reference_noise
        );
        assert_eq!(compare(&truth, &mean).unwrap().reference_noise, 0.0);
    }

    #[test]
    fn known_answers_for_a_constant_offset() {
        // Reference 1, image 1.1: (0.1)^2 / (1 + 0.01) per channel; RMSE 0.1; MAPE 0.1/1.01.
        let r = vec![Vec3::ONE; 1000];
        let x = vec![Vec3::splat(1.1); 1000];
        let m = compare(&x, &r).unwrap();
        assert!((m.rel_mse - 0.01 / 1.01).abs() < 1e-6, "{}", m.rel_mse);
        assert!((m.rmse - 0.1).abs() < 1e-6);
        assert!((m.mape - 0.1 / 1.01).abs() < 1e-6);
    }

    #[test]
    fn top_tenth_of_a_percent_is_discarded_and_non_finite_counted() {
        // 2000 pixels, two of them fireflies: both dropped (0.1% of 2000 = 2).
        let r = vec![Vec3::ONE; 2000];
        let mut x = r.clone();
        x[5] = Vec3::splat(1000.0);
        x[9] = Vec3::splat(500.0);
        let m = compare(&x, &r).unwrap();
        assert_eq!(m.rel_mse, 0.0);
        assert!(m.rmse > 1.0, "RMSE keeps them");
        // A third firefly is too many to drop.
        x[11] = Vec3::splat(2.0);
        assert!(compare(&x, &r).unwrap().rel_mse > 0.0);
        x[12] = Vec3::splat(f32::NAN);
        assert_eq!(compare(&x, &r).unwrap().non_finite, 1);
    }

    #[test]
    fn black_reference_uses_the_epsilon() {
        let m = compare(&[Vec3::splat(0.1)], &[Vec3::ZERO]).unwrap();
        assert!((m.rel_mse - 0.01 / 0.01).abs() < 1e-6);
        assert!(compare(&[Vec3::ZERO], &[Vec3::ZERO; 2]).is_err());
    }

    #[test]
    fn heatmap_marks_non_finite_in_magenta() {
        let h = heatmap(&[Vec3::ONE, Vec3::splat(f32::INFINITY)], &[Vec3::ONE, Vec3::ONE]);
        assert_eq!(&h[3..], &[255, 0, 255]);
        assert_eq!(&h[..3], &false_colour(0.0));
    }
}
