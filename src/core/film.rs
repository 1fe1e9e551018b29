//! The film: per-pixel sums of radiance samples (and of their squares, for the spread the
//! pixel inspector shows), with the sums of the last three blocks of each pixel's sequence
//! apart (`noise`), from which the mean image and its estimated error are read.

use glam::Vec3;

#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelSum {
    pub sum: Vec3,
    pub sum_sq: Vec3,
    pub count: u32,
    /// The samples of the last three blocks of the pixel's sequence (`noise::block_of`):
    /// the top block reached, the one before it, and the one before that.
    pub top: Block,
    pub below_top: Block,
    pub two_below_top: Block,
    /// The samples of odd number, for the split into alternate samples (`Film::iterations`).
    pub odd: Block,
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
        if index % 2 == 1 {
            self.odd.sum += l;
            self.odd.count += 1;
        }
    }

    /// Counts `b` into the last three blocks: a higher block moves them on, a block below
    /// them is already in the sum.
    #[inline]
    fn add_to_block(&mut self, b: Block) {
        if b.count == 0 {
            return;
        }
        let into = |block: &mut Block| {
            block.level = b.level;
            block.sum += b.sum;
            block.count += b.count;
        };
        if b.level == self.top.level || self.top.count == 0 {
            into(&mut self.top);
        } else if b.level > self.top.level {
            let up = b.level - self.top.level;
            self.two_below_top = match up {
                1 => self.below_top,
                2 => self.top,
                _ => Block::default(),
            };
            self.below_top = if up == 1 { self.top } else { Block::default() };
            self.top = b;
        } else if b.level + 1 == self.top.level {
            into(&mut self.below_top);
        } else if b.level + 2 == self.top.level {
            into(&mut self.two_below_top);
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
        // The lower blocks first: a higher one may move this pixel's blocks on past them.
        self.add_to_block(other.two_below_top);
        self.add_to_block(other.below_top);
        self.add_to_block(other.top);
        self.odd.sum += other.odd.sum;
        self.odd.count += other.odd.count;
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Film {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<PixelSum>,
    /// The samples are iterations each drawn afresh and whose bias shrinks as they go
    /// (SPPM's and VCM's radii): the noise estimate compares alternate samples, which share
    /// that schedule, where the blocks' two sides would differ by the change of bias.
    pub iterations: bool,
}

impl Film {
    pub fn new(width: u32, height: u32) -> Film {
        let pixels = vec![PixelSum::default(); width as usize * height as usize];
        Film { width, height, pixels, iterations: false }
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
