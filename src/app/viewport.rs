//! The viewport: the session's progressive image as a texture with an overlay (edge mask,
//! photon density, the estimated error per pixel or adaptive sampling's sample counts)
//! blended over it; an image view like an HDR viewer's (fit, 1:1, up to 32x
//! with crisp pixels, panned by the middle button or Alt-drag, zoomed by Ctrl-scroll) and a
//! pixel inspector under the cursor; the camera's orbit, pan and dolly on the other gestures.

use super::compare::{Comparison, ImageView};
use super::editor::Editor;
use crate::core::integrator::density_image::false_colour_log;
use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Overlay {
    None,
    EdgeMask,
    CausticDensity,
    GlobalDensity,
    /// Each pixel's estimated share of relMSE (`noise::pixel_errors`).
    PixelError,
    /// Each pixel's uniform samples (adaptive sampling's choice).
    SampleCount,
}

/// An overlay's colour scale: its range (log) and what it measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Legend {
    pub lo: f32,
    pub hi: f32,
    pub unit: &'static str,
}

pub struct Viewport {
    texture: Option<egui::TextureHandle>,
    pub overlay: Overlay,
    pub opacity: f32,
    pub exposure: f32,
    /// The overlay's colour scale, when it has one.
    pub legend: Option<Legend>,
    /// Frames drawn.
    pub frames: u64,
    /// Screen pixels per image pixel; None fits the image to the panel.
    pub zoom: Option<f32>,
    /// The image position (in image pixels) at the view's centre when zoomed.
    pub centre: egui::Vec2,
    /// The image pixel under the cursor, for the inspector.
    pub hovered: Option<(u32, u32)>,
    /// Where the view was drawn in the last frame (points).
    pub area: egui::Rect,
    /// The reference, the view switch and the convergence record.
    pub comparison: Comparison,
    /// Finds the object under a click, off the UI thread.
    pub picker: super::picker::Picker,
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
            zoom: None,
            centre: egui::Vec2::ZERO,
            hovered: None,
            area: egui::Rect::NOTHING,
            comparison: Comparison::default(),
            picker: super::picker::Picker::new(),
        }
    }
}

impl Viewport {
    /// Largest zoom: 32 screen pixels per image pixel.
    pub const MAX_ZOOM: f32 = 32.0;

    /// Zooms by `factor` about image position `at` (kept under the same screen point), from
    /// the current scale `scale` (screen pixels per image pixel), clamped between the fit and
    /// 32x.
    pub fn zoom_about(&mut self, factor: f32, at: egui::Vec2, scale: f32, fit: f32) {
        let next = (scale * factor).clamp(fit.min(1.0), Self::MAX_ZOOM);
        // The point `at` stays put: centre' = at - (at - centre) * scale / next.
        self.centre = at - (at - self.centre) * (scale / next);
        self.zoom = Some(next);
    }

