//! Image textures: JPEG or PNG through `image`, decoded from sRGB to linear, sampled
//! bilinearly with repeat wrapping.

use crate::core::color::srgb_to_linear;
use glam::{Vec2, Vec3};
use std::path::Path;

#[derive(Clone, Debug)]
pub struct Texture {
    pub width: usize,
    pub height: usize,
    /// Linear RGB texels, row 0 at the top of the image.
    texels: Vec<Vec3>,
    average: Vec3,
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

    /// A texture from linear texels (row-major, row 0 at the top).
    pub fn from_linear(width: usize, height: usize, texels: Vec<Vec3>) -> Texture {
        assert_eq!(texels.len(), width * height);
        let sum = texels.iter().fold(Vec3::ZERO, |a, &b| a + b);
        let average = sum / texels.len().max(1) as f32;
        Texture { width, height, texels, average }
    }

    pub fn average(&self) -> Vec3 {
        self.average
    }

    #[inline]
    fn texel(&self, x: i64, y: i64) -> Vec3 {
        let x = x.rem_euclid(self.width as i64) as usize;
        let y = y.rem_euclid(self.height as i64) as usize;
        self.texels[y * self.width + x]
    }

    /// Bilinear lookup with repeat wrapping; v = 0 is the bottom row of the image.
    #[inline]
    pub fn sample(&self, uv: Vec2) -> Vec3 {
        if !uv.is_finite() {
            return self.average;
        }
        let u = uv.x - uv.x.floor();
        let v = uv.y - uv.y.floor();
        let x = u * self.width as f32 - 0.5;
        let y = (1.0 - v) * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let a = self.texel(x0, y0).lerp(self.texel(x0 + 1, y0), fx);
        let b = self.texel(x0, y0 + 1).lerp(self.texel(x0 + 1, y0 + 1), fx);
        a.lerp(b, fy)
    }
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
}
