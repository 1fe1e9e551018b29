//! An isotropic point light: a delta light, seen by shadow rays, never hit.

use super::{Light, LightBuild};
use crate::core::describe::{Description, Params, Spec, no_check};
use glam::Vec3;

pub static DESCRIPTION: Description<LightBuild> = Description {
    name: "point",
    doc: "An isotropic point light.",
    params: &[
        Spec::point("position", [0.0, 2.0, 1.0]).required().label("Position").unit("m"),
        Spec::radiance("intensity", [5.0; 3])
            .required()
            .label("Intensity")
            .unit("W/sr")
            .doc("radiant intensity"),
    ],
    check: no_check,
    build,
};

fn build(p: &Params) -> Light {
    Light::Point(PointLight {
        position: Vec3::from(p.triple("position")),
        intensity: Vec3::from(p.triple("intensity")),
    })
}

/// An isotropic point light with radiant intensity `intensity` (W/sr).
#[derive(Clone, Debug)]
pub struct PointLight {
    pub position: Vec3,
    pub intensity: Vec3,
}
