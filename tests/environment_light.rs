//! The environment light in every integrator: a white ball under a white sky reads 1 (the
//! furnace) in the path tracer, photon mapping, SPPM and VCM, and a mirror ball reads the sky
//! in Whitted; `background` is a constant environment; under an image sky with a sun
//! (assets/sky.exr) the path tracer's strategies agree with each other (light sampling alone,
//! BSDF sampling alone, both by MIS), and photon mapping, SPPM and VCM agree with the path
//! tracer. A photon flux off by the disc, a density that does not match the sampling, a sky
//! read upside down by one of the two, or a VCM weight that treated the sky as a finite light
//! would each show here. Bad input is refused by file, line and key.

mod common;

use caustic::core::image_io::write_image;
use caustic::core::integrator::path::LightStrategy;
use caustic::core::integrator::{Iterative, Sppm, Vcm};
use caustic::core::render::never;
use caustic::core::scene::{IntegratorKind, Scene, load_scene, parse_scene};
use common::{assert_agrees, mean, render_using, render_with, scene_from_str};
use glam::Vec3;
use std::path::{Path, PathBuf};

fn tests_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes")
}

/// A unit ball of `material` filling the view of a 16 x 16 camera, under `sky`.
fn ball_under(material: &str, sky: &str) -> String {
    format!(
        "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 20.0\nwidth = 16\nheight = 16\n\
         [render]\nmax_depth = 64\nphotons = 100000\ncaustic_photons = 1000\n{sky}\n\
         [materials.ball]\n{material}\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = \"ball\"\n"
    )
}

const WHITE_SKY: &str = "[environment]\ncolor = [1.0, 1.0, 1.0]\n";

fn iterated(it: &mut dyn Iterative, scene: &Scene, passes: u32) -> Vec<Vec3> {
    for _ in 0..passes {
        it.iterate_once(scene, &never).unwrap();
    }
    it.film().image()
}

/// A convex white ball under a sky of radiance 1 sends back exactly 1 from every point:
/// every integrator that lights diffuse surfaces from the sky reads it within 0.5%.
#[test]
fn a_white_ball_under_a_white_sky_reads_one_in_every_integrator() {
    let scene =
        scene_from_str(&ball_under("kind = \"diffuse\"\ncolor = [1.0, 1.0, 1.0]", WHITE_SKY));
    let check = |name: &str, img: &[Vec3]| {
        let m = mean(img);
        assert!((m - Vec3::ONE).abs().max_element() < 0.005, "{name}: the furnace reads {m}");
    };
    check("path", &render_with(&scene, IntegratorKind::Path, 64, 1).0.image());
    check("photon", &render_with(&scene, IntegratorKind::Photon, 64, 1).0.image());
    check("sppm", &iterated(&mut Sppm::new(&scene), &scene, 64));
    check("vcm", &iterated(&mut Vcm::new(&scene), &scene, 64));
}

/// Whitted's rule: the sky is seen by the rays that leave the scene (a mirror shows it),
/// and a diffuse surface sends back its albedo times the sky's mean radiance, unshadowed.
/// A perfect mirror ball and a white ball under a white sky read 1 exactly.
#[test]
fn whitted_sees_the_sky_in_a_mirror_and_its_mean_on_a_white_ball() {
    for material in ["kind = \"mirror\"", "kind = \"diffuse\"\ncolor = [1.0, 1.0, 1.0]"] {
        let scene = scene_from_str(&ball_under(material, WHITE_SKY));
        let img = render_with(&scene, IntegratorKind::Whitted, 1, 1).0.image();
        let off = img.iter().map(|p| (*p - Vec3::ONE).abs().max_element()).fold(0.0, f32::max);
        assert!(off < 1e-4, "{material}: {off}");
    }
}

/// `background` is a constant environment: the same light as an `[environment]` of its
/// colour, image for image, and rendered to the furnace's answer.
#[test]
fn the_background_is_a_constant_environment() {
    let material = "kind = \"diffuse\"\ncolor = [1.0, 1.0, 1.0]";
    let env = scene_from_str(&ball_under(material, "[environment]\ncolor = [0.5, 0.5, 0.5]\n"));
    let bg = scene_from_str(
        &ball_under(material, "").replace("[render]\n", "[render]\nbackground = [0.5, 0.5, 0.5]\n"),
    );
    let a = render_with(&env, IntegratorKind::Path, 8, 3).0.image();
    let b = render_with(&bg, IntegratorKind::Path, 8, 3).0.image();
    assert_eq!(a, b);
    let m = mean(&a);
    assert!((m - Vec3::splat(0.5)).abs().max_element() < 0.005, "{m}");
}

