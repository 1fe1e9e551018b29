//! The viewport: the session's progressive image as a texture, fitted to the panel, with an
//! overlay (edge mask or photon density) blended over it, and the camera orbit and zoom.

use super::editor::Editor;
use crate::core::integrator::density_image::false_colour_log;
use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Overlay {
    None,
    EdgeMask,
    CausticDensity,
    GlobalDensity,
}

pub struct Viewport {
    texture: Option<egui::TextureHandle>,
    pub overlay: Overlay,
    pub opacity: f32,
    pub exposure: f32,
    /// The density range of the overlay legend (photons/m^2).
    pub legend: Option<(f32, f32)>,
    /// Frames drawn.
    pub frames: u64,
    /// The scene used to find the object under a click, with the objects and materials it
    /// was compiled from.
    picker: Option<(
        Vec<crate::core::scene::doc::ObjectDoc>,
        std::collections::BTreeMap<String, crate::core::scene::doc::MaterialDoc>,
        crate::core::scene::Scene,
    )>,
}

impl Default for Viewport {
    fn default() -> Self {
        Viewport {
            texture: None,
            overlay: Overlay::None,
            opacity: 0.6,
            exposure: 0.0,
            legend: None,
            frames: 0,
            picker: None,
        }
    }
}

impl Viewport {
    /// Draws the image and handles orbit (drag) and zoom (scroll) of the camera.
    pub fn show(&mut self, ui: &mut egui::Ui, editor: &mut Editor) {
        let snap = editor.session.snapshot(self.exposure);
        let (w, h) = (snap.width as usize, snap.height as usize);
        if w == 0 || h == 0 || snap.rgba.len() != w * h * 4 {
            return;
        }
        let mut rgba = snap.rgba;
        self.legend = None;
        self.blend_overlay(editor, &mut rgba, w, h);
        let image = egui::ColorImage::from_rgba_unmultiplied([w, h], &rgba);
        match &mut self.texture {
            Some(t) if t.size() == [w, h] => t.set(image, egui::TextureOptions::LINEAR),
            _ => {
                self.texture =
                    Some(ui.ctx().load_texture("render", image, egui::TextureOptions::LINEAR))
            }
        }
        let avail = ui.available_size();
        let scale = (avail.x / w as f32).min(avail.y / h as f32).max(0.05);
        let size = egui::vec2(w as f32 * scale, h as f32 * scale);
        let tex = self.texture.as_ref().expect("texture set above");
        let response = ui
            .centered_and_justified(|ui| {
                ui.add(egui::Image::new((tex.id(), size)).sense(egui::Sense::click_and_drag()))
            })
            .inner;
        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
        {
            let rel = (pos - response.rect.min) / scale;
            self.pick(editor, rel.x, rel.y);
        }
        if response.dragged() {
            let d = response.drag_delta();
            let shift = ui.input(|i| i.modifiers.shift);
            if shift || response.dragged_by(egui::PointerButton::Middle) {
                editor.edit(|doc| pan(doc, -d.x / size.y, d.y / size.y));
            } else {
                editor.edit(|doc| orbit(doc, -d.x * 0.005, -d.y * 0.005));
            }
        }
        if let Some((lo, hi)) = self.legend {
            legend(ui, response.rect, lo, hi);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                editor.edit(|doc| dolly(doc, (-scroll * 0.002).exp()));
            }
        }
        self.frames += 1;
    }

    /// Selects the object under film position (x, y). The picking scene is compiled on the
    /// UI thread on the first click after a geometry edit (camera moves only move its camera).
    fn pick(&mut self, editor: &mut Editor, x: f32, y: f32) {
        let doc = &editor.doc;
        let stale = self.picker.as_ref().is_none_or(|(objects, materials, _)| {
            objects != &doc.objects || materials != &doc.materials
        });
        if stale {
            let mut d = doc.clone();
            d.render.integrator = crate::core::scene::IntegratorKind::Whitted;
            match crate::core::scene::Scene::compile(&d, &editor.base_dir) {
                Ok(scene) => {
                    self.picker = Some((doc.objects.clone(), doc.materials.clone(), scene))
                }
                Err(_) => return,
            }
        }
        if let Some((_, _, scene)) = &mut self.picker {
            scene.camera = crate::core::scene::compile::camera_from_doc(&doc.camera);
            editor.selected_object = scene.object_at(x, y);
        }
    }

    fn blend_overlay(&mut self, editor: &Editor, rgba: &mut [u8], w: usize, h: usize) {
        let layer: Option<Vec<u8>> = match self.overlay {
            Overlay::None => None,
            Overlay::EdgeMask => {
                let mask = editor.session.edge_mask();
                (mask.len() == w * h).then(|| {
                    mask.iter().flat_map(|&m| if m { [255, 40, 40] } else { [0, 0, 0] }).collect()
                })
            }
            Overlay::CausticDensity | Overlay::GlobalDensity => {
                editor.session.photon_density().and_then(|d| {
                    let values =
                        if self.overlay == Overlay::CausticDensity { d.caustic } else { d.global };
                    if values.len() != w * h {
                        return None;
                    }
                    let max = values.iter().fold(0.0f32, |m, &v| m.max(v));
                    let hi = 10f32.powf(max.max(1.0).log10().ceil());
                    let lo = hi * 1e-4;
                    self.legend = Some((lo, hi));
                    Some(false_colour_log(&values, lo, hi))
                })
            }
        };
        if let Some(layer) = layer {
            let a = self.opacity.clamp(0.0, 1.0);
            for (px, c) in rgba.chunks_exact_mut(4).zip(layer.chunks_exact(3)) {
                if self.overlay == Overlay::EdgeMask && c == [0, 0, 0] {
                    continue;
                }
                for k in 0..3 {
                    px[k] = (px[k] as f32 * (1.0 - a) + c[k] as f32 * a) as u8;
                }
            }
        }
    }
}

