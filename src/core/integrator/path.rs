//! The reference: an unbiased path tracer. Next-event estimation to point and area lights,
//! combined with BSDF sampling by multiple importance sampling (power heuristic); Russian
//! roulette after three bounces; `max_depth` counts scattering events (1 = direct light).

use super::{Integrator, RayCounter};
use crate::core::geometry::SurfaceHit;
use crate::core::material::Material;
use crate::core::material::bsdf::Shading;
use crate::core::math::offset::offset_ray_origin;
use crate::core::math::sampling::power_heuristic;
use crate::core::math::{Pcg32, Ray};
use crate::core::scene::Scene;
use glam::Vec3;

/// Which strategies estimate light from area emitters. `Mis` is the renderer; the others
/// exist to test that each strategy alone converges to the same answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightStrategy {
    Mis,
    LightSamplingOnly,
    BsdfSamplingOnly,
}

pub struct PathTracer {
    pub max_depth: u32,
    pub strategy: LightStrategy,
}

/// Scattering events after which Russian roulette may end a path.
const ROULETTE_AFTER: u32 = 3;

impl PathTracer {
    pub fn new(max_depth: u32) -> PathTracer {
        PathTracer {
            max_depth,
            strategy: LightStrategy::Mis,
        }
    }

    /// Next-event estimate at a non-delta vertex: one light sample, MIS-weighted against
    /// BSDF sampling for area lights.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn sample_light(
        &self,
        scene: &Scene,
        hit: &SurfaceHit,
        material: &Material,
        sh: &Shading,
        wo: Vec3,
        rng: &mut Pcg32,
        counter: &mut RayCounter,
    ) -> Vec3 {
        let Some(ls) = scene.lights.sample(hit.p, rng.next_f32(), rng.next_2d()) else {
            return Vec3::ZERO;
        };
        if ls.pdf <= 0.0 || (!ls.is_delta && self.strategy == LightStrategy::BsdfSamplingOnly) {
            return Vec3::ZERO;
        }
        let (f, bsdf_pdf) = material.eval_bsdf(sh, wo, ls.wi);
        if f == Vec3::ZERO {
            return Vec3::ZERO;
        }
        if !super::unoccluded(scene, hit, sh.ng, ls.wi, ls.point, counter) {
            return Vec3::ZERO;
        }
        let weight = if ls.is_delta || self.strategy == LightStrategy::LightSamplingOnly {
            1.0
        } else {
            power_heuristic(ls.pdf, bsdf_pdf)
        };
        f * ls.radiance * (ls.wi.dot(sh.n).abs() * weight / ls.pdf)
    }
}

impl Integrator for PathTracer {
    fn radiance(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        rng: &mut Pcg32,
        counter: &mut RayCounter,
    ) -> Vec3 {
        let mut l = Vec3::ZERO;
        let mut beta = Vec3::ONE;
        let mut ray = *camera_ray;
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
                l += beta * scene.background;
                break;
            };
            let wo = -ray.d;
            let material = scene.material(hit.material);
            if let Material::Emissive { radiance, .. } = material {
                if hit.n.dot(wo) > 0.0 {
                    let weight = if prev_delta {
                        1.0
                    } else {
                        match self.strategy {
                            LightStrategy::BsdfSamplingOnly => 1.0,
                            LightStrategy::LightSamplingOnly => 0.0,
                            LightStrategy::Mis => match scene.lights.light_of(hit.prim) {
                                Some(light) => {
                                    power_heuristic(prev_pdf, scene.lights.pdf(light, prev_p, &hit))
                                }
                                None => 1.0,
                            },
                        }
                    };
                    l += beta * *radiance * weight;
                }
                if !material.is_diffuse_like() {
                    break;
                }
            }
            if scatterings >= self.max_depth {
                break;
            }
            let sh = Shading::new(&hit, wo);
            if material.is_diffuse_like() {
                l += beta * self.sample_light(scene, &hit, material, &sh, wo, rng, counter);
            }
            let Some(bs) = material.sample_bsdf(&sh, wo, rng.next_f32(), rng.next_2d()) else {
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
            let side = if bs.transmitted { -sh.ng } else { sh.ng };
            ray = Ray::new(offset_ray_origin(hit.p, hit.p_err, side, bs.wi), bs.wi);

            let rr = (beta * eta_scale).max_element();
            if rr <= 0.0 || !rr.is_finite() {
                break;
            }
            if scatterings >= ROULETTE_AFTER && rr < 1.0 {
                let q = (1.0 - rr).max(0.0);
                if rng.next_f32() < q {
                    break;
                }
                beta /= 1.0 - q;
            }
        }
        l
    }
}
