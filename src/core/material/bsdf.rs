//! What every material model gives the integrators: the shading frame a BSDF works in, a
//! sampled direction, the lobes a BSDF has (from which each integrator decides where it
//! stores photons, merges or stops a walk), the deterministic branches of its delta lobes
//! (for Whitted's recursion), and the [`Model`] trait each material file implements.

use super::Material;
use glam::{Vec2, Vec3};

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
    pub fn new(hit: &crate::core::geometry::SurfaceHit, wo: Vec3, material: &Material) -> Shading {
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

/// The lobes of a BSDF, as pbrt's BxDFFlags: a set of four.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Lobes(u8);

impl Lobes {
    pub const NONE: Lobes = Lobes(0);
    pub const DELTA_REFLECTION: Lobes = Lobes(1);
    pub const DELTA_TRANSMISSION: Lobes = Lobes(2);
    pub const GLOSSY: Lobes = Lobes(4);
    pub const DIFFUSE: Lobes = Lobes(8);

    #[inline]
    pub const fn with(self, other: Lobes) -> Lobes {
        Lobes(self.0 | other.0)
    }

    #[inline]
    pub fn contains(self, other: Lobes) -> bool {
        self.0 & other.0 == other.0 && other.0 != 0
    }

    /// Some lobe is a delta distribution (perfect reflection or refraction).
    #[inline]
    pub fn has_delta(self) -> bool {
        self.0 & (Self::DELTA_REFLECTION.0 | Self::DELTA_TRANSMISSION.0) != 0
    }

    /// Some lobe spreads light over directions (glossy or diffuse): light sampling and
    /// density estimation see it.
    #[inline]
    pub fn has_non_delta(self) -> bool {
        self.0 & (Self::GLOSSY.0 | Self::DIFFUSE.0) != 0
    }

    /// No lobe: the surface reflects nothing (a pure emitter).
    #[inline]
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
}

impl BsdfSample {
    /// A perfect reflection of `wo` about the shading normal, with `weight`.
    #[inline]
    pub fn mirrored(sh: &Shading, wo: Vec3, weight: Vec3) -> BsdfSample {
        let wi = super::fresnel::reflect(wo, sh.n);
        BsdfSample { wi, weight, pdf: 1.0, is_delta: true, eta: 1.0, transmitted: false }
    }
}

/// One deterministic continuation of a delta lobe: its direction, weight and side.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Branch {
    pub wi: Vec3,
    pub weight: Vec3,
    pub transmitted: bool,
}

/// The branches of a material's delta lobes (at most reflection and refraction).
#[derive(Clone, Copy, Debug, Default)]
pub struct Branches {
    items: [Option<Branch>; 2],
}

impl Branches {
    pub fn one(b: Branch) -> Branches {
        Branches { items: [Some(b), None] }
    }

    pub fn push(&mut self, b: Branch) {
        if let Some(slot) = self.items.iter_mut().find(|s| s.is_none()) {
            *slot = Some(b);
        }
    }

    pub fn iter(&self) -> impl Iterator<Item = &Branch> {
        self.items.iter().flatten()
    }
}

/// A material model: what a material file implements. Every method but `lobes` and
/// `sample` has the default of a model without that part.
pub trait Model {
    fn lobes(&self) -> Lobes;

    /// The diffuse colour at `uv` (zero for a model with no diffuse part).
    fn diffuse_colour(&self, _uv: Vec2) -> Vec3 {
        Vec3::ZERO
    }

    fn is_textured(&self) -> bool {
        false
    }

    /// The radiance the surface emits to its outside, for an emitter.
    fn emission(&self) -> Option<Vec3> {
        None
    }

    /// The BSDF value of a purely Lambertian model (the same for every pair of directions
    /// in the upper hemisphere), or None.
    fn lambertian(&self, _sh: &Shading) -> Option<Vec3> {
        None
    }

    /// BSDF value (no cosine) and the pdf `sample` gives `wi`, for `wi` above the surface
    /// (`cos` = wi . n > 0); zero for delta lobes.
    fn eval(&self, _sh: &Shading, _wo: Vec3, _wi: Vec3, _cos: f32) -> (Vec3, f32) {
        (Vec3::ZERO, 0.0)
    }

    /// Samples an incident direction for outgoing `wo`; None when the path ends here.
    fn sample(&self, sh: &Shading, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample>;

    /// The delta lobes' continuations, each with its whole weight (Whitted's split).
    fn branches(&self, _sh: &Shading, _wo: Vec3) -> Branches {
        Branches::default()
    }

    /// The largest share of light the surface passes on (for Russian roulette).
    fn albedo(&self, sh: &Shading) -> Vec3;

    /// Light passes it unchanged (glass of IOR 1): the scene leaves it out.
    fn is_invisible(&self) -> bool {
        false
    }
}

/// The model's BSDF value and pdf for `wi`, zero below the surface (by either normal).
#[inline]
pub fn eval_above<M: Model + ?Sized>(m: &M, sh: &Shading, wo: Vec3, wi: Vec3) -> (Vec3, f32) {
    if wi.dot(sh.ng) <= 0.0 || wi.dot(sh.n) <= 0.0 {
        return (Vec3::ZERO, 0.0);
    }
    m.eval(sh, wo, wi, wi.dot(sh.n))
}

/// The sample of a non-delta lobe in direction `wi`, weighted by the whole BSDF's value and
/// pdf there; None below the surface.
#[inline]
pub fn non_delta_sample<M: Model + ?Sized>(
    m: &M,
    sh: &Shading,
    wo: Vec3,
    wi: Vec3,
) -> Option<BsdfSample> {
    let (f, pdf) = eval_above(m, sh, wo, wi);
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

/// What the material files' tests share: a flat hit and the directional albedo two ways.
#[cfg(test)]
pub mod testing {
    use super::*;
    use crate::core::geometry::{PrimRef, SurfaceHit};
    use crate::core::math::Pcg32;

    pub fn flat_hit() -> SurfaceHit {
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
    /// albedo obtained by integrating f cos with uniform hemisphere samples. Each sample's
    /// pdf must be the one `eval_bsdf` gives its direction.
    pub fn albedo_two_ways(m: &Material, wo: Vec3) -> (f32, f32) {
        let sh = Shading::new(&flat_hit(), wo, m);
        let mut r = Pcg32::new(11, 3);
        let n = 400_000;
        let (mut a, mut b) = (0.0f64, 0.0f64);
        for _ in 0..n {
            if let Some(s) = m.sample_bsdf(&sh, wo, r.next_f32(), r.next_2d()) {
                a += s.weight.x as f64;
                let (_, pdf) = m.eval_bsdf(&sh, wo, s.wi);
                assert!((s.pdf - pdf).abs() <= 1e-3 * pdf.max(1.0), "{} vs {}", s.pdf, pdf);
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
}
