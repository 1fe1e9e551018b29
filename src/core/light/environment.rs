//! An environment light's model: radiance arriving from every direction that escapes the
//! scene, from an equirectangular image (or one constant texel) oriented as Mitsuba 3's
//! `envmap` (`math/equirect.rs`) and turned by a rotation, scaled by an intensity. Its
//! directions are importance-sampled by a piecewise-constant density over the image's
//! texels (`math/piecewise.rs`), each weighted by its luminance and its row's sin(theta), as
//! pbrt-v4's `ImageInfiniteLight`. The radiance is read bilinearly as Mitsuba 3.9 reads it:
//! across, texel x is centred at u = (x + 0.5) / width, wrapping around; down, row y lies at
//! v = y / (height - 1), the top row at the north pole and the bottom row at the south (a
//! texel-centred read instead moves a sun half a row, which on a 64-row sky moved a floor's
//! mean by 1.5%). A texel's weight is the brightest luminance of the texels its reads blend
//! with: wherever the radiance is not zero the density is not.
//! Photons and light sub-paths from it leave a disc across the scene's bounding sphere,
//! facing a direction drawn by the same density (`scene_sphere.rs`).

use super::LightSample;
use super::model::{EmissionPoint, LightModel};
use super::scene_sphere::SceneSphere;
use crate::core::color::luminance;
use crate::core::geometry::Aabb;
use crate::core::math::equirect::{direction_of, solid_angle_pdf, uv_of};
use crate::core::math::piecewise::Piecewise2D;
use glam::{Mat3, Vec2, Vec3};

/// The rows of a constant environment's image.
const CONSTANT_ROWS: usize = 64;

#[derive(Clone, Debug)]
pub struct EnvironmentMap {
    width: usize,
    height: usize,
    /// Radiance, the intensity applied, row 0 the top (+y).
    texels: Vec<Vec3>,
    /// World directions into the map's frame, and back.
    to_map: Mat3,
    to_world: Mat3,
    distribution: Piecewise2D,
    /// The radiance integrated over the sphere, per channel (W/m^2 through a surface facing
    /// every way at once): its luminance with the disc's area is the light's power.
    integral: Vec3,
    bounds: SceneSphere,
}

/// A direction drawn towards the environment: where it leads, the radiance arriving along
/// it and its solid-angle density.
#[derive(Clone, Copy, Debug)]
pub struct EnvironmentSample {
    pub wi: Vec3,
    pub radiance: Vec3,
    pub pdf: f32,
}

impl EnvironmentMap {
    /// The map of a `width` x `height` image of linear radiance (row-major, top row first),
    /// scaled by `intensity` and turned by `rotation` (map to world, a rotation). An empty
    /// image, a negative or non-finite texel (named) or intensity is refused.
    pub fn new(
        width: usize,
        height: usize,
        texels: Vec<Vec3>,
        intensity: f32,
        rotation: Mat3,
    ) -> Result<EnvironmentMap, String> {
        if !(intensity.is_finite() && intensity >= 0.0) {
            return Err(format!(
                "an environment's intensity must be finite and not negative, not {intensity}"
            ));
        }
        if width == 0 || height == 0 {
            return Err(format!("an environment image of {width} x {height} texels is empty"));
        }
        if texels.len() != width * height {
            return Err(format!(
                "an environment image of {width} x {height} texels holds {} texels",
                texels.len()
            ));
        }
        if let Some(i) = texels.iter().position(|t| !t.is_finite() || t.min_element() < 0.0) {
            return Err(format!(
                "texel ({}, {}) of the environment image is {} (radiance must be finite and \
                 not negative)",
                i % width,
                i / width,
                texels[i]
            ));
        }
        let texels: Vec<Vec3> = texels.into_iter().map(|t| t * intensity).collect();
        if let Some(i) = texels.iter().position(|t| !t.is_finite()) {
            return Err(format!(
                "texel ({}, {}) of the environment image times the intensity {intensity} is \
                 not finite",
                i % width,
                i / width
            ));
        }
        let weights = sampling_weights(&texels, width, height);
        Ok(EnvironmentMap {
            integral: sphere_integral(&texels, width, height),
            width,
            height,
            texels,
            to_map: rotation.inverse(),
            to_world: rotation,
            distribution: Piecewise2D::new(&weights, width, height),
            bounds: SceneSphere::default(),
        })
    }

