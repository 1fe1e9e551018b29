//! Texture filtering (issue 30) against the lookups it replaces: where every footprint is far
//! below a texel the filtered render is the unfiltered one, for every filter and every
//! integrator that follows camera paths; where texels are far below a pixel it is not (so
//! the first check can fail).

mod common;

use caustic::core::metrics::compare;
use caustic::core::scene::{IntegratorKind, Scene};

/// A textured wall and floor (uv_scale `scale` repeats a metre of a 512 x 256 grid), a mirror
/// ball showing them and a lamp, at 48 x 36 and 16 samples a pixel.
fn scene(filter: &str, scale: f32) -> Scene {
    common::scene_from_str(&format!(
        r#"
        [camera]
        position = [0.0, 1.0, 3.0]
        look_at = [0.0, 0.5, 0.0]
        fov_y = 45.0
        width = 48
        height = 36
        [render]
        samples = 16
        max_depth = 6
        [materials.grid]
        kind = "diffuse"
        texture = "../assets/uvgrid.png"
        texture_filter = "{filter}"
        [materials.mirror]
        kind = "mirror"
        color = [0.9, 0.9, 0.9]
        [materials.lamp]
        kind = "emissive"
        radiance = [40.0, 40.0, 40.0]
        [[objects]]
        kind = "plane"
        point = [0.0, 0.0, 0.0]
        normal = [0.0, 1.0, 0.0]
        material = "grid"
        uv_scale = {scale}
        [[objects]]
        kind = "plane"
        point = [0.0, 0.0, -1.5]
        normal = [0.0, 0.0, 1.0]
        material = "grid"
        uv_scale = {scale}
        [[objects]]
        kind = "sphere"
        center = [0.3, 0.4, 0.0]
        radius = 0.4
        material = "mirror"
        [[objects]]
        kind = "sphere"
        center = [-1.0, 2.0, 1.0]
        radius = 0.2
        material = "lamp"
        "#
    ))
}

fn render(filter: &str, scale: f32, kind: IntegratorKind) -> Vec<glam::Vec3> {
    let s = scene(filter, scale);
    common::render_with(&s, kind, 16, 7).0.image()
}

/// At uv_scale 0.002 a texel is a metre wide, a pixel's footprint a few millimetres: the
/// filters read the image as "nearest" does and the path tracer's and the photon
/// integrator's images are the unfiltered ones (relMSE below 1e-6: only rays the mirror ball spreads to far parts of the planes are minified); at uv_scale 50 a texel is
/// under a tenth of a pixel and the filtered images differ from the unfiltered one.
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
