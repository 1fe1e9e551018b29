//! A perfect mirror: one delta lobe, scaled by its colour.

use super::bsdf::{Branch, Branches, Lobes, Model, Shading};
use super::fresnel::reflect;
use super::{BsdfSample, BuildError, Material, MaterialBuild, TextureSource};
use crate::core::describe::{Description, Params, Spec, no_check};
use glam::{Vec2, Vec3};

pub static DESCRIPTION: Description<MaterialBuild> = Description {
    name: "mirror",
    doc: "Perfect specular reflection.",
    params: &[Spec::color("color", [1.0; 3]).label("Reflectance").doc("reflectance per channel")],
    check: no_check,
    build: MaterialBuild { build, emits: false },
};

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
        Some(BsdfSample {
            wi: reflect(wo, sh.n),
            weight: self.color,
            pdf: 1.0,
            is_delta: true,
            eta: 1.0,
            transmitted: false,
        })
    }

    fn branches(&self, sh: &Shading, wo: Vec3) -> Branches {
        Branches::one(Branch { wi: reflect(wo, sh.n), weight: self.color, transmitted: false })
    }

    fn albedo(&self, _sh: &Shading) -> Vec3 {
        self.color
    }
}
