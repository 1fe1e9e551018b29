//! Jensen's two-pass photon mapping. Pass 1 (`maps`, `trace`) fills a caustic map with
//! photons aimed at the specular (and glossy) objects and a global map; pass 2
//! (`PhotonMapper::radiance`) follows camera rays through specular bounces to the first
//! diffuse hit and sums direct light (shadow rays, skipped where shadow photons agree),
//! caustics from the caustic map and indirect light from the global map, read directly or by
//! final gathering (whose rays' ends take direct light by shadow rays too, and the rest from
//! photons).

pub mod connection;
pub mod density;
pub mod irradiance;
pub mod kernel;
pub mod map;
pub mod maps;
pub mod parallel_aim;
pub mod settings;
pub mod site_grid;
pub mod trace;
pub mod visibility;

pub use maps::{PhotonMaps, PhotonStats};
pub use settings::PhotonSettings;

use super::counters::RayCounter;
use super::density_image::DensityImage;
use super::footprint::CameraRay;
use super::interface::{Integrator, Redo, RefreshSchedule};
use super::nee::{LightStrategy, NextEvent, VisibilityCache};
use super::report::Report;
use super::walk::{DiffuseVertex, walk_to_diffuse};
use crate::core::material::Material;
use crate::core::math::Ray;
use crate::core::math::rng::mix64;
use crate::core::sampler::{AnySampler, Sampler};
use crate::core::scene::Scene;
use crate::core::scene::edit::Invalidation;
use glam::Vec3;
use irradiance::IrradianceCache;
use map::{PhotonMap, photon_budget};
use std::ops::RangeInclusive;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// The photon-mapping integrator: photon maps (pass 1) and the estimate that reads them
/// (pass 2).
pub struct PhotonMapper {
    /// Shared, so that an edit of k or the kernel re-estimates without retracing.
    pub maps: Arc<PhotonMaps>,
    pub settings: PhotonSettings,
    /// Photon passes traced for this scene so far (the seed of the next ones).
    round: u64,
    /// How long the last photon pass took.
    trace_cost: Duration,
}

impl PhotonMapper {
    /// The integrator before its photon pass (`prepare` runs it).
    pub fn unprepared(scene: &Scene) -> PhotonMapper {
        PhotonMapper::with_maps(scene, Arc::new(PhotonMaps::default()))
    }

    /// Runs the photon pass for `scene` (pass 1) and returns the renderer for pass 2.
    pub fn new(scene: &Scene) -> PhotonMapper {
        let mut mapper = PhotonMapper::unprepared(scene);
        mapper.prepare(scene);
        mapper
    }

    /// A renderer over photon maps built with explicit settings.
    pub fn with_settings(scene: &Scene, settings: PhotonSettings) -> PhotonMapper {
        PhotonMapper {
            maps: Arc::new(PhotonMaps::build(scene, &settings)),
            settings,
            round: 1,
            trace_cost: Duration::ZERO,
        }
    }

    /// A renderer over photon maps already traced, with the scene's current estimate
    /// settings (k, radius, kernel, final gather).
    pub fn with_maps(scene: &Scene, maps: Arc<PhotonMaps>) -> PhotonMapper {
        PhotonMapper {
            maps,
            settings: PhotonSettings::of(scene),
            round: 0,
            trace_cost: Duration::ZERO,
        }
    }

    /// Traces photon maps for `scene` with photon seed `seed`.
    fn trace(&mut self, scene: &Scene, seed: u64) {
        let mut settings = PhotonSettings::of(scene);
        settings.seed = seed;
        let t0 = Instant::now();
        self.maps = Arc::new(PhotonMaps::build(scene, &settings));
        self.trace_cost = t0.elapsed();
        self.settings = PhotonSettings::of(scene);
        self.round += 1;
    }

    /// Direct light, caustics and indirect light leaving the diffuse vertex `v` towards
    /// the camera, from photons of at most `budget` bounces (the camera path's events left
    /// after `v`'s own).
    fn shade(
        &self,
        scene: &Scene,
        v: &DiffuseVertex,
        budget: u32,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
        scratch: &mut Vec<(u32, f32)>,
    ) -> Vec3 {
        let material = scene.material(v.hit.material);
        let direct = self.direct(scene, v, material, false, sampler, counter);
        // The caustic is read from the cache (no k-nearest estimate, so none is counted):
        // outside every cached caustic disc there is none, and a site counts only if no wall
        // stands between it and the vertex.
        let visible = |q: Vec3, nq: Vec3| site_visible(scene, v, q, nq, counter);
        let caustic = self
            .cached(&self.maps.caustic_irradiance, v, material, 0..=budget, visible)
            .unwrap_or(Vec3::ZERO);
        let indirect = self.indirect(scene, v, material, budget, sampler, counter, scratch);
        direct + caustic + indirect
    }

