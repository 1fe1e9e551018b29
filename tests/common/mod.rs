//! Helpers shared by the integration tests. Every test that builds an integrator, renders or
//! starts a session does it through these, so that a change of the core API touches this
//! file only.
#![allow(dead_code)]

use caustic::core::film::Film;
use caustic::core::integrator::path::{LightStrategy, PathTracer};
use caustic::core::integrator::photon::{PhotonMapper, PhotonSettings};
use caustic::core::integrator::sppm::Sppm;
use caustic::core::integrator::{self, Integrator};
use caustic::core::render::{RenderOptions, RenderStats, render};
use caustic::core::scene::{IntegratorKind, Scene, SceneDoc, parse_scene};
use caustic::core::session::{Session, SessionOptions};
use glam::Vec3;
use std::path::{Path, PathBuf};

/// The crate's `scenes/` folder, against which the tests' relative paths resolve.
pub fn scenes_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

/// Compiles a scene document, its relative paths resolved against `scenes/`.
pub fn compile(doc: &SceneDoc) -> Scene {
    Scene::compile(doc, &scenes_dir()).unwrap_or_else(|e| panic!("{e}"))
}

/// Compiles scene text; relative paths resolve against the crate's `scenes/` folder.
pub fn scene_from_str(src: &str) -> Scene {
    compile(&parse_scene(src, None).unwrap_or_else(|e| panic!("{e}")))
}

/// The integrator `kind` for `scene` (the photon mapper traces its photons here).
pub fn integrator(kind: IntegratorKind, scene: &Scene) -> Box<dyn Integrator> {
    integrator::create(kind, scene)
}

/// A photon mapper with the scene's settings.
pub fn photon_mapper(scene: &Scene) -> PhotonMapper {
    PhotonMapper::new(scene)
}

/// A photon mapper with explicit settings.
pub fn photon_mapper_with(scene: &Scene, settings: PhotonSettings) -> PhotonMapper {
    PhotonMapper::with_settings(scene, settings)
}

/// A path tracer with a light-sampling strategy.
pub fn path_tracer(max_depth: u32, strategy: LightStrategy) -> PathTracer {
    PathTracer { max_depth, strategy }
}

/// The SPPM integrator, before its first iteration.
pub fn sppm(scene: &Scene) -> Sppm {
    Sppm::new(scene)
}

/// Renders `spp` samples per pixel of `scene` with `integ`.
pub fn render_using(
    scene: &Scene,
    integ: &mut dyn Integrator,
    spp: u32,
    seed: u64,
) -> (Film, RenderStats) {
    let opts = RenderOptions { spp, seed, ..Default::default() };
    render(scene, integ, &opts)
}

/// Renders `spp` samples per pixel with integrator `kind`; returns the film, the render's
/// counts and the integrator (for its report).
pub fn render_with(
    scene: &Scene,
    kind: IntegratorKind,
    spp: u32,
    seed: u64,
) -> (Film, RenderStats, Box<dyn Integrator>) {
    let mut integ = integrator(kind, scene);
    let (film, stats) = render_using(scene, integ.as_mut(), spp, seed);
    (film, stats, integ)
}

/// Renders with the scene's integrator; panics if any sample came out NaN or infinite.
pub fn render_scene(scene: &Scene, spp: u32, seed: u64) -> Film {
    let (film, stats, _) = render_with(scene, scene.settings.integrator, spp, seed);
    assert_eq!(stats.non_finite, 0, "non-finite samples");
    film
}

/// The mean of an image.
pub fn mean(img: &[Vec3]) -> Vec3 {
    img.iter().copied().sum::<Vec3>() / img.len() as f32
}

/// Means of the 4 x 4 blocks of 8 x 8 pixels of a 32 x 32 image (all channels).
pub fn blocks(img: &[Vec3]) -> Vec<f64> {
    let mut b = vec![0.0f64; 16];
    for (i, p) in img.iter().enumerate() {
        let (x, y) = (i % 32, i / 32);
        b[(y / 8) * 4 + x / 8] += (p.x + p.y + p.z) as f64 / 64.0;
    }
    b
}

/// A 32 x 32 image agrees with the path tracer's `reference`: its mean within `mean_tol`
/// (relative, per channel) and each block's within `block_tol`.
pub fn assert_agrees(name: &str, img: &[Vec3], reference: &[Vec3], mean_tol: f32, block_tol: f64) {
    let (a, r) = (mean(img), mean(reference));
    let rel = ((a - r).abs() / r).max_element();
    assert!(rel < mean_tol, "{name}: mean {a} against the path tracer's {r}");
    for (i, (a, r)) in blocks(img).iter().zip(blocks(reference)).enumerate() {
        assert!((a / r - 1.0).abs() < block_tol, "{name}: block {i}: {a} against {r}");
    }
}

/// A progressive session on `doc`, its relative paths resolved against `scenes/`.
pub fn session_with(doc: SceneDoc, options: SessionOptions) -> Session {
    Session::new(doc, scenes_dir(), options)
}

/// A camera looking down -z at the origin from z = 3 with a narrow field of view.
pub const CAMERA: &str = "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 2.0\nwidth = 8\nheight = 8\n";

#[allow(unused_imports)]
pub use caustic::core::stress::meshes::icosphere;

/// An example scene's document from `scenes/`, resized to `width` (keeping its aspect) and
/// edited.
pub fn example_doc(name: &str, width: u32, edit: impl FnOnce(&mut SceneDoc)) -> SceneDoc {
    let (mut doc, _) = caustic::core::scene::load_scene(&scenes_dir().join(name)).unwrap();
    let aspect = doc.camera.height as f32 / doc.camera.width as f32;
    doc.camera.width = width;
    doc.camera.height = (width as f32 * aspect).round() as u32;
    edit(&mut doc);
    doc
}

/// An example scene from `scenes/`, resized to `width` (keeping its aspect) and edited.
pub fn example_scene(
    name: &str,
    width: u32,
    edit: impl FnOnce(&mut SceneDoc),
) -> (SceneDoc, Scene) {
    let doc = example_doc(name, width, edit);
    let scene = compile(&doc);
    (doc, scene)
}
