//! The window's menu bar: File (new, open, recent, save, export, references), Edit (undo,
//! redo), View (the image views, overlays, exposure, the convergence plot) and Render
//! (pause, stop refining).

use super::*;

impl CausticApp {
    pub(super) fn menu(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.button("New").clicked() {
                    self.request(Pending::New);
                }
                if ui.button("Open...").clicked() {
                    self.request(Pending::Open(None));
                }
                ui.menu_button("Open recent", |ui| {
                    for r in self.recent.clone() {
                        if ui.button(&r).clicked() {
                            self.request(Pending::Open(Some(PathBuf::from(r))));
                        }
                    }
                });
                if ui.button("Save").clicked() {
                    self.save();
                }
                if ui.button("Save As...").clicked() {
                    self.dialog("save");
                }
                if ui.button("Export PNG / EXR...").clicked() {
                    self.dialog("export");
                }
                if ui.button("Load reference (EXR)...").clicked() {
                    self.dialog("reference");
                }
                if ui.button("Quit").clicked() {
                    self.request(Pending::Quit);
                }
            });
            ui.menu_button("Edit", |ui| {
                if ui.add_enabled(self.editor.can_undo(), egui::Button::new("Undo")).clicked() {
                    self.editor.undo();
                }
                if ui.add_enabled(self.editor.can_redo(), egui::Button::new("Redo")).clicked() {
                    self.editor.redo();
                }
            });
            ui.menu_button("View", |ui| {
                for (o, name) in [
                    (Overlay::None, "No overlay"),
                    (Overlay::EdgeMask, "AA edge mask"),
                    (Overlay::CausticDensity, "Photon density: caustic map"),
                    (Overlay::GlobalDensity, "Photon density: global map"),
                    (Overlay::PixelError, "Estimated error per pixel"),
                    (Overlay::SampleCount, "Samples per pixel (adaptive)"),
                ] {
                    ui.radio_value(&mut self.viewport.overlay, o, name);
                }
                ui.add(egui::Slider::new(&mut self.viewport.opacity, 0.0..=1.0).text("Overlay opacity"));
                ui.add(egui::Slider::new(&mut self.viewport.exposure, -6.0..=6.0).text("Exposure"));
                ui.separator();
                use crate::app::compare::ImageView;
                let has_reference = self.viewport.comparison.reference.is_some();
                let c = &mut self.viewport.comparison;
                for (v, name) in [
                    (ImageView::Render, "Render"),
                    (ImageView::Reference, "Reference"),
                    (ImageView::HeatMap, "relMSE heat map"),
                    (ImageView::Split, "Split: render | reference"),
                ] {
                    ui.add_enabled_ui(has_reference || v == ImageView::Render, |ui| {
                        ui.radio_value(&mut c.view, v, name);
                    });
                }
                ui.checkbox(&mut c.show_plot, "Convergence plot");
                ui.separator();
                if ui.button("Fit (F)").clicked() {
                    self.viewport.zoom = None;
                }
                if ui.button("1:1 (1)").clicked() {
                    self.viewport.zoom = Some(1.0);
                }
            });
            ui.menu_button("Render", |ui| {
                let paused = self.editor.session.progress().paused;
                if ui.button(if paused { "Resume (P)" } else { "Pause (P)" }).clicked() {
                    self.editor.toggle_pause();
                }
                ui.separator();
                ui.label("Stop refining");
                let mut stop = self.editor.stop_at;
                // A noise target is the scene's `noise` key, with any stop condition.
                let target = self.editor.doc.render.noise;
                let mut noise = target;
                if ui.radio(stop == StopAt::Never && target == 0.0, "never").clicked() {
                    (stop, noise) = (StopAt::Never, 0.0);
                }
                ui.horizontal(|ui| {
                    let at_noise = target > 0.0;
                    if ui.radio(at_noise, "at noise").on_hover_text(NOISE_TARGET_HELP).clicked() {
                        noise = self.stop_noise;
                    }
                    let mut percent = 100.0 * self.stop_noise;
                    let changed = ui
                        .add(egui::DragValue::new(&mut percent).range(0.01..=100.0).speed(0.05).suffix(" %"))
                        .changed();
                    if changed {
                        self.stop_noise = percent / 100.0;
                        if at_noise {
                            noise = self.stop_noise;
                        }
                    }
                });
                let samples = self.editor.doc.render.samples;
                ui.radio_value(&mut stop, StopAt::Samples, format!("at the scene's samples ({samples} spp)"));
                ui.horizontal(|ui| {
                    let timed = matches!(stop, StopAt::Seconds(_));
                    if ui.radio(timed, "after").clicked() {
                        stop = StopAt::Seconds(self.stop_seconds);
                    }
                    let changed = ui
                        .add(egui::DragValue::new(&mut self.stop_seconds).range(0.1..=86_400.0).suffix(" s"))
                        .changed();
                    if changed && timed {
                        stop = StopAt::Seconds(self.stop_seconds);
                    }
                });
                if stop != self.editor.stop_at {
                    self.editor.set_stop_at(stop);
                }
                if noise != target {
                    self.editor.edit(|d| d.render.noise = noise);
                }
                ui.separator();
                if ui.button("Restart").clicked() {
                    let d = self.editor.doc.clone();
                    self.editor.session.cancel();
                    self.editor.session.update(d);
                }
                if ui.button("Stop").clicked() {
                    self.editor.session.cancel();
                }
            });
            ui.menu_button("Help", |ui| {
                ui.label("caustic: a progressive, physically based ray tracer.");
                ui.label("Drag in the image to orbit, scroll to zoom. Ctrl+Z / Ctrl+Shift+Z undo and redo. P pauses and resumes the render.");
            });
        });
    }
}

/// What the noise target and the status bar's noise figure measure, and what they miss.
pub const NOISE_TARGET_HELP: &str = "Stops refining once the estimated relative error (the root of relMSE, \
as `caustic compare` measures it against a reference) is at or below this, after at least 16 passes. \
The estimate compares each pixel's latest block of samples with those before it (SPPM and VCM: \
its even iterations with its odd ones), scaled by the rate the image's error falls at. It cannot \
see error every sample shares: the blur of photon mapping, SPPM and VCM, or the noise of one set \
of photon maps.";