    /// Indirect diffuse light: the global map read at the vertex, or a final gather that
    /// reads the full global map where gather rays land (after any specular bounces), with
    /// `budget` events left after `v`.
    #[allow(clippy::too_many_arguments)]
    fn indirect(
        &self,
        scene: &Scene,
        v: &DiffuseVertex,
        material: &Material,
        budget: u32,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
        scratch: &mut Vec<(u32, f32)>,
    ) -> Vec3 {
        let s = &self.settings;
        if s.final_gather == 0 {
            counter.estimates += 1;
            return self.estimate(&self.maps.global, v, material, 0..=budget, scratch);
        }
        if budget == 0 {
            return Vec3::ZERO; // no event left for a gather ray's vertex
        }
        let mut sum = Vec3::ZERO;
        for _ in 0..s.final_gather {
            let Some(bs) = material.sample_bsdf(&v.sh, v.wo, sampler.get_1d(), sampler.get_2d())
            else {
                continue;
            };
            // The walk that ended here passed the delta lobes (a smooth coat) itself; the
            // other samples, weighted by the whole BSDF's pdf, estimate the rest.
            if bs.is_delta {
                continue;
            }
            let ray = v.hit.spawn_ray(v.sh.ng, bs.wi);
            // The gather ray's vertices each take an event of `budget`.
            let end = walk_to_diffuse(scene, ray.into(), bs.weight, budget, sampler, counter, None);
            if let Some(g) = end.vertex {
                let left = budget - 1 - g.index;
                // A caustic where the ray landed straight from `v` is also found by the
                // connections, by their weight.
                let caustic = if g.index == 0 {
                    self.maps.caustic_sites.gather_weight(scene, v, &g, s.final_gather)
                } else {
                    1.0
                };
                sum += g.beta * self.gathered(scene, &g, left, caustic, sampler, counter, scratch);
            }
        }
        let connected =
            self.maps.caustic_sites.connect(scene, v, budget - 1, s.final_gather, sampler, counter);
        sum / s.final_gather as f32 + connected
    }

    /// Radiance leaving a diffuse-like surface where a final-gather ray landed, with photons
    /// of at most `budget` bounces: direct light by next-event estimation, the caustic from
    /// the caustic cache (times `caustic`, its MIS weight against the connections), the rest
    /// read from the precomputed irradiance, else (no cached point on this surface nearby, or
    /// a glossy surface) by a k-nearest estimate from the full map. A glossy surface read
    /// from the cache came out 2.5-4.6% bright on tests/scenes/highlight_on_wall.toml (its
    /// Phong floor reflecting the wall), more with more photons. Read from photons, direct
    /// light was blurred over the estimate's disc, and on a floor under a lamp that blur
    /// lowered the light a wall gathered from it: 0.5% of the image (scenes/glass_dragon.toml
    /// without its dragon, against the path tracer), growing with k.
    #[allow(clippy::too_many_arguments)]
    fn gathered(
        &self,
        scene: &Scene,
        g: &DiffuseVertex,
        budget: u32,
        caustic: f32,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
        scratch: &mut Vec<(u32, f32)>,
    ) -> Vec3 {
        let m = scene.material(g.hit.material);
        // A highlight of a light seen from `v` is a caustic there, if the caustic map has it.
        let highlights = self.maps.highlights_are_caustics;
        let mut direct = self.direct(scene, g, m, highlights, sampler, counter);
        if caustic > 0.0 && !self.maps.caustic_sites.is_empty() {
            let cache = &self.maps.caustic_irradiance;
            let read = self.cached(cache, g, m, 0..=budget, |_, _| true);
            direct += caustic * read.unwrap_or(Vec3::ZERO);
        }
        // Cached irradiance comes with one mean direction, which a glossy lobe would turn
        // into one highlight of light that came from many: such a surface is estimated
        // from its photons, each by its own direction.
        let cache = if m.lobes().has_glossy() { None } else { Some(&self.maps.irradiance) };
        if let Some(l) = cache.and_then(|c| self.cached(c, g, m, 1..=budget, |_, _| true)) {
            return direct + l;
        }
        counter.estimates += 1;
        direct + self.estimate(&self.maps.global_all, g, m, 1..=budget, scratch)
    }

