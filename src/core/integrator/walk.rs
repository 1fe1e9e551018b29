//! The walk through specular bounces to the first non-delta vertex, written once: the
//! photon mapper's and SPPM's camera paths, the final gather's rays and the photon-density
//! view all follow mirrors and dielectrics (sampling the lobe at each) until a diffuse-like
//! surface, where their own estimate takes over.

use super::counters::RayCounter;
use crate::core::geometry::SurfaceHit;
use crate::core::material::bsdf::Shading;
use crate::core::math::Ray;
use crate::core::sampler::Sampler;
use crate::core::scene::Scene;
use glam::Vec3;

/// The first diffuse-like vertex of a walk.
#[derive(Clone, Copy)]
pub struct DiffuseVertex {
    pub hit: SurfaceHit,
    /// Towards the previous vertex.
    pub wo: Vec3,
    pub sh: Shading,
    /// Throughput from the walk's start to this vertex (the start's throughput included).
    pub beta: Vec3,
    /// Hits before this one: 0 when the first ray lands on a diffuse surface.
    pub index: u32,
}

/// How a walk ended.
pub struct WalkEnd {
    /// The diffuse-like vertex reached, if any (none when the ray escapes, is absorbed, or
    /// runs out of vertices).
    pub vertex: Option<DiffuseVertex>,
    /// Length of the path to the last surface it hit.
    pub distance: f32,
}

/// Follows `ray`, carrying throughput `beta`, through at most `max_vertices` surface hits
/// until the first diffuse-like one. If `emitted` is given, the background the walk escapes
/// to and the emission of the surfaces it meets (the diffuse one included) are added to it,
/// weighted by the throughput.
pub fn walk_to_diffuse(
    scene: &Scene,
    mut ray: Ray,
    mut beta: Vec3,
    max_vertices: u32,
    sampler: &mut impl Sampler,
    counter: &mut RayCounter,
    mut emitted: Option<&mut Vec3>,
) -> WalkEnd {
    let mut distance = 0.0;
    for index in 0..max_vertices {
        counter.rays += 1;
        let Some(hit) = scene.geometry.intersect(&ray, f32::INFINITY) else {
            if let Some(l) = emitted {
                *l += beta * scene.background;
            }
            break;
        };
        distance += hit.t;
        let wo = -ray.d;
        let material = scene.material(hit.material);
        if let (Some(l), Some(radiance)) = (emitted.as_deref_mut(), material.emission())
            && hit.n.dot(wo) > 0.0
        {
            *l += beta * radiance;
        }
        let sh = Shading::new(&hit, wo, material);
        // The walk stops at the first lobe that is not a delta: there the caller estimates.
        let lobes = material.lobes();
        if lobes.has_non_delta() {
            let vertex = DiffuseVertex { hit, wo, sh, beta, index };
            return WalkEnd { vertex: Some(vertex), distance };
        }
        if !lobes.has_delta() {
            break;
        }
        let Some(bs) = material.sample_bsdf(&sh, wo, sampler.get_1d(), sampler.get_2d()) else {
            break;
        };
        beta *= bs.weight;
        ray = hit.spawn_ray(sh.ng, bs.wi);
    }
    WalkEnd { vertex: None, distance }
}
