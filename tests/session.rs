//! The progressive session: edits redo only what they touch, the anti-aliasing mask is what
//! it should be, skips change no pixel, cancelling stops within a few tiles, and the session
//! renders what the plain renderer renders.

mod common;

use caustic::core::describe::Value;
use caustic::core::integrator::Integrator;
use caustic::core::integrator::RefreshSchedule;
use caustic::core::integrator::photon::PhotonSettings;
use caustic::core::scene::{IntegratorKind, SceneDoc, parse_scene};
use caustic::core::session::{Budget, SessionOptions};
use common::{compile, session_with};
use std::time::{Duration, Instant};

fn doc(name: &str, width: u32) -> SceneDoc {
    common::example_doc(name, width, |_| {})
}

/// An example scene's document for the photon mapper, with `photons` global photons.
fn photon_doc(name: &str, width: u32, photons: u64) -> SceneDoc {
    common::example_doc(name, width, |d| {
        d.render.integrator = IntegratorKind::Photon;
        d.render.params.set("photons", Value::Int(photons));
    })
}

fn options(spp: u32) -> SessionOptions {
    SessionOptions {
        budget: Budget::Samples(spp),
        threads: Some(2),
        previews: true,
        ..Default::default()
    }
}

#[test]
fn camera_edit_keeps_the_photons_and_matches_a_fresh_render() {
    let mut d = photon_doc("caustic_glass.toml", 48, 20_000);
    d.render.params.set("caustic_photons", Value::Int(60_000));
    // One pair of maps per image, so that the two sessions render with the same maps.
    let one_map = SessionOptions { refresh: RefreshSchedule::Never, ..options(2) };
    let s = session_with(d.clone(), one_map.clone());
    s.wait().unwrap();
    let mut moved = d.clone();
    moved.camera.position[0] += 0.3;
    s.update(moved.clone());
    let after = s.wait().unwrap();
    let runs = s.stats().runs;
    assert_eq!((runs.prepare, runs.refresh), (1, 0), "{runs:?}");
    assert_eq!(runs.compile, 1);
    assert_eq!(runs.camera, 1);
    let fresh = session_with(moved, one_map).wait().unwrap();
    assert!(after == fresh, "the edited session differs from a fresh render of the new camera");
}

/// With few photons the global map's blotches dominate the photon mapper's error; passes
/// over fresh maps average them away, passes over one map do not.
#[test]
fn fresh_photon_maps_per_pass_average_the_map_noise_away() {
    let mut d = photon_doc("cornell.toml", 24, 3_000);
    d.render.params.set("k_nearest", Value::Int(16));
    // Read directly, the map's noise is the image's (a final gather would hide it).
    d.render.params.set("final_gather", Value::Int(0));
    let reference = {
        let mut p = d.clone();
        p.render.integrator = IntegratorKind::Path;
        let scene = compile(&p);
        common::render_with(&scene, IntegratorKind::Path, 4096, 1).0.image()
    };
    let run = |refresh| {
        let o = SessionOptions { refresh, ..options(24) };
        let s = session_with(d.clone(), o);
        let image = s.wait().unwrap().image();
        let error = caustic::core::metrics::compare(&image, &reference).unwrap();
        (error.rel_mse, s.stats().runs)
    };
    let (one, runs_one) = run(RefreshSchedule::Never);
    let (fresh, runs_fresh) = run(RefreshSchedule::EveryPass);
    assert_eq!(runs_one.refresh, 0);
    assert_eq!(runs_fresh.refresh, 23, "{runs_fresh:?}");
    assert!(fresh < 0.5 * one, "relMSE with fresh maps {fresh:.3e}, with one map {one:.3e}");
}

#[test]
fn estimate_edit_keeps_the_photons_material_edit_retraces() {
    let mut d = photon_doc("caustic_glass.toml", 32, 10_000);
    d.render.params.set("caustic_photons", Value::Int(20_000));
    let s = session_with(d.clone(), options(1));
    s.wait().unwrap();
    d.render.params.set("k_nearest", Value::Int(16));
    s.update(d.clone());
    s.wait().unwrap();
    assert_eq!(s.stats().runs.prepare, 1);
    assert_eq!(s.stats().runs.estimator, 2);
    if let Some(m) = d.materials.get_mut("floor") {
        *m = caustic::core::scene::doc::MaterialDoc::named("diffuse")
            .unwrap()
            .with("color", Value::Triple([0.2, 0.7, 0.2]));
    }
    s.update(d);
    s.wait().unwrap();
    let runs = s.stats().runs;
    assert_eq!((runs.compile, runs.prepare), (2, 2), "{runs:?}");
}

