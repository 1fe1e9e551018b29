//! The equirectangular (latitude-longitude) map between directions and image coordinates,
//! oriented as Mitsuba 3's `envmap`, so that a sky renders the same way in both: +y is up,
//! the image's top row (v = acos(y) / pi = 0); u = atan2(x, -z) / 2 pi wrapped into [0, 1),
//! so u = 0 looks along -z, 1/4 along +x and 1/2 (the image's centre column) along +z. And
//! the change of density from the image's [0, 1)^2 to solid angle: a unit of image area at
//! polar angle theta spans 2 pi^2 sin(theta) steradians.

use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// The image coordinates of the unit direction `d` (u across, v down from +y).
pub fn uv_of(d: Vec3) -> Vec2 {
    let u = d.x.atan2(-d.z) * (0.5 / PI);
    let v = d.y.clamp(-1.0, 1.0).acos() / PI;
    Vec2::new(u - u.floor(), v)
}

/// The unit direction at image coordinates `uv`, and sin(theta) there.
pub fn direction_of(uv: Vec2) -> (Vec3, f32) {
    let (phi, theta) = (uv.x * 2.0 * PI, uv.y * PI);
    let (sin_t, cos_t) = theta.sin_cos();
    let (sin_p, cos_p) = phi.sin_cos();
    (Vec3::new(sin_p * sin_t, cos_t, -cos_p * sin_t), sin_t)
}

/// The solid-angle density of a direction drawn with density `pdf_uv` over the image, where
/// sin(theta) is `sin_theta` (0 at the poles, where no density exists).
pub fn solid_angle_pdf(pdf_uv: f32, sin_theta: f32) -> f32 {
    if sin_theta <= 0.0 { 0.0 } else { pdf_uv / (2.0 * PI * PI * sin_theta) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;

    /// Mitsuba's orientation: the top row looks up (+y), u = 0 along -z, u = 1/4 along +x,
    /// u = 1/2 along +z; and the two maps invert each other on random directions.
    #[test]
    fn the_map_is_mitsubas_and_inverts_itself() {
        let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-5;
        assert!(close(direction_of(Vec2::new(0.3, 0.0)).0, Vec3::Y));
        assert!(close(direction_of(Vec2::new(0.0, 0.5)).0, -Vec3::Z));
        assert!(close(direction_of(Vec2::new(0.25, 0.5)).0, Vec3::X));
        assert!(close(direction_of(Vec2::new(0.5, 0.5)).0, Vec3::Z));
        assert!(close(direction_of(Vec2::new(0.1, 1.0)).0, -Vec3::Y));
        let mut rng = Pcg32::new(5, 6);
        for _ in 0..1000 {
            let uv = Vec2::new(rng.next_f32(), 0.001 + 0.998 * rng.next_f32());
            let (d, _) = direction_of(uv);
            assert!((d.length() - 1.0).abs() < 1e-5);
            let back = uv_of(d);
            let du = (back.x - uv.x).abs();
            assert!(du.min(1.0 - du) < 1e-4 && (back.y - uv.y).abs() < 1e-4, "{uv} -> {back}");
        }
    }

    /// A density uniform over the image, turned into solid angle, integrates to 1 over the
    /// sphere (a midpoint rule over theta and phi).
    #[test]
    fn the_solid_angle_density_integrates_to_one() {
        let n = 2000;
        let band_mass = |j: usize| {
            let (_, sin_t) = direction_of(Vec2::new(0.0, (j as f32 + 0.5) / n as f32));
            // The band's solid angle: 2 pi sin(theta) d(theta), d(theta) = pi / n.
            (solid_angle_pdf(1.0, sin_t) * 2.0 * PI * sin_t * PI / n as f32) as f64
        };
        let total: f64 = (0..n).map(band_mass).sum();
        assert!((total - 1.0).abs() < 1e-4, "{total}");
        assert_eq!(solid_angle_pdf(1.0, 0.0), 0.0);
    }
}
