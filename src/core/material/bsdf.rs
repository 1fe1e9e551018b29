//! What every material model gives the integrators: the shading frame a BSDF works in, a
//! sampled direction, the lobes a BSDF has (from which each integrator decides where it
//! stores photons, merges or stops a walk), the deterministic branches of its delta lobes
//! (for Whitted's recursion), and the [`Model`] trait each material file implements.

use super::Material;
use super::texture_filter::Footprint;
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
    /// The frame at `hit` of `material` (the hit's own) seen from `wo`, its texture read at
    /// the point.
    pub fn new(hit: &crate::core::geometry::SurfaceHit, wo: Vec3, material: &Material) -> Shading {
        Shading::filtered(hit, wo, material, None)
    }

    /// The frame at `hit` seen from `wo`, its texture filtered over `footprint` if given (a
    /// camera path's hit).
    pub fn filtered(
        hit: &crate::core::geometry::SurfaceHit,
        wo: Vec3,
        material: &Material,
        footprint: Option<&Footprint>,
    ) -> Shading {
        let outside = hit.n.dot(wo) > 0.0;
        let s = if outside { 1.0 } else { -1.0 };
        Shading {
            n: hit.ns * s,
            ng: hit.n * s,
            n_outward: hit.ns,
            outside,
            uv: hit.uv,
            kd: material.diffuse_colour(hit.uv, footprint),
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

/// The lobes of a BSDF, as pbrt's BxDFFlags: a set of five.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Lobes(u8);

impl Lobes {
    pub const NONE: Lobes = Lobes(0);
    pub const DELTA_REFLECTION: Lobes = Lobes(1);
    pub const DELTA_TRANSMISSION: Lobes = Lobes(2);
    /// Glossy reflection (Phong, rough metal, a rough coat or rough glass's reflection).
    pub const GLOSSY: Lobes = Lobes(4);
    pub const DIFFUSE: Lobes = Lobes(8);
    /// Glossy transmission (rough glass): `eval_bsdf` sees directions through the surface.
    pub const GLOSSY_TRANSMISSION: Lobes = Lobes(16);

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
        self.0 & (Self::GLOSSY.0 | Self::DIFFUSE.0 | Self::GLOSSY_TRANSMISSION.0) != 0
    }

    /// Some lobe is glossy, reflected or transmitted.
    #[inline]
    pub fn has_glossy(self) -> bool {
        self.0 & (Self::GLOSSY.0 | Self::GLOSSY_TRANSMISSION.0) != 0
    }

    /// A diffuse lobe: where the photon mapper and SPPM store photons and end camera
    /// walks (docs/rendering.md, "Glossy surfaces").
    #[inline]
    pub fn has_diffuse(self) -> bool {
        self.0 & Self::DIFFUSE.0 != 0
    }

    /// Light through it can make a caustic: a delta lobe, or a glossy one with no diffuse
    /// lobe beside it (which would store the photon and end the caustic). The photon
    /// integrators aim caustic photons at such surfaces (the photon mapper also at a glossy
    /// lobe over a diffuse one, whose highlights of the lights it maps as caustics).
    #[inline]
    pub fn makes_caustics(self) -> bool {
        self.has_delta() || (self.has_glossy() && !self.has_diffuse())
    }

    /// A glossy lobe beside a diffuse one (Phong, rough plastic).
    #[inline]
    pub fn has_glossy_over_diffuse(self) -> bool {
        self.has_glossy() && self.has_diffuse()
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

/// Which quantity a path carries, as pbrt's TransportMode: radiance from the camera, or
/// importance (photons' flux) from the lights. Only refraction tells them apart: radiance is
/// compressed by the square of the relative index crossed, flux is not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transport {
    Radiance,
    Importance,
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

    /// The diffuse colour at `uv`, filtered over `footprint` if given (zero for a model with
    /// no diffuse part).
    fn diffuse_colour(&self, _uv: Vec2, _footprint: Option<&Footprint>) -> Vec3 {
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

    /// The part of `eval`'s value (same directions, `wi` above the surface) that a glossy
    /// lobe lying over a diffuse one gives (Phong's highlight, a rough plastic's coat): the
    /// f_S of Jensen's split f = f_S + f_D, whose light from the lights the photon mapper
    /// reads from its caustic map. Zero for a model without such a lobe.
    fn glossy_over_diffuse(&self, _sh: &Shading, _wo: Vec3, _wi: Vec3) -> Vec3 {
        Vec3::ZERO
    }

    /// Samples an incident direction for outgoing `wo`; None when the path ends here.
    fn sample(&self, sh: &Shading, wo: Vec3, u_lobe: f32, u: Vec2) -> Option<BsdfSample>;

    /// BSDF value (no cosine) and the pdf `sample` gives `wi`, for `wi` on the other side of
    /// the surface from `wo` (either side may be `wo`'s): zero for a model that does not
    /// transmit through a glossy lobe.
    fn eval_through(&self, _sh: &Shading, _wo: Vec3, _wi: Vec3, _mode: Transport) -> (Vec3, f32) {
        (Vec3::ZERO, 0.0)
    }

    /// The probability that `sample` picks a delta lobe for `wo`: 1 for a model of delta
    /// lobes only, 0 for one with none; a model with both (smooth plastic) says.
    fn delta_probability(&self, _sh: &Shading, _wo: Vec3) -> f32 {
        let lobes = self.lobes();
        if lobes.has_non_delta() { 0.0 } else { f32::from(u8::from(lobes.has_delta())) }
    }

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

/// The model's BSDF value and pdf for any pair of directions: reflection where both are on
/// the side of `sh` (as [`eval_above`]), glossy transmission where the geometric normal
/// puts them on opposite sides, zero where both are behind.
#[inline]
pub fn eval_sided<M: Model + ?Sized>(
    m: &M,
    sh: &Shading,
    wo: Vec3,
    wi: Vec3,
    mode: Transport,
) -> (Vec3, f32) {
    let (o, i) = (wo.dot(sh.ng) > 0.0, wi.dot(sh.ng) > 0.0);
    if o != i {
        if m.lobes().contains(Lobes::GLOSSY_TRANSMISSION) {
            return m.eval_through(sh, wo, wi, mode);
        }
        // A reflecting model asked in reverse across the surface: nothing there.
        if !o {
            return (Vec3::ZERO, 0.0);
        }
    }
    eval_above(m, sh, wo, wi)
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
