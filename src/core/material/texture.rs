//! Image textures: JPEG or PNG through `image`, decoded from sRGB to linear, with their MIP
//! chain (built once when the scene is compiled, shared by every material that reads the
//! file) and bilinear lookups with repeat wrapping in any level. The filtered lookups that
//! choose levels by a footprint are in `texture_filter`.

use super::mip::half_size;
use crate::core::color::srgb_to_linear;
use glam::{Vec2, Vec3};
use std::path::Path;
use std::time::{Duration, Instant};

#[derive(Clone, Debug)]
pub struct Texture {
    pub width: usize,
    pub height: usize,
    /// Level 0 (the image) first, each next one half as wide and high (rounded up), down to
    /// 1 x 1.
    levels: Vec<Level>,
    average: Vec3,
    /// How long the MIP chain took to build.
    pub build_time: Duration,
}

/// One level of a MIP chain: linear RGB texels, row-major, row 0 at the top of the image.
#[derive(Clone, Debug)]
pub struct Level {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<Vec3>,
}

/// A JPEG must end with its end-of-image marker: the decoder would otherwise fill the
/// missing part of a truncated file with grey, silently.
fn check_not_truncated(path: &Path) -> Result<(), String> {
    let bytes =
        std::fs::read(path).map_err(|e| format!("cannot open texture {}: {e}", path.display()))?;
    if bytes.starts_with(&[0xFF, 0xD8]) {
        let tail = &bytes[bytes.len().saturating_sub(64)..];
        if !tail.windows(2).any(|w| w == [0xFF, 0xD9]) {
            return Err(format!(
                "texture {} is a truncated JPEG (no end-of-image marker)",
                path.display()
            ));
        }
    }
    Ok(())
}

impl Texture {
    /// Loads and linearises an image file; the error says what is wrong with it.
    pub fn load(path: &Path) -> Result<Texture, String> {
        check_not_truncated(path)?;
        let img = image::ImageReader::open(path)
            .map_err(|e| format!("cannot open texture {}: {e}", path.display()))?
            .with_guessed_format()
            .map_err(|e| format!("cannot read texture {}: {e}", path.display()))?
            .decode()
            .map_err(|e| format!("cannot decode texture {}: {e}", path.display()))?;
        if img.width() == 0 || img.height() == 0 {
            return Err(format!("texture {} has zero size", path.display()));
        }
        let rgb = img.to_rgb32f();
        let texels = rgb
            .pixels()
            .map(|p| Vec3::new(srgb_to_linear(p[0]), srgb_to_linear(p[1]), srgb_to_linear(p[2])))
            .collect();
        Ok(Texture::from_linear(rgb.width() as usize, rgb.height() as usize, texels))
    }

    /// A texture from linear texels (row-major, row 0 at the top), with its MIP chain.
    pub fn from_linear(width: usize, height: usize, texels: Vec<Vec3>) -> Texture {
        assert_eq!(texels.len(), width * height);
        let start = Instant::now();
        let sum = texels.iter().fold(Vec3::ZERO, |a, &b| a + b);
        let average = sum / texels.len().max(1) as f32;
        let mut levels = vec![Level { width, height, texels }];
        while let Some(next) = levels.last().and_then(half_size) {
            levels.push(next);
        }
        Texture { width, height, levels, average, build_time: start.elapsed() }
    }

    pub fn average(&self) -> Vec3 {
        self.average
    }

    /// The MIP chain, level 0 (the image) first.
    pub fn levels(&self) -> &[Level] {
        &self.levels
    }

    /// Bytes the texels of every level take.
    pub fn memory(&self) -> usize {
        self.levels.iter().map(|l| l.texels.len() * std::mem::size_of::<Vec3>()).sum()
    }

    /// Bilinear lookup in the image itself (no footprint: the lookup `texture_filter =
    /// "nearest"` keeps); v = 0 is the bottom row of the image.
    #[inline]
    pub fn sample(&self, uv: Vec2) -> Vec3 {
        if !uv.is_finite() {
            return self.average;
        }
        self.levels[0].bilinear(uv)
    }
}

impl Level {
    /// Bilinear lookup with repeat wrapping; v = 0 is the bottom row. `uv` must be finite.
    #[inline]
    pub fn bilinear(&self, uv: Vec2) -> Vec3 {
        let (x0, x1, fx) = wrapped_pair(uv.x, self.width);
        let (y0, y1, fy) = wrapped_pair(1.0 - uv.y, self.height);
        let row = |y: usize| &self.texels[y * self.width..(y + 1) * self.width];
        let (r0, r1) = (row(y0), row(y1));
        let a = r0[x0].lerp(r0[x1], fx);
        let b = r1[x0].lerp(r1[x1], fx);
        a.lerp(b, fy)
    }

