//! The window: menu bar, side panel, status bar and viewport; file dialogs off the UI
//! thread; confirmation before unsaved edits are dropped; a recovery file offered at start;
//! undo and redo with keyboard shortcuts; errors shown in the window, never fatal.

mod menu;

use super::editor::{Editor, StopAt, default_recovery_path};
use super::panels::{FileOwner, FileRequest, side_panel};
use super::viewport::{Overlay, Viewport};
use crate::core::describe::Value;
use crate::core::image_io::write_image;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, Sender, channel};

/// What a file dialog was opened for.
enum Chosen {
    Open(PathBuf),
    SaveAs(PathBuf),
    Export(PathBuf),
    File(FileRequest, PathBuf),
    /// A scene file read and compiled on a loader thread.
    Loaded(PathBuf, Box<Result<(crate::core::scene::SceneDoc, crate::core::scene::Scene), String>>),
    /// A reference image, read on the dialog's thread.
    Reference(Result<super::compare::Reference, String>),
}

/// Where dialog and loader threads send what they found; a send wakes the window, which
/// may be drawing no frames (render finished or paused).
#[derive(Clone)]
struct Mailbox {
    tx: Sender<Chosen>,
    ctx: Option<egui::Context>,
}

impl Mailbox {
    fn send(&self, chosen: Chosen) {
        let _ = self.tx.send(chosen);
        if let Some(ctx) = &self.ctx {
            ctx.request_repaint();
        }
    }
}

/// An action waiting for the user to confirm dropping unsaved edits.
#[derive(Clone, Debug, PartialEq)]
enum Pending {
    New,
    Open(Option<PathBuf>),
    Quit,
}

pub struct CausticApp {
    pub editor: Editor,
    pub viewport: Viewport,
    dialogs: (Sender<Chosen>, Receiver<Chosen>),
    /// The window's context once known, for threads to wake it.
    ctx: Option<egui::Context>,
    /// The render has asked for a frame since this one began (it asks once a frame).
    repaint_asked: std::sync::Arc<std::sync::atomic::AtomicBool>,
    pending: Option<Pending>,
    recovery_offer: Option<PathBuf>,
    recent: Vec<String>,
    quitting: bool,
    /// Messages shown briefly in the status bar.
    pub notice: Option<String>,
    /// With CAUSTIC_PROFILE_UI set: the frame times, reported to stderr.
    frame_profile: Option<super::frame_profile::FrameProfile>,
    /// The time the "stop after" field offers, in seconds.
    stop_seconds: f32,
    /// The relative error "Stop refining at noise" sets.
    stop_noise: f32,
    /// Scene files being read and compiled.
    loading: usize,
    /// The command line's (scene, reference): the reference is taken once that scene has
    /// loaded (and not if it fails).
    reference_after_load: Option<(PathBuf, PathBuf)>,
}

const RECENT_KEY: &str = "caustic.recent";

impl CausticApp {
    pub fn new(
        cc: &eframe::CreationContext<'_>,
        scene: Option<PathBuf>,
        reference: Option<PathBuf>,
    ) -> CausticApp {
        let recent = cc
            .storage
            .and_then(|s| s.get_string(RECENT_KEY))
            .map(|v| v.lines().map(str::to_string).collect())
            .unwrap_or_default();
        let mut app = CausticApp::with_editor(Editor::default_scene());
        app.ctx = Some(cc.egui_ctx.clone());
        app.recent = recent;
        let recovery = default_recovery_path();
        if let Some(r) = &recovery
            && r.exists()
        {
            app.offer_recovery(r);
        }
        app.editor.recovery_path = recovery;
        match (scene, reference) {
            (Some(path), Some(r)) => app.open_with_reference(&path, &r),
            (Some(path), None) => app.open(&path),
            (None, Some(r)) => app.use_reference(super::compare::load_reference(&r)),
            (None, None) => {}
        }
        app
    }

    /// An app over an editor, without a window (tests drive it with egui_kittest).
    pub fn with_editor(editor: Editor) -> CausticApp {
        CausticApp {
            editor,
            viewport: Viewport::default(),
            dialogs: channel(),
            ctx: None,
            repaint_asked: Default::default(),
            pending: None,
            recovery_offer: None,
            recent: Vec::new(),
            quitting: false,
            notice: None,
            frame_profile: super::frame_profile::FrameProfile::from_env(),
            stop_seconds: 60.0,
            stop_noise: 0.01,
            loading: 0,
            reference_after_load: None,
        }
    }

