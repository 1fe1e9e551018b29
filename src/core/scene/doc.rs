//! `SceneDoc`: the typed scene description that files hold and panels edit, its conversion
//! from and to the file schema, and the checks that make it renderable.

use super::error::{KeyError, KeyPath};
pub use super::kernel::Kernel;
use super::raw::*;
use crate::core::geometry::quadric::QuadricCoefficients;
use glam::{DAffine3, DQuat, DVec3, Vec3};
use std::collections::BTreeMap;

/// The deepest recursion a scene may ask for (`max_depth`).
pub const MAX_DEPTH_LIMIT: u32 = 1024;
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
}

impl IntegratorKind {
    pub const ALL: [IntegratorKind; 4] = [
        IntegratorKind::Whitted,
        IntegratorKind::Photon,
        IntegratorKind::Sppm,
        IntegratorKind::Path,
    ];

    pub fn name(self) -> &'static str {
        match self {
            IntegratorKind::Whitted => "whitted",
            IntegratorKind::Photon => "photon",
            IntegratorKind::Sppm => "sppm",
            IntegratorKind::Path => "path",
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
    Point {
        position: [f32; 3],
        intensity: [f32; 3],
    },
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
    Sphere {
        center: [f32; 3],
        radius: f32,
    },
    Plane {
        point: [f32; 3],
        normal: [f32; 3],
        uv_scale: f32,
    },
    Quadric {
        coefficients: QuadricCoefficients,
        clip: Option<ClipBox>,
    },
    Mesh {
        file: String,
        smooth: bool,
    },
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
        TransformDoc {
            translate: [0.0; 3],
            rotate: [0.0; 3],
            scale: [1.0; 3],
        }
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

/// Bytes a stored photon takes: position, incoming direction, power and normal (48), and
/// its share of the kd-tree.
pub const PHOTON_BYTES: u64 = 64;
/// Photon counts above this would not fit in memory (6.4 GB of photons, twice that with the
/// final-gather map, on a 24 GB machine).
pub const MAX_PHOTONS: u64 = 100_000_000;
/// Largest image side accepted.
pub const MAX_IMAGE_SIDE: u32 = 16384;

// ---------------------------------------------------------------------------------------
// From the file schema.

type R<T> = Result<T, KeyError>;

fn required<T>(v: Option<T>, path: &KeyPath, what: &str) -> R<T> {
    v.ok_or_else(|| KeyError::new(path.clone(), format!("missing {what}")))
}

/// Rejects keys that are present but belong to another kind.
fn reject_present(path: &KeyPath, kind: &str, allowed: &str, present: &[(&str, bool)]) -> R<()> {
    for (key, is_present) in present {
        if *is_present {
            return Err(KeyError::new(
                path.key(key),
                format!("`{key}` is not a key of a {kind} (a {kind} takes {allowed})"),
            ));
        }
    }
    Ok(())
}

impl SceneDoc {
    /// Converts the file schema to the typed document, checking per-kind keys.
    pub fn from_raw(raw: RawScene) -> R<SceneDoc> {
        let root = KeyPath::root();
        let cam_path = root.key("camera");
        let cam = required(raw.camera, &root, "[camera] table")?;
        let camera = CameraDoc {
            position: required(cam.position, &cam_path.key("position"), "camera position")?,
            look_at: required(cam.look_at, &cam_path.key("look_at"), "camera look_at")?,
            up: cam.up.unwrap_or([0.0, 1.0, 0.0]),
            fov_y: required(cam.fov_y, &cam_path.key("fov_y"), "camera fov_y")?,
            width: cam.width.unwrap_or(512),
            height: cam.height.unwrap_or(512),
        };

        let d = RenderSettings::default();
        let r = raw.render.unwrap_or_default();
        let integrator = match r.integrator {
            None => d.integrator,
            Some(name) => IntegratorKind::parse(&name).ok_or_else(|| {
                KeyError::new(
                    root.key("render").key("integrator"),
                    format!("unknown integrator {name:?} (expected whitted, photon, sppm or path)"),
                )
            })?,
        };
        let render = RenderSettings {
            integrator,
            max_depth: r.max_depth.unwrap_or(d.max_depth),
            samples: r.samples.unwrap_or(d.samples),
            aa_threshold: r.aa_threshold.unwrap_or(d.aa_threshold),
            photons: r.photons.unwrap_or(d.photons),
            caustic_photons: r.caustic_photons.unwrap_or(d.caustic_photons),
            k_nearest: r.k_nearest.unwrap_or(d.k_nearest),
            max_radius: r.max_radius.unwrap_or(d.max_radius),
            background: r.background.unwrap_or(d.background),
            seed: r.seed.unwrap_or(d.seed),
            kernel: match r.kernel {
                None => d.kernel,
                Some(name) => Kernel::parse(&name).ok_or_else(|| {
                    KeyError::new(
                        root.key("render").key("kernel"),
                        format!("unknown kernel {name:?} (expected gaussian, cone or uniform)"),
                    )
                })?,
            },
            final_gather: r.final_gather.unwrap_or(d.final_gather),
            shadow_photons: r.shadow_photons.unwrap_or(d.shadow_photons),
            sppm_radius: r.sppm_radius.unwrap_or(d.sppm_radius),
        };

        let mut materials = BTreeMap::new();
        for (name, m) in raw.materials {
            let path = root.key("materials").key(&name);
            materials.insert(name, material_from_raw(m, &path)?);
        }
        let mut lights = Vec::new();
        for (i, l) in raw.lights.into_iter().enumerate() {
            let path = root.key("lights").index(i);
            let kind = required(l.kind, &path.key("kind"), "light kind")?;
            match kind.as_str() {
                "point" => lights.push(LightDoc::Point {
                    position: required(l.position, &path.key("position"), "light position")?,
                    intensity: required(l.intensity, &path.key("intensity"), "light intensity")?,
                }),
                other => {
                    return Err(KeyError::new(
                        path.key("kind"),
                        format!(
                            "unknown light kind {other:?} (expected point; area lights are emissive objects)"
                        ),
                    ));
                }
            }
        }
        let mut objects = Vec::new();
        for (i, o) in raw.objects.into_iter().enumerate() {
            objects.push(object_from_raw(o, &root.key("objects").index(i))?);
        }
        Ok(SceneDoc {
            camera,
            render,
            materials,
            lights,
            objects,
        })
    }

    /// The file schema for this document (what Save writes).
    pub fn to_raw(&self) -> RawScene {
        let c = &self.camera;
        let r = &self.render;
        RawScene {
            camera: Some(RawCamera {
                position: Some(c.position),
                look_at: Some(c.look_at),
                up: Some(c.up),
                fov_y: Some(c.fov_y),
                width: Some(c.width),
                height: Some(c.height),
            }),
            render: Some(RawRender {
                integrator: Some(r.integrator.name().to_string()),
                max_depth: Some(r.max_depth),
                samples: Some(r.samples),
                aa_threshold: Some(r.aa_threshold),
                photons: Some(r.photons),
                caustic_photons: Some(r.caustic_photons),
                k_nearest: Some(r.k_nearest),
                max_radius: Some(r.max_radius),
                background: Some(r.background),
                seed: Some(r.seed),
                kernel: Some(r.kernel.name().to_string()),
                final_gather: Some(r.final_gather),
                shadow_photons: Some(r.shadow_photons),
                sppm_radius: Some(r.sppm_radius),
            }),
            materials: self
                .materials
                .iter()
                .map(|(k, m)| (k.clone(), material_to_raw(m)))
                .collect(),
            lights: self
                .lights
                .iter()
                .map(|l| match l {
                    LightDoc::Point {
                        position,
                        intensity,
                    } => RawLight {
                        kind: Some("point".into()),
                        position: Some(*position),
                        intensity: Some(*intensity),
                    },
                })
                .collect(),
            objects: self.objects.iter().map(object_to_raw).collect(),
        }
    }

    /// The document as TOML text in the scene format.
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.to_raw()).expect("a scene document always serialises")
    }
}

