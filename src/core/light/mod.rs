//! Light sources: the delta lights a scene lists (point, directional), area lights (every
//! emissive sphere and every emissive mesh triangle) and the environment (`[environment]`, or
//! the render settings' `background` as a constant one), one model a file behind
//! [`LightModel`]. Next-event estimation samples each light where there are a few, else one
//! chosen in proportion to power (`lights.rs`); photons and light sub-paths leave lights
//! chosen by power. The registry below lists every model and the kinds a scene file can
//! name: a new light is its own file and one line here.

pub mod directional;
pub mod environment;
pub mod lights;
pub mod model;
pub mod point;
pub mod scene_sphere;
pub mod sphere;
pub mod triangle;

pub use directional::DirectionalLight;
pub use environment::EnvironmentMap;
pub use lights::{Lights, SAMPLE_EACH_UP_TO};
pub use model::{DeltaIllumination, EmissionPoint, LightModel, emission_ray};
pub use point::PointLight;
pub use sphere::SphereLight;
pub use triangle::TriangleLight;

use crate::core::describe::Params;
use glam::Vec3;

/// What a light's description builds: the light from its parameters.
pub type LightBuild = fn(&Params) -> Light;

/// Lists every light model: those a scene file names (with their descriptions), then the
/// lights the compile finds: on emissive shapes, and the environment. Generates the kind enum of the scene
/// format, the light enum, and the dispatch of [`LightModel`].
macro_rules! lights {
    (
        listed { $($variant:ident($model:ty) => $desc:path),+ $(,)? }
        area { $($area:ident($area_model:ty)),+ $(,)? }
    ) => {
        crate::kinds! {
            /// The kinds of light a scene file lists under `[[lights]]` (area lights are
            /// emissive objects, found by the scene's compile; the environment has a table of
            /// its own).
            pub enum LightKind: LightBuild, "light" { $($variant => $desc),+ }
        }

        /// A light of the compiled scene: one of the models.
        #[derive(Clone, Debug)]
        pub enum Light { $($variant($model),)+ $($area($area_model)),+ }

        impl std::ops::Deref for Light {
            type Target = dyn LightModel;
            /// The light's model, whichever it is: every method of [`LightModel`] on a
            /// [`Light`].
            #[inline]
            fn deref(&self) -> &(dyn LightModel + 'static) {
                match self { $(Light::$variant(l) => l,)+ $(Light::$area(l) => l),+ }
            }
        }

        impl std::ops::DerefMut for Light {
            #[inline]
            fn deref_mut(&mut self) -> &mut (dyn LightModel + 'static) {
                match self { $(Light::$variant(l) => l,)+ $(Light::$area(l) => l),+ }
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
        Environment(EnvironmentMap),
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
