//! The MIP chain's downsampling: each level half as wide and high as the one above, rounded
//! up, each of its texels the exact area-weighted mean of the texels it covers (a box filter
//! that stays exact for odd sizes: 5 texels become 3, each the mean over 5/3 of a texel). So
//! every level has the image's mean, and a level's texel is what a footprint of its size
//! averages.

use super::texture::Level;
use glam::Vec3;

/// The next level of the chain below `level`, or None when it is one texel.
pub fn half_size(level: &Level) -> Option<Level> {
    if level.width == 1 && level.height == 1 {
        return None;
    }
    let (w, h) = (level.width.div_ceil(2), level.height.div_ceil(2));
    let across = weights(level.width, w);
    let down = weights(level.height, h);
    // Rows first (each source row to w texels), then columns.
    let mut rows = vec![Vec3::ZERO; w * level.height];
    for y in 0..level.height {
        let src = &level.texels[y * level.width..(y + 1) * level.width];
        for (x, taps) in across.iter().enumerate() {
            rows[y * w + x] = taps.iter().map(|&(i, wt)| src[i] * wt).sum();
        }
    }
    let mut texels = vec![Vec3::ZERO; w * h];
    for (y, taps) in down.iter().enumerate() {
        for x in 0..w {
            texels[y * w + x] = taps.iter().map(|&(i, wt)| rows[i * w + x] * wt).sum();
        }
    }
    Some(Level { width: w, height: h, texels })
}

/// For each of `m` output texels over `n` input texels (m = n, or m = n / 2 rounded up), the
/// input texels it covers and their weights (their overlap with it over its width).
fn weights(n: usize, m: usize) -> Vec<Vec<(usize, f32)>> {
    let scale = n as f64 / m as f64;
    (0..m)
        .map(|j| {
            let (lo, hi) = (j as f64 * scale, (j + 1) as f64 * scale);
            let first = lo.floor() as usize;
            let last = (hi.ceil() as usize).min(n);
            (first..last)
                .filter_map(|i| {
                    let overlap = hi.min(i as f64 + 1.0) - lo.max(i as f64);
                    (overlap > 1e-12).then(|| (i, (overlap / scale) as f32))
                })
                .collect()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::material::Texture;
    use crate::core::math::Pcg32;

    fn random_texture(w: usize, h: usize, seed: u64) -> Texture {
        let mut rng = Pcg32::new(seed, 3);
        let texels = (0..w * h)
            .map(|_| Vec3::new(rng.next_f32(), rng.next_f32() * 4.0, rng.next_f32().powi(8)))
            .collect();
        Texture::from_linear(w, h, texels)
    }

    /// Every level of the chain has the image's mean, for even, odd and one-texel sizes; the
    /// chain ends at 1 x 1 after ceil(log2(largest side)) halvings.
    #[test]
    fn every_level_has_the_images_mean() {
        for (w, h) in [(64, 64), (37, 11), (1, 1), (5, 1), (1, 9), (256, 3), (1000, 7)] {
            let t = random_texture(w, h, (w * 31 + h) as u64);
            let mean = t.average();
            let levels = t.levels();
            let expected = (w.max(h) as f64).log2().ceil() as usize + 1;
            assert_eq!(levels.len(), expected, "{w}x{h}");
            let last = levels.last().unwrap();
            assert_eq!((last.width, last.height), (1, 1));
            for (k, l) in levels.iter().enumerate() {
                let m = l.texels.iter().fold(Vec3::ZERO, |a, &b| a + b) / l.texels.len() as f32;
                assert!(
                    (m - mean).abs().max_element() < 1e-4 * (1.0 + mean.max_element()),
                    "{w}x{h} level {k}: {m} against {mean}"
                );
            }
        }
    }

    /// Even sizes take the plain 2 x 2 box; an odd row of 3 becomes 2 texels of 1.5 each.
    #[test]
    fn the_box_covers_exact_areas() {
        let t = Texture::from_linear(4, 2, (0..8).map(|i| Vec3::splat(i as f32)).collect());
        let l1 = &t.levels()[1];
        assert_eq!(l1.texels, vec![Vec3::splat(2.5), Vec3::splat(4.5)]);
        let t =
            Texture::from_linear(3, 1, vec![Vec3::splat(0.0), Vec3::splat(3.0), Vec3::splat(6.0)]);
        let l1 = &t.levels()[1];
        assert_eq!((l1.width, l1.height), (2, 1));
        assert!((l1.texels[0].x - 1.0).abs() < 1e-6 && (l1.texels[1].x - 5.0).abs() < 1e-6);
    }
}
