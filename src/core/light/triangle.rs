//! An emissive triangle as a light: radiance to the side of its winding normal, sampled
//! uniformly by area.

use super::LightSample;
use super::model::{EmissionPoint, LightModel};
use crate::core::color::luminance;
use crate::core::math::gamma;
use crate::core::math::sampling::uniform_triangle;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// An emissive triangle, radiating `radiance` to the side of its winding normal.
#[derive(Clone, Debug)]
pub struct TriangleLight {
    pub p: [Vec3; 3],
    pub normal: Vec3,
    pub area: f32,
    pub radiance: Vec3,
}

impl LightModel for TriangleLight {
    fn radiance(&self) -> Vec3 {
        self.radiance
    }

    fn area(&self) -> f32 {
        self.area
    }

    fn power(&self) -> f32 {
        PI * luminance(self.radiance) * self.area
    }

    fn sample(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        let v = self.p;
        let (b0, b1) = uniform_triangle(u);
        let point = v[0] * b0 + v[1] * b1 + v[2] * (1.0 - b0 - b1);
        let to = point - p;
        let d2 = to.length_squared();
        if d2 == 0.0 {
            return None;
        }
        let wi = to / d2.sqrt();
        let cos_l = -wi.dot(self.normal);
        if cos_l <= 0.0 {
            return None; // the back of a one-sided emitter
        }
        Some(LightSample {
            wi,
            point,
            radiance: self.radiance,
            pdf: d2 / (cos_l * self.area),
            is_delta: false,
            light: 0,
        })
    }

    fn pdf(&self, p: Vec3, point: Vec3, n: Vec3) -> f32 {
        let to = point - p;
        let d2 = to.length_squared();
        let cos_l = (to.normalize_or_zero().dot(n)).abs();
        if cos_l == 0.0 { 0.0 } else { d2 / (cos_l * self.area) }
    }

    fn emission_point(&self, draw: &mut dyn FnMut() -> Vec2) -> EmissionPoint {
        let p = self.p;
        let (b0, b1) = uniform_triangle(draw());
        let x = p[0] * b0 + p[1] * b1 + p[2] * (1.0 - b0 - b1);
        let err =
            gamma(7) * ((p[0] * b0).abs() + (p[1] * b1).abs() + (p[2] * (1.0 - b0 - b1)).abs());
        EmissionPoint::on_surface(x, err, self.normal, self.area)
    }

    fn vcm_illumination(&self, ls: &LightSample, _d2: f32) -> (Vec3, f32, f32) {
        (ls.radiance, ls.pdf, self.normal.dot(-ls.wi))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;

    #[test]
    fn triangle_pdf_integrates_its_solid_angle_and_back_is_dark() {
        // A unit right triangle at height 1 facing down: the integral of 1 over sampled
        // directions equals the integral of cos/d^2 over the area.
        let p = [Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 1.0)];
        let normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
        assert!(normal.y < 0.0);
        let light = TriangleLight { p, normal, area: 0.5, radiance: Vec3::ONE };
        let mut r = Pcg32::new(9, 9);
        let (mut est, mut reference) = (0.0f64, 0.0f64);
        let n = 200_000;
        for _ in 0..n {
            let s = light.sample(Vec3::ZERO, r.next_2d()).unwrap();
            est += 1.0 / s.pdf as f64;
            assert!((light.pdf(Vec3::ZERO, s.point, normal) - s.pdf).abs() < 1e-3 * s.pdf);
            // Independent estimate: uniform area samples weighted cos / d^2 * area.
            let (b0, b1) = uniform_triangle(r.next_2d());
            let q = p[0] * b0 + p[1] * b1 + p[2] * (1.0 - b0 - b1);
            reference += (q.y / q.length().powi(3) * 0.5) as f64;
        }
        assert!((est - reference).abs() / reference < 0.01, "{est} vs {reference}");
        assert!(light.sample(Vec3::new(0.2, 2.0, 0.2), Vec2::splat(0.3)).is_none());
    }
}