    /// Direct light leaving `v` towards the walk, by sampling the lights (shadow rays,
    /// skipped where shadow photons agree), `without_highlights` of glossy lobes over
    /// diffuse ones.
    fn direct(
        &self,
        scene: &Scene,
        v: &DiffuseVertex,
        material: &Material,
        without_highlights: bool,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        let nee = NextEvent {
            strategy: LightStrategy::LightSamplingOnly,
            shadow_photons: self.maps.visibility.as_ref().map(|v| v as &dyn VisibilityCache),
            without_highlights,
        };
        nee.estimate(scene, &v.hit, material, &v.sh, v.wo, sampler, counter)
    }

    /// Radiance towards the walk from `v` read from `cache` (None when no cached point on
    /// this surface is near enough): exact on a Lambertian surface; on a Phong surface the
    /// BSDF is evaluated once, for the mean direction the light arrived from, which is exact
    /// when it all came one way (a point light, a caustic from one object) and blurs the
    /// highlight of light from many. Only photons whose bounce count is in `bounces` count.
    fn cached(
        &self,
        cache: &IrradianceCache,
        v: &DiffuseVertex,
        material: &Material,
        bounces: RangeInclusive<u32>,
        visible: impl FnMut(Vec3, Vec3) -> bool,
    ) -> Option<Vec3> {
        let e = cache.lookup(v.hit.p, v.sh.ng, bounces, visible)?;
        let f = material
            .lambertian(&v.sh)
            .unwrap_or_else(|| material.eval_bsdf(&v.sh, v.wo, e.direction).0);
        Some(f * e.value)
    }

    /// Radiance towards the walk from `v` by a k-nearest estimate in `map`, from photons
    /// whose bounce count is in `bounces`.
    fn estimate(
        &self,
        map: &PhotonMap,
        v: &DiffuseVertex,
        material: &Material,
        bounces: RangeInclusive<u32>,
        scratch: &mut Vec<(u32, f32)>,
    ) -> Vec3 {
        let s = &self.settings;
        PhotonMaps::estimate(map, s, &v.hit, material, &v.sh, v.wo, bounces, scratch)
    }
}

/// Whether a cached site at `q` (normal `nq`) sees the vertex `v`: the segment between them,
/// each end lifted off its surface by a quarter of their distance (so that a chord across a
/// convex bump stays outside it), is unoccluded. Without it a thin wall standing on the
/// floor lets the caustic on one side be read on the other (quadric_ring's mirror ring).
fn site_visible(
    scene: &Scene,
    v: &DiffuseVertex,
    q: Vec3,
    nq: Vec3,
    counter: &mut RayCounter,
) -> bool {
    let p = v.hit.p;
    let d = (q - p).length();
    let lift = (0.25 * d).max(SITE_LIFT_FLOOR * (1.0 + p.abs().max_element()));
    let from = p + v.sh.ng * lift;
    let seg = q + nq * lift - from;
    let len = seg.length();
    counter.rays += 1;
    len <= 0.0 || !scene.geometry.occluded(&Ray::new(from, seg / len), len)
}

/// The least lift of a visibility segment's ends, relative to the scene's scale there: above
/// the rounding error of a surface point.
const SITE_LIFT_FLOOR: f32 = 1e-4;

impl Integrator for PhotonMapper {
    fn radiance(
        &self,
        scene: &Scene,
        camera_ray: &CameraRay,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        let mut l = Vec3::ZERO;
        let depth = self.settings.max_depth;
        let end = walk_to_diffuse(
            scene,
            *camera_ray,
            Vec3::ONE,
            depth + 1,
            sampler,
            counter,
            Some(&mut l),
        );
        // A diffuse surface reached with no scattering left shows only its emission.
        if let Some(v) = end.vertex
            && let Some(budget) = photon_budget(depth, v.index)
        {
            let mut scratch = Vec::with_capacity(self.settings.k_nearest);
            l += v.beta * self.shade(scene, &v, budget, sampler, counter, &mut scratch);
        }
        l
    }

    fn prepare(&mut self, scene: &Scene) -> bool {
        self.round = 0;
        self.trace(scene, scene.settings.seed);
        true
    }

    fn redo(&self, edit: &Invalidation) -> Redo {
        if edit.retrace {
            Redo::Prepare
        } else if edit.reestimate {
            Redo::Estimate
        } else {
            Redo::Nothing
        }
    }

    fn reestimate(&mut self, scene: &Scene) {
        self.settings = PhotonSettings::of(scene);
    }

