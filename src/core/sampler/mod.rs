//! Samplers: where every integrator draws its random numbers, per pixel and sample index,
//! one dimension at a time along a path (after pbrt-v4's `Sampler`). A camera sample starts
//! with `start_pixel_sample`; its first draw may be the position in the pixel
//! (`get_pixel_2d`); then each decision draws what it needs, in path order: a light choice
//! (`get_1d`) and a point on the light (`get_2d`), a BSDF lobe (`get_1d`) and a direction
//! (`get_2d`), a roulette test (`get_1d`). Two samplers: Owen-scrambled Sobol (the default)
//! and independent numbers, chosen by the scene's `render.sampler`.

pub mod independent;
pub mod sobol;
pub mod streams;

pub use independent::IndependentSampler;
pub use sobol::SobolSampler;

use glam::Vec2;

/// Uniform numbers in [0, 1), one decision at a time.
pub trait Sampler {
    fn get_1d(&mut self) -> f32;
    fn get_2d(&mut self) -> Vec2;
}

/// A sampler of camera samples: each (pixel, sample index) is a sample of its own, the same
/// whatever the order or the thread it is drawn in.
pub trait PixelSampler: Sampler {
    /// Starts sample `index` of pixel `pixel` (row-major index in the image).
    fn start_pixel_sample(&mut self, pixel: u64, index: u64);
    /// The sample's position inside its pixel, in [0, 1)^2; the first draw of a sample.
    fn get_pixel_2d(&mut self) -> Vec2;
}

/// Which sampler a scene renders with (`render.sampler`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum SamplerKind {
    /// Owen-scrambled Sobol, every decision stratified (the default).
    #[default]
    Sobol,
    /// Independent uniform numbers (the pixel position still stratified over 4 x 4).
    Independent,
}

impl SamplerKind {
    pub const ALL: [SamplerKind; 2] = [SamplerKind::Sobol, SamplerKind::Independent];
    /// The names in the scene format, in the order of [`SamplerKind::ALL`].
    pub const NAMES: &[&str] = &["sobol", "independent"];

    pub fn name(self) -> &'static str {
        Self::NAMES[self as usize]
    }

    pub fn parse(s: &str) -> Option<SamplerKind> {
        SamplerKind::ALL.into_iter().find(|k| k.name() == s)
    }
}

/// The sampler the integrators are handed: one enum rather than a trait object, so that
/// each draw is a direct call the compiler can inline.
#[derive(Clone, Debug)]
pub enum AnySampler {
    Sobol(SobolSampler),
    Independent(IndependentSampler),
}

impl AnySampler {
    /// A sampler of `kind` over the stream `seed`.
    pub fn new(kind: SamplerKind, seed: u64) -> AnySampler {
        match kind {
            SamplerKind::Sobol => AnySampler::Sobol(SobolSampler::new(seed)),
            SamplerKind::Independent => AnySampler::independent(seed),
        }
    }

    /// The independent sampler over the stream `seed`.
    pub fn independent(seed: u64) -> AnySampler {
        AnySampler::Independent(IndependentSampler::new(seed))
    }
}

impl Sampler for AnySampler {
    #[inline]
    fn get_1d(&mut self) -> f32 {
        match self {
            AnySampler::Sobol(s) => s.get_1d(),
            AnySampler::Independent(s) => s.get_1d(),
        }
    }

    #[inline]
    fn get_2d(&mut self) -> Vec2 {
        match self {
            AnySampler::Sobol(s) => s.get_2d(),
            AnySampler::Independent(s) => s.get_2d(),
        }
    }
}

impl PixelSampler for AnySampler {
    #[inline]
    fn start_pixel_sample(&mut self, pixel: u64, index: u64) {
        match self {
            AnySampler::Sobol(s) => s.start_pixel_sample(pixel, index),
            AnySampler::Independent(s) => s.start_pixel_sample(pixel, index),
        }
    }

    #[inline]
    fn get_pixel_2d(&mut self) -> Vec2 {
        match self {
            AnySampler::Sobol(s) => s.get_pixel_2d(),
            AnySampler::Independent(s) => s.get_pixel_2d(),
        }
    }
}

/// Always one half: the pixel centre, and at a dielectric the more likely of reflection and
/// refraction. For deterministic walks (the photon-density view).
pub struct MostLikely;

impl Sampler for MostLikely {
    fn get_1d(&mut self) -> f32 {
        0.5
    }

    fn get_2d(&mut self) -> Vec2 {
        Vec2::splat(0.5)
    }
}
