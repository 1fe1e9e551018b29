//! The photon-density view: for each pixel, the density of stored photons (photons per
//! m^2) around the first diffuse surface its camera ray reaches, for the caustic map and the
//! global map. The CLI writes it as a false-colour PNG; the GUI overlays it.

use super::PhotonMaps;
use super::map::PhotonMap;
use crate::core::material::Material;
use crate::core::material::bsdf::Shading;
use crate::core::material::fresnel::{fresnel_dielectric, reflect, refract};
use crate::core::math::Ray;
use crate::core::math::offset::offset_ray_origin;
use crate::core::scene::Scene;
use glam::Vec3;
use rayon::prelude::*;
use std::f32::consts::PI;

#[derive(Clone, Debug)]
pub struct DensityImage {
    pub width: u32,
    pub height: u32,
    /// Photons per m^2 of the caustic map seen by each pixel (0: no diffuse surface).
    pub caustic: Vec<f32>,
    /// The same for the global map.
    pub global: Vec<f32>,
}

/// The first diffuse hit along the pixel-centre camera ray, following mirrors and the more
/// likely branch (reflection or refraction) of dielectrics.
fn first_diffuse(scene: &Scene, mut ray: Ray) -> Option<Vec3> {
    for _ in 0..scene.settings.max_depth.max(1) {
        let hit = scene.geometry.intersect(&ray, f32::INFINITY)?;
        let m = scene.material(hit.material);
        let wo = -ray.d;
        if m.is_diffuse_like() {
            return Some(hit.p);
        }
        let sh = Shading::new(&hit, wo);
        let (dir, through) = match m {
            Material::Mirror { .. } => (reflect(wo, sh.n), false),
            Material::Dielectric { ior, .. } => {
                let kr = fresnel_dielectric(wo.dot(sh.n_outward), *ior);
                match refract(wo, sh.n_outward, *ior) {
                    Some((t, _)) if kr < 0.5 => (t, true),
                    _ => (reflect(wo, sh.n), false),
                }
            }
            _ => return None,
        };
        let side = if through { -sh.ng } else { sh.ng };
        ray = Ray::new(offset_ray_origin(hit.p, hit.p_err, side, dir), dir);
    }
    None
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
    if r2 <= 0.0 {
        0.0
    } else {
        scratch.len() as f32 / (PI * r2)
    }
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

/// Log-scale false colour of densities between `lo` and `hi` (RGB8); zero is black.
pub fn false_colour_log(values: &[f32], lo: f32, hi: f32) -> Vec<u8> {
    let (l0, l1) = (lo.max(1e-12).log10(), hi.max(lo * 10.0).log10());
    values
        .iter()
        .flat_map(|&v| {
            if v <= 0.0 {
                [0, 0, 0]
            } else {
                crate::core::metrics::false_colour((v.log10() - l0) / (l1 - l0))
            }
        })
        .collect()
}
