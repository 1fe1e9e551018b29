//! The viewer driven through its real widgets (egui_kittest): refinement past the scene's
//! samples, pause, zoom and the pixel inspector, the reference views and their relMSE, and
//! every malformed scene opened in the app.
#![cfg(feature = "gui")]

use caustic::app::CausticApp;
use caustic::app::compare::{ImageView, load_reference};
use caustic::app::editor::Editor;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");

/// The app on the default scene made small (the tests run on two cores).
fn harness(width: u32) -> Harness<'static, CausticApp> {
    let mut doc = Editor::default_scene().doc;
    let aspect = doc.camera.height as f32 / doc.camera.width as f32;
    doc.camera.width = width;
    doc.camera.height = (width as f32 * aspect) as u32;
    let editor = Editor::new(doc, None, caustic::core::scene::default_scene_dir());
    let mut h = Harness::new_ui_state(
        |ui, app: &mut CausticApp| app.show(ui),
        CausticApp::with_editor(editor),
    );
    h.set_size(egui::vec2(1200.0, 800.0));
    h.step();
    h
}

/// Runs frames until `f` holds (at most `limit`).
fn step_until(
    h: &mut Harness<'static, CausticApp>,
    limit: Duration,
    f: impl Fn(&CausticApp) -> bool,
) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        h.step();
        if f(h.state()) {
            return true;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    false
}

#[test]
fn the_window_refines_past_the_scenes_samples_and_pause_holds_it() {
    let mut h = harness(96);
    let samples = h.state().editor.doc.render.samples;
    let past = |app: &CausticApp| app.editor.session.progress().spp > samples + 2;
    assert!(step_until(&mut h, Duration::from_secs(60), past), "stopped at the scene's samples");
    assert!(!h.state().editor.session.progress().done);
    // The status bar shows the estimated noise once pixels have two samples.
    h.get_by_label_contains("noise ±");
    h.key_press(egui::Key::P);
    h.step();
    assert!(h.state().editor.session.progress().paused);
    h.get_by_label_contains("Paused");
    std::thread::sleep(Duration::from_millis(400));
    let held = h.state().editor.session.progress().spp;
    for _ in 0..20 {
        h.step();
        std::thread::sleep(Duration::from_millis(20));
    }
    assert_eq!(h.state().editor.session.progress().spp, held, "samples were added while paused");
    h.key_press(egui::Key::P);
    let resumed = move |app: &CausticApp| app.editor.session.progress().spp > held;
    assert!(step_until(&mut h, Duration::from_secs(60), resumed), "no samples after resuming");
}

#[test]
fn zoom_and_the_inspector_read_the_pixel_under_the_cursor() {
    let mut h = harness(96);
    assert!(step_until(&mut h, Duration::from_secs(60), |a| a.editor.session.progress().spp >= 2));
    h.state_mut().editor.session.pause();
    // 8 screen pixels per image pixel, pixel (40, 30) at the view's centre.
    let (px, py) = (40u32, 30u32);
    {
        let v = &mut h.state_mut().viewport;
        v.zoom = Some(8.0);
        v.centre = egui::vec2(px as f32 + 0.5, py as f32 + 0.5);
    }
    h.step();
    let centre = h.state().viewport.area.center();
    h.hover_at(centre);
    h.step();
    h.step();
    assert_eq!(h.state().viewport.hovered, Some((px, py)));
    let info = h.state().editor.session.pixel(px, py).unwrap();
    let m = info.mean();
    h.get_by_label_contains(&format!("pixel ({px}, {py})"));
    h.get_by_label_contains(&format!("RGB {:.4} {:.4} {:.4}", m.x, m.y, m.z));
    // A key zooms in about the centre: the same pixel stays under it.
    h.key_press(egui::Key::Plus);
    h.step();
    h.step();
    assert_eq!(h.state().viewport.zoom, Some(16.0));
    assert_eq!(h.state().viewport.hovered, Some((px, py)));
    h.key_press(egui::Key::F);
    h.step();
    assert_eq!(h.state().viewport.zoom, None);
    // Ctrl+wheel over the image zooms the view (egui makes it a zoom factor), the camera
    // stays; a plain wheel dollies the camera and leaves the view's zoom.
    let camera = h.state().editor.doc.camera.clone();
    let wheel = |h: &mut Harness<'static, CausticApp>, modifiers| {
        h.event(egui::Event::MouseWheel {
            unit: egui::MouseWheelUnit::Line,
            delta: egui::vec2(0.0, 2.0),
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Wheel,
            modifiers,
        });
        for _ in 0..30 {
            h.step();
        }
    };
    wheel(&mut h, egui::Modifiers::COMMAND);
    let zoomed = h.state().viewport.zoom;
    assert!(zoomed.is_some(), "Ctrl+wheel did not zoom the view");
    assert_eq!(h.state().editor.doc.camera, camera, "Ctrl+wheel moved the camera");
    wheel(&mut h, egui::Modifiers::NONE);
    assert_eq!(h.state().viewport.zoom, zoomed, "the wheel zoomed the view");
    assert_ne!(h.state().editor.doc.camera, camera, "the wheel did not dolly the camera");
}

