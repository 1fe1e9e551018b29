//! The GGX (Trowbridge-Reitz) microfacet distribution, isotropic, with `alpha` as Mitsuba 3
//! takes it (not pbrt's square-root remap), in the local frame of the shading normal (+z):
//! its density of normals `D`, Smith's masking `G1` and separable masking-shadowing `G`, and
//! the sampling of the normals visible from a direction by spherical caps (Dupuy and
//! Benyoub 2023, the exact form of Heitz 2018's visible-normal sampling), and the glossy
//! reflection off such microfacets that the rough conductor, the rough dielectric and the
//! rough plastic's coat share.

use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// An isotropic GGX distribution of roughness `alpha` (the slope's standard scale).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ggx {
    pub alpha: f32,
}

impl Ggx {
    /// Roughnesses below this sample and evaluate without losing their digits; the
    /// materials treat `alpha = 0` as a delta lobe and never get here with it.
    pub const MIN_ALPHA: f32 = 1e-4;

    pub fn new(alpha: f32) -> Ggx {
        Ggx { alpha: alpha.max(Self::MIN_ALPHA) }
    }

    /// The distribution of a material's `roughness` key: None for 0, a delta lobe.
    pub fn of_roughness(roughness: f32) -> Option<Ggx> {
        (roughness > 0.0).then(|| Ggx::new(roughness))
    }

    /// The density of microfacet normals `m` (per solid angle, projected on the
    /// macro-surface: `integral of D(m) cos(theta_m) dm = 1`); zero below the surface.
    pub fn d(&self, m: Vec3) -> f32 {
        if m.z <= 0.0 {
            return 0.0;
        }
        let a2 = self.alpha * self.alpha;
        // 1 / (pi a^2 cos^4 (1 + tan^2 / a^2)^2) = a^2 / (pi (a^2 cos^2 + sin^2)^2), with
        // sin^2 from the tangential components: the usual form cos^2 (a^2 - 1) + 1 loses
        // every digit (and divides by zero) once a^2 falls below f32's epsilon.
        let t = a2 * m.z * m.z + (m.x * m.x + m.y * m.y);
        a2 / (PI * t * t)
    }

    /// Smith's Lambda of direction `w`.
    pub fn lambda(&self, w: Vec3) -> f32 {
        let cos2 = w.z * w.z;
        if cos2 <= 0.0 {
            return f32::INFINITY;
        }
        let tan2 = ((1.0 - cos2) / cos2).max(0.0);
        0.5 * ((1.0 + self.alpha * self.alpha * tan2).sqrt() - 1.0)
    }

    /// The fraction of microfacets of normal `m` seen from `w` (Smith, height-uncorrelated).
    pub fn g1(&self, w: Vec3, m: Vec3) -> f32 {
        if w.dot(m) * w.z <= 0.0 {
            return 0.0;
        }
        1.0 / (1.0 + self.lambda(w))
    }

    /// Separable masking-shadowing for the pair `wi`, `wo` through normal `m` (Mitsuba 3's).
    pub fn g(&self, wi: Vec3, wo: Vec3, m: Vec3) -> f32 {
        self.g1(wi, m) * self.g1(wo, m)
    }

    /// The density of the normals visible from `w` (above the surface): `G1(w, m) max(0,
    /// w . m) D(m) / w.z`, what [`Ggx::sample_visible`] draws.
    pub fn pdf_visible(&self, w: Vec3, m: Vec3) -> f32 {
        if w.z <= 0.0 {
            return 0.0;
        }
        self.g1(w, m) * w.dot(m).max(0.0) * self.d(m) / w.z
    }

    /// A microfacet normal visible from `w` (`w.z > 0`), drawn with density
    /// [`Ggx::pdf_visible`]: the hemisphere stretched to the unit-roughness configuration,
    /// a spherical cap sampled there, and the result stretched back (Dupuy and Benyoub 2023).
    pub fn sample_visible(&self, w: Vec3, u: Vec2) -> Vec3 {
        let a = self.alpha;
        let ws = Vec3::new(a * w.x, a * w.y, w.z).normalize();
        let phi = 2.0 * PI * u.x;
        let z = (1.0 - u.y) * (1.0 + ws.z) - ws.z;
        let sin = (1.0 - z * z).clamp(0.0, 1.0).sqrt();
        let cap = Vec3::new(sin * phi.cos(), sin * phi.sin(), z);
        let h = cap + ws;
        Vec3::new(a * h.x, a * h.y, h.z.max(0.0)).normalize()
    }
}

