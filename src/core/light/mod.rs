//! Light sources: point lights and area lights (every emissive sphere and every emissive
//! mesh triangle), sampled by solid angle where that is possible (spheres: the visible
//! cone) and by area otherwise (triangles). Next-event estimation samples each light where
//! there are a few, else one chosen in proportion to power; photons leave lights chosen by
//! power.

use crate::core::color::luminance;
use crate::core::describe::Params;
use crate::core::geometry::{PrimRef, Shapes, SurfaceHit};
use crate::core::material::Material;
use crate::core::math::Frame;
use crate::core::math::sampling::uniform_triangle;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

pub mod point;

pub use point::PointLight;

/// What a light's description builds: the light from its parameters.
pub type LightBuild = fn(&Params) -> Light;

crate::kinds! {
    /// The kinds of light a scene file lists under `[[lights]]` (area lights are emissive
    /// objects, found by the scene's compile).
    pub enum LightKind: LightBuild, "light" {
        Point => point::DESCRIPTION,
    }
}

#[derive(Clone, Debug)]
pub enum Light {
    Point(PointLight),
    /// An emissive sphere, radiating `radiance` outwards.
    Sphere {
        center: Vec3,
        radius: f32,
        radiance: Vec3,
    },
    /// An emissive triangle, radiating `radiance` to the side of its winding normal.
    Triangle {
        p: [Vec3; 3],
        normal: Vec3,
        area: f32,
        radiance: Vec3,
    },
}

impl Light {
    /// Emitted power (luminance of W), the weight for choosing this light.
    pub fn power(&self) -> f32 {
        match self {
            Light::Point(p) => 4.0 * PI * luminance(p.intensity),
            Light::Sphere { radius, radiance, .. } => {
                PI * luminance(*radiance) * 4.0 * PI * radius * radius
            }
            Light::Triangle { area, radiance, .. } => PI * luminance(*radiance) * area,
        }
    }
}

/// A light sample seen from a shading point.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// Unit direction from the shading point to the light.
    pub wi: Vec3,
    /// The point on the light (for the shadow ray).
    pub point: Vec3,
    /// Radiance arriving along `wi` (for a point light: intensity / distance^2, so that
    /// `contribution = f cos radiance / pdf` holds for every kind).
    pub radiance: Vec3,
    /// Solid-angle density of choosing this direction, including the choice of the light;
    /// for a point light just the choice probability.
    pub pdf: f32,
    /// Point lights cannot be hit by BSDF sampling, so they take no MIS weight.
    pub is_delta: bool,
    /// Index of the light in [`Lights::lights`].
    pub light: u32,
}

/// The scene's lights with their selection distribution.
#[derive(Clone, Debug, Default)]
pub struct Lights {
    pub lights: Vec<Light>,
    cdf: Vec<f32>,
    probability: Vec<f32>,
    /// Light index of each sphere (u32::MAX: not a light).
    sphere_light: Vec<u32>,
    /// Light index of each triangle (u32::MAX: not a light).
    triangle_light: Vec<u32>,
}

const NONE: u32 = u32::MAX;

/// Up to this many lights, next-event estimation samples each of them.
pub const SAMPLE_EACH_UP_TO: usize = 4;

impl Lights {
    /// Collects the scene file's lights and every emissive sphere and triangle of `shapes`.
    pub fn new(listed: Vec<Light>, shapes: &Shapes, materials: &[Material]) -> Lights {
        let mut lights = listed;
        let emission = |m: u32| materials[m as usize].emission().filter(|r| r.max_element() > 0.0);
        let mut sphere_light = vec![NONE; shapes.spheres.len()];
        for (i, s) in shapes.spheres.iter().enumerate() {
            if let Some(radiance) = emission(s.material) {
                sphere_light[i] = lights.len() as u32;
                lights.push(Light::Sphere { center: s.center, radius: s.radius, radiance });
            }
        }
        let mut triangle_light = vec![NONE; shapes.triangle_count()];
        for (i, &(mesh, face)) in shapes.triangle_faces.iter().enumerate() {
            let m = &shapes.meshes[mesh as usize];
            if let Some(radiance) = emission(m.face_materials[face as usize]) {
                let p = shapes.triangle(i as u32);
                let c = (p[1] - p[0]).cross(p[2] - p[0]);
                let area = 0.5 * c.length();
                if area > 0.0 {
                    triangle_light[i] = lights.len() as u32;
                    lights.push(Light::Triangle { p, normal: c.normalize(), area, radiance });
                }
            }
        }
        let powers: Vec<f32> = lights.iter().map(Light::power).collect();
        let total: f64 = powers.iter().map(|&p| p as f64).sum();
        let probability: Vec<f32> = if total > 0.0 {
            powers.iter().map(|&p| (p as f64 / total) as f32).collect()
        } else {
            vec![0.0; powers.len()]
        };
        let mut acc = 0.0f64;
        let cdf = powers
            .iter()
            .map(|&p| {
                acc += p as f64;
                (acc / total.max(f64::MIN_POSITIVE)) as f32
            })
            .collect();
        Lights { lights, cdf, probability, sphere_light, triangle_light }
    }

