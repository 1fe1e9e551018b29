//! Photon mapping against the path tracer: the lifted glass sphere's caustic lands where the
//! path tracer puts it with the same power; diffuse scenes agree; skips are reported, and
//! `caustic_photons = 0` skips the caustic map and loses the caustic; the photon pass is
//! deterministic whatever the thread count.

mod common;

use caustic::core::color::luminance;
use caustic::core::describe::Value;
use caustic::core::integrator::photon::density::photon_density;
use caustic::core::integrator::{Integrator, Iterative};
use caustic::core::scene::{IntegratorKind, Scene, SceneDoc};
use glam::Vec3;
use std::path::Path;

fn scene_file(name: &str, width: u32, edit: impl FnOnce(&mut SceneDoc)) -> Scene {
    common::example_scene(name, width, edit).1
}

fn image(scene: &Scene, kind: IntegratorKind, spp: u32) -> (Vec<Vec3>, Box<dyn Integrator>) {
    let (film, _, integ) = common::render_with(scene, kind, spp, 3);
    (film.image(), integ)
}

/// Sum and 3x3 peak of luminance in a window (fractions of the image).
fn window_stats(
    img: &[Vec3],
    w: u32,
    h: u32,
    x: (f32, f32),
    y: (f32, f32),
) -> (f32, f32, (u32, u32)) {
    let (x0, x1) = ((x.0 * w as f32) as u32, (x.1 * w as f32) as u32);
    let (y0, y1) = ((y.0 * h as f32) as u32, (y.1 * h as f32) as u32);
    let lum = |x: u32, y: u32| luminance(img[(y * w + x) as usize]);
    let mut sum = 0.0;
    let (mut peak, mut at) = (0.0, (0, 0));
    for yy in y0..y1 {
        for xx in x0..x1 {
            sum += lum(xx, yy);
            if xx > x0 && yy > y0 && xx + 1 < x1 && yy + 1 < y1 {
                let mut b = 0.0;
                for dy in 0..3 {
                    for dx in 0..3 {
                        b += lum(xx + dx - 1, yy + dy - 1) / 9.0;
                    }
                }
                if b > peak {
                    peak = b;
                    at = (xx, yy);
                }
            }
        }
    }
    (sum, peak, at)
}

/// Two independent path-traced references of `caustic_glass.toml` at 64x48, whose mean the
/// caustic test compares against: made by `caustic render scenes/caustic_glass.toml
/// --integrator path --width 64 --height 48 --spp 262144 --seed 7 -o
/// tests/references/caustic_glass_64x48_path_262144spp_seed7.exr`, and the same with
/// `--seed 23` (a caustic from a small light needs that many paths; 2048 spp still
/// overshoots the peak by 25% with fireflies, and a 32768-spp render is itself 2.3e-3 in
/// relMSE from a 262144-spp one: see the README, "The reference's own noise").
const CAUSTIC_REFERENCES: [&str; 2] = [
    "tests/references/caustic_glass_64x48_path_262144spp_seed7.exr",
    "tests/references/caustic_glass_64x48_path_262144spp_seed23.exr",
];

