//! A conductor (metal) weighted per RGB channel by the exact Fresnel reflectance of a
//! complex index of refraction, from a named metal or given as `eta` and `k`: a delta lobe
//! when smooth, a GGX microfacet lobe (Mitsuba 3's `roughconductor`) when `roughness` > 0.

use super::bsdf::{Branch, Branches, Lobes, Model, Shading};
use super::fresnel::{fresnel_conductor, reflect};
use super::microfacet::Ggx;
use super::{BsdfSample, BuildError, Material, MaterialBuild, TextureSource};
use crate::core::describe::{
    DefaultValue, Description, KeyError, KeyPath, Params, Range, Spec, Value,
};
use crate::core::math::Frame;
use glam::{Vec2, Vec3};

/// The named metals' RGB complex indices (eta, k), the values the shared Mitsuba converter
/// gives them (`../shared/tools/mitsuba_reference.py`, METALS).
pub const METALS: [(&str, [f32; 3], [f32; 3]); 4] = [
    ("gold", [0.143, 0.374, 1.442], [3.983, 2.385, 1.603]),
    ("silver", [0.155, 0.117, 0.138], [4.828, 3.122, 2.147]),
    ("copper", [0.200, 0.924, 1.102], [3.912, 2.452, 2.142]),
    ("aluminium", [1.657, 0.880, 0.521], [9.224, 6.270, 4.837]),
];

pub static DESCRIPTION: Description<MaterialBuild> = Description::<MaterialBuild>::new(
    "conductor",
    "A metal: exact Fresnel of a complex index per channel (`metal`, or `eta` and `k`), smooth or GGX-rough.",
    &[
        Spec::choice("metal", "Metal", "gold", &["gold", "silver", "copper", "aluminium"])
            .optional(DefaultValue::Choice("gold"))
            .fresh(DefaultValue::Choice("gold"))
            .doc("a named metal's eta and k; or leave it out and give both"),
        Spec::radiance("eta", "eta", [0.143, 0.374, 1.442])
            .optional(DefaultValue::Triple([0.143, 0.374, 1.442]))
            .doc("index of refraction per channel (instead of `metal`)"),
        Spec::radiance("k", "k", [3.983, 2.385, 1.603])
            .optional(DefaultValue::Triple([3.983, 2.385, 1.603]))
            .doc("extinction coefficient per channel (with `eta`)"),
        Spec::float("roughness", "Roughness", 0.0, Range::NonNegative)
            .slider(0.0, 1.0, 0.005)
            .doc("GGX alpha, as Mitsuba 3's `alpha`; 0 = a perfect mirror"),
        Spec::color("color", "Tint", [1.0; 3]).doc("scales the reflectance"),
    ],
    MaterialBuild { build, emits: false },
)
.checked(check);

fn check(p: &Params, path: &KeyPath) -> Result<(), KeyError> {
    let (metal, eta, k) = (p.is_set("metal"), p.is_set("eta"), p.is_set("k"));
    if metal && (eta || k) {
        let key = if eta { "eta" } else { "k" };
        return Err(KeyError::new(
            path.key(key),
            "give `metal` or `eta` and `k`, not both (the metal names its own)",
        ));
    }
    if !(metal || eta && k) {
        let key = if eta { "k" } else { "eta" };
        return Err(KeyError::new(
            path.key(key),
            "a conductor needs `metal` or both `eta` and `k`",
        ));
    }
    if eta && p.triple("eta").iter().any(|&e| e <= 0.0) {
        return Err(KeyError::new(
            path.key("eta"),
            "each channel's index of refraction must be > 0",
        ));
    }
    Ok(())
}

fn build(p: &Params, _: &mut dyn TextureSource) -> Result<Material, BuildError> {
    let (eta, k) = match p.get("metal") {
        Some(Value::Choice(name)) => {
            let (_, eta, k) = METALS.iter().find(|m| m.0 == *name).expect("a metal of METALS");
            (*eta, *k)
        }
        _ => (p.triple("eta"), p.triple("k")),
    };
    Ok(Material::Conductor(Conductor {
        eta: Vec3::from(eta),
        k: Vec3::from(k),
        tint: Vec3::from(p.triple("color")),
        roughness: Ggx::of_roughness(p.f32("roughness")),
    }))
}

/// A conductor of complex index `eta + i k` per channel, its reflectance scaled by `tint`:
/// smooth, or rough with a GGX distribution of normals.
#[derive(Clone, Debug)]
pub struct Conductor {
    pub eta: Vec3,
    pub k: Vec3,
    pub tint: Vec3,
    pub roughness: Option<Ggx>,
}

impl Conductor {
    /// The reflectance per channel at `cos_i`.
    pub fn reflectance(&self, cos_i: f32) -> Vec3 {
        let f = |c: usize| fresnel_conductor(cos_i, self.eta[c], self.k[c]);
        self.tint * Vec3::new(f(0), f(1), f(2))
    }
}

impl Model for Conductor {
    fn lobes(&self) -> Lobes {
        if self.roughness.is_some() { Lobes::GLOSSY } else { Lobes::DELTA_REFLECTION }
    }

    /// `tint F(wo . h) D G / (4 cos_o cos_i)`, the pdf that of visible normals.
    fn eval(&self, sh: &Shading, wo: Vec3, wi: Vec3, _cos: f32) -> (Vec3, f32) {
        let Some(ggx) = self.roughness else {
            return (Vec3::ZERO, 0.0);
        };
        let frame = Frame::from_normal(sh.n);
        let (o, i) = (frame.to_local(wo), frame.to_local(wi));
        match ggx.reflection(o, i) {
            Some(r) => (self.reflectance(o.dot(r.h)) * r.value, r.pdf),
            None => (Vec3::ZERO, 0.0),
        }
    }

