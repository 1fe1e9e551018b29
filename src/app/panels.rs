//! The side panel: the scene tree and the editors for objects (transforms, quadric
//! coefficients with presets), materials, lights, the environment (`sky_editor.rs`), camera
//! and render settings. Widgets edit a
//! copy of the document; a change becomes one edit of the editor (a drag, one undo step).

use super::editor::Editor;
use super::params_editor::{params_editor, vec3};
use super::sky_editor::{environment_editor, sun_angles_editor};
use crate::core::describe::{ParamType, Value};
use crate::core::light::LightKind;
use crate::core::scene::SceneDoc;
use crate::core::scene::doc::limits::MAX_IMAGE_SIDE;
use crate::core::scene::doc::render::COMMON;
use crate::core::scene::doc::{
    IntegratorKind, LightDoc, MaterialDoc, ObjectDoc, ShapeDoc, TransformDoc,
};
use crate::core::scene::presets::QUADRIC_PRESETS;
use crate::core::scene::shapes::ShapeKind;

/// An image file the user asked to pick for a file parameter (the dialog runs off the UI
/// thread): a material's texture, or the environment's sky.
pub struct FileRequest {
    pub owner: FileOwner,
    pub key: &'static str,
}

/// Whose file parameter a [`FileRequest`] sets.
pub enum FileOwner {
    Material(String),
    Environment,
}

pub fn side_panel(ui: &mut egui::Ui, editor: &mut Editor) -> Option<FileRequest> {
    let mut doc = editor.doc.clone();
    let mut request = None;
    let mut selected = editor.selected_object;
    egui::ScrollArea::vertical().show(ui, |ui| {
        ui.heading("Scene");
        objects_tree(ui, &mut doc, &mut selected);
        if let Some(i) = selected.filter(|&i| i < doc.objects.len()) {
            ui.separator();
            object_editor(ui, &mut doc, i);
            if let Some(name) = doc.objects[i].material.clone() {
                ui.separator();
                request = material_editor(ui, &mut doc, &name);
            }
        }
        ui.separator();
        egui::CollapsingHeader::new("Materials").default_open(false).show(ui, |ui| {
            let names: Vec<String> = doc.materials.keys().cloned().collect();
            for name in names {
                ui.push_id(&name, |ui| {
                    if let Some(r) = material_editor(ui, &mut doc, &name) {
                        request = Some(r);
                    }
                });
            }
        });
        egui::CollapsingHeader::new("Lights")
            .default_open(false)
            .show(ui, |ui| lights_editor(ui, &mut doc));
        egui::CollapsingHeader::new("Environment").default_open(false).show(ui, |ui| {
            if let Some(key) = environment_editor(ui, &mut doc) {
                request = Some(FileRequest { owner: FileOwner::Environment, key });
            }
        });
        egui::CollapsingHeader::new("Camera")
            .default_open(true)
            .show(ui, |ui| camera_editor(ui, &mut doc));
        egui::CollapsingHeader::new("Render")
            .default_open(true)
            .show(ui, |ui| render_editor(ui, &mut doc));
    });
    editor.selected_object = selected;
    if doc != editor.doc {
        // A widget being dragged (or typed into) merges its edits into one undo step.
        let tag =
            ui.ctx().dragged_id().or_else(|| ui.ctx().memory(|m| m.focused())).map(|id| id.value());
        editor.edit_merging(tag, |d| *d = doc);
    }
    request
}

/// "Sphere" from "sphere".
fn title(name: &str) -> String {
    let mut c = name.chars();
    c.next().map(|f| f.to_uppercase().chain(c).collect()).unwrap_or_default()
}

fn objects_tree(ui: &mut egui::Ui, doc: &mut SceneDoc, selected: &mut Option<usize>) {
    for (i, o) in doc.objects.iter().enumerate() {
        let label = o.name.clone().unwrap_or_else(|| format!("{} {i}", o.shape.kind_name()));
        if ui.selectable_label(*selected == Some(i), label).clicked() {
            *selected = Some(i);
        }
    }
    ui.horizontal(|ui| {
        let material = doc.materials.keys().next().cloned();
        ui.menu_button("Add", |ui| {
            let mut add = |shape: ShapeDoc, name: &str| {
                doc.objects.push(ObjectDoc {
                    name: Some(name.to_string()),
                    shape,
                    material: material.clone(),
                    transform: None,
                });
                *selected = Some(doc.objects.len() - 1);
            };
            for &kind in ShapeKind::ALL {
                let d = kind.description();
                // A shape that needs a file is added by dropping the file on the window.
                if d.params.iter().any(|s| s.required && s.ty == ParamType::File) {
                    continue;
                }
                let has_coefficients = d.params.iter().any(|s| s.ty == ParamType::Coefficients);
                if !has_coefficients && ui.button(title(d.name)).clicked() {
                    add(ShapeDoc::new(kind), d.name);
                }
                if has_coefficients {
                    for (name, c) in QUADRIC_PRESETS {
                        if ui.button(format!("{}: {name}", title(d.name))).clicked() {
                            let mut shape = ShapeDoc::new(kind);
                            for s in d.params {
                                match s.ty {
                                    ParamType::Coefficients => {
                                        shape.params.set(s.key, Value::Coefficients(c.as_array()))
                                    }
                                    ParamType::Clip => shape
                                        .params
                                        .set(s.key, Value::Clip(Some([[-0.5; 3], [0.5; 3]]))),
                                    _ => {}
                                }
                            }
                            add(shape, name);
                        }
                    }
                }
            }
        });
        if let Some(i) = *selected {
            if i < doc.objects.len() && ui.button("Duplicate").clicked() {
                let mut copy = doc.objects[i].clone();
                copy.name = copy.name.map(|n| format!("{n} copy"));
                doc.objects.insert(i + 1, copy);
                *selected = Some(i + 1);
            }
            if i < doc.objects.len() && ui.button("Delete").clicked() {
                doc.objects.remove(i);
                *selected = None;
            }
        }
    });
}

