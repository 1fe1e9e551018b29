//! An emissive sphere as a light: radiance to its outside, sampled by the cone of
//! directions it fills as seen from the shading point (pbrt-v4's `Sphere::Sample`).

use super::LightSample;
use super::model::{EmissionPoint, LightModel};
use crate::core::color::luminance;
use crate::core::math::sampling::uniform_sphere;
use crate::core::math::{Frame, gamma};
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// An emissive sphere, radiating `radiance` outwards.
#[derive(Clone, Debug)]
pub struct SphereLight {
    pub center: Vec3,
    pub radius: f32,
    pub radiance: Vec3,
}

/// Below sin^2(1.5 degrees) the cone's 1 - cos(theta_max) is computed from its series, since
/// the direct form loses all digits (pbrt-v4).
const SMALL_CONE: f32 = 0.000_685_23;

fn cone_of(center: Vec3, radius: f32, p: Vec3) -> Option<(f32, f32, f32)> {
    let d2 = (center - p).length_squared();
    let r2 = radius * radius;
    if d2 <= r2 {
        return None;
    }
    let sin2_max = r2 / d2;
    let cos_max = (1.0 - sin2_max).max(0.0).sqrt();
    let one_minus_cos = if sin2_max < SMALL_CONE { sin2_max * 0.5 } else { 1.0 - cos_max };
    Some((sin2_max, cos_max, one_minus_cos))
}

impl LightModel for SphereLight {
    fn radiance(&self) -> Vec3 {
        self.radiance
    }

    fn area(&self) -> f32 {
        4.0 * PI * self.radius * self.radius
    }

    fn power(&self) -> f32 {
        PI * luminance(self.radiance) * 4.0 * PI * self.radius * self.radius
    }

    fn sample(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        // Uniform in the cone of directions that see the sphere (pbrt-v4 Sphere::Sample).
        let (sin2_max, cos_max, one_minus_cos) = cone_of(self.center, self.radius, p)?;
        let sin_max = sin2_max.sqrt();
        let (mut cos_t, mut sin2_t) = {
            let c = (cos_max - 1.0) * u.x + 1.0;
            (c, 1.0 - c * c)
        };
        if sin2_max < SMALL_CONE {
            sin2_t = sin2_max * u.x;
            cos_t = (1.0 - sin2_t).sqrt();
        }
        // Angle at the centre between the axis and the sampled point.
        let cos_alpha = sin2_t / sin_max + cos_t * (1.0 - sin2_t / sin2_max).max(0.0).sqrt();
        let sin_alpha = (1.0 - cos_alpha * cos_alpha).max(0.0).sqrt();
        let phi = 2.0 * PI * u.y;
        let frame = Frame::from_normal((self.center - p).normalize());
        let w = Vec3::new(sin_alpha * phi.cos(), sin_alpha * phi.sin(), cos_alpha);
        let n = frame.to_world(-w);
        let point = self.center + n * self.radius;
        let wi = (point - p).normalize_or_zero();
        if wi == Vec3::ZERO {
            return None;
        }
        Some(LightSample {
            wi,
            point,
            radiance: self.radiance,
            pdf: 1.0 / (2.0 * PI * one_minus_cos),
            is_delta: false,
            light: 0,
        })
    }

    fn pdf(&self, p: Vec3, _point: Vec3, _n: Vec3) -> f32 {
        match cone_of(self.center, self.radius, p) {
            Some((_, _, one_minus_cos)) => 1.0 / (2.0 * PI * one_minus_cos),
            None => 0.0,
        }
    }

    fn emission_point(&self, draw: &mut dyn FnMut() -> Vec2) -> EmissionPoint {
        let n = uniform_sphere(draw());
        let x = self.center + n * self.radius;
        let err = gamma(5) * (self.center.abs() + (n * self.radius).abs());
        EmissionPoint::on_surface(x, err, n, self.area())
    }

    fn vcm_illumination(&self, ls: &LightSample, _d2: f32) -> (Vec3, f32, f32) {
        (ls.radiance, ls.pdf, (ls.point - self.center).normalize_or_zero().dot(-ls.wi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;
    use crate::core::math::sampling::uniform_cone_pdf;

    #[test]
    fn sphere_samples_lie_on_the_visible_cap_with_the_cone_pdf() {
        let light =
            SphereLight { center: Vec3::new(0.0, 3.0, 0.0), radius: 0.5, radiance: Vec3::ONE };
        let p = Vec3::ZERO;
        let mut r = Pcg32::new(3, 3);
        // The integral of 1 over the sampled directions is the cone's solid angle.
        let mut sum = 0.0f64;
        let n = 100_000;
        for _ in 0..n {
            let s = light.sample(p, r.next_2d()).unwrap();
            assert!(((s.point - Vec3::new(0.0, 3.0, 0.0)).length() - 0.5).abs() < 1e-4);
            // The point faces p.
            assert!((s.point - Vec3::new(0.0, 3.0, 0.0)).dot(p - s.point) > -1e-4);
            sum += 1.0 / s.pdf as f64;
        }
        let cos_max = (1.0f64 - 0.25 / 9.0).sqrt();
        let want = 2.0 * std::f64::consts::PI * (1.0 - cos_max);
        assert!(
            (sum / n as f64 - want).abs() < 1e-4 * want.max(1.0),
            "{} vs {want}",
            sum / n as f64
        );
        let pdf = light.pdf(p, Vec3::ZERO, Vec3::ZERO) as f64;
        assert!((pdf - 1.0 / want).abs() < 1e-3 / want);
        assert!((pdf - uniform_cone_pdf(cos_max as f32) as f64).abs() < 1e-3 / want);
    }

    #[test]
    fn tiny_distant_sphere_keeps_its_solid_angle() {
        // sin^2 = 1e-8: the direct 1 - cos underflows in f32; the series must not.
        let light =
            SphereLight { center: Vec3::new(0.0, 1e4, 0.0), radius: 1.0, radiance: Vec3::ONE };
        let s = light.sample(Vec3::ZERO, Vec2::new(0.3, 0.7)).unwrap();
        let want = 1.0 / (PI * 1e-8);
        assert!((s.pdf - want).abs() < 1e-3 * want, "{} vs {want}", s.pdf);
        assert!(s.wi.y > 0.999_999);
    }
}
