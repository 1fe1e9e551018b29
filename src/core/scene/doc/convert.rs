//! From the file schema ([`RawScene`]) to the typed document and back. The camera is read
//! field by field; the render settings, materials, lights and shapes by their kinds'
//! descriptions (`describe::toml_io`), which check each key's type and refuse keys of other
//! kinds by name.

use super::render::{COMMON, INTEGRATOR_KEY, integrator_specs};
use super::{
    CameraDoc, EnvironmentDoc, IntegratorKind, ObjectDoc, RenderSettings, SceneDoc, ShapeDoc,
    TransformDoc,
};
use crate::core::describe::toml_io::{invalid, read_params, triple, write_params};
use crate::core::describe::{Kind, KindDoc};
use crate::core::scene::error::{KeyError, KeyPath};
use crate::core::scene::raw::*;
use std::collections::BTreeMap;
use toml::{Table, Value as Toml};

type R<T> = Result<T, KeyError>;

fn required<T>(v: Option<T>, path: &KeyPath, what: &str) -> R<T> {
    v.ok_or_else(|| KeyError::new(path.clone(), format!("missing {what}")))
}

/// The keys every object takes, whatever its shape.
const OBJECT_KEYS: [&str; 4] = ["kind", "name", "material", "transform"];

fn string(t: &Table, key: &str, path: &KeyPath) -> R<Option<String>> {
    match t.get(key) {
        None => Ok(None),
        Some(Toml::String(s)) => Ok(Some(s.clone())),
        Some(v) => Err(invalid(v, "a string", &path.key(key))),
    }
}

fn transform_from(v: &Toml, path: &KeyPath) -> R<TransformDoc> {
    let t = v.as_table().ok_or_else(|| invalid(v, "a table", path))?;
    let mut doc = TransformDoc::default();
    for (key, v) in t {
        let slot = match key.as_str() {
            "translate" => &mut doc.translate,
            "rotate" => &mut doc.rotate,
            "scale" => &mut doc.scale,
            _ => {
                return Err(KeyError::new(
                    path.key(key),
                    format!("unknown field `{key}`, expected one of translate, rotate, scale"),
                ));
            }
        };
        *slot = triple(v, &path.key(key), |x| x)?;
    }
    Ok(doc)
}

fn transform_to(t: &TransformDoc) -> Toml {
    let triple = |a: [f64; 3]| Toml::Array(a.iter().map(|x| Toml::Float(*x)).collect());
    let mut table = Table::new();
    table.insert("translate".into(), triple(t.translate));
    table.insert("rotate".into(), triple(t.rotate));
    table.insert("scale".into(), triple(t.scale));
    Toml::Table(table)
}

fn render_from(t: Table, rp: &KeyPath) -> R<RenderSettings> {
    let mut r = RenderSettings::default();
    if let Some(v) = t.get(INTEGRATOR_KEY) {
        let path = rp.key(INTEGRATOR_KEY);
        let name = v.as_str().ok_or_else(|| invalid(v, "a string", &path))?;
        r.integrator = IntegratorKind::parse(name).ok_or_else(|| {
            KeyError::new(
                path,
                format!(
                    "unknown integrator {name:?} (expected {})",
                    IntegratorKind::names_sentence()
                ),
            )
        })?;
    }
    let specs = COMMON.iter().chain(integrator_specs());
    let unknown = |key: &str| {
        let known: Vec<&str> = specs.clone().map(|s| s.key).collect();
        KeyError::new(
            rp.key(key),
            format!("unknown field `{key}`, expected one of integrator, {}", known.join(", ")),
        )
    };
    let missing = |s: &crate::core::describe::Spec| s.key.to_string();
    let all = read_params(specs.clone(), &t, rp, &[INTEGRATOR_KEY], &unknown, &missing)?;
    r.set_common(&all);
    for s in integrator_specs() {
        r.params.set(s.key, all.get(s.key).expect("read every key").clone());
    }
    Ok(r)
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
        let render = render_from(raw.render.unwrap_or_default(), &root.key("render"))?;

        let mut materials = BTreeMap::new();
        for (name, m) in raw.materials {
            let path = root.key("materials").key(&name);
            let doc = KindDoc::from_table(&m, &path, &[])?;
            materials.insert(name, doc);
        }
        let mut lights = Vec::new();
        for (i, l) in raw.lights.iter().enumerate() {
            lights.push(KindDoc::from_table(l, &root.key("lights").index(i), &[])?);
        }
        let mut objects = Vec::new();
        for (i, o) in raw.objects.iter().enumerate() {
            objects.push(object_from(o, &root.key("objects").index(i))?);
        }
        let environment = match &raw.environment {
            Some(t) => Some(EnvironmentDoc::from_table(t, &root.key("environment"))?),
            None => None,
        };
        Ok(SceneDoc { camera, render, materials, lights, objects, environment })
    }

    /// The file schema for this document (what Save writes).
    pub fn to_raw(&self) -> RawScene {
        let c = &self.camera;
        let r = &self.render;
        let mut render = Table::new();
        render.insert(INTEGRATOR_KEY.into(), Toml::String(r.integrator.name().into()));
        write_params(COMMON, &r.common(), &mut render);
        write_params(integrator_specs(), &r.params, &mut render);
        RawScene {
            camera: Some(RawCamera {
                position: Some(c.position),
                look_at: Some(c.look_at),
                up: Some(c.up),
                fov_y: Some(c.fov_y),
                width: Some(c.width),
                height: Some(c.height),
            }),
            render: Some(render),
            materials: self.materials.iter().map(|(k, m)| (k.clone(), m.to_table())).collect(),
            lights: self.lights.iter().map(KindDoc::to_table).collect(),
            objects: self.objects.iter().map(object_to).collect(),
            environment: self.environment.as_ref().map(EnvironmentDoc::to_table),
        }
    }

    /// The document as TOML text in the scene format.
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.to_raw()).expect("a scene document always serialises")
    }
}

fn object_from(o: &Table, path: &KeyPath) -> R<ObjectDoc> {
    let shape: ShapeDoc = KindDoc::from_table(o, path, &OBJECT_KEYS)?;
    let material = string(o, "material", path)?;
    if material.is_none() && shape.kind.description().build.needs_material {
        return Err(KeyError::new(
            path.key("material"),
            "missing material (only meshes may use their OBJ's materials instead)",
        ));
    }
    let transform = match o.get("transform") {
        Some(v) => Some(transform_from(v, &path.key("transform"))?),
        None => None,
    };
    Ok(ObjectDoc { name: string(o, "name", path)?, shape, material, transform })
}

fn object_to(o: &ObjectDoc) -> Table {
    let mut t = o.shape.to_table();
    if let Some(name) = &o.name {
        t.insert("name".into(), Toml::String(name.clone()));
    }
    if let Some(m) = &o.material {
        t.insert("material".into(), Toml::String(m.clone()));
    }
    if let Some(tr) = &o.transform {
        t.insert("transform".into(), transform_to(tr));
    }
    t
}
