//! Jensen's two-pass photon mapping. Pass 1 (`trace`) fills a caustic map with photons aimed
//! at the specular objects and a global map; pass 2 (`PhotonMapper::radiance`) follows
//! camera rays through specular bounces to the first diffuse hit and sums direct light
//! (shadow rays, skipped where shadow photons agree), caustics from the caustic map and
//! indirect light from the global map, read directly or by final gathering.

pub mod density;
pub mod irradiance;
pub mod kernel;
pub mod map;
pub mod trace;
pub mod visibility;

use super::{Integrator, RayCounter};
use crate::core::geometry::SurfaceHit;
use crate::core::material::Material;
use crate::core::material::bsdf::Shading;
use crate::core::math::offset::offset_ray_origin;
use crate::core::math::{Pcg32, Ray};
use crate::core::scene::Scene;
use glam::Vec3;
use irradiance::IrradianceCache;
use kernel::Kernel;
use map::PhotonMap;
use std::f32::consts::PI;
use std::sync::Arc;
use std::time::{Duration, Instant};
use trace::{CausticTargets, MapKind, TraceOptions, trace_photons};
use visibility::VisibilityMap;

/// Photon-mapping parameters, from the scene's render settings.
#[derive(Clone, Debug, PartialEq)]
pub struct PhotonSettings {
    pub photons: u64,
    pub caustic_photons: u64,
    pub k_nearest: usize,
    pub max_radius: f32,
    pub kernel: Kernel,
    pub final_gather: u32,
    pub shadow_photons: bool,
    pub max_depth: u32,
    pub seed: u64,
    /// Trace the caustic map even where the scene has no specular surface (photons aimed
    /// everywhere): only for the test that proves skipping it changes no pixel.
    pub force_caustic_map: bool,
}