#[test]
fn lifted_glass_sphere_caustic_matches_the_path_tracer() {
    let scene = scene_file("caustic_glass.toml", 64, |_| {});
    let (w, h) = (scene.camera.width, scene.camera.height);
    // The mean of two independent 262144-spp path-traced renders.
    let read = |name: &str| {
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(name);
        let (rw, rh, px) = caustic::core::image_io::read_linear_image(&file).unwrap();
        assert_eq!((rw, rh), (w, h));
        px
    };
    let (path, _) = caustic::core::metrics::twin_reference(
        &read(CAUSTIC_REFERENCES[0]),
        &read(CAUSTIC_REFERENCES[1]),
    )
    .unwrap();
    let (photon, _) = image(&scene, IntegratorKind::Photon, 16);
    // The spot lies under the lifted sphere, in the lower left of the frame.
    let win = ((0.12, 0.5), (0.55, 0.92));
    let (ps, pp, pat) = window_stats(&path, w, h, win.0, win.1);
    let (ms, mp, mat) = window_stats(&photon, w, h, win.0, win.1);
    println!(
        "caustic window power: photon {ms} vs path {ps}; 3x3 peak {mp} at {mat:?} vs {pp} at {pat:?}"
    );
    assert!((ms / ps - 1.0).abs() < 0.10, "caustic power: photon {ms} vs path {ps}");
    assert!((mp / pp - 1.0).abs() < 0.10, "caustic peak: photon {mp} vs path {pp}");
    assert!(pat.0.abs_diff(mat.0) <= 1 && pat.1.abs_diff(mat.1) <= 1, "peak at {mat:?} vs {pat:?}");
    // Focused: the peak stands far above the directly lit floor beside the shadow, whose
    // radiance is albedo / pi * pi L (r/d)^2 = 0.7 * 400 * (0.05 / 2.2)^2 = 0.145 (the lamp
    // is nearly overhead). At 64x48 a pixel averages over the spot, so 2.5x, not the 8x of
    // full resolution.
    let lit_floor = 0.7 * 400.0 * (0.05f32 / 2.2).powi(2);
    assert!(mp > 2.5 * lit_floor, "peak {mp} vs lit floor {lit_floor}");
}

#[test]
fn diffuse_scene_agrees_with_the_path_tracer() {
    let scene = scene_file("cornell.toml", 48, |_| {});
    let (path, _) = image(&scene, IntegratorKind::Path, 256);
    let (photon, integ) = image(&scene, IntegratorKind::Photon, 8);
    let mean = |v: &[Vec3]| v.iter().fold(Vec3::ZERO, |a, &b| a + b) / v.len() as f32;
    let (a, b) = (mean(&path), mean(&photon));
    assert!(((b - a).abs() / a).max_element() < 0.05, "photon {b} vs path {a}");
    let report = integ.report().lines().join("\n");
    assert!(report.contains("skipped: caustic map (no specular surfaces)"), "{report}");
}

/// `caustic_photons = 0` on a scene with specular surfaces skips the caustic map: the skip
/// is reported, no caustic photon is stored, and the caustic under the glass sphere is gone.
/// (That skipping a caustic map no path can read changes no pixel is proved in
/// tests/session.rs, against a forced map.)
#[test]
fn zero_caustic_photons_skip_the_caustic_map_and_lose_the_caustic() {
    let default = scene_file("caustic_glass.toml", 64, |_| {});
    let zero = scene_file("caustic_glass.toml", 64, |d| {
        d.render.params.set("caustic_photons", Value::Int(0))
    });
    let (with_map, integ) = image(&default, IntegratorKind::Photon, 4);
    let (without_map, zero_integ) = image(&zero, IntegratorKind::Photon, 4);
    let report = zero_integ.report().lines().join("\n");
    assert!(report.contains("skipped: caustic map (caustic_photons = 0)"), "{report}");
    assert!(common::photon_mapper(&zero).maps.caustic.is_empty());
    let default_report = integ.report().lines().join("\n");
    assert!(!default_report.contains("caustic map"), "{default_report}");
    assert!(!common::photon_mapper(&default).maps.caustic.is_empty());
    // The caustic window of the caustic test, under the lifted sphere.
    let (w, h) = (default.camera.width, default.camera.height);
    let win = ((0.12, 0.5), (0.55, 0.92));
    let (with_sum, with_peak, _) = window_stats(&with_map, w, h, win.0, win.1);
    let (without_sum, without_peak, _) = window_stats(&without_map, w, h, win.0, win.1);
    println!(
        "caustic window power {with_sum} with the map, {without_sum} without; 3x3 peak {with_peak} vs {without_peak}"
    );
    assert!(
        without_sum < 0.9 * with_sum,
        "caustic window power {without_sum} without the caustic map, {with_sum} with it"
    );
    assert!(
        without_peak < 0.5 * with_peak,
        "caustic peak {without_peak} without the caustic map, {with_peak} with it"
    );
}

#[test]
fn photon_render_is_identical_on_one_and_two_threads() {
    let scene = scene_file("caustic_glass.toml", 32, |d| {
        d.render.params.set("photons", Value::Int(20_000));
        d.render.params.set("caustic_photons", Value::Int(50_000));
    });
    let run = |t: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .unwrap()
            .install(|| image(&scene, IntegratorKind::Photon, 2).0)
    };
    assert_eq!(run(1), run(2));
}

