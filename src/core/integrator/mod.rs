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

/// Whether `target` is visible from `hit`: a shadow ray from the hit point, offset to the
/// side of the geometric normal `ng` that faces `dir`, stopping just short of the target.
pub fn unoccluded(
    scene: &Scene,
    hit: &crate::core::geometry::SurfaceHit,
    ng: Vec3,
    dir: Vec3,
    target: Vec3,
    counter: &mut RayCounter,
) -> bool {
    use crate::core::math::offset::{SHADOW_EPSILON, offset_ray_origin};
    let origin = offset_ray_origin(hit.p, hit.p_err, ng, dir);
    let seg = target - origin;
    let len = seg.length();
    counter.rays += 1;
    len > 0.0
        && !scene
            .geometry
            .occluded(&Ray::new(origin, seg / len), len * (1.0 - SHADOW_EPSILON))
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
