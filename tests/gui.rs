//! The app driven headlessly through its real widgets (egui_kittest, no GPU or display).
#![cfg(feature = "gui")]

use caustic::app::CausticApp;
use caustic::app::editor::Editor;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use std::path::Path;

fn glass_ior(editor: &Editor) -> f32 {
    match editor.doc.materials.get("glass") {
        Some(m) if m.kind_name() == "dielectric" => m.params.f32("ior"),
        other => panic!("no glass material: {other:?}"),
    }
}

fn harness() -> Harness<'static, CausticApp> {
    let mut editor = Editor::default_scene();
    editor.selected_object =
        editor.doc.objects.iter().position(|o| o.material.as_deref() == Some("glass"));
    assert!(editor.selected_object.is_some());
    let mut h = Harness::new_ui_state(
        |ui, app: &mut CausticApp| app.show(ui),
        CausticApp::with_editor(editor),
    );
    h.set_size(egui::vec2(1200.0, 900.0));
    h.step();
    h
}

/// The roughness of the selected glass is a slider (a unit range), and moving it makes the
/// glass rough in the document the session renders.
#[test]
fn roughness_slider_makes_the_glass_rough() {
    let mut h = harness();
    let roughness = |ed: &Editor| ed.doc.materials.get("glass").map(|m| m.params.f32("roughness"));
    assert_eq!(roughness(&h.state().editor), Some(0.0));
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "Roughness").set_value_accesskit(0.2);
    h.step();
    h.step();
    let ed = &h.state().editor;
    assert!((roughness(ed).unwrap() - 0.2).abs() < 1e-6, "{:?}", roughness(ed));
    let rendered = ed.session.doc().materials.get("glass").map(|m| m.params.f32("roughness"));
    assert!((rendered.unwrap() - 0.2).abs() < 1e-6);
}

#[test]
fn ior_widget_edits_the_model_and_the_session_and_undo_restores_it() {
    let mut h = harness();
    let generation = h.state().editor.generation;
    assert_eq!(glass_ior(&h.state().editor), 1.5);
    h.get_by_role_and_label(egui::accesskit::Role::SpinButton, "IOR").set_value_accesskit(1.7);
    h.step();
    h.step();
    let ed = &h.state().editor;
    assert!((glass_ior(ed) - 1.7).abs() < 1e-6, "IOR is {}", glass_ior(ed));
    assert!(ed.generation > generation, "the session was not told");
    assert!(ed.dirty);
    match ed.session.doc().materials.get("glass") {
        Some(m) if m.kind_name() == "dielectric" => {
            assert!((m.params.f32("ior") - 1.7).abs() < 1e-6)
        }
        other => panic!("{other:?}"),
    }
    // Undo through the keyboard shortcut.
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    h.step();
    h.step();
    assert_eq!(glass_ior(&h.state().editor), 1.5);
    // And redo.
    h.key_press_modifiers(egui::Modifiers::COMMAND | egui::Modifiers::SHIFT, egui::Key::Z);
    h.step();
    h.step();
    assert!((glass_ior(&h.state().editor) - 1.7).abs() < 1e-6);
}

