//! What the material files' tests share (a flat hit, the directional albedo two ways), and
//! the checks every non-delta model passes in Mitsuba 3's style: a chi-square test of its
//! sampling against its pdf, reciprocity (the adjoint relation through glass), and a white
//! furnace whose sampled albedo is at most 1 and equals the integral of its BSDF.

use super::bsdf::Shading;
use super::conductor::{Conductor, METALS};
use super::dielectric::Dielectric;
use super::microfacet::Ggx;
use super::plastic::Plastic;
use super::rough_interface::RoughInterface;
use super::{ColorSource, Material};
use crate::core::geometry::{PrimRef, SurfaceHit};
use crate::core::math::{Frame, Pcg32};
use glam::{Vec2, Vec3};
use std::f64::consts::PI;

pub fn flat_hit() -> SurfaceHit {
    SurfaceHit {
        t: 1.0,
        p: Vec3::ZERO,
        p_err: Vec3::ZERO,
        n: Vec3::Y,
        ns: Vec3::Y,
        uv: Vec2::ZERO,
        material: 0,
        prim: PrimRef::Plane(0),
    }
}

/// The mean sampled weight estimates the directional albedo; it must match the albedo
/// obtained by integrating f cos with uniform hemisphere samples. Each sample's pdf must be
/// the one `eval_bsdf` gives its direction.
pub fn albedo_two_ways(m: &Material, wo: Vec3) -> (f32, f32) {
    let sh = Shading::new(&flat_hit(), wo, m);
    let mut r = Pcg32::new(11, 3);
    let n = 400_000;
    let (mut a, mut b) = (0.0f64, 0.0f64);
    for _ in 0..n {
        if let Some(s) = m.sample_bsdf(&sh, wo, r.next_f32(), r.next_2d()) {
            a += s.weight.x as f64;
            let (_, pdf) = m.eval_bsdf(&sh, wo, s.wi);
            assert!((s.pdf - pdf).abs() <= 1e-3 * pdf.max(1.0), "{} vs {}", s.pdf, pdf);
        }
        let u = r.next_2d();
        let z = u.x;
        let rr = (1.0 - z * z).sqrt();
        let phi = 2.0 * std::f32::consts::PI * u.y;
        let wi = Vec3::new(rr * phi.cos(), z, rr * phi.sin());
        let (f, _) = m.eval_bsdf(&sh, wo, wi);
        b += (f.x * z * 2.0 * std::f32::consts::PI) as f64;
    }
    ((a / n as f64) as f32, (b / n as f64) as f32)
}

/// Bins of the sphere around the flat hit's normal: `Z` rows of equal height in cos theta
/// (so of equal solid angle) by `P` columns in phi.
const Z: usize = 32;
const P: usize = 64;

fn frame() -> Frame {
    Frame::from_normal(Vec3::Y)
}

/// The direction at (z, phi) about the normal.
fn direction(z: f64, phi: f64) -> Vec3 {
    let r = (1.0 - z * z).max(0.0).sqrt();
    frame().to_world(Vec3::new((r * phi.cos()) as f32, (r * phi.sin()) as f32, z as f32))
}

fn bin_of(w: Vec3) -> usize {
    let l = frame().to_local(w);
    let zi = (((f64::from(l.z) + 1.0) * 0.5 * Z as f64) as usize).min(Z - 1);
    let phi = f64::from(l.y).atan2(f64::from(l.x)).rem_euclid(2.0 * PI);
    let pi = ((phi / (2.0 * PI) * P as f64) as usize).min(P - 1);
    zi * P + pi
}

/// The integral of `f` over every bin, by the midpoint rule on `k` x `k` points in each
/// (theta, phi) cell (8k in theta at the poles), weighted by sin theta: rows are equal in
/// cos theta, but points equal in theta resolve a sharp lobe at the pole.
fn integrate_bins(f: &dyn Fn(Vec3) -> f64, k: usize) -> Vec<f64> {
    let dp = 2.0 * PI / (P * k) as f64;
    let mut out = vec![0.0; Z * P];
    for row in 0..Z {
        let z0 = -1.0 + 2.0 * row as f64 / Z as f64;
        let z1 = -1.0 + 2.0 * (row + 1) as f64 / Z as f64;
        let (t0, t1) = (z1.clamp(-1.0, 1.0).acos(), z0.clamp(-1.0, 1.0).acos());
        // The rows at the poles hold the sharpest lobes (refraction narrows them further).
        let kt = if row == 0 || row == Z - 1 { 8 * k } else { k };
        let dt = (t1 - t0) / kt as f64;
        for a in 0..kt {
            let theta = t0 + (a as f64 + 0.5) * dt;
            for b in 0..P * k {
                let phi = (b as f64 + 0.5) * dp;
                out[row * P + b / k] += f(direction(theta.cos(), phi)) * theta.sin() * dt * dp;
            }
        }
    }
    out
}

