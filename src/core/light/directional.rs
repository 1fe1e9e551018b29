//! A directional light (a sun): parallel rays of a given irradiance from outside the scene,
//! or with an `angle`, a disc of the sky that angular radius wide, of uniform radiance, as
//! bright in all as the irradiance says on a surface facing it (soft shadows). Without an
//! angle next-event estimation sees it as a delta direction; with one it samples the disc's
//! cone of directions, and rays that leave the scene into the cone see its radiance (weighted
//! by MIS against that sample). Photons and light sub-paths leave a disc across the scene's
//! bounding sphere (`scene_sphere.rs`), upstream, facing the sun's direction or one drawn
//! from its cone, so its power is the irradiance (or the radiance times the cone's solid
//! angle) times the disc's area (pbrt-v4's DistantLight, SmallVCM's DirectionalLight).

use super::model::{DeltaIllumination, EmissionPoint, LightModel};
use super::scene_sphere::SceneSphere;
use super::{Light, LightBuild, LightSample};
use crate::core::color::luminance;
use crate::core::describe::{Description, KeyError, KeyPath, Params, Range, Spec};
use crate::core::geometry::Aabb;
use crate::core::math::Frame;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

pub static DESCRIPTION: Description<LightBuild> = Description::<LightBuild>::new(
    "directional",
    "A distant light (a sun): parallel rays of the given irradiance, or a disc of sky `angle` wide.",
    &[
        Spec::direction("direction", "Direction", [-0.3, -1.0, -0.2])
            .required()
            .doc("the direction the light travels"),
        Spec::radiance("irradiance", "Irradiance", [3.0; 3])
            .required()
            .unit("W/m^2")
            .doc("on a surface facing the light"),
        Spec::float("angle", "Angle", 0.0, Range::NonNegative)
            .unit("degrees")
            .slider(0.0, 90.0, 0.01)
            .doc("angular radius, at most 90 (the Sun's is 0.27); 0 = a delta light, hard shadows"),
    ],
    build,
)
.checked(check);

fn check(p: &Params, path: &KeyPath) -> Result<(), KeyError> {
    let angle = p.f32("angle");
    if angle > 90.0 {
        return Err(KeyError::new(
            path.key("angle"),
            format!("a sun's angular radius is at most 90 degrees (a hemisphere), not {angle}"),
        ));
    }
    Ok(())
}

fn build(p: &Params) -> Light {
    let direction = Vec3::from(p.triple("direction")).normalize();
    let irradiance = Vec3::from(p.triple("irradiance"));
    let angle = p.f32("angle");
    Light::Directional(DirectionalLight {
        direction,
        irradiance,
        bounds: SceneSphere::default(),
        disc: SunDisc::new(-direction, angle.to_radians(), irradiance),
    })
}

/// Light travelling along `direction` (unit) with `irradiance` (W/m^2 on a surface facing
/// it), shining on the sphere that bounds the scene; from a disc of the sky if `disc`.
#[derive(Clone, Debug)]
pub struct DirectionalLight {
    pub direction: Vec3,
    pub irradiance: Vec3,
    pub bounds: SceneSphere,
    pub disc: Option<SunDisc>,
}

/// A sun's disc in the sky: the directions within an angular radius of the one towards it,
/// each bringing the same radiance, sampled uniformly over its cone.
#[derive(Clone, Copy, Debug)]
pub struct SunDisc {
    frame: Frame,
    /// 1 - cos of the angular radius, computed as 2 sin^2(angle / 2) so that a small sun
    /// keeps its digits.
    one_minus_cos: f32,
    pub radiance: Vec3,
}

impl SunDisc {
    /// The disc `angle` (radians, at most pi/2) around the unit direction `towards`, whose
    /// radiance gives `irradiance` on a surface facing it: L pi sin^2(angle) = E. None for
    /// an angle so small (or 0) that its radiance would not be a finite number: a delta sun.
    pub fn new(towards: Vec3, angle: f32, irradiance: Vec3) -> Option<SunDisc> {
        let half = (0.5 * angle).sin();
        let one_minus_cos = 2.0 * half * half;
        let sin2 = one_minus_cos * (2.0 - one_minus_cos);
        let radiance = irradiance / (PI * sin2);
        (one_minus_cos > 0.0 && radiance.is_finite()).then(|| SunDisc {
            frame: Frame::from_normal(towards),
            one_minus_cos,
            radiance,
        })
    }

