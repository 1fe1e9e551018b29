//! The maps of one photon pass (pass 1 of Jensen's method): a caustic map of photons aimed
//! at the specular (and glossy) objects, a global map, shadow photons, and for final
//! gathering the full global map with irradiance precomputed at every few of its photons;
//! and the k-nearest radiance estimate that reads a map.

use super::connection::CausticSites;
use super::irradiance::{CAUSTIC_REACH, GATHER_REACH, IrradianceCache, estimator_map, split_sites};
use super::map::PhotonMap;
use super::settings::PhotonSettings;
use super::trace::{CausticTargets, MapKind, TraceOptions, trace_photons};
use super::visibility::VisibilityMap;
use crate::core::geometry::SurfaceHit;
use crate::core::integrator::report::Skip;
use crate::core::material::Material;
use crate::core::material::bsdf::Shading;
use crate::core::scene::Scene;
use glam::Vec3;
use std::f32::consts::PI;
use std::ops::RangeInclusive;
use std::time::{Duration, Instant};

#[derive(Clone, Debug, Default)]
pub struct PhotonStats {
    pub global_emitted: u64,
    pub caustic_emitted: u64,
    pub photon_rays: u64,
    pub trace_time: Duration,
    pub build_time: Duration,
    /// Time spent precomputing irradiance (at caustic photons, and for final gathering).
    pub irradiance_time: Duration,
    pub skipped: Vec<Skip>,
}

/// The maps of one photon pass.
pub struct PhotonMaps {
    /// Diffuse hits after the first diffuse bounce: indirect light.
    pub global: PhotonMap,
    /// Every diffuse hit of the global photons but the irradiance cache's sites, their
    /// power scaled to carry all the flux: for final gathering (else empty).
    pub global_all: PhotonMap,
    /// Irradiance precomputed at every few of the global photons' diffuse hits, from the
    /// photons of `global_all` (final gathering only).
    pub irradiance: IrradianceCache,
    /// Light -> specular+ -> diffuse hits (a light's highlight counting as specular) but the
    /// caustic cache's sites, their power scaled.
    pub caustic: PhotonMap,
    /// Caustic irradiance precomputed at every few caustic photons, from those of `caustic`:
    /// what a camera ray reads on a diffuse surface.
    pub caustic_irradiance: IrradianceCache,
    /// The caustic cache's sites, which camera vertices connect to (with a final gather and
    /// `caustic_connections`; else empty).
    pub caustic_sites: CausticSites,
    pub visibility: Option<VisibilityMap>,
    /// The lights' highlights off glossy lobes over diffuse ones went to the caustic map
    /// (`TraceOptions::split_highlights`): the final gather's ends leave them out.
    pub highlights_are_caustics: bool,
    pub stats: PhotonStats,
}

impl Default for PhotonMaps {
    /// No photons: the state before the first photon pass.
    fn default() -> PhotonMaps {
        PhotonMaps {
            global: PhotonMap::new(Vec::new()),
            global_all: PhotonMap::new(Vec::new()),
            irradiance: IrradianceCache::default(),
            caustic: PhotonMap::new(Vec::new()),
            caustic_irradiance: IrradianceCache::default(),
            caustic_sites: CausticSites::default(),
            visibility: None,
            highlights_are_caustics: false,
            stats: PhotonStats::default(),
        }
    }
}

