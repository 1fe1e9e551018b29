//! Quadric roots against exact rational arithmetic. For each case the ray (f32, as the
//! renderer has it) and the quadric (f64 coefficients, a translation and a power-of-two
//! scale, all exact as rationals) give the ray's quadratic exactly; the root caustic
//! returns (t + its low part) is put into it exactly. Bounds stated and checked:
//! - backward error: |q(t)| <= 256 (eps K(t) + 2^-47 |t q'(t)|), with
//!   K(t) = Ka t^2 + Kb |t| + Kc and Ka, Kb, Kc the sums of the magnitudes of the terms of
//!   the coefficients a, b, c in object space (eps = 2^-53): the root is within 2^-47
//!   relative (it is held as two f32s) of the exact root of a quadratic whose coefficients
//!   moved by at most 256 eps of their terms' magnitudes;
//! - forward error, for rays that are not near-tangent: the hit point is within its own
//!   error bound `p_err` of the exact one, so the offset spawn points stay valid;
//! - a miss is only allowed where the exact discriminant is within 256 eps of zero.
//!
//! Cases: near-tangent rays (1 - 1e-1 .. 1 - 1e-7 of the radius), rays along and nearly
//! along the axis of a cylinder, rays along the generator of a cone (the linear case),
//! huge and tiny coefficients (1e-200 .. 1e200), translations up to 1e6 and scales from
//! 2^-12 to 2^12.

use caustic::core::geometry::Quadric;
use caustic::core::geometry::quadric::QuadricCoefficients;
use caustic::core::math::sampling::uniform_sphere;
use caustic::core::math::{Pcg32, Ray};
use glam::{DAffine3, DVec3, Vec3};
use num_bigint::BigInt;
use num_rational::BigRational;
use num_traits::{Signed, ToPrimitive, Zero};

const EPS: f64 = f64::EPSILON / 2.0;
const BACKWARD: f64 = 256.0;
/// Relative precision of a root held as an f32 plus an f32 low part.
const T_BITS: f64 = 1.0 / (1u64 << 47) as f64;

fn exact(x: f64) -> BigRational {
    BigRational::from_float(x).unwrap_or_else(|| panic!("not finite: {x}"))
}

/// The quadric's object-space 4x4 matrix as exact rationals (row-major, symmetric).
fn matrix(c: &QuadricCoefficients) -> [[BigRational; 4]; 4] {
    let [a, b, cc, d, e, f, g, h, i, j] = c.as_array().map(exact);
    [
        [a.clone(), b.clone(), cc.clone(), d.clone()],
        [b, e.clone(), f.clone(), g.clone()],
        [cc, f, h.clone(), i.clone()],
        [d, g, i, j],
    ]
}

/// x^T Q x, exactly, and the sum of the magnitudes of its terms (as f64).
fn form(q: &[[BigRational; 4]; 4], x: &[BigRational; 4]) -> (BigRational, f64) {
    let mut sum = BigRational::zero();
    let mut magnitude = 0.0;
    for (i, row) in q.iter().enumerate() {
        for (j, qij) in row.iter().enumerate() {
            let term = qij * &x[i] * &x[j];
            magnitude += term.abs().to_f64().unwrap_or(f64::INFINITY);
            sum += term;
        }
    }
    (sum, magnitude)
}

struct Case {
    name: String,
    coefficients: QuadricCoefficients,
    translate: DVec3,
    scale: f64,
    rays: Vec<Ray>,
    /// Rays of this case that pass close to tangency (forward error not bounded).
    near_tangent: Vec<bool>,
}

impl Case {
    /// Rays at the quadric where its coefficients put it (no translation, scale 1).
    fn untransformed(
        name: impl Into<String>,
        coefficients: QuadricCoefficients,
        rays: Vec<Ray>,
        near_tangent: Vec<bool>,
    ) -> Case {
        Case {
            name: name.into(),
            coefficients,
            translate: DVec3::ZERO,
            scale: 1.0,
            rays,
            near_tangent,
        }
    }
}

#[derive(Default)]
struct Tally {
    rays: usize,
    hits: usize,
    worst_backward: f64,
    worst_forward: f64,
}