    /// The solid-angle density of each direction of the cone.
    pub fn pdf(&self) -> f32 {
        1.0 / (2.0 * PI * self.one_minus_cos)
    }

    /// The cone's solid angle.
    pub fn solid_angle(&self) -> f32 {
        2.0 * PI * self.one_minus_cos
    }

    /// Whether the unit direction `d` looks into the disc: |d - n|^2 = 2 (1 - cos), which
    /// keeps its digits for a disc far narrower than 1 - cos can tell from 1 in f32.
    pub fn contains(&self, d: Vec3) -> bool {
        (d - self.frame.n).length_squared() <= 2.0 * self.one_minus_cos
    }

    /// A uniform direction of the cone for `u` in [0, 1)^2.
    pub fn sample(&self, u: Vec2) -> Vec3 {
        let t = u.x * self.one_minus_cos;
        let (cos, sin) = (1.0 - t, (t * (2.0 - t)).max(0.0).sqrt());
        let phi = 2.0 * PI * u.y;
        self.frame.to_world(Vec3::new(sin * phi.cos(), sin * phi.sin(), cos))
    }
}

impl DirectionalLight {
    /// The density of the direction `wi` (towards the sun) of next-event estimation and
    /// of emission (0 for a delta sun, whose direction no density describes).
    fn direction_pdf(&self, wi: Vec3) -> f32 {
        match &self.disc {
            Some(disc) if disc.contains(wi) => disc.pdf(),
            _ => 0.0,
        }
    }
}

impl LightModel for DirectionalLight {
    fn power(&self) -> f32 {
        let flux = match &self.disc {
            Some(disc) => luminance(disc.radiance) * disc.solid_angle(),
            None => luminance(self.irradiance),
        };
        flux * self.bounds.disc_area()
    }

    fn is_delta(&self) -> bool {
        self.disc.is_none()
    }

    fn is_finite(&self) -> bool {
        false
    }

    fn cover(&mut self, bounds: Aabb) {
        self.bounds = self.bounds.around(bounds);
    }

    fn delta_illumination(&self, p: Vec3) -> Option<DeltaIllumination> {
        self.disc.is_none().then(|| self.whitted_illumination(p)).flatten()
    }

    /// A sun with an angle is seen by Whitted as its centre: its irradiance from one
    /// direction, hard shadows.
    fn whitted_illumination(&self, p: Vec3) -> Option<DeltaIllumination> {
        Some(DeltaIllumination {
            wi: -self.direction,
            target: self.bounds.beyond(p, -self.direction),
            intensity: self.irradiance,
            dist2: 1.0,
        })
    }

    /// A delta sun's one direction, or a direction of the disc's cone.
    fn sample(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        let Some(disc) = &self.disc else {
            let d = self.delta_illumination(p)?;
            return Some(LightSample {
                wi: d.wi,
                point: d.target,
                radiance: d.intensity,
                pdf: 1.0,
                is_delta: true,
                light: 0,
            });
        };
        let wi = disc.sample(u);
        Some(LightSample {
            wi,
            point: self.bounds.beyond(p, wi),
            radiance: disc.radiance,
            pdf: disc.pdf(),
            is_delta: false,
            light: 0,
        })
    }

    fn pdf(&self, p: Vec3, point: Vec3, _n: Vec3) -> f32 {
        self.direction_pdf((point - p).normalize_or_zero())
    }

    fn arriving(&self, d: Vec3) -> Vec3 {
        match &self.disc {
            Some(disc) if disc.contains(d) => disc.radiance,
            _ => Vec3::ZERO,
        }
    }

    fn emission_point(&self, draw: &mut dyn FnMut() -> Vec2) -> EmissionPoint {
        let w = self.disc.map_or(self.direction, |disc| -disc.sample(draw()));
        let x = self.bounds.point_on_disc(w, draw());
        EmissionPoint::distant(x, w, self.bounds.disc_area())
    }

    fn emission_direction(&self, e: &EmissionPoint, _u: Vec2) -> (Vec3, f32) {
        (e.w, 1.0)
    }

