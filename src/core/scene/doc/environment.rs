//! The `[environment]` table: light from every direction that escapes the scene, an
//! equirectangular image (oriented as Mitsuba 3's `envmap`) or a constant colour, scaled by
//! an intensity and turned as an object's transform turns. Its keys are specs, as the render
//! settings' are, so that the file, the checks, the editor and the key tables read one list.

use super::TransformDoc;
use crate::core::describe::toml_io::{read_params, write_params};
use crate::core::describe::{DefaultValue, Params, Range, Spec, check::check_value};
use crate::core::scene::error::{KeyError, KeyPath};
use glam::Mat3;
use toml::Table;

pub static ENVIRONMENT: &[Spec] = &[
    Spec::file("image", "Image").doc(
        "equirectangular image of the sky's radiance: EXR or Radiance HDR (PNG and JPEG are \
         read as sRGB); replaces `color`",
    ),
    Spec::radiance("color", "Color", [1.0; 3])
        .optional(DefaultValue::Triple([1.0; 3]))
        .doc("a constant radiance from every direction, where no image is given (default 1)"),
    Spec::float("intensity", "Intensity", 1.0, Range::NonNegative)
        .slider(0.0, 20.0, 0.01)
        .doc("scale of the radiance"),
    Spec::point("rotate", "Rotate", [0.0; 3])
        .unit("degrees")
        .doc("about x, then y, then z, as an object's transform"),
];

/// The environment of a scene: the values of [`ENVIRONMENT`]'s keys.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvironmentDoc {
    pub params: Params,
}

impl Default for EnvironmentDoc {
    fn default() -> Self {
        EnvironmentDoc { params: Params::defaults(ENVIRONMENT) }
    }
}

impl EnvironmentDoc {
    /// Reads the table at `path`, refusing keys it does not know by name.
    pub fn from_table(t: &Table, path: &KeyPath) -> Result<EnvironmentDoc, KeyError> {
        let unknown = |key: &str| {
            let known: Vec<&str> = ENVIRONMENT.iter().map(|s| s.key).collect();
            KeyError::new(
                path.key(key),
                format!("unknown field `{key}`, expected one of {}", known.join(", ")),
            )
        };
        let missing = |s: &Spec| s.key.to_string();
        let params = read_params(ENVIRONMENT, t, path, &[], &unknown, &missing)?;
        Ok(EnvironmentDoc { params })
    }

    pub fn to_table(&self) -> Table {
        let mut t = Table::new();
        write_params(ENVIRONMENT, &self.params, &mut t);
        t
    }

    /// Every key against its spec; an image and a colour together are refused.
    pub fn validate(&self, path: &KeyPath) -> Result<(), KeyError> {
        for spec in ENVIRONMENT {
            let v = self.params.get(spec.key).expect("every environment key");
            check_value(spec, v, &path.key(spec.key))?;
        }
        if self.image().is_some() && self.params.is_set("color") {
            return Err(KeyError::new(
                path.key("color"),
                "an environment is an image or a constant colour, not both",
            ));
        }
        Ok(())
    }

    /// The image file, relative to the scene file.
    pub fn image(&self) -> Option<&str> {
        self.params.file("image")
    }

    /// The constant radiance (before the intensity), where there is no image.
    pub fn color(&self) -> [f32; 3] {
        if self.params.is_set("color") { self.params.triple("color") } else { [1.0; 3] }
    }

    pub fn intensity(&self) -> f32 {
        self.params.f32("intensity")
    }

    /// The map-to-world rotation `Rz Ry Rx`, as an object's transform.
    pub fn rotation(&self) -> Mat3 {
        let rotate = self.params.triple("rotate").map(f64::from);
        TransformDoc { rotate, ..TransformDoc::default() }.matrix().matrix3.as_mat3()
    }
}
