//! A colour that is either constant or read from an image texture by UV, and how a material
//! file builds one from its `color` and `texture` keys.

use super::texture::Texture;
use crate::core::describe::Params;
use glam::{Vec2, Vec3};
use std::sync::Arc;

/// Where a material's build reads its texture files (the scene's cache, which resolves
/// names against the scene file's folder and loads each file once).
pub trait TextureSource {
    fn texture(&mut self, file: &str) -> Result<Arc<Texture>, String>;
}

/// A material that could not be built: the key at fault and why.
pub type BuildError = (&'static str, String);

/// A colour that is either constant or looked up in a texture by UV.
#[derive(Clone, Debug)]
pub enum ColorSource {
    Constant(Vec3),
    Texture(Arc<Texture>),
}

impl ColorSource {
    /// The texture named by `texture_key` if there is one, else the constant `color_key`.
    pub fn from_params(
        p: &Params,
        color_key: &'static str,
        texture_key: &'static str,
        textures: &mut dyn TextureSource,
    ) -> Result<ColorSource, BuildError> {
        Ok(match p.file(texture_key) {
            Some(file) => {
                ColorSource::Texture(textures.texture(file).map_err(|e| (texture_key, e))?)
            }
            None => ColorSource::Constant(Vec3::from(p.triple(color_key))),
        })
    }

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
