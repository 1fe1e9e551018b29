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

/// Tone maps linear radiance to 8-bit sRGB: scale by 2^exposure, clamp to [0, 1], encode.
pub fn to_srgb8(pixels: &[Vec3], exposure: f32) -> Vec<u8> {
    let scale = 2f32.powf(exposure);
    pixels
        .iter()
        .flat_map(|p| {
            let c = *p * scale;
            [c.x, c.y, c.z].map(|v| (display_srgb(v) * 255.0 + 0.5) as u8)
        })
        .collect()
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
    }

    #[test]
    fn srgb_decoding() {
        assert_eq!(srgb_to_linear(0.0), 0.0);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
        assert!((srgb_to_linear(0.5) - 0.214).abs() < 1e-3);
    }
}
