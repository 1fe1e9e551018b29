//! Whitted ray tracing: direct light from point lights with shadow rays at diffuse and Phong
//! surfaces; mirrors and dielectrics followed recursively, blended as
//! `Kr * reflected + Kt * refracted` with the exact Fresnel Kr.

use super::IntegratorBuild;
use super::counters::RayCounter;
use super::interface::Integrator;
use super::nee::unoccluded;
use super::report::Report;
use crate::core::describe::Description;
use crate::core::geometry::SurfaceHit;
use crate::core::material::Material;
use crate::core::material::bsdf::Shading;
use crate::core::math::Ray;
use crate::core::sampler::AnySampler;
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

    fn trace(
        &self,
        scene: &Scene,
        ray: &Ray,
        scatterings: u32,
        throughput: Vec3,
        counter: &mut RayCounter,
    ) -> Vec3 {
        counter.rays += 1;
        let Some(hit) = scene.geometry.intersect(ray, f32::INFINITY) else {
            return scene.background;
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
        let sh = Shading::new(&hit, wo, material);
        if lobes.has_non_delta() {
            // Diffuse and glossy surfaces see the point lights; delta lobes recurse.
            return emitted + direct_delta_lights(scene, &hit, material, &sh, wo, counter);
        }
        let mut l = Vec3::ZERO;
        for b in material.branches(&sh, wo).iter() {
            let side = if b.transmitted { -sh.ng } else { sh.ng };
            l += b.weight
                * self.spawn(scene, &hit, side, b.wi, scatterings, throughput * b.weight, counter);
        }
        l
    }

    /// Traces the continuation of a specular bounce from `hit` in direction `dir`.
    #[allow(clippy::too_many_arguments)]
    fn spawn(
        &self,
        scene: &Scene,
        hit: &SurfaceHit,
        n: Vec3,
        dir: Vec3,
        scatterings: u32,
        throughput: Vec3,
        counter: &mut RayCounter,
    ) -> Vec3 {
        if throughput.max_element() < NEGLIGIBLE_THROUGHPUT {
            return Vec3::ZERO;
        }
        self.trace(scene, &hit.spawn_ray(n, dir), scatterings + 1, throughput, counter)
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
        let Some(d) = light.delta_illumination(hit.p) else {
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
        ray: &Ray,
        _sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        self.trace(scene, ray, 0, Vec3::ONE, counter)
    }

    fn reestimate(&mut self, scene: &Scene) {
        self.max_depth = scene.settings.max_depth;
    }

    fn report(&self) -> Report {
        Report::without_photons("whitted")
    }
}