    fn photon_flux(&self, e: &EmissionPoint) -> Vec3 {
        match &self.disc {
            Some(disc) => disc.radiance * (e.inv_pdf_area / disc.pdf()),
            None => self.irradiance * e.inv_pdf_area,
        }
    }

    fn aimable(&self) -> bool {
        false
    }

    fn aimed_flux(&self, _n: Vec3, _w: Vec3, _inv_pdf_area: f32, _pdf: f32) -> Option<Vec3> {
        None
    }

    /// The disc's area density, times the cone's direction density for a sun with an angle
    /// (a delta sun's direction takes none).
    fn vcm_emission(&self, e: &EmissionPoint, _cos: f32, choice: f32) -> (Vec3, f32) {
        match &self.disc {
            Some(disc) => (disc.radiance, choice * disc.pdf() / e.inv_pdf_area),
            None => (self.irradiance, choice / e.inv_pdf_area),
        }
    }

    fn emission_pdf(&self, choice: f32, _cos: f32, wi: Vec3) -> f32 {
        let direction = if self.disc.is_some() { self.direction_pdf(wi) } else { 1.0 };
        choice * direction / self.bounds.disc_area()
    }

    fn vcm_illumination(&self, ls: &LightSample, _d2: f32) -> (Vec3, f32, f32) {
        (ls.radiance, ls.pdf, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::core::light::model::LightModel;
    use std::f32::consts::PI;

    fn sun() -> DirectionalLight {
        let mut d = DirectionalLight {
            direction: Vec3::new(0.0, -1.0, 0.0),
            irradiance: Vec3::splat(3.0),
            bounds: SceneSphere::default(),
            disc: None,
        };
        d.cover(Aabb::from_points(&[Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 2.0, 1.0)]));
        d
    }

    /// Emission leaves a disc as wide as the bounding sphere, outside it, facing the
    /// direction; the shadow target lies beyond the sphere towards the light.
    #[test]
    fn the_disc_covers_the_scene_from_upstream() {
        let d = sun();
        let b = d.bounds;
        assert!((b.center - Vec3::new(0.0, 1.0, 0.0)).length() < 1e-6);
        assert!((b.radius - 3f32.sqrt()).abs() < 1e-5);
        let mut far = 0.0f32;
        for i in 0..64 {
            let u = Vec2::new((i % 8) as f32 / 8.0 + 0.06, (i / 8) as f32 / 8.0 + 0.06);
            let x = b.point_on_disc(d.direction, u);
            assert!((x.y - (1.0 + b.radius)).abs() < 1e-5, "upstream plane: {x:?}");
            far = far.max(Vec2::new(x.x, x.z).length());
        }
        assert!(far <= b.radius + 1e-5 && far > 0.8 * b.radius);
        let p = Vec3::new(0.5, 0.1, 0.2);
        let t = b.beyond(p, -d.direction);
        assert!((t - p).normalize().dot(Vec3::Y) > 0.99999);
        assert!((t - b.center).length() > b.radius);
        assert!((b.disc_area() - PI * 3.0).abs() < 1e-4);
    }

    /// A sun a hundredth of a degree wide keeps its cone: its samples lie in it and a
    /// direction twice as far out does not (1 - cos would round to 0 in f32 there); a sun
    /// too small for a finite radiance is a delta one.
    #[test]
    fn a_tiny_sun_keeps_its_cone() {
        let angle = 0.01f32.to_radians();
        let disc = SunDisc::new(Vec3::Y, angle, Vec3::ONE).expect("a disc");
        let frame = Frame::from_normal(Vec3::Y);
        for i in 0..256 {
            let u = Vec2::new((i % 16) as f32 / 16.0 + 0.03, (i / 16) as f32 / 16.0 + 0.03);
            assert!(disc.contains(disc.sample(u)));
        }
        let out = frame.to_world(Vec3::new((2.0 * angle).sin(), 0.0, (2.0 * angle).cos()));
        let edge = frame.to_world(Vec3::new((0.9 * angle).sin(), 0.0, (0.9 * angle).cos()));
        assert!(!disc.contains(out) && disc.contains(edge));
        let e = disc.radiance.x * PI * angle.sin() * angle.sin();
        assert!((e - 1.0).abs() < 1e-3, "irradiance {e}");
        assert!(SunDisc::new(Vec3::Y, 1e-30, Vec3::ONE).is_none());
    }
}
