//! A film that every render thread adds to at once: light tracing's splats, which land on
//! any pixel from any thread. Each channel is an f32 updated by compare-and-swap on its
//! bits, so no pixel loses an addition and no per-thread copy of the image is needed.

use glam::Vec3;
use std::sync::atomic::{AtomicU32, Ordering};

pub struct SplatFilm {
    pub width: u32,
    pub height: u32,
    channels: Vec<AtomicU32>,
}

impl SplatFilm {
    pub fn new(width: u32, height: u32) -> SplatFilm {
        let n = 3 * width as usize * height as usize;
        SplatFilm { width, height, channels: (0..n).map(|_| AtomicU32::new(0)).collect() }
    }

    /// Adds `v` to pixel (x, y); out-of-range pixels and non-finite values are dropped.
    pub fn add(&self, x: u32, y: u32, v: Vec3) {
        if x >= self.width || y >= self.height || !v.is_finite() {
            return;
        }
        let base = 3 * (y as usize * self.width as usize + x as usize);
        for (c, value) in v.to_array().into_iter().enumerate() {
            if value != 0.0 {
                add_f32(&self.channels[base + c], value);
            }
        }
    }

    /// The sums, row-major from the top.
    pub fn image(&self) -> Vec<Vec3> {
        self.channels
            .chunks_exact(3)
            .map(|c| {
                let v = |i: usize| f32::from_bits(c[i].load(Ordering::Relaxed));
                Vec3::new(v(0), v(1), v(2))
            })
            .collect()
    }
}

fn add_f32(cell: &AtomicU32, value: f32) {
    let mut old = cell.load(Ordering::Relaxed);
    loop {
        let new = (f32::from_bits(old) + value).to_bits();
        match cell.compare_exchange_weak(old, new, Ordering::Relaxed, Ordering::Relaxed) {
            Ok(_) => return,
            Err(seen) => old = seen,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rayon::prelude::*;

    /// Four threads adding to the same few pixels lose nothing.
    #[test]
    fn concurrent_splats_all_land() {
        let film = SplatFilm::new(3, 2);
        (0..40_000u32).into_par_iter().for_each(|i| {
            film.add(i % 3, (i / 3) % 2, Vec3::new(1.0, 0.5, 0.25));
        });
        film.add(7, 0, Vec3::ONE);
        film.add(0, 0, Vec3::NAN);
        let img = film.image();
        let total: Vec3 = img.iter().copied().sum();
        assert_eq!(total, Vec3::new(40_000.0, 20_000.0, 10_000.0));
        assert!(img.iter().all(|p| (p.x - 40_000.0 / 6.0).abs() <= 1.0));
    }
}
