//! Loads each texture file once per scene compile, however many materials use it (its MIP
//! chain built once with it, and shared).

use crate::core::material::Texture;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;

#[derive(Default)]
pub struct TextureCache {
    loaded: HashMap<PathBuf, Arc<Texture>>,
}

impl TextureCache {
    pub fn get(&mut self, path: &Path) -> Result<Arc<Texture>, String> {
        if let Some(t) = self.loaded.get(path) {
            return Ok(t.clone());
        }
        let t = Arc::new(Texture::load(path)?);
        self.loaded.insert(path.to_path_buf(), t.clone());
        Ok(t)
    }

    /// How many textures were loaded, the bytes their MIP chains take, and how long the
    /// chains took to build.
    pub fn summary(&self) -> (usize, usize, Duration) {
        let bytes = self.loaded.values().map(|t| t.memory()).sum();
        let time = self.loaded.values().map(|t| t.build_time).sum();
        (self.loaded.len(), bytes, time)
    }
}