#[test]
fn density_view_shows_the_caustic_spot() {
    let scene = scene_file("caustic_glass.toml", 64, |_| {});
    let pm = common::photon_mapper(&scene);
    let d = photon_density(&scene, &pm.maps, pm.settings.k_nearest, pm.settings.max_radius);
    let (w, h) = (d.width as usize, d.height as usize);
    let at = |fx: f32, fy: f32| d.caustic[(fy * h as f32) as usize * w + (fx * w as f32) as usize];
    let spot = (0..w * h).map(|i| d.caustic[i]).fold(0.0f32, f32::max);
    // The brightest caustic density is under the glass sphere, and far above the floor's
    // density at the right edge of the frame.
    assert!(spot > 10.0 * at(0.95, 0.9), "spot {spot} vs floor {}", at(0.95, 0.9));
    assert!(d.global.iter().any(|&v| v > 0.0));
}

/// With final gathering on (the default) the indirect-only global map is not read, so its
/// kd-tree is left unbuilt after the photon pass; the density overlay still reads it (the
/// tree is built then), and with final gathering off it is built with the others.
#[test]
fn unread_global_map_tree_waits_until_something_reads_it() {
    let scene = scene_file("cornell.toml", 24, |_| {});
    let mut pm = common::photon_mapper(&scene);
    assert!(pm.settings.final_gather > 0);
    assert!(!pm.maps.global.is_empty() && !pm.maps.global.has_tree());
    assert!(pm.maps.global_all.has_tree());
    // Rendering with these maps reads the caustic and gather maps only.
    let _ = common::render_using(&scene, &mut pm, 2, 1);
    assert!(!pm.maps.global.has_tree());
    let d = photon_density(&scene, &pm.maps, 16, 0.1);
    assert!(d.global.iter().any(|&v| v > 0.0));
    assert!(pm.maps.global.has_tree());

    let scene =
        scene_file("cornell.toml", 24, |doc| doc.render.params.set("final_gather", Value::Int(0)));
    assert!(common::photon_mapper(&scene).maps.global.has_tree());
}

/// Final gathering through precomputed irradiance moves the global map's blur one bounce
/// away from the eye: at many samples per pixel (where the gather rays' noise has gone) the
/// error against the path tracer is the bias left, and it falls.
#[test]
fn final_gather_through_precomputed_irradiance_lowers_the_error() {
    let base = |fg: u32| {
        scene_file("cornell.toml", 24, |d| {
            d.render.params.set("photons", Value::Int(50_000));
            d.render.params.set("final_gather", Value::Int(fg.into()));
        })
    };
    let (reference, _) = image(&base(0), IntegratorKind::Path, 8192);
    let (direct, _) = image(&base(0), IntegratorKind::Photon, 1024);
    let (gathered, integ) = image(&base(1), IntegratorKind::Photon, 1024);
    let error = |x: &[Vec3]| caustic::core::metrics::compare(x, &reference).unwrap().rel_mse;
    let (e_direct, e_gathered) = (error(&direct), error(&gathered));
    assert!(
        e_gathered < 0.6 * e_direct,
        "relMSE with final gather {e_gathered:.3e}, reading the map directly {e_direct:.3e}"
    );
    let report = integ.report().lines().join("\n");
    assert!(report.contains("irradiance precomputed at"), "{report}");
}

/// Shadow photons replace shadow rays where the marks agree, without changing the image
/// beyond noise.
#[test]
fn shadow_photons_skip_shadow_rays_and_keep_the_image() {
    let with = |on: bool| {
        scene_file("caustic_glass.toml", 48, |d| {
            d.render.params.set("photons", Value::Int(100_000));
            d.render.params.set("caustic_photons", Value::Int(100_000));
            d.render.params.set("shadow_photons", Value::Bool(on));
        })
    };
    let (off, _) = image(&with(false), IntegratorKind::Photon, 64);
    let (film, stats, _) = common::render_with(&with(true), IntegratorKind::Photon, 64, 3);
    let on = film.image();
    let diff = caustic::core::metrics::compare(&on, &off).unwrap().rel_mse;
    assert!(stats.shadow_rays_avoided > 0);
    assert!(diff < 1e-3, "relMSE between the images {diff:.3e}");
}