fn material_from_raw(m: RawMaterial, path: &KeyPath) -> R<MaterialDoc> {
    let kind = required(m.kind.clone(), &path.key("kind"), "material kind")?;
    let has = |k: &str| match k {
        "color" => m.color.is_some(),
        "texture" => m.texture.is_some(),
        "specular" => m.specular.is_some(),
        "shininess" => m.shininess.is_some(),
        "ior" => m.ior.is_some(),
        "radiance" => m.radiance.is_some(),
        "albedo" => m.albedo.is_some(),
        _ => false,
    };
    let check = |allowed: &[&str]| -> R<()> {
        let others: Vec<(&str, bool)> = [
            "color",
            "texture",
            "specular",
            "shininess",
            "ior",
            "radiance",
            "albedo",
        ]
        .into_iter()
        .filter(|k| !allowed.contains(k))
        .map(|k| (k, has(k)))
        .collect();
        reject_present(
            path,
            &format!("{kind} material"),
            &allowed.join(", "),
            &others,
        )
    };
    Ok(match kind.as_str() {
        "diffuse" => {
            check(&["color", "texture"])?;
            MaterialDoc::Diffuse {
                color: m.color.unwrap_or([0.5; 3]),
                texture: m.texture,
            }
        }
        "phong" => {
            check(&["color", "texture", "specular", "shininess"])?;
            MaterialDoc::Phong {
                color: m.color.unwrap_or([0.5; 3]),
                specular: m.specular.unwrap_or([0.2; 3]),
                shininess: m.shininess.unwrap_or(50.0),
                texture: m.texture,
            }
        }
        "mirror" => {
            check(&["color"])?;
            MaterialDoc::Mirror {
                color: m.color.unwrap_or([1.0; 3]),
            }
        }
        "dielectric" => {
            check(&["ior", "color"])?;
            MaterialDoc::Dielectric {
                ior: m.ior.unwrap_or(1.5),
                color: m.color.unwrap_or([1.0; 3]),
            }
        }
        "emissive" => {
            check(&["radiance", "albedo"])?;
            MaterialDoc::Emissive {
                radiance: required(m.radiance, &path.key("radiance"), "emissive radiance")?,
                albedo: m.albedo.unwrap_or([0.0; 3]),
            }
        }
        other => {
            return Err(KeyError::new(
                path.key("kind"),
                format!(
                    "unknown material kind {other:?} (expected diffuse, phong, mirror, dielectric or emissive)"
                ),
            ));
        }
    })
}

