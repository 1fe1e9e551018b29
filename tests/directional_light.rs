//! The directional light (a sun, with and without an angle) in every integrator: Whitted's
//! direct light on a floor is albedo / pi * E cos(theta) and zero in the sphere's shadow; the
//! path tracer agrees there, and with an angle it finds the same irradiance and a penumbra;
//! photon mapping, SPPM and VCM (whose light sub-paths leave a disc across the scene, their
//! first hits weighted without the distance a finite light's have) agree with the path
//! tracer's image for both suns. A wrong disc area, a photon flux off by the disc, a cone's
//! radiance or density off, or a VCM weight that treated the sun as a finite light would
//! each show as a bias here.

mod common;

use caustic::core::describe::Value;
use caustic::core::integrator::{Iterative, Sppm, Vcm};
use caustic::core::math::Ray;
use caustic::core::render::never;
use caustic::core::sampler::{AnySampler, SamplerKind};
use caustic::core::scene::{IntegratorKind, Scene, load_scene};
use glam::Vec3;
use std::path::{Path, PathBuf};

const SUN: [f32; 3] = [-0.3, -1.0, -0.2];
const E: f32 = 3.0;

/// tests/scenes/sun_floor.toml: a 4 m square floor (a rectangle, so that everything lit lies
/// within the scene's bounds) and a diffuse ball under the sun; and, if `glass`, a glass
/// ball throwing a caustic.
fn sunny(glass: bool) -> Scene {
    sunny_at(glass, 0.0)
}

/// The same under a sun `angle` degrees in radius.
fn sunny_at(glass: bool, angle: f32) -> Scene {
    let (mut doc, _) = load_scene(&tests_dir().join("sun_floor.toml")).unwrap();
    doc.lights[0].params.set("angle", Value::Float(angle));
    if glass {
        let mut ball = doc.objects[1].clone();
        ball.material = Some("glass".into());
        ball.shape.params.set("center", Value::Triple([-0.9, 0.5, 0.6]));
        ball.shape.params.set("radius", Value::Float(0.35));
        doc.objects.push(ball);
    }
    Scene::compile(&doc, &tests_dir()).unwrap()
}

fn tests_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes")
}

fn radiance_at(scene: &Scene, kind: IntegratorKind, x: f32, z: f32, n: u32) -> Vec3 {
    let integ = common::integrator(kind, scene);
    let mut sampler = AnySampler::new(SamplerKind::Independent, 5);
    let mut counter = Default::default();
    let ray = Ray::new(Vec3::new(x, 3.0, z), Vec3::NEG_Y).into();
    (0..n).map(|_| integ.radiance(scene, &ray, &mut sampler, &mut counter)).sum::<Vec3>() / n as f32
}

#[test]
fn whitted_and_the_path_tracer_see_the_suns_irradiance_and_shadow() {
    let scene = sunny(false);
    let cos = (-Vec3::from(SUN).normalize()).y;
    let want = 0.5 / std::f32::consts::PI * E * cos;
    let lit = radiance_at(&scene, IntegratorKind::Whitted, -1.5, -1.5, 1);
    assert!((lit.x - want).abs() < 1e-4 * want, "lit floor {} vs {want}", lit.x);
    // The ball's shadow falls down-sun of it: just outside its footprint on that side (a
    // ray from there towards the sun passes 0.26 m from the ball's centre).
    let shadow = radiance_at(&scene, IntegratorKind::Whitted, -0.05, -0.233, 1);
    assert_eq!(shadow, Vec3::ZERO, "in the shadow");
    // The path tracer adds only the light the ball throws back, faint far from it.
    let path = radiance_at(&scene, IntegratorKind::Path, -1.5, -1.5, 4096);
    assert!(path.x >= want * 0.999 && path.x < want * 1.02, "path {} vs {want}", path.x);
}