#[test]
fn the_heat_map_and_the_relmse_read_out_match_caustic_compare() {
    let mut h = harness(64);
    let (w, ht) = (h.state().editor.doc.camera.width, h.state().editor.doc.camera.height);
    // A reference: the same scene rendered headlessly at more samples.
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("ref.exr");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(["render", "-o"])
        .arg(&reference)
        .args([
            "--width",
            &w.to_string(),
            "--height",
            &ht.to_string(),
            "--spp",
            "16",
            "--threads",
            "1",
        ])
        .status()
        .unwrap();
    assert!(status.success());
    let loaded = load_reference(&reference);
    h.state_mut().use_reference(loaded);
    h.state_mut().viewport.comparison.view = ImageView::HeatMap;
    // Stopped at the scene's samples, so the film read when the last count appears is final
    // (a pause can land mid-pass, after the count was recorded but before all its tiles).
    h.state_mut().editor.set_stop_at(caustic::app::editor::StopAt::Samples);
    assert!(step_until(&mut h, Duration::from_secs(60), |a| a.editor.session.progress().done));
    // Frames go on by themselves until the finished render's point is in the status bar.
    h.run();
    let app = h.state();
    let film = app.editor.session.film();
    let point = *app.viewport.comparison.latest().unwrap();
    let (_, _, ref_px) = caustic::core::image_io::read_linear_image(&reference).unwrap();
    let want = caustic::core::metrics::compare(&film.image(), &ref_px).unwrap().rel_mse;
    assert_eq!(point.spp, app.editor.session.progress().spp);
    assert!(
        (point.rel_mse.unwrap() - want).abs() <= 1e-12 * want.max(1.0),
        "{point:?} against {want}"
    );
    h.get_by_label_contains(&format!("relMSE vs reference {want:.2e}"));
    // The heat map the view shows is the core's.
    let expected = caustic::core::metrics::heatmap(&film.image(), &ref_px);
    let shown = app.viewport.comparison.view_pixels(&[0; 0], &film.image(), w, ht, 0.0).unwrap();
    let rgb: Vec<u8> = shown.chunks(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    assert_eq!(rgb, expected);
}

#[test]
fn every_malformed_scene_opened_in_the_app_shows_its_file_and_keeps_the_old_scene() {
    let mut h = harness(48);
    let before = h.state().editor.doc.clone();
    let mut files: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("tests/bad_input"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 10);
    for path in files {
        h.state_mut().open(&path);
        assert!(
            step_until(&mut h, Duration::from_secs(60), |a| a.loading() == 0),
            "{} never loaded",
            path.display()
        );
        h.step();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let err =
            h.state().editor.error.clone().unwrap_or_else(|| panic!("{name}: no error shown"));
        assert!(err.contains(&name), "{name}: the error does not name the file: {err}");
        assert_eq!(h.state().editor.doc, before, "{name}: the old scene was replaced");
        h.get_by_label("OK").click();
        h.step();
        h.step();
        assert!(h.state().editor.error.is_none(), "{name}: the error window did not close");
    }
}

#[test]
fn the_recovery_window_lets_the_view_refine_and_a_finished_render_is_shown_finished() {
    let mut h = harness(96);
    h.state_mut().offer_recovery(&std::env::temp_dir().join("caustic-test-recovery.toml"));
    h.state_mut().editor.set_stop_at(caustic::app::editor::StopAt::Samples);
    let samples = h.state().editor.doc.render.samples;
    // The window stays open while the render finishes (it once sat at "Refine(3) | 3 spp").
    let done = |a: &CausticApp| a.editor.session.progress().done;
    assert!(step_until(&mut h, Duration::from_secs(60), done), "the render did not finish");
    h.get_by_label_contains("unsaved edits was kept in");
    // Without input, frames go on until the finished render is on screen, then stop.
    h.run();
    h.get_by_label_contains(&format!("Done | {samples} spp |"));
    assert!(h.state().recovery_offered());
    assert!(!h.ctx.has_requested_repaint(), "an idle window keeps drawing");
    // A scene loaded meanwhile wakes the idle window by itself.
    let ring = Path::new(ROOT).join("scenes/quadric_ring.toml");
    h.state_mut().open(&ring);
    let start = Instant::now();
    while !h.ctx.has_requested_repaint() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(10));
    }
    assert!(h.ctx.has_requested_repaint(), "the loaded scene waits for the mouse to move");
    h.step();
    assert_eq!(h.state().loading(), 0);
    assert_eq!(h.state().editor.path.as_deref(), Some(ring.as_path()));
}

