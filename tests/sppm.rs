//! Stochastic progressive photon mapping: it converges towards the path tracer (its error
//! keeps falling as iterations grow), radii shrink, memory is per pixel, and its noise
//! estimate reads the error that differs between two seeds.

mod common;

use caustic::core::describe::Value;
use caustic::core::integrator::Iterative;
use caustic::core::metrics::compare;
use caustic::core::render::never;
use caustic::core::scene::IntegratorKind;
use caustic::core::session::{Budget, SessionOptions};
use std::path::Path;

use common::example_scene as scene;

#[test]
fn sppm_error_keeps_falling_and_radii_shrink() {
    let (_, scene) =
        scene("caustic_glass.toml", 64, |d| d.render.params.set("photons", Value::Int(20_000)));
    let reference = caustic::core::image_io::read_linear_image(
        &Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/references/caustic_glass_64x48_path_32768spp.exr"),
    )
    .unwrap()
    .2;
    let mut sppm = common::sppm(&scene);
    let mut errors = Vec::new();
    let mut radius0 = 0.0;
    for it in 1..=64 {
        sppm.iterate_once(&scene, &never).unwrap();
        if it == 1 {
            radius0 = sppm.radii().iter().sum::<f32>();
        }
        if it == 4 || it == 64 {
            errors.push(compare(&sppm.film().image(), &reference).unwrap().rel_mse);
        }
    }
    assert!(errors[1] < 0.7 * errors[0], "relMSE after 4 and 64 iterations: {errors:?}");
    let radius = sppm.radii().iter().sum::<f32>();
    assert!(radius < 0.6 * radius0, "radii did not shrink: {radius0} -> {radius}");
    assert_eq!(sppm.photons_emitted, 64 * 20_000);
}

#[test]
fn sppm_runs_in_the_session_as_passes() {
    let (doc, _) = scene("caustic_glass.toml", 32, |d| {
        d.render.integrator = IntegratorKind::Sppm;
        d.render.params.set("photons", Value::Int(5_000));
    });
    let s = common::session_with(
        doc,
        SessionOptions {
            budget: Budget::Samples(5),
            threads: Some(2),
            previews: true,
            ..Default::default()
        },
    );
    let film = s.wait().unwrap();
    assert_eq!(s.progress().spp, 5);
    assert_eq!(s.stats().runs.base_pass + s.stats().runs.refine_pass, 5);
    assert!(film.image().iter().any(|p| p.max_element() > 0.05));
    assert_eq!(s.stats().non_finite, 0);
}

/// SPPM's image is the mean of its iterations' images, kept as numbered samples, so the
/// noise estimate reads it: its estimate of each of two renders of different seeds is
/// within a factor of two of half their relMSE against each other (what two independent
/// errors of the same size give; the blur both share cancels, and the estimate cannot see
/// it either).
#[test]
fn sppm_noise_estimate_reads_the_error_between_two_seeds() {
    let render = |seed: u64| {
        let (_, scene) = scene("caustic_glass.toml", 64, |d| {
            d.render.params.set("photons", Value::Int(20_000));
            d.render.seed = seed;
        });
        let mut sppm = common::sppm(&scene);
        for _ in 0..32 {
            sppm.iterate_once(&scene, &never).unwrap();
        }
        sppm.film()
    };
    let (a, b) = (render(3), render(4));
    assert!(a.pixels.iter().all(|p| p.count == 32), "one numbered sample an iteration");
    let between = compare(&a.image(), &b.image()).unwrap().rel_mse / 2.0;
    for film in [&a, &b] {
        let estimate = caustic::core::noise::estimated_rel_mse(film).unwrap();
        let ratio = estimate / between;
        assert!((0.5..2.0).contains(&ratio), "estimate {estimate} against {between}");
    }
}
