//! From the file schema ([`RawScene`]) to the typed document and back, checking the keys of
//! each kind on the way in.

use super::{
    CameraDoc, ClipBox, IntegratorKind, Kernel, LightDoc, MaterialDoc, ObjectDoc, RenderSettings,
    SamplerKind, SceneDoc, ShapeDoc, TransformDoc, VcmStrategies,
};
use crate::core::geometry::quadric::QuadricCoefficients;
use crate::core::scene::error::{KeyError, KeyPath};
use crate::core::scene::raw::*;
use std::collections::BTreeMap;

type R<T> = Result<T, KeyError>;

/// Copies the ten coefficients A..J between the file schema's [`RawCoefficients`] and the
/// geometry's [`QuadricCoefficients`], which name them alike: one field list for both
/// directions.
macro_rules! copy_coefficients {
    ($from:expr => $to:ident) => {{
        let c = $from;
        $to { a: c.a, b: c.b, c: c.c, d: c.d, e: c.e, f: c.f, g: c.g, h: c.h, i: c.i, j: c.j }
    }};
}

fn required<T>(v: Option<T>, path: &KeyPath, what: &str) -> R<T> {
    v.ok_or_else(|| KeyError::new(path.clone(), format!("missing {what}")))
}

/// The named choice that `key` of the table at `table` gives (`default` when it is absent),
/// one of `expected`; the key names the choice in the error.
fn choice<T>(
    name: Option<String>,
    default: T,
    parse: fn(&str) -> Option<T>,
    table: &KeyPath,
    key: &str,
    expected: &str,
) -> R<T> {
    match name {
        None => Ok(default),
        Some(name) => parse(&name).ok_or_else(|| {
            KeyError::new(table.key(key), format!("unknown {key} {name:?} (expected {expected})"))
        }),
    }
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
        let rp = root.key("render");
        let render = RenderSettings {
            integrator: choice(
                r.integrator,
                d.integrator,
                IntegratorKind::parse,
                &rp,
                "integrator",
                "whitted, photon, sppm or path",
            )?,
            max_depth: r.max_depth.unwrap_or(d.max_depth),
            samples: r.samples.unwrap_or(d.samples),
            aa_threshold: r.aa_threshold.unwrap_or(d.aa_threshold),
            photons: r.photons.unwrap_or(d.photons),
            caustic_photons: r.caustic_photons.unwrap_or(d.caustic_photons),
            k_nearest: r.k_nearest.unwrap_or(d.k_nearest),
            max_radius: r.max_radius.unwrap_or(d.max_radius),
            background: r.background.unwrap_or(d.background),
            seed: r.seed.unwrap_or(d.seed),
            kernel: choice(
                r.kernel,
                d.kernel,
                Kernel::parse,
                &rp,
                "kernel",
                "gaussian, cone or uniform",
            )?,
            final_gather: r.final_gather.unwrap_or(d.final_gather),
            shadow_photons: r.shadow_photons.unwrap_or(d.shadow_photons),
            sppm_radius: r.sppm_radius.unwrap_or(d.sppm_radius),
            sampler: choice(
                r.sampler,
                d.sampler,
                SamplerKind::parse,
                &rp,
                "sampler",
                "sobol or independent",
            )?,
            vcm_radius: r.vcm_radius.unwrap_or(d.vcm_radius),
            vcm_alpha: r.vcm_alpha.unwrap_or(d.vcm_alpha),
            light_paths: r.light_paths.unwrap_or(d.light_paths),
            vcm_strategies: choice(
                r.vcm_strategies,
                d.vcm_strategies,
                VcmStrategies::parse,
                &rp,
                "vcm_strategies",
                "all, connect or merge",
            )?,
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
        Ok(SceneDoc { camera, render, materials, lights, objects })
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
                sampler: Some(r.sampler.name().to_string()),
                vcm_radius: Some(r.vcm_radius),
                vcm_alpha: Some(r.vcm_alpha),
                light_paths: Some(r.light_paths),
                vcm_strategies: Some(r.vcm_strategies.name().to_string()),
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
                    LightDoc::Point { position, intensity } => RawLight {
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
        let others: Vec<(&str, bool)> =
            ["color", "texture", "specular", "shininess", "ior", "radiance", "albedo"]
                .into_iter()
                .filter(|k| !allowed.contains(k))
                .map(|k| (k, has(k)))
                .collect();
        reject_present(path, &format!("{kind} material"), &allowed.join(", "), &others)
    };
    Ok(match kind.as_str() {
        "diffuse" => {
            check(&["color", "texture"])?;
            MaterialDoc::Diffuse { color: m.color.unwrap_or([0.5; 3]), texture: m.texture }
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
            MaterialDoc::Mirror { color: m.color.unwrap_or([1.0; 3]) }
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
    let mut r = RawMaterial { kind: Some(m.kind_name().to_string()), ..Default::default() };
    match m {
        MaterialDoc::Diffuse { color, texture } => {
            r.color = Some(*color);
            r.texture = texture.clone();
        }
        MaterialDoc::Phong { color, specular, shininess, texture } => {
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
            reject_present(path, "sphere", "center, radius", &present(&["center", "radius"]))?;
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
            let c = required(o.coefficients, &path.key("coefficients"), "quadric coefficients")?;
            ShapeDoc::Quadric {
                coefficients: copy_coefficients!(c => QuadricCoefficients),
                clip: o.clip.map(|c| ClipBox { min: c.min, max: c.max }),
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
    Ok(ObjectDoc { name: o.name, shape, material: o.material, transform })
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
        ShapeDoc::Plane { point, normal, uv_scale } => {
            r.point = Some(*point);
            r.normal = Some(*normal);
            r.uv_scale = Some(*uv_scale);
        }
        ShapeDoc::Quadric { coefficients: c, clip } => {
            r.coefficients = Some(copy_coefficients!(c => RawCoefficients));
            r.clip = clip.map(|c| RawClip { min: c.min, max: c.max });
        }
        ShapeDoc::Mesh { file, smooth } => {
            r.file = Some(file.clone());
            r.smooth = Some(*smooth);
        }
    }
    r
}