    /// The same sky sampled uniformly over the sphere (each row weighted by sin(theta)
    /// alone): what importance sampling is measured against.
    pub fn sampled_uniformly(mut self) -> EnvironmentMap {
        let weights: Vec<f32> = (0..self.height)
            .flat_map(|y| {
                let theta = (y as f32 + 0.5) / self.height as f32 * std::f32::consts::PI;
                std::iter::repeat_n(theta.sin(), self.width)
            })
            .collect();
        self.distribution = Piecewise2D::new(&weights, self.width, self.height);
        self
    }

    /// The luminance of the radiance integrated over the sphere of directions.
    pub fn luminance_integral(&self) -> f32 {
        luminance(self.integral)
    }

    /// The mean radiance over the sphere of directions, per channel.
    pub fn mean_radiance(&self) -> Vec3 {
        self.integral / (4.0 * std::f32::consts::PI)
    }

    /// A constant radiance from every direction: one column of `CONSTANT_ROWS` equal texels,
    /// so that the rows' sin(theta) weights draw directions nearly uniformly over the sphere
    /// (one texel would draw them uniformly in theta, crowded at the poles).
    pub fn constant(radiance: Vec3) -> Result<EnvironmentMap, String> {
        let texels = vec![radiance; CONSTANT_ROWS];
        EnvironmentMap::new(1, CONSTANT_ROWS, texels, 1.0, Mat3::IDENTITY)
    }

    /// The radiance arriving along the unit direction `d` (from the environment towards
    /// the scene's point: `d` points away from it, at the sky).
    pub fn radiance(&self, d: Vec3) -> Vec3 {
        self.lookup(uv_of(self.to_map * d))
    }

    /// A direction towards the environment for `u` in [0, 1)^2, by the texels' density.
    pub fn sample_direction(&self, u: Vec2) -> Option<EnvironmentSample> {
        let (uv, pdf_uv) = self.distribution.sample(u);
        let (local, sin_theta) = direction_of(uv);
        let pdf = solid_angle_pdf(pdf_uv, sin_theta);
        (pdf > 0.0).then(|| EnvironmentSample {
            wi: self.to_world * local,
            radiance: self.lookup(uv),
            pdf,
        })
    }

    /// The solid-angle density with which `sample_direction` draws the unit direction `d`.
    pub fn direction_pdf(&self, d: Vec3) -> f32 {
        let local = self.to_map * d;
        let sin_theta = (1.0 - local.y * local.y).max(0.0).sqrt();
        solid_angle_pdf(self.distribution.pdf(uv_of(local)), sin_theta)
    }

    /// The bilinear read at `uv` (v down from the top row): texels centred across and
    /// wrapping, rows from pole to pole down.
    fn lookup(&self, uv: Vec2) -> Vec3 {
        let (w, h) = (self.width as i64, self.height as i64);
        let x = uv.x * w as f32 - 0.5;
        let y = (uv.y * (h - 1) as f32).clamp(0.0, (h - 1) as f32);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let texel =
            |x: i64, y: i64| self.texels[(y.clamp(0, h - 1) * w + x.rem_euclid(w)) as usize];
        let top = texel(x0, y0).lerp(texel(x0 + 1, y0), fx);
        let bottom = texel(x0, y0 + 1).lerp(texel(x0 + 1, y0 + 1), fx);
        top.lerp(bottom, fy)
    }
}

impl LightModel for EnvironmentMap {
    fn power(&self) -> f32 {
        self.luminance_integral() * self.bounds.disc_area()
    }

    fn is_finite(&self) -> bool {
        false
    }

    fn cover(&mut self, bounds: Aabb) {
        self.bounds = self.bounds.around(bounds);
    }

    /// A direction by the texels' density; the shadow ray's target lies beyond the scene.
    fn sample(&self, p: Vec3, u: Vec2) -> Option<LightSample> {
        let s = self.sample_direction(u)?;
        Some(LightSample {
            wi: s.wi,
            point: self.bounds.beyond(p, s.wi),
            radiance: s.radiance,
            pdf: s.pdf,
            is_delta: false,
            light: 0,
        })
    }

    fn arriving(&self, d: Vec3) -> Vec3 {
        self.radiance(d)
    }

    /// The density of the direction from `p` to `point` (`n` is not read).
    fn pdf(&self, p: Vec3, point: Vec3, _n: Vec3) -> f32 {
        self.direction_pdf((point - p).normalize_or_zero())
    }