#[test]
fn aa_threshold_edit_redoes_only_the_mask_and_the_mask_is_the_silhouette_ring() {
    // A black sphere on a white (glowing) background: the only edges are its outline.
    let src = "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 30.0\nwidth = 64\nheight = 64\n\
               [render]\nintegrator = \"whitted\"\nbackground = [1.0, 1.0, 1.0]\n\
               [materials.black]\nkind = \"diffuse\"\ncolor = [0.0, 0.0, 0.0]\n\
               [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 0.5\nmaterial = \"black\"\n";
    let d = parse_scene(src, None).unwrap();
    let s = session_with(d.clone(), options(1));
    s.wait().unwrap();
    let mask = s.edge_mask();
    // The sphere's silhouette radius in pixels: tan(asin(0.5/3)) / tan(15 deg) * 32.
    let r_px = (0.5f32 / 3.0).asin().tan() / 15f32.to_radians().tan() * 32.0;
    let mut ring = 0;
    for (i, &m) in mask.iter().enumerate() {
        let (x, y) = ((i % 64) as f32 + 0.5 - 32.0, (i / 64) as f32 + 0.5 - 32.0);
        let d = (x * x + y * y).sqrt();
        if m {
            ring += 1;
            assert!(
                (d - r_px).abs() < 1.6,
                "mask pixel at distance {d} from the centre, silhouette at {r_px}"
            );
        }
    }
    // Most of the circumference is marked.
    assert!(
        ring as f32 > 2.0 * std::f32::consts::PI * r_px,
        "{ring} ring pixels for radius {r_px}"
    );
    let before = s.stats().runs;
    let mut d2 = d.clone();
    d2.render.aa_threshold = 10.0;
    s.update(d2);
    s.wait().unwrap();
    let after = s.stats();
    assert_eq!(after.runs.base_pass, before.base_pass, "the one-sample pass was redone");
    assert_eq!(after.runs.edge_mask, before.edge_mask + 1);
    assert_eq!(after.edge_pixels, 0);
    assert!(after.skipped.iter().any(|s| s.stage == "anti-aliasing pass"));
}

#[test]
fn skipping_the_caustic_map_changes_no_pixel() {
    // Cornell has no specular surface: the caustic map is skipped. Forcing it on (photons
    // aimed everywhere) must give the very same image.
    let d = doc("cornell.toml", 24);
    let scene = compile(&d);
    let mut skipped = common::photon_mapper(&scene);
    assert!(
        skipped
            .report()
            .lines()
            .iter()
            .any(|l| l.contains("skipped: caustic map (no specular surfaces)"))
    );
    let mut forced = PhotonSettings::of(&scene);
    forced.force_caustic_map = true;
    let mut forced = common::photon_mapper_with(&scene, forced);
    assert!(!forced.report().lines().iter().any(|l| l.contains("caustic map")));
    let (a, _) = common::render_using(&scene, &mut skipped, 2, 4);
    let (b, _) = common::render_using(&scene, &mut forced, 2, 4);
    assert!(a == b);
}

#[test]
fn skipping_the_aa_pass_changes_no_pixel() {
    // With a threshold no pixel reaches, the AA pass is skipped; the image equals the plain
    // renderer's (which has no AA pass at all).
    let mut d = doc("default.toml", 48);
    d.render.integrator = IntegratorKind::Whitted;
    d.render.aa_threshold = 100.0;
    let mut o = options(3);
    o.previews = false;
    let s = session_with(d.clone(), o);
    let film = s.wait().unwrap();
    assert!(s.stats().skipped.iter().any(|l| l.stage == "anti-aliasing pass"));
    let scene = compile(&d);
    let (plain, _, _) = common::render_with(&scene, IntegratorKind::Whitted, 3, d.render.seed);
    assert!(film == plain, "the session and the plain renderer differ");
}

/// The previews take each block's centre pixel's first uniform sample, which the base pass
/// keeps: a session with previews makes the same image as one without, with no more rays.
#[test]
fn previews_cost_the_base_pass_no_extra_rays_and_change_no_pixel() {
    let mut photon = photon_doc("default.toml", 52, 20_000);
    photon.render.params.set("caustic_photons", Value::Int(20_000));
    let mut path = doc("box_glass_mirror.toml", 44);
    path.render.integrator = IntegratorKind::Path;
    for d in [photon, path] {
        let run = |previews: bool| {
            let o = SessionOptions { previews, refresh: RefreshSchedule::Never, ..options(2) };
            let s = session_with(d.clone(), o);
            let film = s.wait().unwrap();
            let stats = s.stats();
            assert_eq!(stats.runs.preview, if previews { 3 } else { 0 });
            (film, stats.rays)
        };
        let ((with, rays_with), (without, rays_without)) = (run(true), run(false));
        let name = d.render.integrator.name();
        assert!(with == without, "{name}: the previews changed the image");
        assert_eq!(rays_with, rays_without, "{name}: rays with and without the previews");
    }
}

#[test]
fn cancelling_stops_within_a_few_tiles() {
    let mut d = doc("caustic_glass.toml", 320);
    d.render.integrator = IntegratorKind::Path;
    let mut o = options(1);
    o.budget = Budget::Unlimited;
    o.previews = false;
    o.tile_size = 16;
    let s = session_with(d, o);
    let t0 = Instant::now();
    while s.stats().runs.tiles < 20 {
        assert!(t0.elapsed() < Duration::from_secs(60));
        std::thread::sleep(Duration::from_millis(5));
    }
    let at_cancel = s.stats().runs.tiles;
    s.cancel();
    s.wait_idle();
    let after = s.stats().runs.tiles;
    // At most the tiles already in flight (one per thread) finish.
    assert!(after - at_cancel <= 2, "{} tiles after cancel", after - at_cancel);
}

