//! Lambertian diffuse reflection, its albedo constant or from a texture.

use super::bsdf::{Lobes, Model, Shading, non_delta_sample};
use super::color_source::{TEXTURE_FILTER, check_texture_filter};
use super::texture_filter::Footprint;
use super::{BsdfSample, BuildError, ColorSource, Material, MaterialBuild, TextureSource};
use crate::core::describe::{Description, Params, Spec};
use crate::core::math::Frame;
use crate::core::math::sampling::{cosine_hemisphere, cosine_hemisphere_pdf};
use glam::{Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

pub static DESCRIPTION: Description<MaterialBuild> = Description::new(
    "diffuse",
    "Lambertian reflection.",
    &[
        Spec::color("color", "Colour", [0.5; 3]).doc("albedo (where there is no texture)"),
        Spec::file("texture", "Texture").doc("JPEG or PNG read by the UVs; replaces `color`"),
        TEXTURE_FILTER,
    ],
    MaterialBuild { build, emits: false },
)
.checked(check_texture_filter);

fn build(p: &Params, textures: &mut dyn TextureSource) -> Result<Material, BuildError> {
    Ok(Material::Diffuse(Diffuse {
        albedo: ColorSource::from_params(p, "color", "texture", textures)?,
    }))
}

/// Lambertian reflection with the given albedo.
#[derive(Clone, Debug)]
pub struct Diffuse {
    pub albedo: ColorSource,
}

impl Model for Diffuse {
    fn lobes(&self) -> Lobes {
        Lobes::DIFFUSE
    }

    fn diffuse_colour(&self, uv: Vec2, footprint: Option<&Footprint>) -> Vec3 {
        self.albedo.eval(uv, footprint)
    }

    fn is_textured(&self) -> bool {
        self.albedo.is_textured()
    }

    fn lambertian(&self, sh: &Shading) -> Option<Vec3> {
        Some(sh.kd * FRAC_1_PI)
    }

    fn eval(&self, sh: &Shading, _wo: Vec3, _wi: Vec3, cos: f32) -> (Vec3, f32) {
        (sh.kd * FRAC_1_PI, cosine_hemisphere_pdf(cos))
    }

    fn sample(&self, sh: &Shading, wo: Vec3, _u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        let wi = Frame::from_normal(sh.n).to_world(cosine_hemisphere(u));
        non_delta_sample(self, sh, wo, wi)
    }

    fn albedo(&self, sh: &Shading) -> Vec3 {
        sh.kd
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::material::testing::albedo_two_ways;

    #[test]
    fn lambertian_sampling_weight_is_the_albedo() {
        let m = Material::Diffuse(Diffuse { albedo: ColorSource::Constant(Vec3::splat(0.7)) });
        let (a, b) = albedo_two_ways(&m, Vec3::new(0.3, 0.8, 0.1).normalize());
        assert!((a - 0.7).abs() < 1e-4 && (b - 0.7).abs() < 5e-3, "{a} {b}");
    }
}
