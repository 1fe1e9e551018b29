//! Adaptive sampling and the noise target through the session: a budget of samples alone
//! gives every pixel its samples (the film bit for bit as with adaptive sampling off), a
//! noise target lets passes pass over pixels, the images stay unbiased (a white furnace,
//! a lamp's irradiance, a box against its uniform render), and the target stops the render.

mod common;

use caustic::core::render::Budget;
use caustic::core::scene::{SceneDoc, parse_scene};
use caustic::core::session::{Session, SessionOptions};
use glam::Vec3;
use std::fmt::Write as _;

fn session(doc: &SceneDoc, spp: u32) -> Session {
    let options = SessionOptions {
        budget: Budget::Samples(spp),
        threads: Some(2),
        previews: false,
        ..Default::default()
    };
    Session::new(doc.clone(), common::scenes_dir(), options)
}

fn mean(image: &[Vec3]) -> Vec3 {
    image.iter().fold(Vec3::ZERO, |a, &b| a + b) / image.len() as f32
}

/// The lit floor of tests/path_tracer.rs, wider: a white floor under a sphere light, direct
/// light only, every pixel L (r/d)^2 near the centre.
fn lamp_over_floor(render: &str) -> (SceneDoc, f32) {
    let (l, r, d) = (10.0f32, 0.1f32, 1.0f32);
    let src = format!(
        "[camera]\nposition = [0.0, 1.0, 2.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 1.0\nwidth = 16\nheight = 16\n\
         [render]\nintegrator = \"path\"\nmax_depth = 1\n{render}\n\
         [materials.white]\nkind = \"diffuse\"\ncolor = [1.0, 1.0, 1.0]\n\
         [materials.lamp]\nkind = \"emissive\"\nradiance = [{l}, {l}, {l}]\n\
         [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nmaterial = \"white\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, {d}, 0.0]\nradius = {r}\nmaterial = \"lamp\"\n"
    );
    (parse_scene(&src, None).unwrap(), l * (r / d) * (r / d))
}

#[test]
fn a_budget_of_samples_alone_renders_as_with_adaptive_sampling_off() {
    let on = common::example_doc("box_glass_mirror.toml", 24, |d| d.render.adaptive = true);
    let off = common::example_doc("box_glass_mirror.toml", 24, |d| d.render.adaptive = false);
    let a = session(&on, 20).wait().unwrap();
    let b = session(&off, 20).wait().unwrap();
    assert!(a == b, "a sample budget must give every pixel its samples");
    // A noise target never reached, with adaptive sampling off: the same film again.
    let target_off = common::example_doc("box_glass_mirror.toml", 24, |d| {
        d.render.adaptive = false;
        d.render.noise = 1e-6;
    });
    assert!(session(&target_off, 20).wait().unwrap() == b);
}

/// With a noise target the passes after the first 16 sample where the error is: the box's
/// glass and caustic get more samples than its walls, the image's mean stays the uniform
/// render's, and every pixel has at least the minimum.
#[test]
fn adaptive_passes_go_where_the_noise_is_and_keep_the_mean() {
    let adaptive = common::example_doc("box_glass_mirror.toml", 32, |d| d.render.noise = 1e-6);
    let s = session(&adaptive, 96);
    let film = s.wait().unwrap();
    let counts = s.film_counts();
    let (lo, hi) = (*counts.iter().min().unwrap(), *counts.iter().max().unwrap());
    assert!(lo >= caustic::core::adaptive::MIN_SAMPLES, "{lo}");
    assert_eq!(hi, 96);
    let total: u32 = counts.iter().sum();
    assert!(total < 90 * counts.len() as u32, "adaptive passes passed over no pixel");
    let share = s.stats().adaptive_share.expect("adaptive passes ran");
    assert!(share < 0.95, "{share}");
    let uniform = common::example_doc("box_glass_mirror.toml", 32, |d| d.render.adaptive = false);
    let reference = session(&uniform, 256).wait().unwrap();
    let (a, r) = (mean(&film.image()), mean(&reference.image()));
    assert!(((a - r) / r).abs().max_element() < 0.02, "adaptive mean {a} against uniform {r}");
}

#[test]
fn adaptive_sampling_keeps_the_furnace_and_the_lamps_irradiance() {
    let (doc, want) = lamp_over_floor("noise = 1e-6");
    let got = mean(&session(&doc, 64).wait().unwrap().image()).x;
    assert!((got - want).abs() < 0.01 * want, "lamp: {got} against {want}");
    // The white furnace of tests/path_tracer.rs: inside a glowing sphere of albedo 0.8.
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("sphere.obj");
    let (v, f) = common::icosphere(2);
    let mut text = String::new();
    for p in &v {
        let _ = writeln!(text, "v {} {} {}", p.x, p.y, p.z);
    }
    for [a, b, c] in f {
        let _ = writeln!(text, "f {} {} {}", a + 1, c + 1, b + 1); // facing inwards
    }
    std::fs::write(&obj, text).unwrap();
    let src = format!(
        "[camera]\nposition = [0.0, 0.0, 0.3]\nlook_at = [0.0, 0.0, -1.0]\nfov_y = 90.0\nwidth = 16\nheight = 16\n\
         [render]\nintegrator = \"path\"\nmax_depth = 200\nnoise = 1e-6\n\
         [materials.glow]\nkind = \"emissive\"\nradiance = [1.0, 1.0, 1.0]\nalbedo = [0.8, 0.8, 0.8]\n\
         [[objects]]\nkind = \"mesh\"\nfile = \"{}\"\nmaterial = \"glow\"\n",
        obj.display()
    );
    let furnace = parse_scene(&src, None).unwrap();
    let got = mean(&session(&furnace, 128).wait().unwrap().image()).x;
    let want = 1.0 / (1.0 - 0.8);
    assert!((got - want).abs() < 0.01 * want, "furnace: {got} against {want}");
}

/// A reachable target stops the render before its sample budget, at an estimate at or
/// under the target's square; an unreachable one lets the budget end it.
#[test]
fn the_noise_target_stops_the_render() {
    let (doc, _) = lamp_over_floor("noise = 0.05");
    let s = session(&doc, 4096);
    s.wait().unwrap();
    let spp = s.progress().spp;
    let e = s.noise_estimate().unwrap();
    assert!((caustic::core::adaptive::MIN_SAMPLES..4096).contains(&spp), "{spp} spp");
    assert!(e <= 0.05 * 0.05, "stopped at relMSE {e}");
    let (never, _) = lamp_over_floor("noise = 1e-7");
    let s = session(&never, 40);
    s.wait().unwrap();
    assert_eq!(s.progress().spp, 40);
}
