//! The directional light (a sun without an angle) in every integrator: Whitted's direct light
//! on a floor is albedo / pi * E cos(theta) and zero in the sphere's shadow; the path tracer
//! agrees there; and photon mapping, SPPM and VCM (whose light sub-paths leave a disc across
//! the scene, their first hits weighted without the distance a finite light's have) agree
//! with the path tracer's image. A wrong disc area, a photon flux off by the disc, or a VCM
//! weight that treated the sun as a finite light would each show as a bias here.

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
    let (mut doc, _) = load_scene(&tests_dir().join("sun_floor.toml")).unwrap();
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

#[test]
fn photon_mapping_sppm_and_vcm_agree_with_the_path_tracer_under_the_sun() {
    let scene = sunny(true);
    let reference = common::render_with(&scene, IntegratorKind::Path, 2048, 1).0.image();
    let assert_agrees = common::assert_agrees;
    let photon = common::render_with(&scene, IntegratorKind::Photon, 64, 2).0.image();
    assert_agrees("photon", &photon, &reference, 0.03, 0.08);
    let mut sppm = Sppm::new(&scene);
    for _ in 0..256 {
        sppm.iterate_once(&scene, &never).unwrap();
    }
    assert_agrees("sppm", &sppm.film().image(), &reference, 0.03, 0.08);
    let mut vcm = Vcm::new(&scene);
    for _ in 0..512 {
        vcm.iterate_once(&scene, &never).unwrap();
    }
    assert_agrees("vcm", &vcm.film().image(), &reference, 0.02, 0.05);
}

#[test]
fn a_sun_with_an_angle_is_refused_by_its_key_until_it_is_built() {
    let e = match load_scene(&tests_dir().join("sun_angle.toml")) {
        Ok(_) => panic!("a sun with an angle was accepted"),
        Err(e) => e,
    };
    assert_eq!((e.key.as_deref(), e.line), (Some("lights[0].angle"), Some(16)), "{e}");
    assert!(e.message.contains("not supported yet"), "{e}");
    let src = std::fs::read_to_string(tests_dir().join("sun_angle.toml")).unwrap();
    let zero = src.replace("direction = [0.0, -1.0, 0.0]", "direction = [0.0, 0.0, 0.0]");
    let e = caustic::core::scene::parse_scene(&zero, None).unwrap_err();
    assert_eq!(e.key.as_deref(), Some("lights[0].direction"));
}
