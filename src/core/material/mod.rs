//! Surface materials: Lambertian diffuse, Phong, perfect mirror, dielectric (exact Fresnel,
//! Snell refraction, total internal reflection) and emissive; colours may come from textures.

pub mod bsdf;
pub mod fresnel;
pub mod texture;

pub use texture::Texture;

use glam::{Vec2, Vec3};
use std::sync::Arc;

/// A colour that is either constant or looked up in a texture by UV.
#[derive(Clone, Debug)]
pub enum ColorSource {
    Constant(Vec3),
    Texture(Arc<Texture>),
}

impl ColorSource {
    #[inline]
    pub fn eval(&self, uv: Vec2) -> Vec3 {
        match self {
            ColorSource::Constant(c) => *c,
            ColorSource::Texture(t) => t.sample(uv),
        }
    }

    pub fn is_textured(&self) -> bool {
        matches!(self, ColorSource::Texture(_))
    }

    /// The mean colour (of the texture, or the constant), for decisions that need one value.
    pub fn average(&self) -> Vec3 {
        match self {
            ColorSource::Constant(c) => *c,
            ColorSource::Texture(t) => t.average(),
        }
    }
}

#[derive(Clone, Debug)]
pub enum Material {
    /// Lambertian reflection with the given albedo.
    Diffuse { albedo: ColorSource },
    /// Lambertian plus a normalised Phong lobe: `f = kd/pi + ks (n+2)/(2 pi) cos^n(alpha)`,
    /// alpha the angle between the mirror direction of the light and the viewer.
    Phong { diffuse: ColorSource, specular: Vec3, shininess: f32 },
    /// Perfect specular reflection, scaled by `color`.
    Mirror { color: Vec3 },
    /// Smooth dielectric interface with relative index `ior` (inside over outside); the
    /// transmitted part is tinted by `tint`.
    Dielectric { ior: f32, tint: Vec3 },
    /// A light-emitting surface with the given radiance (one-sided: towards the outside of
    /// a sphere, the winding side of a triangle) that also reflects diffusely with `albedo`
    /// (zero unless the scene asks for it).
    Emissive { radiance: Vec3, albedo: Vec3 },
}

impl Material {
    /// Whether the material has a non-delta (glossy or diffuse) reflection component.
    pub fn is_diffuse_like(&self) -> bool {
        match self {
            Material::Diffuse { .. } | Material::Phong { .. } => true,
            Material::Emissive { albedo, .. } => albedo.max_element() > 0.0,
            _ => false,
        }
    }

    pub fn is_specular(&self) -> bool {
        matches!(self, Material::Mirror { .. } | Material::Dielectric { .. })
    }

    /// The diffuse colour at `uv` (Lambertian albedo, Phong's diffuse part), zero for
    /// materials with no diffuse part.
    pub fn diffuse_colour(&self, uv: Vec2) -> Vec3 {
        match self {
            Material::Diffuse { albedo } => albedo.eval(uv),
            Material::Phong { diffuse, .. } => diffuse.eval(uv),
            _ => Vec3::ZERO,
        }
    }

    pub fn is_textured(&self) -> bool {
        match self {
            Material::Diffuse { albedo } => albedo.is_textured(),
            Material::Phong { diffuse, .. } => diffuse.is_textured(),
            _ => false,
        }
    }
}
