//! The scene file's serde schema, field for field as in docs/scene-format.md. Kind-specific
//! fields are optional here and checked per kind when converting to the typed
//! [`SceneDoc`](super::SceneDoc), so that TOML errors keep exact positions.

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawScene {
    pub camera: Option<RawCamera>,
    pub render: Option<RawRender>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub materials: BTreeMap<String, RawMaterial>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lights: Vec<RawLight>,
    #[serde(default)]
    pub objects: Vec<RawObject>,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawCamera {
    pub position: Option<[f32; 3]>,
    pub look_at: Option<[f32; 3]>,
    pub up: Option<[f32; 3]>,
    pub fov_y: Option<f32>,
    pub width: Option<u32>,
    pub height: Option<u32>,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawRender {
    pub integrator: Option<String>,
    pub max_depth: Option<u32>,
    pub samples: Option<u32>,
    pub aa_threshold: Option<f32>,
    pub photons: Option<u64>,
    pub caustic_photons: Option<u64>,
    pub k_nearest: Option<u32>,
    pub max_radius: Option<f32>,
    pub background: Option<[f32; 3]>,
    pub seed: Option<u64>,
    pub kernel: Option<String>,
    pub final_gather: Option<u32>,
    pub shadow_photons: Option<bool>,
    pub sppm_radius: Option<f32>,
    pub sampler: Option<String>,
    pub vcm_radius: Option<f32>,
    pub vcm_alpha: Option<f32>,
    pub light_paths: Option<u64>,
    pub vcm_strategies: Option<String>,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawMaterial {
    pub kind: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub color: Option<[f32; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub texture: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub specular: Option<[f32; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub shininess: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ior: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radiance: Option<[f32; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub albedo: Option<[f32; 3]>,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawLight {
    pub kind: Option<String>,
    pub position: Option<[f32; 3]>,
    pub intensity: Option<[f32; 3]>,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawObject {
    pub kind: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub center: Option<[f32; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub point: Option<[f32; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normal: Option<[f32; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub uv_scale: Option<f32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coefficients: Option<RawCoefficients>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub clip: Option<RawClip>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smooth: Option<bool>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transform: Option<RawTransform>,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawCoefficients {
    #[serde(default, skip_serializing_if = "is_zero")]
    pub a: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub b: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub c: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub d: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub e: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub f: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub g: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub h: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub i: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub j: f64,
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawClip {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawTransform {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub translate: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotate: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub scale: Option<[f64; 3]>,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}