    pub fn is_empty(&self) -> bool {
        self.lights.is_empty() || self.cdf.last().is_none_or(|&c| c <= 0.0)
    }

    pub fn has_area_lights(&self) -> bool {
        self.lights.iter().any(|l| !matches!(l, Light::Point(_)))
    }

    /// The light index of a primitive, if it emits.
    pub fn light_of(&self, prim: PrimRef) -> Option<usize> {
        let i = match prim {
            PrimRef::Sphere(s) => self.sphere_light[s as usize],
            PrimRef::Triangle(t) => self.triangle_light[t as usize],
            _ => NONE,
        };
        (i != NONE).then_some(i as usize)
    }

    /// The probability with which `light` is chosen.
    pub fn probability(&self, light: usize) -> f32 {
        self.probability[light]
    }

    /// Picks a light by power.
    pub fn choose(&self, u: f32) -> usize {
        let i = self.cdf.partition_point(|&c| c <= u);
        // Skip zero-probability entries a rounding of the cdf may land on.
        let mut i = i.min(self.cdf.len() - 1);
        while self.probability[i] == 0.0 && i + 1 < self.cdf.len() {
            i += 1;
        }
        i
    }

    /// Whether next-event estimation samples every light at each vertex rather than one
    /// chosen by power: so where there are at most [`SAMPLE_EACH_UP_TO`] lights, which
    /// removes the noise of the choice for one more shadow ray per light.
    pub fn samples_each(&self) -> bool {
        self.lights.len() <= SAMPLE_EACH_UP_TO
    }

    /// Samples a light chosen by power and a point on it as seen from `p`.
    pub fn sample(&self, p: Vec3, u_choose: f32, u: Vec2) -> Option<LightSample> {
        if self.is_empty() {
            return None;
        }
        let i = self.choose(u_choose);
        let choice = self.probability[i];
        let mut s = sample_light(&self.lights[i], p, u)?;
        s.pdf *= choice;
        s.light = i as u32;
        Some(s)
    }

    /// Samples a point on light `i` as seen from `p` (no choice: the pdf is the point's).
    pub fn sample_one(&self, i: usize, p: Vec3, u: Vec2) -> Option<LightSample> {
        if self.probability[i] == 0.0 {
            return None;
        }
        let mut s = sample_light(&self.lights[i], p, u)?;
        s.light = i as u32;
        Some(s)
    }

    /// Solid-angle density with which [`Lights::sample`] (one light chosen by power) picks
    /// the point `point` (normal `n`) of `light` from `p`.
    pub fn pdf_chosen(&self, light: usize, p: Vec3, point: Vec3, n: Vec3) -> f32 {
        self.probability[light] * light_pdf(&self.lights[light], p, point, n)
    }

