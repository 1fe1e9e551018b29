//! A smooth dielectric interface: reflection and refraction blended by the exact Fresnel
//! equations, total internal reflection, the transmitted part tinted.

use super::bsdf::{Branch, Branches, Lobes, Model, Shading};
use super::fresnel::{fresnel_dielectric, reflect, refract};
use super::{BsdfSample, BuildError, Material, MaterialBuild, TextureSource};
use crate::core::describe::{Description, Params, Range, Spec};
use glam::{Vec2, Vec3};

pub static DESCRIPTION: Description<MaterialBuild> = Description::new(
    "dielectric",
    "A smooth glass interface: exact Fresnel reflection and Snell refraction.",
    &[
        Spec::float("ior", "IOR", 1.5, Range::Positive)
            .slider(1.0, 4.0, 0.005)
            .doc("index of refraction, inside over outside"),
        Spec::color("color", "Tint", [1.0; 3]).doc("transmittance of the refracted part"),
    ],
    MaterialBuild { build, emits: false },
);

fn build(p: &Params, _: &mut dyn TextureSource) -> Result<Material, BuildError> {
    Ok(Material::Dielectric(Dielectric { ior: p.f32("ior"), tint: Vec3::from(p.triple("color")) }))
}

/// Smooth dielectric interface with relative index `ior` (inside over outside); the
/// transmitted part is tinted by `tint`.
#[derive(Clone, Debug)]
pub struct Dielectric {
    pub ior: f32,
    pub tint: Vec3,
}

impl Model for Dielectric {
    fn lobes(&self) -> Lobes {
        Lobes::DELTA_REFLECTION.with(Lobes::DELTA_TRANSMISSION)
    }

    /// Reflection with probability equal to Fresnel, refraction otherwise.
    fn sample(&self, sh: &Shading, wo: Vec3, u_lobe: f32, _u: Vec2) -> Option<BsdfSample> {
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
        self.ior == 1.0 && self.tint == Vec3::ONE
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::material::bsdf::testing::flat_hit;
    use crate::core::math::Pcg32;

    #[test]
    fn dielectric_splits_by_fresnel_and_conserves_energy() {
        let m = Material::Dielectric(Dielectric { ior: 1.5, tint: Vec3::ONE });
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
        let m = Material::Dielectric(Dielectric { ior: 1.0, tint: Vec3::ONE });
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
        assert!(!Dielectric { ior: 1.0, tint: Vec3::splat(0.9) }.is_invisible());
        assert!(!Dielectric { ior: 1.01, tint: Vec3::ONE }.is_invisible());
    }
}
