//! VCM's settings: the keys it declares in the scene format, the strategies it combines,
//! and [`VcmSettings`], read from them (the automatic merging radius among them).

use super::Vcm;
use crate::core::describe::{Description, Range, Spec, Stage};
use crate::core::integrator::{Integrator, IntegratorBuild};
use crate::core::scene::Scene;
use crate::core::scene::doc::limits::MAX_PHOTONS;

/// The strategies vertex connection and merging combines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum VcmStrategies {
    /// Connections (bidirectional) and merging, weighted by multiple importance.
    #[default]
    All,
    /// Connections only: a bidirectional path tracer.
    Connect,
    /// Merging only (with emission reached along purely specular camera paths).
    Merge,
}

impl VcmStrategies {
    pub const ALL: [VcmStrategies; 3] =
        [VcmStrategies::All, VcmStrategies::Connect, VcmStrategies::Merge];
    /// The names in the scene format, in the order of [`VcmStrategies::ALL`].
    pub const NAMES: &[&str] = &["all", "connect", "merge"];

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    pub fn parse(s: &str) -> Option<VcmStrategies> {
        VcmStrategies::ALL.into_iter().find(|k| k.name() == s)
    }
}

pub static DESCRIPTION: Description<IntegratorBuild> = Description::new(
    "vcm",
    "Vertex connection and merging: light and camera sub-paths joined by connections and merging, balance-weighted.",
    &[
        Spec::choice("vcm_strategies", "VCM strategies", "all", VcmStrategies::NAMES)
            .invalidates(Stage::Image)
            .doc("all; connect (a bidirectional path tracer); merge (merging alone)"),
        Spec::float("vcm_radius", "VCM radius (0: auto)", 0.0, Range::NonNegative)
            .unit("m")
            .slider(0.0, 10.0, 0.001)
            .invalidates(Stage::Image)
            .doc("initial merging radius; 0 picks the pixel footprint at the median first hit"),
        Spec::float("vcm_alpha", "VCM alpha", 0.75, Range::AboveUpTo(0.0, 1.0))
            .slider(0.01, 1.0, 0.01)
            .invalidates(Stage::Image)
            .doc("the radius shrinks as r_i = r_1 / i^((1 - alpha) / 2)"),
        Spec::int("light_paths", "Light paths (0: pixels)", 0, 0, MAX_PHOTONS)
            .slider(0.0, MAX_PHOTONS as f64, 1000.0)
            .invalidates(Stage::Image)
            .doc("light sub-paths an iteration; 0 traces one a pixel"),
    ],
    build,
);

fn build(scene: &Scene) -> Box<dyn Integrator> {
    Box::new(Vcm::new(scene))
}

/// VCM's settings for a scene, the automatic ones resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VcmSettings {
    pub strategies: VcmStrategies,
    /// The first iteration's merging radius, metres.
    pub radius: f32,
    pub alpha: f32,
    /// Light sub-paths an iteration.
    pub light_paths: u64,
}

impl VcmSettings {
    pub fn of(scene: &Scene) -> VcmSettings {
        let p = &scene.settings.params;
        let (w, h) = (scene.camera.width, scene.camera.height);
        let radius = p.f32("vcm_radius");
        let light_paths = p.u64("light_paths");
        VcmSettings {
            strategies: VcmStrategies::parse(p.choice("vcm_strategies")).expect("of NAMES"),
            radius: if radius > 0.0 { radius } else { auto_radius(scene) },
            alpha: p.f32("vcm_alpha"),
            light_paths: if light_paths > 0 { light_paths } else { u64::from(w * h) },
        }
    }
}

/// The pixel footprint at the median distance of the camera's first hits (16 x 16 rays
/// across the image); 1 cm where none hits. At 30 s on scenes/quadric_ring.toml (256 x 256,
/// against Mitsuba twins of 8192 spp), twice the footprint gave relMSE 0.0031 and a mean
/// 0.62% low (the merging blur carries the caustic under the ring's wall, out of sight),
/// one footprint 0.0027 and -0.20%, half 0.0050 and -0.07%; on box_glass_mirror.toml
/// 0.0021, 0.0013 and 0.0011.
fn auto_radius(scene: &Scene) -> f32 {
    let cam = &scene.camera;
    let mut distances: Vec<f32> = (0..256)
        .filter_map(|i| {
            let (x, y) = ((i % 16) as f32 + 0.5, (i / 16) as f32 + 0.5);
            let ray = cam.ray(x / 16.0 * cam.width as f32, y / 16.0 * cam.height as f32);
            scene.geometry.intersect(&ray, f32::INFINITY).map(|h| h.t)
        })
        .collect();
    if distances.is_empty() {
        return 0.01;
    }
    let mid = distances.len() / 2;
    let (_, median, _) = distances.select_nth_unstable_by(mid, f32::total_cmp);
    cam.pixel_footprint(*median)
}
