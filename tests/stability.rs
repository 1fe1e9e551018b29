//! Numerical stability: random scenes never produce a non-finite sample with any
//! integrator, and dielectrics behave at their edges (IOR 1.0001 and 4, a camera inside
//! glass, nested spheres, energy through glass in a white furnace).

mod common;

use caustic::core::integrator::{self};
use caustic::core::math::Pcg32;
use caustic::core::render::{RenderOptions, render};
use caustic::core::scene::{IntegratorKind, Scene, parse_scene};
use glam::Vec3;
use std::fmt::Write as _;
use std::path::Path;

/// A random scene: spheres, planes, quadrics and a mesh with random materials, lights and
/// camera.
fn random_scene(seed: u64) -> String {
    let mut r = Pcg32::new(seed, 77);
    let mut f = |lo: f32, hi: f32| lo + (hi - lo) * r.next_f32();
    let mut s = String::new();
    let cam = [f(-3.0, 3.0), f(0.2, 3.0), f(2.0, 5.0)];
    let _ = write!(
        s,
        "[camera]\nposition = [{}, {}, {}]\nlook_at = [{}, {}, {}]\nfov_y = {}\nwidth = 12\nheight = 9\n\
         [render]\nmax_depth = 8\nphotons = 3000\ncaustic_photons = 6000\nk_nearest = 8\nbackground = [{}, {}, {}]\n",
        cam[0],
        cam[1],
        cam[2],
        f(-0.5, 0.5),
        f(0.0, 1.0),
        f(-0.5, 0.5),
        f(10.0, 120.0),
        f(0.0, 0.3),
        f(0.0, 0.3),
        f(0.0, 0.3)
    );
    let kinds = ["diffuse", "phong", "mirror", "dielectric", "emissive"];
    for (i, k) in kinds.iter().enumerate() {
        let _ = write!(s, "[materials.m{i}]\nkind = \"{k}\"\n");
        match *k {
            "dielectric" => {
                let _ = writeln!(s, "ior = {}", f(1.0, 3.0));
            }
            "emissive" => {
                let _ = writeln!(
                    s,
                    "radiance = [{}, {}, {}]",
                    f(0.0, 50.0),
                    f(0.0, 50.0),
                    f(0.0, 50.0)
                );
            }
            "phong" => {
                let _ = writeln!(s, "shininess = {}", f(0.0, 2000.0));
            }
            _ => {}
        }
    }
    for _ in 0..(f(0.0, 3.0) as u32) {
        let _ = write!(
            s,
            "[[lights]]\nkind = \"point\"\nposition = [{}, {}, {}]\nintensity = [{}, {}, {}]\n",
            f(-2.0, 2.0),
            f(0.0, 3.0),
            f(-2.0, 2.0),
            f(0.0, 20.0),
            f(0.0, 20.0),
            f(0.0, 20.0)
        );
    }
    for _ in 0..(f(2.0, 7.0) as u32) {
        let m = (f(0.0, 4.999)) as u32;
        let m_opaque = (f(0.0, 3.999)) as u32; // planes and quadrics cannot be emissive
        match f(0.0, 4.0) as u32 {
            0 => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"sphere\"\ncenter = [{}, {}, {}]\nradius = {}\nmaterial = \"m{m}\"\n",
                    f(-1.0, 1.0),
                    f(0.0, 1.5),
                    f(-1.0, 1.0),
                    f(0.01, 0.8)
                );
            }
            1 => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"plane\"\npoint = [0.0, {}, 0.0]\nnormal = [{}, 1.0, {}]\nmaterial = \"m{m_opaque}\"\n",
                    f(-0.5, 0.0),
                    f(-0.3, 0.3),
                    f(-0.3, 0.3)
                );
            }
            2 => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"quadric\"\ncoefficients = {{ a = {}, e = {}, h = {}, g = {}, j = {} }}\nclip = {{ min = [-0.5, -0.5, -0.5], max = [0.5, 0.5, 0.5] }}\nmaterial = \"m{m_opaque}\"\n[objects.transform]\ntranslate = [{}, {}, {}]\nrotate = [{}, {}, {}]\n",
                    f(-1.0, 1.0),
                    f(-1.0, 1.0),
                    f(-1.0, 1.0),
                    f(-0.5, 0.5),
                    f(-0.3, 0.1),
                    f(-1.0, 1.0),
                    f(0.0, 1.0),
                    f(-1.0, 1.0),
                    f(0.0, 360.0),
                    f(0.0, 360.0),
                    f(0.0, 360.0)
                );
            }
            _ => {
                let _ = write!(
                    s,
                    "[[objects]]\nkind = \"mesh\"\nfile = \"../assets/torus.obj\"\nmaterial = \"m{m}\"\n[objects.transform]\ntranslate = [{}, {}, {}]\nscale = [{}, {}, {}]\n",
                    f(-1.0, 1.0),
                    f(0.0, 1.0),
                    f(-1.0, 1.0),
                    f(0.2, 3.0),
                    f(0.2, 3.0),
                    f(0.2, 3.0)
                );
            }
        }
    }
    s
}