    /// Shows the "Recover unsaved work?" window for the scene kept in `recovery` (the render
    /// goes on behind it).
    pub fn offer_recovery(&mut self, recovery: &Path) {
        self.recovery_offer = Some(recovery.to_path_buf());
    }

    /// Whether the recovery window is showing.
    pub fn recovery_offered(&self) -> bool {
        self.recovery_offer.is_some()
    }

    fn mailbox(&self) -> Mailbox {
        Mailbox { tx: self.dialogs.0.clone(), ctx: self.ctx.clone() }
    }

    /// Opens a scene file, then takes `reference` into the comparison views once it is in
    /// (the command line's `--reference`).
    pub fn open_with_reference(&mut self, scene: &Path, reference: &Path) {
        self.open(scene);
        self.reference_after_load = Some((scene.to_path_buf(), reference.to_path_buf()));
    }

    /// Opens a scene file: read and compiled (meshes, textures, BVH) on a loader thread, so
    /// the window keeps drawing; the current scene stays until it has loaded, and stays for
    /// good if it fails.
    pub fn open(&mut self, path: &Path) {
        let mailbox = self.mailbox();
        let path = path.to_path_buf();
        self.loading += 1;
        self.notice = Some(format!("loading {}", path.display()));
        std::thread::spawn(move || {
            let loaded = crate::core::scene::load_scene(&path).map_err(|e| e.to_string());
            mailbox.send(Chosen::Loaded(path, Box::new(loaded)));
        });
    }

    /// Takes the unsaved work kept in `recovery` (its paths resolve as the default scene's;
    /// the session compiles it on its own thread).
    fn recover(&mut self, recovery: &Path) {
        match crate::core::scene::load_scene_doc(recovery) {
            Ok((doc, _)) => {
                let (keep, stop_at) = (self.editor.recovery_path.clone(), self.editor.stop_at);
                self.editor = Editor::new(doc, None, crate::core::scene::default_scene_dir());
                self.editor.dirty = true;
                self.editor.recovery_path = keep;
                self.editor.set_stop_at(stop_at);
            }
            Err(e) => self.editor.error = Some(e.to_string()),
        }
    }

    /// Scene files being loaded.
    pub fn loading(&self) -> usize {
        self.loading
    }

    fn loaded(
        &mut self,
        path: &Path,
        loaded: Result<(crate::core::scene::SceneDoc, crate::core::scene::Scene), String>,
    ) {
        self.loading = self.loading.saturating_sub(1);
        self.notice = None;
        let waiting_for = self.reference_after_load.take_if(|(scene, _)| scene == path);
        if self.editor.opened(path, loaded) {
            let p = path.display().to_string();
            self.recent.retain(|r| r != &p);
            self.recent.insert(0, p);
            self.recent.truncate(8);
            self.viewport.comparison = Default::default();
            // The command line's reference, for this scene only (not if it failed to load).
            if let Some((_, r)) = waiting_for {
                self.use_reference(super::compare::load_reference(&r));
            }
        }
    }

    fn dialog(&self, kind: &'static str) {
        let mailbox = self.mailbox();
        let dir = self.editor.base_dir.clone();
        std::thread::spawn(move || {
            let d = rfd::FileDialog::new().set_directory(&dir);
            let chosen = match kind {
                "open" => d.add_filter("scene", &["toml"]).pick_file().map(Chosen::Open),
                "save" => d.add_filter("scene", &["toml"]).save_file().map(Chosen::SaveAs),
                "export" => d.add_filter("image", &["png", "exr"]).save_file().map(Chosen::Export),
                "reference" => d
                    .add_filter("image", &["exr", "png"])
                    .pick_file()
                    .map(|p| Chosen::Reference(super::compare::load_reference(&p))),
                _ => None,
            };
            if let Some(c) = chosen {
                mailbox.send(c);
            }
        });
    }

    fn file_dialog(&self, request: FileRequest) {
        let mailbox = self.mailbox();
        let dir = self.editor.base_dir.clone();
        let extensions: &[&str] = match request.owner {
            FileOwner::Material(_) => &["png", "jpg", "jpeg"],
            FileOwner::Environment => &["exr", "hdr", "png", "jpg", "jpeg"],
        };
        std::thread::spawn(move || {
            if let Some(p) = rfd::FileDialog::new()
                .set_directory(&dir)
                .add_filter("image", extensions)
                .pick_file()
            {
                mailbox.send(Chosen::File(request, p));
            }
        });
    }

