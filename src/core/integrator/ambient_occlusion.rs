//! Ambient occlusion, a fast preview and debug view: at the first hit, the surface's albedo
//! times the fraction of a cosine-weighted hemisphere left open within `ao_distance` (one
//! ray a sample). No light is read: it shows shapes, materials' colours and contact.

use super::IntegratorBuild;
use super::counters::RayCounter;
use super::interface::Integrator;
use crate::core::describe::{Description, Range, Spec, Stage, no_check};
use crate::core::material::bsdf::Shading;
use crate::core::math::sampling::cosine_hemisphere;
use crate::core::math::{Frame, Ray};
use crate::core::sampler::{AnySampler, Sampler};
use crate::core::scene::Scene;
use glam::Vec3;

pub static DESCRIPTION: Description<IntegratorBuild> = Description {
    name: "ao",
    doc: "Ambient occlusion: albedo times the open share of the hemisphere (a fast preview).",
    params: &[Spec::float("ao_distance", 0.0, Range::NonNegative)
        .label("AO distance (0: any)")
        .unit("m")
        .slider(0.0, 100.0, 0.01)
        .invalidates(Stage::Image)
        .doc("occluders farther than this do not count; 0 counts every one")],
    check: no_check,
    build,
};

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
        ray: &Ray,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        counter.rays += 1;
        let Some(hit) = scene.geometry.intersect(ray, f32::INFINITY) else {
            return scene.background;
        };
        let wo = -ray.d;
        let material = scene.material(hit.material);
        let sh = Shading::new(&hit, wo, material);
        let wi = Frame::from_normal(sh.n).to_world(cosine_hemisphere(sampler.get_2d()));
        counter.rays += 1;
        let open = !scene.geometry.occluded(&hit.spawn_ray(sh.ng, wi), self.distance);
        let albedo = material.albedo(&sh).clamp(Vec3::ZERO, Vec3::ONE);
        let emitted = material.emission().unwrap_or(Vec3::ZERO);
        emitted + if open { albedo } else { Vec3::ZERO }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::integrator::{IntegratorKind, create};
    use crate::core::math::Ray;
    use crate::core::sampler::SamplerKind;
    use crate::core::scene::{Scene, default_scene_dir, parse_scene};

    fn scene(extra: &str) -> Scene {
        let src = format!(
            r#"
[camera]
position = [0.0, 3.0, 0.0]
look_at = [0.0, 0.0, 0.0]
up = [0.0, 0.0, -1.0]
fov_y = 30.0
width = 16
height = 16
[render]
integrator = "ao"
{extra}
[materials.grey]
kind = "diffuse"
color = [0.5, 0.5, 0.5]
[[objects]]
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
material = "grey"
[[objects]]
kind = "sphere"
center = [0.0, 0.3, 0.0]
radius = 0.3
material = "grey"
[[objects]]
kind = "sphere"
center = [5.0, 2.0, 0.0]
radius = 0.5
material = "grey"
"#
        );
        Scene::compile(&parse_scene(&src, None).unwrap(), &default_scene_dir()).unwrap()
    }

    /// The mean over many samples at a point of an open floor is its albedo; next to a
    /// sphere resting on it, less; with a distance shorter than the gap, the albedo again.
    #[test]
    fn open_floor_shows_its_albedo_and_contact_darkens() {
        let mean_at = |scene: &Scene, x: f32| {
            let ao = create(IntegratorKind::Ao, scene);
            let mut sampler = AnySampler::new(SamplerKind::Independent, 3);
            let ray = Ray::new(Vec3::new(x, 1.0, 0.0), Vec3::NEG_Y);
            let mut c = RayCounter::default();
            let n = 4000;
            (0..n).map(|_| ao.radiance(scene, &ray, &mut sampler, &mut c).x).sum::<f32>() / n as f32
        };
        let s = scene("");
        let open = mean_at(&s, -3.0);
        assert!((open - 0.5).abs() < 0.02, "open floor {open}");
        let contact = mean_at(&s, 0.32);
        assert!(contact < 0.4, "beside the sphere {contact}");
        let near = scene("ao_distance = 0.001");
        assert!((mean_at(&near, 0.32) - 0.5).abs() < 0.02);
    }
}
