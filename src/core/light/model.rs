//! What every light model gives the integrators, so that none of them names a kind of
//! light: its power (for choosing it), next-event estimation's sample and density, where
//! emission starts and which way it leaves, and the flux or densities photon tracing and
//! VCM read from that. Each light file implements [`LightModel`].

use super::LightSample;
use crate::core::geometry::Aabb;
use crate::core::math::Frame;
use crate::core::math::Ray;
use crate::core::math::offset::offset_ray_origin;
use crate::core::math::sampling::cosine_hemisphere;
use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// A point where emission starts: its position, the error bound of that position, the
/// surface normal there (zero for a point that lies on no surface: a point light's, a distant
/// light's disc), the reciprocal of its area density (1 for a point light), and the direction
/// emission leaves in where the light chose it with the point (a distant light's disc faces
/// its direction), else zero.
#[derive(Clone, Copy, Debug)]
pub struct EmissionPoint {
    pub x: Vec3,
    pub err: Vec3,
    pub n: Vec3,
    pub inv_pdf_area: f32,
    pub w: Vec3,
}

impl EmissionPoint {
    /// A point on a surface of normal `n` (zero for a point light's).
    pub fn on_surface(x: Vec3, err: Vec3, n: Vec3, inv_pdf_area: f32) -> EmissionPoint {
        EmissionPoint { x, err, n, inv_pdf_area, w: Vec3::ZERO }
    }

    /// A point of a distant light's disc of area `disc_area`, whose light leaves along `w`.
    pub fn distant(x: Vec3, w: Vec3, disc_area: f32) -> EmissionPoint {
        EmissionPoint { x, err: Vec3::ZERO, n: Vec3::ZERO, inv_pdf_area: disc_area, w }
    }
}

/// A delta light's light at a point, as Whitted's direct lighting reads it: the direction
/// towards it, the shadow ray's target, and `intensity / dist2` is the irradiance it brings
/// (a point light's intensity and distance squared; a distant light's irradiance and 1).
#[derive(Clone, Copy, Debug)]
pub struct DeltaIllumination {
    pub wi: Vec3,
    pub target: Vec3,
    pub intensity: Vec3,
    pub dist2: f32,
}

/// A light model. Where a method has a default, it is an area light's: a surface of
/// `area()` emitting `radiance()` to the side of its normal, by the cosine; delta lights
/// override them.
pub trait LightModel {
    /// Emitted power (luminance of W), the weight for choosing this light.
    fn power(&self) -> f32;

    /// A delta light cannot be hit, only sampled.
    fn is_delta(&self) -> bool {
        false
    }

    /// The light lies at a finite distance (a distant light does not).
    fn is_finite(&self) -> bool {
        true
    }

    /// Told the bounds of what the scene's light falls on (a distant light sizes its disc).
    fn cover(&mut self, _bounds: Aabb) {}

    /// An area light's emitted radiance.
    fn radiance(&self) -> Vec3 {
        Vec3::ZERO
    }

    /// An area light's area.
    fn area(&self) -> f32 {
        1.0
    }

    /// For a delta light, its light arriving at `p`.
    fn delta_illumination(&self, _p: Vec3) -> Option<DeltaIllumination> {
        None
    }

    /// What Whitted's direct light reads: a delta light's illumination, and a sun with an
    /// angle's as if it had none.
    fn whitted_illumination(&self, p: Vec3) -> Option<DeltaIllumination> {
        self.delta_illumination(p)
    }

    /// The radiance a distant light that is not a delta (the environment, a sun with an
    /// angle) sends along the unit direction `d` to a ray that leaves the scene that way.
    fn arriving(&self, _d: Vec3) -> Vec3 {
        Vec3::ZERO
    }

    /// Next-event estimation's sample of a point seen from `p`; the pdf is the point's
    /// alone (no choice of the light). A delta light's is its illumination.
    fn sample(&self, p: Vec3, _u: Vec2) -> Option<LightSample> {
        self.delta_illumination(p).map(|d| LightSample {
            wi: d.wi,
            point: d.target,
            radiance: d.intensity / d.dist2,
            pdf: 1.0,
            is_delta: true,
            light: 0,
        })
    }

    /// Solid-angle density with which `sample` picks `point` (normal `n`) from `p`; zero for
    /// delta lights.
    fn pdf(&self, _p: Vec3, _point: Vec3, _n: Vec3) -> f32 {
        0.0
    }

    /// A point where emission starts, drawing its numbers (if it needs any) from `draw`.
    fn emission_point(&self, draw: &mut dyn FnMut() -> Vec2) -> EmissionPoint;

    /// A direction leaving the emission point `e` by the light's emission distribution, and
    /// its cosine to the normal (1 for delta and distant lights).
    fn emission_direction(&self, e: &EmissionPoint, u: Vec2) -> (Vec3, f32) {
        let local = cosine_hemisphere(u);
        (Frame::from_normal(e.n).to_world(local), local.z)
    }

    /// The flux a photon leaving `e` by the light's own distribution carries (before the
    /// choice of the light is divided out).
    fn photon_flux(&self, e: &EmissionPoint) -> Vec3 {
        self.radiance() * (PI * e.inv_pdf_area)
    }

    /// Whether emission can be aimed (caustic photons sent towards the specular objects by a
    /// direction pdf of their own); a distant light's one direction cannot.
    fn aimable(&self) -> bool {
        true
    }

    /// The flux of a photon aimed along `w` with direction density `pdf` from a point of
    /// normal `n`; None where the light sends nothing that way.
    fn aimed_flux(&self, n: Vec3, w: Vec3, inv_pdf_area: f32, pdf: f32) -> Option<Vec3> {
        let cos = n.dot(w);
        (cos > 0.0).then(|| self.radiance() * (cos * inv_pdf_area / pdf))
    }

    /// VCM's emission from `e`: the radiance (intensity, irradiance) leaving at `cos` times
    /// the cosine, and the joint density of point and direction, the light chosen with
    /// `choice`.
    fn vcm_emission(&self, e: &EmissionPoint, cos: f32, choice: f32) -> (Vec3, f32) {
        (self.radiance() * cos, choice * cos * FRAC_1_PI / e.inv_pdf_area)
    }

    /// VCM's density of emission leaving a point of the light at `cos` to its normal
    /// towards a point that sees the light along `wi`, the light chosen with `choice`.
    fn emission_pdf(&self, choice: f32, cos: f32, _wi: Vec3) -> f32 {
        choice * cos.max(0.0) * FRAC_1_PI / self.area()
    }

    /// VCM's view of a next-event sample `ls` taken `d2` (squared distance) away: the
    /// radiance, the density in solid angle (a point light's in its own measure) and the
    /// cosine at the light.
    fn vcm_illumination(&self, ls: &LightSample, d2: f32) -> (Vec3, f32, f32);
}

/// The ray leaving `x` (error bound `err`, normal `n`, zero for no surface) along `w`.
pub fn emission_ray(x: Vec3, err: Vec3, n: Vec3, w: Vec3) -> Ray {
    let o = if n == Vec3::ZERO { x } else { offset_ray_origin(x, err, n, w) };
    Ray::new(o, w)
}
