//! Sampling and evaluation of each material's BSDF, for the path tracer and the photon
//! tracer: Lambertian and Phong sampled by their lobes, mirror and dielectric as delta
//! distributions (the dielectric picks reflection with probability equal to Fresnel).

use super::Material;
use super::fresnel::{fresnel_dielectric, reflect, refract};
use crate::core::color::luminance;
use crate::core::geometry::SurfaceHit;
use crate::core::math::Frame;
use crate::core::math::sampling::{
    cosine_hemisphere, cosine_hemisphere_pdf, power_cosine, power_cosine_pdf,
};
use glam::{Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

/// The surface frame a BSDF works in, with normals turned to the side `wo` comes from.
#[derive(Clone, Copy, Debug)]
pub struct Shading {
    /// Shading normal on the side of `wo`.
    pub n: Vec3,
    /// Geometric normal on the side of `wo`.
    pub ng: Vec3,
    /// Shading normal on the outside of the surface (dielectrics need the side).
    pub n_outward: Vec3,
    /// True when `wo` is on the outside (the side the geometric normal points to).
    pub outside: bool,
    pub uv: Vec2,
    /// The material's diffuse colour here (zero for materials with none): its texture is
    /// read once per hit, as pbrt builds a BSDF once, and not at every evaluation (a pixel
    /// of the photon preview evaluated it about seven times).
    pub kd: Vec3,
}

impl Shading {
    /// The frame at `hit` of `material` (the hit's own) seen from `wo`.
    pub fn new(hit: &SurfaceHit, wo: Vec3, material: &Material) -> Shading {
        let outside = hit.n.dot(wo) > 0.0;
        let s = if outside { 1.0 } else { -1.0 };
        Shading {
            n: hit.ns * s,
            ng: hit.n * s,
            n_outward: hit.ns,
            outside,
            uv: hit.uv,
            kd: material.diffuse_colour(hit.uv),
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    /// Sampled incident direction (towards where light comes from).
    pub wi: Vec3,
    /// `f * |cos| / pdf`: what the path throughput is multiplied by.
    pub weight: Vec3,
    /// Solid-angle pdf of `wi` (for delta lobes, the discrete probability of the lobe).
    pub pdf: f32,
    pub is_delta: bool,
    /// Relative index crossed (n_transmitted / n_incident) for refraction, else 1.
    pub eta: f32,
    /// True if the direction goes through the surface.
    pub transmitted: bool,
}

impl Material {
    /// Probability of choosing the diffuse lobe of a Phong material.
    fn phong_diffuse_probability(kd: Vec3, ks: Vec3) -> f32 {
        let (d, s) = (luminance(kd), luminance(ks));
        if d + s <= 0.0 { 1.0 } else { d / (d + s) }
    }

    /// BSDF value times nothing (no cosine) and the pdf `sample_bsdf` would give `wi`, for
    /// the non-delta materials; zero for delta ones and for directions below the surface.
    /// The BSDF value of a purely Lambertian material (the same for every pair of
    /// directions in the upper hemisphere, where [`Material::eval_bsdf`] gives it), or None.
    pub fn lambertian(&self, sh: &Shading) -> Option<Vec3> {
        match self {
            Material::Diffuse { .. } => Some(sh.kd * FRAC_1_PI),
            Material::Emissive { albedo, .. } if albedo.max_element() > 0.0 => {
                Some(*albedo * FRAC_1_PI)
            }
            _ => None,
        }
    }

    pub fn eval_bsdf(&self, sh: &Shading, wo: Vec3, wi: Vec3) -> (Vec3, f32) {
        if wi.dot(sh.ng) <= 0.0 || wi.dot(sh.n) <= 0.0 {
            return (Vec3::ZERO, 0.0);
        }
        let cos = wi.dot(sh.n);
        match self {
            Material::Diffuse { .. } => (sh.kd * FRAC_1_PI, cosine_hemisphere_pdf(cos)),
            Material::Emissive { albedo, .. } if albedo.max_element() > 0.0 => {
                (*albedo * FRAC_1_PI, cosine_hemisphere_pdf(cos))
            }
            Material::Phong { specular, shininess, .. } => {
                let kd = sh.kd;
                let pd = Self::phong_diffuse_probability(kd, *specular);
                let cos_alpha = reflect(wo, sh.n).dot(wi).max(0.0);
                let lobe = power_cosine_pdf(cos_alpha, *shininess);
                let f = kd * FRAC_1_PI + *specular * ((shininess + 2.0) / (shininess + 1.0) * lobe);
                (f, pd * cosine_hemisphere_pdf(cos) + (1.0 - pd) * lobe)
            }
            _ => (Vec3::ZERO, 0.0),
        }
    }

    /// Samples an incident direction for outgoing `wo`. None when the path ends here
    /// (absorbed, or a sample below the surface).
    pub fn sample_bsdf(&self, sh: &Shading, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        match self {
            Material::Diffuse { .. } | Material::Phong { .. } | Material::Emissive { .. } => {
                if !self.is_diffuse_like() {
                    return None;
                }
                let wi = match self {
                    Material::Phong { specular, shininess, .. }
                        if u_lobe >= Self::phong_diffuse_probability(sh.kd, *specular) =>
                    {
                        Frame::from_normal(reflect(wo, sh.n)).to_world(power_cosine(u, *shininess))
                    }
                    _ => Frame::from_normal(sh.n).to_world(cosine_hemisphere(u)),
                };
                let (f, pdf) = self.eval_bsdf(sh, wo, wi);
                if pdf <= 0.0 {
                    return None;
                }
                Some(BsdfSample {
                    wi,
                    weight: f * (wi.dot(sh.n) / pdf),
                    pdf,
                    is_delta: false,
                    eta: 1.0,
                    transmitted: false,
                })
            }
            Material::Mirror { color } => Some(BsdfSample {
                wi: reflect(wo, sh.n),
                weight: *color,
                pdf: 1.0,
                is_delta: true,
                eta: 1.0,
                transmitted: false,
            }),
            Material::Dielectric { ior, tint } => {
                let kr = fresnel_dielectric(wo.dot(sh.n_outward), *ior);
                if u_lobe < kr {
                    return Some(BsdfSample {
                        wi: reflect(wo, sh.n),
                        weight: Vec3::ONE,
                        pdf: kr,
                        is_delta: true,
                        eta: 1.0,
                        transmitted: false,
                    });
                }
                let (wi, eta) = refract(wo, sh.n_outward, *ior)?;
                Some(BsdfSample {
                    wi,
                    // Radiance is compressed into the denser medium by 1 / eta^2.
                    weight: *tint / (eta * eta),
                    pdf: 1.0 - kr,
                    is_delta: true,
                    eta,
                    transmitted: true,
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::geometry::PrimRef;
    use crate::core::material::ColorSource;
    use crate::core::math::Pcg32;

    fn flat_hit() -> SurfaceHit {
        SurfaceHit {
            t: 1.0,
            p: Vec3::ZERO,
            p_err: Vec3::ZERO,
            n: Vec3::Y,
            ns: Vec3::Y,
            uv: Vec2::ZERO,
            material: 0,
            prim: PrimRef::Plane(0),
        }
    }

    /// The mean sampled weight estimates the directional albedo; it must match the
    /// albedo obtained by integrating f cos with uniform hemisphere samples.
    fn albedo_two_ways(m: &Material, wo: Vec3) -> (f32, f32) {
        let sh = Shading::new(&flat_hit(), wo, m);
        let mut r = Pcg32::new(11, 3);
        let n = 400_000;
        let (mut a, mut b) = (0.0f64, 0.0f64);
        for _ in 0..n {
            if let Some(s) = m.sample_bsdf(&sh, wo, r.next_f32(), r.next_2d()) {
                a += s.weight.x as f64;
                let (f, pdf) = m.eval_bsdf(&sh, wo, s.wi);
                assert!((s.pdf - pdf).abs() <= 1e-3 * pdf.max(1.0), "{} vs {}", s.pdf, pdf);
                let _ = f;
            }
            let u = r.next_2d();
            let z = u.x;
            let rr = (1.0 - z * z).sqrt();
            let phi = 2.0 * std::f32::consts::PI * u.y;
            let wi = Vec3::new(rr * phi.cos(), z, rr * phi.sin());
            let (f, _) = m.eval_bsdf(&sh, wo, wi);
            b += (f.x * z * 2.0 * std::f32::consts::PI) as f64;
        }
        ((a / n as f64) as f32, (b / n as f64) as f32)
    }

    #[test]
    fn lambertian_sampling_weight_is_the_albedo() {
        let m = Material::Diffuse { albedo: ColorSource::Constant(Vec3::splat(0.7)) };
        let (a, b) = albedo_two_ways(&m, Vec3::new(0.3, 0.8, 0.1).normalize());
        assert!((a - 0.7).abs() < 1e-4 && (b - 0.7).abs() < 5e-3, "{a} {b}");
    }

    #[test]
    fn phong_sampling_agrees_with_uniform_integration() {
        for shininess in [5.0f32, 50.0] {
            let m = Material::Phong {
                diffuse: ColorSource::Constant(Vec3::splat(0.4)),
                specular: Vec3::splat(0.4),
                shininess,
            };
            let (a, b) = albedo_two_ways(&m, Vec3::new(0.5, 0.7, 0.0).normalize());
            assert!((a - b).abs() < 0.02 * b, "n = {shininess}: {a} vs {b}");
            assert!(a <= 0.8 + 1e-3);
        }
    }

    #[test]
    fn dielectric_splits_by_fresnel_and_conserves_energy() {
        let m = Material::Dielectric { ior: 1.5, tint: Vec3::ONE };
        let wo = Vec3::new(0.6, 0.8, 0.0);
        let sh = Shading::new(&flat_hit(), wo, &m);
        let kr = fresnel_dielectric(0.8, 1.5);
        let mut r = Pcg32::new(1, 1);
        let (mut refl, mut n) = (0, 100_000);
        let mut radiance_weight = 0.0f64;
        for _ in 0..n {
            let s = m.sample_bsdf(&sh, wo, r.next_f32(), r.next_2d()).unwrap();
            if !s.transmitted {
                refl += 1;
            }
            // Importance (no 1/eta^2) is conserved exactly: weight * eta^2 = 1.
            radiance_weight += (s.weight.x * s.eta * s.eta) as f64;
        }
        assert!((refl as f32 / n as f32 - kr).abs() < 0.01);
        assert!((radiance_weight / n as f64 - 1.0).abs() < 1e-6);
        // From inside beyond the critical angle: always reflected.
        let inside = Shading::new(&flat_hit(), Vec3::new(0.9, -0.2, 0.0).normalize(), &m);
        n = 1000;
        for _ in 0..n {
            let s = m
                .sample_bsdf(
                    &inside,
                    Vec3::new(0.9, -0.2, 0.0).normalize(),
                    r.next_f32(),
                    r.next_2d(),
                )
                .unwrap();
            assert!(!s.transmitted);
        }
    }
}
