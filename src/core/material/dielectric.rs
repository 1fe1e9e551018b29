//! A dielectric interface: reflection and refraction blended by the exact Fresnel
//! equations, total internal reflection, the transmitted part tinted. Smooth (two delta
//! lobes) at `roughness` 0, else GGX-rough (Mitsuba 3's `roughdielectric`,
//! rough_interface.rs).

use super::bsdf::{Branch, Branches, Lobes, Model, Shading, Transport};
use super::fresnel::{fresnel_dielectric, reflect, refract};
use super::microfacet::Ggx;
use super::rough_interface::RoughInterface;
use super::{BsdfSample, BuildError, Material, MaterialBuild, TextureSource};
use crate::core::describe::{Description, Params, Range, Spec};
use crate::core::math::Frame;
use glam::{Vec2, Vec3};

pub static DESCRIPTION: Description<MaterialBuild> = Description::new(
    "dielectric",
    "A glass interface: exact Fresnel reflection and Snell refraction, smooth or GGX-rough.",
    &[
        Spec::float("ior", "IOR", 1.5, Range::Positive)
            .slider(1.0, 4.0, 0.005)
            .doc("index of refraction, inside over outside"),
        Spec::float("roughness", "Roughness", 0.0, Range::NonNegative)
            .slider(0.0, 1.0, 0.005)
            .doc("GGX alpha, as Mitsuba 3's `alpha`; 0 = a smooth interface"),
        Spec::color("color", "Tint", [1.0; 3]).doc("transmittance of the refracted part"),
    ],
    MaterialBuild { build, emits: false },
);

fn build(p: &Params, _: &mut dyn TextureSource) -> Result<Material, BuildError> {
    Ok(Material::Dielectric(Dielectric::new(
        p.f32("ior"),
        Vec3::from(p.triple("color")),
        p.f32("roughness"),
    )))
}

/// Dielectric interface with relative index `ior` (inside over outside); the transmitted
/// part is tinted by `tint`. Smooth unless `roughness` is given.
#[derive(Clone, Debug)]
pub struct Dielectric {
    pub ior: f32,
    pub tint: Vec3,
    pub roughness: Option<RoughInterface>,
}

impl Dielectric {
    /// A smooth interface.
    pub fn smooth(ior: f32, tint: Vec3) -> Dielectric {
        Dielectric { ior, tint, roughness: None }
    }

    /// An interface of GGX `roughness` (0: smooth). At `ior` 1 every microfacet passes light
    /// straight on, so a rough interface is the smooth one (pbrt-v4's rule too); its
    /// microfacet refraction would divide by a half-vector of length zero (VCM's
    /// connections read NaN there: `caustic bench stress`, a rough tinted glass of IOR 1).
    pub fn new(ior: f32, tint: Vec3, roughness: f32) -> Dielectric {
        let ggx = Ggx::of_roughness(roughness).filter(|_| ior != 1.0);
        Dielectric { ior, tint, roughness: ggx.map(|ggx| RoughInterface { ior, ggx }) }
    }

    /// The rough interface's BSDF from `wo` to `wi`, tinted where it transmits.
    fn rough_eval(
        &self,
        rough: &RoughInterface,
        sh: &Shading,
        wo: Vec3,
        wi: Vec3,
        mode: Transport,
    ) -> (Vec3, f32) {
        let frame = Frame::from_normal(sh.n_outward);
        match rough.eval(frame.to_local(wo), frame.to_local(wi), mode) {
            Some(s) if s.transmitted => (self.tint * s.f, s.pdf),
            Some(s) => (Vec3::splat(s.f), s.pdf),
            None => (Vec3::ZERO, 0.0),
        }
    }
}

impl Model for Dielectric {
    fn lobes(&self) -> Lobes {
        if self.roughness.is_some() {
            return Lobes::GLOSSY.with(Lobes::GLOSSY_TRANSMISSION);
        }
        Lobes::DELTA_REFLECTION.with(Lobes::DELTA_TRANSMISSION)
    }

    fn eval(&self, sh: &Shading, wo: Vec3, wi: Vec3, _cos: f32) -> (Vec3, f32) {
        match &self.roughness {
            Some(r) => self.rough_eval(r, sh, wo, wi, Transport::Radiance),
            None => (Vec3::ZERO, 0.0),
        }
    }

    fn eval_through(&self, sh: &Shading, wo: Vec3, wi: Vec3, mode: Transport) -> (Vec3, f32) {
        match &self.roughness {
            Some(r) => self.rough_eval(r, sh, wo, wi, mode),
            None => (Vec3::ZERO, 0.0),
        }
    }

    /// Reflection with probability equal to Fresnel, refraction otherwise (at the
    /// microfacet's normal when rough).
    fn sample(&self, sh: &Shading, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        if let Some(rough) = &self.roughness {
            let frame = Frame::from_normal(sh.n_outward);
            let o = frame.to_local(wo);
            let s = rough.sample(o, u_lobe, u, Transport::Radiance)?;
            let wi = frame.to_world(s.wi);
            // The geometric normal must agree on the side the direction leaves to.
            if (wi.dot(sh.ng) < 0.0) != s.s.transmitted {
                return None;
            }
            let tint = if s.s.transmitted { self.tint } else { Vec3::ONE };
            let weight = tint * (s.s.f * s.wi.z.abs() / s.s.pdf);
            return Some(BsdfSample {
                wi,
                weight,
                pdf: s.s.pdf,
                is_delta: false,
                eta: s.s.eta,
                transmitted: s.s.transmitted,
            });
        }
        let kr = fresnel_dielectric(wo.dot(sh.n_outward), self.ior);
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
        let (wi, eta) = refract(wo, sh.n_outward, self.ior)?;
        Some(BsdfSample {
            wi,
            // Radiance is compressed into the denser medium by 1 / eta^2.
            weight: self.tint / (eta * eta),
            pdf: 1.0 - kr,
            is_delta: true,
            eta,
            transmitted: true,
        })
    }

