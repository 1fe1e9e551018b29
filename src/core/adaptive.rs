//! Adaptive sampling: which pixels the next uniform pass samples. A pixel's share of the
//! image's relMSE is e = v / n for n samples of (relative) variance v, and one more sample
//! there lowers it by about v / n^2: the pass samples the pixels where that gain is not far
//! below the image's typical gain, so that over the passes the samples go where they lower
//! the image's error most (n proportional to the noise's standard deviation, the allocation
//! of least total error for a number of samples). A pixel's v is read from the 24 pixels
//! around it (their `noise::pixel_errors` times their sample counts), never from its own
//! samples: a rule that stops sampling a pixel because its own samples agree keeps the
//! pixels that have not yet met their rare bright paths dark (the frosted ball's image read
//! 0.23% low in 10 s). So the pixels around a noisy one are sampled too, as Cycles grows its
//! unconverged mask by a pixel, and each pixel's mean stays unbiased: how many samples it
//! gets does not depend on their values. Every pixel has [`MIN_SAMPLES`] before any is
//! passed over.

use crate::core::film::Film;
use crate::core::metrics::trimmed_mean;
use crate::core::noise::pixel_errors;
use rayon::prelude::*;

/// How far a pixel's neighbourhood reaches (2: the 5 x 5 pixels around it, itself left
/// out). A pixel's own variance estimate rests on one firefly or none; over 3 x 3 the
/// allocation followed the fireflies, and the path-traced box came out 5% worse than
/// uniform at 30 s.
const NEIGHBOURHOOD: usize = 2;

/// No pixel falls below 1/LEAST_SHARE of the samples the most sampled pixel has. A noise
/// estimate cannot see the rare bright paths a pixel has not met yet (a path-traced caustic),
/// and with no floor the path tracer gave the ring's quiet-looking pixels 16 samples while
/// others took 8000: the image came out 1.3% dark at 30 s, its trimmed relMSE a third of
/// uniform sampling's.
pub const LEAST_SHARE: u32 = 4;

/// Uniform samples every pixel gets before adaptive sampling passes any over.
pub const MIN_SAMPLES: u32 = 16;

/// A pixel is passed over while its gain is below this fraction of the image's mean gain
/// (the largest 0.1% of gains left out of the mean, as relMSE leaves out its fireflies).
/// With noise even across the image the neighbourhoods' gains rarely fall that low, so such
/// an image is sampled as uniformly as without adaptive sampling.
pub const SKIP_BELOW: f32 = 0.25;

/// The pixels the next pass samples (row-major, true: sampled), from the film so far; None
/// when every pixel is (some pixel has fewer than `MIN_SAMPLES`, or no pixel has an error
/// estimate yet).
pub fn pixels_to_sample(film: &Film) -> Option<Vec<bool>> {
    let (w, h) = (film.width as usize, film.height as usize);
    if film.pixels.iter().any(|p| p.count < MIN_SAMPLES) {
        return None;
    }
    // Each pixel's relative variance a sample.
    let variance: Vec<Option<f32>> = pixel_errors(film)
        .into_iter()
        .zip(&film.pixels)
        .map(|(e, p)| e.map(|e| e * p.count as f32))
        .collect();
    let gain: Vec<Option<f32>> = (0..w * h)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let (mut sum, mut n) = (0.0f32, 0u32);
            let r = NEIGHBOURHOOD;
            for ny in y.saturating_sub(r)..(y + r + 1).min(h) {
                for nx in x.saturating_sub(r)..(x + r + 1).min(w) {
                    if let (true, Some(v)) = (ny * w + nx != i, variance[ny * w + nx]) {
                        sum += v;
                        n += 1;
                    }
                }
            }
            let count = film.pixels[i].count as f32;
            (n > 0).then(|| sum / n as f32 / (count * count))
        })
        .collect();
    let typical = trimmed_mean(gain.iter().flatten().copied().collect())? as f32;
    let threshold = SKIP_BELOW * typical;
    let most = film.pixels.iter().map(|p| p.count).max().unwrap_or(0);
    // A pixel whose neighbours have no estimate (non-finite sums) is sampled, and so is one
    // that has fallen to a `LEAST_SHARE` of the most samples any pixel has.
    Some(
        gain.iter()
            .zip(&film.pixels)
            .map(|(g, p)| g.is_none_or(|g| g >= threshold) || p.count * LEAST_SHARE <= most)
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::rng::Pcg32;
    use glam::Vec3;

    /// A film of `k` samples a pixel, noise of standard deviation `sigma(x, y)` about 0.5.
    fn noisy_film(k: u32, sigma: impl Fn(u32, u32) -> f32) -> Film {
        let mut rng = Pcg32::new(5, 9);
        let mut film = Film::new(64, 64);
        for y in 0..64 {
            for x in 0..64 {
                let s = sigma(x, y);
                let p = film.pixel_mut(x, y);
                for i in 0..k {
                    let u = 2.0 * rng.next_f32() - 1.0;
                    p.add_numbered(Vec3::splat(0.5 + s * 3f32.sqrt() * u), i);
                }
            }
        }
        film
    }

    #[test]
    fn every_pixel_is_sampled_until_it_has_the_minimum() {
        let film = noisy_film(MIN_SAMPLES - 1, |x, _| if x < 8 { 1.0 } else { 0.01 });
        assert_eq!(pixels_to_sample(&film), None);
    }

    /// Even noise: nearly every pixel is sampled, as a uniform pass would (98% at 32 samples).
    #[test]
    fn even_noise_is_sampled_as_uniformly_as_without() {
        let film = noisy_film(32, |_, _| 0.1);
        let mask = pixels_to_sample(&film).unwrap();
        let share = mask.iter().filter(|&&m| m).count() as f64 / mask.len() as f64;
        assert!(share > 0.97, "{share}");
    }

    /// A noisy patch on a quiet image: the patch and the two pixels around it are sampled,
    /// the rest passed over.
    #[test]
    fn the_noisy_patch_and_its_border_are_sampled() {
        let patch = |x: u32, y: u32| (20..30).contains(&x) && (20..30).contains(&y);
        let film = noisy_film(32, |x, y| if patch(x, y) { 0.5 } else { 0.005 });
        let mask = pixels_to_sample(&film).unwrap();
        for y in 0..64u32 {
            for x in 0..64u32 {
                let m = mask[(y * 64 + x) as usize];
                let near = (18..32).contains(&x) && (18..32).contains(&y);
                assert_eq!(m, near, "({x}, {y})");
            }
        }
    }

    /// A pixel's own samples never decide whether it is sampled: a firefly in one pixel of
    /// a quiet image changes the decision for its neighbours, not for itself.
    #[test]
    fn a_pixels_own_samples_do_not_decide_for_it() {
        let quiet = noisy_film(32, |x, _| if x < 32 { 0.005 } else { 0.2 });
        let mut bright = quiet.clone();
        let p = bright.pixel_mut(10, 10);
        p.sum += Vec3::splat(50.0);
        p.top.sum += Vec3::splat(50.0);
        let (a, b) = (pixels_to_sample(&quiet).unwrap(), pixels_to_sample(&bright).unwrap());
        assert_eq!(a[10 * 64 + 10], b[10 * 64 + 10]);
        assert!(!a[10 * 64 + 11] && b[10 * 64 + 11], "the neighbours of a firefly are sampled");
    }
}
