//! Vertex connection and merging against the path tracer: the same image on a diffuse
//! scene and on a caustic one (block by block, within noise), each strategy set alone
//! (connections only, merging only) converging to it too, and an error that falls as
//! iterations grow. Any MIS weights that did not sum to one over a path's strategies would
//! show as a bias in these comparisons (at `max_depth = 3` every strategy of every path
//! length is exercised: light hits, next-event, light tracing, connections, merging).

mod common;

use caustic::core::integrator::vcm::VcmStrategies;
use caustic::core::integrator::{Iterative, Vcm};
use caustic::core::metrics::compare;
use caustic::core::render::never;
use caustic::core::scene::{IntegratorKind, Scene};
use glam::Vec3;

/// A closed diffuse sphere with a small sphere lamp inside and, if `mirror`, a mirror ball
/// the camera looks into (light -> mirror -> wall caustics, walls seen in the mirror).
fn sphere_room(mirror: bool, strategies: VcmStrategies) -> Scene {
    let ball = if mirror {
        "[[objects]]\nkind = \"sphere\"\ncenter = [0.0, -0.45, 0.0]\nradius = 0.35\nmaterial = \"mirror\"\n"
    } else {
        ""
    };
    let src = format!(
        "[camera]\nposition = [0.0, 0.2, 0.75]\nlook_at = [0.0, -0.45, 0.0]\nfov_y = 50.0\nwidth = 32\nheight = 32\n\
         [render]\nmax_depth = 3\nvcm_strategies = \"{}\"\n\
         [materials.wall]\nkind = \"diffuse\"\ncolor = [0.5, 0.6, 0.7]\n\
         [materials.mirror]\nkind = \"mirror\"\ncolor = [0.9, 0.9, 0.9]\n\
         [materials.lamp]\nkind = \"emissive\"\nradiance = [10.0, 10.0, 10.0]\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = \"wall\"\n\
         {ball}\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.5, 0.0]\nradius = 0.15\nmaterial = \"lamp\"\n",
        strategies.name()
    );
    common::scene_from_str(&src)
}

fn vcm_image(scene: &Scene, iterations: u32) -> Vec<Vec3> {
    let mut vcm = Vcm::new(scene);
    for _ in 0..iterations {
        vcm.iterate_once(scene, &never).unwrap();
    }
    vcm.film().image()
}

fn path_image(scene: &Scene, spp: u32, seed: u64) -> Vec<Vec3> {
    common::render_with(scene, IntegratorKind::Path, spp, seed).0.image()
}

/// Means of the 4 x 4 blocks of 8 x 8 pixels of a 32 x 32 image (the red channel).
fn blocks(img: &[Vec3]) -> Vec<f64> {
    let mut b = vec![0.0f64; 16];
    for (i, p) in img.iter().enumerate() {
        let (x, y) = (i % 32, i / 32);
        b[(y / 8) * 4 + x / 8] += p.x as f64 / 64.0;
    }
    b
}

fn assert_same_blocks(name: &str, img: &[Vec3], reference: &[Vec3], tolerance: f64) {
    for (i, (a, r)) in blocks(img).iter().zip(blocks(reference)).enumerate() {
        assert!(
            (a / r - 1.0).abs() < tolerance,
            "{name}: block {i}: {a} against the path tracer's {r}"
        );
    }
}

#[test]
fn vcm_agrees_with_the_path_tracer_on_diffuse_and_caustic_scenes() {
    for mirror in [false, true] {
        let scene = sphere_room(mirror, VcmStrategies::All);
        let reference = path_image(&scene, 2048, 1);
        let name = if mirror { "mirror ball" } else { "diffuse" };
        assert_same_blocks(name, &vcm_image(&scene, 512), &reference, 0.03);
    }
}

#[test]
fn connections_alone_and_merging_alone_converge_to_the_same_image() {
    let reference = path_image(&sphere_room(true, VcmStrategies::All), 2048, 2);
    for strategies in [VcmStrategies::Connect, VcmStrategies::Merge] {
        let scene = sphere_room(true, strategies);
        assert_same_blocks(strategies.name(), &vcm_image(&scene, 512), &reference, 0.04);
    }
}

/// relMSE against a converged path-traced image falls by well over half from 4 to 64
/// iterations (noise alone would fall 16-fold; the merging radius's bias shrinks too).
#[test]
fn vcm_error_falls_as_iterations_grow() {
    let scene = sphere_room(true, VcmStrategies::All);
    let reference = path_image(&scene, 4096, 3);
    let mut vcm = Vcm::new(&scene);
    let mut errors = Vec::new();
    for it in 1..=64 {
        vcm.iterate_once(&scene, &never).unwrap();
        if it == 4 || it == 64 {
            errors.push(compare(&vcm.film().image(), &reference).unwrap().rel_mse);
        }
    }
    assert!(errors[1] < 0.3 * errors[0], "relMSE after 4 and 64 iterations: {errors:?}");
    // The 64th iteration merged within the shrunken radius, not the first one's.
    let want = vcm.radius(1) / 64f32.powf(0.5 * (1.0 - 0.75));
    assert!((vcm.merged_radius - want).abs() < 1e-6 * want, "{} vs {want}", vcm.merged_radius);
}
