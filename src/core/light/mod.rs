//! Light sources: the delta lights a scene lists (point, directional) and area lights (every
//! emissive sphere and every emissive mesh triangle), one model a file behind
//! [`LightModel`]. Next-event estimation samples each light where there are a few, else one
//! chosen in proportion to power (`lights.rs`); photons and light sub-paths leave lights
//! chosen by power. The registry below lists every model and the kinds a scene file can
//! name: a new light is its own file and one line here.

pub mod directional;
pub mod lights;
pub mod model;
pub mod point;
pub mod sphere;
pub mod triangle;

pub use directional::DirectionalLight;
pub use lights::{Lights, SAMPLE_EACH_UP_TO};
pub use model::{DeltaIllumination, EmissionPoint, LightModel, emission_ray};
pub use point::PointLight;
pub use sphere::SphereLight;
pub use triangle::TriangleLight;

use crate::core::describe::Params;
use crate::core::geometry::Aabb;
use crate::core::sampler::Sampler;
use glam::{Vec2, Vec3};

/// What a light's description builds: the light from its parameters.
pub type LightBuild = fn(&Params) -> Light;

/// Lists every light model: those a scene file names (with their descriptions), then the
/// area lights the compile finds on emissive shapes. Generates the kind enum of the scene
/// format, the light enum, and the dispatch of [`LightModel`].
macro_rules! lights {
    (
        listed { $($variant:ident($model:ty) => $desc:path),+ $(,)? }
        area { $($area:ident($area_model:ty)),+ $(,)? }
    ) => {
        crate::kinds! {
            /// The kinds of light a scene file lists under `[[lights]]` (area lights are
            /// emissive objects, found by the scene's compile).
            pub enum LightKind: LightBuild, "light" { $($variant => $desc),+ }
        }

        /// A light of the compiled scene: one of the models.
        #[derive(Clone, Debug)]
        pub enum Light { $($variant($model),)+ $($area($area_model)),+ }

        impl Light {
            /// Emitted power (luminance of W), the weight for choosing this light.
            #[inline]
            pub fn power(&self) -> f32 {
                match self {
                    $(Light::$variant(l) => l.power(),)+
                    $(Light::$area(l) => l.power()),+
                }
            }

            /// A delta light: it cannot be hit, only sampled.
            #[inline]
            pub fn is_delta(&self) -> bool {
                match self {
                    $(Light::$variant(l) => l.is_delta(),)+
                    $(Light::$area(l) => l.is_delta()),+
                }
            }

            /// The light lies at a finite distance.
            #[inline]
            pub fn is_finite(&self) -> bool {
                match self {
                    $(Light::$variant(l) => l.is_finite(),)+
                    $(Light::$area(l) => l.is_finite()),+
                }
            }

            /// Sizes a distant light to the bounds of what it shines on.
            #[inline]
            pub fn cover(&mut self, bounds: Aabb) {
                match self {
                    $(Light::$variant(l) => l.cover(bounds),)+
                    $(Light::$area(l) => l.cover(bounds)),+
                }
            }

            /// Next-event estimation's sample from `p` (the point's pdf, no choice of the light).
            #[inline]
            pub fn sample(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
                match self {
                    $(Light::$variant(l) => l.sample(p, u),)+
                    $(Light::$area(l) => l.sample(p, u)),+
                }
            }

            /// Solid-angle density of `sample` picking `point` (normal `n`) from `p`.
            #[inline]
            pub fn pdf(&self, p: Vec3, point: Vec3, n: Vec3) -> f32 {
                match self {
                    $(Light::$variant(l) => l.pdf(p, point, n),)+
                    $(Light::$area(l) => l.pdf(p, point, n)),+
                }
            }

            /// A delta light's light at `p`.
            #[inline]
            pub fn delta_illumination(&self, p: Vec3) -> Option<DeltaIllumination> {
                match self {
                    $(Light::$variant(l) => l.delta_illumination(p),)+
                    $(Light::$area(l) => l.delta_illumination(p)),+
                }
            }

            /// A point where emission starts.
            #[inline]
            pub fn emission_point(&self, rng: &mut impl Sampler) -> EmissionPoint {
                match self {
                    $(Light::$variant(l) => l.emission_point(rng),)+
                    $(Light::$area(l) => l.emission_point(rng)),+
                }
            }

            /// A direction emission leaves by, with its cosine to the normal.
            #[inline]
            pub fn emission_direction(&self, n: Vec3, u: Vec2) -> (Vec3, f32) {
                match self {
                    $(Light::$variant(l) => l.emission_direction(n, u),)+
                    $(Light::$area(l) => l.emission_direction(n, u)),+
                }
            }

            /// A photon's flux by the light's own distribution.
            #[inline]
            pub fn photon_flux(&self, inv_pdf_area: f32) -> Vec3 {
                match self {
                    $(Light::$variant(l) => l.photon_flux(inv_pdf_area),)+
                    $(Light::$area(l) => l.photon_flux(inv_pdf_area)),+
                }
            }

            /// Whether caustic photons can be aimed.
            #[inline]
            pub fn aimable(&self) -> bool {
                match self {
                    $(Light::$variant(l) => l.aimable(),)+
                    $(Light::$area(l) => l.aimable()),+
                }
            }

            /// An aimed photon's flux.
            #[inline]
            pub fn aimed_flux(&self, n: Vec3, w: Vec3, inv_pdf_area: f32, pdf: f32) -> Option<Vec3> {
                match self {
                    $(Light::$variant(l) => l.aimed_flux(n, w, inv_pdf_area, pdf),)+
                    $(Light::$area(l) => l.aimed_flux(n, w, inv_pdf_area, pdf)),+
                }
            }

            /// VCM's emitted radiance and emission density.
            #[inline]
            pub fn vcm_emission(&self, cos: f32, choice: f32, inv_pdf_area: f32) -> (Vec3, f32) {
                match self {
                    $(Light::$variant(l) => l.vcm_emission(cos, choice, inv_pdf_area),)+
                    $(Light::$area(l) => l.vcm_emission(cos, choice, inv_pdf_area)),+
                }
            }

            /// VCM's emission density at `cos`.
            #[inline]
            pub fn emission_pdf(&self, choice: f32, cos: f32) -> f32 {
                match self {
                    $(Light::$variant(l) => l.emission_pdf(choice, cos),)+
                    $(Light::$area(l) => l.emission_pdf(choice, cos)),+
                }
            }

            /// VCM's view of a next-event sample.
            #[inline]
            pub fn vcm_illumination(&self, ls: &LightSample, d2: f32) -> (Vec3, f32, f32) {
                match self {
                    $(Light::$variant(l) => l.vcm_illumination(ls, d2),)+
                    $(Light::$area(l) => l.vcm_illumination(ls, d2)),+
                }
            }
        }
    };
}

lights! {
    listed {
        Point(PointLight) => point::DESCRIPTION,
        Directional(DirectionalLight) => directional::DESCRIPTION,
    }
    area {
        Sphere(SphereLight),
        Triangle(TriangleLight),
    }
}

/// A light sample seen from a shading point.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// Unit direction from the shading point to the light.
    pub wi: Vec3,
    /// The point on the light (for the shadow ray).
    pub point: Vec3,
    /// Radiance arriving along `wi` (for a point light: intensity / distance^2, so that
    /// `contribution = f cos radiance / pdf` holds for every kind).
    pub radiance: Vec3,
    /// Solid-angle density of choosing this direction, including the choice of the light;
    /// for a point light just the choice probability.
    pub pdf: f32,
    /// Point lights cannot be hit by BSDF sampling, so they take no MIS weight.
    pub is_delta: bool,
    /// Index of the light in [`Lights::lights`].
    pub light: u32,
}