/// Glossy reflection off the microfacets, in the local frame of the normal on `wo`'s side.
#[derive(Clone, Copy, Debug)]
pub struct Reflection {
    /// `D G / (4 cos_o cos_i)`: the BSDF before Fresnel and tint.
    pub value: f32,
    /// The density of `wi` when it is drawn by [`Ggx::sample_reflection`].
    pub pdf: f32,
    /// The half vector, the microfacet normal that reflects `wo` into `wi`.
    pub h: Vec3,
}

impl Ggx {
    /// The reflection from `wo` into `wi` (both above: `z > 0`), None where nothing goes.
    pub fn reflection(&self, wo: Vec3, wi: Vec3) -> Option<Reflection> {
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return None;
        }
        let h = (wo + wi).try_normalize()?;
        let d = self.d(h);
        let g = self.g(wi, wo, h);
        if d <= 0.0 || g <= 0.0 {
            return None;
        }
        let value = d * g / (4.0 * wo.z * wi.z);
        let pdf = self.g1(wo, h) * d / (4.0 * wo.z);
        Some(Reflection { value, pdf, h })
    }

    /// A direction reflected about a visible normal drawn for `wo` (`wo.z > 0`), with that
    /// normal; None when it points below the surface.
    pub fn sample_reflection(&self, wo: Vec3, u: Vec2) -> Option<(Vec3, Vec3)> {
        let m = self.sample_visible(wo, u);
        let wi = super::fresnel::reflect(wo, m);
        (wi.z > 0.0 && wi.is_finite()).then_some((wi, m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::material::testing::pearson;
    use crate::core::math::Pcg32;

    /// A direction at polar angle `theta` (radians) in the xz plane.
    fn dir(theta: f32) -> Vec3 {
        Vec3::new(theta.sin(), 0.0, theta.cos())
    }

    /// The normal at (s, phi) and the solid angle per unit area of (s, phi) there. With
    /// r = tan^2 / (tan^2 + alpha^2), which spreads the lobe evenly over [0, 1) (it is
    /// uniform for normals drawn from D), s = 1 - sqrt(1 - r) also takes away the
    /// integrable singularity of dtheta/dr at grazing normals (r -> 1).
    fn normal_at(alpha: f64, s: f64, phi: f64) -> (Vec3, f64) {
        let r = 1.0 - (1.0 - s) * (1.0 - s);
        let t = alpha * (r / (1.0 - r)).sqrt();
        let theta = t.atan();
        let dt_dr = alpha / (2.0 * r.sqrt() * (1.0 - r).powf(1.5));
        let jacobian = theta.sin() * dt_dr / (1.0 + t * t) * 2.0 * (1.0 - s);
        let (sin, cos) = (theta.sin(), theta.cos());
        (Vec3::new((sin * phi.cos()) as f32, (sin * phi.sin()) as f32, cos as f32), jacobian)
    }

    /// The s of a normal (as [`normal_at`] takes it).
    fn s_of(alpha: f64, m: Vec3) -> f64 {
        let z = m.z as f64;
        let tan2 = ((1.0 - z * z) / (z * z)).max(0.0);
        1.0 - (1.0 - tan2 / (tan2 + alpha * alpha)).sqrt()
    }

    /// The integral of `f(m)` over the cell [s0, s1) x [p0, p1) of normals, by the midpoint
    /// rule on `n` x `n` points.
    fn integrate(alpha: f64, f: &dyn Fn(Vec3) -> f64, cell: [f64; 4], n: usize) -> f64 {
        let [s0, s1, p0, p1] = cell;
        let (ds, dp) = ((s1 - s0) / n as f64, (p1 - p0) / n as f64);
        let mut sum = 0.0;
        for a in 0..n {
            let s = s0 + (a as f64 + 0.5) * ds;
            for b in 0..n {
                let (m, jac) = normal_at(alpha, s, p0 + (b as f64 + 0.5) * dp);
                sum += f(m) * jac;
            }
        }
        sum * ds * dp
    }

    const TAU: f64 = 2.0 * std::f64::consts::PI;

    /// D is normalised (its projected area is the macro-surface's), and the visible normals'
    /// density integrates to one from every direction, grazing ones included: the relation
    /// `integral of G1 (w . m) D = w.z` Smith's Lambda is built to keep.
    #[test]
    fn the_densities_are_normalised() {
        for alpha in [0.05f32, 0.3, 0.7, 1.0] {
            let g = Ggx::new(alpha);
            let a = alpha as f64;
            let area = integrate(a, &|m| (g.d(m) * m.z) as f64, [0.0, 1.0, 0.0, TAU], 600);
            assert!((area - 1.0).abs() < 1e-4, "alpha {alpha}: projected area {area}");
            for theta in [0.0f32, 0.5, 1.2, 1.5] {
                let w = dir(theta);
                let total =
                    integrate(a, &|m| g.pdf_visible(w, m) as f64, [0.0, 1.0, 0.0, TAU], 600);
                assert!((total - 1.0).abs() < 1e-4, "alpha {alpha}, theta {theta}: {total}");
            }
        }
    }

    /// Pearson's chi-square of `n` samples of the visible normals against their density,
    /// in bins of (s, phi) whose expected counts are integrated from the pdf.
    fn chi_square(g: Ggx, w: Vec3, n: usize) -> (f64, usize) {
        const B: usize = 12;
        let a = g.alpha as f64;
        let mut observed = vec![0.0f64; B * B];
        let mut rng = Pcg32::new(5, 17);
        for _ in 0..n {
            let m = g.sample_visible(w, rng.next_2d());
            assert!(m.is_finite() && m.z >= 0.0 && (m.length() - 1.0).abs() < 1e-4, "{m:?}");
            let ri = ((s_of(a, m) * B as f64) as usize).min(B - 1);
            let phi = (m.y as f64).atan2(m.x as f64).rem_euclid(TAU);
            let pi = ((phi / TAU * B as f64) as usize).min(B - 1);
            observed[ri * B + pi] += 1.0;
        }
        let expected: Vec<f64> = (0..B * B)
            .map(|bin| {
                let (ri, pi) = ((bin / B) as f64, (bin % B) as f64);
                let cell = [
                    ri / B as f64,
                    (ri + 1.0) / B as f64,
                    pi * TAU / B as f64,
                    (pi + 1.0) * TAU / B as f64,
                ];
                integrate(a, &|m| g.pdf_visible(w, m) as f64, cell, 24) * n as f64
            })
            .collect();
        pearson(&observed, &expected)
    }

    /// The visible normals drawn by the spherical caps follow their density at several
    /// roughnesses and angles, grazing included (Mitsuba 3's style of test). The bound is
    /// the chi-square's 1 - 1e-4 quantile (Wilson-Hilferty).
    #[test]
    fn visible_normals_are_drawn_with_their_density() {
        for alpha in [0.05f32, 0.25, 0.6, 1.0] {
            for theta in [0.0f32, 0.6, 1.3, 1.55] {
                let (chi2, dof) = chi_square(Ggx::new(alpha), dir(theta), 200_000);
                let k = dof as f64;
                let bound = k * (1.0 - 2.0 / (9.0 * k) + 3.719 * (2.0 / (9.0 * k)).sqrt()).powi(3);
                assert!(
                    chi2 < bound,
                    "alpha {alpha}, theta {theta}: chi2 {chi2} > {bound} ({dof} dof)"
                );
            }
        }
    }

    /// At the smallest alpha, where alpha^2 is below f32's epsilon, D stays finite at and
    /// near the normal and peaks at 1 / (pi alpha^2).
    #[test]
    fn the_narrowest_lobe_stays_finite() {
        let g = Ggx::new(1e-6);
        let peak = 1.0 / (PI * g.alpha * g.alpha);
        assert!((g.d(Vec3::Z) / peak - 1.0).abs() < 1e-3, "{} vs {peak}", g.d(Vec3::Z));
        for t in [1e-7f32, 1e-5, 1e-4, 1e-3, 0.1] {
            let d = g.d(dir(t));
            assert!(d.is_finite() && d > 0.0 && d <= peak * 1.001, "theta {t}: {d}");
        }
    }

    /// Smith's G1 is 1 head on, falls towards grazing, more for rougher surfaces, and
    /// masks normals facing away from the viewer.
    #[test]
    fn masking_behaves_at_its_limits() {
        let (smooth, rough) = (Ggx::new(0.1), Ggx::new(0.8));
        let up = Vec3::Z;
        assert!((smooth.g1(up, up) - 1.0).abs() < 1e-6 && (rough.g1(up, up) - 1.0).abs() < 1e-6);
        let grazing = dir(1.5);
        assert!(rough.g1(grazing, up) < smooth.g1(grazing, up));
        assert!(rough.g1(grazing, up) < 0.5);
        assert_eq!(smooth.g1(dir(0.3), Vec3::new(-1.0, 0.0, 0.05).normalize()), 0.0);
        assert!(Ggx::new(0.0).alpha >= Ggx::MIN_ALPHA);
    }
}
