//! `SceneDoc`: the typed scene description that files hold and panels edit. Its conversion
//! from and to the file schema is in `convert.rs`, the checks that make it renderable in
//! `validate.rs`, and the bounds those checks enforce in [`limits`].

mod convert;
pub mod environment;
pub mod key_tables;
pub mod limits;
pub mod render;
mod validate;

pub use super::kernel::Kernel;
pub use crate::core::sampler::SamplerKind;
pub use environment::EnvironmentDoc;
pub use limits::{MAX_DEPTH_LIMIT, MAX_IMAGE_SIDE, MAX_PHOTONS, PHOTON_BYTES};

use super::shapes::ShapeKind;
use crate::core::describe::{KindDoc, Params};
use crate::core::light::LightKind;
use crate::core::material::MaterialKind;
use glam::{DAffine3, DQuat, DVec3};
use std::collections::BTreeMap;

#[derive(Clone, Debug, PartialEq)]
pub struct SceneDoc {
    pub camera: CameraDoc,
    pub render: RenderSettings,
    pub materials: BTreeMap<String, MaterialDoc>,
    pub lights: Vec<LightDoc>,
    pub objects: Vec<ObjectDoc>,
    /// The `[environment]` table, if the file has one.
    pub environment: Option<EnvironmentDoc>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct CameraDoc {
    pub position: [f32; 3],
    pub look_at: [f32; 3],
    pub up: [f32; 3],
    /// Vertical field of view, degrees.
    pub fov_y: f32,
    pub width: u32,
    pub height: u32,
}

pub use crate::core::integrator::IntegratorKind;

/// The render settings: those every integrator reads, typed, and `params`, the settings the
/// integrators declare (each key of every integrator, so that switching integrators keeps
/// them), read by the chosen one.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    pub integrator: IntegratorKind,
    /// Longest light path, in bounces.
    pub max_depth: u32,
    /// Samples per pixel (the progressive target).
    pub samples: u32,
    pub aa_threshold: f32,
    pub background: [f32; 3],
    pub seed: u64,
    /// Where camera paths draw their numbers (an added key): "sobol" (default) or
    /// "independent".
    pub sampler: SamplerKind,
    /// Adaptive sampling where the budget allows it (an added key, `core::adaptive`).
    pub adaptive: bool,
    /// The relative error (root relMSE) to stop at; 0: no target (an added key).
    pub noise: f32,
    /// The integrators' own settings (`render::integrator_specs`).
    pub params: Params,
}

impl Default for RenderSettings {
    fn default() -> Self {
        let mut r = RenderSettings {
            integrator: IntegratorKind::Photon,
            max_depth: 0,
            samples: 0,
            aa_threshold: 0.0,
            background: [0.0; 3],
            seed: 0,
            sampler: SamplerKind::Sobol,
            adaptive: true,
            noise: 0.0,
            params: Params::defaults(render::integrator_specs()),
        };
        r.set_common(&Params::defaults(render::COMMON));
        r
    }
}

/// A material of the scene: its kind (`material::MaterialKind`) and parameters.
pub type MaterialDoc = KindDoc<MaterialKind>;
/// A light of the scene (area lights are emissive objects).
pub type LightDoc = KindDoc<LightKind>;
/// An object's shape.
pub type ShapeDoc = KindDoc<ShapeKind>;

#[derive(Clone, Debug, PartialEq)]
pub struct ObjectDoc {
    /// Optional display name (an added key; the GUI's tree shows it).
    pub name: Option<String>,
    pub shape: ShapeDoc,
    /// Material name; meshes may leave it out to use their MTL materials.
    pub material: Option<String>,
    pub transform: Option<TransformDoc>,
}

/// Scale, then rotate about x, then y, then z (degrees), then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransformDoc {
    pub translate: [f64; 3],
    pub rotate: [f64; 3],
    pub scale: [f64; 3],
}

impl Default for TransformDoc {
    fn default() -> Self {
        TransformDoc { translate: [0.0; 3], rotate: [0.0; 3], scale: [1.0; 3] }
    }
}

impl TransformDoc {
    /// The object-to-world matrix `M = T Rz Ry Rx S`.
    pub fn matrix(&self) -> DAffine3 {
        let [rx, ry, rz] = self.rotate.map(f64::to_radians);
        let rotation =
            DQuat::from_rotation_z(rz) * DQuat::from_rotation_y(ry) * DQuat::from_rotation_x(rx);
        DAffine3::from_scale_rotation_translation(
            DVec3::from_array(self.scale),
            rotation,
            DVec3::from_array(self.translate),
        )
    }

    /// True when the transform scales equally on all axes (so a sphere stays a sphere).
    pub fn is_similarity(&self) -> bool {
        let [x, y, z] = self.scale.map(f64::abs);
        (x - y).abs() <= 1e-12 * x && (x - z).abs() <= 1e-12 * x
    }
}
