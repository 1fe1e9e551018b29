//! Integrators: the estimators of the radiance arriving along a camera ray.

pub mod path;
pub mod photon;
pub mod sppm;
pub mod whitted;

pub use path::PathTracer;
pub use photon::PhotonMapper;
pub use whitted::Whitted;

use crate::core::math::{Pcg32, Ray};
use crate::core::scene::{IntegratorKind, Scene};
use glam::Vec3;

/// Counts of the work an integrator does, for per-second figures.
#[derive(Clone, Copy, Debug, Default)]
pub struct RayCounter {
    pub rays: u64,
    /// Photon-map radiance estimates made.
    pub estimates: u64,
    /// Shadow rays that shadow photons made unnecessary.
    pub shadow_rays_avoided: u64,
    /// Camera samples that came out NaN or infinite.
    pub non_finite: u64,
}

impl RayCounter {
    pub fn add(&mut self, o: &RayCounter) {
        self.rays += o.rays;
        self.estimates += o.estimates;
        self.shadow_rays_avoided += o.shadow_rays_avoided;
        self.non_finite += o.non_finite;
    }
}

/// Estimates radiance along camera rays. Implementations are shared across threads.
pub trait Integrator: Send + Sync {
    fn radiance(&self, scene: &Scene, ray: &Ray, rng: &mut Pcg32, counter: &mut RayCounter)
    -> Vec3;

    /// Lines of statistics about work done before rendering (photon passes), including
    /// every stage skipped and why.
    fn report(&self) -> Vec<String> {
        Vec::new()
    }

    /// The photon mapper behind this integrator, if it is one (for the density view).
    fn photon_mapper(&self) -> Option<&PhotonMapper> {
        None
    }
}

/// Makes the integrator of the given kind for `scene` (for photon mapping this runs the
/// photon pass), or says why it is not available.
pub fn create(kind: IntegratorKind, scene: &Scene) -> Result<Box<dyn Integrator>, String> {
    match kind {
        IntegratorKind::Whitted => Ok(Box::new(Whitted::new(scene.settings.max_depth))),
        IntegratorKind::Path => Ok(Box::new(PathTracer::new(scene.settings.max_depth))),
        IntegratorKind::Photon => Ok(Box::new(PhotonMapper::new(scene))),
        other => Err(format!(
            "integrator {:?} is not available yet in this version of caustic (use whitted, path or photon)",
            other.name()
        )),
    }
}