/// The inside of a closed diffuse sphere of radius 1 and albedo rho, lit by a point light of
/// intensity I at its centre: the direct irradiance is E0 = I everywhere, every bounce
/// multiplies it by rho (a sphere sees its own inside uniformly), so every wall leaves
/// L = (rho E0 / pi) (1 + rho + .. + rho^(N-1)) with paths of at most N = `max_depth`
/// scattering events, whatever the camera sees. Returns the photon image's mean over that
/// answer.
fn closed_sphere_photon_mean(
    k: u32,
    final_gather: u32,
    photons: u64,
    spp: u32,
    max_depth: u32,
) -> f32 {
    let rho = 0.5f32;
    let src = format!(
        "[camera]\nposition = [0.0, 0.0, 0.4]\nlook_at = [0.3, 0.1, -1.0]\nfov_y = 90.0\nwidth = 48\nheight = 48\n\
         [render]\nintegrator = \"photon\"\nmax_depth = {max_depth}\nphotons = {photons}\nk_nearest = {k}\n\
         max_radius = 0.5\nfinal_gather = {final_gather}\n\
         [materials.wall]\nkind = \"diffuse\"\ncolor = [{rho}, {rho}, {rho}]\n\
         [[lights]]\nkind = \"point\"\nposition = [0.0, 0.0, 0.0]\nintensity = [1.0, 1.0, 1.0]\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = \"wall\"\n"
    );
    let scene = common::scene_from_str(&src);
    let (img, _) = image(&scene, IntegratorKind::Photon, spp);
    let mean = img.iter().fold(Vec3::ZERO, |a, &b| a + b) / img.len() as f32;
    let want = rho * (1.0 - rho.powi(max_depth as i32)) / (std::f32::consts::PI * (1.0 - rho));
    mean.x / want
}

/// The k-nearest estimate must not count the photon on the edge of its own disc, nor (in the
/// irradiance precomputed at photons for final gathering) the photon it is centred on: each
/// made the image too bright by about 1/k. The direct light is exact here (a point light,
/// no occluder), so the indirect half carries all the error; the noise of the mean is about
/// 0.1%.
#[test]
fn photon_estimates_in_a_closed_sphere_are_unbiased() {
    let gathered = closed_sphere_photon_mean(64, 1, 400_000, 4, 60);
    assert!((gathered - 1.0).abs() < 0.003, "final gather, k = 64: mean / analytic = {gathered}");
    let direct = closed_sphere_photon_mean(16, 0, 1_000_000, 1, 60);
    assert!(
        (direct - 1.0).abs() < 0.004,
        "global map read directly, k = 16: mean / analytic = {direct}"
    );
}

/// With `max_depth = 3` the closed sphere's walls leave 1.75 rho E0 / pi (paths of one to
/// three events), not the 2 of unlimited depth: a photon read at a vertex may have bounced
/// only as often as the camera path has events left. A gather ray that read every photon
/// of the global map made paths of four events (1.875, 7% too bright).
#[test]
fn photon_paths_are_no_longer_than_max_depth() {
    let gathered = closed_sphere_photon_mean(64, 1, 200_000, 2, 3);
    assert!((gathered - 1.0).abs() < 0.005, "final gather, depth 3: mean / analytic = {gathered}");
    let direct = closed_sphere_photon_mean(64, 0, 200_000, 1, 3);
    assert!((direct - 1.0).abs() < 0.005, "read directly, depth 3: mean / analytic = {direct}");
}