    /// A direction towards the sky by the texels' density, then a point of the disc whose
    /// light travels back along it.
    fn emission_point(&self, draw: &mut dyn FnMut() -> Vec2) -> EmissionPoint {
        let towards = self.sample_direction(draw()).map_or(Vec3::Y, |s| s.wi);
        let x = self.bounds.point_on_disc(-towards, draw());
        EmissionPoint::distant(x, -towards, self.bounds.disc_area())
    }

    fn emission_direction(&self, e: &EmissionPoint, _u: Vec2) -> (Vec3, f32) {
        (e.w, 1.0)
    }

    /// The radiance from where the photon comes over the joint density of its direction
    /// and its point of the disc.
    fn photon_flux(&self, e: &EmissionPoint) -> Vec3 {
        let pdf = self.direction_pdf(-e.w);
        if pdf > 0.0 { self.radiance(-e.w) * (e.inv_pdf_area / pdf) } else { Vec3::ZERO }
    }

    fn aimable(&self) -> bool {
        false
    }

    fn aimed_flux(&self, _n: Vec3, _w: Vec3, _inv_pdf_area: f32, _pdf: f32) -> Option<Vec3> {
        None
    }

    fn vcm_emission(&self, e: &EmissionPoint, _cos: f32, choice: f32) -> (Vec3, f32) {
        (self.radiance(-e.w), choice * self.direction_pdf(-e.w) / e.inv_pdf_area)
    }

    fn emission_pdf(&self, choice: f32, _cos: f32, wi: Vec3) -> f32 {
        choice * self.direction_pdf(wi) / self.bounds.disc_area()
    }

    fn vcm_illumination(&self, ls: &LightSample, _d2: f32) -> (Vec3, f32, f32) {
        (ls.radiance, ls.pdf, 1.0)
    }
}

/// The bilinear read integrated over the sphere, per channel: each texel's tent integrates
/// to 1 / width across; down, each row's tent (around v = y / (height - 1)) against the
/// solid angle 2 pi^2 sin(pi v) dv, by a midpoint rule.
fn sphere_integral(texels: &[Vec3], width: usize, height: usize) -> Vec3 {
    const STEPS: usize = 64;
    let row_weight = |y: usize| -> f64 {
        if height == 1 {
            return 4.0 * std::f64::consts::PI;
        }
        let spacing = 1.0 / (height - 1) as f64;
        let centre = y as f64 * spacing;
        (0..2 * STEPS)
            .map(|k| {
                let v = centre + ((k as f64 + 0.5) / STEPS as f64 - 1.0) * spacing;
                let tent = 1.0 - ((v - centre) / spacing).abs();
                let inside = (0.0..=1.0).contains(&v);
                if inside { tent * (std::f64::consts::PI * v).sin() } else { 0.0 }
            })
            .sum::<f64>()
            * (spacing / STEPS as f64)
            * 2.0
            * std::f64::consts::PI
            * std::f64::consts::PI
    };
    let total: glam::DVec3 = (0..height)
        .map(|y| {
            let row: glam::DVec3 =
                texels[y * width..(y + 1) * width].iter().map(|t| t.as_dvec3()).sum();
            row * (row_weight(y) / width as f64)
        })
        .sum();
    total.as_vec3()
}

