//! The photon-density view computed: for each pixel, the density of stored photons around the
//! first diffuse surface its pixel-centre camera ray reaches, in the caustic and global maps.

use super::PhotonMaps;
use super::map::PhotonMap;
use crate::core::integrator::counters::RayCounter;
use crate::core::integrator::density_image::DensityImage;
use crate::core::integrator::walk::walk_to_diffuse;
use crate::core::math::Ray;
use crate::core::sampler::MostLikely;
use crate::core::scene::Scene;
use glam::Vec3;
use rayon::prelude::*;
use std::f32::consts::PI;

/// The first diffuse hit along the pixel-centre camera ray, following mirrors and the more
/// likely branch (reflection or refraction) of dielectrics.
fn first_diffuse(scene: &Scene, ray: Ray) -> Option<Vec3> {
    let mut counter = RayCounter::default();
    let end = walk_to_diffuse(
        scene,
        ray.into(),
        Vec3::ONE,
        scene.settings.max_depth.max(1),
        &mut MostLikely,
        &mut counter,
        None,
    );
    end.vertex.map(|v| v.hit.p)
}

fn density_at(
    map: &PhotonMap,
    p: Vec3,
    k: usize,
    max_radius: f32,
    scratch: &mut Vec<(u32, f32)>,
) -> f32 {
    if map.is_empty() {
        return 0.0;
    }
    let r2 = map.nearest(p, k, max_radius, scratch);
    if r2 <= 0.0 { 0.0 } else { scratch.len() as f32 * map.stands_for / (PI * r2) }
}

pub fn photon_density(scene: &Scene, maps: &PhotonMaps, k: usize, max_radius: f32) -> DensityImage {
    let (w, h) = (scene.camera.width, scene.camera.height);
    let values: Vec<(f32, f32)> = (0..w * h)
        .into_par_iter()
        .map_init(Vec::new, |scratch, i| {
            let (x, y) = (i % w, i / w);
            let ray = scene.camera.ray(x as f32 + 0.5, y as f32 + 0.5);
            match first_diffuse(scene, ray) {
                Some(p) => (
                    density_at(&maps.caustic, p, k, max_radius, scratch),
                    density_at(&maps.global, p, k, max_radius, scratch),
                ),
                None => (0.0, 0.0),
            }
        })
        .collect();
    DensityImage {
        width: w,
        height: h,
        caustic: values.iter().map(|v| v.0).collect(),
        global: values.iter().map(|v| v.1).collect(),
    }
}