impl PhotonSettings {
    pub fn of(scene: &Scene) -> PhotonSettings {
        let s = &scene.settings;
        PhotonSettings {
            photons: s.photons,
            caustic_photons: s.caustic_photons,
            k_nearest: s.k_nearest as usize,
            max_radius: s.max_radius,
            kernel: s.kernel,
            final_gather: s.final_gather,
            shadow_photons: s.shadow_photons,
            max_depth: s.max_depth,
            seed: s.seed,
            force_caustic_map: false,
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct PhotonStats {
    pub global_emitted: u64,
    pub caustic_emitted: u64,
    pub photon_rays: u64,
    pub trace_time: Duration,
    pub build_time: Duration,
    /// Time spent precomputing irradiance for final gathering.
    pub irradiance_time: Duration,
    pub skipped: Vec<String>,
}

/// The maps of one photon pass.
pub struct PhotonMaps {
    /// Diffuse hits after the first diffuse bounce: indirect light.
    pub global: PhotonMap,
    /// Every diffuse hit of the global photons, for final gathering (else empty).
    pub global_all: PhotonMap,
    /// Irradiance precomputed at every few photons of `global_all` (final gathering only).
    pub irradiance: IrradianceCache,
    pub caustic: PhotonMap,
    pub visibility: Option<VisibilityMap>,
    pub stats: PhotonStats,
}

impl PhotonMaps {
    pub fn build(scene: &Scene, s: &PhotonSettings) -> PhotonMaps {
        let mut stats = PhotonStats::default();
        let mut targets = CausticTargets::of(scene);
        if s.force_caustic_map && targets.is_empty() {
            targets.everywhere = true;
        }
        let opts = TraceOptions {
            max_depth: s.max_depth,
            seed: s.seed,
            keep_first_hits: s.final_gather > 0,
            shadow_photons: s.shadow_photons,
        };
        let t0 = Instant::now();
        let lights = !scene.lights.is_empty();
        if !lights {
            stats.skipped.push("photon tracing (no lights)".into());
        }
        let global = if lights && s.photons > 0 {
            stats.global_emitted = s.photons;
            trace_photons(scene, MapKind::Global, s.photons, &targets, &opts)
        } else {
            if lights {
                stats.skipped.push("global map (photons = 0)".into());
            }
            Default::default()
        };
        let caustic = if !lights {
            Default::default()
        } else if targets.is_empty() {
            stats
                .skipped
                .push("caustic map (no specular surfaces)".into());
            Default::default()
        } else if s.caustic_photons == 0 {
            stats
                .skipped
                .push("caustic map (caustic_photons = 0)".into());
            Default::default()
        } else {
            stats.caustic_emitted = s.caustic_photons;
            trace_photons(scene, MapKind::Caustic, s.caustic_photons, &targets, &opts)
        };
        stats.photon_rays = global.rays + caustic.rays;
        stats.trace_time = t0.elapsed();
        let t1 = Instant::now();
        let mut all = global.first_hits;
        if s.final_gather > 0 {
            all.extend(global.indirect.iter().copied());
        }
        let shadow = global.shadow;
        let (global_map, (all_map, (caustic_map, visibility))) = rayon::join(
            || {
                // With final gathering the indirect-only map is read only by the density
                // overlay, or after an edit to final_gather = 0: its tree waits until then.
                if s.final_gather > 0 {
                    PhotonMap::new_lazy(global.indirect)
                } else {
                    PhotonMap::new(global.indirect)
                }
            },
            || {
                rayon::join(
                    || PhotonMap::new_spatially_sorted(all),
                    || {
                        rayon::join(
                            || PhotonMap::new(caustic.caustic),
                            || {
                                if shadow.is_empty() {
                                    None
                                } else {
                                    VisibilityMap::new(shadow, s.max_radius * 0.25)
                                }
                            },
                        )
                    },
                )
            },
        );
        stats.build_time = t1.elapsed();
        let t2 = Instant::now();
        let irradiance = if s.final_gather > 0 {
            IrradianceCache::build(&all_map, s.k_nearest, s.max_radius, s.kernel)
        } else {
            IrradianceCache::default()
        };
        stats.irradiance_time = t2.elapsed();
        if !s.shadow_photons {
            stats
                .skipped
                .push("shadow photons (shadow_photons = false)".into());
        }
        PhotonMaps {
            global: global_map,
            global_all: all_map,
            irradiance,
            caustic: caustic_map,
            visibility,
            stats,
        }
    }

    /// Radiance towards `wo` at `hit` from the photons of `map` near it.
    #[allow(clippy::too_many_arguments)]
    pub fn estimate(
        map: &PhotonMap,
        s: &PhotonSettings,
        hit: &SurfaceHit,
        material: &Material,
        sh: &Shading,
        wo: Vec3,
        scratch: &mut Vec<(u32, f32)>,
    ) -> Vec3 {
        if map.is_empty() {
            return Vec3::ZERO;
        }
        let r2 = map.nearest(hit.p, s.k_nearest, s.max_radius, scratch);
        if scratch.is_empty() || r2 <= 0.0 {
            return Vec3::ZERO;
        }
        let norm = s.kernel.normalisation() * PI * r2;
        if let Some(f) = material.lambertian(sh) {
            // A constant BSDF: sum the weighted power of the photons from above, scale once.
            let mut sum = Vec3::ZERO;
            for &(i, d2) in scratch.iter() {
                let ph = &map.photons[i as usize];
                if ph.incoming.dot(sh.ng) > 0.0 && ph.incoming.dot(sh.n) > 0.0 {
                    sum += ph.power * s.kernel.weight(d2, r2);
                }
            }
            return f * sum / norm;
        }
        let mut sum = Vec3::ZERO;
        for &(i, d2) in scratch.iter() {
            let ph = &map.photons[i as usize];
            let f = material.eval_bsdf(sh, wo, ph.incoming).0;
            sum += f * ph.power * s.kernel.weight(d2, r2);
        }
        sum / norm
    }
}

pub struct PhotonMapper {
    /// Shared, so that an edit of k or the kernel re-estimates without retracing.
    pub maps: Arc<PhotonMaps>,
    pub settings: PhotonSettings,
}

impl PhotonMapper {
    /// Runs the photon pass for `scene` (pass 1) and returns the renderer for pass 2.
    pub fn new(scene: &Scene) -> PhotonMapper {
        let settings = PhotonSettings::of(scene);
        PhotonMapper {
            maps: Arc::new(PhotonMaps::build(scene, &settings)),
            settings,
        }
    }

    /// A renderer over photon maps already traced, with the scene's current estimate
    /// settings (k, radius, kernel, final gather).
    /// A renderer over photon maps built with explicit settings.
    pub fn with_settings(scene: &Scene, settings: PhotonSettings) -> PhotonMapper {
        PhotonMapper {
            maps: Arc::new(PhotonMaps::build(scene, &settings)),
            settings,
        }
    }

    pub fn with_maps(scene: &Scene, maps: Arc<PhotonMaps>) -> PhotonMapper {
        PhotonMapper {
            maps,
            settings: PhotonSettings::of(scene),
        }
    }

    /// Direct light at a diffuse hit: one light sample, shadow tested by ray unless the
    /// shadow photons around agree.
    #[allow(clippy::too_many_arguments)]
    fn direct(
        &self,
        scene: &Scene,
        hit: &SurfaceHit,
        material: &Material,
        sh: &Shading,
        wo: Vec3,
        rng: &mut Pcg32,
        counter: &mut RayCounter,
    ) -> Vec3 {
        let Some(ls) = scene.lights.sample(hit.p, rng.next_f32(), rng.next_2d()) else {
            return Vec3::ZERO;
        };
        let (f, _) = material.eval_bsdf(sh, wo, ls.wi);
        if f == Vec3::ZERO || ls.pdf <= 0.0 {
            return Vec3::ZERO;
        }
        let cached = self
            .maps
            .visibility
            .as_ref()
            .and_then(|v| v.visible(hit.p, ls.light));
        let visible = match cached {
            Some(v) => {
                counter.shadow_rays_avoided += 1;
                v
            }
            None => super::unoccluded(scene, hit, sh.ng, ls.wi, ls.point, counter),
        };
        if !visible {
            return Vec3::ZERO;
        }
        f * ls.radiance * (ls.wi.dot(sh.n).abs() / ls.pdf)
    }

    /// Indirect diffuse light: the global map read at the hit, or a final gather that reads
    /// the full global map where gather rays land (after any specular bounces).
    #[allow(clippy::too_many_arguments)]
    fn indirect(
        &self,
        scene: &Scene,
        hit: &SurfaceHit,
        material: &Material,
        sh: &Shading,
        wo: Vec3,
        rng: &mut Pcg32,
        counter: &mut RayCounter,
        scratch: &mut Vec<(u32, f32)>,
    ) -> Vec3 {
        let s = &self.settings;
        if s.final_gather == 0 {
            counter.estimates += 1;
            return PhotonMaps::estimate(&self.maps.global, s, hit, material, sh, wo, scratch);
        }
        let mut sum = Vec3::ZERO;
        for _ in 0..s.final_gather {
            let Some(bs) = material.sample_bsdf(sh, wo, rng.next_f32(), rng.next_2d()) else {
                continue;
            };
            let mut beta = bs.weight;
            let mut ray = Ray::new(offset_ray_origin(hit.p, hit.p_err, sh.ng, bs.wi), bs.wi);
            for _ in 0..s.max_depth {
                counter.rays += 1;
                let Some(h) = scene.geometry.intersect(&ray, f32::INFINITY) else {
                    break;
                };
                let m = scene.material(h.material);
                let wo2 = -ray.d;
                let sh2 = Shading::new(&h, wo2);
                if m.is_diffuse_like() {
                    sum += beta * self.gathered(&h, m, &sh2, wo2, counter, scratch);
                    break;
                }
                let Some(b2) = m.sample_bsdf(&sh2, wo2, rng.next_f32(), rng.next_2d()) else {
                    break;
                };
                beta *= b2.weight;
                let side = if b2.transmitted { -sh2.ng } else { sh2.ng };
                ray = Ray::new(offset_ray_origin(h.p, h.p_err, side, b2.wi), b2.wi);
            }
        }
        sum / s.final_gather as f32
    }

    /// Radiance leaving a diffuse-like surface where a final-gather ray landed: the
    /// precomputed irradiance times albedo / pi on a Lambertian surface, else (Phong, or no
    /// cached point on this surface nearby) a k-nearest estimate from the full map.
    fn gathered(
        &self,
        h: &SurfaceHit,
        m: &Material,
        sh: &Shading,
        wo: Vec3,
        counter: &mut RayCounter,
        scratch: &mut Vec<(u32, f32)>,
    ) -> Vec3 {
        if let Material::Diffuse { albedo } = m
            && let Some(e) = self.maps.irradiance.lookup(h.p, sh.ng)
        {
            return albedo.eval(sh.uv) * e * std::f32::consts::FRAC_1_PI;
        }
        counter.estimates += 1;
        PhotonMaps::estimate(&self.maps.global_all, &self.settings, h, m, sh, wo, scratch)
    }
}

impl Integrator for PhotonMapper {
    fn radiance(
        &self,
        scene: &Scene,
        camera_ray: &Ray,
        rng: &mut Pcg32,
        counter: &mut RayCounter,
    ) -> Vec3 {
        let mut l = Vec3::ZERO;
        let mut beta = Vec3::ONE;
        let mut ray = *camera_ray;
        let mut scratch = Vec::with_capacity(self.settings.k_nearest);
        for bounce in 0..=self.settings.max_depth {
            counter.rays += 1;
            let Some(hit) = scene.geometry.intersect(&ray, f32::INFINITY) else {
                l += beta * scene.background;
                break;
            };
            let wo = -ray.d;
            let material = scene.material(hit.material);
            if let Material::Emissive { radiance, .. } = material
                && hit.n.dot(wo) > 0.0
            {
                l += beta * *radiance;
            }
            if bounce == self.settings.max_depth {
                break;
            }
            let sh = Shading::new(&hit, wo);
            if material.is_diffuse_like() {
                let direct = self.direct(scene, &hit, material, &sh, wo, rng, counter);
                counter.estimates += 1;
                let caustic = PhotonMaps::estimate(
                    &self.maps.caustic,
                    &self.settings,
                    &hit,
                    material,
                    &sh,
                    wo,
                    &mut scratch,
                );
                let indirect =
                    self.indirect(scene, &hit, material, &sh, wo, rng, counter, &mut scratch);
                l += beta * (direct + caustic + indirect);
                break;
            }
            if !material.is_specular() {
                break;
            }
            let Some(bs) = material.sample_bsdf(&sh, wo, rng.next_f32(), rng.next_2d()) else {
                break;
            };
            beta *= bs.weight;
            let side = if bs.transmitted { -sh.ng } else { sh.ng };
            ray = Ray::new(offset_ray_origin(hit.p, hit.p_err, side, bs.wi), bs.wi);
        }
        l
    }

    fn photon_mapper(&self) -> Option<&PhotonMapper> {
        Some(self)
    }

    fn report(&self) -> Vec<String> {
        let st = &self.maps.stats;
        let secs = st.trace_time.as_secs_f64().max(1e-9);
        let stored = self.maps.global.len() + self.maps.global_all.len() + self.maps.caustic.len();
        let mut v = vec![format!(
            "photons: {} global + {} caustic emitted; stored {} global, {} caustic{}; {:.3} s tracing ({:.2} M emitted/s, {:.2} M stored/s), kd-trees {:.3} s",
            st.global_emitted,
            st.caustic_emitted,
            self.maps.global.len(),
            self.maps.caustic.len(),
            self.maps
                .visibility
                .as_ref()
                .map_or(String::new(), |v| format!(", {} shadow marks", v.len())),
            secs,
            (st.global_emitted + st.caustic_emitted) as f64 / secs / 1e6,
            stored as f64 / secs / 1e6,
            st.build_time.as_secs_f64(),
        )];
        if !self.maps.irradiance.is_empty() {
            v.push(format!(
                "final gather: irradiance precomputed at {} photons in {:.3} s",
                self.maps.irradiance.len(),
                st.irradiance_time.as_secs_f64()
            ));
        }
        for s in &st.skipped {
            v.push(format!("skipped: {s}"));
        }
        v
    }
}
