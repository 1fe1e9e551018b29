//! The film: per-pixel sums of radiance samples (and of their squares, for the spread the
//! pixel inspector shows), with the sums of the last two blocks of each pixel's sequence
//! apart (`noise`), from which the mean image and its estimated error are read.

use glam::Vec3;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelSum {
    pub sum: Vec3,
    pub sum_sq: Vec3,
    pub count: u32,
    /// The samples of the last two blocks of the pixel's sequence (`noise::block_of`): the
    /// top block reached, and the one before it.
    pub top: Block,
    pub below_top: Block,
}

/// The sum of a pixel's samples in one block of its sequence.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Block {
    pub level: u32,
    pub sum: Vec3,
    pub count: u32,
}

impl PixelSum {
    /// Adds a sample outside the pixel's numbered sequence (it counts in the mean only).
    #[inline]
    pub fn add(&mut self, l: Vec3) {
        self.sum += l;
        self.sum_sq += l * l;
        self.count += 1;
    }

    /// Adds sample number `index` of the pixel's sequence (a uniform sample, an iteration),
    /// kept in its block too (`noise::block_of`).
    #[inline]
    pub fn add_numbered(&mut self, l: Vec3, index: u32) {
        self.add(l);
        let level = crate::core::noise::block_of(index);
        self.add_to_block(Block { level, sum: l, count: 1 });
    }

    /// Counts `b` into the last two blocks: a higher block moves them on, a block below
    /// them is already in the sum.
    #[inline]
    fn add_to_block(&mut self, b: Block) {
        if b.count == 0 {
            return;
        }
        if b.level == self.top.level || self.top.count == 0 {
            self.top.level = b.level;
            self.top.sum += b.sum;
            self.top.count += b.count;
        } else if b.level > self.top.level {
            self.below_top =
                if b.level == self.top.level + 1 { self.top } else { Block::default() };
            self.top = b;
        } else if b.level + 1 == self.top.level {
            self.below_top.level = b.level;
            self.below_top.sum += b.sum;
            self.below_top.count += b.count;
        }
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
        // The lower block first: the higher may move this pixel's blocks on past it.
        self.add_to_block(other.below_top);
        self.add_to_block(other.top);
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
