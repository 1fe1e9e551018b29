//! Adaptive anti-aliasing as the original project did it: from the one-sample image, each
//! pixel's mean Euclidean colour distance to its (up to eight) neighbours; pixels above the
//! threshold form the edge mask and get four more samples, one jittered in each quadrant.
//! Colours are compared as displayed: sRGB-encoded and clamped to [0, 1].

use crate::core::color::display_srgb;
use glam::{Vec2, Vec3};

/// The displayed colour of a linear radiance value.
fn display(c: Vec3) -> Vec3 {
    Vec3::new(display_srgb(c.x), display_srgb(c.y), display_srgb(c.z))
}

/// The edge mask of a row-major `width` x `height` image.
pub fn edge_mask(image: &[Vec3], width: u32, height: u32, threshold: f32) -> Vec<bool> {
    let (w, h) = (width as i64, height as i64);
    let shown: Vec<Vec3> = image.iter().map(|&c| display(c)).collect();
    let mut mask = vec![false; image.len()];
    for y in 0..h {
        for x in 0..w {
            let c = shown[(y * w + x) as usize];
            let (mut sum, mut n) = (0.0f32, 0u32);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let (nx, ny) = (x + dx, y + dy);
                    if (dx, dy) == (0, 0) || nx < 0 || ny < 0 || nx >= w || ny >= h {
                        continue;
                    }
                    sum += (shown[(ny * w + nx) as usize] - c).length();
                    n += 1;
                }
            }
            mask[(y * w + x) as usize] = n > 0 && sum / n as f32 > threshold;
        }
    }
    mask
}

/// A jittered position inside quadrant `q` (0..4: top-left, top-right, bottom-left,
/// bottom-right) of the pixel, from two uniform numbers.
pub fn quadrant_jitter(q: u32, u: Vec2) -> Vec2 {
    Vec2::new(((q % 2) as f32 + u.x) * 0.5, ((q / 2) as f32 + u.y) * 0.5)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_image_has_no_edges_and_a_step_has_a_two_pixel_band() {
        let (w, h) = (8u32, 6u32);
        assert!(edge_mask(&vec![Vec3::splat(0.3); 48], w, h, 0.5).iter().all(|&m| !m));
        // Black left half, white right half: only the columns beside the step are edges.
        let img: Vec<Vec3> =
            (0..48).map(|i| if i % 8 < 4 { Vec3::ZERO } else { Vec3::ONE }).collect();
        let mask = edge_mask(&img, w, h, 0.5);
        for (i, &m) in mask.iter().enumerate() {
            let x = i % 8;
            assert_eq!(m, x == 3 || x == 4, "pixel {i}");
        }
        // A higher threshold than the distance removes them.
        assert!(edge_mask(&img, w, h, 1.8).iter().all(|&m| !m));
    }

    #[test]
    fn quadrant_jitter_stays_in_its_quadrant() {
        for q in 0..4 {
            for u in [Vec2::ZERO, Vec2::splat(0.999), Vec2::new(0.3, 0.7)] {
                let j = quadrant_jitter(q, u);
                assert_eq!((j.x >= 0.5) as u32, q % 2);
                assert_eq!((j.y >= 0.5) as u32, q / 2);
            }
        }
    }
}
