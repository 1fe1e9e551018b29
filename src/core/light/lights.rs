//! The scene's lights and the choice among them: every listed light, every emissive sphere
//! and triangle and the environment, chosen in proportion to power; which primitive is which
//! light, and what a ray that leaves the scene finds.

use super::{EnvironmentMap, Light, LightSample, SphereLight, TriangleLight};
use crate::core::geometry::{Aabb, PrimRef, Shapes, SurfaceHit};
use crate::core::material::Material;
use crate::core::math::sampling::power_heuristic;
use glam::{Vec2, Vec3};

/// The scene's lights with their selection distribution.
#[derive(Clone, Debug, Default)]
pub struct Lights {
    pub lights: Vec<Light>,
    cdf: Vec<f32>,
    probability: Vec<f32>,
    /// Light index of each sphere (u32::MAX: not a light).
    sphere_light: Vec<u32>,
    /// Light index of each triangle (u32::MAX: not a light).
    triangle_light: Vec<u32>,
    /// Light index of the environment, if the scene has one.
    environment: Option<usize>,
    /// The distant lights a ray that leaves the scene can see (the environment, suns with
    /// an angle): none in most scenes, so escaping rays cost nothing there.
    distant: Vec<usize>,
}

const NONE: u32 = u32::MAX;

/// Up to this many lights, next-event estimation samples each of them.
pub const SAMPLE_EACH_UP_TO: usize = 4;

impl Lights {
    /// Collects the scene file's lights, every emissive sphere and triangle of `shapes` and
    /// the environment; distant lights shine on `bounds` (the scene's finite geometry and the
    /// camera).
    pub fn new(
        listed: Vec<Light>,
        environment: Option<EnvironmentMap>,
        shapes: &Shapes,
        materials: &[Material],
        bounds: Aabb,
    ) -> Lights {
        let mut lights = listed;
        let environment = environment.map(|e| {
            lights.push(Light::Environment(e));
            lights.len() - 1
        });
        for l in &mut lights {
            l.cover(bounds);
        }
        let emission = |m: u32| materials[m as usize].emission().filter(|r| r.max_element() > 0.0);
        let mut sphere_light = vec![NONE; shapes.spheres.len()];
        for (i, s) in shapes.spheres.iter().enumerate() {
            if let Some(radiance) = emission(s.material) {
                sphere_light[i] = lights.len() as u32;
                lights.push(Light::Sphere(SphereLight {
                    center: s.center,
                    radius: s.radius,
                    radiance,
                }));
            }
        }
        let mut triangle_light = vec![NONE; shapes.triangle_count()];
        for (i, &(mesh, face)) in shapes.triangle_faces.iter().enumerate() {
            let m = &shapes.meshes[mesh as usize];
            if let Some(radiance) = emission(m.face_materials[face as usize]) {
                let p = shapes.triangle(i as u32);
                let c = (p[1] - p[0]).cross(p[2] - p[0]);
                let area = 0.5 * c.length();
                if area > 0.0 {
                    triangle_light[i] = lights.len() as u32;
                    lights.push(Light::Triangle(TriangleLight {
                        p,
                        normal: c.normalize(),
                        area,
                        radiance,
                    }));
                }
            }
        }
        let powers: Vec<f32> = lights.iter().map(|l| l.power()).collect();
        let total: f64 = powers.iter().map(|&p| p as f64).sum();
        let probability: Vec<f32> = if total > 0.0 {
            powers.iter().map(|&p| (p as f64 / total) as f32).collect()
        } else {
            vec![0.0; powers.len()]
        };
        let mut acc = 0.0f64;
        let cdf = powers
            .iter()
            .map(|&p| {
                acc += p as f64;
                (acc / total.max(f64::MIN_POSITIVE)) as f32
            })
            .collect();
        let distant = (0..lights.len())
            .filter(|&i| !lights[i].is_finite() && !lights[i].is_delta())
            .collect();
        Lights { lights, cdf, probability, sphere_light, triangle_light, environment, distant }
    }

    /// The environment, if the scene has one.
    pub fn environment(&self) -> Option<&EnvironmentMap> {
        match self.lights.get(self.environment?) {
            Some(Light::Environment(e)) => Some(e),
            _ => None,
        }
    }

    /// The environment's mean radiance over the sphere (zero without one): what Whitted
    /// lights diffuse surfaces with, unshadowed.
    pub fn sky_mean(&self) -> Vec3 {
        self.environment().map_or(Vec3::ZERO, |e| e.mean_radiance())
    }

