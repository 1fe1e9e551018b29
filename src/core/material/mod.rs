//! Surface materials, one model a file: Lambertian diffuse, Phong, perfect mirror,
//! dielectric (exact Fresnel, Snell refraction, total internal reflection; smooth or GGX-rough),
//! conductor (complex Fresnel per channel; smooth or rough), plastic (a diffuse base under a
//! smooth or rough coat) and emissive;
//! colours may come from textures. The registry below is the one list of them: it makes the
//! scene format's `MaterialKind` and the [`Material`] every integrator shades with, and
//! dispatches each method to the model's file with an exhaustive match. A new material is
//! its own file and one line here.

pub mod bsdf;
pub mod color_source;
pub mod conductor;
pub mod dielectric;
pub mod diffuse;
pub mod emissive;
pub mod fresnel;
pub mod microfacet;
pub mod mip;
pub mod mirror;
pub mod phong;
pub mod plastic;
pub mod rough_interface;
#[cfg(test)]
pub mod testing;
pub mod texture;
pub mod texture_filter;

pub use bsdf::{Branches, BsdfSample, Lobes, Model, Shading, Transport};
pub use color_source::{BuildError, ColorSource, TextureSource};
pub use texture::Texture;
pub use texture_filter::{Footprint, TextureFilter};

use crate::core::describe::Params;
use glam::{Vec2, Vec3};

/// What a material's description carries beside its parameters.
#[derive(Clone, Copy)]
pub struct MaterialBuild {
    /// The material from its parameters.
    pub build: fn(&Params, &mut dyn TextureSource) -> Result<Material, BuildError>,
    /// It emits light: only shapes that can be sampled may carry it.
    pub emits: bool,
}

/// Lists every material model: its variant, its type and its description. Generates the
/// kind enum of the scene format, the material enum, and the dispatch of [`Model`].
macro_rules! materials {
    ($($variant:ident($model:ty) => $desc:path),+ $(,)?) => {
        crate::kinds! {
            /// The kinds of material the scene format knows.
            pub enum MaterialKind: MaterialBuild, "material" { $($variant => $desc),+ }
        }

        /// A compiled material: one of the models.
        #[derive(Clone, Debug)]
        pub enum Material { $($variant($model)),+ }

        impl Material {
            pub fn lobes(&self) -> Lobes {
                match self { $(Material::$variant(m) => m.lobes()),+ }
            }

            /// The diffuse colour at `uv` (Lambertian albedo, Phong's diffuse part), zero
            /// for materials with no diffuse part.
            #[inline]
            pub fn diffuse_colour(&self, uv: Vec2, footprint: Option<&Footprint>) -> Vec3 {
                match self { $(Material::$variant(m) => m.diffuse_colour(uv, footprint)),+ }
            }

            pub fn is_textured(&self) -> bool {
                match self { $(Material::$variant(m) => m.is_textured()),+ }
            }

            /// The radiance an emitter sends to its outside.
            #[inline]
            pub fn emission(&self) -> Option<Vec3> {
                match self { $(Material::$variant(m) => m.emission()),+ }
            }

            /// The BSDF value of a purely Lambertian material, or None.
            #[inline]
            pub fn lambertian(&self, sh: &Shading) -> Option<Vec3> {
                match self { $(Material::$variant(m) => m.lambertian(sh)),+ }
            }

            /// The part of `eval_bsdf`'s value from a glossy lobe over a diffuse one
            /// (`Model::glossy_over_diffuse`), for reflection; zero elsewhere.
            #[inline]
            pub fn glossy_over_diffuse(&self, sh: &Shading, wo: Vec3, wi: Vec3) -> Vec3 {
                if wi.dot(sh.ng) <= 0.0 || wi.dot(sh.n) <= 0.0 || wo.dot(sh.n) <= 0.0 {
                    return Vec3::ZERO;
                }
                match self { $(Material::$variant(m) => m.glossy_over_diffuse(sh, wo, wi)),+ }
            }

            /// BSDF value (no cosine) and the pdf `sample_bsdf` would give `wi`, for the
            /// non-delta lobes, as radiance sees it; zero for delta lobes and for
            /// directions on a side the surface sends nothing to.
            #[inline]
            pub fn eval_bsdf(&self, sh: &Shading, wo: Vec3, wi: Vec3) -> (Vec3, f32) {
                self.eval_for(sh, wo, wi, Transport::Radiance)
            }

            /// The adjoint BSDF and the same pdf: what a light path carrying flux from
            /// `wo` (towards where the light came from) scatters towards `wi`.
            #[inline]
            pub fn eval_adjoint(&self, sh: &Shading, wo: Vec3, wi: Vec3) -> (Vec3, f32) {
                self.eval_for(sh, wo, wi, Transport::Importance)
            }

            #[inline]
            fn eval_for(&self, sh: &Shading, wo: Vec3, wi: Vec3, mode: Transport) -> (Vec3, f32) {
                match self { $(Material::$variant(m) => bsdf::eval_sided(m, sh, wo, wi, mode)),+ }
            }

            /// The probability that `sample_bsdf` picks a delta lobe for `wo`.
            #[inline]
            pub fn delta_probability(&self, sh: &Shading, wo: Vec3) -> f32 {
                match self { $(Material::$variant(m) => m.delta_probability(sh, wo)),+ }
            }

            /// Samples an incident direction for outgoing `wo`. None when the path ends here
            /// (absorbed, or a sample below the surface).
            #[inline]
            pub fn sample_bsdf(
                &self,
                sh: &Shading,
                wo: Vec3,
                u_lobe: f32,
                u: Vec2,
            ) -> Option<BsdfSample> {
                match self { $(Material::$variant(m) => m.sample(sh, wo, u_lobe, u)),+ }
            }

            /// The continuations of the delta lobes, each with its whole weight.
            #[inline]
            pub fn branches(&self, sh: &Shading, wo: Vec3) -> Branches {
                match self { $(Material::$variant(m) => m.branches(sh, wo)),+ }
            }

            /// The largest share of light the surface passes on, per channel.
            #[inline]
            pub fn albedo(&self, sh: &Shading) -> Vec3 {
                match self { $(Material::$variant(m) => m.albedo(sh)),+ }
            }

            /// Light passes it unchanged: the scene leaves it out.
            pub fn is_invisible(&self) -> bool {
                match self { $(Material::$variant(m) => m.is_invisible()),+ }
            }
        }
    };
}

materials! {
    Diffuse(diffuse::Diffuse) => diffuse::DESCRIPTION,
    Phong(phong::Phong) => phong::DESCRIPTION,
    Mirror(mirror::Mirror) => mirror::DESCRIPTION,
    Dielectric(dielectric::Dielectric) => dielectric::DESCRIPTION,
    Conductor(conductor::Conductor) => conductor::DESCRIPTION,
    Plastic(plastic::Plastic) => plastic::DESCRIPTION,
    Emissive(emissive::Emissive) => emissive::DESCRIPTION,
}
