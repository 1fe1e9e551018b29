//! Colour helpers shared by the renderer, the image writers and the viewers: Rec. 709
//! luminance, the sRGB transfer functions in both directions, the tone mapping of linear
//! radiance to displayed 8-bit sRGB, and a false-colour ramp for scalar maps.

use glam::Vec3;

/// Rec. 709 luminance of a linear RGB colour.
#[inline]
pub fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// The sRGB opto-electronic transfer function.
pub fn linear_to_srgb(v: f32) -> f32 {
    if v <= 0.003_130_8 { v * 12.92 } else { 1.055 * v.powf(1.0 / 2.4) - 0.055 }
}

/// The sRGB electro-optical transfer function.
pub fn srgb_to_linear(v: f32) -> f32 {
    if v <= 0.04045 { v / 12.92 } else { ((v + 0.055) / 1.055).powf(2.4) }
}

/// A linear channel value as displayed: clamped to [0, 1] (NaN and infinities to 0) and
/// sRGB-encoded.
#[inline]
pub fn display_srgb(v: f32) -> f32 {
    if v.is_finite() { linear_to_srgb(v.clamp(0.0, 1.0)) } else { 0.0 }
}

/// A linear channel value as displayed in 8 bits: `(display_srgb(v) * 255 + 0.5) as u8`
/// exactly, read from a table instead of computed with a `powf` (a viewer encodes every pixel
/// of every frame).
#[inline]
pub fn display_srgb8(v: f32) -> u8 {
    // NaN, infinities, negatives and both zeros show as 0.
    if !(v.is_finite() && v > 0.0) {
        return 0;
    }
    let t = srgb8_table();
    let v = v.min(1.0);
    // The bucket of v's top bits shows at most v's value and holds at most one threshold.
    let k = t.bucket_start[(v.to_bits() >> Srgb8Table::SHIFT) as usize];
    k + u8::from(t.thresholds[k as usize] <= v)
}

/// The slow definition `display_srgb8` matches.
fn display_srgb8_by_formula(v: f32) -> u8 {
    (display_srgb(v) * 255.0 + 0.5) as u8
}

struct Srgb8Table {
    /// thresholds[k]: the smallest linear value shown as k + 1 or more (k = 0..255), and
    /// infinity after them.
    thresholds: [f32; 256],
    /// The value shown for the smallest float of each bucket: the floats in [0, 1] whose bits
    /// agree above bit 15 (a bucket is 1/256 of its value wide, narrower than a step).
    bucket_start: Vec<u8>,
}

impl Srgb8Table {
    const SHIFT: u32 = 15;
}

/// The thresholds found by bisecting the positive floats (ordered as their bits are) with
/// the formula itself, so the table agrees with it wherever the formula is monotonic.
fn srgb8_table() -> &'static Srgb8Table {
    static TABLE: std::sync::OnceLock<Srgb8Table> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let thresholds: [f32; 256] = std::array::from_fn(|i| {
            if i == 255 {
                return f32::INFINITY;
            }
            let k = i as u8 + 1;
            let (mut lo, mut hi) = (0u32, 1f32.to_bits());
            // Invariant: lo shows below k, hi shows k or more.
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                if display_srgb8_by_formula(f32::from_bits(mid)) >= k {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            f32::from_bits(hi)
        });
        let buckets = (1f32.to_bits() >> Srgb8Table::SHIFT) as usize + 1;
        let bucket_start = (0..buckets)
            .map(|b| {
                let v = f32::from_bits((b as u32) << Srgb8Table::SHIFT);
                thresholds.partition_point(|&t| t <= v) as u8
            })
            .collect();
        Srgb8Table { thresholds, bucket_start }
    })
}

/// Tone maps linear radiance to 8-bit sRGB: scale by 2^exposure, clamp to [0, 1], encode.
pub fn to_srgb8(pixels: &[Vec3], exposure: f32) -> Vec<u8> {
    encode(pixels, exposure, 3)
}

/// `to_srgb8` with an opaque alpha byte after each pixel (a texture's RGBA8).
pub fn to_srgba8(pixels: &[Vec3], exposure: f32) -> Vec<u8> {
    encode(pixels, exposure, 4)
}

/// `stride` bytes per pixel: its three channels and, with four, an opaque alpha.
fn encode(pixels: &[Vec3], exposure: f32, stride: usize) -> Vec<u8> {
    let scale = 2f32.powf(exposure);
    let mut out = vec![255u8; pixels.len() * stride];
    for (o, p) in out.chunks_exact_mut(stride).zip(pixels) {
        let c = *p * scale;
        o[0] = display_srgb8(c.x);
        o[1] = display_srgb8(c.y);
        o[2] = display_srgb8(c.z);
    }
    out
}

/// A perceptually ordered colour ramp (dark blue, purple, orange, pale yellow) for t in [0, 1].
pub fn false_colour(t: f32) -> [u8; 3] {
    const STOPS: [[f32; 3]; 5] = [
        [0.05, 0.03, 0.25],
        [0.45, 0.10, 0.55],
        [0.85, 0.30, 0.30],
        [0.98, 0.65, 0.10],
        [0.99, 0.98, 0.70],
    ];
    let x = t.clamp(0.0, 1.0) * (STOPS.len() - 1) as f32;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let f = x - i as f32;
    let c = Vec3::from(STOPS[i]).lerp(Vec3::from(STOPS[i + 1]), f);
    [c.x, c.y, c.z].map(|v| (v * 255.0 + 0.5) as u8)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn png_is_srgb_encoded_and_clamped() {
        let v = to_srgb8(&[Vec3::new(0.0, 0.2158605, 7.0), Vec3::splat(f32::NAN)], 0.0);
        assert_eq!(&v[..3], &[0, 128, 255]);
        assert_eq!(&v[3..], &[0, 0, 0]);
        // One stop of exposure doubles the linear value.
        let w = to_srgb8(&[Vec3::splat(0.2158605 / 2.0)], 1.0);
        assert_eq!(w[0], 128);
        let rgba = to_srgba8(&[Vec3::new(0.0, 0.2158605, 7.0)], 0.0);
        assert_eq!(rgba, [0, 128, 255, 255]);
    }

    #[test]
    fn the_threshold_encoding_equals_the_formula() {
        // Every float in [0, 1] whose bits are a multiple of 97 apart (over ten million),
        // the thresholds and their neighbours, and the values beyond the range.
        let mut values: Vec<f32> = (0..=1f32.to_bits()).step_by(97).map(f32::from_bits).collect();
        for t in &srgb8_table().thresholds[..255] {
            let b = t.to_bits();
            values.extend([b - 1, b, b + 1].map(f32::from_bits));
        }
        values.extend([-1.0, -0.0, 1.0, 1.5, 1e30, f32::INFINITY, f32::NEG_INFINITY, f32::NAN]);
        for v in values {
            assert_eq!(display_srgb8(v), display_srgb8_by_formula(v), "at {v:e}");
        }
    }

    #[test]
    fn srgb_decoding() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        assert!((srgb_to_linear(0.5) - 0.214).abs() < 1e-3);
    }
}
