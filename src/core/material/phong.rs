//! Lambertian plus a normalised Phong lobe, each sampled in proportion to its luminance.

use super::bsdf::{Lobes, Model, Shading, non_delta_sample};
use super::color_source::{TEXTURE_FILTER, check_texture_filter};
use super::fresnel::reflect;
use super::texture_filter::Footprint;
use super::{BsdfSample, BuildError, ColorSource, Material, MaterialBuild, TextureSource};
use crate::core::color::luminance;
use crate::core::describe::{Description, Params, Range, Spec};
use crate::core::math::Frame;
use crate::core::math::sampling::{
    cosine_hemisphere, cosine_hemisphere_pdf, power_cosine, power_cosine_pdf,
};
use glam::{Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

pub static DESCRIPTION: Description<MaterialBuild> = Description::new(
    "phong",
    "Lambertian plus a normalised Phong lobe about the mirror direction.",
    &[
        Spec::color("color", "Colour", [0.5; 3]).doc("diffuse albedo (where there is no texture)"),
        Spec::color("specular", "Specular", [0.2; 3]).doc("reflectance of the Phong lobe"),
        Spec::float("shininess", "Shininess", 50.0, Range::NonNegative)
            .slider(0.0, 10_000.0, 0.5)
            .doc("Phong exponent n: the lobe is cos^n about the mirror direction"),
        Spec::file("texture", "Texture").doc("JPEG or PNG for the diffuse albedo"),
        TEXTURE_FILTER,
    ],
    MaterialBuild { build, emits: false },
)
.checked(check_texture_filter);

fn build(p: &Params, textures: &mut dyn TextureSource) -> Result<Material, BuildError> {
    Ok(Material::Phong(Phong {
        diffuse: ColorSource::from_params(p, "color", "texture", textures)?,
        specular: Vec3::from(p.triple("specular")),
        shininess: p.f32("shininess"),
    }))
}

/// `f = kd/pi + ks (n+2)/(2 pi) cos^n(alpha)`, alpha the angle between the mirror direction
/// of the light and the viewer.
#[derive(Clone, Debug)]
pub struct Phong {
    pub diffuse: ColorSource,
    pub specular: Vec3,
    pub shininess: f32,
}

impl Phong {
    /// The Phong lobe's sampling density of `wi`: cos^n about the mirror direction of `wo`.
    fn lobe_pdf(&self, sh: &Shading, wo: Vec3, wi: Vec3) -> f32 {
        power_cosine_pdf(reflect(wo, sh.n).dot(wi).max(0.0), self.shininess)
    }

    /// The highlight's BSDF value, from the lobe's density there.
    fn highlight(&self, lobe_pdf: f32) -> Vec3 {
        let n = self.shininess;
        self.specular * ((n + 2.0) / (n + 1.0) * lobe_pdf)
    }
}

/// Probability of choosing the diffuse lobe.
fn diffuse_probability(kd: Vec3, ks: Vec3) -> f32 {
    let (d, s) = (luminance(kd), luminance(ks));
    if d + s <= 0.0 { 1.0 } else { d / (d + s) }
}

impl Model for Phong {
    fn lobes(&self) -> Lobes {
        if self.specular == Vec3::ZERO {
            Lobes::DIFFUSE
        } else {
            Lobes::DIFFUSE.with(Lobes::GLOSSY)
        }
    }

    fn diffuse_colour(&self, uv: Vec2, footprint: Option<&Footprint>) -> Vec3 {
        self.diffuse.eval(uv, footprint)
    }

    fn is_textured(&self) -> bool {
        self.diffuse.is_textured()
    }

    fn eval(&self, sh: &Shading, wo: Vec3, wi: Vec3, cos: f32) -> (Vec3, f32) {
        let pd = diffuse_probability(sh.kd, self.specular);
        let lobe = self.lobe_pdf(sh, wo, wi);
        let f = sh.kd * FRAC_1_PI + self.highlight(lobe);
        (f, pd * cosine_hemisphere_pdf(cos) + (1.0 - pd) * lobe)
    }

    fn glossy_over_diffuse(&self, sh: &Shading, wo: Vec3, wi: Vec3) -> Vec3 {
        self.highlight(self.lobe_pdf(sh, wo, wi))
    }

    fn sample(&self, sh: &Shading, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        let wi = if u_lobe >= diffuse_probability(sh.kd, self.specular) {
            Frame::from_normal(reflect(wo, sh.n)).to_world(power_cosine(u, self.shininess))
        } else {
            Frame::from_normal(sh.n).to_world(cosine_hemisphere(u))
        };
        non_delta_sample(self, sh, wo, wi)
    }

    fn albedo(&self, sh: &Shading) -> Vec3 {
        sh.kd + self.specular
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::material::testing::albedo_two_ways;

    #[test]
    fn phong_sampling_agrees_with_uniform_integration() {
        for shininess in [5.0f32, 50.0] {
            let m = Material::Phong(Phong {
                diffuse: ColorSource::Constant(Vec3::splat(0.4)),
                specular: Vec3::splat(0.4),
                shininess,
            });
            let (a, b) = albedo_two_ways(&m, Vec3::new(0.5, 0.7, 0.0).normalize());
            assert!((a - b).abs() < 0.02 * b, "n = {shininess}: {a} vs {b}");
            assert!(a <= 0.8 + 1e-3);
        }
    }
}