    /// Writes the current image: PNG (sRGB) or EXR (linear) by extension.
    pub fn export(&mut self, path: &Path) {
        let film = self.editor.session.film();
        match write_image(path, film.width, film.height, &film.image(), self.viewport.exposure) {
            Ok(()) => self.notice = Some(format!("exported {}", path.display())),
            Err(e) => self.editor.error = Some(e),
        }
    }

    /// Takes a loaded reference for the comparison views, or shows why it cannot.
    pub fn use_reference(&mut self, loaded: Result<super::compare::Reference, String>) {
        let (w, h) = (self.editor.doc.camera.width, self.editor.doc.camera.height);
        match loaded.and_then(|r| {
            let name = r.path.display().to_string();
            self.viewport.comparison.set_reference(r, w, h).map(|()| name)
        }) {
            Ok(name) => {
                self.notice = Some(format!("reference {name}"));
                self.viewport.comparison.view = super::compare::ImageView::Split;
            }
            Err(e) => self.editor.error = Some(e),
        }
    }

    fn save(&mut self) {
        match self.editor.path.clone() {
            Some(p) => match self.editor.save_as(&p) {
                Ok(()) => self.notice = Some(format!("saved {}", p.display())),
                Err(e) => self.editor.error = Some(e),
            },
            None => self.dialog("save"),
        }
    }

    fn request(&mut self, action: Pending) {
        if self.editor.dirty {
            self.pending = Some(action);
        } else {
            self.perform(action);
        }
    }

    fn perform(&mut self, action: Pending) {
        match action {
            Pending::New => {
                let (recovery, stop_at) = (self.editor.recovery_path.clone(), self.editor.stop_at);
                self.editor = Editor::default_scene();
                self.editor.recovery_path = recovery;
                self.editor.set_stop_at(stop_at);
            }
            Pending::Open(Some(p)) => self.open(&p),
            Pending::Open(None) => self.dialog("open"),
            Pending::Quit => self.quitting = true,
        }
    }

    fn handle_dialogs(&mut self) {
        while let Ok(c) = self.dialogs.1.try_recv() {
            match c {
                Chosen::Open(p) => self.open(&p),
                Chosen::Loaded(p, loaded) => self.loaded(&p, *loaded),
                Chosen::SaveAs(p) => {
                    let p = if p.extension().is_none() { p.with_extension("toml") } else { p };
                    match self.editor.save_as(&p) {
                        Ok(()) => self.notice = Some(format!("saved {}", p.display())),
                        Err(e) => self.editor.error = Some(e),
                    }
                }
                Chosen::Export(p) => self.export(&p),
                Chosen::Reference(loaded) => self.use_reference(loaded),
                Chosen::File(request, p) => {
                    let file = Value::File(Some(p.to_string_lossy().to_string()));
                    self.editor.edit(|d| {
                        let params = match &request.owner {
                            FileOwner::Material(name) => {
                                d.materials.get_mut(name).map(|m| &mut m.params)
                            }
                            FileOwner::Environment => d.environment.as_mut().map(|e| &mut e.params),
                        };
                        if let Some(params) = params
                            && params.get(request.key).is_some()
                        {
                            params.set(request.key, file);
                            if request.key == "image" {
                                params.set("color", Value::Unset);
                            }
                        }
                    });
                }
            }
        }
    }

    fn shortcuts(&mut self, ui: &mut egui::Ui) {
        use egui::{Key, KeyboardShortcut, Modifiers};
        let pressed = |m: Modifiers, k: Key| {
            ui.input_mut(|i| i.consume_shortcut(&KeyboardShortcut::new(m, k)))
        };
        let shift = Modifiers::COMMAND | Modifiers::SHIFT;
        if pressed(shift, Key::Z) {
            self.editor.redo();
        }
        if pressed(Modifiers::COMMAND, Key::Z) {
            self.editor.undo();
        }
        if pressed(Modifiers::COMMAND, Key::S) {
            self.save();
        }
        if pressed(Modifiers::COMMAND, Key::O) {
            self.request(Pending::Open(None));
        }
        if pressed(Modifiers::COMMAND, Key::N) {
            self.request(Pending::New);
        }
        if pressed(Modifiers::COMMAND, Key::Q) {
            self.request(Pending::Quit);
        }
        // P holds or resumes the render, unless a text field is being typed in.
        if !ui.ctx().egui_wants_keyboard_input() && pressed(Modifiers::NONE, Key::P) {
            self.editor.toggle_pause();
        }
    }

