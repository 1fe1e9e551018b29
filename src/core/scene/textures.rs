//! Loads each texture file once per scene compile, however many materials use it.

use crate::core::material::Texture;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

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
}
