//! Next-event estimation, written once for every integrator: one light sample at a
//! non-delta vertex, its shadow test (by ray, or by the shadow photons around when they
//! agree), and its multiple-importance weight against BSDF sampling for area lights.

use super::counters::RayCounter;
use crate::core::geometry::SurfaceHit;
use crate::core::light::LightSample;
use crate::core::material::Material;
use crate::core::material::bsdf::Shading;
use crate::core::math::Ray;
use crate::core::math::offset::SHADOW_EPSILON;
use crate::core::math::sampling::power_heuristic;
use crate::core::sampler::Sampler;
use crate::core::scene::Scene;
use glam::Vec3;

/// Which strategies estimate light from area emitters. `Mis` combines light sampling here
/// with BSDF sampling (the path tracer's emission hits); `LightSamplingOnly` is for
/// integrators that never count emission found by BSDF sampling at non-delta vertices
/// (photon mapping, SPPM); `BsdfSamplingOnly` exists to test that each strategy alone
/// converges to the same answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LightStrategy {
    Mis,
    LightSamplingOnly,
    BsdfSamplingOnly,
}

/// A cache that can answer a shadow ray's question without the ray: Some(visible) where it
/// knows, None where a ray must decide (the photon mapper's shadow photons).
pub trait VisibilityCache: Sync {
    fn visible(&self, p: Vec3, light: u32) -> Option<bool>;
}

/// How a next-event estimate is made.
#[derive(Clone, Copy)]
pub struct NextEvent<'a> {
    pub strategy: LightStrategy,
    /// Shadow photons: where those around the point agree, no shadow ray is traced.
    pub shadow_photons: Option<&'a dyn VisibilityCache>,
    /// Leave out a glossy lobe over a diffuse one (`Material::glossy_over_diffuse`): the
    /// photon mapper's final-gather ends, whose highlights of the lights its caustic map
    /// holds.
    pub without_highlights: bool,
}

impl NextEvent<'_> {
    /// The path tracer's estimate: MIS against BSDF sampling, shadow rays always.
    pub const MIS: NextEvent<'static> =
        NextEvent { strategy: LightStrategy::Mis, shadow_photons: None, without_highlights: false };

    /// Light sampling alone (weight 1), shadow rays always.
    pub const LIGHT_ONLY: NextEvent<'static> = NextEvent {
        strategy: LightStrategy::LightSamplingOnly,
        shadow_photons: None,
        without_highlights: false,
    };

    /// Direct light reflected towards `wo` at a non-delta vertex `hit`: where the scene has
    /// a few lights ([`Lights::samples_each`]) one sample of each, else one sample of a
    /// light chosen by power (a choice and a point on it, from `sampler`).
    #[allow(clippy::too_many_arguments)]
    pub fn estimate(
        &self,
        scene: &Scene,
        hit: &SurfaceHit,
        material: &Material,
        sh: &Shading,
        wo: Vec3,
        sampler: &mut impl Sampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        if scene.lights.samples_each() {
            (0..scene.lights.lights.len())
                .map(|i| {
                    let ls = scene.lights.sample_one(i, hit.p, sampler.get_2d());
                    self.contribution(scene, ls, hit, material, sh, wo, counter)
                })
                .sum()
        } else {
            let ls = scene.lights.sample(hit.p, sampler.get_1d(), sampler.get_2d());
            self.contribution(scene, ls, hit, material, sh, wo, counter)
        }
    }

    /// What one light sample contributes: its shadow test and MIS weight.
    #[allow(clippy::too_many_arguments)]
    fn contribution(
        &self,
        scene: &Scene,
        ls: Option<LightSample>,
        hit: &SurfaceHit,
        material: &Material,
        sh: &Shading,
        wo: Vec3,
        counter: &mut RayCounter,
    ) -> Vec3 {
        let Some(ls) = ls else {
            return Vec3::ZERO;
        };
        if !ls.is_delta && self.strategy == LightStrategy::BsdfSamplingOnly {
            return Vec3::ZERO;
        }
        let strategy = self.strategy;
        self.weighted(scene, &ls, hit, material, sh, wo, counter, |_, bsdf_pdf| {
            if ls.is_delta || strategy == LightStrategy::LightSamplingOnly {
                1.0
            } else {
                power_heuristic(ls.pdf, bsdf_pdf)
            }
        })
    }

    /// What the light sample `ls` contributes with the weight `weight(ls, bsdf_pdf)` gives
    /// it: `f * radiance * |cos| * weight / pdf` if the light is visible (by the shadow
    /// photons where they agree, else a shadow ray). The one place a light sample is
    /// evaluated and shadow-tested, for the MIS of the path tracer and VCM's alike.
    #[allow(clippy::too_many_arguments)]
    pub fn weighted(
        &self,
        scene: &Scene,
        ls: &LightSample,
        hit: &SurfaceHit,
        material: &Material,
        sh: &Shading,
        wo: Vec3,
        counter: &mut RayCounter,
        weight: impl FnOnce(&LightSample, f32) -> f32,
    ) -> Vec3 {
        if ls.pdf <= 0.0 {
            return Vec3::ZERO;
        }
        let (mut f, bsdf_pdf) = material.eval_bsdf(sh, wo, ls.wi);
        if self.without_highlights {
            f = (f - material.glossy_over_diffuse(sh, wo, ls.wi)).max(Vec3::ZERO);
        }
        if f == Vec3::ZERO {
            return Vec3::ZERO;
        }
        let cached = self.shadow_photons.and_then(|v| v.visible(hit.p, ls.light));
        let visible = match cached {
            Some(v) => {
                counter.shadow_rays_avoided += 1;
                v
            }
            None => unoccluded(scene, hit, sh.ng, ls.wi, ls.point, counter),
        };
        if !visible {
            return Vec3::ZERO;
        }
        let weight = weight(ls, bsdf_pdf);
        f * ls.radiance * (ls.wi.dot(sh.n).abs() * weight / ls.pdf)
    }
}

/// The MIS weight of emission that BSDF sampling found at `hit`, the sample drawn with
/// solid-angle density `bsdf_pdf` from `from`, against next-event estimation's density of
/// the same point (1 for an emitter next-event estimation does not sample).
pub fn emission_weight(scene: &Scene, bsdf_pdf: f32, from: Vec3, hit: &SurfaceHit) -> f32 {
    match scene.lights.light_of(hit.prim) {
        Some(light) => power_heuristic(bsdf_pdf, scene.lights.pdf(light, from, hit)),
        None => 1.0,
    }
}

/// Whether `target` is visible from `hit`: a shadow ray from the hit point, offset to the
/// side of the geometric normal `ng` that faces `dir`, stopping just short of the target.
pub fn unoccluded(
    scene: &Scene,
    hit: &SurfaceHit,
    ng: Vec3,
    dir: Vec3,
    target: Vec3,
    counter: &mut RayCounter,
) -> bool {
    let origin = hit.spawn_ray(ng, dir).o;
    let seg = target - origin;
    let len = seg.length();
    counter.rays += 1;
    len > 0.0
        && !scene.geometry.occluded(&Ray::new(origin, seg / len), len * (1.0 - SHADOW_EPSILON))
}