    fn status(&mut self, ui: &mut egui::Ui, p: &crate::core::session::Progress) {
        let st = self.editor.session.stats();
        let latest = self.viewport.comparison.latest().copied();
        let noise = latest
            .and_then(|l| l.estimated)
            .map(|e| format!("| noise ±{:.2}% (relMSE {e:.1e})", 100.0 * e.sqrt()));
        let reference = latest
            .and_then(|l| l.rel_mse)
            .map_or(String::new(), |e| format!(" | relMSE vs reference {e:.2e}"));
        let pass = if p.paused { "Paused".to_string() } else { format!("{:?}", p.pass) };
        ui.horizontal(|ui| {
            ui.label(format!(
                "{pass} | {} spp | {:.1} s | {:.2} Mrays/s",
                p.spp,
                p.elapsed.as_secs_f64(),
                p.rays_per_second / 1e6,
            ));
            if let Some(n) = noise {
                ui.label(n).on_hover_text(menu::NOISE_TARGET_HELP);
            }
            ui.label(format!("{reference} | edges {}", st.edge_pixels));
            if let Some(share) = st.adaptive_share {
                ui.label(format!("| adaptive: {:.0}% of pixels a pass", 100.0 * share));
            }
            if let Some(t) = &st.textures {
                ui.label(format!("| textures {:.1} MiB", t.mebibytes()))
                    .on_hover_text(format!("textures: {t}"));
            }
            if !st.skipped.is_empty() {
                let skipped: Vec<String> = st.skipped.iter().map(|s| s.to_string()).collect();
                ui.label(format!("| skipped: {}", skipped.join("; ")))
                    .on_hover_text(st.report.lines().join("\n"));
            }
            if let Some(l) = self.viewport.legend {
                ui.label(format!("| overlay {:.0e} .. {:.0e} {} (log)", l.lo, l.hi, l.unit));
            }
            if let Some(n) = &self.notice {
                ui.label(format!("| {n}"));
            }
        });
    }

    fn dialogs_windows(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        if let Some(err) =
            self.editor.error.clone().or_else(|| self.editor.session.progress().error)
        {
            egui::Window::new("Problem").collapsible(false).show(&ctx, |ui| {
                ui.label(&err);
                if ui.button("OK").clicked() {
                    self.editor.error = None;
                }
            });
        }
        if let Some(action) = self.pending.clone() {
            egui::Window::new("Unsaved changes").collapsible(false).show(&ctx, |ui| {
                ui.label("The scene has unsaved changes.");
                ui.horizontal(|ui| {
                    if ui.button("Save").clicked() {
                        self.save();
                        self.pending = None;
                        if !self.editor.dirty {
                            self.perform(action.clone());
                        }
                    }
                    if ui.button("Discard").clicked() {
                        self.pending = None;
                        self.editor.dirty = false;
                        self.perform(action.clone());
                    }
                    if ui.button("Cancel").clicked() {
                        self.pending = None;
                    }
                });
            });
        }
        if let Some(r) = self.recovery_offer.clone() {
            egui::Window::new("Recover unsaved work?").collapsible(false).show(&ctx, |ui| {
                ui.label(format!("A scene with unsaved edits was kept in {}.", r.display()));
                ui.horizontal(|ui| {
                    if ui.button("Recover").clicked() {
                        self.recover(&r);
                        self.recovery_offer = None;
                    }
                    if ui.button("Discard").clicked() {
                        let _ = std::fs::remove_file(&r);
                        self.recovery_offer = None;
                    }
                });
            });
        }
    }

