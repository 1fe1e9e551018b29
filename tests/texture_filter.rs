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
/// integrator's images are the unfiltered ones (relMSE below 1e-6: only toward the horizon,
/// where the floor runs to infinity, is it minified); at uv_scale 50 a texel is under a
/// tenth of a pixel and the filtered image differs from the unfiltered one.
#[test]
fn footprints_below_a_texel_leave_the_image_as_it_was() {
    for kind in [IntegratorKind::Path, IntegratorKind::Photon] {
        let nearest = render("nearest", 0.002, kind);
        for filter in ["bilinear", "trilinear", "ewa"] {
            let e = compare(&render(filter, 0.002, kind), &nearest).unwrap().rel_mse;
            assert!(e < 1e-6, "{kind:?} {filter}: relMSE {e} against nearest");
        }
    }
    let nearest = render("nearest", 50.0, IntegratorKind::Path);
    let e = compare(&render("trilinear", 50.0, IntegratorKind::Path), &nearest).unwrap().rel_mse;
    assert!(e > 1e-4, "minified, the filter changes the image: relMSE {e}");
}
