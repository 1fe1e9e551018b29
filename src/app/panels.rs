//! The side panel: the scene tree and the editors for objects (transforms, quadric
//! coefficients with presets), materials, lights, camera and render settings. Widgets edit a
//! copy of the document; a change becomes one edit of the editor (a drag, one undo step).

use super::editor::Editor;
use crate::core::sampler::SamplerKind;
use crate::core::scene::doc::limits::{MAX_DEPTH_LIMIT, MAX_IMAGE_SIDE, MAX_PHOTONS};
use crate::core::scene::doc::{
    ClipBox, IntegratorKind, LightDoc, MaterialDoc, ObjectDoc, ShapeDoc, TransformDoc,
};
use crate::core::scene::kernel::Kernel;
use crate::core::scene::presets::QUADRIC_PRESETS;
use crate::core::scene::{SceneDoc, VcmStrategies};

/// A texture file the user asked to pick for a material (the dialog runs off the UI thread).
pub struct TextureRequest(pub String);

pub fn side_panel(ui: &mut egui::Ui, editor: &mut Editor) -> Option<TextureRequest> {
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
            if ui.button("Sphere").clicked() {
                add(ShapeDoc::Sphere { center: [0.0, 0.5, 0.0], radius: 0.3 }, "sphere");
            }
            if ui.button("Plane").clicked() {
                add(
                    ShapeDoc::Plane { point: [0.0; 3], normal: [0.0, 1.0, 0.0], uv_scale: 1.0 },
                    "plane",
                );
            }
            for (name, c) in QUADRIC_PRESETS {
                if ui.button(format!("Quadric: {name}")).clicked() {
                    add(
                        ShapeDoc::Quadric {
                            coefficients: c,
                            clip: Some(ClipBox { min: [-0.5; 3], max: [0.5; 3] }),
                        },
                        name,
                    );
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

/// Three drag values in a row (positions, colours as numbers, transforms in f64).
fn vec3<T: egui::emath::Numeric>(ui: &mut egui::Ui, label: &str, v: &mut [T; 3], speed: f64) {
    ui.horizontal(|ui| {
        let l = ui.label(label);
        for x in v.iter_mut() {
            ui.add(egui::DragValue::new(x).speed(speed)).labelled_by(l.id);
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
    match &mut o.shape {
        ShapeDoc::Sphere { center, radius } => {
            vec3(ui, "Centre", center, 0.01);
            number(ui, "Radius", radius, 0.005, 1e-4..=1e4);
        }
        ShapeDoc::Plane { point, normal, uv_scale } => {
            vec3(ui, "Point", point, 0.01);
            vec3(ui, "Normal", normal, 0.01);
            number(ui, "UV scale", uv_scale, 0.01, 1e-3..=1e3);
        }
        ShapeDoc::Quadric { coefficients, clip } => {
            ui.horizontal(|ui| {
                egui::ComboBox::from_label("Preset").selected_text("choose").show_ui(ui, |ui| {
                    for (name, c) in QUADRIC_PRESETS {
                        if ui.selectable_label(false, name).clicked() {
                            *coefficients = c;
                        }
                    }
                });
            });
            let c = coefficients;
            egui::Grid::new("coefficients").num_columns(4).show(ui, |ui| {
                for (k, (name, v)) in [
                    ("A", &mut c.a),
                    ("B", &mut c.b),
                    ("C", &mut c.c),
                    ("D", &mut c.d),
                    ("E", &mut c.e),
                    ("F", &mut c.f),
                    ("G", &mut c.g),
                    ("H", &mut c.h),
                    ("I", &mut c.i),
                    ("J", &mut c.j),
                ]
                .into_iter()
                .enumerate()
                {
                    let l = ui.label(name);
                    ui.add(egui::DragValue::new(v).speed(0.005)).labelled_by(l.id);
                    if k % 2 == 1 {
                        ui.end_row();
                    }
                }
            });
            let mut clipped = clip.is_some();
            if ui.checkbox(&mut clipped, "Clip box (object space)").changed() {
                *clip = clipped.then_some(ClipBox { min: [-0.5; 3], max: [0.5; 3] });
            }
            if let Some(b) = clip {
                vec3(ui, "Min", &mut b.min, 0.01);
                vec3(ui, "Max", &mut b.max, 0.01);
            }
        }
        ShapeDoc::Mesh { file, smooth } => {
            ui.label(format!("File: {file}"));
            ui.checkbox(smooth, "Smooth normals");
        }
    }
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

fn material_editor(ui: &mut egui::Ui, doc: &mut SceneDoc, name: &str) -> Option<TextureRequest> {
    let mut request = None;
    let m = doc.materials.get_mut(name)?;
    ui.label(egui::RichText::new(format!("Material \"{name}\"")).strong());
    let mut kind = m.kind_name();
    egui::ComboBox::new(("kind", name), "Kind").selected_text(kind).show_ui(ui, |ui| {
        for k in MaterialDoc::KINDS {
            ui.selectable_value(&mut kind, k, k);
        }
    });
    if kind != m.kind_name()
        && let Some(fresh) = MaterialDoc::default_for(kind)
    {
        *m = fresh;
    }
    let colour = |ui: &mut egui::Ui, label: &str, c: &mut [f32; 3]| {
        ui.horizontal(|ui| {
            ui.label(label);
            // The button shows the colour through HSV; the round trip can move the last bits,
            // so the value is written back only when the user changed it.
            let mut shown = *c;
            if ui.color_edit_button_rgb(&mut shown).changed() {
                *c = shown;
            }
        });
    };
    let mut texture = |ui: &mut egui::Ui, t: &mut Option<String>| {
        ui.horizontal(|ui| {
            ui.label(format!("Texture: {}", t.as_deref().unwrap_or("none")));
            if ui.button("Pick...").clicked() {
                request = Some(TextureRequest(name.to_string()));
            }
            if t.is_some() && ui.button("Clear").clicked() {
                *t = None;
            }
        });
    };
    match m {
        MaterialDoc::Diffuse { color, texture: t } => {
            colour(ui, "Colour", color);
            texture(ui, t);
        }
        MaterialDoc::Phong { color, specular, shininess, texture: t } => {
            colour(ui, "Colour", color);
            colour(ui, "Specular", specular);
            number(ui, "Shininess", shininess, 0.5, 0.0..=10_000.0);
            texture(ui, t);
        }
        MaterialDoc::Mirror { color } => colour(ui, "Reflectance", color),
        MaterialDoc::Dielectric { ior, color } => {
            number(ui, "IOR", ior, 0.005, 1.0..=4.0);
            colour(ui, "Tint", color);
        }
        MaterialDoc::Emissive { radiance, albedo } => {
            vec3(ui, "Radiance", radiance, 0.1);
            colour(ui, "Albedo", albedo);
        }
    }
    request
}

fn lights_editor(ui: &mut egui::Ui, doc: &mut SceneDoc) {
    let mut remove = None;
    for (i, l) in doc.lights.iter_mut().enumerate() {
        ui.push_id(i, |ui| {
            let LightDoc::Point { position, intensity } = l;
            ui.label(format!("Point light {i}"));
            vec3(ui, "Position", position, 0.01);
            vec3(ui, "Intensity", intensity, 0.1);
            if ui.button("Remove").clicked() {
                remove = Some(i);
            }
        });
    }
    if let Some(i) = remove {
        doc.lights.remove(i);
    }
    if ui.button("Add point light").clicked() {
        doc.lights.push(LightDoc::Point { position: [0.0, 2.0, 1.0], intensity: [5.0; 3] });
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

/// A combo box over every value of a named choice (the integrator, the kernel).
fn choice<T: Copy + PartialEq, const N: usize>(
    ui: &mut egui::Ui,
    label: &str,
    value: &mut T,
    all: [T; N],
    name: fn(T) -> &'static str,
) {
    ui.horizontal(|ui| {
        egui::ComboBox::from_label(label).selected_text(name(*value)).show_ui(ui, |ui| {
            for k in all {
                ui.selectable_value(value, k, name(k));
            }
        });
    });
}

fn render_editor(ui: &mut egui::Ui, doc: &mut SceneDoc) {
    let r = &mut doc.render;
    choice(ui, "Integrator", &mut r.integrator, IntegratorKind::ALL, IntegratorKind::name);
    let int =
        |ui: &mut egui::Ui, label: &str, v: &mut u32, range: std::ops::RangeInclusive<u32>| {
            ui.horizontal(|ui| {
                let l = ui.label(label);
                ui.add(egui::DragValue::new(v).range(range)).labelled_by(l.id);
            });
        };
    int(ui, "Samples", &mut r.samples, 1..=100_000);
    int(ui, "Max depth", &mut r.max_depth, 1..=MAX_DEPTH_LIMIT);
    number(ui, "AA threshold", &mut r.aa_threshold, 0.01, 0.0..=2.0);
    let photons = |ui: &mut egui::Ui, label: &str, v: &mut u64| {
        ui.horizontal(|ui| {
            let l = ui.label(label);
            ui.add(egui::DragValue::new(v).speed(1000.0).range(0..=MAX_PHOTONS)).labelled_by(l.id);
        });
    };
    photons(ui, "Photons", &mut r.photons);
    photons(ui, "Caustic photons", &mut r.caustic_photons);
    int(ui, "k nearest", &mut r.k_nearest, 1..=4096);
    number(ui, "Max radius", &mut r.max_radius, 0.001, 1e-4..=10.0);
    int(ui, "Final gather", &mut r.final_gather, 0..=256);
    choice(ui, "Kernel", &mut r.kernel, Kernel::ALL, Kernel::name);
    choice(ui, "Sampler", &mut r.sampler, SamplerKind::ALL, SamplerKind::name);
    ui.checkbox(&mut r.shadow_photons, "Shadow photons");
    if r.integrator == IntegratorKind::Vcm {
        choice(
            ui,
            "VCM strategies",
            &mut r.vcm_strategies,
            VcmStrategies::ALL,
            VcmStrategies::name,
        );
        number(ui, "VCM radius (0: auto)", &mut r.vcm_radius, 0.001, 0.0..=10.0);
        number(ui, "VCM alpha", &mut r.vcm_alpha, 0.01, 0.01..=1.0);
        photons(ui, "Light paths (0: pixels)", &mut r.light_paths);
    }
}
