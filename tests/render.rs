//! Whitted rendering against hand-computed radiance, and the default scene's determinism.

mod common;

use caustic::core::scene::{Scene, load_default_scene};
use common::{CAMERA, render_scene, scene_from_str};
use glam::Vec3;
use std::f32::consts::PI;

fn centre(scene: &Scene, spp: u32) -> Vec3 {
    let film = render_scene(scene, spp, 1);
    let (w, h) = (film.width, film.height);
    film.image()[(h / 2 * w + w / 2) as usize]
}

#[test]
fn diffuse_wall_under_a_point_light_matches_the_rendering_equation() {
    // Wall z = 0 facing the camera, light 2 m in front of it on the axis: E = I / r^2,
    // L = albedo / pi * E.
    let scene = scene_from_str(&format!(
        "{CAMERA}[render]\nintegrator = \"whitted\"\n[materials.w]\nkind = \"diffuse\"\ncolor = [0.5, 0.25, 1.0]\n\
         [[lights]]\nkind = \"point\"\nposition = [0.0, 0.0, 2.0]\nintensity = [4.0, 4.0, 4.0]\n\
         [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"w\"\n"
    ));
    let got = centre(&scene, 4);
    let want = Vec3::new(0.5, 0.25, 1.0) / PI * (4.0 / 4.0);
    assert!((got - want).abs().max_element() < 2e-3 * want.max_element(), "{got} vs {want}");
}

#[test]
fn back_of_a_two_sided_wall_is_lit_from_its_side_only() {
    // The light is behind the wall (z < 0): the camera side receives nothing.
    let scene = scene_from_str(&format!(
        "{CAMERA}[render]\nintegrator = \"whitted\"\n[materials.w]\nkind = \"diffuse\"\n\
         [[lights]]\nkind = \"point\"\nposition = [0.0, 0.0, -2.0]\nintensity = [4.0, 4.0, 4.0]\n\
         [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"w\"\n"
    ));
    assert_eq!(centre(&scene, 1), Vec3::ZERO);
}

#[test]
fn mirror_reflects_an_emitter_scaled_by_its_colour() {
    // The camera sees, in a mirror wall, a glowing sphere that sits behind the camera.
    let scene = scene_from_str(&format!(
        "{CAMERA}[render]\nintegrator = \"whitted\"\n[materials.m]\nkind = \"mirror\"\ncolor = [0.9, 0.5, 0.25]\n\
         [materials.lamp]\nkind = \"emissive\"\nradiance = [2.0, 2.0, 2.0]\n\
         [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"m\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 6.0]\nradius = 1.0\nmaterial = \"lamp\"\n"
    ));
    let got = centre(&scene, 1);
    assert!((got - Vec3::new(1.8, 1.0, 0.5)).length() < 1e-5, "{got}");
}

#[test]
fn emissive_sphere_glows_with_its_radiance() {
    let scene = scene_from_str(&format!(
        "{CAMERA}[render]\nintegrator = \"whitted\"\n[materials.lamp]\nkind = \"emissive\"\nradiance = [3.0, 2.0, 1.0]\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 0.0]\nradius = 0.5\nmaterial = \"lamp\"\n"
    ));
    assert_eq!(centre(&scene, 1), Vec3::new(3.0, 2.0, 1.0));
}

#[test]
fn glass_at_normal_incidence_blends_four_percent_reflection() {
    // A glass slab (a big sphere seen head-on) between the camera and a glowing wall of
    // radiance 1, with a glowing sphere of radiance 10 behind the camera that the front
    // face reflects. Through two faces: T = 0.96^2 of the wall (paths inside that bounce
    // twice add 0.04^2 * 0.96^2 more, and so on), R = 0.04 of the sphere behind.
    let scene = scene_from_str(&format!(
        "{CAMERA}[render]\nintegrator = \"whitted\"\nmax_depth = 30\n[materials.glass]\nkind = \"dielectric\"\nior = 1.5\n\
         [materials.wall]\nkind = \"emissive\"\nradiance = [1.0, 1.0, 1.0]\n\
         [materials.back]\nkind = \"emissive\"\nradiance = [10.0, 10.0, 10.0]\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, -100.0]\nradius = 100.5\nmaterial = \"glass\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, -1000.0]\nradius = 500.0\nmaterial = \"wall\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 50.0]\nradius = 40.0\nmaterial = \"back\"\n"
    ));
    let got = centre(&scene, 1).x;
    let (r, t) = (0.04f32, 0.96f32);
    // Front reflection of the back sphere; transmission through both faces of the wall,
    // with inter-reflections inside the slab: t^2 (1 + r^2 + r^4 ...); the inner
    // reflections also bring the back sphere in: t^2 r (1 + r^2 + ...) of it.
    let series = 1.0 / (1.0 - r * r);
    let want = r * 10.0 + t * t * series * 1.0 + t * t * r * series * 10.0;
    assert!((got - want).abs() < 2e-3, "{got} vs {want}");
}