    /// Draws the frame's snapshot of the image and handles the view's and the camera's
    /// gestures.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        editor: &mut Editor,
        snap: crate::core::session::Snapshot,
    ) {
        match self.picker.poll() {
            Some(Ok(object)) => editor.selected_object = object,
            Some(Err(e)) => editor.error = Some(e),
            None => {}
        }
        if self.picker.waiting > 0 {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(16));
        }
        let (w, h) = (snap.width as usize, snap.height as usize);
        if w == 0 || h == 0 || snap.rgba.len() != w * h * 4 {
            return;
        }
        let mut rgba = snap.rgba;
        self.legend = None;
        self.blend_overlay(editor, &mut rgba, w, h);
        if let Some(view) =
            self.comparison.view_pixels(&rgba, &snap.linear, w as u32, h as u32, self.exposure)
        {
            rgba = view;
        }
        let image = egui::ColorImage::from_rgba_unmultiplied([w, h], &rgba);
        let (area, response) =
            ui.allocate_exact_size(ui.available_size(), egui::Sense::click_and_drag());
        self.area = area;
        let ppp = ui.ctx().pixels_per_point();
        let (iw, ih) = (w as f32, h as f32);
        // Screen pixels per image pixel that fit the image in the panel.
        let fit = (area.width() * ppp / iw).min(area.height() * ppp / ih).max(0.01);
        if self.zoom.is_none() {
            self.centre = egui::vec2(iw, ih) * 0.5;
        }
        let scale = self.zoom.unwrap_or(fit);
        // Crisp pixels when magnified, smooth when shrunk.
        let filter =
            if scale >= 1.0 { egui::TextureOptions::NEAREST } else { egui::TextureOptions::LINEAR };
        match &mut self.texture {
            Some(t) if t.size() == [w, h] => t.set(image, filter),
            _ => self.texture = Some(ui.ctx().load_texture("render", image, filter)),
        }
        let points = scale / ppp;
        let rect = egui::Rect::from_min_size(
            area.center() - self.centre * points,
            egui::vec2(iw, ih) * points,
        );
        let tex = self.texture.as_ref().expect("texture set above");
        let painter = ui.painter_at(area);
        let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
        painter.image(tex.id(), rect, uv, egui::Color32::WHITE);
        let to_image = |pos: egui::Pos2| (pos - rect.min) / points;

        self.hovered = response.hover_pos().and_then(|pos| {
            let p = to_image(pos);
            (p.x >= 0.0 && p.y >= 0.0 && p.x < iw && p.y < ih).then_some((p.x as u32, p.y as u32))
        });
        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
        {
            let p = to_image(pos);
            if p.x >= 0.0 && p.y >= 0.0 && p.x < iw && p.y < ih {
                self.pick(editor, p.x, p.y);
            }
        }
        let (alt, shift) = ui.input(|i| (i.modifiers.alt, i.modifiers.shift));
        let split = self.comparison.view == ImageView::Split && self.comparison.reference.is_some();
        let divider_x = rect.left() + self.comparison.divider * rect.width();
        if split {
            painter.vline(divider_x, rect.y_range(), egui::Stroke::new(1.5, egui::Color32::WHITE));
        }
        let on_divider = split
            && ui
                .input(|i| i.pointer.press_origin())
                .is_some_and(|o| (o.x - divider_x).abs() < 6.0);
        if response.dragged() {
            let d = response.drag_delta();
            if on_divider {
                if let Some(pos) = response.interact_pointer_pos() {
                    self.comparison.divider =
                        ((pos.x - rect.left()) / rect.width()).clamp(0.0, 1.0);
                }
            } else if response.dragged_by(egui::PointerButton::Middle) || alt {
                // The view pans; the camera stays.
                self.zoom = Some(scale);
                self.centre -= d / points;
            } else if shift {
                editor.edit(|doc| pan(doc, -d.x / rect.height(), d.y / rect.height()));
            } else {
                editor.edit(|doc| orbit(doc, -d.x * 0.005, -d.y * 0.005));
            }
        }
        if response.hovered() {
            // egui turns Ctrl+scroll (and a pinch) into a zoom factor, a plain scroll into a
            // scroll delta: the first zooms the view, the second dollies the camera.
            let (zoom, scroll) = ui.input(|i| (i.zoom_delta(), i.smooth_scroll_delta.y));
            if zoom != 1.0 {
                let at = response.hover_pos().map_or(self.centre, to_image);
                self.zoom_about(zoom, at, scale, fit);
            } else if scroll != 0.0 {
                editor.edit(|doc| dolly(doc, (-scroll * 0.002).exp()));
            }
        }
        self.view_keys(ui, scale, fit);
        if let Some(l) = self.legend {
            legend(ui, area, l.lo, l.hi);
        }
        if let Some((x, y)) = self.hovered
            && let Some(info) = editor.session.pixel(x, y)
        {
            inspector(ui, area, x, y, &info);
        }
        self.frames += 1;
    }

    /// F fits the image, 1 shows it 1:1, + and - zoom in steps of two (unless a text field
    /// takes the keys).
    fn view_keys(&mut self, ui: &egui::Ui, scale: f32, fit: f32) {
        if ui.ctx().egui_wants_keyboard_input() {
            return;
        }
        let (f, one, plus, minus) = ui.input(|i| {
            (
                i.key_pressed(egui::Key::F),
                i.key_pressed(egui::Key::Num1),
                i.key_pressed(egui::Key::Plus) || i.key_pressed(egui::Key::Equals),
                i.key_pressed(egui::Key::Minus),
            )
        });
        if f {
            self.zoom = None;
        }
        if one {
            self.zoom = Some(1.0);
        }
        let centre = self.centre;
        if plus {
            self.zoom_about(2.0, centre, scale, fit);
        }
        if minus {
            self.zoom_about(0.5, centre, scale, fit);
        }
    }

    /// Asks the picking thread for the object under film position (x, y); the answer
    /// selects it a frame or more later (`show` polls).
    fn pick(&mut self, editor: &Editor, x: f32, y: f32) {
        self.picker.pick(&editor.doc, &editor.base_dir, x, y);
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
                    Some(self.log_layer(&values, 1e-4, "photons/m^2"))
                })
            }
            Overlay::PixelError => {
                let errors = editor.session.pixel_errors();
                (errors.len() == w * h).then(|| {
                    let values: Vec<f32> = errors.iter().map(|e| e.unwrap_or(0.0)).collect();
                    self.log_layer(&values, 1e-5, "relMSE per pixel")
                })
            }
            Overlay::SampleCount => {
                let counts = editor.session.film_counts();
                (counts.len() == w * h).then(|| {
                    let values: Vec<f32> = counts.iter().map(|&c| c as f32).collect();
                    self.log_layer(&values, 1e-2, "samples per pixel")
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

impl Viewport {
    /// `values` in false colour on a log scale from the decade above their maximum down by
    /// `span`, with that scale as the legend.
    fn log_layer(&mut self, values: &[f32], span: f32, unit: &'static str) -> Vec<u8> {
        let max = values.iter().copied().filter(|v| v.is_finite()).fold(0.0f32, f32::max);
        let hi = 10f32.powf(max.max(1e-30).log10().ceil());
        let lo = hi * span;
        self.legend = Some(Legend { lo, hi, unit });
        false_colour_log(values, lo, hi)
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

/// The pixel inspector: the hovered pixel's value, samples, error, edge mask and photon
/// densities, in the viewport's lower left corner.
fn inspector(
    ui: &egui::Ui,
    area: egui::Rect,
    x: u32,
    y: u32,
    info: &crate::core::session::PixelInfo,
) {
    let m = info.mean();
    let mut lines = vec![
        format!("pixel ({x}, {y})"),
        format!("RGB {:.4} {:.4} {:.4}", m.x, m.y, m.z),
        format!("{} samples ({} anti-aliasing)", info.samples.count, info.aa_samples),
    ];
    if let Some(e) = info.standard_error() {
        lines.push(format!("std. error {:.4} {:.4} {:.4}", e.x, e.y, e.z));
    }
    lines.push(format!("edge mask: {}", if info.edge { "yes (AA samples added)" } else { "no" }));
    if let Some((c, g)) = info.density {
        lines.push(format!("photons/m^2: caustic {c:.3e}, global {g:.3e}"));
    }
    egui::Area::new(egui::Id::unique("pixel inspector"))
        .fixed_pos(egui::pos2(area.left() + 8.0, area.bottom() - 8.0))
        .pivot(egui::Align2::LEFT_BOTTOM)
        .interactable(false)
        .show(ui.ctx(), |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                let text = egui::RichText::new(lines.join("\n")).monospace();
                ui.add(egui::Label::new(text).wrap_mode(egui::TextWrapMode::Extend));
            });
        });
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
