//! The viewport: the session's progressive image as a texture, fitted to the panel, with an
//! overlay (edge mask or photon density) blended over it, and the camera orbit and zoom.

use super::editor::Editor;
use crate::core::integrator::photon::density::false_colour_log;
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
                self.texture = Some(ui.ctx().load_texture(
                    "render",
                    image,
                    egui::TextureOptions::LINEAR,
                ))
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
            editor.edit(|doc| orbit(doc, -d.x * 0.005, -d.y * 0.005));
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
            let c = &doc.camera;
            scene.camera = crate::core::camera::Camera::from_doc(c);
            editor.selected_object = scene.object_at(x, y);
        }
    }

    fn blend_overlay(&mut self, editor: &Editor, rgba: &mut [u8], w: usize, h: usize) {
        let layer: Option<Vec<u8>> = match self.overlay {
            Overlay::None => None,
            Overlay::EdgeMask => {
                let mask = editor.session.edge_mask();
                (mask.len() == w * h).then(|| {
                    mask.iter()
                        .flat_map(|&m| if m { [255, 40, 40] } else { [0, 0, 0] })
                        .collect()
                })
            }
            Overlay::CausticDensity | Overlay::GlobalDensity => {
                editor.session.photon_density().and_then(|d| {
                    let values = if self.overlay == Overlay::CausticDensity {
                        d.caustic
                    } else {
                        d.global
                    };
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
    let next = if pitched.normalize_or_zero().dot(up).abs() < 0.98 {
        pitched
    } else {
        yawed
    };
    c.position = (target + next).to_array();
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
