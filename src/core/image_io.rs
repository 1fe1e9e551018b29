//! Writing and reading images: linear float EXR, and sRGB-encoded 8-bit PNG with exposure
//! (the encoding is [`crate::core::color::to_srgb8`]).

use crate::core::color::to_srgb8;
use glam::Vec3;
use std::path::Path;

/// Writes `pixels` (linear radiance, row-major from the top) to `path`: EXR keeps the linear
/// floats, PNG gets the sRGB-encoded, clamped image. The format follows the extension.
pub fn write_image(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[Vec3],
    exposure: f32,
) -> Result<(), String> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let result = match ext.as_deref() {
        Some("exr") => {
            let data: Vec<f32> = pixels.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
            let img =
                image::Rgb32FImage::from_raw(width, height, data).ok_or("image size mismatch")?;
            image::DynamicImage::ImageRgb32F(img).save(path)
        }
        Some("png") => {
            let img = image::RgbImage::from_raw(width, height, to_srgb8(pixels, exposure))
                .ok_or("image size mismatch")?;
            img.save(path)
        }
        _ => {
            return Err(format!("{}: output must end in .png or .exr", path.display()));
        }
    };
    result.map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Reads an EXR (or any format `image` decodes) as linear RGB floats.
pub fn read_linear_image(path: &Path) -> Result<(u32, u32, Vec<Vec3>), String> {
    let img = image::open(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let rgb = img.to_rgb32f();
    let pixels = rgb.pixels().map(|p| Vec3::new(p[0], p[1], p[2])).collect();
    Ok((rgb.width(), rgb.height(), pixels))
}

/// Reads an image of radiance as linear RGB floats: EXR and Radiance HDR as they are, 8-
/// and 16-bit formats (PNG, JPEG) decoded from sRGB, as Mitsuba reads them.
pub fn read_radiance_image(path: &Path) -> Result<(u32, u32, Vec<Vec3>), String> {
    let img = image::open(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let float = matches!(img.color(), image::ColorType::Rgb32F | image::ColorType::Rgba32F);
    let rgb = img.to_rgb32f();
    let decode = |c: f32| if float { c } else { crate::core::color::srgb_to_linear(c) };
    let pixels = rgb.pixels().map(|p| Vec3::new(decode(p[0]), decode(p[1]), decode(p[2])));
    Ok((rgb.width(), rgb.height(), pixels.collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exr_round_trips_linear_values() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x.exr");
        let px = vec![Vec3::new(0.0, 1.5, 100.0), Vec3::new(0.25, 0.5, 0.75)];
        write_image(&path, 2, 1, &px, 0.0).unwrap();
        let (w, h, back) = read_linear_image(&path).unwrap();
        assert_eq!((w, h), (2, 1));
        assert_eq!(back, px);
    }

    #[test]
    fn unknown_extension_is_an_error() {
        assert!(write_image(Path::new("/tmp/x.bmp"), 1, 1, &[Vec3::ZERO], 0.0).is_err());
    }
}
