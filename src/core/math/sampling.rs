//! Warping uniform random numbers to the distributions the integrators need.

use super::Pcg32;
use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// Strata per pixel of [`stratified_jitter`]: a 4 x 4 grid.
pub const PIXEL_STRATA: u64 = 16;

/// The position inside the pixel of sample `k`: samples are stratified over a 4 x 4 grid
/// of the pixel's area, visiting the strata of each group of 16 samples in a random order
/// (a permutation drawn from `order`, a stream of that group's own), jittered by `u`.
pub fn stratified_jitter(order: &mut Pcg32, k: u64, u: Vec2) -> Vec2 {
    let mut perm: [u8; PIXEL_STRATA as usize] = std::array::from_fn(|i| i as u8);
    for i in (1..perm.len()).rev() {
        let j = (order.next_u32() as usize) % (i + 1);
        perm.swap(i, j);
    }
    let s = perm[(k % PIXEL_STRATA) as usize] as f32;
    Vec2::new(((s % 4.0) + u.x) / 4.0, ((s / 4.0).floor() + u.y) / 4.0)
}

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

/// Uniform point on a triangle as barycentric weights (b0, b1) of its first two vertices
/// (the square-root map); pdf = 1 / area.
pub fn uniform_triangle(u: Vec2) -> (f32, f32) {
    let su = u.x.sqrt();
    (1.0 - su, u.y * su)
}

/// Direction in the cone of half-angle theta_max around +z, uniform in solid angle;
/// pdf = 1 / (2 pi (1 - cos theta_max)).
pub fn uniform_cone(u: Vec2, cos_theta_max: f32) -> Vec3 {
    let cos_theta = (1.0 - u.x) + u.x * cos_theta_max;
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

pub fn uniform_cone_pdf(cos_theta_max: f32) -> f32 {
    1.0 / (2.0 * PI * (1.0 - cos_theta_max))
}

/// Direction around +z with density proportional to cos^n(theta) (a Phong lobe);
/// pdf = (n + 1) / (2 pi) cos^n(theta).
pub fn power_cosine(u: Vec2, n: f32) -> Vec3 {
    let cos_theta = u.x.powf(1.0 / (n + 1.0));
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

pub fn power_cosine_pdf(cos_theta: f32, n: f32) -> f32 {
    if cos_theta <= 0.0 { 0.0 } else { (n + 1.0) * 0.5 * FRAC_1_PI * cos_theta.powf(n) }
}

/// Veach's power heuristic (beta = 2) for two strategies.
#[inline]
pub fn power_heuristic(pdf_a: f32, pdf_b: f32) -> f32 {
    let (a, b) = (pdf_a * pdf_a, pdf_b * pdf_b);
    if a == 0.0 && b == 0.0 {
        0.0
    } else if a.is_infinite() {
        1.0
    } else {
        a / (a + b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;
    use crate::core::math::rng::mean_of;

    #[test]
    fn cosine_hemisphere_has_unit_length_and_right_mean_cosine() {
        let mean_z = mean_of(Pcg32::new(3, 3), 200_000, |r| {
            let d = cosine_hemisphere(r.next_2d());
            assert!((d.length() - 1.0).abs() < 1e-4 && d.z >= 0.0);
            d.z as f64
        });
        // E[cos] under pdf cos/pi is 2/3.
        assert!((mean_z - 2.0 / 3.0).abs() < 0.005);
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

    /// Monte Carlo estimate of the integral of g over the distribution's domain, using the
    /// pdf the sampler claims: a pdf off by any factor gives a wrong integral.
    fn integral(
        n: usize,
        mut sample: impl FnMut(&mut Pcg32) -> Option<(Vec3, f32)>,
        g: impl Fn(Vec3) -> f32,
    ) -> f64 {
        mean_of(Pcg32::new(17, 4), n, |r| sample(r).map_or(0.0, |(d, pdf)| (g(d) / pdf) as f64))
    }

    #[test]
    fn cosine_hemisphere_pdf_integrates_the_hemisphere() {
        // Integral of 1 over the hemisphere is 2 pi; of cos^2 is 2 pi / 3.
        let est = integral(
            200_000,
            |r| {
                let d = cosine_hemisphere(r.next_2d());
                Some((d, cosine_hemisphere_pdf(d.z)))
            },
            |_| 1.0,
        );
        assert!((est - 2.0 * std::f64::consts::PI).abs() < 0.05, "{est}");
        let est = integral(
            200_000,
            |r| {
                let d = cosine_hemisphere(r.next_2d());
                Some((d, cosine_hemisphere_pdf(d.z)))
            },
            |d| d.z * d.z,
        );
        assert!((est - 2.0 * std::f64::consts::PI / 3.0).abs() < 0.01, "{est}");
    }

    #[test]
    fn cone_pdf_integrates_the_cone_solid_angle() {
        for cos_max in [0.0f32, 0.5, 0.99, 0.9999] {
            let est = integral(
                100_000,
                |r| Some((uniform_cone(r.next_2d(), cos_max), uniform_cone_pdf(cos_max))),
                |_| 1.0,
            );
            let want = 2.0 * std::f64::consts::PI * (1.0 - cos_max as f64);
            assert!((est - want).abs() < 1e-3 * want.max(1e-3), "{cos_max}: {est} vs {want}");
            // Every direction lies inside the cone; the mean cosine is (1 + cos_max) / 2.
            let mean = integral(
                100_000,
                |r| Some((uniform_cone(r.next_2d(), cos_max), 1.0)),
                |d| {
                    assert!(d.z >= cos_max - 1e-6);
                    d.z
                },
            );
            assert!((mean - (1.0 + cos_max as f64) / 2.0).abs() < 2e-3, "{mean}");
        }
    }

    #[test]
    fn phong_lobe_pdf_integrates_to_one() {
        for n in [1.0f32, 10.0, 100.0] {
            let est = integral(
                200_000,
                |r| {
                    let d = power_cosine(r.next_2d(), n);
                    Some((d, power_cosine_pdf(d.z, n)))
                },
                |d| power_cosine_pdf(d.z, n),
            );
            assert!((est - 1.0).abs() < 0.01, "n = {n}: {est}");
        }
    }

    #[test]
    fn triangle_samples_are_uniform_over_the_area() {
        // With pdf 1 / area, the integral of 1 is the area and of b0 is area / 3.
        let mut r = Pcg32::new(1, 2);
        let (mut m0, mut m1) = (0.0f64, 0.0f64);
        let n = 200_000;
        for _ in 0..n {
            let (b0, b1) = uniform_triangle(r.next_2d());
            assert!(b0 >= 0.0 && b1 >= 0.0 && b0 + b1 <= 1.0 + 1e-6);
            m0 += b0 as f64;
            m1 += b1 as f64;
        }
        assert!(
            (m0 / n as f64 - 1.0 / 3.0).abs() < 3e-3 && (m1 / n as f64 - 1.0 / 3.0).abs() < 3e-3
        );
    }
}