fn check(case: &Case, tally: &mut Tally) {
    let to_world =
        DAffine3::from_translation(case.translate) * DAffine3::from_scale(DVec3::splat(case.scale));
    let quadric = Quadric::new(&case.coefficients, to_world, None, 0);
    let q = matrix(&case.coefficients);
    let (t_exact, s_exact) =
        ([case.translate.x, case.translate.y, case.translate.z].map(exact), exact(case.scale));
    for (ray, &tangent) in case.rays.iter().zip(&case.near_tangent) {
        tally.rays += 1;
        let o = [ray.o.x, ray.o.y, ray.o.z].map(|v| exact(v as f64));
        let d = [ray.d.x, ray.d.y, ray.d.z].map(|v| exact(v as f64));
        // Object-space origin and direction, exactly.
        let yo: [BigRational; 3] = std::array::from_fn(|k| (&o[k] - &t_exact[k]) / &s_exact);
        let yd: [BigRational; 3] = std::array::from_fn(|k| &d[k] / &s_exact);
        let at = |t: &BigRational| -> [BigRational; 4] {
            [
                &yo[0] + &yd[0] * t,
                &yo[1] + &yd[1] * t,
                &yo[2] + &yd[2] * t,
                BigRational::from_integer(BigInt::from(1)),
            ]
        };
        // The ray's quadratic a t^2 + b t + c exactly, with the sums of the magnitudes of
        // the terms of each coefficient (what rounding in computing them is relative to).
        let (c, kc) = form(&q, &at(&BigRational::zero()));
        let mut dh: Vec<BigRational> = yd.to_vec();
        dh.push(BigRational::zero());
        let dh: [BigRational; 4] = dh.try_into().unwrap();
        let (a, ka) = form(&q, &dh);
        let mut b = BigRational::zero();
        let mut kb = 0.0;
        let oh = at(&BigRational::zero());
        for (i, row) in q.iter().enumerate() {
            for (j, qij) in row.iter().enumerate() {
                let term = qij * &dh[i] * &oh[j] * BigRational::from_integer(2.into());
                kb += term.abs().to_f64().unwrap();
                b += term;
            }
        }
        match quadric.intersect(ray, f32::INFINITY) {
            Some(h) => {
                tally.hits += 1;
                let t = exact(h.t as f64) + exact(h.b1 as f64);
                let (value, _) = form(&q, &at(&t));
                let tf = t.to_f64().unwrap().abs();
                let magnitude = ka * tf * tf + kb * tf + kc;
                // q'(t), exactly (a quadratic's difference quotient is q'(t) + a dt).
                let dt = BigRational::from_float(1e-30).unwrap();
                let (v2, _) = form(&q, &at(&(&t + &dt)));
                let slope = ((v2 - &value) / &dt).to_f64().unwrap();
                // The root is returned as two f32s (t and its low part): 47 bits at least.
                let representation = slope.abs() * t.to_f64().unwrap().abs() * T_BITS;
                let backward = value.abs().to_f64().unwrap()
                    / (EPS * magnitude + representation).max(f64::MIN_POSITIVE);
                tally.worst_backward = tally.worst_backward.max(backward);
                assert!(
                    backward <= BACKWARD,
                    "{}: ray {ray:?}: |q(t)| = {backward:.1} eps K (bound {BACKWARD})",
                    case.name
                );
                if !tangent {
                    // Forward error: one Newton step from t gives the exact root to first
                    // order; compare the distance with the hit point's error bound.
                    let step = value.to_f64().unwrap() / slope;
                    let p = ray.o + ray.d * h.t;
                    let p_err = (3.0 * f32::EPSILON * 0.5 / (1.0 - 3.0 * f32::EPSILON * 0.5))
                        * p.abs().max_element();
                    let forward =
                        step.abs() * ray.d.length() as f64 / (p_err as f64).max(f64::MIN_POSITIVE);
                    tally.worst_forward = tally.worst_forward.max(forward);
                    assert!(
                        forward <= 1.0,
                        "{}: ray {ray:?}: root off by {:.3e} = {forward:.2} of p_err",
                        case.name,
                        step
                    );
                }
            }
            None => {
                // A miss must be justified: no real root ahead, or a discriminant within
                // the backward bound of zero.
                let disc = &b * &b - BigRational::from_integer(4.into()) * &a * &c;
                let k_disc = kb * kb + 4.0 * ka * kc;
                if disc.is_negative() || disc.to_f64().unwrap() <= BACKWARD * EPS * k_disc {
                    continue;
                }
                // Real roots: both must be behind the origin (or the linear case's one).
                let (af, bf, cf) = (a.to_f64().unwrap(), b.to_f64().unwrap(), c.to_f64().unwrap());
                let sq = disc.to_f64().unwrap().sqrt();
                let far = if af.abs() > 0.0 {
                    ((-bf + sq) / (2.0 * af)).max((-bf - sq) / (2.0 * af))
                } else {
                    -cf / bf
                };
                assert!(
                    far <= 0.0,
                    "{}: ray {ray:?} missed, but the exact quadratic has a root at t = {far}",
                    case.name
                );
            }
        }
    }
}

