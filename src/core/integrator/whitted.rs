//! Whitted ray tracing: direct light from point lights with shadow rays at diffuse, Phong
//! and glossy surfaces (a sun with an angle as its centre), and the sky's mean radiance at
//! diffuse ones, unshadowed (the ambient term of Whitted's day); mirrors and dielectrics followed recursively, blended as
//! `Kr * reflected + Kt * refracted` with the exact Fresnel Kr. A glossy lobe with no
//! diffuse part under it (rough metal, rough glass) is followed by one ray sampled from it,
//! as Cook's distributed ray tracing extends Whitted's, so that the passes of the progressive
//! image average its blur; a glossy lobe over a diffuse one (Phong, rough plastic) shows only
//! its highlights of delta lights, as Phong always has.

use super::IntegratorBuild;
use super::counters::RayCounter;
use super::footprint::{CameraRay, DeltaBounce, PathFootprint};
use super::interface::Integrator;
use super::nee::unoccluded;
use super::report::Report;
use crate::core::describe::Description;
use crate::core::geometry::SurfaceHit;
use crate::core::material::Material;
use crate::core::material::bsdf::Shading;
use crate::core::sampler::{AnySampler, Sampler};
use crate::core::scene::Scene;
use glam::Vec3;

/// A ray whose throughput (the most it can contribute relative to the radiance it finds)
/// falls below this cannot change an 8-bit pixel unless it meets radiance above ~20; it is
/// not traced.
pub const NEGLIGIBLE_THROUGHPUT: f32 = 1e-4;

pub static DESCRIPTION: Description<IntegratorBuild> = Description::new(
    "whitted",
    "Delta lights with shadow rays; mirrors, metals and glass by recursive Fresnel blending.",
    &[],
    |scene| Box::new(Whitted::new(scene.settings.max_depth)),
);

pub struct Whitted {
    /// Longest path, counted in scattering events (1 = direct light only).
    pub max_depth: u32,
}

impl Whitted {
    pub fn new(max_depth: u32) -> Whitted {
        Whitted { max_depth }
    }

    #[allow(clippy::too_many_arguments)]
    fn trace(
        &self,
        scene: &Scene,
        &CameraRay { ray, footprint }: &CameraRay,
        scatterings: u32,
        throughput: Vec3,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        counter.rays += 1;
        let Some(hit) = scene.geometry.intersect(&ray, f32::INFINITY) else {
            return scene.lights.escaped(ray.d);
        };
        let wo = -ray.d;
        let material = scene.material(hit.material);
        let emitted = match material.emission() {
            Some(radiance) if hit.n.dot(wo) > 0.0 => radiance,
            _ => Vec3::ZERO,
        };
        let lobes = material.lobes();
        if lobes.is_empty() {
            return emitted; // a pure emitter
        }
        if scatterings >= self.max_depth {
            return Vec3::ZERO;
        }
        let sh = footprint.shading(scene, &hit, wo, material);
        let mut l = emitted;
        if lobes.has_non_delta() {
            // Diffuse and glossy lobes see the delta lights.
            l += direct_delta_lights(scene, &hit, material, &sh, wo, counter);
        }
        if lobes.has_diffuse() {
            // A diffuse surface under the sky's mean radiance L sends back albedo x L.
            l += material.albedo(&sh) * scene.lights.sky_mean();
        }
        if lobes.has_glossy() && !lobes.has_diffuse() {
            let (u_lobe, u) = (sampler.get_1d(), sampler.get_2d());
            if let Some(bs) = material.sample_bsdf(&sh, wo, u_lobe, u) {
                let side = if bs.transmitted { -sh.ng } else { sh.ng };
                let next = (scene, &hit, side, bs.wi, scatterings);
                let past = footprint.past_scattering();
                l += bs.weight * self.spawn(next, past, throughput * bs.weight, sampler, counter);
            }
        }
        for b in material.branches(&sh, wo).iter() {
            let side = if b.transmitted { -sh.ng } else { sh.ng };
            let next = (scene, &hit, side, b.wi, scatterings);
            let past = footprint.past_delta(scene, &hit, DeltaBounce { wo, n: sh.n, wi: b.wi });
            l += b.weight * self.spawn(next, past, throughput * b.weight, sampler, counter);
        }
        l
    }

    /// Traces the continuation of a bounce: `(scene, hit, side, dir, scatterings)` says
    /// from where, on which side of the hit's normal, in which direction, after how many
    /// scatterings; `footprint` is the continued path's.
    fn spawn(
        &self,
        (scene, hit, n, dir, scatterings): (&Scene, &SurfaceHit, Vec3, Vec3, u32),
        footprint: PathFootprint,
        throughput: Vec3,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        if throughput.max_element() < NEGLIGIBLE_THROUGHPUT {
            return Vec3::ZERO;
        }
        let ray = CameraRay { ray: hit.spawn_ray(n, dir), footprint };
        self.trace(scene, &ray, scatterings + 1, throughput, sampler, counter)
    }
}

/// Reflected radiance from every delta light (point and directional) at a hit with a
/// non-delta lobe, seen from `wo`.
pub fn direct_delta_lights(
    scene: &Scene,
    hit: &SurfaceHit,
    material: &Material,
    sh: &Shading,
    wo: Vec3,
    counter: &mut RayCounter,
) -> Vec3 {
    let mut l = Vec3::ZERO;
    for light in &scene.lights.lights {
        // Area lights need the path tracer's sampling.
        let Some(d) = light.whitted_illumination(hit.p) else {
            continue;
        };
        let (wi, dist2) = (d.wi, d.dist2);
        let cos = wi.dot(sh.n);
        if wi.dot(sh.ng) <= 0.0 || cos <= 0.0 {
            continue;
        }
        if !unoccluded(scene, hit, sh.ng, wi, d.target, counter) {
            continue;
        }
        l += material.eval_bsdf(sh, wo, wi).0 * d.intensity * (cos / dist2);
    }
    l
}

impl Integrator for Whitted {
    fn radiance(
        &self,
        scene: &Scene,
        ray: &CameraRay,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        self.trace(scene, ray, 0, Vec3::ONE, sampler, counter)
    }

    fn reestimate(&mut self, scene: &Scene) {
        self.max_depth = scene.settings.max_depth;
    }

    fn report(&self) -> Report {
        Report::without_photons("whitted")
    }

    fn adaptive_sampling(&self) -> bool {
        false
    }
}
