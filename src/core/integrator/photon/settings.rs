//! Photon-mapping parameters, read from the scene's render settings.

use super::kernel::Kernel;
use crate::core::scene::Scene;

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
    pub max_depth: u32,
    pub seed: u64,
    /// Trace the caustic map even where the scene has no specular surface (photons aimed
    /// everywhere): only for the test that proves skipping it changes no pixel.
    pub force_caustic_map: bool,
}

impl PhotonSettings {
    pub fn of(scene: &Scene) -> PhotonSettings {
        let s = &scene.settings;
        PhotonSettings {
            photons: s.photons,
            caustic_photons: s.caustic_photons,
            k_nearest: s.k_nearest as usize,
            max_radius: s.max_radius,
            kernel: s.kernel,
            final_gather: s.final_gather,
            shadow_photons: s.shadow_photons,
            max_depth: s.max_depth,
            seed: s.seed,
            force_caustic_map: false,
        }
    }
}