#[test]
fn glass_of_ior_one_is_invisible() {
    // The light shines through where the sphere is: nothing of it, not even its shadow,
    // may remain.
    let base = format!(
        "{CAMERA}[render]\nintegrator = \"whitted\"\n[materials.w]\nkind = \"diffuse\"\ntexture = \"../assets/checker.png\"\n\
         [materials.air]\nkind = \"dielectric\"\nior = 1.0\n\
         [[lights]]\nkind = \"point\"\nposition = [0.0, 0.0, 2.0]\nintensity = [4.0, 4.0, 4.0]\n\
         [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"w\"\nuv_scale = 40.0\n"
    );
    let with_glass = format!(
        "{base}[[objects]]\nkind = \"sphere\"\ncenter = [0.0, 0.0, 1.0]\nradius = 0.3\nmaterial = \"air\"\n"
    );
    // compile.rs leaves it out, so shadow rays pass it too; that rendering it would change
    // no ray is the dielectric's own test (glass_of_ior_one_passes_light_unchanged).
    let glass = scene_from_str(&with_glass);
    assert_eq!(glass.stats.skipped_invisible, 1);
    let a = render_scene(&scene_from_str(&base), 2, 3);
    let b = render_scene(&glass, 2, 3);
    assert!(a.image().iter().any(|p| p.max_element() > 0.1), "the wall is lit");
    assert!(a == b, "an IOR 1 sphere changed the image");
}

#[test]
fn default_scene_is_finite_and_identical_on_one_and_two_threads() {
    let (mut doc, _) = load_default_scene().unwrap();
    doc.camera.width = 160;
    doc.camera.height = 120;
    let scene = Scene::compile(&doc, &caustic::core::scene::default_scene_dir()).unwrap();
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| render_scene(&scene, 2, 9))
    };
    let one = run(1);
    let two = run(2);
    assert_eq!(one.non_finite_count(), 0);
    assert!(one == two, "images differ between 1 and 2 threads");
    // And the image is not trivially black: most pixels see something lit.
    let lit = one.image().iter().filter(|p| p.max_element() > 0.05).count();
    assert!(lit > one.pixels.len() / 2, "only {lit} lit pixels");
}

#[test]
fn object_at_a_pixel_is_the_document_object_seen_there() {
    let scene = scene_from_str(
        "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 40.0\nwidth = 64\nheight = 32\n\
         [materials.w]\nkind = \"diffuse\"\n\
         [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, -2.0]\nnormal = [0.0, 0.0, 1.0]\nmaterial = \"w\"\n\
         [[objects]]\nkind = \"sphere\"\ncenter = [-0.6, 0.0, 0.0]\nradius = 0.4\nmaterial = \"w\"\n\
         [[objects]]\nkind = \"mesh\"\nfile = \"../assets/torus.obj\"\nmaterial = \"w\"\n[objects.transform]\ntranslate = [0.6, 0.0, 0.0]\nrotate = [90.0, 0.0, 0.0]\n",
    );
    // Left sphere, the torus's ring on the right, the wall between and through the torus hole.
    let sphere_x = 32.0 - 0.6 / (3.0 * 20f32.to_radians().tan()) * 16.0;
    assert_eq!(scene.object_at(sphere_x, 16.0), Some(1));
    let ring_x = 32.0
        + 0.6 / (3.0 * 20f32.to_radians().tan()) * 16.0
        + 0.36 / (3.0 * 20f32.to_radians().tan()) * 16.0;
    assert_eq!(scene.object_at(ring_x, 16.0), Some(2));
    assert_eq!(scene.object_at(32.0, 16.0), Some(0));
    assert_eq!(
        scene.object_at(32.0 + 0.6 / (3.0 * 20f32.to_radians().tan()) * 16.0, 16.0),
        Some(0)
    );
}

/// Spherical texture coordinates are skipped where no material reads a texture, and that
/// changes no pixel; where a texture reads them the sphere still gets them.
#[test]
fn spherical_uvs_only_where_a_texture_reads_them() {
    let (_, mut plain) = common::example_scene("caustic_glass.toml", 48, |_| {});
    assert!(plain.geometry.shapes.skip_spherical_uvs);
    let skipped = render_scene(&plain, 2, 5);
    plain.geometry.shapes.skip_spherical_uvs = false;
    let computed = render_scene(&plain, 2, 5);
    assert_eq!(skipped.image(), computed.image());

    let (_, textured) = common::example_scene("textures.toml", 48, |_| {});
    assert!(!textured.geometry.shapes.skip_spherical_uvs);
    let sphere = &textured.geometry.shapes.spheres[0];
    let ray = caustic::core::math::Ray::new(sphere.center + Vec3::new(0.1, 0.2, 5.0), -Vec3::Z);
    let hit = textured.geometry.intersect(&ray, f32::INFINITY).unwrap();
    assert!(hit.uv.x > 0.0 && hit.uv.y > 0.0, "uv {:?}", hit.uv);
}
