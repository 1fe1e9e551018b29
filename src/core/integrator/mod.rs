//! Integrators: the estimators of the radiance arriving along camera rays, all driven
//! through one interface (`interface.rs`) and built from the same pieces: the sampler,
//! next-event estimation (`nee.rs`), the walk through specular bounces (`walk.rs`) and
//! `SurfaceHit::spawn_ray`. An integrator declares its settings in its description
//! (`describe`); adding one is its own file and one line of the registry below.

pub mod ambient_occlusion;
pub mod counters;
pub mod density_image;
pub mod footprint;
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

use crate::core::scene::Scene;

/// What an integrator's description builds: the integrator for a scene, before its
/// `prepare`.
pub type IntegratorBuild = fn(&Scene) -> Box<dyn Integrator>;

crate::kinds! {
    /// The integrators, in the order the tools list them: the registry. A new integrator
    /// is its own file (with its description) and one line here.
    pub enum IntegratorKind: IntegratorBuild, "integrator" {
        Whitted => whitted::DESCRIPTION,
        Photon => photon::settings::DESCRIPTION,
        Sppm => sppm::DESCRIPTION,
        Path => path::DESCRIPTION,
        Vcm => vcm::settings::DESCRIPTION,
        Ao => ambient_occlusion::DESCRIPTION,
    }
}

/// The integrator of the given kind for `scene`, before its `prepare`.
pub fn unprepared(kind: IntegratorKind, scene: &Scene) -> Box<dyn Integrator> {
    (kind.description().build)(scene)
}

/// The integrator of the given kind for `scene`, prepared (for photon mapping this runs the
/// photon pass).
pub fn create(kind: IntegratorKind, scene: &Scene) -> Box<dyn Integrator> {
    let mut integrator = unprepared(kind, scene);
    integrator.prepare(scene);
    integrator
}
