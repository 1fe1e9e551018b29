//! An environment light's model: radiance arriving from every direction that escapes the
//! scene, from an equirectangular image (or one constant texel) oriented as Mitsuba 3's
//! `envmap` (`math/equirect.rs`) and turned by a rotation, scaled by an intensity. Its
//! directions are importance-sampled by a piecewise-constant density over the image's
//! texels (`math/piecewise.rs`), each weighted by its luminance and its row's sin(theta), as
//! pbrt-v4's `ImageInfiniteLight`. The radiance is read bilinearly (wrapping around the
//! horizon, clamped at the poles), so a texel's weight is the brightest luminance of the
//! texels its reads blend with: wherever the radiance is not zero the density is not.
//!
//! Issue 31 wires it into the scene format and the integrators; this is the model they share.

use crate::core::color::luminance;
use crate::core::math::equirect::{direction_of, solid_angle_pdf, uv_of};
use crate::core::math::piecewise::Piecewise2D;
use glam::{Mat3, Vec2, Vec3};

/// The rows of a constant environment's image.
const CONSTANT_ROWS: usize = 64;

#[derive(Clone, Debug)]
pub struct EnvironmentMap {
    width: usize,
    height: usize,
    /// Radiance, the intensity applied, row 0 the top (+y).
    texels: Vec<Vec3>,
    /// World directions into the map's frame, and back.
    to_map: Mat3,
    to_world: Mat3,
    distribution: Piecewise2D,
}

/// A direction drawn towards the environment: where it leads, the radiance arriving along
/// it and its solid-angle density.
#[derive(Clone, Copy, Debug)]
pub struct EnvironmentSample {
    pub wi: Vec3,
    pub radiance: Vec3,
    pub pdf: f32,
}

impl EnvironmentMap {
    /// The map of a `width` x `height` image of linear radiance (row-major, top row first),
    /// scaled by `intensity` and turned by `rotation` (map to world, a rotation). An empty
    /// image, a negative or non-finite texel (named) or intensity is refused.
    pub fn new(
        width: usize,
        height: usize,
        texels: Vec<Vec3>,
        intensity: f32,
        rotation: Mat3,
    ) -> Result<EnvironmentMap, String> {
        if !(intensity.is_finite() && intensity >= 0.0) {
            return Err(format!(
                "an environment's intensity must be finite and not negative, not {intensity}"
            ));
        }
        if width == 0 || height == 0 || texels.len() != width * height {
            return Err(format!("an environment image of {width} x {height} texels is empty"));
        }
        if let Some(i) = texels.iter().position(|t| !t.is_finite() || t.min_element() < 0.0) {
            return Err(format!(
                "texel ({}, {}) of the environment image is {} (radiance must be finite and \
                 not negative)",
                i % width,
                i / width,
                texels[i]
            ));
        }
        let texels: Vec<Vec3> = texels.into_iter().map(|t| t * intensity).collect();
        let weights = sampling_weights(&texels, width, height);
        Ok(EnvironmentMap {
            width,
            height,
            texels,
            to_map: rotation.inverse(),
            to_world: rotation,
            distribution: Piecewise2D::new(&weights, width, height),
        })
    }

    /// A constant radiance from every direction: one column of `CONSTANT_ROWS` equal texels,
    /// so that the rows' sin(theta) weights draw directions nearly uniformly over the sphere
    /// (one texel would draw them uniformly in theta, crowded at the poles).
    pub fn constant(radiance: Vec3) -> Result<EnvironmentMap, String> {
        let texels = vec![radiance; CONSTANT_ROWS];
        EnvironmentMap::new(1, CONSTANT_ROWS, texels, 1.0, Mat3::IDENTITY)
    }

    /// The radiance arriving along the unit direction `d` (from the environment towards
    /// the scene's point: `d` points away from it, at the sky).
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        self.lookup(uv_of(self.to_map * d))
    }

    /// A direction towards the environment for `u` in [0, 1)^2, by the texels' density.
    pub fn sample(&self, u: Vec2) -> Option<EnvironmentSample> {
        let (uv, pdf_uv) = self.distribution.sample(u);
        let (local, sin_theta) = direction_of(uv);
        let pdf = solid_angle_pdf(pdf_uv, sin_theta);
        (pdf > 0.0).then(|| EnvironmentSample {
            wi: self.to_world * local,
            radiance: self.lookup(uv),
            pdf,
        })
    }

    /// The solid-angle density with which `sample` draws the unit direction `d`.
    pub fn pdf(&self, d: Vec3) -> f32 {
        let local = self.to_map * d;
        let sin_theta = (1.0 - local.y * local.y).max(0.0).sqrt();
        solid_angle_pdf(self.distribution.pdf(uv_of(local)), sin_theta)
    }

    /// The bilinear read at `uv` (v down from the top row), wrapping in u, clamped in v.
    fn lookup(&self, uv: Vec2) -> Vec3 {
        let (w, h) = (self.width as i64, self.height as i64);
        let x = uv.x * w as f32 - 0.5;
        let y = (uv.y * h as f32 - 0.5).clamp(0.0, (h - 1) as f32);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let texel =
            |x: i64, y: i64| self.texels[(y.clamp(0, h - 1) * w + x.rem_euclid(w)) as usize];
        let top = texel(x0, y0).lerp(texel(x0 + 1, y0), fx);
        let bottom = texel(x0, y0 + 1).lerp(texel(x0 + 1, y0 + 1), fx);
        top.lerp(bottom, fy)
    }
}