    /// The distant lights that escaping rays see, by light index.
    pub fn distant(&self) -> &[usize] {
        &self.distant
    }

    /// The radiance a ray leaving the scene along the unit direction `d` finds: the
    /// environment's, and a sun's where `d` looks into its disc.
    pub fn escaped(&self, d: Vec3) -> Vec3 {
        self.distant.iter().map(|&i| self.lights[i].arriving(d)).sum()
    }

    /// The same, each light's share weighted by the power heuristic against next-event
    /// estimation's density of `d` (with the light's choice, unless every light is
    /// sampled), for a ray that BSDF sampling drew with solid-angle density `bsdf_pdf`.
    pub fn escaped_weighted(&self, d: Vec3, bsdf_pdf: f32) -> Vec3 {
        let choice = |i: usize| if self.samples_each() { 1.0 } else { self.probability[i] };
        self.distant
            .iter()
            .map(|&i| {
                let l = self.lights[i].arriving(d);
                if l == Vec3::ZERO {
                    return l;
                }
                let light_pdf = choice(i) * self.lights[i].pdf(Vec3::ZERO, d, Vec3::ZERO);
                l * power_heuristic(bsdf_pdf, light_pdf)
            })
            .sum()
    }

    pub fn is_empty(&self) -> bool {
        self.lights.is_empty() || self.cdf.last().is_none_or(|&c| c <= 0.0)
    }

    pub fn has_area_lights(&self) -> bool {
        self.lights.iter().any(|l| !l.is_delta())
    }

    /// The light index of a primitive, if it emits.
    pub fn light_of(&self, prim: PrimRef) -> Option<usize> {
        let i = match prim {
            PrimRef::Sphere(s) => self.sphere_light[s as usize],
            PrimRef::Triangle(t) => self.triangle_light[t as usize],
            // Planes and quadrics are never lights (validate refuses them emissive).
            PrimRef::Plane(_) | PrimRef::Quadric(_) => NONE,
        };
        (i != NONE).then_some(i as usize)
    }

    /// The probability with which `light` is chosen.
    pub fn probability(&self, light: usize) -> f32 {
        self.probability[light]
    }

    /// Picks a light by power.
    pub fn choose(&self, u: f32) -> usize {
        let i = self.cdf.partition_point(|&c| c <= u);
        // Skip zero-probability entries a rounding of the cdf may land on.
        let mut i = i.min(self.cdf.len() - 1);
        while self.probability[i] == 0.0 && i + 1 < self.cdf.len() {
            i += 1;
        }
        i
    }

    /// Whether next-event estimation samples every light at each vertex rather than one
    /// chosen by power: so where there are at most [`SAMPLE_EACH_UP_TO`] lights, which
    /// removes the noise of the choice for one more shadow ray per light.
    pub fn samples_each(&self) -> bool {
        self.lights.len() <= SAMPLE_EACH_UP_TO
    }

    /// Samples a light chosen by power and a point on it as seen from `p`.
    pub fn sample(&self, p: Vec3, u_choose: f32, u: Vec2) -> Option<LightSample> {
        if self.is_empty() {
            return None;
        }
        let i = self.choose(u_choose);
        let choice = self.probability[i];
        let mut s = self.lights[i].sample(p, u)?;
        s.pdf *= choice;
        s.light = i as u32;
        Some(s)
    }

    /// Samples a point on light `i` as seen from `p` (no choice: the pdf is the point's).
    pub fn sample_one(&self, i: usize, p: Vec3, u: Vec2) -> Option<LightSample> {
        if self.probability[i] == 0.0 {
            return None;
        }
        let mut s = self.lights[i].sample(p, u)?;
        s.light = i as u32;
        Some(s)
    }

    /// Solid-angle density with which [`Lights::sample`] (one light chosen by power) picks
    /// the point `point` (normal `n`) of `light` from `p`.
    pub fn pdf_chosen(&self, light: usize, p: Vec3, point: Vec3, n: Vec3) -> f32 {
        self.probability[light] * self.lights[light].pdf(p, point, n)
    }

    /// Solid-angle density with which next-event estimation would sample the point `hit`
    /// on the emitter `light` from `p`: including the choice of the light, unless every
    /// light is sampled.
    pub fn pdf(&self, light: usize, p: Vec3, hit: &SurfaceHit) -> f32 {
        let choice = if self.samples_each() { 1.0 } else { self.probability[light] };
        choice * self.lights[light].pdf(p, hit.p, hit.n)
    }
}
