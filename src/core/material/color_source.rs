//! A colour that is either constant or read from an image texture by UV (through the
//! material's `texture_filter`), and how a material file builds one from its `color`,
//! `texture` and `texture_filter` keys.

use super::texture::Texture;
use super::texture_filter::{Footprint, TextureFilter};
use crate::core::describe::{DefaultValue, KeyError, KeyPath, Params, Spec, Value};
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
    Texture(Arc<Texture>, TextureFilter),
}

/// The `texture_filter` key of a textured material.
pub const TEXTURE_FILTER: Spec =
    Spec::choice("texture_filter", "Texture filter", "trilinear", TextureFilter::NAMES)
        .optional(DefaultValue::Choice("trilinear"))
        .doc(
            "how the texture is filtered over a camera ray's footprint (trilinear when left \
             out): nearest (one bilinear read at the point, as before MIP maps), bilinear \
             (one MIP level), trilinear (two, blended), ewa (elliptical: sharper toward a \
             horizon, slower)",
        );

/// A `texture_filter` is refused on a material without a `texture`: it would filter nothing.
pub fn check_texture_filter(p: &Params, path: &KeyPath) -> Result<(), KeyError> {
    if p.is_set("texture_filter") && p.file("texture").is_none() {
        return Err(KeyError::new(
            path.key("texture_filter"),
            "`texture_filter` needs a `texture` on the same material",
        ));
    }
    Ok(())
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
                let texture = textures.texture(file).map_err(|e| (texture_key, e))?;
                let filter = match p.get("texture_filter") {
                    Some(Value::Choice(name)) => TextureFilter::from_name(name)
                        .ok_or(("texture_filter", format!("unknown filter {name:?}")))?,
                    _ => TextureFilter::default(),
                };
                ColorSource::Texture(texture, filter)
            }
            None => ColorSource::Constant(Vec3::from(p.triple(color_key))),
        })
    }

    /// The colour at `uv`, filtered over `footprint` by the material's filter where there is
    /// one (a camera path's), else read at the point (a light path's).
    #[inline]
    pub fn eval(&self, uv: Vec2, footprint: Option<&Footprint>) -> Vec3 {
        match (self, footprint) {
            (ColorSource::Constant(c), _) => *c,
            (ColorSource::Texture(t, _), None) => t.sample(uv),
            (ColorSource::Texture(t, filter), Some(f)) => t.filtered(uv, f, *filter),
        }
    }

    pub fn is_textured(&self) -> bool {
        matches!(self, ColorSource::Texture(..))
    }

    /// The texture, if the colour comes from one.
    pub fn texture(&self) -> Option<&Arc<Texture>> {
        match self {
            ColorSource::Texture(t, _) => Some(t),
            ColorSource::Constant(_) => None,
        }
    }

    /// The mean colour (of the texture, or the constant), for decisions that need one value.
    pub fn average(&self) -> Vec3 {
        match self {
            ColorSource::Constant(c) => *c,
            ColorSource::Texture(t, _) => t.average(),
        }
    }
}
