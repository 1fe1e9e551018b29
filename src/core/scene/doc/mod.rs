//! `SceneDoc`: the typed scene description that files hold and panels edit. Its conversion
//! from and to the file schema is in `convert.rs`, the checks that make it renderable in
//! `validate.rs`, and the bounds those checks enforce in [`limits`].

mod convert;
pub mod limits;
mod validate;

pub use super::kernel::Kernel;
pub use crate::core::sampler::SamplerKind;
pub use limits::{MAX_DEPTH_LIMIT, MAX_IMAGE_SIDE, MAX_PHOTONS, PHOTON_BYTES};

use crate::core::geometry::quadric::QuadricCoefficients;
use glam::{DAffine3, DQuat, DVec3};
use std::collections::BTreeMap;

#[derive(Clone, Debug, PartialEq)]
pub struct SceneDoc {
    pub camera: CameraDoc,
    pub render: RenderSettings,
    pub materials: BTreeMap<String, MaterialDoc>,
    pub lights: Vec<LightDoc>,
    pub objects: Vec<ObjectDoc>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct CameraDoc {
    pub position: [f32; 3],
    pub look_at: [f32; 3],
    pub up: [f32; 3],
    /// Vertical field of view, degrees.
    pub fov_y: f32,
    pub width: u32,
    pub height: u32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum IntegratorKind {
    Whitted,
    Photon,
    Sppm,
    Path,
    Vcm,
}

impl IntegratorKind {
    pub const ALL: [IntegratorKind; 5] = [
        IntegratorKind::Whitted,
        IntegratorKind::Photon,
        IntegratorKind::Sppm,
        IntegratorKind::Path,
        IntegratorKind::Vcm,
    ];

    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Whitted => "whitted",
            IntegratorKind::Photon => "photon",
            IntegratorKind::Sppm => "sppm",
            IntegratorKind::Path => "path",
            IntegratorKind::Vcm => "vcm",
        }
    }

    pub fn parse(s: &str) -> Option<IntegratorKind> {
        IntegratorKind::ALL.into_iter().find(|k| k.name() == s)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    pub integrator: IntegratorKind,
    /// Longest light path, in bounces.
    pub max_depth: u32,
    /// Samples per pixel (the progressive target).
    pub samples: u32,
    pub aa_threshold: f32,
    pub photons: u64,
    pub caustic_photons: u64,
    pub k_nearest: u32,
    pub max_radius: f32,
    pub background: [f32; 3],
    pub seed: u64,
    /// Photon density kernel (an added key): "gaussian" (default), "cone" or "uniform".
    pub kernel: Kernel,
    /// Final-gather rays per indirect estimate (an added key; 0 = read the global map
    /// directly).
    pub final_gather: u32,
    /// Use shadow photons to skip shadow rays where all nearby marks agree (an added key).
    pub shadow_photons: bool,
    /// Initial SPPM gather radius in metres (an added key); 0 picks twice the pixel
    /// footprint at each pixel's visible point.
    pub sppm_radius: f32,
    /// Where camera paths draw their numbers (an added key): "sobol" (default) or
    /// "independent".
    pub sampler: SamplerKind,
    /// Initial merging radius of vertex connection and merging in metres (an added key); 0
    /// picks the pixel footprint at the camera's median first-hit distance.
    pub vcm_radius: f32,
    /// How fast VCM's merging radius shrinks (an added key): r_i = r_1 / i^((1 - alpha) / 2)
    /// at iteration i, alpha in (0, 1]; default 0.75 (SmallVCM's).
    pub vcm_alpha: f32,
    /// Light sub-paths per VCM iteration (an added key); 0 (default) traces one per pixel.
    pub light_paths: u64,
    /// Which of VCM's strategies run (an added key): all (default), connect (bidirectional
    /// path tracing) or merge (merging, with light seen along purely specular paths).
    pub vcm_strategies: VcmStrategies,
}

/// The strategies vertex connection and merging combines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum VcmStrategies {
    /// Connections (bidirectional) and merging, weighted by multiple importance.
    #[default]
    All,
    /// Connections only: a bidirectional path tracer.
    Connect,
    /// Merging only (with emission reached along purely specular camera paths).
    Merge,
}

impl VcmStrategies {
    pub const ALL: [VcmStrategies; 3] =
        [VcmStrategies::All, VcmStrategies::Connect, VcmStrategies::Merge];

