//! The reference: an unbiased path tracer. Next-event estimation to point, area and
//! environment lights, combined with BSDF sampling by multiple importance sampling (power
//! heuristic); Russian roulette after three bounces; `max_depth` counts scattering events
//! (1 = direct light).

use super::IntegratorBuild;
use super::counters::RayCounter;
use super::footprint::{CameraRay, DeltaBounce};
use super::interface::Integrator;
pub use super::nee::LightStrategy;
use super::nee::{NextEvent, emission_weight};
use super::report::Report;
use crate::core::describe::Description;
use crate::core::sampler::{AnySampler, Sampler};
use crate::core::scene::Scene;
use glam::Vec3;

pub static DESCRIPTION: Description<IntegratorBuild> = Description::new(
    "path",
    "The unbiased reference: next-event estimation and BSDF sampling by the power heuristic.",
    &[],
    |scene| Box::new(PathTracer::new(scene.settings.max_depth)),
);

pub struct PathTracer {
    pub max_depth: u32,
    pub strategy: LightStrategy,
}

/// Scattering events after which Russian roulette may end a path.
const ROULETTE_AFTER: u32 = 3;

impl PathTracer {
    pub fn new(max_depth: u32) -> PathTracer {
        PathTracer { max_depth, strategy: LightStrategy::Mis }
    }

    /// The distant lights' radiance a ray leaving the scene along `d` finds, weighted as
    /// [`Self::found_weight`] weights emission.
    fn escaped(&self, scene: &Scene, d: Vec3, prev_delta: bool, prev_pdf: f32) -> Vec3 {
        if scene.lights.distant().is_empty() {
            return Vec3::ZERO;
        }
        match self.strategy {
            _ if prev_delta => scene.lights.escaped(d),
            LightStrategy::BsdfSamplingOnly => scene.lights.escaped(d),
            LightStrategy::LightSamplingOnly => Vec3::ZERO,
            LightStrategy::Mis => scene.lights.escaped_weighted(d, prev_pdf),
        }
    }

    /// The weight of light that BSDF sampling found: 1 past a delta lobe (no light sample
    /// could find it), else by the strategy, `mis` giving the power heuristic's.
    fn found_weight(&self, prev_delta: bool, mis: impl FnOnce() -> f32) -> f32 {
        if prev_delta {
            return 1.0;
        }
        match self.strategy {
            LightStrategy::BsdfSamplingOnly => 1.0,
            LightStrategy::LightSamplingOnly => 0.0,
            LightStrategy::Mis => mis(),
        }
    }
}

impl Integrator for PathTracer {
    fn radiance(
        &self,
        scene: &Scene,
        camera_ray: &CameraRay,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        let nee =
            NextEvent { strategy: self.strategy, shadow_photons: None, without_highlights: false };
        let mut l = Vec3::ZERO;
        let mut beta = Vec3::ONE;
        let mut ray = camera_ray.ray;
        let mut footprint = camera_ray.footprint;
        let mut scatterings = 0u32;
        // The previous vertex: whether its sample was a delta lobe, its BSDF pdf, position.
        let mut prev_delta = true;
        let mut prev_pdf = 0.0f32;
        let mut prev_p = ray.o;
        // Product of eta^2 along the path, to undo radiance scaling for roulette.
        let mut eta_scale = 1.0f32;
        loop {
            counter.rays += 1;
            let Some(hit) = scene.geometry.intersect(&ray, f32::INFINITY) else {
                l += beta * self.escaped(scene, ray.d, prev_delta, prev_pdf);
                break;
            };
            let wo = -ray.d;
            let material = scene.material(hit.material);
            if let Some(radiance) = material.emission() {
                if hit.n.dot(wo) > 0.0 {
                    let weight = self.found_weight(prev_delta, || {
                        emission_weight(scene, prev_pdf, prev_p, &hit)
                    });
                    l += beta * radiance * weight;
                }
                if !material.lobes().has_non_delta() {
                    break; // an emitter that reflects nothing
                }
            }
            if scatterings >= self.max_depth {
                break;
            }
            let sh = footprint.shading(scene, &hit, wo, material);
            // Light sampling sees every lobe that spreads light over directions.
            if material.lobes().has_non_delta() {
                l += beta * nee.estimate(scene, &hit, material, &sh, wo, sampler, counter);
            }
            let Some(bs) = material.sample_bsdf(&sh, wo, sampler.get_1d(), sampler.get_2d()) else {
                break;
            };
            beta *= bs.weight;
            if bs.transmitted {
                eta_scale *= bs.eta * bs.eta;
            }
            scatterings += 1;
            prev_delta = bs.is_delta;
            prev_pdf = bs.pdf;
            prev_p = hit.p;
            ray = hit.spawn_ray(sh.ng, bs.wi);
            footprint = if bs.is_delta {
                footprint.past_delta(scene, &hit, DeltaBounce { wo, n: sh.n, wi: bs.wi })
            } else {
                footprint.past_scattering()
            };

            let rr = (beta * eta_scale).max_element();
            if rr <= 0.0 || !rr.is_finite() {
                break;
            }
            if scatterings >= ROULETTE_AFTER && rr < 1.0 {
                let q = (1.0 - rr).max(0.0);
                if sampler.get_1d() < q {
                    break;
                }
                beta /= 1.0 - q;
            }
        }
        l
    }

    fn reestimate(&mut self, scene: &Scene) {
        self.max_depth = scene.settings.max_depth;
    }

    fn report(&self) -> Report {
        Report::without_photons("path")
    }
}