fn number(
    ui: &mut egui::Ui,
    label: &str,
    v: &mut f32,
    speed: f64,
    range: std::ops::RangeInclusive<f32>,
) {
    ui.horizontal(|ui| {
        let l = ui.label(label);
        ui.add(egui::DragValue::new(v).speed(speed).range(range)).labelled_by(l.id);
    });
}

fn object_editor(ui: &mut egui::Ui, doc: &mut SceneDoc, i: usize) {
    let materials: Vec<String> = doc.materials.keys().cloned().collect();
    let o = &mut doc.objects[i];
    ui.horizontal(|ui| {
        let l = ui.label("Name");
        let mut name = o.name.clone().unwrap_or_default();
        if ui.text_edit_singleline(&mut name).labelled_by(l.id).changed() {
            o.name = (!name.is_empty()).then_some(name);
        }
    });
    let specs = o.shape.kind.description().params;
    params_editor(ui, specs, &mut o.shape.params);
    ui.horizontal(|ui| {
        let current = o.material.clone().unwrap_or_else(|| "(from the OBJ)".into());
        egui::ComboBox::from_label("Material").selected_text(current).show_ui(ui, |ui| {
            for m in &materials {
                ui.selectable_value(&mut o.material, Some(m.clone()), m);
            }
        });
    });
    let mut has = o.transform.is_some();
    if ui.checkbox(&mut has, "Transform").changed() {
        o.transform = has.then(TransformDoc::default);
    }
    if let Some(t) = &mut o.transform {
        vec3(ui, "Translate", &mut t.translate, 0.01);
        vec3(ui, "Rotate", &mut t.rotate, 0.5);
        vec3(ui, "Scale", &mut t.scale, 0.01);
    }
}

fn material_editor(ui: &mut egui::Ui, doc: &mut SceneDoc, name: &str) -> Option<FileRequest> {
    let m = doc.materials.get_mut(name)?;
    ui.label(egui::RichText::new(format!("Material \"{name}\"")).strong());
    let mut kind = m.kind;
    egui::ComboBox::new(("kind", name), "Kind").selected_text(kind.name()).show_ui(ui, |ui| {
        for &k in crate::core::material::MaterialKind::ALL {
            ui.selectable_value(&mut kind, k, k.name());
        }
    });
    if kind != m.kind {
        *m = MaterialDoc::new(kind);
    }
    let specs = m.kind.description().params;
    params_editor(ui, specs, &mut m.params)
        .map(|pick| FileRequest { owner: FileOwner::Material(name.to_string()), key: pick.0 })
}

fn lights_editor(ui: &mut egui::Ui, doc: &mut SceneDoc) {
    let mut remove = None;
    for (i, l) in doc.lights.iter_mut().enumerate() {
        ui.push_id(i, |ui| {
            ui.label(format!("{} light {i}", title(l.kind_name())));
            params_editor(ui, l.kind.description().params, &mut l.params);
            if l.kind == LightKind::Directional {
                sun_angles_editor(ui, &mut l.params);
            }
            if ui.button("Remove").clicked() {
                remove = Some(i);
            }
        });
    }
    if let Some(i) = remove {
        doc.lights.remove(i);
    }
    for &kind in LightKind::ALL {
        if ui.button(format!("Add {} light", kind.name())).clicked() {
            doc.lights.push(LightDoc::new(kind));
        }
    }
}

fn camera_editor(ui: &mut egui::Ui, doc: &mut SceneDoc) {
    let c = &mut doc.camera;
    vec3(ui, "Position", &mut c.position, 0.01);
    vec3(ui, "Look at", &mut c.look_at, 0.01);
    number(ui, "Field of view", &mut c.fov_y, 0.2, 1.0..=170.0);
    ui.horizontal(|ui| {
        let l = ui.label("Size");
        ui.add(egui::DragValue::new(&mut c.width).range(16..=MAX_IMAGE_SIDE)).labelled_by(l.id);
        ui.add(egui::DragValue::new(&mut c.height).range(16..=MAX_IMAGE_SIDE)).labelled_by(l.id);
    });
}

/// The integrator, the settings every integrator reads, then the chosen integrator's own
/// (and no other's), all from their descriptions.
fn render_editor(ui: &mut egui::Ui, doc: &mut SceneDoc) {
    let r = &mut doc.render;
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("Integrator").selected_text(r.integrator.name()).show_ui(
            ui,
            |ui| {
                for &k in IntegratorKind::ALL {
                    ui.selectable_value(&mut r.integrator, k, k.name());
                }
            },
        );
    });
    let mut common = r.common();
    params_editor(ui, COMMON, &mut common);
    if common != r.common() {
        r.set_common(&common);
    }
    let own = r.own_specs();
    params_editor(ui, own, &mut r.params);
}
