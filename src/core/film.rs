//! The film: per-pixel sums of radiance samples (and of their squares, for variance), from
//! which the mean image is read.

use glam::Vec3;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelSum {
    pub sum: Vec3,
    pub sum_sq: Vec3,
    pub count: u32,
}

impl PixelSum {
    #[inline]
    pub fn add(&mut self, l: Vec3) {
        self.sum += l;
        self.sum_sq += l * l;
        self.count += 1;
    }

    #[inline]
    pub fn mean(&self) -> Vec3 {
        if self.count == 0 { Vec3::ZERO } else { self.sum / self.count as f32 }
    }

    /// The variance of the mean per channel: the samples' unbiased variance over their
    /// count (None with fewer than two samples).
    pub fn mean_variance(&self) -> Option<Vec3> {
        (self.count >= 2).then(|| {
            let k = self.count as f32;
            ((self.sum_sq - self.sum * (self.sum / k)) / (k - 1.0)).max(Vec3::ZERO) / k
        })
    }

    /// Adds another pixel's samples to these.
    #[inline]
    pub fn merge(&mut self, other: &PixelSum) {
        self.sum += other.sum;
        self.sum_sq += other.sum_sq;
        self.count += other.count;
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<PixelSum>,
}

impl Film {
    pub fn new(width: u32, height: u32) -> Film {
        Film { width, height, pixels: vec![PixelSum::default(); width as usize * height as usize] }
    }

    #[inline]
    pub fn pixel_mut(&mut self, x: u32, y: u32) -> &mut PixelSum {
        &mut self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// The mean radiance of every pixel, row-major from the top.
    pub fn image(&self) -> Vec<Vec3> {
        self.pixels.iter().map(PixelSum::mean).collect()
    }

    /// Number of pixels whose mean is NaN or infinite.
    pub fn non_finite_count(&self) -> usize {
        self.pixels.iter().filter(|p| !p.mean().is_finite()).count()
    }
}
