//! Scenes: the TOML scene format (docs/scene-format.md) read into a typed [`SceneDoc`], checked,
//! and compiled with its meshes and textures into a renderable [`Scene`].

pub mod compile;
pub mod doc;
pub mod edit;
pub mod error;
pub mod features;
pub mod kernel;
pub mod locate;
pub mod obj;
mod obj_lines;
pub mod ply;
pub mod presets;
pub mod raw;
pub mod shapes;
pub mod textures;

pub use compile::{Scene, TextureSummary, camera_from_doc};
pub use doc::{IntegratorKind, RenderSettings, SceneDoc};
pub use error::{KeyError, KeyPath, SceneError};

use locate::{Locator, line_of_offset};
use std::path::{Path, PathBuf};

/// The built-in default scene, compiled into the binary.
pub const DEFAULT_SCENE: &str = include_str!("../../../scenes/default.toml");

/// Folder the built-in default scene's relative paths are resolved against.
pub fn default_scene_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

/// A scene compiled from text that must be valid (tests' inline scenes), its files
/// relative to the working directory.
#[cfg(test)]
pub fn compile_text(src: &str) -> Scene {
    Scene::compile(&parse_scene(src, None).expect("scene text"), Path::new("."))
        .expect("a scene that compiles")
}

/// Parses scene text; `file` is used only to name it in errors.
pub fn parse_scene(src: &str, file: Option<&Path>) -> Result<SceneDoc, SceneError> {
    let file_buf = file.map(Path::to_path_buf);
    let raw: raw::RawScene = toml::from_str(src).map_err(|e| {
        let offset = e.span().map(|s| s.start);
        let locator = Locator::new(src);
        let key = offset
            .and_then(|o| locator.path_at(o))
            .map(|p| p.to_string())
            .filter(|k| !k.is_empty());
        SceneError {
            file: file_buf.clone(),
            line: offset.map(|o| line_of_offset(src, o)),
            key,
            message: e.message().to_string(),
        }
    })?;
    let doc = SceneDoc::from_raw(raw).map_err(|e| locate_error(e, src, file))?;
    doc.validate().map_err(|e| locate_error(e, src, file))?;
    Ok(doc)
}

/// Ties a key error to the line of its key in `src`.
pub fn locate_error(e: KeyError, src: &str, file: Option<&Path>) -> SceneError {
    let line = Locator::new(src).line_of(&e.path);
    SceneError::from_key_error(e, file.map(Path::to_path_buf), line)
}

/// Reads and parses a scene file.
pub fn load_scene_doc(path: &Path) -> Result<(SceneDoc, String), SceneError> {
    let src = std::fs::read_to_string(path).map_err(|e| SceneError {
        file: Some(path.to_path_buf()),
        line: None,
        key: None,
        message: format!("cannot read scene: {e}"),
    })?;
    let doc = parse_scene(&src, Some(path))?;
    Ok((doc, src))
}

/// Reads, parses and compiles a scene file; every error names file, line and key.
pub fn load_scene(path: &Path) -> Result<(SceneDoc, Scene), SceneError> {
    let (doc, src) = load_scene_doc(path)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let scene = Scene::compile(&doc, base).map_err(|e| locate_error(e, &src, Some(path)))?;
    Ok((doc, scene))
}

/// The built-in default scene, parsed and compiled.
pub fn load_default_scene() -> Result<(SceneDoc, Scene), SceneError> {
    let name = Path::new("<built-in default scene>");
    let doc = parse_scene(DEFAULT_SCENE, Some(name))?;
    let scene = Scene::compile(&doc, &default_scene_dir())
        .map_err(|e| locate_error(e, DEFAULT_SCENE, Some(name)))?;
    Ok((doc, scene))
}