#[test]
fn a_malformed_scene_shows_its_error_and_the_old_scene_stays() {
    let mut h = harness();
    let before = h.state().editor.doc.clone();
    let bad = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/bad_input/negative_radius.toml");
    h.state_mut().open(&bad);
    // The file is read and compiled on a loader thread.
    let start = std::time::Instant::now();
    while h.state().loading() > 0 && start.elapsed() < std::time::Duration::from_secs(30) {
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    h.step();
    assert_eq!(h.state().editor.doc, before, "the old scene was replaced");
    let err = h.state().editor.error.clone().expect("an error is shown");
    assert!(err.contains("negative_radius.toml") && err.contains("radius"), "{err}");
    // The error is on screen, in a window the user can dismiss.
    h.get_by_label_contains("radius must be positive");
    h.get_by_label("OK").click();
    h.step();
    h.step();
    assert!(h.state().editor.error.is_none());
}

#[test]
fn saving_is_atomic_and_round_trips() {
    let mut h = harness();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("saved.toml");
    h.state_mut().editor.save_as(&path).unwrap();
    let (doc, _) = caustic::core::scene::load_scene_doc(&path).unwrap();
    assert_eq!(doc, h.state().editor.doc);
    assert!(!h.state().editor.dirty);
    // No temporary file is left behind.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn pan_moves_camera_and_target_together_orbit_keeps_the_distance() {
    let mut doc = Editor::default_scene().doc;
    let (p0, t0) = (glam::Vec3::from(doc.camera.position), glam::Vec3::from(doc.camera.look_at));
    caustic::app::viewport::pan(&mut doc, 0.1, 0.05);
    let (p1, t1) = (glam::Vec3::from(doc.camera.position), glam::Vec3::from(doc.camera.look_at));
    assert!(((p1 - t1) - (p0 - t0)).length() < 1e-5, "the view direction changed");
    assert!((p1 - p0).length() > 1e-3);
    caustic::app::viewport::orbit(&mut doc, 0.3, 0.1);
    let p2 = glam::Vec3::from(doc.camera.position);
    assert!(((p2 - t1).length() - (p1 - t1).length()).abs() < 1e-4);
}

#[test]
fn looking_at_every_editor_of_every_scene_changes_nothing() {
    // Widgets that convert a value to show it (a colour through HSV) must not write it back:
    // a selection would restart the render and mark the scene unsaved.
    let mut files: Vec<_> = std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    for file in files {
        let (mut doc, _) = caustic::core::scene::load_scene_doc(&file).unwrap();
        // Small, so the sessions started here cost little.
        (doc.camera.width, doc.camera.height) = (32, 24);
        let n = doc.objects.len();
        let base = file.parent().unwrap().to_path_buf();
        let mut h = Harness::new_ui_state(
            |ui, app: &mut CausticApp| app.show(ui),
            CausticApp::with_editor(Editor::new(doc, Some(file.clone()), base)),
        );
        h.set_size(egui::vec2(1200.0, 4000.0));
        h.step();
        h.get_by_label("Materials").click();
        h.get_by_label("Lights").click();
        h.step();
        let generation = h.state().editor.generation;
        for i in 0..n {
            h.state_mut().editor.selected_object = Some(i);
            h.step();
            h.step();
            let ed = &h.state().editor;
            assert!(
                ed.generation == generation && !ed.dirty,
                "{}: showing object {i}'s editors edited the scene",
                file.display()
            );
        }
    }
}

/// Clicks the Render menu open (it shows a frame later).
fn open_render_menu(h: &mut Harness<'static, CausticApp>) {
    h.get_by_role_and_label(egui::accesskit::Role::Button, "Render").click();
    h.step();
    h.step();
}

/// Render > Stop refining > "at noise" sets the scene's noise target (1% by default) for
/// the session, and "never" takes it off again.
#[test]
fn stop_refining_at_noise_sets_the_scenes_target() {
    let mut h = harness();
    assert_eq!(h.state().editor.doc.render.noise, 0.0);
    open_render_menu(&mut h);
    h.get_by_label("at noise").click();
    h.step();
    h.step();
    let ed = &h.state().editor;
    assert!((ed.doc.render.noise - 0.01).abs() < 1e-6, "{}", ed.doc.render.noise);
    assert!((ed.session.doc().render.noise - 0.01).abs() < 1e-6);
    if h.query_by_label("never").is_none() {
        open_render_menu(&mut h);
    }
    h.get_by_label("never").click();
    h.step();
    h.step();
    assert_eq!(h.state().editor.doc.render.noise, 0.0);
}

/// The overlays of the estimated error and of the sample counts draw with their legends.
#[test]
fn error_and_sample_count_overlays_have_legends() {
    use caustic::app::viewport::Overlay;
    let mut h = harness();
    let start = std::time::Instant::now();
    while h.state().editor.session.progress().spp < 3
        && start.elapsed() < std::time::Duration::from_secs(60)
    {
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    for (overlay, unit) in
        [(Overlay::PixelError, "relMSE per pixel"), (Overlay::SampleCount, "samples per pixel")]
    {
        h.state_mut().viewport.overlay = overlay;
        h.step();
        h.step();
        let legend = h.state().viewport.legend.expect("a legend");
        assert_eq!(legend.unit, unit);
        assert!(legend.lo > 0.0 && legend.hi > legend.lo, "{legend:?}");
    }
}

/// The status bar says what the default scene's textures take, with their files and build
/// time on hover (issue 30: texture memory in the stats).
#[test]
fn the_status_bar_shows_the_textures_memory() {
    let mut h = harness();
    let start = std::time::Instant::now();
    while h.state().editor.session.stats().textures.is_none()
        && start.elapsed() < std::time::Duration::from_secs(60)
    {
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(10));
    }
    h.step();
    let t = h.state().editor.session.stats().textures.expect("the default scene has textures");
    assert_eq!(t.files, 3);
    h.get_by_label_contains(&format!("textures {:.1} MiB", t.mebibytes()));
}

/// The Environment panel adds a sky (the background becomes its colour, one light) and
/// edits its intensity; a sun added from the Lights panel is turned by its elevation slider.
#[test]
fn the_environment_and_the_suns_angles_are_edited_in_the_panels() {
    let mut h = harness();
    let background = h.state().editor.doc.render.background;
    h.get_by_label("Environment").click();
    h.step();
    h.get_by_label("Add environment").click();
    h.step();
    h.step();
    let ed = &h.state().editor;
    let env = ed.doc.environment.as_ref().expect("an environment");
    assert_eq!(env.color(), background);
    assert_eq!(ed.doc.render.background, [0.0; 3]);
    assert!(ed.session.doc().environment.is_some(), "the session renders it");
    h.get_by_role_and_label(egui::accesskit::Role::SpinButton, "Intensity")
        .set_value_accesskit(2.5);
    h.step();
    h.step();
    let intensity = h.state().editor.doc.environment.as_ref().map(|e| e.intensity());
    assert_eq!(intensity, Some(2.5));

    h.get_by_label("Lights").click();
    h.step();
    h.get_by_label("Add directional light").click();
    h.step();
    h.step();
    h.get_by_role_and_label(egui::accesskit::Role::Slider, "Sun elevation")
        .set_value_accesskit(60.0);
    h.step();
    h.step();
    let sun = h.state().editor.doc.lights.last().expect("the sun").params.triple("direction");
    let y = sun[1] / (sun[0] * sun[0] + sun[1] * sun[1] + sun[2] * sun[2]).sqrt();
    assert!((y + 60f32.to_radians().sin()).abs() < 1e-3, "{sun:?}");
}
