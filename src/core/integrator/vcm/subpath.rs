//! A VCM sub-path between two vertices, camera or light: its ray, throughput and MIS
//! quantities, and the scattering that takes it to the next vertex (Russian roulette by the
//! material's albedo, the MIS update of a delta or non-delta lobe).

use super::mis::{Constants, Mis};
use crate::core::geometry::SurfaceHit;
use crate::core::material::Material;
use crate::core::material::bsdf::Shading;
use crate::core::math::Ray;
use crate::core::sampler::Sampler;
use glam::Vec3;

/// The state of a sub-path between two vertices.
#[derive(Clone, Copy, Debug)]
pub(super) struct SubPath {
    pub ray: Ray,
    pub throughput: Vec3,
    /// Segments from the sub-path's start to the vertex the ray will hit.
    pub length: u32,
    /// Whether every scattering so far was a delta lobe.
    pub specular: bool,
    pub mis: Mis,
}

/// The probability of continuing a sub-path at a vertex: the material's largest albedo
/// there (1 for clear glass).
#[inline]
pub(super) fn continuation(material: &Material, sh: &Shading) -> f32 {
    material.albedo(sh).max_element().clamp(0.0, 1.0)
}

/// Samples the next direction of a sub-path at `hit` and updates its state; false when the
/// sub-path ends (absorbed, or by Russian roulette). Light sub-paths carry importance
/// (`adjoint`): refraction does not compress their flux.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(super) fn scatter(
    s: &mut SubPath,
    hit: &SurfaceHit,
    material: &Material,
    sh: &Shading,
    wo: Vec3,
    c: &Constants,
    adjoint: bool,
    sampler: &mut impl Sampler,
) -> bool {
    let u_lobe = sampler.get_1d();
    let u = sampler.get_2d();
    let u_rr = sampler.get_1d();
    let Some(bs) = material.sample_bsdf(sh, wo, u_lobe, u) else {
        return false;
    };
    let cont = continuation(material, sh);
    if u_rr >= cont {
        return false;
    }
    let cos_out = bs.wi.dot(sh.n).abs();
    if bs.is_delta {
        s.mis.scatter_delta(cos_out);
    } else {
        let rev = material.eval_bsdf(sh, bs.wi, wo).1 * cont;
        s.mis.scatter(c, cos_out, bs.pdf * cont, rev);
        s.specular = false;
    }
    let weight = if adjoint && bs.transmitted { bs.weight * (bs.eta * bs.eta) } else { bs.weight };
    s.throughput *= weight / cont;
    s.ray = hit.spawn_ray(sh.ng, bs.wi);
    s.length += 1;
    s.throughput.max_element() > 0.0
}
