//! The desktop app: an eframe/egui front end over the core's render session. `editor.rs`
//! holds the model (document, undo, files, session), `ui.rs` the window, `panels.rs` the
//! scene editors, `viewport.rs` the image and its overlays, `compare.rs` the reference image
//! and the convergence record, `picker.rs` the object under a click (off the UI thread), `frame_profile.rs` the
//! frame times `CAUSTIC_PROFILE_UI` reports.

pub mod compare;
pub mod editor;
pub mod frame_profile;
pub mod panels;
pub mod params_editor;
pub mod picker;
pub mod sky_editor;
pub mod ui;
pub mod viewport;

pub use ui::CausticApp;

use std::path::PathBuf;

/// Opens the window on `scene` (or the built-in default scene), with `reference` in the
/// comparison views once the scene is in, and runs until it closes.
pub fn run(scene: Option<PathBuf>, reference: Option<PathBuf>) -> Result<(), String> {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("caustic")
            .with_inner_size([1280.0, 800.0]),
        persist_window: true,
        ..Default::default()
    };
    eframe::run_native(
        "caustic",
        options,
        Box::new(move |cc| Ok(Box::new(CausticApp::new(cc, scene, reference)))),
    )
    .map_err(|e| format!("cannot open the window: {e}"))
}
