//! Texture filtering (issue 30) against the lookups it replaces: where every footprint is far
//! below a texel the filtered render is the unfiltered one, for every filter and every
//! integrator that follows camera paths; where texels are far below a pixel it is not (so
//! the first check can fail).

mod common;

use caustic::core::describe::Value;
use caustic::core::metrics::compare;
use caustic::core::scene::IntegratorKind;
use glam::Vec3;

/// `scenes/texture_horizon.toml` at 48 x 36, 16 samples, its checkered floor repeating
/// `scale` times a metre (its globe left out: the test is about the floor's texel size),
/// rendered with `filter` by `kind`.
fn render(filter: &'static str, scale: f32, kind: IntegratorKind) -> Vec<Vec3> {
    let (_, scene) = common::example_scene("texture_horizon.toml", 48, |d| {
        d.render.samples = 16;
        d.objects.retain(|o| o.name.as_deref() != Some("globe"));
        let floor = d.objects.iter_mut().find(|o| o.name.as_deref() == Some("floor")).unwrap();
        floor.shape.params.set("uv_scale", Value::Float(scale));
        d.materials.get_mut("check").unwrap().params.set("texture_filter", Value::Choice(filter));
    });
    common::render_with(&scene, kind, 16, 7).0.image()
}

/// At uv_scale 0.002 a texel is two metres wide, a pixel's footprint centimetres: the
/// filters read the image as "nearest" does and the path tracer's and the photon
/// integrator's images are the unfiltered ones (relMSE below 1e-5: only toward the horizon,
/// where the floor runs to infinity, is it minified, and there the lookups centred on the
/// samples' cells read other points of the pixel than the samples do); at uv_scale 50 a texel is under a
/// tenth of a pixel and the filtered image differs from the unfiltered one.
#[test]
fn footprints_below_a_texel_leave_the_image_as_it_was() {
    for kind in [IntegratorKind::Path, IntegratorKind::Photon] {
        let nearest = render("nearest", 0.002, kind);
        for filter in ["bilinear", "trilinear", "ewa"] {
            let e = compare(&render(filter, 0.002, kind), &nearest).unwrap().rel_mse;
            assert!(e < 1e-5, "{kind:?} {filter}: relMSE {e} against nearest");
        }
    }
    let nearest = render("nearest", 50.0, IntegratorKind::Path);
    let e = compare(&render("trilinear", 50.0, IntegratorKind::Path), &nearest).unwrap().rel_mse;
    assert!(e > 1e-4, "minified, the filter changes the image: relMSE {e}");
}

/// A wall facing the camera in a random 16 x 16 texture whose texels are three pixels wide,
/// lit head on by a point light: the path tracer sees nothing else, so its only error is the
/// texture's. Against 256 samples of point lookups, the filters centred on each sample's
/// cell and reading the bilinear reconstruction over it have at most a quarter of the point
/// lookups' error at one sample a pixel and half at four, and no more at sixteen. Centred on
/// the sample itself (pbrt-v4's lookup), a magnified texel's ramp is read wherever the sample
/// fell: as much error as the point lookup.
#[test]
fn magnified_texels_read_over_the_samples_cell() {
    let dir = tempfile::tempdir().unwrap();
    let mut state = 12345u32;
    let noise = image::RgbImage::from_fn(16, 16, |_, _| {
        state = state.wrapping_mul(1664525).wrapping_add(1013904223);
        image::Rgb([(state >> 24) as u8; 3])
    });
    let texture = dir.path().join("noise.png");
    noise.save(&texture).unwrap();
    // 64 pixels span 2 tan(20 deg) 3 m, so three pixels are 0.1023 m: 16 texels repeat
    // every 1.637 m.
    let scene = |filter: &str| {
        common::scene_from_str(&format!(
            "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 40.0\n\
             width = 64\nheight = 64\n[render]\nintegrator = \"path\"\nmax_depth = 2\n\
             [materials.wall]\nkind = \"diffuse\"\ntexture = {:?}\ntexture_filter = \"{filter}\"\n\
             [[lights]]\nkind = \"point\"\nposition = [0.0, 0.0, 3.0]\nintensity = [9.0, 9.0, 9.0]\n\
             [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n\
             uv_scale = 0.6109\nmaterial = \"wall\"\n",
            texture.to_str().unwrap()
        ))
    };
    let image = |filter: &str, spp: u32| {
        let mut s = scene(filter);
        s.settings.samples = spp;
        common::render_with(&s, IntegratorKind::Path, spp, 5).0.image()
    };
    let reference = image("nearest", 256);
    let error = |filter: &str, spp| compare(&image(filter, spp), &reference).unwrap().rel_mse;
    for (spp, most) in [(1, 0.25), (4, 0.5), (16, 1.0)] {
        let nearest = error("nearest", spp);
        for filter in ["trilinear", "ewa"] {
            let e = error(filter, spp);
            eprintln!("{filter} at {spp} spp: relMSE {e:.3e}, nearest {nearest:.3e}");
            assert!(
                e <= most * nearest,
                "{filter} at {spp} spp: relMSE {e:.3e}, nearest {nearest:.3e}"
            );
        }
    }
}
