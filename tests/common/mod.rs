//! Helpers shared by the integration tests.
#![allow(dead_code)]

use caustic::core::film::Film;
use caustic::core::integrator::{self, Integrator};
use caustic::core::render::{RenderOptions, RenderStats, render};
use caustic::core::scene::{IntegratorKind, Scene, parse_scene};
use std::path::Path;

/// Compiles scene text; relative paths resolve against the crate's `scenes/` folder.
pub fn scene_from_str(src: &str) -> Scene {
    let doc = parse_scene(src, None).unwrap_or_else(|e| panic!("{e}"));
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    Scene::compile(&doc, &base).unwrap_or_else(|e| panic!("{e}"))
}

/// Renders `spp` samples per pixel with integrator `kind`; returns the film, the render's
/// counts and the integrator (for its report).
pub fn render_with(
    scene: &Scene,
    kind: IntegratorKind,
    spp: u32,
    seed: u64,
) -> (Film, RenderStats, Box<dyn Integrator>) {
    let mut integ = integrator::create(kind, scene);
    let opts = RenderOptions {
        spp,
        seed,
        ..Default::default()
    };
    let (film, stats) = render(scene, integ.as_mut(), &opts);
    (film, stats, integ)
}

/// Renders with the scene's integrator; panics if any sample came out NaN or infinite.
pub fn render_scene(scene: &Scene, spp: u32, seed: u64) -> Film {
    let (film, stats, _) = render_with(scene, scene.settings.integrator, spp, seed);
    assert_eq!(stats.non_finite, 0, "non-finite samples");
    film
}

/// A camera looking down -z at the origin from z = 3 with a narrow field of view.
pub const CAMERA: &str = "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 2.0\nwidth = 8\nheight = 8\n";

#[allow(unused_imports)]
pub use caustic::core::stress::meshes::icosphere;

/// An example scene from `scenes/`, resized to `width` (keeping its aspect) and edited.
pub fn example_scene(
    name: &str,
    width: u32,
    edit: impl FnOnce(&mut caustic::core::scene::SceneDoc),
) -> (caustic::core::scene::SceneDoc, Scene) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name);
    let (mut doc, _) = caustic::core::scene::load_scene(&path).unwrap();
    let aspect = doc.camera.height as f32 / doc.camera.width as f32;
    doc.camera.width = width;
    doc.camera.height = (width as f32 * aspect).round() as u32;
    edit(&mut doc);
    let scene = Scene::compile(&doc, path.parent().unwrap()).unwrap();
    (doc, scene)
}