fn material_to_raw(m: &MaterialDoc) -> RawMaterial {
    let mut r = RawMaterial {
        kind: Some(m.kind_name().to_string()),
        ..Default::default()
    };
    match m {
        MaterialDoc::Diffuse { color, texture } => {
            r.color = Some(*color);
            r.texture = texture.clone();
        }
        MaterialDoc::Phong {
            color,
            specular,
            shininess,
            texture,
        } => {
            r.color = Some(*color);
            r.specular = Some(*specular);
            r.shininess = Some(*shininess);
            r.texture = texture.clone();
        }
        MaterialDoc::Mirror { color } => r.color = Some(*color),
        MaterialDoc::Dielectric { ior, color } => {
            r.ior = Some(*ior);
            r.color = Some(*color);
        }
        MaterialDoc::Emissive { radiance, albedo } => {
            r.radiance = Some(*radiance);
            if *albedo != [0.0; 3] {
                r.albedo = Some(*albedo);
            }
        }
    }
    r
}

fn object_from_raw(o: RawObject, path: &KeyPath) -> R<ObjectDoc> {
    let kind = required(o.kind.clone(), &path.key("kind"), "object kind")?;
    let present = |keys: &[&str]| -> Vec<(&'static str, bool)> {
        let all: [(&'static str, bool); 8] = [
            ("center", o.center.is_some()),
            ("radius", o.radius.is_some()),
            ("point", o.point.is_some()),
            ("normal", o.normal.is_some()),
            ("uv_scale", o.uv_scale.is_some()),
            ("coefficients", o.coefficients.is_some()),
            ("clip", o.clip.is_some()),
            ("file", o.file.is_some()),
        ];
        let mut v: Vec<(&'static str, bool)> =
            all.into_iter().filter(|(k, _)| !keys.contains(k)).collect();
        if !keys.contains(&"smooth") {
            v.push(("smooth", o.smooth.is_some()));
        }
        v
    };
    let shape = match kind.as_str() {
        "sphere" => {
            reject_present(
                path,
                "sphere",
                "center, radius",
                &present(&["center", "radius"]),
            )?;
            ShapeDoc::Sphere {
                center: required(o.center, &path.key("center"), "sphere center")?,
                radius: required(o.radius, &path.key("radius"), "sphere radius")?,
            }
        }
        "plane" => {
            reject_present(
                path,
                "plane",
                "point, normal, uv_scale",
                &present(&["point", "normal", "uv_scale"]),
            )?;
            ShapeDoc::Plane {
                point: required(o.point, &path.key("point"), "plane point")?,
                normal: required(o.normal, &path.key("normal"), "plane normal")?,
                uv_scale: o.uv_scale.unwrap_or(1.0),
            }
        }
        "quadric" => {
            reject_present(
                path,
                "quadric",
                "coefficients, clip",
                &present(&["coefficients", "clip"]),
            )?;
            let c = required(
                o.coefficients,
                &path.key("coefficients"),
                "quadric coefficients",
            )?;
            ShapeDoc::Quadric {
                coefficients: QuadricCoefficients {
                    a: c.a,
                    b: c.b,
                    c: c.c,
                    d: c.d,
                    e: c.e,
                    f: c.f,
                    g: c.g,
                    h: c.h,
                    i: c.i,
                    j: c.j,
                },
                clip: o.clip.map(|c| ClipBox {
                    min: c.min,
                    max: c.max,
                }),
            }
        }
        "mesh" => {
            reject_present(path, "mesh", "file, smooth", &present(&["file", "smooth"]))?;
            ShapeDoc::Mesh {
                file: required(o.file, &path.key("file"), "mesh file")?,
                smooth: o.smooth.unwrap_or(true),
            }
        }
        other => {
            return Err(KeyError::new(
                path.key("kind"),
                format!("unknown object kind {other:?} (expected sphere, plane, quadric or mesh)"),
            ));
        }
    };
    if o.material.is_none() && !matches!(shape, ShapeDoc::Mesh { .. }) {
        return Err(KeyError::new(
            path.key("material"),
            "missing material (only meshes may use their OBJ's materials instead)",
        ));
    }
    let transform = o.transform.map(|t| TransformDoc {
        translate: t.translate.unwrap_or([0.0; 3]),
        rotate: t.rotate.unwrap_or([0.0; 3]),
        scale: t.scale.unwrap_or([1.0; 3]),
    });
    Ok(ObjectDoc {
        name: o.name,
        shape,
        material: o.material,
        transform,
    })
}

fn object_to_raw(o: &ObjectDoc) -> RawObject {
    let mut r = RawObject {
        kind: Some(o.shape.kind_name().to_string()),
        name: o.name.clone(),
        material: o.material.clone(),
        transform: o.transform.map(|t| RawTransform {
            translate: Some(t.translate),
            rotate: Some(t.rotate),
            scale: Some(t.scale),
        }),
        ..Default::default()
    };
    match &o.shape {
        ShapeDoc::Sphere { center, radius } => {
            r.center = Some(*center);
            r.radius = Some(*radius);
        }
        ShapeDoc::Plane {
            point,
            normal,
            uv_scale,
        } => {
            r.point = Some(*point);
            r.normal = Some(*normal);
            r.uv_scale = Some(*uv_scale);
        }
        ShapeDoc::Quadric {
            coefficients: c,
            clip,
        } => {
            r.coefficients = Some(RawCoefficients {
                a: c.a,
                b: c.b,
                c: c.c,
                d: c.d,
                e: c.e,
                f: c.f,
                g: c.g,
                h: c.h,
                i: c.i,
                j: c.j,
            });
            r.clip = clip.map(|c| RawClip {
                min: c.min,
                max: c.max,
            });
        }
        ShapeDoc::Mesh { file, smooth } => {
            r.file = Some(file.clone());
            r.smooth = Some(*smooth);
        }
    }
    r
}

// ---------------------------------------------------------------------------------------
// Checks that make a document renderable.

fn finite<const N: usize, T: Into<f64> + Copy>(v: [T; N], path: &KeyPath) -> R<()> {
    if v.iter().all(|x| (*x).into().is_finite()) {
        Ok(())
    } else {
        Err(KeyError::new(
            path.clone(),
            "must be finite (no NaN or infinity)",
        ))
    }
}

fn colour(v: [f32; 3], path: &KeyPath) -> R<()> {
    finite(v, path)?;
    if v.iter().any(|&x| x < 0.0) {
        return Err(KeyError::new(
            path.clone(),
            format!("colour must not be negative, got {v:?}"),
        ));
    }
    Ok(())
}

fn positive(x: f32, path: &KeyPath, what: &str) -> R<()> {
    if x.is_finite() && x > 0.0 {
        Ok(())
    } else {
        Err(KeyError::new(
            path.clone(),
            format!("{what} must be positive and finite, got {x}"),
        ))
    }
}

impl SceneDoc {
    /// Checks every value; the first problem found is returned with its key path.
    pub fn validate(&self) -> R<()> {
        let root = KeyPath::root();
        let cp = root.key("camera");
        let c = &self.camera;
        finite(c.position, &cp.key("position"))?;
        finite(c.look_at, &cp.key("look_at"))?;
        finite(c.up, &cp.key("up"))?;
        let view = Vec3::from(c.look_at) - Vec3::from(c.position);
        if view.length_squared() == 0.0 {
            return Err(KeyError::new(
                cp.key("look_at"),
                "look_at equals position: no view direction",
            ));
        }
        let up = Vec3::from(c.up);
        if up.length_squared() == 0.0 || view.normalize().cross(up.normalize()).length() < 1e-6 {
            return Err(KeyError::new(
                cp.key("up"),
                "up must be non-zero and not parallel to the view direction",
            ));
        }
        if !(c.fov_y.is_finite() && c.fov_y > 0.0 && c.fov_y < 180.0) {
            return Err(KeyError::new(
                cp.key("fov_y"),
                format!("fov_y must be between 0 and 180 degrees, got {}", c.fov_y),
            ));
        }
        for (key, v) in [("width", c.width), ("height", c.height)] {
            if v == 0 || v > MAX_IMAGE_SIDE {
                return Err(KeyError::new(
                    cp.key(key),
                    format!("must be between 1 and {MAX_IMAGE_SIDE}, got {v}"),
                ));
            }
        }

        let rp = root.key("render");
        let r = &self.render;
        if r.max_depth == 0 {
            return Err(KeyError::new(rp.key("max_depth"), "must be at least 1"));
        }
        if r.max_depth > MAX_DEPTH_LIMIT {
            // Whitted recurses once per bounce: an unbounded depth between two perfect
            // mirrors would overflow the stack.
            return Err(KeyError::new(
                rp.key("max_depth"),
                format!("must be at most {MAX_DEPTH_LIMIT}, got {}", r.max_depth),
            ));
        }
        if r.samples == 0 {
            return Err(KeyError::new(rp.key("samples"), "must be at least 1"));
        }
        if !(r.aa_threshold.is_finite() && r.aa_threshold >= 0.0) {
            return Err(KeyError::new(
                rp.key("aa_threshold"),
                format!("must be finite and not negative, got {}", r.aa_threshold),
            ));
        }
        for (key, v) in [
            ("photons", r.photons),
            ("caustic_photons", r.caustic_photons),
        ] {
            if v > MAX_PHOTONS {
                return Err(KeyError::new(
                    rp.key(key),
                    format!(
                        "{v} photons would not fit in memory: they would need about {:.1} GB \
                         ({PHOTON_BYTES} bytes each with their kd-tree); at most {MAX_PHOTONS}",
                        v as f64 * PHOTON_BYTES as f64 / 1e9
                    ),
                ));
            }
        }
        if r.k_nearest == 0 {
            return Err(KeyError::new(rp.key("k_nearest"), "must be at least 1"));
        }
        positive(r.max_radius, &rp.key("max_radius"), "max_radius")?;
        if !(r.sppm_radius.is_finite() && r.sppm_radius >= 0.0) {
            return Err(KeyError::new(
                rp.key("sppm_radius"),
                format!("must be finite and not negative, got {}", r.sppm_radius),
            ));
        }
        colour(r.background, &rp.key("background"))?;

        for (name, m) in &self.materials {
            let mp = root.key("materials").key(name);
            match m {
                MaterialDoc::Diffuse { color, texture } => {
                    colour(*color, &mp.key("color"))?;
                    nonempty_path(texture.as_deref(), &mp.key("texture"))?;
                }
                MaterialDoc::Phong {
                    color,
                    specular,
                    shininess,
                    texture,
                } => {
                    colour(*color, &mp.key("color"))?;
                    colour(*specular, &mp.key("specular"))?;
                    if !(shininess.is_finite() && *shininess >= 0.0) {
                        return Err(KeyError::new(
                            mp.key("shininess"),
                            format!("must be finite and not negative, got {shininess}"),
                        ));
                    }
                    nonempty_path(texture.as_deref(), &mp.key("texture"))?;
                }
                MaterialDoc::Mirror { color } => colour(*color, &mp.key("color"))?,
                MaterialDoc::Dielectric { ior, color } => {
                    positive(*ior, &mp.key("ior"), "ior")?;
                    colour(*color, &mp.key("color"))?;
                }
                MaterialDoc::Emissive { radiance, albedo } => {
                    colour(*radiance, &mp.key("radiance"))?;
                    colour(*albedo, &mp.key("albedo"))?;
                }
            }
        }

        for (i, l) in self.lights.iter().enumerate() {
            let lp = root.key("lights").index(i);
            match l {
                LightDoc::Point {
                    position,
                    intensity,
                } => {
                    finite(*position, &lp.key("position"))?;
                    colour(*intensity, &lp.key("intensity"))?;
                }
            }
        }

        if self.objects.is_empty() {
            return Err(KeyError::new(
                root.key("objects"),
                "the scene has no objects",
            ));
        }
        for (i, o) in self.objects.iter().enumerate() {
            self.validate_object(o, &root.key("objects").index(i))?;
        }
        Ok(())
    }

    fn validate_object(&self, o: &ObjectDoc, op: &KeyPath) -> R<()> {
        let material = match &o.material {
            Some(name) => Some(self.materials.get(name).ok_or_else(|| {
                let known: Vec<&str> = self.materials.keys().map(String::as_str).collect();
                KeyError::new(
                    op.key("material"),
                    format!("no material named {name:?} (known: {})", known.join(", ")),
                )
            })?),
            None => None,
        };
        let emissive = matches!(material, Some(MaterialDoc::Emissive { .. }));
        match &o.shape {
            ShapeDoc::Sphere { center, radius } => {
                finite(*center, &op.key("center"))?;
                positive(*radius, &op.key("radius"), "radius")?;
            }
            ShapeDoc::Plane {
                point,
                normal,
                uv_scale,
            } => {
                finite(*point, &op.key("point"))?;
                finite(*normal, &op.key("normal"))?;
                if Vec3::from(*normal).length_squared() == 0.0 {
                    return Err(KeyError::new(op.key("normal"), "normal must not be zero"));
                }
                positive(*uv_scale, &op.key("uv_scale"), "uv_scale")?;
                if emissive {
                    return Err(KeyError::new(
                        op.key("material"),
                        "a plane cannot be emissive (it would emit infinite power)",
                    ));
                }
            }
            ShapeDoc::Quadric { coefficients, clip } => {
                let cp = op.key("coefficients");
                if !coefficients.as_array().iter().all(|x| x.is_finite()) {
                    return Err(KeyError::new(cp, "coefficients must be finite"));
                }
                if coefficients.is_zero() {
                    return Err(KeyError::new(
                        cp,
                        "all coefficients are zero: that is not a surface",
                    ));
                }
                let [a, b, c, d, e, f, g, h, i, _] = coefficients.as_array();
                if [a, b, c, d, e, f, g, h, i].iter().all(|&x| x == 0.0) {
                    return Err(KeyError::new(
                        cp,
                        "only j is non-zero: the equation has no solutions",
                    ));
                }
                if let Some(clip) = clip {
                    finite(clip.min, &op.key("clip").key("min"))?;
                    finite(clip.max, &op.key("clip").key("max"))?;
                    if (0..3).any(|k| clip.min[k] > clip.max[k]) {
                        return Err(KeyError::new(
                            op.key("clip"),
                            format!("clip min {:?} exceeds max {:?}", clip.min, clip.max),
                        ));
                    }
                }
                if emissive {
                    return Err(KeyError::new(
                        op.key("material"),
                        "only spheres and meshes can be emissive",
                    ));
                }
            }
            ShapeDoc::Mesh { file, .. } => {
                if file.trim().is_empty() {
                    return Err(KeyError::new(op.key("file"), "empty file name"));
                }
            }
        }
        if let Some(t) = &o.transform {
            let tp = op.key("transform");
            finite(t.translate, &tp.key("translate"))?;
            finite(t.rotate, &tp.key("rotate"))?;
            finite(t.scale, &tp.key("scale"))?;
            if t.scale.contains(&0.0) {
                return Err(KeyError::new(
                    tp.key("scale"),
                    format!("a zero scale {:?} makes the transform singular", t.scale),
                ));
            }
        }
        Ok(())
    }
}

fn nonempty_path(p: Option<&str>, path: &KeyPath) -> R<()> {
    match p {
        Some(s) if s.trim().is_empty() => Err(KeyError::new(path.clone(), "empty file name")),
        _ => Ok(()),
    }
}
