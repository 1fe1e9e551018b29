//! The editor of any described thing: one widget a parameter, chosen by the parameter's
//! type (a drag value in the spec's range, a colour button, three numbers, a check box, a
//! choice, a file with Pick and Clear, a quadric's coefficients with presets, a clip box),
//! labelled by its spec. Every panel of materials, lights, shapes and render settings is
//! this editor over a description.

use crate::core::describe::toml_io::COEFFICIENT_KEYS;
use crate::core::describe::{DefaultValue, ParamType, Params, Spec, Value};
use crate::core::scene::presets::QUADRIC_PRESETS;

/// A file parameter whose Pick... button was pressed (the dialog runs off the UI thread).
pub struct FilePick(pub &'static str);

/// Three drag values in a row (positions, radiances, transforms in f64).
pub fn vec3<T: egui::emath::Numeric>(ui: &mut egui::Ui, label: &str, v: &mut [T; 3], speed: f64) {
    ui.horizontal(|ui| {
        let l = ui.label(label);
        for x in v.iter_mut() {
            ui.add(egui::DragValue::new(x).speed(speed)).labelled_by(l.id);
        }
    });
}

/// Widgets for every parameter of `specs`; returns the file parameter whose picker was
/// asked for, if one was.
pub fn params_editor<'a>(
    ui: &mut egui::Ui,
    specs: impl IntoIterator<Item = &'a Spec>,
    params: &mut Params,
) -> Option<FilePick> {
    let mut pick = None;
    for spec in specs {
        let Some(v) = params.get_mut(spec.key) else { continue };
        ui.push_id(spec.key, |ui| {
            if let Some(p) = param_widget(ui, spec, v) {
                pick = Some(p);
            }
        });
    }
    pick
}

fn param_widget(ui: &mut egui::Ui, spec: &Spec, v: &mut Value) -> Option<FilePick> {
    if spec.default == DefaultValue::Unset {
        // An optional parameter: given or not.
        let mut given = *v != Value::Unset;
        if ui.checkbox(&mut given, format!("{} given", spec.label)).changed() {
            *v = if given { spec.example.unwrap_or(spec.default).value() } else { Value::Unset };
        }
        if *v == Value::Unset {
            return None;
        }
    }
    let s = spec.slider;
    match (spec.ty, v) {
        (ParamType::Float(_), Value::Float(x)) => {
            ui.horizontal(|ui| {
                let l = ui.label(spec.label);
                let range = s.min as f32..=s.max as f32;
                // A parameter of a unit range (a roughness, VCM's alpha) is a slider; wider
                // ones are dragged.
                if s.max > s.min && s.max - s.min <= 1.0 {
                    ui.add(egui::Slider::new(x, range)).labelled_by(l.id);
                } else {
                    ui.add(egui::DragValue::new(x).speed(s.speed).range(range)).labelled_by(l.id);
                }
            });
        }
        (ParamType::Int { .. }, Value::Int(x)) => {
            ui.horizontal(|ui| {
                let l = ui.label(spec.label);
                let range = s.min as u64..=s.max as u64;
                ui.add(egui::DragValue::new(x).speed(s.speed).range(range)).labelled_by(l.id);
            });
        }
        (ParamType::Color, Value::Triple(c)) => {
            ui.horizontal(|ui| {
                ui.label(spec.label);
                // The button shows the colour through HSV; the round trip can move the last
                // bits, so the value is written back only when the user changed it.
                let mut shown = *c;
                if ui.color_edit_button_rgb(&mut shown).changed() {
                    *c = shown;
                }
            });
        }
        (ParamType::Radiance | ParamType::Point | ParamType::Direction, Value::Triple(t)) => {
            vec3(ui, spec.label, t, s.speed);
        }
        (ParamType::Bool, Value::Bool(b)) => {
            ui.checkbox(b, spec.label);
        }
        (ParamType::Choice(names), Value::Choice(c)) => {
            ui.horizontal(|ui| {
                egui::ComboBox::from_label(spec.label).selected_text(*c).show_ui(ui, |ui| {
                    for n in names {
                        ui.selectable_value(c, n, *n);
                    }
                });
            });
        }
        (ParamType::File, Value::File(f)) => {
            let mut pick = None;
            ui.horizontal(|ui| {
                ui.label(format!("{}: {}", spec.label, f.as_deref().unwrap_or("none")));
                if !spec.required {
                    if ui.button("Pick...").clicked() {
                        pick = Some(FilePick(spec.key));
                    }
                    if f.is_some() && ui.button("Clear").clicked() {
                        *f = None;
                    }
                }
            });
            return pick;
        }
        (ParamType::Coefficients, Value::Coefficients(c)) => coefficients(ui, c),
        (ParamType::Clip, Value::Clip(clip)) => {
            let mut clipped = clip.is_some();
            if ui.checkbox(&mut clipped, spec.label).changed() {
                *clip = clipped.then_some([[-0.5; 3], [0.5; 3]]);
            }
            if let Some([min, max]) = clip {
                vec3(ui, "Min", min, 0.01);
                vec3(ui, "Max", max, 0.01);
            }
        }
        (_, v) => {
            ui.label(format!("{}: {v:?}", spec.label));
        }
    }
    None
}

/// A quadric's ten coefficients A..J, with the presets.
fn coefficients(ui: &mut egui::Ui, c: &mut [f64; 10]) {
    ui.horizontal(|ui| {
        egui::ComboBox::from_label("Preset").selected_text("choose").show_ui(ui, |ui| {
            for (name, preset) in QUADRIC_PRESETS {
                if ui.selectable_label(false, name).clicked() {
                    *c = preset.as_array();
                }
            }
        });
    });
    egui::Grid::new("coefficients").num_columns(4).show(ui, |ui| {
        for (k, (name, v)) in COEFFICIENT_KEYS.iter().zip(c.iter_mut()).enumerate() {
            let l = ui.label(name.to_uppercase());
            ui.add(egui::DragValue::new(v).speed(0.005)).labelled_by(l.id);
            if k % 2 == 1 {
                ui.end_row();
            }
        }
    });
}