/// tests/scenes/sky_floor.toml without its mirror ball, whose caustic of the sun (BSDF
/// sampling's alone) would keep the path tracer's reference noisy.
fn sky_floor() -> Scene {
    let (mut doc, _) = load_scene(&tests_dir().join("sky_floor.toml")).unwrap();
    doc.objects.retain(|o| o.material.as_deref() != Some("chrome"));
    Scene::compile(&doc, &tests_dir()).unwrap()
}

/// Under the image sky, light sampling alone and BSDF sampling alone converge to the image
/// MIS makes: the sky's density, its radiance and their orientation agree.
#[test]
fn each_strategy_of_the_path_tracer_finds_the_same_sky() {
    let scene = sky_floor();
    let mut mis = common::path_tracer(4, LightStrategy::Mis);
    let reference = render_using(&scene, &mut mis, 1024, 1).0.image();
    let mut light = common::path_tracer(4, LightStrategy::LightSamplingOnly);
    let img = render_using(&scene, &mut light, 1024, 2).0.image();
    assert_agrees("light sampling", &img, &reference, 0.01, 0.03);
    let mut bsdf = common::path_tracer(4, LightStrategy::BsdfSamplingOnly);
    let img = render_using(&scene, &mut bsdf, 4096, 3).0.image();
    assert_agrees("BSDF sampling", &img, &reference, 0.02, 0.06);
}

/// Importance sampling pays: under the sky with its sun, the path tracer's relMSE at equal
/// samples (equal rays, and so about equal time) is at most a third of what the same sky
/// sampled uniformly over the sphere gives.
#[test]
fn importance_sampling_the_sky_beats_uniform_directions() {
    use caustic::core::light::Light;
    use caustic::core::metrics::compare;
    let scene = sky_floor();
    let reference = render_with(&scene, IntegratorKind::Path, 4096, 1).0.image();
    let timed = |scene: &Scene| {
        let t = std::time::Instant::now();
        let img = render_with(scene, IntegratorKind::Path, 64, 2).0.image();
        (compare(&img, &reference).unwrap().rel_mse, t.elapsed().as_secs_f64())
    };
    let (importance, t_importance) = timed(&scene);
    let mut uniform = sky_floor();
    for l in &mut uniform.lights.lights {
        if let Light::Environment(e) = l {
            *e = e.clone().sampled_uniformly();
        }
    }
    let (uniform_err, t_uniform) = timed(&uniform);
    println!(
        "sky_floor, 64 spp: relMSE {importance:.3e} in {t_importance:.2} s importance-sampled, \
         {uniform_err:.3e} in {t_uniform:.2} s uniform: {:.1}x",
        uniform_err / importance
    );
    assert!(importance * 3.0 < uniform_err, "{importance} against uniform {uniform_err}");
}

/// Photons and light sub-paths leave the sky from a disc across the scene: photon mapping,
/// SPPM and VCM agree with the path tracer under the image sky.
#[test]
fn photon_mapping_sppm_and_vcm_agree_with_the_path_tracer_under_the_sky() {
    let scene = sky_floor();
    let reference = render_with(&scene, IntegratorKind::Path, 2048, 1).0.image();
    let photon = render_with(&scene, IntegratorKind::Photon, 64, 2).0.image();
    assert_agrees("photon", &photon, &reference, 0.03, 0.08);
    assert_agrees("sppm", &iterated(&mut Sppm::new(&scene), &scene, 256), &reference, 0.03, 0.08);
    assert_agrees("vcm", &iterated(&mut Vcm::new(&scene), &scene, 512), &reference, 0.02, 0.05);
}

/// A scene file with its sky in a temporary folder: `sky.exr` holds `texels` (w x h).
fn sky_scene(
    environment: &str,
    texels: Option<(u32, u32, Vec<Vec3>)>,
) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    if let Some((w, h, px)) = texels {
        write_image(&dir.path().join("sky.exr"), w, h, &px, 0.0).unwrap();
    }
    let file = dir.path().join("scene.toml");
    let src = ball_under("kind = \"diffuse\"\ncolor = [0.5, 0.5, 0.5]", environment);
    std::fs::write(&file, src).unwrap();
    (dir, file)
}

