//! Integrators: the estimators of the radiance arriving along camera rays, all driven
//! through one interface (`interface.rs`) and built from the same pieces: the sampler,
//! next-event estimation (`nee.rs`), the walk through specular bounces (`walk.rs`) and
//! `SurfaceHit::spawn_ray`. Adding an integrator touches this folder and the registry
//! below, nothing else.

pub mod counters;
pub mod density_image;
pub mod hash_grid;
pub mod interface;
pub mod iterative;
pub mod nee;
pub mod path;
pub mod photon;
pub mod report;
pub mod sppm;
pub mod vcm;
pub mod walk;
pub mod whitted;

pub use counters::RayCounter;
pub use density_image::DensityImage;
pub use interface::{Integrator, PassStyle, Redo, RefreshSchedule};
pub use iterative::Iterative;
pub use path::PathTracer;
pub use photon::PhotonMapper;
pub use report::{Report, Skip};
pub use sppm::Sppm;
pub use vcm::Vcm;
pub use whitted::Whitted;

use crate::core::scene::{IntegratorKind, Scene};

/// The registry: the integrator of the given kind for `scene`, before its `prepare`.
pub fn unprepared(kind: IntegratorKind, scene: &Scene) -> Box<dyn Integrator> {
    match kind {
        IntegratorKind::Whitted => Box::new(Whitted::new(scene.settings.max_depth)),
        IntegratorKind::Path => Box::new(PathTracer::new(scene.settings.max_depth)),
        IntegratorKind::Photon => Box::new(PhotonMapper::unprepared(scene)),
        IntegratorKind::Sppm => Box::new(Sppm::new(scene)),
        IntegratorKind::Vcm => Box::new(Vcm::new(scene)),
    }
}

/// The integrator of the given kind for `scene`, prepared (for photon mapping this runs the
/// photon pass).
pub fn create(kind: IntegratorKind, scene: &Scene) -> Box<dyn Integrator> {
    let mut integrator = unprepared(kind, scene);
    integrator.prepare(scene);
    integrator
}
