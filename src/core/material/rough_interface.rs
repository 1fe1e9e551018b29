//! A rough dielectric interface (Walter et al. 2007, in pbrt-v4's form, with Mitsuba 3's
//! separable masking): GGX microfacets, each a smooth interface that reflects or refracts by
//! its exact Fresnel, normals drawn from those visible to `wo`. Written in the local frame
//! of the outward normal (`z > 0` is outside), for `wo` on either side, so that the reverse
//! densities VCM asks for come from the same code.

use super::bsdf::Transport;
use super::fresnel::{fresnel_dielectric, reflect, refract};
use super::microfacet::Ggx;
use glam::{Vec2, Vec3};

/// The interface between the outside and a medium of relative index `ior` (inside over
/// outside), rough by `ggx`.
#[derive(Clone, Copy, Debug)]
pub struct RoughInterface {
    pub ior: f32,
    pub ggx: Ggx,
}

/// The BSDF of a pair of directions (no cosine, no tint) and the density of `wi` when
/// sampled from `wo`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scattering {
    pub f: f32,
    pub pdf: f32,
    /// `wi` is on the other side from `wo`.
    pub transmitted: bool,
    /// n(wi's side) / n(wo's side): 1 for reflection.
    pub eta: f32,
}

/// A sampled `wi` with its scattering.
#[derive(Clone, Copy, Debug)]
pub struct Sampled {
    pub wi: Vec3,
    pub s: Scattering,
}

impl RoughInterface {
    /// The relative index from `wo`'s side into the other side.
    fn eta_from(&self, cos_o: f32) -> f32 {
        if cos_o > 0.0 { self.ior } else { 1.0 / self.ior }
    }

    /// The BSDF and pdf of `wo` to `wi` (local, outward normal `+z`), None where nothing
    /// goes (grazing, or a microfacet facing away from one of them).
    pub fn eval(&self, wo: Vec3, wi: Vec3, mode: Transport) -> Option<Scattering> {
        let (co, ci) = (wo.z, wi.z);
        if co == 0.0 || ci == 0.0 {
            return None;
        }
        let transmitted = co * ci < 0.0;
        let eta = if transmitted { self.eta_from(co) } else { 1.0 };
        // The generalised half vector, turned outwards.
        let mut m = (wi * eta + wo).try_normalize()?;
        if m.z < 0.0 {
            m = -m;
        }
        let (om, im) = (wo.dot(m), wi.dot(m));
        if om * co <= 0.0 || im * ci <= 0.0 {
            return None;
        }
        let g = &self.ggx;
        let fresnel = fresnel_dielectric(om, self.ior);
        let d = g.d(m);
        let masking = g.g(wi, wo, m);
        // The density of m among the normals visible from wo (on either side).
        let visible = g.g1(wo, m) * om.abs() * d / co.abs();
        if !transmitted {
            let f = d * masking * fresnel / (4.0 * (co * ci).abs());
            let pdf = visible / (4.0 * om.abs()) * fresnel;
            return Some(Scattering { f, pdf, transmitted, eta });
        }
        let denom = (im + om / eta).powi(2);
        let mut f = d * (1.0 - fresnel) * masking * (im * om / (ci * co * denom)).abs();
        if mode == Transport::Radiance {
            f /= eta * eta;
        }
        let pdf = visible * im.abs() / denom * (1.0 - fresnel);
        Some(Scattering { f, pdf, transmitted, eta })
    }

    /// Draws `wi` for `wo` (local): a normal visible from `wo`, then its reflection with
    /// the probability of its Fresnel reflectance, else its refraction. None when the
    /// direction leaves on the wrong side.
    pub fn sample(&self, wo: Vec3, u_lobe: f32, u: Vec2, mode: Transport) -> Option<Sampled> {
        if wo.z == 0.0 {
            return None;
        }
        let flip = if wo.z > 0.0 { 1.0 } else { -1.0 };
        let m = self.ggx.sample_visible(wo * flip, u);
        let fresnel = fresnel_dielectric(wo.dot(m), self.ior);
        let wi = if u_lobe < fresnel {
            let wi = reflect(wo, m);
            if wi.z * wo.z <= 0.0 {
                return None;
            }
            wi
        } else {
            let (wi, _) = refract(wo, m, self.ior)?;
            if wi.z * wo.z >= 0.0 {
                return None;
            }
            wi
        };
        // Evaluated from the pair itself, so that the density is the one eval gives.
        let s = self.eval(wo, wi, mode)?;
        (s.pdf > 0.0 && s.f.is_finite()).then_some(Sampled { wi, s })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;
    use std::f32::consts::TAU;

    fn dir(theta: f32, phi: f32) -> Vec3 {
        Vec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos())
    }

    /// Radiance and importance differ by the square of the index crossed, and exchanging
    /// the directions of the importance BSDF gives the radiance one: f(wo, wi) =
    /// f*(wi, wo), the adjoint relation light paths rely on.
    #[test]
    fn transmission_is_adjoint_between_radiance_and_importance() {
        let s = RoughInterface { ior: 1.5, ggx: Ggx::new(0.3) };
        let mut rng = Pcg32::new(3, 9);
        let mut checked = 0;
        for _ in 0..2000 {
            let u = rng.next_2d();
            let v = rng.next_2d();
            let wo = dir(u.x * 1.5, u.y * TAU);
            let wi = -dir(v.x * 1.5, v.y * TAU);
            let (Some(rad), Some(imp)) =
                (s.eval(wo, wi, Transport::Radiance), s.eval(wi, wo, Transport::Importance))
            else {
                continue;
            };
            assert!(rad.transmitted && imp.transmitted);
            assert!((rad.f - imp.f).abs() <= 1e-3 * rad.f.max(1e-3), "{rad:?} vs {imp:?}");
            checked += 1;
        }
        assert!(checked > 500, "{checked}");
    }

    /// Reflection is symmetric, with either side as the outside.
    #[test]
    fn reflection_is_reciprocal_on_both_sides() {
        let s = RoughInterface { ior: 1.33, ggx: Ggx::new(0.2) };
        for (a, b) in [(0.3f32, 0.9f32), (1.2, 0.1), (1.5, 1.4)] {
            for side in [1.0f32, -1.0] {
                let (wo, wi) = (dir(a, 0.0) * side, dir(b, 2.0) * side);
                let f1 = s.eval(wo, wi, Transport::Radiance).map(|x| x.f);
                let f2 = s.eval(wi, wo, Transport::Radiance).map(|x| x.f);
                let (f1, f2) = (f1.unwrap_or(0.0), f2.unwrap_or(0.0));
                assert!((f1 - f2).abs() <= 1e-5 * f1.max(1.0), "{a} {b} {side}: {f1} {f2}");
            }
        }
    }
}
