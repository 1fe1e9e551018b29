//! What vertex connection and merging asks of the lights, beyond next-event estimation's
//! sample: the emission of a light sub-path with its density, and for every way a path can
//! meet a light (a light sub-path starting there, a next-event sample, a camera path hitting
//! it) both densities the MIS weights compare: of next-event estimation choosing that point
//! (an area density) and of emission leaving it in that direction (point times direction).
//! Lights are chosen by power throughout, as next-event estimation and the photons choose
//! them.

use crate::core::geometry::SurfaceHit;
use crate::core::light::LightSample;
use crate::core::light::emission_ray;
use crate::core::math::Ray;
use crate::core::sampler::Sampler;
use crate::core::scene::Scene;
use glam::Vec3;

/// The start of a light sub-path.
pub struct Emission {
    pub ray: Ray,
    /// Emitted radiance (intensity) times the cosine, over `emission_pdf_w`.
    pub throughput: Vec3,
    /// Density of the point (area) times that of the direction (solid angle), with the
    /// choice of the light.
    pub emission_pdf_w: f32,
    /// The light, the point left and its normal (zero for a point light): the first hit
    /// completes the MIS quantities with the density of next-event estimation choosing this
    /// point from there (spheres are sampled by the cone they fill, seen from the hit).
    pub light: usize,
    pub point: Vec3,
    pub normal: Vec3,
    pub is_delta: bool,
    /// The light lies at a finite distance (a directional light does not: its first hit's
    /// density does not fall with the distance squared).
    pub finite: bool,
    /// Cosine between the light's normal and the direction (1 for a delta light).
    pub cos_light: f32,
}

/// Samples the emission of a light chosen by power.
pub fn emit(scene: &Scene, sampler: &mut impl Sampler) -> Option<Emission> {
    if scene.lights.is_empty() {
        return None;
    }
    let l = scene.lights.choose(sampler.get_1d());
    let choice = scene.lights.probability(l);
    let light = &scene.lights.lights[l];
    let e = light.emission_point(&mut || sampler.get_2d());
    let (x, err, n) = (e.x, e.err, e.n);
    let (w, cos) = light.emission_direction(&e, sampler.get_2d());
    let (emitted, pdf_w) = light.vcm_emission(&e, cos, choice);
    if pdf_w.is_nan() || pdf_w <= 0.0 {
        return None;
    }
    Some(Emission {
        ray: emission_ray(x, err, n, w),
        throughput: emitted / pdf_w,
        emission_pdf_w: pdf_w,
        light: l,
        point: x,
        normal: n,
        is_delta: light.is_delta(),
        finite: light.is_finite(),
        cos_light: cos,
    })
}

/// Area density with which next-event estimation from `from` picks `point` (normal `n`) on
/// `light`: for a delta light the choice alone; for the environment its solid-angle density
/// of the direction to `point` (a point of its disc), which falls with no distance
/// (SmallVCM's background light).
pub fn direct_pdf_area(scene: &Scene, light: usize, from: Vec3, point: Vec3, n: Vec3) -> f32 {
    let model = &scene.lights.lights[light];
    if model.is_delta() {
        return scene.lights.probability(light);
    }
    if !model.is_finite() {
        return scene.lights.pdf_chosen(light, from, point, n);
    }
    let to = from - point;
    let d2 = to.length_squared();
    if d2 <= 0.0 {
        return 0.0;
    }
    let cos = n.dot(to).abs() / d2.sqrt();
    scene.lights.pdf_chosen(light, from, point, n) * cos / d2
}

/// Density with which emission leaves a point of `light` in a direction at `cos` to its
/// normal, towards a point that sees it along `wi` (point times direction, with the choice
/// of the light).
pub fn emission_pdf(scene: &Scene, light: usize, cos: f32, wi: Vec3) -> f32 {
    scene.lights.lights[light].emission_pdf(scene.lights.probability(light), cos, wi)
}

/// For a camera path escaping along `d` to the distant light `light` (the environment, a
/// sun with an angle): next-event estimation's density of that direction (the choice with
/// it; a distant light's area density is its solid-angle one) and emission's density of the
/// reverse direction.
pub fn escape_pdfs(scene: &Scene, light: usize, d: Vec3) -> (f32, f32) {
    let direct = scene.lights.pdf_chosen(light, Vec3::ZERO, d, Vec3::ZERO);
    (direct, emission_pdf(scene, light, 1.0, d))
}

/// A next-event sample of a light seen from a camera vertex.
pub struct Illumination {
    pub wi: Vec3,
    pub point: Vec3,
    /// Radiance (for a point light: intensity) arriving along `wi`.
    pub radiance: Vec3,
    /// Solid-angle density of the sample with the choice (a point light: its area density,
    /// the choice, over the solid-angle factor cos / d^2 = 1 / d^2).
    pub direct_pdf_w: f32,
    pub emission_pdf_w: f32,
    pub cos_at_light: f32,
    pub is_delta: bool,
}

/// VCM's view of the next-event sample `ls` of a light seen from `p`: its densities in the
/// measures the weights compare; None where the light sends nothing that way.
pub fn illumination(scene: &Scene, ls: &LightSample, p: Vec3) -> Option<Illumination> {
    let l = ls.light as usize;
    let d2 = (ls.point - p).length_squared();
    let (radiance, direct_pdf_w, cos) = scene.lights.lights[l].vcm_illumination(ls, d2);
    if direct_pdf_w.is_nan() || direct_pdf_w <= 0.0 || cos <= 0.0 {
        return None;
    }
    Some(Illumination {
        wi: ls.wi,
        point: ls.point,
        radiance,
        direct_pdf_w,
        emission_pdf_w: emission_pdf(scene, l, cos, ls.wi),
        cos_at_light: cos,
        is_delta: ls.is_delta,
    })
}

/// For a camera path from `from` hitting the emitter `light` at `hit`: the area density of
/// next-event estimation picking that point from `from`, and the emission density of the
/// reverse direction.
pub fn hit_pdfs(scene: &Scene, light: usize, from: Vec3, hit: &SurfaceHit) -> (f32, f32) {
    let back = (from - hit.p).normalize_or_zero();
    let cos = hit.n.dot(back).abs();
    (direct_pdf_area(scene, light, from, hit.p, hit.n), emission_pdf(scene, light, cos, -back))
}