/// Rays from around the shape's centre (object space scaled and translated) at targets
/// within `aim` of it: `grazing` of them pass at 1 - 10^-k of the unit radius.
fn rays_around(rng: &mut Pcg32, centre: DVec3, scale: f64, n: usize) -> (Vec<Ray>, Vec<bool>) {
    let (mut rays, mut tangent) = (Vec::new(), Vec::new());
    let c = centre.as_vec3();
    let s = scale as f32;
    for i in 0..n {
        // Far enough that f32 can place the origin apart from the centre.
        let from = c + uniform_sphere(rng.next_2d()) * (4.0 * s).max(1e-5 * c.length());
        let to_centre = (c - from).normalize();
        // A direction whose closest approach to the centre is `miss` (unit radius = s).
        let miss = if i % 4 == 0 {
            1.0 - 10f32.powi(-(((i / 4) % 7 + 1) as i32))
        } else {
            rng.next_f32() * 0.9
        };
        let side = {
            let w = uniform_sphere(rng.next_2d());
            (w - to_centre * w.dot(to_centre)).normalize()
        };
        let aim = c + side * (miss * s);
        let d = (aim - from).normalize();
        rays.push(Ray::new(from, d));
        tangent.push(miss > 0.95);
    }
    (rays, tangent)
}

fn scaled(c: QuadricCoefficients, k: f64) -> QuadricCoefficients {
    QuadricCoefficients::from_array(c.as_array().map(|x| x * k))
}

#[test]
fn quadric_roots_agree_with_exact_arithmetic() {
    let mut rng = Pcg32::new(3, 9);
    let mut cases = Vec::new();
    for &offset in &[0.0, 1e3, 1e5, 1e6] {
        for &scale in &[2f64.powi(-12), 1.0, 2f64.powi(12)] {
            let translate = DVec3::new(offset, -0.6 * offset, 0.3 * offset);
            let (rays, near_tangent) = rays_around(&mut rng, translate, scale, 400);
            cases.push(Case {
                name: format!("sphere at {offset:e} scale {scale}"),
                coefficients: QuadricCoefficients::unit_sphere(),
                translate,
                scale,
                rays,
                near_tangent,
            });
        }
    }
    for &k in &[1e-200, 1e-30, 1e30, 1e200] {
        let (rays, near_tangent) = rays_around(&mut rng, DVec3::ZERO, 1.0, 400);
        cases.push(Case::untransformed(
            format!("sphere with coefficients times {k:e}"),
            scaled(QuadricCoefficients::unit_sphere(), k),
            rays,
            near_tangent,
        ));
    }
    // A cylinder x^2 + y^2 = 1: rays exactly along its axis (a = 0, b = 0: no root) and
    // tilted by 1e-3 .. 1e-7 (a tiny, the far root huge).
    let cylinder = QuadricCoefficients { a: 1.0, e: 1.0, j: -1.0, ..Default::default() };
    let mut rays = Vec::new();
    for i in 0..200 {
        let x = rng.next_f32() * 1.8 - 0.9;
        let tilt = if i % 2 == 0 { 0.0 } else { 10f32.powi(-(3 + (i / 2) % 5)) };
        rays.push(Ray::new(Vec3::new(x, 0.1, -5.0), Vec3::new(tilt, 0.0, 1.0).normalize()));
    }
    let n = rays.len();
    cases.push(Case::untransformed("cylinder, rays along the axis", cylinder, rays, vec![true; n]));
    // A cone x^2 + y^2 = z^2: rays parallel to a generator (the linear case).
    let cone = QuadricCoefficients { a: 1.0, e: 1.0, h: -1.0, ..Default::default() };
    let mut rays = Vec::new();
    for _ in 0..200 {
        let o = Vec3::new(rng.next_f32() * 4.0 - 2.0, rng.next_f32() * 4.0 - 2.0, -3.0);
        rays.push(Ray::new(o, Vec3::new(1.0, 0.0, 1.0).normalize()));
    }
    let n = rays.len();
    cases.push(Case::untransformed("cone, rays along a generator", cone, rays, vec![true; n]));
    let mut tally = Tally::default();
    for case in &cases {
        check(case, &mut tally);
    }
    println!(
        "{} rays, {} hits; worst backward error {:.1} eps K (bound {BACKWARD}); worst forward error {:.3} of p_err (bound 1)",
        tally.rays, tally.hits, tally.worst_backward, tally.worst_forward
    );
    assert!(tally.hits > tally.rays / 2, "too few hits to judge: {}", tally.hits);
}

/// The all-zero quadric is refused at load with the key named.
#[test]
fn the_all_zero_quadric_is_refused() {
    let src = "[camera]\nposition = [0.0, 0.0, 3.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 40.0\n\
               [materials.m]\nkind = \"diffuse\"\n\
               [[objects]]\nkind = \"quadric\"\ncoefficients = { a = 0.0 }\nmaterial = \"m\"\n";
    let err = caustic::core::scene::parse_scene(src, None).unwrap_err().to_string();
    assert!(err.contains("coefficients"), "{err}");
}
