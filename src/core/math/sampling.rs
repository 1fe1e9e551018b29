//! Warping uniform random numbers to the distributions the integrators need.

use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// Cosine-weighted direction on the hemisphere around +z; pdf = cos(theta) / pi.
pub fn cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = concentric_disk(u);
    let z = (1.0 - d.x * d.x - d.y * d.y).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

pub fn cosine_hemisphere_pdf(cos_theta: f32) -> f32 {
    cos_theta.max(0.0) * FRAC_1_PI
}

/// Uniform direction on the unit sphere; pdf = 1 / (4 pi).
pub fn uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// Shirley-Chiu concentric map of the square onto the unit disk.
pub fn concentric_disk(u: Vec2) -> Vec2 {
    let o = u * 2.0 - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    let (r, theta) = if o.x.abs() > o.y.abs() {
        (o.x, (PI / 4.0) * (o.y / o.x))
    } else {
        (o.y, PI / 2.0 - (PI / 4.0) * (o.x / o.y))
    };
    Vec2::new(r * theta.cos(), r * theta.sin())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;

    #[test]
    fn cosine_hemisphere_has_unit_length_and_right_mean_cosine() {
        let mut r = Pcg32::new(3, 3);
        let n = 200_000;
        let mut mean_z = 0.0f64;
        for _ in 0..n {
            let d = cosine_hemisphere(r.next_2d());
            assert!((d.length() - 1.0).abs() < 1e-4 && d.z >= 0.0);
            mean_z += d.z as f64;
        }
        // E[cos] under pdf cos/pi is 2/3.
        assert!((mean_z / n as f64 - 2.0 / 3.0).abs() < 0.005);
    }

    #[test]
    fn uniform_sphere_is_centred() {
        let mut r = Pcg32::new(5, 1);
        let mut m = Vec3::ZERO;
        for _ in 0..100_000 {
            let d = uniform_sphere(r.next_2d());
            assert!((d.length() - 1.0).abs() < 1e-4);
            m += d;
        }
        assert!((m / 100_000.0).length() < 0.01);
    }
}
