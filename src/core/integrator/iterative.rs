//! Integrators that hold their image and refine it one iteration at a time (SPPM, VCM):
//! each implements [`Iterative`], and the [`Integrator`] the session drives is written once,
//! here, around it: coarse previews by Whitted rays, a fresh start on any edit that
//! restarts the image, one iteration per pass.

use super::counters::RayCounter;
use super::footprint::CameraRay;
use super::interface::{Integrator, PassStyle, Redo};
use super::report::Report;
use super::whitted::Whitted;
use crate::core::film::Film;
use crate::core::sampler::AnySampler;
use crate::core::scene::Scene;
use crate::core::scene::edit::Invalidation;
use glam::Vec3;

pub trait Iterative: Send + Sync {
    /// The integrator before its first iteration on `scene`.
    fn fresh(scene: &Scene) -> Self
    where
        Self: Sized;

    /// One iteration; the work counters, or None (and no change to the image) if
    /// `cancelled` said to stop part-way.
    fn iterate_once(
        &mut self,
        scene: &Scene,
        cancelled: &(dyn Fn() -> bool + Sync),
    ) -> Option<RayCounter>;

    /// The image so far.
    fn film(&self) -> Film;

    /// What serves the coarse previews before the first iteration.
    fn preview(&self) -> &Whitted;

    /// Figures about the integrator, and every stage skipped and why.
    fn describe(&self) -> Report;
}

impl<T: Iterative + Sized> Integrator for T {
    fn radiance(
        &self,
        scene: &Scene,
        ray: &CameraRay,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        self.preview().radiance(scene, ray, sampler, counter)
    }

    fn prepare(&mut self, scene: &Scene) -> bool {
        *self = T::fresh(scene);
        true
    }

    /// The per-pixel state is the image: anything that restarts the image starts it again.
    fn redo(&self, edit: &Invalidation) -> Redo {
        if edit.restart_image { Redo::Prepare } else { Redo::Nothing }
    }

    fn pass_style(&self) -> PassStyle {
        PassStyle::Iterations
    }

    fn iterate(
        &mut self,
        scene: &Scene,
        cancelled: &(dyn Fn() -> bool + Sync),
    ) -> Option<(Film, RayCounter)> {
        let counter = self.iterate_once(scene, cancelled)?;
        Some((self.film(), counter))
    }

    fn report(&self) -> Report {
        self.describe()
    }
}