/// Each texel's sampling weight: the brightest luminance among it and its eight neighbours
/// (the texels a bilinear read inside it blends), times its row's sin(theta).
fn sampling_weights(texels: &[Vec3], width: usize, height: usize) -> Vec<f32> {
    let (w, h) = (width as i64, height as i64);
    let lum: Vec<f32> = texels.iter().map(|&t| luminance(t).max(0.0)).collect();
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .map(|(x, y)| {
            let brightest = (-1..=1)
                .flat_map(|dy| (-1..=1).map(move |dx| (dx, dy)))
                .map(|(dx, dy)| {
                    lum[((y + dy).clamp(0, h - 1) * w + (x + dx).rem_euclid(w)) as usize]
                })
                .fold(0.0f32, f32::max);
            let theta = (y as f32 + 0.5) / h as f32 * std::f32::consts::PI;
            brightest * theta.sin()
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;
    use crate::core::math::sampling::uniform_sphere;
    use std::f32::consts::PI;

    /// The read is Mitsuba 3.9's: these values are what its `envmap` plugin's `eval` gave
    /// for an 8 x 4 image whose texel (x, y) holds (x + 1, 10 (y + 1), 1), at the same
    /// directions (texels centred across, wrapping; rows from pole to pole down).
    #[test]
    fn the_bilinear_read_is_mitsubas() {
        let texels = (0..4)
            .flat_map(|y| {
                (0..8).map(move |x| Vec3::new(x as f32 + 1.0, 10.0 * (y as f32 + 1.0), 1.0))
            })
            .collect();
        let env = EnvironmentMap::new(8, 4, texels, 1.0, Mat3::IDENTITY).unwrap();
        let at = |u: f32, v: f32| env.radiance(direction_of(Vec2::new(u, v)).0);
        for (u, v, want) in [
            (0.0, 0.5, Vec3::new(4.5, 25.0, 1.0)),
            (0.5 / 8.0, 0.5, Vec3::new(1.0, 25.0, 1.0)),
            (1.0 / 8.0, 0.5, Vec3::new(1.5, 25.0, 1.0)),
            (1.5 / 8.0, 0.125, Vec3::new(2.0, 13.75, 1.0)),
            (1.5 / 8.0, 1.0 / 3.0, Vec3::new(2.0, 20.0, 1.0)),
            (1.5 / 8.0, 0.875, Vec3::new(2.0, 36.25, 1.0)),
        ] {
            let got = at(u, v);
            assert!((got - want).abs().max_element() < 1e-3, "({u}, {v}): {got} against {want}");
        }
    }

    /// The integral of `f` over the sphere, by a midpoint rule over a 1024 x 512 image of
    /// directions (2 pi^2 sin(theta) du dv each).
    fn over_the_sphere(f: impl Fn(Vec3) -> f32) -> f64 {
        let (qu, qv) = (1024, 512);
        let mut sum = 0.0f64;
        for j in 0..qv {
            for i in 0..qu {
                let uv = Vec2::new((i as f32 + 0.5) / qu as f32, (j as f32 + 0.5) / qv as f32);
                let (d, sin_theta) = direction_of(uv);
                sum += (f(d) * 2.0 * PI * PI * sin_theta) as f64;
            }
        }
        sum / (qu * qv) as f64
    }

    /// A 16 x 8 sky of dim noise with a bright sun texel.
    fn sky(rotation: Mat3) -> EnvironmentMap {
        let mut rng = Pcg32::new(7, 7);
        let mut texels: Vec<Vec3> =
            (0..16 * 8).map(|_| Vec3::splat(0.1 * rng.next_f32())).collect();
        texels[2 * 16 + 5] = Vec3::new(200.0, 180.0, 150.0);
        EnvironmentMap::new(16, 8, texels, 2.0, rotation).unwrap()
    }

    /// Each sample's density is `pdf` at its direction and its radiance the radiance there,
    /// and the importance-sampled estimate of the luminance's integral over the sphere
    /// agrees with a quadrature of it within 1% (a sky whose sun holds most of its light).
    #[test]
    fn samples_carry_their_density_and_integrate_the_sky() {
        let env = sky(Mat3::from_rotation_y(0.7));
        let mut rng = Pcg32::new(1, 3);
        let n = 40_000;
        let mut importance = 0.0f64;
        for _ in 0..n {
            let s =
                env.sample_direction(Vec2::new(rng.next_f32(), rng.next_f32())).expect("a sample");
            let pdf = env.direction_pdf(s.wi);
            assert!((pdf - s.pdf).abs() <= 2e-3 * s.pdf, "{} against {pdf}", s.pdf);
            assert!(
                (env.radiance(s.wi) - s.radiance).abs().max_element()
                    <= 1e-3 * s.radiance.max_element() + 1e-4
            );
            importance += (luminance(s.radiance) / s.pdf) as f64;
        }
        let quadrature = over_the_sphere(|d| luminance(env.radiance(d)));
        let integral = env.luminance_integral() as f64;
        assert!((integral / quadrature - 1.0).abs() < 0.01, "{integral} against {quadrature}");
        // The density integrates to 1 over the sphere: its mean over uniform directions is
        // 1 / 4 pi (a wrong solid-angle factor would move both estimates above alike).
        let m = 400_000;
        let mass: f64 = (0..m)
            .map(|_| {
                let d = uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
                (env.direction_pdf(d) * 4.0 * PI) as f64
            })
            .sum::<f64>()
            / m as f64;
        assert!((mass - 1.0).abs() < 0.02, "the density integrates to {mass}");
        let importance = importance / n as f64;
        assert!((importance / quadrature - 1.0).abs() < 0.01, "{importance} against {quadrature}");
    }

    /// Photons from the sky bring a square of floor inside the scene's bounds the flux the
    /// sky's radiance gives it (its area times the integral of L cos over the upper
    /// hemisphere, by quadrature), and VCM's emission carries the same weight per photon.
    /// A disc of the wrong area, a missing direction density or a sky read upside down
    /// each fail it.
    #[test]
    fn photons_bring_a_floor_the_flux_of_the_sky() {
        let mut env = sky(Mat3::from_rotation_y(0.7));
        env.cover(Aabb::from_points(&[Vec3::new(-1.0, -0.5, -1.0), Vec3::new(1.0, 0.5, 1.0)]));
        let mut rng = Pcg32::new(4, 9);
        let n = 200_000;
        let mut arriving = 0.0f64;
        for _ in 0..n {
            let e = env.emission_point(&mut || Vec2::new(rng.next_f32(), rng.next_f32()));
            let (w, cos) = env.emission_direction(&e, Vec2::new(rng.next_f32(), 0.5));
            let flux = env.photon_flux(&e);
            let (emitted, pdf) = env.vcm_emission(&e, cos, 0.5);
            let vcm = emitted / pdf * 0.5;
            assert!((vcm - flux).abs().max_element() <= 1e-3 * flux.max_element() + 1e-6);
            if w.y < 0.0 {
                let hit = e.x + w * (-e.x.y / w.y);
                if hit.x.abs() <= 0.5 && hit.z.abs() <= 0.5 {
                    arriving += luminance(flux) as f64;
                }
            }
        }
        let want = over_the_sphere(|d| luminance(env.radiance(d)) * d.y.max(0.0));
        let got = arriving / n as f64;
        assert!((got / want - 1.0).abs() < 0.02, "{got} W against {want} W");
    }

    /// A rotation turns the sky: the sun's direction moves with it, and the density follows.
    #[test]
    fn a_rotation_turns_the_sun_and_its_density() {
        let (still, turned) = (sky(Mat3::IDENTITY), sky(Mat3::from_rotation_y(1.0)));
        let (sun, _) = direction_of(Vec2::new(5.5 / 16.0, 2.5 / 8.0));
        let moved = Mat3::from_rotation_y(1.0) * sun;
        assert!((still.radiance(sun) - turned.radiance(moved)).length() < 1e-3);
        assert!(
            (still.direction_pdf(sun) - turned.direction_pdf(moved)).abs()
                < 1e-3 * still.direction_pdf(sun)
        );
        assert!(still.radiance(sun).x > 100.0 && turned.radiance(sun).x < 1.0);
    }

    /// A constant environment reads its radiance everywhere; an empty image, a NaN and a
    /// negative texel are refused, naming the texel.
    #[test]
    fn constant_skies_read_constant_and_bad_images_are_refused() {
        let c = EnvironmentMap::constant(Vec3::new(0.5, 1.0, 2.0)).unwrap();
        assert!((c.mean_radiance() - Vec3::new(0.5, 1.0, 2.0)).abs().max_element() < 1e-4);
        let mut rng = Pcg32::new(2, 2);
        for _ in 0..100 {
            let d = uniform_sphere(Vec2::new(rng.next_f32(), rng.next_f32()));
            assert_eq!(c.radiance(d), Vec3::new(0.5, 1.0, 2.0));
        }
        assert!(EnvironmentMap::new(0, 4, vec![], 1.0, Mat3::IDENTITY).is_err());
        let mut texels = vec![Vec3::ONE; 6];
        texels[4] = Vec3::new(1.0, f32::NAN, 1.0);
        let e = EnvironmentMap::new(3, 2, texels.clone(), 1.0, Mat3::IDENTITY).unwrap_err();
        assert!(e.contains("texel (1, 1)"), "{e}");
        texels[4] = Vec3::new(1.0, -1.0, 1.0);
        assert!(EnvironmentMap::new(3, 2, texels, 1.0, Mat3::IDENTITY).is_err());
        let e =
            EnvironmentMap::new(1, 1, vec![Vec3::splat(1e30)], 1e10, Mat3::IDENTITY).unwrap_err();
        assert!(e.contains("not finite"), "{e}");
        for intensity in [-1.0, f32::NAN] {
            assert!(EnvironmentMap::new(1, 1, vec![Vec3::ONE], intensity, Mat3::IDENTITY).is_err());
        }
    }
}