    /// The mean of the bilinear interpolant over a box `width` texels wide on each axis (at
    /// most 2) centred at `uv`: what a pixel's box filter reads of a magnified texture,
    /// where a point lookup reads the ramp between two texels wherever it fell. Each texel's
    /// weight is the integral of its tent over the box, separable in the two axes.
    pub fn box_mean(&self, uv: Vec2, width: Vec2) -> Vec3 {
        if width.max_element() < MIN_BOX_WIDTH {
            return self.bilinear(uv);
        }
        let s = (uv.x - uv.x.floor()) * self.width as f32 - 0.5;
        let t = (1.0 - (uv.y - uv.y.floor())) * self.height as f32 - 0.5;
        let (x0, wx) = tent_box_weights(s, width.x);
        let (y0, wy) = tent_box_weights(t, width.y);
        let (w, h) = (self.width as i64, self.height as i64);
        // Wrapped, with the integer division only at a seam.
        let wrap = |x: i64, n: i64| if (0..n).contains(&x) { x } else { x.rem_euclid(n) };
        let columns: [usize; 4] = std::array::from_fn(|i| wrap(x0 + i as i64, w) as usize);
        let mut sum = Vec3::ZERO;
        for (j, &b) in (0i64..).zip(&wy) {
            if b == 0.0 {
                continue;
            }
            let row = wrap(y0 + j, h) as usize * self.width;
            let row = &self.texels[row..row + self.width];
            let mut along = Vec3::ZERO;
            for (&x, &a) in columns.iter().zip(&wx) {
                along += row[x] * a;
            }
            sum += along * b;
        }
        sum
    }

    /// The texel at column `x` and row `y` from the top, both wrapped.
    #[inline]
    pub fn texel(&self, x: i64, y: i64) -> Vec3 {
        let (w, h) = (self.width as i64, self.height as i64);
        self.texels[(y.rem_euclid(h) * w + x.rem_euclid(w)) as usize]
    }
}

/// The narrowest box `Level::box_mean` integrates over, in texels: below it on both axes a
/// lookup is the bilinear one (a zero footprint reads as "nearest" does).
const MIN_BOX_WIDTH: f32 = 1e-3;

/// The first of four texels along an axis and each one's share of the mean of the bilinear
/// interpolant over the box `width` texels wide centred at `s` (texel i's centre at i): the
/// integral of its tent over the box, over the box's width (the weights' sum). A width under `MIN_BOX_WIDTH`
/// reads as that (the bilinear weights, within rounding).
#[inline]
fn tent_box_weights(s: f32, width: f32) -> (i64, [f32; 4]) {
    /// The integral of the tent max(0, 1 - |x|) from -infinity to `x`.
    fn ramp(x: f32) -> f32 {
        let x = x.clamp(-1.0, 1.0);
        if x <= 0.0 { 0.5 * (x + 1.0) * (x + 1.0) } else { 1.0 - 0.5 * (1.0 - x) * (1.0 - x) }
    }
    let w = width.clamp(MIN_BOX_WIDTH, 2.0);
    // Relative to the texel below `s`, so that a narrow box stays resolved in a wide image
    // (at s = 16384 an f32 steps by 2e-3 texels).
    let base = s.floor();
    let (lo, hi) = (s - base - 0.5 * w, s - base + 0.5 * w);
    let first = lo.floor();
    let mut weights = [0.0; 4];
    for (k, weight) in weights.iter_mut().enumerate() {
        let i = first + k as f32;
        *weight = ramp(hi - i) - ramp(lo - i);
    }
    // The weights sum to the width; divided by their own sum they keep a constant constant
    // where the differences of a narrow box round.
    let sum: f32 = weights.iter().sum();
    let weights = if sum > 0.0 { weights.map(|x| x / sum) } else { [0.0, 1.0, 0.0, 0.0] };
    (base as i64 + first as i64, weights)
}