/// Turns the camera around its look-at point (yaw about up, then pitch).
pub fn orbit(doc: &mut crate::core::scene::SceneDoc, yaw: f32, pitch: f32) {
    let c = &mut doc.camera;
    let target = Vec3::from(c.look_at);
    let up = Vec3::from(c.up).normalize_or_zero();
    let offset = Vec3::from(c.position) - target;
    let yawed = glam::Quat::from_axis_angle(up, yaw) * offset;
    let right = yawed.cross(up).normalize_or_zero();
    let pitched = glam::Quat::from_axis_angle(right, pitch) * yawed;
    // Keep away from the poles, where up and the view direction would become parallel.
    let next = if pitched.normalize_or_zero().dot(up).abs() < 0.98 { pitched } else { yawed };
    c.position = (target + next).to_array();
}

/// Slides the camera and its look-at point sideways and up, by fractions of the view's
/// height at the look-at distance.
pub fn pan(doc: &mut crate::core::scene::SceneDoc, right: f32, up: f32) {
    let c = &mut doc.camera;
    let (pos, target) = (Vec3::from(c.position), Vec3::from(c.look_at));
    let forward = (target - pos).normalize_or_zero();
    let r = forward.cross(Vec3::from(c.up)).normalize_or_zero();
    let u = r.cross(forward);
    let height = 2.0 * (target - pos).length() * (c.fov_y.to_radians() * 0.5).tan();
    let shift = (r * right + u * up) * height;
    c.position = (pos + shift).to_array();
    c.look_at = (target + shift).to_array();
}

/// A colour bar for the density overlay in the viewport's corner, labelled per decade.
fn legend(ui: &egui::Ui, rect: egui::Rect, lo: f32, hi: f32) {
    let painter = ui.painter_at(rect);
    let (w, h) = (14.0, (rect.height() * 0.5).min(220.0));
    let x0 = rect.right() - w - 70.0;
    let y0 = rect.top() + 12.0;
    painter.rect_filled(
        egui::Rect::from_min_size(egui::pos2(x0 - 6.0, y0 - 6.0), egui::vec2(w + 72.0, h + 28.0)),
        4.0,
        egui::Color32::from_black_alpha(160),
    );
    let steps = 64;
    for k in 0..steps {
        let t = 1.0 - k as f32 / (steps - 1) as f32;
        let [r, g, b] = crate::core::color::false_colour(t);
        let y = y0 + h * k as f32 / steps as f32;
        painter.rect_filled(
            egui::Rect::from_min_size(egui::pos2(x0, y), egui::vec2(w, h / steps as f32 + 1.0)),
            0.0,
            egui::Color32::from_rgb(r, g, b),
        );
    }
    let (l0, l1) = (lo.log10(), hi.log10());
    let mut d = l0.ceil() as i32;
    while d as f32 <= l1 {
        let t = (d as f32 - l0) / (l1 - l0);
        let y = y0 + (1.0 - t) * h;
        painter.text(
            egui::pos2(x0 + w + 4.0, y),
            egui::Align2::LEFT_CENTER,
            format!("1e{d}"),
            egui::FontId::proportional(11.0),
            egui::Color32::WHITE,
        );
        d += 1;
    }
    painter.text(
        egui::pos2(x0, y0 + h + 4.0),
        egui::Align2::LEFT_TOP,
        "photons/m^2",
        egui::FontId::proportional(11.0),
        egui::Color32::WHITE,
    );
}

/// Moves the camera towards (factor < 1) or away from its look-at point.
pub fn dolly(doc: &mut crate::core::scene::SceneDoc, factor: f32) {
    let c = &mut doc.camera;
    let target = Vec3::from(c.look_at);
    let offset = (Vec3::from(c.position) - target) * factor.clamp(0.5, 2.0);
    if offset.length() > 1e-3 {
        c.position = (target + offset).to_array();
    }
}
