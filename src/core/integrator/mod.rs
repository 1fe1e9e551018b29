//! Integrators: the estimators of the radiance arriving along a camera ray.

pub mod path;
pub mod whitted;

pub use path::PathTracer;
pub use whitted::Whitted;

use crate::core::math::{Pcg32, Ray};
use crate::core::scene::{IntegratorKind, Scene};
use glam::Vec3;

/// Counts of the rays an integrator casts, for rays-per-second figures.
#[derive(Clone, Copy, Debug, Default)]
pub struct RayCounter {
    pub rays: u64,
}

/// Estimates radiance along camera rays. Implementations are shared across threads.
pub trait Integrator: Sync {
    fn radiance(&self, scene: &Scene, ray: &Ray, rng: &mut Pcg32, counter: &mut RayCounter)
    -> Vec3;
}

/// Makes the integrator of the given kind for `scene`, or says why it is not available.
pub fn create(kind: IntegratorKind, scene: &Scene) -> Result<Box<dyn Integrator>, String> {
    match kind {
        IntegratorKind::Whitted => Ok(Box::new(Whitted::new(scene.settings.max_depth))),
        IntegratorKind::Path => Ok(Box::new(PathTracer::new(scene.settings.max_depth))),
        other => Err(format!(
            "integrator {:?} is not available yet in this version of caustic (use --integrator whitted or path)",
            other.name()
        )),
    }
}
