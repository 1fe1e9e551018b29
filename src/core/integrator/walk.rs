//! The walk through specular bounces to the first diffuse vertex, written once: the photon
//! mapper's and SPPM's camera paths, the final gather's rays and the photon-density view all
//! follow mirrors, glass and glossy lobes (sampling the lobe at each) until a surface with a
//! diffuse lobe, where their own estimate takes over. Glossy lobes are passed as pbrt-v4's
//! SPPM passes them: density estimation would blur a sharp lobe by the width of its disc,
//! and light that reaches a diffuse surface through them is a caustic (docs/rendering.md,
//! "Glossy surfaces").

use super::counters::RayCounter;
use super::footprint::{CameraRay, DeltaBounce};
use super::nee::{NextEvent, emission_weight};
use crate::core::geometry::SurfaceHit;
use crate::core::material::bsdf::Shading;
use crate::core::sampler::Sampler;
use crate::core::scene::Scene;
use glam::Vec3;

/// The first diffuse vertex of a walk.
#[derive(Clone, Copy)]
pub struct DiffuseVertex {
    pub hit: SurfaceHit,
    /// Towards the previous vertex.
    pub wo: Vec3,
    pub sh: Shading,
    /// Throughput from the walk's start to this vertex (the start's throughput included),
    /// divided by the chance of stopping here where the surface also has a delta lobe.
    pub beta: Vec3,
    /// Hits before this one: 0 when the first ray lands on a diffuse surface.
    pub index: u32,
}

/// How a walk ended.
pub struct WalkEnd {
    /// The diffuse vertex reached, if any (none when the ray escapes, is absorbed, or
    /// runs out of vertices).
    pub vertex: Option<DiffuseVertex>,
    /// Length of the path to the last surface it hit.
    pub distance: f32,
}

/// Follows `ray`, carrying throughput `beta`, through at most `max_vertices` surface hits
/// until the first diffuse one. If `emitted` is given, the light the camera walk sees
/// before it is added to it, weighted by the throughput: the background it escapes to, the
/// emission of the surfaces it meets (the diffuse one included), and at glossy vertices a
/// next-event estimate, with the emission found past them weighted against it by MIS. A
/// surface with a delta and a diffuse lobe (smooth plastic) is passed through its delta
/// lobe as often as its sampling picks that lobe, and is the walk's end otherwise.
pub fn walk_to_diffuse(
    scene: &Scene,
    start: CameraRay,
    mut beta: Vec3,
    max_vertices: u32,
    sampler: &mut impl Sampler,
    counter: &mut RayCounter,
    mut emitted: Option<&mut Vec3>,
) -> WalkEnd {
    let CameraRay { mut ray, mut footprint } = start;
    let mut distance = 0.0;
    // The density and origin of the last glossy sample, for the MIS of emission it finds.
    let mut glossy_from: Option<(f32, Vec3)> = None;
    for index in 0..max_vertices {
        counter.rays += 1;
        let Some(hit) = scene.geometry.intersect(&ray, f32::INFINITY) else {
            if let Some(l) = emitted
                && !scene.lights.distant().is_empty()
            {
                let found = match glossy_from {
                    Some((pdf, _)) => scene.lights.escaped_weighted(ray.d, pdf),
                    None => scene.lights.escaped(ray.d),
                };
                *l += beta * found;
            }
            break;
        };
        distance += hit.t;
        let wo = -ray.d;
        let material = scene.material(hit.material);
        if let (Some(l), Some(radiance)) = (emitted.as_deref_mut(), material.emission())
            && hit.n.dot(wo) > 0.0
        {
            let weight = glossy_from.map_or(1.0, |(pdf, p)| emission_weight(scene, pdf, p, &hit));
            *l += beta * radiance * weight;
        }
        let sh = footprint.shading(scene, &hit, wo, material);
        let lobes = material.lobes();
        if lobes.has_diffuse() {
            // The walk stops at the first diffuse lobe: there the caller estimates.
            let p_delta = material.delta_probability(&sh, wo);
            if p_delta > 0.0 {
                let (u_lobe, u) = (sampler.get_1d(), sampler.get_2d());
                if let Some(bs) = material.sample_bsdf(&sh, wo, u_lobe, u)
                    && bs.is_delta
                {
                    beta *= bs.weight;
                    glossy_from = None;
                    ray = hit.spawn_ray(sh.ng, bs.wi);
                    footprint =
                        footprint.past_delta(scene, &hit, DeltaBounce { wo, n: sh.n, wi: bs.wi });
                    continue;
                }
                if p_delta >= 1.0 {
                    break;
                }
                beta /= 1.0 - p_delta;
            }
            let vertex = DiffuseVertex { hit, wo, sh, beta, index };
            return WalkEnd { vertex: Some(vertex), distance };
        }
        if lobes.is_empty() {
            break;
        }
        // Light sampled here is one more scattering: not past the walk's last vertex.
        if let Some(l) = emitted.as_deref_mut()
            && lobes.has_glossy()
            && index + 1 < max_vertices
        {
            *l += beta * NextEvent::MIS.estimate(scene, &hit, material, &sh, wo, sampler, counter);
        }
        let Some(bs) = material.sample_bsdf(&sh, wo, sampler.get_1d(), sampler.get_2d()) else {
            break;
        };
        beta *= bs.weight;
        glossy_from = (!bs.is_delta).then_some((bs.pdf, hit.p));
        ray = hit.spawn_ray(sh.ng, bs.wi);
        footprint = if bs.is_delta {
            footprint.past_delta(scene, &hit, DeltaBounce { wo, n: sh.n, wi: bs.wi })
        } else {
            footprint.past_scattering()
        };
    }
    WalkEnd { vertex: None, distance }
}
