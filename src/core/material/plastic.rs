//! Plastic: a diffuse base under a dielectric coat, as Mitsuba 3's `plastic` (smooth coat,
//! a delta reflection) and `roughplastic` (GGX coat), their non-linear option off. Light the
//! coat lets in reaches the base through its Fresnel transmittance, twice, compressed by
//! 1 / eta^2, and the internal reflections back to the base are summed as the linear model
//! does: `kd / (1 - F_internal)`.

use super::bsdf::{Branch, Branches, Lobes, Model, Shading, non_delta_sample};
use super::color_source::{TEXTURE_FILTER, check_texture_filter};
use super::fresnel::{fresnel_dielectric, reflect};
use super::microfacet::Ggx;
use super::texture_filter::Footprint;
use super::{BsdfSample, BuildError, ColorSource, Material, MaterialBuild, TextureSource};
use crate::core::describe::{Description, Params, Range, Spec};
use crate::core::math::Frame;
use crate::core::math::sampling::{cosine_hemisphere, cosine_hemisphere_pdf};
use glam::{Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

pub static DESCRIPTION: Description<MaterialBuild> = Description::new(
    "plastic",
    "A diffuse base under a smooth or GGX-rough dielectric coat (Mitsuba 3's plastic).",
    &[
        Spec::color("color", "Colour", [0.5; 3]).doc("the base's diffuse albedo"),
        Spec::float("ior", "IOR", 1.5, Range::Positive)
            .slider(1.0, 3.0, 0.005)
            .doc("index of refraction of the coat"),
        Spec::float("roughness", "Roughness", 0.0, Range::NonNegative)
            .slider(0.0, 1.0, 0.005)
            .doc("the coat's GGX alpha; 0 = a smooth coat"),
        Spec::file("texture", "Texture").doc("JPEG or PNG for the base's albedo"),
        TEXTURE_FILTER,
    ],
    MaterialBuild { build, emits: false },
)
.checked(check_texture_filter);

fn build(p: &Params, textures: &mut dyn TextureSource) -> Result<Material, BuildError> {
    let base = ColorSource::from_params(p, "color", "texture", textures)?;
    Ok(Material::Plastic(Plastic::new(base, p.f32("ior"), Ggx::of_roughness(p.f32("roughness")))))
}

/// Cosines at which the rough coat's transmittance is tabulated (Mitsuba's 64).
const TABLE: usize = 64;

/// The rough coat's directional transmittance, tabulated over the cosine, and its internal
/// reflectance for light diffused from the base.
#[derive(Clone, Debug)]
struct Coat {
    ggx: Ggx,
    transmittance: [f32; TABLE],
    internal_reflectance: f32,
}

/// The fraction of light arriving from `w` (local, above) that a GGX interface of relative
/// index `eta` reflects: F (w . m) G1(reflected, m) over the normals visible from `w`, by the
/// midpoint rule in the visible normals' sample space (which takes D out of the integrand).
fn rough_reflectance(ggx: &Ggx, w: Vec3, eta: f32) -> f32 {
    const N: usize = 48;
    let mut sum = 0.0f64;
    for a in 0..N {
        for b in 0..N {
            let u = Vec2::new((a as f32 + 0.5) / N as f32, (b as f32 + 0.5) / N as f32);
            let m = ggx.sample_visible(w, u);
            let wi = reflect(w, m);
            if wi.z > 0.0 {
                sum += f64::from(fresnel_dielectric(w.dot(m), eta) * ggx.g1(wi, m));
            }
        }
    }
    (sum / (N * N) as f64) as f32
}

impl Coat {
    fn new(ggx: Ggx, eta: f32) -> Coat {
        // Mitsuba's grid and its mean for the internal reflectance, so that images compare.
        let w = |i: usize| {
            let mu = (i as f32 / (TABLE - 1) as f32).max(1e-6);
            Vec3::new((1.0 - mu * mu).sqrt(), 0.0, mu)
        };
        let mut transmittance = [0.0; TABLE];
        let mut internal = 0.0;
        for (i, t) in transmittance.iter_mut().enumerate() {
            *t = 1.0 - rough_reflectance(&ggx, w(i), eta);
            internal += rough_reflectance(&ggx, w(i), 1.0 / eta) * w(i).z;
        }
        Coat { ggx, transmittance, internal_reflectance: 2.0 * internal / TABLE as f32 }
    }

    /// The transmittance at `cos`, linearly interpolated.
    fn transmittance_at(&self, cos: f32) -> f32 {
        let x = cos.clamp(0.0, 1.0) * (TABLE - 1) as f32;
        let i = (x as usize).min(TABLE - 2);
        let w = x - i as f32;
        self.transmittance[i] * (1.0 - w) + self.transmittance[i + 1] * w
    }
}

/// A diffuse base of albedo `base` under a coat of index `eta`, smooth or rough.
#[derive(Clone, Debug)]
pub struct Plastic {
    pub base: ColorSource,
    pub eta: f32,
    /// The rough coat, boxed: its table would make every material as large.
    coat: Option<Box<Coat>>,
    /// The share of samples steered to the coat before Fresnel: 1 / (mean albedo + 1).
    specular_weight: f32,
    /// The smooth coat's diffuse Fresnel reflectance from inside.
    fdr_internal: f32,
}

/// The diffuse Fresnel reflectance of a smooth interface of relative index `eta`: Mitsuba
/// 3's fits (Egan and Hilgeman 1973 below 1, d'Eon and Irving 2011 above).
pub fn fresnel_diffuse_reflectance(eta: f32) -> f32 {
    if eta < 1.0 {
        -1.4399 * eta * eta + 0.7099 * eta + 0.6681 + 0.0636 / eta
    } else {
        let x = 1.0 / eta;
        0.919317 + x * (-3.4793 + x * (6.75335 + x * (-7.80989 + x * (4.98554 - 1.36881 * x))))
    }
}

impl Plastic {
    pub fn new(base: ColorSource, eta: f32, roughness: Option<Ggx>) -> Plastic {
        let mean = base.average().dot(Vec3::ONE) / 3.0;
        Plastic {
            base,
            eta,
            coat: roughness.map(|ggx| Box::new(Coat::new(ggx, eta))),
            specular_weight: 1.0 / (mean + 1.0),
            fdr_internal: fresnel_diffuse_reflectance(1.0 / eta),
        }
    }

    /// How much of the light from `cos` the coat lets through.
    fn coat_transmittance(&self, cos: f32) -> f32 {
        match &self.coat {
            Some(c) => c.transmittance_at(cos),
            None => 1.0 - fresnel_dielectric(cos, self.eta),
        }
    }

    /// The probability of sampling the coat for a viewer whose light the coat lets
    /// through by `t` (its transmittance at the viewer's angle).
    fn coat_probability(&self, t: f32) -> f32 {
        let s = (1.0 - t) * self.specular_weight;
        let d = t * (1.0 - self.specular_weight);
        if s + d > 0.0 { s / (s + d) } else { 0.0 }
    }

    /// The rough coat's reflection from `wi` towards `wo`: its BSDF value (one for every
    /// channel) and its sampling density; None for a smooth coat or where it sends nothing.
    fn coat_reflection(&self, sh: &Shading, wo: Vec3, wi: Vec3) -> Option<(f32, f32)> {
        let coat = self.coat.as_ref()?;
        let frame = Frame::from_normal(sh.n);
        let o = frame.to_local(wo);
        let r = coat.ggx.reflection(o, frame.to_local(wi))?;
        Some((fresnel_dielectric(o.dot(r.h), self.eta) * r.value, r.pdf))
    }

    /// The base's BSDF seen through the coat, towards a viewer whose transmittance is `t_o`,
    /// from `cos_i`.
    fn base(&self, kd: Vec3, t_o: f32, cos_i: f32) -> Vec3 {
        let internal = match &self.coat {
            Some(c) => c.internal_reflectance,
            None => self.fdr_internal,
        };
        let through = t_o * self.coat_transmittance(cos_i);
        kd / (1.0 - internal) * (through / (self.eta * self.eta) * FRAC_1_PI)
    }
}

impl Model for Plastic {
    fn lobes(&self) -> Lobes {
        let coat = if self.coat.is_some() { Lobes::GLOSSY } else { Lobes::DELTA_REFLECTION };
        coat.with(Lobes::DIFFUSE)
    }

    fn diffuse_colour(&self, uv: Vec2, footprint: Option<&Footprint>) -> Vec3 {
        self.base.eval(uv, footprint)
    }

    fn is_textured(&self) -> bool {
        self.base.is_textured()
    }

    fn eval(&self, sh: &Shading, wo: Vec3, wi: Vec3, cos_i: f32) -> (Vec3, f32) {
        let cos_o = wo.dot(sh.n);
        if cos_o <= 0.0 {
            return (Vec3::ZERO, 0.0);
        }
        let t_o = self.coat_transmittance(cos_o);
        let p_coat = self.coat_probability(t_o);
        let mut f = self.base(sh.kd, t_o, cos_i);
        let mut pdf = (1.0 - p_coat) * cosine_hemisphere_pdf(cos_i);
        if let Some((value, coat_pdf)) = self.coat_reflection(sh, wo, wi) {
            f += Vec3::splat(value);
            pdf += p_coat * coat_pdf;
        }
        (f, pdf)
    }

    fn glossy_over_diffuse(&self, sh: &Shading, wo: Vec3, wi: Vec3) -> Vec3 {
        self.coat_reflection(sh, wo, wi).map_or(Vec3::ZERO, |(value, _)| Vec3::splat(value))
    }

    fn sample(&self, sh: &Shading, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample> {
        let cos_o = wo.dot(sh.n);
        if cos_o <= 0.0 {
            return None;
        }
        let p_coat = self.coat_probability(self.coat_transmittance(cos_o));
        if u_lobe >= p_coat {
            let wi = Frame::from_normal(sh.n).to_world(cosine_hemisphere(u));
            return non_delta_sample(self, sh, wo, wi);
        }
        let Some(coat) = &self.coat else {
            let fresnel = fresnel_dielectric(cos_o, self.eta);
            let mut s = BsdfSample::mirrored(sh, wo, Vec3::splat(fresnel / p_coat));
            s.pdf = p_coat;
            return Some(s);
        };
        let frame = Frame::from_normal(sh.n);
        let (i, _) = coat.ggx.sample_reflection(frame.to_local(wo), u)?;
        non_delta_sample(self, sh, wo, frame.to_world(i))
    }

    fn delta_probability(&self, sh: &Shading, wo: Vec3) -> f32 {
        if self.coat.is_some() {
            0.0
        } else {
            self.coat_probability(self.coat_transmittance(wo.dot(sh.n).max(0.0)))
        }
    }

    fn branches(&self, sh: &Shading, wo: Vec3) -> Branches {
        if self.coat.is_some() {
            return Branches::default();
        }
        let weight = Vec3::splat(fresnel_dielectric(wo.dot(sh.n), self.eta));
        Branches::one(Branch { wi: reflect(wo, sh.n), weight, transmitted: false })
    }

    /// What it passes on head on: the coat's reflectance there and the base's albedo
    /// through the rest (the colour ambient occlusion shows, the continuation VCM uses).
    fn albedo(&self, sh: &Shading) -> Vec3 {
        let f0 = fresnel_dielectric(1.0, self.eta);
        (sh.kd * (1.0 - f0) + Vec3::splat(f0)).min(Vec3::ONE)
    }
}
