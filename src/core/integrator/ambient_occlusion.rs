//! Ambient occlusion, a fast preview and debug view: at the first hit, the surface's albedo
//! times the fraction of a cosine-weighted hemisphere left open within `ao_distance` (one
//! ray a sample). No light is read: it shows shapes, materials' colours and contact.

use super::IntegratorBuild;
use super::counters::RayCounter;
use super::footprint::CameraRay;
use super::interface::Integrator;
use crate::core::describe::{Description, Range, Spec, Stage};
use crate::core::material::bsdf::Shading;
use crate::core::math::Frame;
use crate::core::math::sampling::cosine_hemisphere;
use crate::core::sampler::{AnySampler, Sampler};
use crate::core::scene::Scene;
use glam::Vec3;

pub static DESCRIPTION: Description<IntegratorBuild> = Description::new(
    "ao",
    "Ambient occlusion: albedo times the open share of the hemisphere (a fast preview).",
    &[Spec::float("ao_distance", "AO distance (0: any)", 0.0, Range::NonNegative)
        .unit("m")
        .slider(0.0, 100.0, 0.01)
        .invalidates(Stage::Image)
        .doc("occluders farther than this do not count; 0 counts every one")],
    build,
);

fn build(scene: &Scene) -> Box<dyn Integrator> {
    let d = scene.settings.params.f32("ao_distance");
    Box::new(AmbientOcclusion { distance: if d > 0.0 { d } else { f32::INFINITY } })
}

pub struct AmbientOcclusion {
    /// Occluders beyond it do not count.
    pub distance: f32,
}

impl Integrator for AmbientOcclusion {
    fn radiance(
        &self,
        scene: &Scene,
        &CameraRay { ray, .. }: &CameraRay,
        s: &mut AnySampler,
        c: &mut RayCounter,
    ) -> Vec3 {
        let first = scene.geometry.intersect(&ray, f32::INFINITY);
        c.rays += 1 + u64::from(first.is_some());
        let Some(hit) = first else { return scene.lights.escaped(ray.d) };
        let material = scene.material(hit.material);
        let sh = Shading::new(&hit, -ray.d, material);
        let wi = Frame::from_normal(sh.n).to_world(cosine_hemisphere(s.get_2d()));
        let open = !scene.geometry.occluded(&hit.spawn_ray(sh.ng, wi), self.distance);
        let seen =
            if open { material.albedo(&sh).clamp(Vec3::ZERO, Vec3::ONE) } else { Vec3::ZERO };
        material.emission().unwrap_or(Vec3::ZERO) + seen
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::describe::Value;
    use crate::core::integrator::{IntegratorKind, create};
    use crate::core::math::Ray;
    use crate::core::sampler::SamplerKind;
    use crate::core::scene::{Scene, load_scene};

    /// tests/scenes/ao_ball.toml: a grey floor and a ball of radius 0.3 resting on it.
    fn scene(ao_distance: f32) -> Scene {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
        let (mut doc, _) = load_scene(&dir.join("ao_ball.toml")).unwrap();
        doc.render.params.set("ao_distance", Value::Float(ao_distance));
        Scene::compile(&doc, &dir).unwrap()
    }

    /// The mean over many samples at a point of an open floor is its albedo; next to a
    /// sphere resting on it, less; with a distance shorter than the gap, the albedo again.
    #[test]
    fn open_floor_shows_its_albedo_and_contact_darkens() {
        let mean_at = |scene: &Scene, x: f32| {
            let ao = create(IntegratorKind::Ao, scene);
            let mut sampler = AnySampler::new(SamplerKind::Independent, 3);
            let down = CameraRay::from(Ray::new(Vec3::new(x, 1.0, 0.0), Vec3::NEG_Y));
            let mut c = RayCounter::default();
            let total: f32 =
                (0..4000).map(|_| ao.radiance(scene, &down, &mut sampler, &mut c).x).sum();
            total / 4000.0
        };
        let s = scene(0.0);
        let open = mean_at(&s, -3.0);
        assert!((open - 0.5).abs() < 0.02, "open floor {open}");
        let contact = mean_at(&s, 0.32);
        assert!(contact < 0.4, "beside the sphere {contact}");
        let near = scene(0.001);
        assert!((mean_at(&near, 0.32) - 0.5).abs() < 0.02);
    }
}
