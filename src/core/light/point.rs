//! An isotropic point light: a delta light, seen by shadow rays, never hit.

use super::model::{DeltaIllumination, EmissionPoint, LightModel};
use super::{Light, LightBuild, LightSample};
use crate::core::color::luminance;
use crate::core::describe::{Description, Params, Spec};
use crate::core::math::sampling::uniform_sphere;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

pub static DESCRIPTION: Description<LightBuild> = Description::new(
    "point",
    "An isotropic point light.",
    &[
        Spec::point("position", "Position", [0.0, 2.0, 1.0]).required().unit("m"),
        Spec::radiance("intensity", "Intensity", [5.0; 3])
            .required()
            .unit("W/sr")
            .doc("radiant intensity"),
    ],
    build,
);

fn build(p: &Params) -> Light {
    let [position, intensity] = ["position", "intensity"].map(|k| Vec3::from(p.triple(k)));
    Light::Point(PointLight { position, intensity })
}

/// An isotropic point light with radiant intensity `intensity` (W/sr).
#[derive(Clone, Debug)]
pub struct PointLight {
    pub position: Vec3,
    pub intensity: Vec3,
}

impl LightModel for PointLight {
    fn power(&self) -> f32 {
        4.0 * PI * luminance(self.intensity)
    }

    fn is_delta(&self) -> bool {
        true
    }

    fn delta_illumination(&self, p: Vec3) -> Option<DeltaIllumination> {
        let to = self.position - p;
        let dist2 = to.length_squared();
        if dist2 == 0.0 {
            return None;
        }
        Some(DeltaIllumination {
            wi: to / dist2.sqrt(),
            target: self.position,
            intensity: self.intensity,
            dist2,
        })
    }

    fn emission_point(&self, _draw: &mut dyn FnMut() -> Vec2) -> EmissionPoint {
        EmissionPoint::on_surface(self.position, Vec3::ZERO, Vec3::ZERO, 1.0)
    }

    fn emission_direction(&self, _e: &EmissionPoint, u: Vec2) -> (Vec3, f32) {
        (uniform_sphere(u), 1.0)
    }

    fn photon_flux(&self, _e: &EmissionPoint) -> Vec3 {
        self.intensity * (4.0 * PI)
    }

    fn aimed_flux(&self, _n: Vec3, _w: Vec3, _inv_pdf_area: f32, pdf: f32) -> Option<Vec3> {
        Some(self.intensity / pdf)
    }

    fn vcm_emission(&self, _e: &EmissionPoint, _cos: f32, choice: f32) -> (Vec3, f32) {
        (self.intensity, choice / (4.0 * PI))
    }

    fn emission_pdf(&self, choice: f32, _cos: f32, _wi: Vec3) -> f32 {
        choice / (4.0 * PI)
    }

    fn vcm_illumination(&self, ls: &LightSample, d2: f32) -> (Vec3, f32, f32) {
        (ls.radiance * d2, ls.pdf * d2, 1.0)
    }
}
