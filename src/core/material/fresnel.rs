//! Reflection and refraction directions and the exact unpolarised Fresnel reflectance of a
//! smooth dielectric interface.

use glam::Vec3;

/// Mirror direction of `w` (pointing away from the surface) about the unit normal `n`.
#[inline]
pub fn reflect(w: Vec3, n: Vec3) -> Vec3 {
    -w + n * (2.0 * w.dot(n))
}

/// Reflectances (R_s, R_p) for light polarised perpendicular and parallel to the plane of
/// incidence. `cos_i` is the cosine of the incident angle on the side the light comes from
/// when positive (negative: the light comes from inside), `eta` = n_inside / n_outside.
pub fn fresnel_dielectric_polarised(cos_i: f32, eta: f32) -> (f32, f32) {
    let mut cos_i = cos_i.clamp(-1.0, 1.0);
    let mut eta = eta;
    if cos_i < 0.0 {
        eta = 1.0 / eta;
        cos_i = -cos_i;
    }
    let sin2_i = (1.0 - cos_i * cos_i).max(0.0);
    let sin2_t = sin2_i / (eta * eta);
    if sin2_t >= 1.0 {
        return (1.0, 1.0);
    }
    let cos_t = (1.0 - sin2_t).max(0.0).sqrt();
    let r_parallel = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let r_perpendicular = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    (r_perpendicular * r_perpendicular, r_parallel * r_parallel)
}

/// Unpolarised Fresnel reflectance: the mean of R_s and R_p; exactly 1 under total
/// internal reflection.
#[inline]
pub fn fresnel_dielectric(cos_i: f32, eta: f32) -> f32 {
    let (rs, rp) = fresnel_dielectric_polarised(cos_i, eta);
    0.5 * (rs + rp)
}

/// Refracts `wi` (unit, pointing away from the surface on the incident side) through a
/// surface with unit normal `n` and relative index `eta` = n_inside / n_outside, where `n`
/// points outside. Returns the transmitted direction and the relative index actually
/// crossed (n_transmitted / n_incident), or None under total internal reflection.
#[inline]
pub fn refract(wi: Vec3, n: Vec3, eta: f32) -> Option<(Vec3, f32)> {
    let mut cos_i = n.dot(wi);
    let mut eta = eta;
    let mut n = n;
    if cos_i < 0.0 {
        eta = 1.0 / eta;
        cos_i = -cos_i;
        n = -n;
    }
    let sin2_i = (1.0 - cos_i * cos_i).max(0.0);
    let sin2_t = sin2_i / (eta * eta);
    if sin2_t >= 1.0 {
        return None;
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let wt = -wi / eta + n * (cos_i / eta - cos_t);
    Some((wt.normalize(), eta))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_incidence_glass_reflects_four_percent() {
        assert!((fresnel_dielectric(1.0, 1.5) - 0.04).abs() < 1e-6);
        // Same from inside.
        assert!((fresnel_dielectric(-1.0, 1.5) - 0.04).abs() < 1e-6);
    }

    #[test]
    fn brewster_angle_has_no_parallel_reflection() {
        let theta_b = 1.5f32.atan();
        let (rs, rp) = fresnel_dielectric_polarised(theta_b.cos(), 1.5);
        assert!(rp < 1e-10, "R_p = {rp}");
        assert!(rs > 0.1);
    }

    #[test]
    fn total_internal_reflection_exactly_beyond_critical_angle() {
        let critical = (1.0f32 / 1.5).asin();
        let just_below = (critical - 1e-4).cos();
        let just_above = (critical + 1e-4).cos();
        assert!(fresnel_dielectric(-just_below, 1.5) < 1.0);
        assert_eq!(fresnel_dielectric(-just_above, 1.5), 1.0);
        let n = Vec3::Y;
        let inside = |c: f32| Vec3::new((1.0 - c * c).sqrt(), -c, 0.0);
        assert!(refract(inside(just_below), n, 1.5).is_some());
        assert!(refract(inside(just_above), n, 1.5).is_none());
    }

    #[test]
    fn snell_law_holds() {
        for deg in [0.0f32, 10.0, 30.0, 60.0, 85.0] {
            let th = deg.to_radians();
            let wi = Vec3::new(th.sin(), th.cos(), 0.0);
            let (wt, eta) = refract(wi, Vec3::Y, 1.5).unwrap();
            assert!((eta - 1.5).abs() < 1e-6);
            let sin_t = wt.x.abs();
            assert!((th.sin() - 1.5 * sin_t).abs() < 1e-5, "{deg}");
            assert!(wt.y < 0.0 && wt.x <= 0.0);
            assert!((wt.length() - 1.0).abs() < 1e-5);
        }
    }

    #[test]
    fn reflectance_grows_to_one_at_grazing() {
        let mut last = 0.0;
        for k in 0..=90 {
            let r = fresnel_dielectric((k as f32).to_radians().cos(), 1.5);
            assert!((0.0..=1.0).contains(&r));
            if k > 60 {
                assert!(r >= last);
            }
            last = r;
        }
        assert!(fresnel_dielectric(0.0, 1.5) > 0.999);
        assert!(fresnel_dielectric(1.0, 1.0).abs() < 1e-12);
    }
}