    fn branches(&self, sh: &Shading, wo: Vec3) -> Branches {
        if self.roughness.is_some() {
            return Branches::default();
        }
        let kr = fresnel_dielectric(wo.dot(sh.n_outward), self.ior);
        let mut b = Branches::default();
        if kr > 0.0 {
            b.push(Branch { wi: reflect(wo, sh.n), weight: Vec3::splat(kr), transmitted: false });
        }
        if kr < 1.0
            && let Some((wi, eta)) = refract(wo, sh.n_outward, self.ior)
        {
            // Radiance is compressed into the denser medium: scale by 1 / eta^2.
            let weight = self.tint * ((1.0 - kr) / (eta * eta));
            b.push(Branch { wi, weight, transmitted: true });
        }
        b
    }

    fn albedo(&self, _sh: &Shading) -> Vec3 {
        self.tint
    }

    fn is_invisible(&self) -> bool {
        // Rough or not, an interface of index 1 bends nothing and reflects nothing.
        self.ior == 1.0 && self.tint == Vec3::ONE
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::material::testing::flat_hit;
    use crate::core::math::Pcg32;

    #[test]
    fn dielectric_splits_by_fresnel_and_conserves_energy() {
        let m = Material::Dielectric(Dielectric::smooth(1.5, Vec3::ONE));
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
        // The branches carry the same split, whole.
        let b: Vec<_> = m.branches(&sh, wo).iter().copied().collect();
        assert_eq!(b.len(), 2);
        assert!((b[0].weight.x - kr).abs() < 1e-6 && !b[0].transmitted);
        assert!(b[1].transmitted && (b[1].weight.x * 1.5 * 1.5 - (1.0 - kr)).abs() < 1e-5);
        // From inside beyond the critical angle: always reflected.
        let inside_wo = Vec3::new(0.9, -0.2, 0.0).normalize();
        let inside = Shading::new(&flat_hit(), inside_wo, &m);
        n = 1000;
        for _ in 0..n {
            let s = m.sample_bsdf(&inside, inside_wo, r.next_f32(), r.next_2d()).unwrap();
            assert!(!s.transmitted);
        }
        assert_eq!(m.branches(&inside, inside_wo).iter().count(), 1);
    }

    /// Glass of IOR 1 passes a ray straight on with all its weight: the scene may leave it
    /// out (compile.rs) because rendering it would change nothing.
    #[test]
    fn glass_of_ior_one_passes_light_unchanged() {
        let m = Material::Dielectric(Dielectric::smooth(1.0, Vec3::ONE));
        assert!(m.is_invisible());
        for wo in [Vec3::new(0.6, 0.8, 0.0), Vec3::new(-0.3, -0.9, 0.2).normalize()] {
            let sh = Shading::new(&flat_hit(), wo, &m);
            let b: Vec<_> =
                m.branches(&sh, wo).iter().copied().filter(|b| b.weight.x > 1e-6).collect();
            assert_eq!(b.len(), 1, "no reflection at IOR 1");
            assert!(b[0].transmitted);
            assert!((b[0].wi + wo).length() < 1e-6, "straight on: {:?}", b[0].wi);
            assert!((b[0].weight - Vec3::ONE).abs().max_element() < 1e-6);
            let s = m.sample_bsdf(&sh, wo, 0.5, Vec2::ZERO).unwrap();
            assert!(s.transmitted && (s.wi + wo).length() < 1e-6);
            assert!((s.weight - Vec3::ONE).abs().max_element() < 1e-6);
        }
        assert!(!Dielectric::smooth(1.0, Vec3::splat(0.9)).is_invisible());
        assert!(!Dielectric::smooth(1.01, Vec3::ONE).is_invisible());
    }

    /// A rough tinted interface of IOR 1 is the smooth one: straight on, tinted, finite for
    /// every pair of directions (its microfacet refraction had a half-vector of length 0).
    #[test]
    fn rough_glass_of_ior_one_is_smooth_and_finite() {
        let tint = Vec3::new(0.24, 0.05, 0.68);
        let d = Dielectric::new(1.0, tint, 0.44);
        assert!(d.roughness.is_none());
        assert!(Dielectric::new(1.2, tint, 0.44).roughness.is_some());
        let m = Material::Dielectric(d);
        let mut r = Pcg32::new(3, 9);
        for _ in 0..200 {
            let wo = crate::core::math::sampling::uniform_sphere(r.next_2d());
            let sh = Shading::new(&flat_hit(), wo, &m);
            let wi = crate::core::math::sampling::uniform_sphere(r.next_2d());
            let (f, pdf) = m.eval_bsdf(&sh, wo, wi);
            assert!(f.is_finite() && pdf.is_finite());
            let s = m.sample_bsdf(&sh, wo, r.next_f32(), r.next_2d()).unwrap();
            assert!(s.transmitted && (s.wi + wo).length() < 1e-5);
            assert!((s.weight - tint).abs().max_element() < 1e-5, "{:?}", s.weight);
        }
    }
}