/// Each texel's sampling weight: the brightest luminance among it and its eight neighbours
/// (the texels a bilinear read inside it blends), times its row's sin(theta).
fn sampling_weights(texels: &[Vec3], width: usize, height: usize) -> Vec<f32> {
    let (w, h) = (width as i64, height as i64);
    let lum: Vec<f32> = texels.iter().map(|&t| luminance(t).max(0.0)).collect();
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let brightest = (-1..=1)
                .flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)))
                .map(|(dx, dy)| {
                    lum[((y + dy).clamp(0, h - 1) * w + (x + dx).rem_euclid(w)) as usize]
                })
                .fold(0.0f32, f32::max);
            let theta = (y as f32 + 0.5) / h as f32 * std::f32::consts::PI;
            brightest * theta.sin()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;
    use crate::core::math::sampling::uniform_sphere;
    use std::f32::consts::PI;

    /// A 16 x 8 sky of dim noise with a bright sun texel.
    fn sky(rotation: Mat3) -> EnvironmentMap {
        let mut rng = Pcg32::new(7, 7);
        let mut texels: Vec<Vec3> =
            (0..16 * 8).map(|_| Vec3::splat(0.1 * rng.next_f32())).collect();
        texels[2 * 16 + 5] = Vec3::new(200.0, 180.0, 150.0);
        EnvironmentMap::new(16, 8, texels, 2.0, rotation).unwrap()
    }

    /// Each sample's density is `pdf` at its direction and its radiance the radiance there,
    /// and the importance-sampled estimate of the luminance's integral over the sphere
    /// agrees with a quadrature of it within 1% (a sky whose sun holds most of its light).
    #[test]
    fn samples_carry_their_density_and_integrate_the_sky() {
        let env = sky(Mat3::from_rotation_y(0.7));
        let mut rng = Pcg32::new(1, 3);
        let n = 40_000;
        let mut importance = 0.0f64;
        for _ in 0..n {
            let s = env.sample(Vec2::new(rng.next_f32(), rng.next_f32())).expect("a sample");
            let pdf = env.pdf(s.wi);
            assert!((pdf - s.pdf).abs() <= 2e-3 * s.pdf, "{} against {pdf}", s.pdf);
            assert!(
                (env.radiance(s.wi) - s.radiance).abs().max_element()
                    <= 1e-3 * s.radiance.max_element() + 1e-4
            );
            importance += (luminance(s.radiance) / s.pdf) as f64;
        }
        // The integral by a midpoint rule over the image: 2 pi^2 sin(theta) du dv.
        let (qu, qv) = (1024, 512);
        let mut sum = 0.0f64;
        for j in 0..qv {
            for i in 0..qu {
                let uv = Vec2::new((i as f32 + 0.5) / qu as f32, (j as f32 + 0.5) / qv as f32);
                let (local, sin_theta) = direction_of(uv);
                let d = Mat3::from_rotation_y(0.7) * local;
                sum += (luminance(env.radiance(d)) * 2.0 * PI * PI * sin_theta) as f64;
            }
        }
        // The density integrates to 1 over the sphere: its mean over uniform directions is
        // 1 / 4 pi (a wrong solid-angle factor would move both estimates above alike).
        let m = 400_000;
        let mass: f64 = (0..m)
            .map(|_| {
                let d = uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                (env.pdf(d) * 4.0 * PI) as f64
            })
            .sum::<f64>()
            / m as f64;
        assert!((mass - 1.0).abs() < 0.02, "the density integrates to {mass}");
        let (importance, quadrature) = (importance / n as f64, sum / (qu * qv) as f64);
        assert!((importance / quadrature - 1.0).abs() < 0.01, "{importance} against {quadrature}");
    }

    /// A rotation turns the sky: the sun's direction moves with it, and the density follows.
    #[test]
    fn a_rotation_turns_the_sun_and_its_density() {
        let (still, turned) = (sky(Mat3::IDENTITY), sky(Mat3::from_rotation_y(1.0)));
        let (sun, _) = direction_of(Vec2::new(5.5 / 16.0, 2.5 / 8.0));
        let moved = Mat3::from_rotation_y(1.0) * sun;
        assert!((still.radiance(sun) - turned.radiance(moved)).length() < 1e-3);
        assert!((still.pdf(sun) - turned.pdf(moved)).abs() < 1e-3 * still.pdf(sun));
        assert!(still.radiance(sun).x > 100.0 && turned.radiance(sun).x < 1.0);
    }

    /// A constant environment reads its radiance everywhere; an empty image, a NaN and a
    /// negative texel are refused, naming the texel.
    #[test]
    fn constant_skies_read_constant_and_bad_images_are_refused() {
        let c = EnvironmentMap::constant(Vec3::new(0.5, 1.0, 2.0)).unwrap();
        let mut rng = Pcg32::new(2, 2);
        for _ in 0..100 {
            let d = uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            assert_eq!(c.radiance(d), Vec3::new(0.5, 1.0, 2.0));
        }
        assert!(EnvironmentMap::new(0, 4, vec![], 1.0, Mat3::IDENTITY).is_err());
        let mut texels = vec![Vec3::ONE; 6];
        texels[4] = Vec3::new(1.0, f32::NAN, 1.0);
        let e = EnvironmentMap::new(3, 2, texels.clone(), 1.0, Mat3::IDENTITY).unwrap_err();
        assert!(e.contains("texel (1, 1)"), "{e}");
        texels[4] = Vec3::new(1.0, -1.0, 1.0);
        assert!(EnvironmentMap::new(3, 2, texels, 1.0, Mat3::IDENTITY).is_err());
        for intensity in [-1.0, f32::NAN] {
            assert!(EnvironmentMap::new(1, 1, vec![Vec3::ONE], intensity, Mat3::IDENTITY).is_err());
        }
    }
}
