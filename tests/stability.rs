//! Numerical stability: random scenes never produce a non-finite sample with any
//! integrator, and dielectrics behave at their edges (IOR 1.0001 and 4, a camera inside
//! glass, nested spheres, energy through glass in a white furnace).

mod common;

use caustic::core::scene::{IntegratorKind, Scene};
use caustic::core::stress::random_scene::render_random_scene;
use glam::Vec3;

#[test]
fn random_scenes_never_produce_a_non_finite_sample() {
    let base = common::scenes_dir();
    let mut rendered = 0;
    for seed in 0..40 {
        match render_random_scene(seed, &base) {
            None => continue,
            Some(Ok(counts)) => rendered += counts.scenes,
            Some(Err(e)) => panic!("{e}"),
        }
    }
    assert!(rendered >= 30, "only {rendered} random scenes were valid");
}

fn mean(scene: &Scene, kind: IntegratorKind, spp: u32) -> Vec3 {
    let (film, stats, _) = common::render_with(scene, kind, spp, 3);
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
    assert!((w.x - 2.25).abs() < 0.03, "camera inside glass, Whitted: {w}");
}

/// Rays that graze a glass sphere (impact parameter 1 - 1e-2 .. 1 - 1e-7 of the radius,
/// where Fresnel reflection tends to one and refraction to the critical angle) in the
/// white furnace: every sample is finite and the mean stays at the furnace's radiance.
#[test]
fn grazing_rays_on_glass_keep_energy() {
    use caustic::core::integrator::RayCounter;
    use caustic::core::math::Ray;
    use caustic::core::sampler::{AnySampler, PixelSampler};
    for ior in [1.5f32, 4.0] {
        let scene = furnace_with(&format!(
            "[materials.glass]\nkind = \"dielectric\"\nior = {ior}\n\
             [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 0.8\nmaterial = \"glass\"\n"
        ));
        let integ = common::integrator(IntegratorKind::Path, &scene);
        for k in 2..=7 {
            let b = 0.8 * (1.0 - 10f32.powi(-k));
            let ray = Ray::new(Vec3::new(b, 0.0, 3.0), Vec3::new(0.0, 0.0, -1.0));
            let mut counter = RayCounter::default();
            let mut sum = 0.0f64;
            let n = 4000;
            for i in 0..n {
                let mut sampler = AnySampler::independent(k as u64);
                sampler.start_pixel_sample(i, 0);
                let l = integ.radiance(&scene, &ray.into(), &mut sampler, &mut counter);
                assert!(l.is_finite(), "IOR {ior}, b = {b}: sample {l}");
                sum += l.x as f64;
            }
            let mean = sum / n as f64;
            assert!(
                (mean - 1.0).abs() < 0.02,
                "IOR {ior}, impact parameter 1 - 1e-{k}: mean radiance {mean}"
            );
        }
    }
}

/// Rough materials at the ends of their range: a roughness of 1e-6 (below GGX's floor, a
/// near-delta lobe) and of 1.0, on metal, glass and plastic, render with every integrator
/// without a non-finite sample; in the white furnace the glass keeps its energy when
/// nearly smooth and loses only what single scattering cannot return when rough.
#[test]
fn extreme_roughnesses_stay_finite_and_keep_energy() {
    for roughness in [1e-6f32, 1.0] {
        let scene = common::scene_from_str(&format!(
            "[camera]\nposition = [0.0, 1.0, 3.0]\nlook_at = [0.0, 0.5, 0.0]\nfov_y = 45.0\nwidth = 24\nheight = 16\n\
             [render]\nmax_depth = 8\n\
             [materials.floor]\nkind = \"diffuse\"\n\
             [materials.gold]\nkind = \"conductor\"\nmetal = \"gold\"\nroughness = {roughness}\n\
             [materials.glass]\nkind = \"dielectric\"\nroughness = {roughness}\n\
             [materials.paint]\nkind = \"plastic\"\nroughness = {roughness}\n\
             [materials.lamp]\nkind = \"emissive\"\nradiance = [30.0, 30.0, 30.0]\n\
             [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nmaterial = \"floor\"\n\
             [[objects]]\nkind = \"sphere\"\ncenter = [-0.8, 0.4, 0.0]\nradius = 0.4\nmaterial = \"gold\"\n\
             [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.4, 0.0]\nradius = 0.4\nmaterial = \"glass\"\n\
             [[objects]]\nkind = \"sphere\"\ncenter = [0.8, 0.4, 0.0]\nradius = 0.4\nmaterial = \"paint\"\n\
             [[objects]]\nkind = \"sphere\"\ncenter = [0.5, 2.0, 1.0]\nradius = 0.1\nmaterial = \"lamp\"\n\
             [[lights]]\nkind = \"point\"\nposition = [-1.0, 2.0, 1.0]\nintensity = [3.0, 3.0, 3.0]\n"
        ));
        for &kind in IntegratorKind::ALL {
            let m = mean(&scene, kind, 4);
            assert!(m.is_finite() && m.max_element() > 0.0, "{} at {roughness}: {m}", kind.name());
        }
        let furnace = furnace_with(&format!(
            "[materials.glass]\nkind = \"dielectric\"\nior = 1.5\nroughness = {roughness}\n\
             [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 0.8\nmaterial = \"glass\"\n"
        ));
        let m = mean(&furnace, IntegratorKind::Path, 64);
        // At alpha 1 each crossing keeps about 85%: two crossings and more, about 0.7.
        let lowest = if roughness < 1e-3 { 0.99 } else { 0.6 };
        assert!(m.x < 1.01 && m.x > lowest, "rough glass {roughness} in the furnace: {m}");
    }
}