#[test]
fn a_scene_opened_with_a_reference_shows_the_split_view_once_loaded() {
    let mut h = harness(48);
    let ring = Path::new(ROOT).join("scenes/quadric_ring.toml");
    let dir = tempfile::tempdir().unwrap();
    let reference = dir.path().join("ring.exr");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(["render"])
        .arg(&ring)
        .arg("-o")
        .arg(&reference)
        .args(["--spp", "1", "--integrator", "whitted", "--threads", "1"])
        .status()
        .unwrap();
    assert!(status.success());
    // A scene that fails to load takes no reference, not even one that fits the old scene.
    let (w, ht) = (h.state().editor.doc.camera.width, h.state().editor.doc.camera.height);
    let fits_old = dir.path().join("default.exr");
    let status = std::process::Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(["render", "-o"])
        .arg(&fits_old)
        .args(["--width", &w.to_string(), "--height", &ht.to_string(), "--spp", "1"])
        .status()
        .unwrap();
    assert!(status.success());
    let bad = Path::new(ROOT).join("tests/bad_input/duplicate_key.toml");
    assert!(bad.exists());
    h.state_mut().open_with_reference(&bad, &fits_old);
    assert!(step_until(&mut h, Duration::from_secs(60), |a| a.loading() == 0));
    assert!(h.state().editor.error.is_some());
    assert!(h.state().viewport.comparison.reference.is_none(), "a failed load took the reference");
    h.state_mut().editor.error = None;
    h.state_mut().open_with_reference(&ring, &reference);
    assert!(step_until(&mut h, Duration::from_secs(60), |a| a.loading() == 0));
    let app = h.state();
    assert_eq!(app.editor.path.as_deref(), Some(ring.as_path()));
    assert_eq!(app.editor.error, None);
    assert!(app.viewport.comparison.reference.is_some(), "the reference was not taken");
    assert_eq!(app.viewport.comparison.view, ImageView::Split);
}

#[test]
fn the_render_wakes_an_idle_window_when_its_image_changes() {
    // Tiles that land after a pause, or a render going on that the window did not start:
    // the session asks for a frame itself (the window draws none while idle).
    let mut h = harness(96);
    h.key_press(egui::Key::P);
    h.run();
    std::thread::sleep(Duration::from_millis(300));
    h.run();
    assert!(h.state().editor.session.progress().paused);
    assert!(!h.ctx.has_requested_repaint(), "a paused window keeps drawing");
    let held = h.state().editor.session.progress().spp;
    h.state().editor.session.resume();
    let start = Instant::now();
    while !h.ctx.has_requested_repaint() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(5));
    }
    assert!(h.ctx.has_requested_repaint(), "the render went on and the window slept");
    let more = move |a: &CausticApp| a.editor.session.progress().spp > held;
    assert!(step_until(&mut h, Duration::from_secs(60), more));
}