    /// The whole UI for one frame (eframe calls it; tests call it through kittest).
    pub fn show(&mut self, ui: &mut egui::Ui) {
        if self.ctx.is_none() {
            self.ctx = Some(ui.ctx().clone());
        }
        // A change of the render from now on asks for the next frame.
        self.repaint_asked.store(false, std::sync::atomic::Ordering::Release);
        self.handle_dialogs();
        self.shortcuts(ui);
        // One snapshot a frame, taken before anything is drawn: the status bar, the
        // convergence record and the image all show it.
        let snap = self.editor.session.snapshot(self.viewport.exposure);
        let shown = snap.progress.clone();
        let p = &snap.progress;
        self.viewport.comparison.record(
            (p.generation, p.spp, p.elapsed.as_secs_f64()),
            (snap.width, snap.height),
            &snap.linear,
            snap.noise,
        );
        let dropped: Vec<PathBuf> = ui.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .filter(|p| !p.as_os_str().is_empty())
                .collect()
        });
        for p in dropped {
            match p.extension().and_then(|e| e.to_str()) {
                Some("toml") => self.request(Pending::Open(Some(p))),
                Some("obj") => self.editor.add_mesh(&p),
                _ => {
                    self.editor.error =
                        Some(format!("{}: drop a .toml scene or an .obj mesh", p.display()))
                }
            }
        }
        egui::Panel::top("menu").show(ui, |ui| self.menu(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status(ui, &shown));
        egui::Panel::left("scene").resizable(true).default_size(360.0).show(ui, |ui| {
            if let Some(r) = side_panel(ui, &mut self.editor) {
                self.file_dialog(r);
            }
        });
        egui::CentralPanel::default().show(ui, |ui| self.viewport.show(ui, &mut self.editor, snap));
        self.dialogs_windows(ui);
        let c = &mut self.viewport.comparison;
        let mut open = c.show_plot;
        egui::Window::new("Convergence").open(&mut open).default_width(360.0).show(
            ui.ctx(),
            |ui| {
                super::compare::plot(ui, &c.history);
            },
        );
        c.show_plot = open;
        // From now on (and for an editor made during this frame) the render wakes the window
        // itself within 60 ms of a change (egui merges the requests).
        if self.editor.wake_window.get().is_none() {
            let (ctx, asked) = (ui.ctx().clone(), self.repaint_asked.clone());
            let _ = self.editor.wake_window.set(crate::core::session::ChangeNotifier(
                std::sync::Arc::new(move || {
                    // Once a frame: each request wakes the event loop, and tiles land by
                    // the thousand a second. Later than the running render's own 30 ms
                    // after each frame (egui keeps the earlier), so it adds no frames then.
                    if !asked.swap(true, std::sync::atomic::Ordering::AcqRel) {
                        ctx.request_repaint_after(std::time::Duration::from_millis(60))
                    }
                }),
            ));
        }
        if keep_drawing(&shown, &self.editor.session.progress()) {
            ui.ctx().request_repaint_after(std::time::Duration::from_millis(30));
        }
    }
}

impl eframe::App for CausticApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        if ui.ctx().input(|i| i.viewport().close_requested()) && !self.quitting && self.editor.dirty
        {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::CancelClose);
            self.pending = Some(Pending::Quit);
        }
        let t0 = std::time::Instant::now();
        self.show(ui);
        if let Some(profile) = &mut self.frame_profile {
            let pass = format!("{:?}", self.editor.session.progress().pass);
            if let Some(line) = profile.record(t0, pass) {
                eprintln!("{line}");
            }
        }
        if self.quitting {
            ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
        }
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        storage.set_string(RECENT_KEY, self.recent.join("\n"));
    }
}

/// Whether a frame that started with the render at `shown` and ended with it at `now` asks
/// for another. Only when both were idle: a render that finished while the frame was drawn
/// was shown unfinished, and its final image needs one more frame (it once sat at "Refine(3)
/// | 3 spp" until the mouse moved).
fn keep_drawing(
    shown: &crate::core::session::Progress,
    now: &crate::core::session::Progress,
) -> bool {
    !(shown.idle() && now.idle())
}

#[cfg(test)]
mod tests {
    use super::keep_drawing;
    use crate::core::session::Progress;

    #[test]
    fn a_render_that_finishes_during_a_frame_gets_one_more() {
        let running = Progress::default();
        let done = Progress { done: true, ..Progress::default() };
        let paused = Progress { paused: true, ..Progress::default() };
        assert!(keep_drawing(&running, &done), "the frame showed the render unfinished");
        assert!(keep_drawing(&running, &running));
        assert!(keep_drawing(&paused, &running), "resumed during the frame");
        assert!(!keep_drawing(&done, &done));
        assert!(!keep_drawing(&paused, &paused));
    }
}
