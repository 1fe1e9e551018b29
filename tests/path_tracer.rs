//! The path tracer against analytic answers: a white furnace, the irradiance of a sphere
//! light by each sampling strategy, agreement with Whitted on direct light, and no
//! non-finite pixel on any example scene; both samplers unbiased and repeatable, and the
//! Sobol sampler's lower error where the integrand is smooth.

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

/// A white floor under a sphere light seen through a narrow camera: every pixel's direct
/// light is the same smooth integral over the light, L (r/d)^2.
fn lit_floor(sampler: &str, width: u32) -> (Scene, f32) {
    let (l, r, d) = (10.0f32, 0.3f32, 1.0f32);
    let src = format!(
        "[camera]\nposition = [0.0, 1.0, 2.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 1.0\nwidth = {width}\nheight = {width}\n\
         [render]\nintegrator = \"path\"\nmax_depth = 1\nsampler = \"{sampler}\"\n\
         [materials.white]\nkind = \"diffuse\"\ncolor = [1.0, 1.0, 1.0]\n\
         [materials.lamp]\nkind = \"emissive\"\nradiance = [{l}, {l}, {l}]\n\
         [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nmaterial = \"white\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, {d}, 0.0]\nradius = {r}\nmaterial = \"lamp\"\n"
    );
    // Exactly: the solid angle of the cap seen from the floor, cosine-weighted.
    let sin2 = (r / d) * (r / d);
    (scene_from_str(&src), l * sin2)
}

#[test]
fn sobol_samples_halve_the_error_of_independent_ones_on_smooth_direct_light() {
    // Light sampling alone: each pixel estimates a smooth integral over the light's cone.
    // Errors are measured per pixel against a 4096-sample render (its own noise is 1/8 of
    // the independent error at 64 samples).
    let render = |sampler: &str, spp: u32, seed: u64| {
        let (scene, _) = lit_floor(sampler, 16);
        let mut pt = common::path_tracer(1, LightStrategy::LightSamplingOnly);
        common::render_using(&scene, &mut pt, spp, seed).0.image()
    };
    let reference = render("independent", 4096, 99);
    let (_, want) = lit_floor("sobol", 1);
    let rms_error = |sampler: &str| {
        let img = render(sampler, 64, 3);
        let mse =
            img.iter().zip(&reference).map(|(p, r)| ((p.x - r.x) as f64).powi(2)).sum::<f64>()
                / img.len() as f64;
        let mean = img.iter().map(|p| p.x as f64).sum::<f64>() / img.len() as f64;
        (mse.sqrt() / want as f64, mean)
    };
    let (sobol, sobol_mean) = rms_error("sobol");
    let (independent, independent_mean) = rms_error("independent");
    assert!(
        sobol < 0.5 * independent,
        "relative RMS error: sobol {sobol:.2e}, independent {independent:.2e}"
    );
    // Both unbiased: the means over 256 pixels agree with the exact value at the centre
    // (the pixels off the centre see the light 0.1% dimmer on average).
    for (name, mean) in [("sobol", sobol_mean), ("independent", independent_mean)] {
        assert!((mean - want as f64).abs() < 0.005 * want as f64, "{name}: mean {mean} vs {want}");
    }
}

#[test]
fn both_samplers_repeat_on_one_and_two_threads_and_agree_on_the_cornell_box() {
    let path = common::scenes_dir().join("box_glass_mirror.toml");
    let (mut doc, _) = caustic::core::scene::load_scene_doc(&path).unwrap();
    doc.camera.width = 48;
    doc.camera.height = 48;
    let mut means = Vec::new();
    for sampler in caustic::core::sampler::SamplerKind::ALL {
        doc.render.sampler = sampler;
        let scene = common::compile(&doc);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| common::render_scene(&scene, 32, 4))
        };
        let one = run(1);
        assert!(one == run(2), "{sampler:?}: images differ between 1 and 2 threads");
        let img = one.image();
        means.push(img.iter().fold(Vec3::ZERO, |a, &b| a + b) / img.len() as f32);
    }
    // 48 x 48 x 32 paths each: the means agree within a few per cent.
    let (a, b) = (means[0], means[1]);
    assert!((a - b).abs().max_element() < 0.03 * a.max_element(), "sobol {a} vs independent {b}");
}

#[test]
fn direct_light_of_several_lights_is_exact_whether_each_is_sampled_or_one_chosen() {
    // A white floor seen at the origin under sphere lights (radiance L, radius r, centre c)
    // and a point light of intensity I at q. A sphere entirely above the floor gives
    // irradiance pi L (r / |c|)^2 cos(beta) = pi L r^2 c.y / |c|^3, so the floor's radiance
    // (albedo 1) is the sum of L r^2 c.y / |c|^3 and I q.y / (pi |q|^3).
    let (l, i, q) = (10.0f32, 2.0f32, Vec3::new(0.8, 1.5, 0.3));
    let spheres = [
        (Vec3::new(0.0, 1.0, 0.0), 0.1f32),
        (Vec3::new(0.6, 0.8, 0.2), 0.08),
        (Vec3::new(-0.5, 1.2, -0.4), 0.12),
        (Vec3::new(0.3, 0.5, -0.6), 0.05),
        (Vec3::new(-0.2, 0.9, 0.7), 0.1),
    ];
    for count in [1, 5] {
        // 2 lights: each is sampled at every vertex; 6: one is chosen by power.
        let mut src = format!(
            "[camera]\nposition = [0.0, 1.0, 2.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 0.5\nwidth = 8\nheight = 8\n\
             [render]\nintegrator = \"path\"\nmax_depth = 1\n\
             [materials.white]\nkind = \"diffuse\"\ncolor = [1.0, 1.0, 1.0]\n\
             [materials.lamp]\nkind = \"emissive\"\nradiance = [{l}, {l}, {l}]\n\
             [[lights]]\nkind = \"point\"\nposition = [{}, {}, {}]\nintensity = [{i}, {i}, {i}]\n\
             [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nmaterial = \"white\"\n",
            q.x, q.y, q.z
        );
        let mut want = i * q.y / (std::f32::consts::PI * q.length().powi(3));
        for (c, r) in &spheres[..count] {
            src += &format!(
                "[[objects]]\nkind = \"sphere\"\ncenter = [{}, {}, {}]\nradius = {r}\nmaterial = \"lamp\"\n",
                c.x, c.y, c.z
            );
            want += l * r * r * c.y / c.length().powi(3);
        }
        let scene = scene_from_str(&src);
        let lights = count + 1;
        assert_eq!(scene.lights.samples_each(), lights <= 4, "{lights} lights");
        for (strategy, spp) in
            [(LightStrategy::Mis, 1024), (LightStrategy::LightSamplingOnly, 1024)]
        {
            let mut pt = common::path_tracer(1, strategy);
            let got = mean_image(&scene, &mut pt, spp).x;
            assert!(
                (got - want).abs() < 0.01 * want,
                "{count} spheres, {strategy:?}: {got} vs {want}"
            );
        }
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