impl PhotonMaps {
    pub fn build(scene: &Scene, s: &PhotonSettings) -> PhotonMaps {
        let mut stats = PhotonStats::default();
        let lights = !scene.lights.is_empty();
        // A light's highlights are caustics only where a caustic map is traced to hold them;
        // else the global map and the gather's ends keep them, as before.
        let highlights = lights && s.caustic_photons > 0;
        let mut targets = CausticTargets::of(scene, highlights);
        if s.force_caustic_map && targets.is_empty() {
            targets.everywhere = true;
        }
        let opts = TraceOptions {
            max_depth: s.max_depth,
            seed: s.seed,
            keep_first_hits: s.final_gather > 0,
            shadow_photons: s.shadow_photons,
            split_highlights: highlights && !targets.is_empty(),
        };
        let t0 = Instant::now();
        if !lights {
            stats.skipped.push(Skip::new("photon tracing", "no lights"));
        }
        let global = if lights && s.photons > 0 {
            stats.global_emitted = s.photons;
            trace_photons(scene, MapKind::Global, s.photons, &targets, &opts)
        } else {
            if lights {
                stats.skipped.push(Skip::new("global map", "photons = 0"));
            }
            Default::default()
        };
        let caustic = if !lights {
            Default::default()
        } else if targets.is_empty() {
            stats.skipped.push(Skip::new("caustic map", "no specular surfaces"));
            Default::default()
        } else if s.caustic_photons == 0 {
            stats.skipped.push(Skip::new("caustic map", "caustic_photons = 0"));
            Default::default()
        } else {
            stats.caustic_emitted = s.caustic_photons;
            trace_photons(scene, MapKind::Caustic, s.caustic_photons, &targets, &opts)
        };
        stats.photon_rays = global.rays + caustic.rays;
        stats.trace_time = t0.elapsed();
        let t1 = Instant::now();
        // With caustic connections, a gather ray reads the caustic where it lands from the
        // caustic map, and the global photons that passed only specular surfaces are left out.
        let caustic_traced = !caustic.caustic.is_empty();
        let connecting = caustic_traced && s.final_gather > 0 && s.caustic_connections;
        let (sites, all) = if s.final_gather > 0 {
            let mut all = global.first_hits;
            if connecting {
                all.retain(|p| p.bounces == 0);
            }
            all.extend(global.indirect.iter().copied());
            split_sites(all)
        } else {
            Default::default()
        };
        let (caustic_sites, caustic) = split_sites(caustic.caustic);
        let connections = if connecting {
            CausticSites::new(caustic_sites.clone(), &caustic, s.max_radius)
        } else {
            if caustic_traced {
                let why = if s.final_gather == 0 {
                    "final_gather = 0"
                } else {
                    "caustic_connections = false"
                };
                stats.skipped.push(Skip::new("caustic connections", why));
            }
            CausticSites::default()
        };
        let shadow = global.shadow;
        let (global_map, (all_map, (caustic_map, visibility))) = rayon::join(
            || {
                // With final gathering the indirect-only map is read only by the density
                // overlay, or after an edit to final_gather = 0: its tree waits until then.
                if s.final_gather > 0 {
                    PhotonMap::new_lazy(global.indirect)
                } else {
                    PhotonMap::new(global.indirect).with_sparse_grid(s.max_radius)
                }
            },
            || {
                rayon::join(
                    || estimator_map(all).with_sparse_grid(s.max_radius),
                    || {
                        rayon::join(
                            || estimator_map(caustic),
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
        let cache = |sites, map, reach| {
            IrradianceCache::build(sites, map, s.k_nearest, s.max_radius, s.kernel, reach)
        };
        let (irradiance, caustic_irradiance) = rayon::join(
            || {
                if s.final_gather > 0 {
                    cache(sites, &all_map, GATHER_REACH)
                } else {
                    IrradianceCache::default()
                }
            },
            || cache(caustic_sites, &caustic_map, CAUSTIC_REACH),
        );
        stats.irradiance_time = t2.elapsed();
        if !s.shadow_photons {
            stats.skipped.push(Skip::new("shadow photons", "shadow_photons = false"));
        }
        PhotonMaps {
            global: global_map,
            global_all: all_map,
            irradiance,
            caustic: caustic_map,
            caustic_irradiance,
            caustic_sites: connections,
            visibility,
            highlights_are_caustics: opts.split_highlights,
            stats,
        }
    }

    /// Radiance towards `wo` at `hit` from the photons of `map` near it whose bounce count
    /// is in `bounces`.
    #[allow(clippy::too_many_arguments)]
    pub fn estimate(
        map: &PhotonMap,
        s: &PhotonSettings,
        hit: &SurfaceHit,
        material: &Material,
        sh: &Shading,
        wo: Vec3,
        bounces: RangeInclusive<u32>,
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
                if ph.incoming.dot(sh.ng) > 0.0
                    && ph.incoming.dot(sh.n) > 0.0
                    && bounces.contains(&u32::from(ph.bounces))
                {
                    sum += ph.power * s.kernel.weight(d2, r2);
                }
            }
            return f * sum / norm;
        }
        let mut sum = Vec3::ZERO;
        for &(i, d2) in scratch.iter() {
            let ph = &map.photons[i as usize];
            if !bounces.contains(&u32::from(ph.bounces)) {
                continue;
            }
            let f = material.eval_bsdf(sh, wo, ph.incoming).0;
            sum += f * ph.power * s.kernel.weight(d2, r2);
        }
        sum / norm
    }
}
