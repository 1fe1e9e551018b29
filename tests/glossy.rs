//! Glossy lobes in every integrator: in a closed diffuse room lit by a small lamp, a rough
//! gold ball, a frosted glass ball (its soft caustic on the floor) and a smooth and a rough
//! plastic ball. The photon mapper, SPPM and VCM each agree with the path tracer block by
//! block, so none treats a rough surface as smooth or as diffuse, and none counts the light
//! through a glossy lobe twice or not at all.

mod common;

use caustic::core::integrator::{Iterative, Vcm};
use caustic::core::render::never;
use caustic::core::scene::{IntegratorKind, Scene};
use glam::Vec3;

const SIDE: usize = 32;

fn room() -> Scene {
    room_with("")
}

/// The room, with more `[render]` lines.
fn room_with(render: &str) -> Scene {
    common::scene_from_str(&format!(
        "[camera]\nposition = [0.0, 0.15, 0.9]\nlook_at = [0.0, -0.55, 0.0]\nfov_y = 60.0\nwidth = 32\nheight = 32\n\
         [render]\nmax_depth = 4\nphotons = 100000\n{render}\
         [materials.wall]\nkind = \"diffuse\"\ncolor = [0.6, 0.6, 0.6]\n\
         [materials.gold]\nkind = \"conductor\"\nmetal = \"gold\"\nroughness = 0.25\n\
         [materials.frosted]\nkind = \"dielectric\"\nior = 1.5\nroughness = 0.15\n\
         [materials.gloss]\nkind = \"plastic\"\ncolor = [0.1, 0.3, 0.6]\n\
         [materials.paint]\nkind = \"plastic\"\ncolor = [0.6, 0.1, 0.1]\nroughness = 0.2\n\
         [materials.lamp]\nkind = \"emissive\"\nradiance = [12.0, 12.0, 12.0]\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = \"wall\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [-0.4, -0.72, -0.2]\nradius = 0.25\nmaterial = \"gold\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.35, -0.7, -0.25]\nradius = 0.25\nmaterial = \"frosted\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [-0.2, -0.8, 0.3]\nradius = 0.17\nmaterial = \"gloss\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.25, -0.82, 0.3]\nradius = 0.15\nmaterial = \"paint\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [-0.3, 0.55, 0.0]\nradius = 0.12\nmaterial = \"lamp\"\n",
    ))
}

/// Means of the 4 x 4 blocks of 8 x 8 pixels (all channels).
fn blocks(img: &[Vec3]) -> Vec<f64> {
    let mut b = vec![0.0f64; 16];
    for (i, p) in img.iter().enumerate() {
        let (x, y) = (i % SIDE, i / SIDE);
        b[(y / 8) * 4 + x / 8] += f64::from(p.x + p.y + p.z) / (3.0 * 64.0);
    }
    b
}

fn assert_same_blocks(name: &str, img: &[Vec3], reference: &[Vec3], tolerance: f64) {
    let (a, r) = (blocks(img), blocks(reference));
    let worst = a.iter().zip(&r).map(|(a, r)| (a / r - 1.0).abs()).fold(0.0, f64::max);
    assert!(worst < tolerance, "{name}: blocks {a:?}\nagainst the path tracer's {r:?}");
    let (ma, mr) = (a.iter().sum::<f64>(), r.iter().sum::<f64>());
    assert!((ma / mr - 1.0).abs() < tolerance / 3.0, "{name}: mean {ma} against {mr}");
}

fn image(scene: &Scene, kind: IntegratorKind, spp: u32, seed: u64) -> Vec<Vec3> {
    let (film, stats, _) = common::render_with(scene, kind, spp, seed);
    assert_eq!(stats.non_finite, 0, "{}", kind.name());
    film.image()
}

fn vcm_image(scene: &Scene, iterations: u32) -> Vec<Vec3> {
    let mut vcm = Vcm::new(scene);
    for _ in 0..iterations {
        vcm.iterate_once(scene, &never).unwrap();
    }
    vcm.film().image()
}

#[test]
fn photon_sppm_and_vcm_agree_with_the_path_tracer_on_glossy_surfaces() {
    let scene = room();
    let reference = image(&scene, IntegratorKind::Path, 4096, 1);
    let photon = image(&scene, IntegratorKind::Photon, 256, 2);
    assert_same_blocks("photon", &photon, &reference, 0.05);
    // Camera vertices joined to caustic photons, weighted against the gather rays that
    // land on the caustics (the light the balls throw on the walls is a small part of the
    // room's: photon/connection.rs tests the weights and the sum).
    let connected =
        image(&room_with("caustic_connections = true\n"), IntegratorKind::Photon, 256, 2);
    assert_same_blocks("photon, caustic connections", &connected, &reference, 0.05);
    let mut sppm = common::sppm(&scene);
    for _ in 0..256 {
        sppm.iterate_once(&scene, &never).unwrap();
    }
    assert_same_blocks("sppm", &sppm.film().image(), &reference, 0.05);
    assert_same_blocks("vcm", &vcm_image(&scene, 512), &reference, 0.04);
}

/// A lamp inside a frosted ball in the room: every light path leaves through rough glass,
/// where radiance and flux differ by the square of the index (the camera sees the ball's
/// glow, the walls its caustic). Light tracing and connections from the glass evaluate the
/// adjoint BSDF; radiance's would make the glow 2.25 times too bright or too dark.
#[test]
fn light_leaving_through_rough_glass_agrees_in_every_integrator() {
    let scene = common::scene_from_str(
        "[camera]\nposition = [0.0, 0.1, 0.9]\nlook_at = [0.0, -0.4, 0.0]\nfov_y = 60.0\nwidth = 32\nheight = 32\n\
         [render]\nmax_depth = 4\nphotons = 100000\n\
         [materials.wall]\nkind = \"diffuse\"\ncolor = [0.6, 0.6, 0.6]\n\
         [materials.frosted]\nkind = \"dielectric\"\nior = 1.5\nroughness = 0.3\n\
         [materials.lamp]\nkind = \"emissive\"\nradiance = [6.0, 6.0, 6.0]\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 1.0\nmaterial = \"wall\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, -0.5, -0.1]\nradius = 0.3\nmaterial = \"frosted\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, -0.5, -0.1]\nradius = 0.12\nmaterial = \"lamp\"\n",
    );
    let reference = image(&scene, IntegratorKind::Path, 4096, 3);
    let photon = image(&scene, IntegratorKind::Photon, 256, 4);
    assert_same_blocks("photon", &photon, &reference, 0.05);
    assert_same_blocks("vcm", &vcm_image(&scene, 512), &reference, 0.04);
}