/// Pearson's chi-square of the non-delta samples of `m` from `wo` against the integrals of
/// its pdf, bins expected to hold fewer than 5 pooled; also checks that each sample's pdf
/// and weight are those `eval_bsdf` gives its direction, and that the delta samples come as
/// often as `delta_probability` says. Returns (statistic, degrees of freedom).
pub fn chi_square(m: &Material, wo: Vec3, n: usize) -> (f64, usize) {
    let sh = Shading::new(&flat_hit(), wo, m);
    let mut rng = Pcg32::new(7, 21);
    let mut observed = vec![0.0f64; Z * P];
    let mut delta = 0usize;
    for _ in 0..n {
        let Some(s) = m.sample_bsdf(&sh, wo, rng.next_f32(), rng.next_2d()) else {
            continue;
        };
        assert!(s.wi.is_finite() && s.weight.is_finite() && s.pdf > 0.0, "{s:?}");
        if s.is_delta {
            delta += 1;
            continue;
        }
        let (f, pdf) = m.eval_bsdf(&sh, wo, s.wi);
        assert!((s.pdf - pdf).abs() <= 2e-3 * pdf.max(1e-2), "pdf {} vs eval {}", s.pdf, pdf);
        let w = f * (s.wi.dot(sh.n).abs() / pdf);
        assert!((s.weight - w).abs().max_element() <= 2e-3 * w.max_element().max(1.0));
        observed[bin_of(s.wi)] += 1.0;
    }
    let p_delta = m.delta_probability(&sh, wo) as f64;
    let share = delta as f64 / n as f64;
    assert!((share - p_delta).abs() < 0.01, "delta share {share} vs {p_delta}");
    let expected = integrate_bins(&|w| f64::from(m.eval_bsdf(&sh, wo, w).1), 16);
    let expected: Vec<f64> = expected.iter().map(|e| e * n as f64).collect();
    pearson(&observed, &expected)
}

/// Pearson's chi-square of counts against their expectations, bins expected to hold fewer
/// than 5 pooled into one. Returns (statistic, degrees of freedom).
pub fn pearson(observed: &[f64], expected: &[f64]) -> (f64, usize) {
    let (mut chi2, mut dof, mut pooled_o, mut pooled_e) = (0.0, 0usize, 0.0, 0.0);
    for (&o, &e) in observed.iter().zip(expected) {
        if e < 5.0 {
            pooled_o += o;
            pooled_e += e;
        } else {
            chi2 += (o - e) * (o - e) / e;
            dof += 1;
        }
    }
    if pooled_e >= 5.0 {
        chi2 += (pooled_o - pooled_e) * (pooled_o - pooled_e) / pooled_e;
        dof += 1;
    } else {
        assert!(pooled_o < 20.0, "{pooled_o} samples where the pdf expects {pooled_e}");
    }
    (chi2, dof.max(2) - 1)
}

/// The chi-square's 1 - 1e-5 quantile for `dof` degrees of freedom (Wilson-Hilferty).
pub fn chi_square_bound(dof: usize) -> f64 {
    let k = dof as f64;
    k * (1.0 - 2.0 / (9.0 * k) + 4.265 * (2.0 / (9.0 * k)).sqrt()).powi(3)
}

/// The directional albedo of `m` from `wo` in flux (importance), two ways: the mean sampled
/// weight (refraction's radiance compression undone), and the integral of the adjoint BSDF
/// times the cosine over the sphere plus the delta branches' weights.
pub fn albedo_in_flux(m: &Material, wo: Vec3) -> (f64, f64) {
    let sh = Shading::new(&flat_hit(), wo, m);
    let mut rng = Pcg32::new(13, 5);
    let n = 200_000;
    let mut sampled = 0.0f64;
    for _ in 0..n {
        if let Some(s) = m.sample_bsdf(&sh, wo, rng.next_f32(), rng.next_2d()) {
            let eta2 = if s.transmitted { s.eta * s.eta } else { 1.0 };
            sampled += f64::from(s.weight.x * eta2);
        }
    }
    let cos = |w: Vec3| f64::from(w.dot(sh.n).abs());
    let f = |w: Vec3| f64::from(m.eval_adjoint(&sh, wo, w).0.x) * cos(w);
    let delta: f64 = m.branches(&sh, wo).iter().map(|b| f64::from(b.weight.x)).sum();
    let integral: f64 = integrate_bins(&f, 16).iter().sum::<f64>() + delta;
    (sampled / n as f64, integral)
}

