//! Photon mapping's settings: the keys it declares in the scene format (some shared with
//! SPPM, which reads the same values), and [`PhotonSettings`], read from them.

use super::PhotonMapper;
use super::kernel::Kernel;
use crate::core::describe::{Description, Range, Spec, Stage, Value};
use crate::core::integrator::{Integrator, IntegratorBuild};
use crate::core::scene::Scene;
use crate::core::scene::doc::limits::{MAX_PHOTONS, PHOTON_BYTES};

/// Photon counts above [`MAX_PHOTONS`] would not fit in memory.
fn fits_in_memory(v: &Value) -> Result<(), String> {
    match v {
        Value::Int(n) if *n > MAX_PHOTONS => Err(format!(
            "{n} photons would not fit in memory: they would need about {:.1} GB \
             ({PHOTON_BYTES} bytes each with their kd-tree); at most {MAX_PHOTONS}",
            *n as f64 * PHOTON_BYTES as f64 / 1e9
        )),
        _ => Ok(()),
    }
}

/// Turning the final gather on or off changes which maps are traced; its count only the
/// estimate.
fn final_gather_edit(old: &Value, new: &Value) -> Stage {
    if (*old == Value::Int(0)) != (*new == Value::Int(0)) {
        Stage::Photons
    } else {
        Stage::Estimate
    }
}

pub const PHOTONS: Spec = Spec::int("photons", "Photons", 200_000, 0, u64::MAX)
    .slider(0.0, MAX_PHOTONS as f64, 1000.0)
    .check(fits_in_memory)
    .invalidates(Stage::Photons)
    .doc("photons in the global map");
pub const CAUSTIC_PHOTONS: Spec =
    Spec::int("caustic_photons", "Caustic photons", 1_000_000, 0, u64::MAX)
        .slider(0.0, MAX_PHOTONS as f64, 1000.0)
        .check(fits_in_memory)
        .invalidates(Stage::Photons)
        .doc("photons in the caustic map, aimed at the specular and glossy objects");
pub const K_NEAREST: Spec = Spec::int("k_nearest", "k nearest", 64, 1, u32::MAX as u64)
    .slider(1.0, 4096.0, 1.0)
    .invalidates(Stage::Estimate)
    .doc("photons in each density estimate");

pub static DESCRIPTION: Description<IntegratorBuild> = Description::new(
    "photon",
    "Jensen's two-pass photon mapping: a caustic and a global map, k-nearest estimates.",
    &[
        PHOTONS,
        CAUSTIC_PHOTONS,
        K_NEAREST,
        Spec::float("max_radius", "Max radius", 0.1, Range::Positive)
            .unit("m")
            .slider(1e-4, 10.0, 0.001)
            .invalidates(Stage::Estimate)
            .doc("largest radius an estimate searches"),
        Spec::choice("kernel", "Kernel", "gaussian", Kernel::NAMES)
            .invalidates(Stage::Estimate)
            .doc("the density estimate's weights"),
        Spec::int("final_gather", "Final gather", 1, 0, u32::MAX as u64)
            .slider(0.0, 256.0, 1.0)
            .invalidates_by(final_gather_edit)
            .doc("gather rays per indirect estimate; 0 reads the global map directly"),
        Spec::bool("shadow_photons", "Shadow photons", false)
            .invalidates(Stage::Photons)
            .doc("skip shadow rays where every nearby shadow photon agrees"),
        Spec::bool("caustic_connections", "Caustic connections", false)
            .invalidates(Stage::Photons)
            .doc("with a final gather, also connect each camera vertex to a caustic photon"),
    ],
    build,
);

fn build(scene: &Scene) -> Box<dyn Integrator> {
    Box::new(PhotonMapper::unprepared(scene))
}

/// Photon-mapping parameters, from the scene's render settings.
#[derive(Clone, Debug, PartialEq)]
pub struct PhotonSettings {
    pub photons: u64,
    pub caustic_photons: u64,
    pub k_nearest: usize,
    pub max_radius: f32,
    pub kernel: Kernel,
    pub final_gather: u32,
    pub shadow_photons: bool,
    /// Camera vertices connect to caustic photons (`connection.rs`; final gathering only).
    pub caustic_connections: bool,
    pub max_depth: u32,
    pub seed: u64,
    /// Trace the caustic map even where the scene has no specular surface (photons aimed
    /// everywhere): only for the test that proves skipping it changes no pixel.
    pub force_caustic_map: bool,
}

impl PhotonSettings {
    pub fn of(scene: &Scene) -> PhotonSettings {
        let s = &scene.settings;
        let p = &s.params;
        PhotonSettings {
            photons: p.u64("photons"),
            caustic_photons: p.u64("caustic_photons"),
            k_nearest: p.u32("k_nearest") as usize,
            max_radius: p.f32("max_radius"),
            kernel: Kernel::parse(p.choice("kernel")).expect("a kernel of NAMES"),
            final_gather: p.u32("final_gather"),
            shadow_photons: p.bool("shadow_photons"),
            caustic_connections: p.bool("caustic_connections"),
            max_depth: s.max_depth,
            seed: s.seed,
            force_caustic_map: false,
        }
    }
}