/// A sun with an angle lights the open floor as the delta sun does (the cap's mean cosine
/// is its centre's), and its shadow's edge is a penumbra where the delta sun's is sharp;
/// Whitted reads it as its centre.
#[test]
fn a_sun_with_an_angle_gives_the_same_light_and_a_soft_shadow() {
    let (delta, wide) = (sunny(false), sunny_at(false, 5.0));
    let cos = (-Vec3::from(SUN).normalize()).y;
    let want = 0.5 / std::f32::consts::PI * E * cos;
    let lit = radiance_at(&wide, IntegratorKind::Path, -1.5, -1.5, 4096);
    assert!(lit.x >= want * 0.995 && lit.x < want * 1.02, "lit floor {} vs {want}", lit.x);
    let whitted = radiance_at(&wide, IntegratorKind::Whitted, -1.5, -1.5, 1);
    assert!((whitted.x - want).abs() < 1e-4 * want, "Whitted {} vs {want}", whitted.x);
    // 1 cm inside the delta sun's shadow edge (its ray from (-0.237, -0.08) grazes the
    // ball): dark under it, about half lit under the 5-degree disc.
    let (x, z) = (-0.227, -0.08);
    assert_eq!(radiance_at(&delta, IntegratorKind::Whitted, x, z, 1), Vec3::ZERO);
    let soft = radiance_at(&wide, IntegratorKind::Path, x, z, 4096).x;
    assert!(soft > 0.1 * want && soft < 0.9 * want, "penumbra {soft} of {want}");
}

#[test]
fn photon_mapping_sppm_and_vcm_agree_with_the_path_tracer_under_the_sun() {
    // A sun of 10 degrees: its image in the glass ball spans pixels (a smaller one, a
    // speck a few samples find, leaves each image's block there noisier than the bounds).
    for angle in [0.0, 10.0] {
        agree_under_the_sun(angle);
    }
}

fn agree_under_the_sun(angle: f32) {
    let scene = sunny_at(true, angle);
    let reference = common::render_with(&scene, IntegratorKind::Path, 2048, 1).0.image();
    let assert_agrees = common::assert_agrees;
    let photon = common::render_with(&scene, IntegratorKind::Photon, 64, 2).0.image();
    assert_agrees(&format!("photon, angle {angle}"), &photon, &reference, 0.03, 0.08);
    let mut sppm = Sppm::new(&scene);
    for _ in 0..256 {
        sppm.iterate_once(&scene, &never).unwrap();
    }
    assert_agrees(&format!("sppm, angle {angle}"), &sppm.film().image(), &reference, 0.03, 0.08);
    let mut vcm = Vcm::new(&scene);
    for _ in 0..512 {
        vcm.iterate_once(&scene, &never).unwrap();
    }
    assert_agrees(&format!("vcm, angle {angle}"), &vcm.film().image(), &reference, 0.02, 0.05);
}

#[test]
fn a_sun_wider_than_a_hemisphere_or_a_negative_angle_is_refused_by_its_key() {
    let e = match load_scene(&tests_dir().join("sun_angle.toml")) {
        Ok(_) => panic!("a sun 95 degrees in radius was accepted"),
        Err(e) => e,
    };
    assert_eq!((e.key.as_deref(), e.line), (Some("lights[0].angle"), Some(16)), "{e}");
    assert!(e.message.contains("at most 90"), "{e}");
    let src = std::fs::read_to_string(tests_dir().join("sun_angle.toml")).unwrap();
    for bad in ["-1.0", "nan"] {
        let e = caustic::core::scene::parse_scene(&src.replace("95.0", bad), None).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("lights[0].angle"), "{bad}: {e}");
    }
    assert!(caustic::core::scene::parse_scene(&src.replace("95.0", "90.0"), None).is_ok());
    let zero = src.replace("direction = [0.0, -1.0, 0.0]", "direction = [0.0, 0.0, 0.0]");
    let e = caustic::core::scene::parse_scene(&zero, None).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("lights[0].direction"));
}
