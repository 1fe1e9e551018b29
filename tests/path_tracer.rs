//! The path tracer against analytic answers: a white furnace, the irradiance of a sphere
//! light by each sampling strategy, agreement with Whitted on direct light, and no
//! non-finite pixel on any example scene.

mod common;

use caustic::core::integrator::Integrator;
use caustic::core::integrator::path::LightStrategy;
use caustic::core::scene::{IntegratorKind, Scene, load_scene};
use common::{CAMERA, integrator, scene_from_str};
use glam::Vec3;
use std::fmt::Write as _;

fn mean_image(scene: &Scene, integ: &mut dyn Integrator, spp: u32) -> Vec3 {
    let (film, _) = common::render_using(scene, integ, spp, 5);
    let img = film.image();
    img.iter().fold(Vec3::ZERO, |a, &b| a + b) / img.len() as f32
}

/// A subdivided icosahedron OBJ, wound so its faces point inwards.
fn inward_icosphere(levels: u32) -> String {
    let (v, f) = common::icosphere(levels);
    let mut s = String::new();
    for p in &v {
        let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
    }
    for [a, b, c] in f {
        // Reversed winding: normals point to the centre.
        let _ = writeln!(s, "f {} {} {}", a + 1, c + 1, b + 1);
    }
    s
}

#[test]
fn white_furnace_converges_to_le_over_one_minus_albedo() {
    let dir = tempfile::tempdir().unwrap();
    let obj = dir.path().join("sphere.obj");
    std::fs::write(&obj, inward_icosphere(2)).unwrap();
    let src = format!(
        "[camera]\nposition = [0.0, 0.0, 0.3]\nlook_at = [0.0, 0.0, -1.0]\nfov_y = 90.0\nwidth = 16\nheight = 16\n\
         [render]\nintegrator = \"path\"\nmax_depth = 200\n\
         [materials.glow]\nkind = \"emissive\"\nradiance = [1.0, 1.0, 1.0]\nalbedo = [0.8, 0.8, 0.8]\n\
         [[objects]]\nkind = \"mesh\"\nfile = \"{}\"\nmaterial = \"glow\"\n",
        obj.display()
    );
    let scene = scene_from_str(&src);
    let mut integ = integrator(IntegratorKind::Path, &scene);
    let mean = mean_image(&scene, integ.as_mut(), 256);
    let want = 1.0 / (1.0 - 0.8);
    assert!((mean.x - want).abs() < 0.01 * want, "furnace radiance {mean} vs {want}");
    // Whitted sees only the emission of the wall (no light sampling of area lights).
    let mut whitted = integrator(IntegratorKind::Whitted, &scene);
    assert!((mean_image(&scene, whitted.as_mut(), 1).x - 1.0).abs() < 1e-5);
}

#[test]
fn sphere_light_irradiance_by_each_strategy() {
    // A white Lambertian floor under a sphere light of radiance L, radius r, at height d:
    // E = pi L (r/d)^2, so the floor's radiance is L (r/d)^2 (albedo 1, direct light only).
    let (l, r, d) = (10.0f32, 0.1f32, 1.0f32);
    let src = format!(
        "[camera]\nposition = [0.0, 1.0, 2.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 1.0\nwidth = 8\nheight = 8\n\
         [render]\nintegrator = \"path\"\nmax_depth = 1\n\
         [materials.white]\nkind = \"diffuse\"\ncolor = [1.0, 1.0, 1.0]\n\
         [materials.lamp]\nkind = \"emissive\"\nradiance = [{l}, {l}, {l}]\n\
         [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nmaterial = \"white\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, {d}, 0.0]\nradius = {r}\nmaterial = \"lamp\"\n"
    );
    let scene = scene_from_str(&src);
    let want = l * (r / d) * (r / d);
    for (strategy, spp, tol) in [
        (LightStrategy::Mis, 64, 0.01),
        (LightStrategy::LightSamplingOnly, 64, 0.01),
        (LightStrategy::BsdfSamplingOnly, 4096, 0.03),
    ] {
        let mut pt = common::path_tracer(1, strategy);
        let got = mean_image(&scene, &mut pt, spp).x;
        assert!((got - want).abs() < tol * want, "{strategy:?}: {got} vs {want}");
    }
}

#[test]
fn path_tracer_matches_whitted_on_direct_point_light() {
    let src = format!(
        "{CAMERA}[render]\nmax_depth = 1\n[materials.w]\nkind = \"phong\"\ncolor = [0.5, 0.25, 0.1]\nspecular = [0.3, 0.3, 0.3]\nshininess = 20.0\n\
         [[lights]]\nkind = \"point\"\nposition = [0.5, 0.3, 2.0]\nintensity = [4.0, 4.0, 4.0]\n\
         [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"w\"\n"
    );
    let scene = scene_from_str(&src);
    let w = mean_image(&scene, integrator(IntegratorKind::Whitted, &scene).as_mut(), 4);
    let p = mean_image(&scene, integrator(IntegratorKind::Path, &scene).as_mut(), 4);
    assert!((w - p).abs().max_element() < 1e-4 * w.max_element(), "{w} vs {p}");
    assert!(w.max_element() > 0.05);
}

#[test]
fn no_example_scene_produces_a_non_finite_pixel() {
    let dir = common::scenes_dir();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let (mut doc, _) = load_scene(&path).unwrap();
        doc.camera.width = 48;
        doc.camera.height = 36;
        let scene = common::compile(&doc);
        for kind in [IntegratorKind::Whitted, IntegratorKind::Path] {
            let (film, stats, _) = common::render_with(&scene, kind, 4, 2);
            assert_eq!(stats.non_finite, 0, "{} with {}", path.display(), kind.name());
            assert_eq!(film.non_finite_count(), 0, "{} with {}", path.display(), kind.name());
        }
    }
}