    /// Solid-angle density with which next-event estimation would sample the point `hit`
    /// on the emitter `light` from `p`: including the choice of the light, unless every
    /// light is sampled.
    pub fn pdf(&self, light: usize, p: Vec3, hit: &SurfaceHit) -> f32 {
        let choice = if self.samples_each() { 1.0 } else { self.probability[light] };
        choice * light_pdf(&self.lights[light], p, hit.p, hit.n)
    }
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

fn sample_light(light: &Light, p: Vec3, u: Vec2) -> Option<LightSample> {
    match light {
        Light::Point(pl) => {
            let to = pl.position - p;
            let d2 = to.length_squared();
            if d2 == 0.0 {
                return None;
            }
            Some(LightSample {
                wi: to / d2.sqrt(),
                point: pl.position,
                radiance: pl.intensity / d2,
                pdf: 1.0,
                is_delta: true,
                light: 0,
            })
        }
        Light::Sphere { center, radius, radiance } => {
            // Uniform in the cone of directions that see the sphere (pbrt-v4 Sphere::Sample).
            let (sin2_max, cos_max, one_minus_cos) = cone_of(*center, *radius, p)?;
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
            let frame = Frame::from_normal((*center - p).normalize());
            let w = Vec3::new(sin_alpha * phi.cos(), sin_alpha * phi.sin(), cos_alpha);
            let n = frame.to_world(-w);
            let point = *center + n * *radius;
            let wi = (point - p).normalize_or_zero();
            if wi == Vec3::ZERO {
                return None;
            }
            Some(LightSample {
                wi,
                point,
                radiance: *radiance,
                pdf: 1.0 / (2.0 * PI * one_minus_cos),
                is_delta: false,
                light: 0,
            })
        }
        Light::Triangle { p: v, normal, area, radiance } => {
            let (b0, b1) = uniform_triangle(u);
            let point = v[0] * b0 + v[1] * b1 + v[2] * (1.0 - b0 - b1);
            let to = point - p;
            let d2 = to.length_squared();
            if d2 == 0.0 {
                return None;
            }
            let wi = to / d2.sqrt();
            let cos_l = -wi.dot(*normal);
            if cos_l <= 0.0 {
                return None; // the back of a one-sided emitter
            }
            Some(LightSample {
                wi,
                point,
                radiance: *radiance,
                pdf: d2 / (cos_l * area),
                is_delta: false,
                light: 0,
            })
        }
    }
}

fn light_pdf(light: &Light, p: Vec3, point: Vec3, n: Vec3) -> f32 {
    match light {
        Light::Point(_) => 0.0,
        Light::Sphere { center, radius, .. } => match cone_of(*center, *radius, p) {
            Some((_, _, one_minus_cos)) => 1.0 / (2.0 * PI * one_minus_cos),
            None => 0.0,
        },
        Light::Triangle { area, .. } => {
            let to = point - p;
            let d2 = to.length_squared();
            let cos_l = (to.normalize_or_zero().dot(n)).abs();
            if cos_l == 0.0 { 0.0 } else { d2 / (cos_l * area) }
        }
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
            Light::Sphere { center: Vec3::new(0.0, 3.0, 0.0), radius: 0.5, radiance: Vec3::ONE };
        let p = Vec3::ZERO;
        let mut r = Pcg32::new(3, 3);
        // The integral of 1 over the sampled directions is the cone's solid angle.
        let mut sum = 0.0f64;
        let n = 100_000;
        for _ in 0..n {
            let s = sample_light(&light, p, r.next_2d()).unwrap();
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
        let pdf = light_pdf(&light, p, Vec3::ZERO, Vec3::ZERO) as f64;
        assert!((pdf - 1.0 / want).abs() < 1e-3 / want);
        assert!((pdf - uniform_cone_pdf(cos_max as f32) as f64).abs() < 1e-3 / want);
    }

    #[test]
    fn tiny_distant_sphere_keeps_its_solid_angle() {
        // sin^2 = 1e-8: the direct 1 - cos underflows in f32; the series must not.
        let light =
            Light::Sphere { center: Vec3::new(0.0, 1e4, 0.0), radius: 1.0, radiance: Vec3::ONE };
        let s = sample_light(&light, Vec3::ZERO, Vec2::new(0.3, 0.7)).unwrap();
        let want = 1.0 / (PI * 1e-8);
        assert!((s.pdf - want).abs() < 1e-3 * want, "{} vs {want}", s.pdf);
        assert!(s.wi.y > 0.999_999);
    }

    #[test]
    fn triangle_pdf_integrates_its_solid_angle_and_back_is_dark() {
        // A unit right triangle at height 1 facing down: the integral of 1 over sampled
        // directions equals the integral of cos/d^2 over the area.
        let p = [Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.0, 1.0, 0.0), Vec3::new(0.0, 1.0, 1.0)];
        let normal = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
        assert!(normal.y < 0.0);
        let light = Light::Triangle { p, normal, area: 0.5, radiance: Vec3::ONE };
        let mut r = Pcg32::new(9, 9);
        let (mut est, mut reference) = (0.0f64, 0.0f64);
        let n = 200_000;
        for _ in 0..n {
            let s = sample_light(&light, Vec3::ZERO, r.next_2d()).unwrap();
            est += 1.0 / s.pdf as f64;
            assert!((light_pdf(&light, Vec3::ZERO, s.point, normal) - s.pdf).abs() < 1e-3 * s.pdf);
            // Independent estimate: uniform area samples weighted cos / d^2 * area.
            let (b0, b1) = uniform_triangle(r.next_2d());
            let q = p[0] * b0 + p[1] * b1 + p[2] * (1.0 - b0 - b1);
            reference += (q.y / q.length().powi(3) * 0.5) as f64;
        }
        assert!((est - reference).abs() / reference < 0.01, "{est} vs {reference}");
        assert!(sample_light(&light, Vec3::new(0.2, 2.0, 0.2), Vec2::splat(0.3)).is_none());
    }
}
