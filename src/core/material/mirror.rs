//! A perfect mirror: one delta lobe, scaled by its colour.

use super::bsdf::{Branch, Branches, Lobes, Model, Shading};
use super::fresnel::reflect;
use super::{BsdfSample, BuildError, Material, MaterialBuild, TextureSource};
use crate::core::describe::{Description, Params, Spec};
use glam::{Vec2, Vec3};

pub static DESCRIPTION: Description<MaterialBuild> = Description::new(
    "mirror",
    "Perfect specular reflection.",
    &[Spec::color("color", "Reflectance", [1.0; 3]).doc("reflectance per channel")],
    MaterialBuild { build, emits: false },
);

fn build(p: &Params, _: &mut dyn TextureSource) -> Result<Material, BuildError> {
    Ok(Material::Mirror(Mirror { color: Vec3::from(p.triple("color")) }))
}

/// Perfect specular reflection, scaled by `color`.
#[derive(Clone, Debug)]
pub struct Mirror {
    pub color: Vec3,
}

impl Model for Mirror {
    fn lobes(&self) -> Lobes {
        Lobes::DELTA_REFLECTION
    }

    fn sample(&self, sh: &Shading, wo: Vec3, _u_lobe: f32, _u: Vec2) -> Option<BsdfSample> {
        Some(BsdfSample::mirrored(sh, wo, self.color))
    }

    fn branches(&self, sh: &Shading, wo: Vec3) -> Branches {
        Branches::one(Branch { wi: reflect(wo, sh.n), weight: self.color, transmitted: false })
    }

    fn albedo(&self, _sh: &Shading) -> Vec3 {
        self.color
    }
}
