//! The scene file's serde schema: the fixed tables (the file, the camera) field for field;
//! the render settings, materials, lights and objects as TOML tables, whose keys the kinds'
//! descriptions read when converting to the typed [`SceneDoc`](super::SceneDoc).

use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use toml::Table;

#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawScene {
    pub camera: Option<RawCamera>,
    pub render: Option<Table>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub materials: BTreeMap<String, Table>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub lights: Vec<Table>,
    #[serde(default)]
    pub objects: Vec<Table>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub environment: Option<Table>,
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