    pub fn name(self) -> &'static str {
        match self {
            VcmStrategies::All => "all",
            VcmStrategies::Connect => "connect",
            VcmStrategies::Merge => "merge",
        }
    }

    pub fn parse(s: &str) -> Option<VcmStrategies> {
        VcmStrategies::ALL.into_iter().find(|k| k.name() == s)
    }
}

impl Default for RenderSettings {
    fn default() -> Self {
        RenderSettings {
            integrator: IntegratorKind::Photon,
            max_depth: 10,
            samples: 16,
            aa_threshold: 0.5,
            photons: 200_000,
            caustic_photons: 1_000_000,
            k_nearest: 64,
            max_radius: 0.1,
            background: [0.0; 3],
            seed: 1,
            kernel: Kernel::Gaussian,
            final_gather: 1,
            shadow_photons: false,
            sppm_radius: 0.0,
            sampler: SamplerKind::Sobol,
            vcm_radius: 0.0,
            vcm_alpha: 0.75,
            light_paths: 0,
            vcm_strategies: VcmStrategies::All,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum MaterialDoc {
    Diffuse {
        color: [f32; 3],
        texture: Option<String>,
    },
    Phong {
        color: [f32; 3],
        specular: [f32; 3],
        shininess: f32,
        texture: Option<String>,
    },
    Mirror {
        color: [f32; 3],
    },
    Dielectric {
        ior: f32,
        color: [f32; 3],
    },
    Emissive {
        radiance: [f32; 3],
        /// Diffuse reflectance of the emitter (an added key; default 0, a pure emitter).
        albedo: [f32; 3],
    },
}

impl MaterialDoc {
    /// The kinds' names in the scene format, as [`MaterialDoc::kind_name`] gives them.
    pub const KINDS: [&'static str; 5] = ["diffuse", "phong", "mirror", "dielectric", "emissive"];

    pub fn kind_name(&self) -> &'static str {
        match self {
            MaterialDoc::Diffuse { .. } => "diffuse",
            MaterialDoc::Phong { .. } => "phong",
            MaterialDoc::Mirror { .. } => "mirror",
            MaterialDoc::Dielectric { .. } => "dielectric",
            MaterialDoc::Emissive { .. } => "emissive",
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum LightDoc {
    Point { position: [f32; 3], intensity: [f32; 3] },
}

#[derive(Clone, Debug, PartialEq)]
pub struct ObjectDoc {
    /// Optional display name (an added key; the GUI's tree shows it).
    pub name: Option<String>,
    pub shape: ShapeDoc,
    /// Material name; meshes may leave it out to use their MTL materials.
    pub material: Option<String>,
    pub transform: Option<TransformDoc>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ShapeDoc {
    Sphere { center: [f32; 3], radius: f32 },
    Plane { point: [f32; 3], normal: [f32; 3], uv_scale: f32 },
    Quadric { coefficients: QuadricCoefficients, clip: Option<ClipBox> },
    Mesh { file: String, smooth: bool },
}

impl ShapeDoc {
    pub fn kind_name(&self) -> &'static str {
        match self {
            ShapeDoc::Sphere { .. } => "sphere",
            ShapeDoc::Plane { .. } => "plane",
            ShapeDoc::Quadric { .. } => "quadric",
            ShapeDoc::Mesh { .. } => "mesh",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipBox {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

/// Scale, then rotate about x, then y, then z (degrees), then translate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TransformDoc {
    pub translate: [f64; 3],
    pub rotate: [f64; 3],
    pub scale: [f64; 3],
}

impl Default for TransformDoc {
    fn default() -> Self {
        TransformDoc { translate: [0.0; 3], rotate: [0.0; 3], scale: [1.0; 3] }
    }
}

impl TransformDoc {
    /// The object-to-world matrix `M = T Rz Ry Rx S`.
    pub fn matrix(&self) -> DAffine3 {
        let [rx, ry, rz] = self.rotate.map(f64::to_radians);
        let rotation =
            DQuat::from_rotation_z(rz) * DQuat::from_rotation_y(ry) * DQuat::from_rotation_x(rx);
        DAffine3::from_scale_rotation_translation(
            DVec3::from_array(self.scale),
            rotation,
            DVec3::from_array(self.translate),
        )
    }

    /// True when the transform scales equally on all axes (so a sphere stays a sphere).
    pub fn is_similarity(&self) -> bool {
        let [x, y, z] = self.scale.map(f64::abs);
        (x - y).abs() <= 1e-12 * x && (x - z).abs() <= 1e-12 * x
    }
}