#[test]
fn a_bad_edit_reports_an_error_and_a_good_one_recovers() {
    let d = doc("cornell.toml", 16);
    let s = session_with(d.clone(), options(1));
    s.wait().unwrap();
    let mut bad = d.clone();
    if let Some(o) = bad.objects.get_mut(7) {
        o.shape = caustic::core::scene::doc::ShapeDoc::named("sphere")
            .unwrap()
            .with("center", Value::Triple([0.0; 3]))
            .with("radius", Value::Float(-1.0));
    }
    s.update(bad);
    let err = s.wait().unwrap_err();
    assert!(err.contains("radius"), "{err}");
    s.update(d);
    assert!(s.wait().is_ok());
}

/// Polls until `f` holds (at most `limit`); false if it never did.
fn eventually(limit: Duration, f: impl Fn() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        if f() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    f()
}

#[test]
fn a_paused_render_holds_its_samples_and_clock_and_resumes_where_it_was() {
    let s = session_with(
        doc("cornell.toml", 48),
        SessionOptions { budget: Budget::Unlimited, ..options(1) },
    );
    assert!(eventually(Duration::from_secs(20), || s.progress().spp >= 3), "no refinement");
    s.pause();
    assert!(s.progress().paused);
    // A tile under way may finish; after that nothing moves.
    std::thread::sleep(Duration::from_millis(300));
    let held = (s.progress().spp, s.stats().runs.tiles, s.progress().elapsed);
    std::thread::sleep(Duration::from_millis(400));
    let later = (s.progress().spp, s.stats().runs.tiles, s.progress().elapsed);
    assert_eq!(held, later, "the render moved while paused");
    let resumed = std::time::Instant::now();
    s.resume();
    assert!(!s.progress().paused);
    let spp = held.0;
    assert!(
        eventually(Duration::from_secs(20), || s.progress().spp >= spp + 2),
        "no refinement after resume"
    );
    // Paused time is not render time: the clock gained at most the wall time since the
    // resume (the 0.7 s paused would show as that much more).
    let gained = s.progress().elapsed.saturating_sub(held.2);
    let running = resumed.elapsed();
    assert!(
        gained <= running + Duration::from_millis(100),
        "the clock gained {gained:?} in {running:?} of running: it counted the pause"
    );
}

#[test]
fn an_unlimited_render_goes_past_the_scenes_samples_and_a_budget_stops_it_later() {
    let d = doc("cornell.toml", 32);
    let samples = 2;
    let s = session_with(d.clone(), options(samples));
    s.wait().unwrap();
    assert_eq!(s.progress().spp, samples);
    assert!(s.progress().done);
    // A larger budget: the stopped render goes on from where it was, not from the start.
    let tiles = s.stats().runs.tiles;
    s.set_budget(Budget::Samples(6));
    s.wait().unwrap();
    assert_eq!(s.progress().spp, 6);
    assert_eq!(s.stats().runs.base_pass, 1, "the image started again");
    assert!(s.stats().runs.tiles > tiles);
    // Unlimited: it keeps refining until told otherwise.
    s.set_budget(Budget::Unlimited);
    assert!(
        eventually(Duration::from_secs(20), || s.progress().spp >= 9),
        "stopped at {}",
        s.progress().spp
    );
    assert!(!s.progress().done);
    s.set_budget(Budget::Samples(1));
    assert!(eventually(Duration::from_secs(20), || s.progress().done));
    let stopped = s.progress().spp;
    std::thread::sleep(Duration::from_millis(200));
    assert_eq!(s.progress().spp, stopped);
    // The film equals a fresh render of as many samples (passes are deterministic).
    let fresh = session_with(d, options(stopped)).wait().unwrap();
    assert!(s.film() == fresh, "refining past the budget changed the samples");
}

#[test]
fn the_snapshots_image_and_noise_equal_the_films() {
    // With anti-aliasing samples (the default scene's edges), so both films are merged.
    let s = session_with(doc("default.toml", 48), options(3));
    let film = s.wait().unwrap();
    assert!(film.pixels.iter().any(|p| p.count > 3), "no anti-aliasing samples to merge");
    let snap = s.snapshot(0.0);
    assert_eq!(snap.linear, film.image());
    // The noise is the uniform samples' (the anti-aliasing samples are in no sequence).
    assert_eq!(snap.noise, s.noise_estimate());
    assert_ne!(snap.noise, caustic::core::noise::estimated_rel_mse(&film));
    assert!(snap.noise.is_some());
    // The second snapshot at the same sample count reads the noise kept by the first.
    assert_eq!(s.snapshot(0.0).noise, snap.noise);
    assert_eq!(snap.rgba, caustic::core::color::to_srgba8(&snap.linear, 0.0));
}