#[test]
fn random_scenes_never_produce_a_non_finite_sample() {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let mut rendered = 0;
    for seed in 0..40 {
        let src = random_scene(seed);
        let Ok(doc) = parse_scene(&src, None) else {
            continue;
        };
        let scene = Scene::compile(&doc, &base).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        for kind in [
            IntegratorKind::Whitted,
            IntegratorKind::Path,
            IntegratorKind::Photon,
        ] {
            let integ = integrator::create(kind, &scene).unwrap();
            let (film, stats) = render(
                &scene,
                integ.as_ref(),
                &RenderOptions {
                    spp: 3,
                    seed,
                    ..Default::default()
                },
            );
            assert_eq!(
                stats.non_finite,
                0,
                "seed {seed}, {}: non-finite samples\n{src}",
                kind.name()
            );
            assert_eq!(film.non_finite_count(), 0);
        }
        let mut sppm = caustic::core::integrator::sppm::Sppm::new(&scene);
        for _ in 0..2 {
            sppm.iterate(&scene);
        }
        assert!(
            sppm.film().image().iter().all(|p| p.is_finite()),
            "seed {seed}: SPPM\n{src}"
        );
        rendered += 1;
    }
    assert!(rendered >= 30, "only {rendered} random scenes were valid");
}

fn mean(scene: &Scene, kind: IntegratorKind, spp: u32) -> Vec3 {
    let integ = integrator::create(kind, scene).unwrap();
    let (film, stats) = render(
        scene,
        integ.as_ref(),
        &RenderOptions {
            spp,
            seed: 3,
            ..Default::default()
        },
    );
    assert_eq!(stats.non_finite, 0);
    let img = film.image();
    img.iter().fold(Vec3::ZERO, |a, &b| a + b) / img.len() as f32
}

/// A white furnace (camera inside a uniformly glowing enclosure: an inward-facing emissive
/// sphere seen through the background of radiance 1) with a glass object inside: glass
/// neither creates nor destroys energy, so the image stays at the enclosure's radiance.
fn furnace_with(object: &str) -> Scene {
    common::scene_from_str(&format!(
        "[camera]\nposition = [0.0, 0.0, 2.5]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 50.0\nwidth = 16\nheight = 16\n\
         [render]\nintegrator = \"path\"\nmax_depth = 60\nbackground = [1.0, 1.0, 1.0]\n{object}"
    ))
}

#[test]
fn glass_in_a_white_furnace_keeps_energy_for_extreme_iors() {
    for ior in [1.0001f32, 1.5, 4.0] {
        let scene = furnace_with(&format!(
            "[materials.glass]\nkind = \"dielectric\"\nior = {ior}\n\
             [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 0.8\nmaterial = \"glass\"\n"
        ));
        let m = mean(&scene, IntegratorKind::Path, 64);
        assert!((m.x - 1.0).abs() < 0.01, "IOR {ior}: furnace radiance {m}");
    }
}

#[test]
fn nested_spheres_and_a_camera_inside_glass_stay_in_the_furnace() {
    // A glass sphere inside another: caustic tracks no media, so each interface is glass
    // against air, but every crossing still conserves energy. And a camera inside a large
    // glass sphere sees the furnace too.
    let nested = furnace_with(
        "[materials.glass]\nkind = \"dielectric\"\nior = 1.5\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 0.9\nmaterial = \"glass\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.1, 0.0, 0.0]\nradius = 0.4\nmaterial = \"glass\"\n",
    );
    let m = mean(&nested, IntegratorKind::Path, 64);
    assert!((m.x - 1.0).abs() < 0.01, "nested: {m}");
    let inside = furnace_with(
        "[materials.glass]\nkind = \"dielectric\"\nior = 1.5\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 2.0]\nradius = 1.5\nmaterial = \"glass\"\n",
    );
    // From inside a denser medium the radiance is n^2 times larger (radiance is not
    // invariant across an interface): 1.5^2 = 2.25.
    let m = mean(&inside, IntegratorKind::Path, 64);
    assert!((m.x - 2.25).abs() < 0.03, "camera inside glass: {m}");
    let w = mean(&inside, IntegratorKind::Whitted, 1);
    assert!(
        (w.x - 2.25).abs() < 0.03,
        "camera inside glass, Whitted: {w}"
    );
}
