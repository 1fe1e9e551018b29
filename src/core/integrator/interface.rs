//! The one interface through which the session, the CLI, the benchmarks and the tests drive
//! every integrator. An integrator estimates radiance along camera rays; around that it may
//! prepare view-independent state (photon maps, per-pixel statistics), say what an edit of
//! the scene invalidates, refresh its random state between passes, or own the image outright
//! and refine it an iteration at a time (SPPM). Everything has a default, so an integrator
//! that needs none of it (Whitted, the path tracer) implements `radiance` alone.

use super::counters::RayCounter;
use super::density_image::DensityImage;
use super::footprint::CameraRay;
use super::report::Report;
use crate::core::film::Film;
use crate::core::sampler::AnySampler;
use crate::core::scene::Scene;
use crate::core::scene::edit::Invalidation;
use glam::Vec3;
use std::time::Duration;

/// How an integrator makes its image.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PassStyle {
    /// Camera samples through `radiance`, added to the film tile by tile: the one-sample
    /// pass, the adaptive anti-aliasing pass, then uniform passes.
    Samples,
    /// The integrator holds the image and refines it one `iterate` at a time (its own
    /// camera pass, photon pass and update); `radiance` serves only the coarse previews.
    Iterations,
}

/// What an integrator must redo after an edit.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Redo {
    Nothing,
    /// Re-read the estimate settings (k, radius, kernel, final gather); keep what
    /// `prepare` built.
    Estimate,
    /// Run `prepare` again.
    Prepare,
}

/// When an integrator whose passes read view-independent random state (photon maps) draws
/// that state afresh, with a new seed, before a uniform pass. The image is the mean of its
/// passes, so passes over independent maps average the maps' noise away (the blotches of a
/// global map, the grain of a caustic map); the blur of a density estimate stays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RefreshSchedule {
    /// Never: passes differ only in their camera samples.
    Never,
    /// When the passes since the last refresh took as long as it did (four times as long
    /// when a final gather reads the maps): about half (a fifth) of the time goes to them,
    /// whatever the image size.
    Balanced,
    /// Before every uniform pass after the first (for tests).
    EveryPass,
}

/// An estimator of the radiance arriving along camera rays, with what a progressive render
/// needs around it. Implementations are shared across the render threads.
pub trait Integrator: Send + Sync {
    /// Radiance arriving along `ray`, drawing its random numbers from `sampler`; its
    /// footprint filters the textures the camera path sees.
    fn radiance(
        &self,
        scene: &Scene,
        ray: &CameraRay,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3;

    /// Builds the view-independent state the passes read (photon maps, SPPM's per-pixel
    /// statistics) for `scene`. Returns whether there was any to build (a stage ran).
    fn prepare(&mut self, _scene: &Scene) -> bool {
        false
    }

    /// What an edit of the scene, classified as `edit`, requires of this integrator (by
    /// default: new estimate settings when they changed).
    fn redo(&self, edit: &Invalidation) -> Redo {
        if edit.reestimate { Redo::Estimate } else { Redo::Nothing }
    }

    /// Takes the scene's current estimate settings, keeping the prepared state.
    fn reestimate(&mut self, _scene: &Scene) {}

    fn pass_style(&self) -> PassStyle {
        PassStyle::Samples
    }

    /// Whether adaptive sampling may pass over pixels whose estimated error is low
    /// (`core::adaptive`); Whitted's only noise is at edges, which its edge mask serves.
    fn adaptive_sampling(&self) -> bool {
        true
    }

    /// Before a uniform pass: redraws the prepared random state if `schedule` says it is
    /// due, given the time the passes since the last refresh took. Returns whether it did.
    fn refresh(&mut self, _scene: &Scene, _schedule: RefreshSchedule, _since: Duration) -> bool {
        false
    }

    /// For `PassStyle::Iterations`: one more iteration, and the image after it. None if the
    /// integrator does not own an image, or if `cancelled` said to stop part-way.
    fn iterate(
        &mut self,
        _scene: &Scene,
        _cancelled: &(dyn Fn() -> bool + Sync),
    ) -> Option<(Film, RayCounter)> {
        None
    }

    /// Figures about the prepared state, and every stage skipped and why.
    fn report(&self) -> Report {
        Report::default()
    }

    /// The photon density each pixel's first diffuse surface sees, for integrators that
    /// keep photon maps.
    fn photon_density(&self, _scene: &Scene) -> Option<DensityImage> {
        None
    }
}