fn refused(environment: &str, texels: Option<(u32, u32, Vec<Vec3>)>) -> (String, String) {
    let (_dir, file) = sky_scene(environment, texels);
    match load_scene(&file) {
        Ok(_) => panic!("accepted: {environment}"),
        Err(e) => (e.key.clone().unwrap_or_default(), e.to_string()),
    }
}

/// A missing or unreadable image, a non-finite texel, a negative intensity, an image with
/// a colour, a background with an environment, an unknown key: each refused by key.
#[test]
fn bad_skies_are_refused_by_key() {
    let (key, e) = refused("[environment]\nimage = \"none.exr\"\n", None);
    assert_eq!(key, "environment.image", "{e}");
    assert!(e.contains("none.exr"), "{e}");
    let mut px = vec![Vec3::ONE; 8];
    px[5] = Vec3::new(1.0, f32::INFINITY, 1.0);
    let (key, e) = refused("[environment]\nimage = \"sky.exr\"\n", Some((4, 2, px)));
    assert_eq!(key, "environment.image", "{e}");
    assert!(e.contains("texel (1, 1)"), "{e}");
    let (key, e) = refused("[environment]\nintensity = -1.0\n", None);
    assert_eq!(key, "environment.intensity", "{e}");
    let (key, e) = refused(
        "[environment]\nimage = \"sky.exr\"\ncolor = [1.0, 1.0, 1.0]\n",
        Some((2, 1, vec![Vec3::ONE; 2])),
    );
    assert_eq!(key, "environment.color", "{e}");
    let (key, e) = refused("[environment]\nsun = 1.0\n", None);
    assert_eq!(key, "environment.sun", "{e}");
    assert!(e.contains("scene.toml:12:"), "the line of the key: {e}");
    let both = ball_under("kind = \"diffuse\"", WHITE_SKY)
        .replace("[render]\n", "[render]\nbackground = [0.1, 0.1, 0.1]\n");
    let e = parse_scene(&both, None).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("render.background"), "{e}");
    // An unreadable file where the image should be.
    let (dir, file) = sky_scene("[environment]\nimage = \"sky.exr\"\n", None);
    std::fs::write(dir.path().join("sky.exr"), b"not an image").unwrap();
    let e = load_scene(&file).map(|_| ()).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("environment.image"), "{e}");
}

/// The `[environment]` table survives a save and a load, and its rotation turns the sky.
#[test]
fn the_environment_round_trips_and_turns() {
    let (doc, _) = load_scene(&tests_dir().join("sky_floor.toml")).unwrap();
    let again = parse_scene(&doc.to_toml(), None).unwrap();
    assert_eq!(again.environment, doc.environment);
    let env = doc.environment.as_ref().unwrap();
    let turned = env.rotation() * Vec3::Z;
    let want = Vec3::new(30f32.to_radians().sin(), 0.0, 30f32.to_radians().cos());
    assert!((turned - want).length() < 1e-5, "{turned}");
}

/// A Radiance HDR sky is read as linear radiance (RGBE keeps about 1% of each value).
#[test]
fn a_radiance_hdr_sky_is_read() {
    use image::Rgb;
    use image::codecs::hdr::HdrEncoder;
    let dir = tempfile::tempdir().unwrap();
    let px: Vec<Rgb<f32>> = (0..8).map(|i| Rgb([0.5 + i as f32, 2.0, 100.0])).collect();
    let file = std::fs::File::create(dir.path().join("sky.hdr")).unwrap();
    HdrEncoder::new(std::io::BufWriter::new(file)).encode(&px, 4, 2).unwrap();
    let src = ball_under("kind = \"diffuse\"", "[environment]\nimage = \"sky.hdr\"\n");
    std::fs::write(dir.path().join("scene.toml"), src).unwrap();
    let (_, scene) = load_scene(&dir.path().join("scene.toml")).unwrap();
    let env = scene.lights.environment().expect("the sky");
    // Straight up is the top row's value, the mean of its four texels across the pole.
    let up = env.radiance(Vec3::Y);
    let want = Vec3::new(2.0, 2.0, 100.0);
    assert!(((up - want) / want).abs().max_element() < 0.01, "{up}");
}