/// The two texel columns (or rows) of `n` that a bilinear lookup at the repeating coordinate
/// `t` blends, and the weight of the second: no integer division, as texture lookups are a
/// measurable share of a photon-mapped preview.
#[inline]
fn wrapped_pair(t: f32, n: usize) -> (usize, usize, f32) {
    let x = (t - t.floor()) * n as f32 - 0.5;
    let x0 = x.floor();
    let f = x - x0;
    // x lies in [-0.5, n - 0.5] (t - floor(t) may round up to 1), so x0 in [-1, n - 1].
    let x0 = (x0 as i64).clamp(-1, n as i64 - 1);
    let first = if x0 < 0 { n - 1 } else { x0 as usize };
    let second = if x0 + 1 >= n as i64 { 0 } else { (x0 + 1) as usize };
    (first, second, f)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_by_two() -> Texture {
        // top row: red, green; bottom row: blue, white
        Texture::from_linear(2, 2, vec![Vec3::X, Vec3::Y, Vec3::Z, Vec3::ONE])
    }

    #[test]
    fn texel_centres_return_texels() {
        let t = two_by_two();
        assert!((t.sample(Vec2::new(0.25, 0.75)) - Vec3::X).length() < 1e-6);
        assert!((t.sample(Vec2::new(0.75, 0.75)) - Vec3::Y).length() < 1e-6);
        assert!((t.sample(Vec2::new(0.25, 0.25)) - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn bilinear_midpoint_and_repeat() {
        let t = two_by_two();
        let mid = t.sample(Vec2::new(0.5, 0.75));
        assert!((mid - Vec3::new(0.5, 0.5, 0.0)).length() < 1e-6);
        // Repeat wrapping: u + 1 and u - 3 give the same colour.
        let a = t.sample(Vec2::new(0.3, 0.6));
        assert!((t.sample(Vec2::new(1.3, 0.6)) - a).length() < 1e-6);
        assert!((t.sample(Vec2::new(-2.7, -0.4)) - a).length() < 1e-5);
        // Wrapping blends across the seam: u = 0 is halfway between the last and first texel.
        assert!((t.sample(Vec2::new(0.0, 0.75)) - Vec3::new(0.5, 0.5, 0.0)).length() < 1e-6);
    }

    /// The box mean is the bilinear reconstruction's mean over the box: against a 200 x 200
    /// midpoint rule of bilinear lookups, on a random 7 x 5 texture, boxes from a hundredth
    /// of a texel to two, across the seam and at texel centres; a zero box is the bilinear
    /// lookup itself.
    #[test]
    fn the_box_mean_integrates_the_bilinear_reconstruction() {
        let (w, h) = (7usize, 5usize);
        let mut rng = crate::core::math::Pcg32::new(3, 4);
        let t =
            Texture::from_linear(w, h, (0..w * h).map(|_| Vec3::splat(rng.next_f32())).collect());
        let level = &t.levels()[0];
        let texel = Vec2::new(1.0 / w as f32, 1.0 / h as f32);
        for (uv, width) in [
            (Vec2::new(0.31, 0.62), Vec2::new(1.0, 1.0)),
            (Vec2::new(0.5 / 7.0, 0.5 / 5.0), Vec2::new(2.0, 0.3)),
            (Vec2::new(0.001, 0.999), Vec2::new(1.7, 1.7)),
            (Vec2::new(0.77, 0.13), Vec2::new(0.01, 1.2)),
        ] {
            let n = 200;
            let mut sum = Vec3::ZERO;
            for i in 0..n {
                for j in 0..n {
                    let f = (Vec2::new(i as f32, j as f32) + 0.5) / n as f32 - 0.5;
                    sum += level.bilinear(uv + f * width * texel);
                }
            }
            let want = sum / (n * n) as f32;
            let got = level.box_mean(uv, width);
            assert!((got - want).abs().max_element() < 1e-4, "{uv} {width}: {got} vs {want}");
        }
        let uv = Vec2::new(0.4, 0.3);
        assert_eq!(level.box_mean(uv, Vec2::ZERO), level.bilinear(uv));
        // A box of a thousandth of a texel far along a 16384-wide image, where an f32 steps
        // by two thousandths: the weights are taken relative to their texel.
        let wide = Texture::from_linear(16384, 1, vec![Vec3::splat(0.25); 16384]);
        let v = wide.levels()[0].box_mean(Vec2::new(0.99991, 0.5), Vec2::new(1e-3, 0.5));
        assert!((v - Vec3::splat(0.25)).abs().max_element() < 1e-6, "{v}");
    }

    /// Against the textbook lookup (integer wrap of each texel): a 5x3 texture, coordinates
    /// from far negative to far positive, at texel centres, edges and seams, and the
    /// coordinates whose fractional part rounds to 1.
    #[test]
    fn lookup_matches_integer_wrapping() {
        let (w, h) = (5usize, 3usize);
        let texels: Vec<Vec3> =
            (0..w * h).map(|i| Vec3::new(i as f32, (i * i) as f32, 1.0 / (1 + i) as f32)).collect();
        let t = Texture::from_linear(w, h, texels.clone());
        let texel = |x: i64, y: i64| {
            texels[y.rem_euclid(h as i64) as usize * w + x.rem_euclid(w as i64) as usize]
        };
        let textbook = |uv: Vec2| {
            let x = (uv.x - uv.x.floor()) * w as f32 - 0.5;
            let y = (1.0 - (uv.y - uv.y.floor())) * h as f32 - 0.5;
            let (x0, y0) = (x.floor(), y.floor());
            let (fx, fy) = (x - x0, y - y0);
            let (x0, y0) = (x0 as i64, y0 as i64);
            let a = texel(x0, y0).lerp(texel(x0 + 1, y0), fx);
            let b = texel(x0, y0 + 1).lerp(texel(x0 + 1, y0 + 1), fx);
            a.lerp(b, fy)
        };
        let mut rng = crate::core::math::Pcg32::new(11, 5);
        let mut uvs: Vec<Vec2> = (0..4000)
            .map(|_| Vec2::new(rng.next_f32() * 40.0 - 20.0, rng.next_f32() * 40.0 - 20.0))
            .collect();
        for k in -12..=12 {
            let c = k as f32 / 10.0;
            uvs.extend([Vec2::new(c, 0.5), Vec2::new(0.5, c), Vec2::splat(c)]);
        }
        uvs.extend([Vec2::splat(-1e-9), Vec2::new(-1e-9, 0.3), Vec2::splat(1e7)]);
        for uv in uvs {
            let (got, want) = (t.sample(uv), textbook(uv));
            assert!((got - want).length() <= 1e-4 * (1.0 + want.length()), "{uv}: {got} vs {want}");
        }
    }
}