/// A direction at polar angle `theta` from the flat hit's normal, in the xy plane.
pub fn at_angle(theta: f32) -> Vec3 {
    Vec3::new(theta.sin(), theta.cos(), 0.0)
}

/// The models under test: the new microfacet ones at several roughnesses, and the older
/// non-delta ones.
fn models() -> Vec<(String, Material)> {
    let (_, eta, k) = METALS[0];
    let mut out = vec![];
    for alpha in [0.1f32, 0.3, 0.7, 1.0] {
        let ggx = Ggx::new(alpha);
        out.push((
            format!("gold {alpha}"),
            Material::Conductor(Conductor {
                eta: Vec3::from(eta),
                k: Vec3::from(k),
                tint: Vec3::ONE,
                roughness: Some(ggx),
            }),
        ));
        out.push((
            format!("rough glass {alpha}"),
            Material::Dielectric(Dielectric {
                ior: 1.5,
                tint: Vec3::ONE,
                roughness: Some(RoughInterface { ior: 1.5, ggx }),
            }),
        ));
        let base = ColorSource::Constant(Vec3::splat(0.8));
        out.push((
            format!("rough plastic {alpha}"),
            Material::Plastic(Plastic::new(base, 1.5, Some(ggx))),
        ));
    }
    let base = ColorSource::Constant(Vec3::splat(0.8));
    out.push(("smooth plastic".into(), Material::Plastic(Plastic::new(base, 1.5, None))));
    out
}

/// Sampling follows the pdf for every model, roughness and angle, grazing included, from
/// outside and (for glass) from inside.
#[test]
fn every_model_samples_its_pdf() {
    for (name, m) in models() {
        let glass = matches!(m, Material::Dielectric(_));
        for theta in [0.0f32, 0.7, 1.3, 1.55] {
            for side in if glass { vec![1.0f32, -1.0] } else { vec![1.0] } {
                let wo = at_angle(theta) * side;
                let (chi2, dof) = chi_square(&m, wo, 100_000);
                let bound = chi_square_bound(dof);
                assert!(
                    chi2 < bound,
                    "{name}, theta {theta}, side {side}: chi2 {chi2} > {bound} ({dof} dof)"
                );
            }
        }
    }
}

/// Reflection is reciprocal, f(wo, wi) = f(wi, wo); through glass the radiance BSDF is the
/// importance one with the directions exchanged.
#[test]
fn every_model_is_reciprocal() {
    let mut rng = Pcg32::new(17, 1);
    for (name, m) in models() {
        let mut nonzero = 0;
        for _ in 0..400 {
            let (u, v) = (rng.next_2d(), rng.next_2d());
            let wo = direction(f64::from(u.x), f64::from(u.y) * 2.0 * PI);
            let wi = direction(f64::from(v.x) * 2.0 - 1.0, f64::from(v.y) * 2.0 * PI);
            let sh = Shading::new(&flat_hit(), wo, &m);
            let forward = m.eval_bsdf(&sh, wo, wi).0;
            let back = m.eval_adjoint(&sh, wi, wo).0;
            let tol = 1e-3 * forward.max_element().max(back.max_element()).max(1e-2);
            assert!((forward - back).abs().max_element() <= tol, "{name}: {forward} vs {back}");
            nonzero += usize::from(forward.max_element() > 0.0);
        }
        assert!(nonzero > 50, "{name}: only {nonzero} pairs were not zero");
    }
}

/// A white furnace: the sampled albedo is at most 1 (rough surfaces lose what single
/// scattering cannot return) and equals the integral of the BSDF.
#[test]
fn every_model_conserves_energy_and_its_samples_integrate_it() {
    for (name, m) in models() {
        for theta in [0.0f32, 0.9, 1.45] {
            let (sampled, integral) = albedo_in_flux(&m, at_angle(theta));
            assert!(sampled <= 1.0 + 5e-3, "{name}, theta {theta}: albedo {sampled}");
            assert!(
                (sampled - integral).abs() < 0.01 * integral + 2e-3,
                "{name}, theta {theta}: sampled {sampled} vs integrated {integral}"
            );
        }
    }
}