    fn refresh(&mut self, scene: &Scene, schedule: RefreshSchedule, since: Duration) -> bool {
        let due = match schedule {
            RefreshSchedule::Never => false,
            RefreshSchedule::Balanced => {
                // Read directly, the maps' noise is the image's; behind a final gather it is
                // one bounce away and matters less than camera samples.
                let gathers = scene.settings.params.u32("final_gather") > 0;
                let camera_share = if gathers { 4 } else { 1 };
                since >= self.trace_cost * camera_share
            }
            RefreshSchedule::EveryPass => true,
        };
        if due {
            let seed = mix64(scene.settings.seed ^ mix64(self.round));
            self.trace(scene, seed);
        }
        due
    }

    fn report(&self) -> Report {
        let st = &self.maps.stats;
        let secs = st.trace_time.as_secs_f64().max(1e-9);
        let caustic_stored = self.maps.caustic.len() + self.maps.caustic_irradiance.len();
        let stored = self.maps.global.len()
            + self.maps.global_all.len()
            + self.maps.irradiance.len()
            + caustic_stored;
        let mut figures = vec![format!(
            "photons: {} global + {} caustic emitted; stored {} global, {} caustic{}; {:.3} s tracing ({:.2} M emitted/s, {:.2} M stored/s), kd-trees {:.3} s",
            st.global_emitted,
            st.caustic_emitted,
            self.maps.global.len(),
            caustic_stored,
            self.maps
                .visibility
                .as_ref()
                .map_or(String::new(), |v| format!(", {} shadow marks", v.len())),
            secs,
            (st.global_emitted + st.caustic_emitted) as f64 / secs / 1e6,
            stored as f64 / secs / 1e6,
            st.build_time.as_secs_f64(),
        )];
        let (gather, caustic) = (self.maps.irradiance.len(), self.maps.caustic_irradiance.len());
        if gather + caustic > 0 {
            figures.push(format!(
                "irradiance precomputed at {gather} global (final gather) and {caustic} caustic photons in {:.3} s",
                st.irradiance_time.as_secs_f64()
            ));
        }
        let (sites, cells) = self.maps.caustic_sites.counts();
        if sites > 0 {
            figures.push(format!(
                "camera vertices connect to {sites} caustic photons (their density in {cells} cells)"
            ));
        }
        Report { figures, skipped: st.skipped.clone() }
    }

    fn photon_density(&self, scene: &Scene) -> Option<DensityImage> {
        Some(density::photon_density(
            scene,
            &self.maps,
            self.settings.k_nearest,
            self.settings.max_radius,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::sampler::MostLikely;
    use crate::core::scene::compile_text;

    /// A floor with a zero-thickness mirror ring standing on it (radius 0.2, as in
    /// quadric_ring.toml): a caustic site across the wall is not visible from the floor
    /// inside, one on the same side is, at a distance just as short.
    #[test]
    fn sites_across_a_thin_wall_are_not_visible() {
        let src = "[camera]\nposition = [0.15, 2.0, 0.0]\nlook_at = [0.15, 0.0, 0.001]\nfov_y = 30.0\nwidth = 4\nheight = 4\n\
            [materials.white]\nkind = \"diffuse\"\ncolor = [0.8, 0.8, 0.8]\n\
            [materials.mirror]\nkind = \"mirror\"\ncolor = [0.9, 0.9, 0.9]\n\
            [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nmaterial = \"white\"\n\
            [[objects]]\nkind = \"quadric\"\ncoefficients = { a = 1.0, h = 1.0, j = -0.04 }\n\
            clip = { min = [-0.3, 0.0, -0.3], max = [0.3, 0.5, 0.3] }\nmaterial = \"mirror\"\n";
        let scene = compile_text(src);
        let ray = Ray::new(Vec3::new(0.15, 2.0, 0.0), -Vec3::Y);
        let mut counter = RayCounter::default();
        let v =
            walk_to_diffuse(&scene, ray.into(), Vec3::ONE, 4, &mut MostLikely, &mut counter, None)
                .vertex
                .expect("the floor inside the ring");
        assert!((v.hit.p - Vec3::new(0.15, 0.0, 0.0)).length() < 1e-4);
        let across = Vec3::new(0.25, 0.0, 0.0);
        let same_side = Vec3::new(0.15, 0.0, 0.1);
        assert!(!site_visible(&scene, &v, across, Vec3::Y, &mut counter));
        assert!(site_visible(&scene, &v, same_side, Vec3::Y, &mut counter));
        assert!(site_visible(&scene, &v, v.hit.p, Vec3::Y, &mut counter));
    }
}