    fn sample(&self, sh: &Shading, wo: Vec3, _u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        let Some(ggx) = self.roughness else {
            return Some(BsdfSample::mirrored(sh, wo, self.reflectance(wo.dot(sh.n))));
        };
        let frame = Frame::from_normal(sh.n);
        let o = frame.to_local(wo);
        let (i, m) = ggx.sample_reflection(o, u)?;
        let wi = frame.to_world(i);
        if wi.dot(sh.ng) <= 0.0 {
            return None;
        }
        let r = ggx.reflection(o, i)?;
        // f cos / pdf = F G1(wi): D and the masking towards wo cancel.
        let weight = self.reflectance(o.dot(m)) * ggx.g1(i, m);
        Some(BsdfSample { wi, weight, pdf: r.pdf, is_delta: false, eta: 1.0, transmitted: false })
    }

    fn branches(&self, sh: &Shading, wo: Vec3) -> Branches {
        if self.roughness.is_some() {
            return Branches::default();
        }
        let weight = self.reflectance(wo.dot(sh.n));
        Branches::one(Branch { wi: reflect(wo, sh.n), weight, transmitted: false })
    }

    fn albedo(&self, _sh: &Shading) -> Vec3 {
        self.tint
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::describe::KindDoc;
    use crate::core::material::MaterialKind;
    use crate::core::material::fresnel::fresnel_dielectric;
    use crate::core::material::testing::flat_hit;

    fn doc(toml: &str) -> Result<KindDoc<MaterialKind>, KeyError> {
        let t: toml::Table = toml::from_str(&format!("kind = \"conductor\"\n{toml}")).unwrap();
        let d = KindDoc::from_table(&t, &KeyPath::root(), &[])?;
        d.validate(&KeyPath::root())?;
        Ok(d)
    }

    fn compiled(toml: &str) -> Conductor {
        let d = doc(toml).unwrap();
        struct NoTextures;
        impl TextureSource for NoTextures {
            fn texture(
                &mut self,
                f: &str,
            ) -> Result<std::sync::Arc<super::super::Texture>, String> {
                Err(f.into())
            }
        }
        match (d.kind.description().build.build)(&d.params, &mut NoTextures).unwrap() {
            Material::Conductor(c) => c,
            m => panic!("{m:?}"),
        }
    }

    /// Gold reflects ((n-1)^2 + k^2) / ((n+1)^2 + k^2) head on, per channel (red most), and
    /// the mirror direction; its weight is that reflectance times the tint.
    #[test]
    fn gold_reflects_its_complex_fresnel_per_channel() {
        let gold = compiled("metal = \"gold\"\ncolor = [1.0, 0.5, 1.0]");
        let m = Material::Conductor(gold.clone());
        let wo = Vec3::Y;
        let sh = Shading::new(&flat_hit(), wo, &m);
        let s = m.sample_bsdf(&sh, wo, 0.3, Vec2::splat(0.5)).unwrap();
        assert!(s.is_delta && !s.transmitted && (s.wi - Vec3::Y).length() < 1e-6);
        let head_on = |n: f32, k: f32| ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
        let want =
            Vec3::new(head_on(0.143, 3.983), 0.5 * head_on(0.374, 2.385), head_on(1.442, 1.603));
        assert!((s.weight - want).abs().max_element() < 1e-5, "{:?} vs {want:?}", s.weight);
        assert!(s.weight.x > s.weight.z, "gold is redder than blue");
        let b: Vec<_> = m.branches(&sh, wo).iter().copied().collect();
        assert_eq!(b.len(), 1);
        assert_eq!(b[0].weight, s.weight);
        assert!(m.lobes().has_delta() && !m.lobes().has_non_delta());
    }

    /// Given as eta and k with k = 0, it is a dielectric's reflection at every angle.
    #[test]
    fn eta_and_k_are_read_and_k_zero_is_a_dielectric_reflection() {
        let c = compiled("eta = [1.5, 1.5, 1.5]\nk = [0.0, 0.0, 0.0]");
        for deg in [0.0f32, 30.0, 60.0, 85.0] {
            let cos = deg.to_radians().cos();
            let r = c.reflectance(cos);
            assert!((r.x - fresnel_dielectric(cos, 1.5)).abs() < 1e-5, "{deg}");
        }
    }

    #[test]
    fn bad_combinations_are_refused_by_key() {
        let err = |t: &str| doc(t).unwrap_err();
        assert_eq!(err("").path.to_string(), "eta");
        assert!(err("").message.contains("needs `metal` or both"));
        assert_eq!(err("eta = [1.0, 1.0, 1.0]").path.to_string(), "k");
        let both = err("metal = \"gold\"\neta = [1.0, 1.0, 1.0]");
        assert_eq!(both.path.to_string(), "eta");
        assert!(both.message.contains("not both"));
        assert!(err("metal = \"tin\"").message.contains("unknown metal \"tin\""));
        let rough = err("metal = \"silver\"\nroughness = -0.2");
        assert_eq!(rough.path.to_string(), "roughness");
        assert_eq!(err("metal = \"silver\"\nroughness = nan").path.to_string(), "roughness");
        assert!(err("eta = [0.0, 1.0, 1.0]\nk = [1.0, 1.0, 1.0]").path.to_string() == "eta");
        assert!(err("metal = \"copper\"\nior = 1.5").message.contains("not a key of a conductor"));
        assert!(doc("metal = \"aluminium\"\nroughness = 0.0").is_ok());
        assert!(doc("metal = \"aluminium\"\nroughness = 0.3").is_ok());
    }
}
