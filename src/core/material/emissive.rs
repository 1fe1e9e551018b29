//! A light-emitting surface: radiance to its outside (one-sided: towards the outside of a
//! sphere, the winding side of a triangle), and optionally a diffuse reflectance.

use super::bsdf::{Lobes, Model, Shading, non_delta_sample};
use super::{BsdfSample, BuildError, Material, MaterialBuild, TextureSource};
use crate::core::describe::{Description, Params, Spec};
use crate::core::math::Frame;
use crate::core::math::sampling::{cosine_hemisphere, cosine_hemisphere_pdf};
use glam::{Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

pub static DESCRIPTION: Description<MaterialBuild> = Description::new(
    "emissive",
    "An area light: emits to the outside of a sphere or the winding side of a triangle.",
    &[
        Spec::radiance("radiance", "Radiance", [5.0; 3])
            .required()
            .unit("W/(m^2 sr)")
            .doc("emitted radiance"),
        Spec::color("albedo", "Albedo", [0.0; 3]).doc("diffuse reflectance of the emitter"),
    ],
    MaterialBuild { build, emits: true },
);

fn build(p: &Params, _: &mut dyn TextureSource) -> Result<Material, BuildError> {
    Ok(Material::Emissive(Emissive {
        radiance: Vec3::from(p.triple("radiance")),
        albedo: Vec3::from(p.triple("albedo")),
    }))
}

/// Emits `radiance`; reflects diffusely with `albedo` (zero unless the scene asks for it).
#[derive(Clone, Debug)]
pub struct Emissive {
    pub radiance: Vec3,
    pub albedo: Vec3,
}

impl Emissive {
    fn reflects(&self) -> bool {
        self.albedo.max_element() > 0.0
    }
}

impl Model for Emissive {
    fn lobes(&self) -> Lobes {
        if self.reflects() { Lobes::DIFFUSE } else { Lobes::NONE }
    }

    fn emission(&self) -> Option<Vec3> {
        Some(self.radiance)
    }

    fn lambertian(&self, _sh: &Shading) -> Option<Vec3> {
        self.reflects().then(|| self.albedo * FRAC_1_PI)
    }

    fn eval(&self, _sh: &Shading, _wo: Vec3, _wi: Vec3, cos: f32) -> (Vec3, f32) {
        if self.reflects() {
            (self.albedo * FRAC_1_PI, cosine_hemisphere_pdf(cos))
        } else {
            (Vec3::ZERO, 0.0)
        }
    }

    fn sample(&self, sh: &Shading, wo: Vec3, _u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if !self.reflects() {
            return None;
        }
        let wi = Frame::from_normal(sh.n).to_world(cosine_hemisphere(u));
        non_delta_sample(self, sh, wo, wi)
    }

    fn albedo(&self, _sh: &Shading) -> Vec3 {
        self.albedo
    }
}