/// A closed diffuse sphere with a sphere lamp and a mirror ball the camera looks into, at
/// `max_depth = 3`: the photon mapper's and SPPM's image means match the path tracer's
/// (noise about 0.3%). A vertex seen in the mirror has one event less for its photons;
/// when it read every photon (and a gather ray walked the whole depth again) the photon
/// image was 16% too bright.
#[test]
fn photon_integrators_keep_the_path_tracers_depth() {
    let src = "[camera]\nposition = [0.0, 0.2, 0.75]\nlook_at = [0.0, -0.45, 0.0]\nfov_y = 50.0\nwidth = 24\nheight = 24\n\
        [render]\nmax_depth = 3\nphotons = 100000\ncaustic_photons = 100000\n\
        [materials.wall]\nkind = \"diffuse\"\ncolor = [0.5, 0.5, 0.5]\n\
        [materials.mirror]\nkind = \"mirror\"\ncolor = [0.9, 0.9, 0.9]\n\
        [materials.lamp]\nkind = \"emissive\"\nradiance = [10.0, 10.0, 10.0]\n\
        [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = \"wall\"\n\
        [[objects]]\nkind = \"sphere\"\ncenter = [0.0, -0.45, 0.0]\nradius = 0.35\nmaterial = \"mirror\"\n\
        [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.5, 0.0]\nradius = 0.15\nmaterial = \"lamp\"\n";
    let scene = common::scene_from_str(src);
    let mean = |img: &[Vec3]| img.iter().map(|p| p.x as f64).sum::<f64>() / img.len() as f64;
    let path = mean(&image(&scene, IntegratorKind::Path, 512).0);
    let photon = mean(&image(&scene, IntegratorKind::Photon, 32).0);
    let mut sppm = common::sppm(&scene);
    for _ in 0..64 {
        sppm.iterate_once(&scene, &caustic::core::render::never).unwrap();
    }
    let sppm = mean(&sppm.film().image());
    for (name, m) in [("photon", photon), ("sppm", sppm)] {
        assert!((m / path - 1.0).abs() < 0.012, "{name} mean {m}, path {path}");
    }
}

/// A floor and a wall under a small lamp, open to the sky: the light the wall gathers from
/// the floor. Read from photons at the gather rays' ends, the floor's direct light was blurred
/// over each estimate's disc, and the image came out darker than the path tracer's (by 0.5%
/// on scenes/glass_dragon.toml without the dragon, more with fewer photons); direct light
/// there is now estimated by sampling the lamp.
#[test]
fn final_gathering_under_a_lamp_keeps_the_path_tracers_mean() {
    let src = "[camera]\nposition = [0.0, 0.9, 2.6]\nlook_at = [0.0, 0.5, 0.0]\nfov_y = 40.0\nwidth = 32\nheight = 32\n\
        [render]\nmax_depth = 4\nphotons = 50000\nfinal_gather = 1\n\
        [materials.floor]\nkind = \"diffuse\"\ncolor = [0.7, 0.7, 0.7]\n\
        [materials.wall]\nkind = \"diffuse\"\ncolor = [0.6, 0.55, 0.5]\n\
        [materials.lamp]\nkind = \"emissive\"\nradiance = [600.0, 570.0, 510.0]\n\
        [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nmaterial = \"floor\"\n\
        [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, -1.5]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"wall\"\n\
        [[objects]]\nkind = \"sphere\"\ncenter = [0.8, 2.4, 1.0]\nradius = 0.06\nmaterial = \"lamp\"\n";
    let scene = common::scene_from_str(src);
    let mean = |img: &[Vec3]| img.iter().map(|p| p.x as f64).sum::<f64>() / img.len() as f64;
    let path = mean(&image(&scene, IntegratorKind::Path, 1024).0);
    let photon = mean(&image(&scene, IntegratorKind::Photon, 64).0);
    assert!((photon / path - 1.0).abs() < 0.004, "photon mean {photon}, path {path}");
}

