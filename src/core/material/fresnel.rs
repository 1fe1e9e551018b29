//! Reflection and refraction directions and the exact unpolarised Fresnel reflectance of a
//! smooth interface: a dielectric's (real index) and a conductor's (complex index).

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

/// Unpolarised Fresnel reflectance of a conductor of complex index `eta + i k` (relative to
/// the outside) for light arriving at `cos_i` (clamped to [0, 1]): pbrt-v4's `FrComplex`,
/// in f64 so that grazing angles and large k keep their digits.
pub fn fresnel_conductor(cos_i: f32, eta: f32, k: f32) -> f32 {
    let cos_i = f64::from(cos_i.clamp(0.0, 1.0));
    let (n, k) = (f64::from(eta), f64::from(k));
    let sin2_i = 1.0 - cos_i * cos_i;
    // eta^2 = (n^2 - k^2) + i 2nk; sin^2_t = sin^2_i / eta^2; cos_t = sqrt(1 - sin^2_t).
    let e2 = Complex::new(n * n - k * k, 2.0 * n * k);
    let cos_t = (Complex::new(1.0, 0.0) - Complex::new(sin2_i, 0.0) / e2).sqrt();
    let eta = Complex::new(n, k);
    let ci = Complex::new(cos_i, 0.0);
    let r_parallel = (eta * ci - cos_t) / (eta * ci + cos_t);
    let r_perpendicular = (ci - eta * cos_t) / (ci + eta * cos_t);
    (0.5 * (r_parallel.norm() + r_perpendicular.norm())) as f32
}

/// The few complex operations the conductor's Fresnel equations need.
#[derive(Clone, Copy, Debug)]
struct Complex {
    re: f64,
    im: f64,
}

impl Complex {
    fn new(re: f64, im: f64) -> Complex {
        Complex { re, im }
    }

    /// |z|^2.
    fn norm(self) -> f64 {
        self.re * self.re + self.im * self.im
    }

    /// The principal square root.
    fn sqrt(self) -> Complex {
        let r = self.norm().sqrt();
        let re = (0.5 * (r + self.re)).max(0.0).sqrt();
        let im = (0.5 * (r - self.re)).max(0.0).sqrt();
        Complex::new(re, if self.im < 0.0 { -im } else { im })
    }
}

impl std::ops::Sub for Complex {
    type Output = Complex;
    fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }
}

impl std::ops::Add for Complex {
    type Output = Complex;
    fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }
}

impl std::ops::Mul for Complex {
    type Output = Complex;
    fn mul(self, o: Complex) -> Complex {
        Complex::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
}

impl std::ops::Div for Complex {
    type Output = Complex;
    fn div(self, o: Complex) -> Complex {
        let d = o.norm();
        Complex::new((self.re * o.re + self.im * o.im) / d, (self.im * o.re - self.re * o.im) / d)
    }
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

    /// At normal incidence a conductor reflects ((n-1)^2 + k^2) / ((n+1)^2 + k^2); with k = 0
    /// it is the dielectric at every angle; it reaches 1 at grazing.
    #[test]
    fn conductor_fresnel_matches_its_limits() {
        for (n, k) in [(0.143f32, 3.983f32), (1.657, 9.224), (0.2, 0.0), (2.5, 0.5)] {
            let want = ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
            assert!((fresnel_conductor(1.0, n, k) - want).abs() < 1e-6, "{n} {k}");
            assert!(fresnel_conductor(0.0, n, k) > 0.9999, "{n} {k} grazing");
        }
        for deg in [0.0f32, 20.0, 45.0, 70.0, 89.0] {
            let c = deg.to_radians().cos();
            let (a, b) = (fresnel_conductor(c, 1.5, 0.0), fresnel_dielectric(c, 1.5));
            assert!((a - b).abs() < 1e-5, "{deg}: {a} vs {b}");
        }
        // Gold reflects red more than blue at every angle.
        for deg in [0.0f32, 40.0, 80.0] {
            let c = deg.to_radians().cos();
            assert!(fresnel_conductor(c, 0.143, 3.983) > fresnel_conductor(c, 1.442, 1.603));
        }
    }
}