/// tests/scenes/highlight_on_wall.toml: a glossy floor's highlight of a point light on the
/// wall behind it. Final-gather rays from the wall found it only where they hit the floor's
/// highlight and took next-event estimation there, so the wall was speckled: two renders
/// of 4 spp with independent photons and samples differed by a relMSE of 4.1 (now 0.008). The
/// highlight of a light is now a caustic (Jensen's split at a glossy lobe over a diffuse
/// one) and gather ends leave it out. Its mean was 2.5-4.6% above the path tracer's,
/// more with more photons: a gather ray's end on the glossy floor read cached irradiance,
/// which has one mean direction, and the Phong lobe turned that into one highlight of the
/// whole wall's light; such ends are now estimated photon by photon. With
/// `caustic_photons = 0` the split was made regardless and the highlight lost (the mean
/// 15% low); now it is made only where a caustic map holds it.
#[test]
fn a_glossy_floors_highlight_on_the_wall_is_smooth_and_keeps_the_mean() {
    let file = common::scenes_dir().join("../tests/scenes/highlight_on_wall.toml");
    let src = std::fs::read_to_string(&file).unwrap();
    let seeded = |seed: u64| {
        common::scene_from_str(&src.replace("[render]\n", &format!("[render]\nseed = {seed}\n")))
    };
    let render = |seed| common::render_with(&seeded(seed), IntegratorKind::Photon, 4, seed).0;
    let (a, b) = (render(1).image(), render(2).image());
    let apart = caustic::core::metrics::compare(&a, &b).unwrap().rel_mse;
    let mean =
        |img: &[Vec3]| img.iter().map(|p| luminance(*p) as f64).sum::<f64>() / img.len() as f64;
    let (photon, _) = image(&seeded(1), IntegratorKind::Photon, 64);
    let (path, _) = image(&seeded(1), IntegratorKind::Path, 4096);
    let (photon, path) = (mean(&photon), mean(&path));
    // Without a caustic map to hold them, the highlights stay with the global map and the
    // gather's ends (when they were split regardless, that light was lost: the mean fell).
    let unmapped =
        common::scene_from_str(&src.replace("caustic_photons = 1000000", "caustic_photons = 0"));
    let (no_caustics, _) = image(&unmapped, IntegratorKind::Photon, 64);
    let no_caustics = mean(&no_caustics);
    println!(
        "4-spp renders apart by relMSE {apart}; mean photon {photon}, without caustic photons \
         {no_caustics}, path {path}"
    );
    assert!(apart < 0.1, "two 4-spp photon renders apart by relMSE {apart}");
    assert!((photon / path - 1.0).abs() < 0.01, "photon mean {photon}, path {path}");
    assert!((no_caustics / path - 1.0).abs() < 0.02, "no caustic map: {no_caustics}, path {path}");
}

/// A distant light's caustic photons start on the glass ball's disc across the sun
/// (`parallel_aim.rs`) instead of the whole disc over the scene: the caustic map holds
/// the same flux as with unaimed photons (within their noise: about 1% of them reach it
/// unaimed, some 15,000 here), from far more photons.
#[test]
fn aimed_sun_photons_carry_the_caustic_flux_of_unaimed_ones() {
    use caustic::core::integrator::photon::trace::{
        CausticTargets, MapKind, TraceOptions, trace_photons,
    };
    let (doc, _) =
        caustic::core::scene::load_scene(&common::scenes_dir().join("sun_caustic.toml")).unwrap();
    let mut doc = doc;
    doc.environment = None; // the sun alone
    let scene = common::compile(&doc);
    let opts = |seed| TraceOptions {
        max_depth: 8,
        seed,
        keep_first_hits: false,
        shadow_photons: false,
        split_highlights: false,
    };
    let aimed = CausticTargets::of(&scene, false);
    let unaimed = CausticTargets { everywhere: true, ..aimed.clone() };
    let flux = |targets: &CausticTargets, count: u64| {
        let t = trace_photons(&scene, MapKind::Caustic, count, targets, &opts(3));
        let power: f64 = t.caustic.iter().map(|p| luminance(p.power) as f64).sum();
        (power, t.caustic.len())
    };
    let (a, na) = flux(&aimed, 200_000);
    let (u, nu) = flux(&unaimed, 2_000_000);
    println!(
        "caustic map: aimed {a:.5} W in {na} photons of 200000, unaimed {u:.5} W in {nu} of 2000000"
    );
    assert!(na > 20 * nu / 10, "aimed {na} photons stored, unaimed {nu}");
    assert!(
        (a / u - 1.0).abs() < 0.03,
        "aimed {a} W against unaimed {u} W ({na} and {nu} photons)"
    );
}
