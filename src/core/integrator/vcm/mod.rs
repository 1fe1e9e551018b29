//! Vertex connection and merging (Georgiev, Krivanek, Davidovic and Slusallek 2012; after
//! SmallVCM and its technical report "Implementing Vertex Connection and Merging"). Each
//! iteration traces one light sub-path per pixel (or `light_paths`), storing its non-delta
//! vertices and connecting each to the camera (light tracing, splatted to a shared film);
//! then one camera sub-path per pixel, which at every non-delta vertex samples a light
//! (next-event estimation), connects to every vertex of its own light sub-path
//! (bidirectional path tracing) and merges with the light vertices of all sub-paths within
//! a radius (progressive photon mapping), the radius shrinking as r_1 / i^((1 - alpha) / 2).
//! Every strategy's contribution is weighted by the balance heuristic over all the
//! strategies that could have made the same path, from three quantities carried along each
//! sub-path (dVCM, dVC, dVM; the report's recursive formulation). `vcm_strategies` keeps
//! only the connections (a bidirectional path tracer) or only merging.
//!
//! Paths have at most `max_depth` scattering events (`max_depth + 1` segments), as in the
//! path tracer. Russian roulette at every vertex continues with the material's largest
//! albedo, a property of the vertex alone, so that the reverse densities the weights need
//! are known.

pub mod lights;
pub mod mis;
pub mod settings;
mod subpath;

use super::counters::RayCounter;
use super::footprint::{PathFootprint, pixel_step};
use super::hash_grid::HashGrid;
use super::iterative::Iterative;
use super::nee::{NextEvent, unoccluded};
use super::report::{Report, Skip};
use super::whitted::Whitted;
use crate::core::film::{Film, PixelSum};
use crate::core::geometry::SurfaceHit;
use crate::core::light::LightSample;
use crate::core::material::Material;
use crate::core::material::bsdf::Shading;
use crate::core::sampler::{AnySampler, PixelSampler, Sampler, streams};
use crate::core::scene::Scene;
use crate::core::splat_film::SplatFilm;
use glam::Vec3;
use mis::{Constants, Mis};
use rayon::prelude::*;
pub use settings::{VcmSettings, VcmStrategies};
use subpath::{SubPath, continuation, scatter};

/// Light sub-paths one parallel task traces.
const PATHS_PER_TASK: u64 = 512;

/// A stored non-delta vertex of a light sub-path.
#[derive(Clone, Copy)]
struct LightVertex {
    hit: SurfaceHit,
    sh: Shading,
    /// Towards the previous vertex (where the light came from).
    wo: Vec3,
    throughput: Vec3,
    length: u32,
    mis: Mis,
    /// The vertex's continuation probability (a texture lookup, read by every connection
    /// and merge with it).
    continuation: f32,
}

/// A non-delta vertex of a camera sub-path, where it samples a light, connects and merges.
#[derive(Clone, Copy)]
struct CameraVertex<'a> {
    s: &'a SubPath,
    hit: &'a SurfaceHit,
    material: &'a Material,
    sh: &'a Shading,
    /// Towards the previous vertex.
    wo: Vec3,
}

/// The camera, the lights and one iteration's light vertices: what both sub-paths read.
struct Pass<'a> {
    scene: &'a Scene,
    c: Constants,
    vertices: Vec<LightVertex>,
    /// Light sub-path j's vertices are `vertices[starts[j]..starts[j + 1]]`.
    starts: Vec<u32>,
    positions: Vec<Vec3>,
    grid: HashGrid,
}

impl Pass<'_> {
    /// Traces light sub-path `index`, storing its vertices in `out` and splatting its
    /// connections to the camera into `film`.
    fn trace_light_path(
        &self,
        sampler: &mut AnySampler,
        film: &SplatFilm,
        out: &mut Vec<LightVertex>,
        counter: &mut RayCounter,
    ) {
        let (scene, c) = (self.scene, &self.c);
        let Some(e) = lights::emit(scene, sampler) else {
            return;
        };
        let mut s = SubPath {
            ray: e.ray,
            throughput: e.throughput,
            length: 1,
            specular: true,
            mis: Mis::light(c, e.emission_pdf_w, e.cos_light, e.is_delta),
        };
        loop {
            counter.rays += 1;
            let Some(hit) = scene.geometry.intersect(&s.ray, f32::INFINITY) else {
                return;
            };
            let material = scene.material(hit.material);
            let lobes = material.lobes();
            if lobes.is_empty() {
                return; // an emitter that reflects nothing absorbs it
            }
            let wo = -s.ray.d;
            let sh = Shading::new(&hit, wo, material);
            let cos = wo.dot(sh.n).abs();
            if cos <= 0.0 {
                return;
            }
            if s.length == 1 {
                // The density of next-event estimation choosing the light's point from here
                // (report eq. 31 with its first half, for lights sampled by cone or area).
                let direct = lights::direct_pdf_area(scene, e.light, hit.p, e.point, e.normal);
                // A distant light's density at the first hit does not fall with distance.
                let distance = if e.finite { hit.t } else { 1.0 };
                s.mis.first_light_hit(direct, e.emission_pdf_w, distance, cos);
            } else {
                s.mis.arrive(hit.t, cos);
            }
            // Vertices with a lobe that is not a delta connect and merge.
            if lobes.has_non_delta() {
                let v = LightVertex {
                    hit,
                    sh,
                    wo,
                    throughput: s.throughput,
                    length: s.length,
                    mis: s.mis,
                    continuation: continuation(material, &sh),
                };
                if c.connect {
                    self.connect_to_camera(&v, material, film, counter);
                }
                out.push(v);
            }
            if s.length + 2 > c.max_length
                || !scatter(&mut s, &hit, material, &sh, wo, c, true, sampler)
            {
                return;
            }
        }
    }

    /// Light tracing: the light vertex `v` seen by the camera, splatted where it projects
    /// (report eqs. 46-47).
    fn connect_to_camera(
        &self,
        v: &LightVertex,
        material: &Material,
        film: &SplatFilm,
        counter: &mut RayCounter,
    ) {
        let camera = &self.scene.camera;
        let Some(pixel) = camera.raster(v.hit.p) else {
            return;
        };
        let to = camera.position - v.hit.p;
        let d2 = to.length_squared();
        let dir = to / d2.sqrt();
        // The light side carries flux: its BSDF is the adjoint one.
        let (f, _) = material.eval_adjoint(&v.sh, v.wo, dir);
        if f == Vec3::ZERO {
            return;
        }
        let rev = material.eval_bsdf(&v.sh, dir, v.wo).1 * v.continuation;
        let cos_camera = camera.forward().dot(-dir);
        let plane = camera.unit_pixel_plane_distance() / cos_camera;
        let image_to_surface = plane * plane / cos_camera * dir.dot(v.sh.n).abs() / d2;
        let c = &self.c;
        let weight = mis::light_trace(c, &v.mis, image_to_surface, rev);
        let contribution = v.throughput * f * (weight * image_to_surface / c.light_paths);
        if contribution.max_element() <= 0.0
            || !unoccluded(self.scene, &v.hit, v.sh.ng, dir, camera.position, counter)
        {
            return;
        }
        film.add(pixel.x as u32, pixel.y as u32, contribution);
    }

    /// The radiance camera sub-path through pixel `(x, y)` brings, connected to light
    /// sub-path `light_path` and merged with every light vertex near it.
    fn camera_path(
        &self,
        x: u32,
        y: u32,
        light_path: usize,
        iteration: u32,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        let (scene, c) = (self.scene, &self.c);
        let j = sampler.get_pixel_2d();
        let ray = scene.camera.ray(x as f32 + j.x, y as f32 + j.y);
        // Every camera vertex's texture footprint is the camera's approximation (exact at the
        // first hit): the sub-path's delta bounces are not followed by offset rays.
        let footprint = if scene.stats.textures > 0 {
            PathFootprint::FromCamera(pixel_step(iteration, scene.settings.samples))
        } else {
            PathFootprint::None
        };
        let cos_camera = scene.camera.forward().dot(ray.d);
        let plane = scene.camera.unit_pixel_plane_distance() / cos_camera;
        let camera_pdf_w = plane * plane / cos_camera;
        let mut s = SubPath {
            ray,
            throughput: Vec3::ONE,
            length: 1,
            specular: true,
            mis: Mis::camera(c, camera_pdf_w),
        };
        let mut l = Vec3::ZERO;
        loop {
            counter.rays += 1;
            let Some(hit) = scene.geometry.intersect(&s.ray, f32::INFINITY) else {
                for &i in scene.lights.distant() {
                    let d = s.ray.d;
                    let radiance = scene.lights.lights[i].arriving(d);
                    if radiance != Vec3::ZERO {
                        let weight =
                            self.found_weight(&s, || Some(lights::escape_pdfs(scene, i, d)));
                        l += s.throughput * radiance * weight;
                    }
                }
                break;
            };
            let wo = -s.ray.d;
            let material = scene.material(hit.material);
            let sh = footprint.shading(scene, &hit, wo, material);
            let cos = wo.dot(sh.n).abs();
            if cos <= 0.0 {
                break;
            }
            let from = s.ray.o;
            s.mis.arrive(hit.t, cos);
            if let Some(radiance) = material.emission()
                && hit.n.dot(wo) > 0.0
            {
                l += s.throughput * radiance * self.hit_weight(&s, &hit, from);
            }
            let lobes = material.lobes();
            if s.length >= c.max_length || lobes.is_empty() {
                break;
            }
            if lobes.has_non_delta() {
                let v = CameraVertex { s: &s, hit: &hit, material, sh: &sh, wo };
                if c.connect {
                    l += s.throughput * self.next_event(&v, sampler, counter);
                    l += s.throughput * self.connect_light_path(&v, light_path, counter);
                }
                if c.merge {
                    l += s.throughput * self.merge(&v);
                }
            }
            if !scatter(&mut s, &hit, material, &sh, wo, c, false, sampler) {
                break;
            }
        }
        counter.finite_or_counted(l)
    }

    /// The MIS weight of emission a camera sub-path found by hitting the light at `hit`,
    /// coming from `from` (report eqs. 42-43).
    fn hit_weight(&self, s: &SubPath, hit: &SurfaceHit, from: Vec3) -> f32 {
        let light = self.scene.lights.light_of(hit.prim);
        self.found_weight(s, || light.map(|l| lights::hit_pdfs(self.scene, l, from, hit)))
    }

    /// The MIS weight of light a camera sub-path found (an emitter hit, the environment
    /// escaped to), `pdfs` giving next-event estimation's area density of that point and
    /// emission's density back (None: a light no other strategy samples).
    fn found_weight(&self, s: &SubPath, pdfs: impl FnOnce() -> Option<(f32, f32)>) -> f32 {
        if s.length == 1 {
            return 1.0; // seen directly: no other strategy makes this path
        }
        if !self.c.connect {
            // Merging alone cannot make a path whose camera side is all delta lobes.
            return if s.specular { 1.0 } else { 0.0 };
        }
        match pdfs() {
            Some((direct_pdf_a, emission_pdf_w)) => mis::hit(&s.mis, direct_pdf_a, emission_pdf_w),
            None => 1.0,
        }
    }

    /// Next-event estimation at a camera vertex (report eqs. 44-45).
    fn next_event(
        &self,
        v: &CameraVertex,
        sampler: &mut AnySampler,
        counter: &mut RayCounter,
    ) -> Vec3 {
        let CameraVertex { s, hit, material, sh, wo } = *v;
        // VCM's densities assume a light chosen by power, so every light is not sampled.
        let scene = self.scene;
        let Some(ls) = scene.lights.sample(hit.p, sampler.get_1d(), sampler.get_2d()) else {
            return Vec3::ZERO;
        };
        let Some(li) = lights::illumination(scene, &ls, hit.p) else {
            return Vec3::ZERO;
        };
        let weight = |_: &LightSample, fwd: f32| {
            let cont = continuation(material, sh);
            let fwd = if li.is_delta { 0.0 } else { fwd * cont };
            let rev = material.eval_bsdf(sh, li.wi, wo).1 * cont;
            let cos = li.wi.dot(sh.n).abs();
            let c = &self.c;
            mis::next_event(
                c,
                &s.mis,
                li.direct_pdf_w,
                li.emission_pdf_w,
                li.cos_at_light,
                fwd,
                rev,
                cos,
            )
        };
        NextEvent::LIGHT_ONLY.weighted(scene, &ls, hit, material, sh, wo, counter, weight)
    }

    /// Connections of a camera vertex to every vertex of its light sub-path (report eqs.
    /// 40-41).
    fn connect_light_path(
        &self,
        v: &CameraVertex,
        light_path: usize,
        counter: &mut RayCounter,
    ) -> Vec3 {
        let CameraVertex { s, hit, material, sh, wo } = *v;
        let c = &self.c;
        let range = self.starts[light_path] as usize..self.starts[light_path + 1] as usize;
        let camera_cont = continuation(material, sh);
        let mut sum = Vec3::ZERO;
        for y in &self.vertices[range] {
            // Vertices are stored in increasing length: the rest are longer still.
            if y.length + 1 + s.length > c.max_length {
                break;
            }
            let to = y.hit.p - hit.p;
            let d2 = to.length_squared();
            if d2 <= 0.0 {
                continue;
            }
            let dir = to / d2.sqrt();
            let (f_camera, camera_fwd) = material.eval_bsdf(sh, wo, dir);
            if f_camera == Vec3::ZERO {
                continue;
            }
            let light_material = self.scene.material(y.hit.material);
            let (f_light, light_fwd) = light_material.eval_adjoint(&y.sh, y.wo, -dir);
            if f_light == Vec3::ZERO {
                continue;
            }
            let light_cont = y.continuation;
            let camera_rev = material.eval_bsdf(sh, dir, wo).1 * camera_cont;
            let light_rev = light_material.eval_bsdf(&y.sh, -dir, y.wo).1 * light_cont;
            let cos_camera = dir.dot(sh.n).abs();
            let cos_light = dir.dot(y.sh.n).abs();
            let camera_pdf_a = camera_fwd * camera_cont * cos_light / d2;
            let light_pdf_a = light_fwd * light_cont * cos_camera / d2;
            let weight = mis::connect(
                c,
                &s.mis,
                &y.mis,
                (camera_pdf_a, camera_rev),
                (light_pdf_a, light_rev),
            );
            let contribution =
                f_camera * f_light * y.throughput * (weight * cos_camera * cos_light / d2);
            if contribution.max_element() > 0.0
                && unoccluded(self.scene, hit, sh.ng, dir, y.hit.p, counter)
            {
                sum += contribution;
            }
        }
        sum
    }

    /// Merging: the light vertices of every sub-path within the radius of a camera vertex,
    /// as photons (report eqs. 37-39).
    fn merge(&self, v: &CameraVertex) -> Vec3 {
        let CameraVertex { s, hit, material, sh, wo } = *v;
        let c = &self.c;
        let camera_cont = continuation(material, sh);
        let mut sum = Vec3::ZERO;
        self.grid.for_each_within(&self.positions, hit.p, |i| {
            let y = &self.vertices[i];
            if y.length + s.length > c.max_length {
                return;
            }
            let (f, camera_fwd) = material.eval_bsdf(sh, wo, y.wo);
            if f == Vec3::ZERO {
                return;
            }
            let light_cont = y.continuation;
            let camera_rev = material.eval_bsdf(sh, y.wo, wo).1 * light_cont;
            sum += f
                * y.throughput
                * mis::merge(c, &s.mis, &y.mis, camera_fwd * camera_cont, camera_rev);
        });
        sum * c.vm_normalisation
    }
}

/// The vertex connection and merging integrator: it holds the image (the mean of its
/// iterations) and refines it an iteration at a time.
pub struct Vcm {
    pub width: u32,
    pub height: u32,
    pixels: Vec<PixelSum>,
    pub iterations: u32,
    pub strategies: VcmStrategies,
    /// The first iteration's merging radius (metres).
    pub initial_radius: f32,
    pub alpha: f32,
    pub light_paths: u64,
    /// The radius the last iteration merged within (metres).
    pub merged_radius: f32,
    /// Quick Whitted rays for the coarse previews before the first iteration.
    preview: Whitted,
}

impl Vcm {
    pub fn new(scene: &Scene) -> Vcm {
        let (w, h) = (scene.camera.width, scene.camera.height);
        let s = VcmSettings::of(scene);
        Vcm {
            width: w,
            height: h,
            pixels: vec![PixelSum::default(); (w * h) as usize],
            iterations: 0,
            strategies: s.strategies,
            initial_radius: s.radius,
            alpha: s.alpha,
            light_paths: s.light_paths,
            merged_radius: s.radius,
            preview: Whitted::new(scene.settings.max_depth),
        }
    }

    /// The merging radius of iteration `i` (from 1).
    pub fn radius(&self, i: u32) -> f32 {
        self.initial_radius / (i.max(1) as f32).powf(0.5 * (1.0 - self.alpha))
    }
}

impl Iterative for Vcm {
    fn fresh(scene: &Scene) -> Vcm {
        Vcm::new(scene)
    }

    /// One light pass and one camera pass; the image gains one sample per pixel. None (and
    /// no change) if `cancelled` said to stop part-way: every task and pixel looks, so a
    /// cancel takes effect within one task (docs/rendering.md says why not tiles).
    fn iterate_once(
        &mut self,
        scene: &Scene,
        cancelled: &(dyn Fn() -> bool + Sync),
    ) -> Option<RayCounter> {
        let k = self.iterations as u64;
        let seed = scene.settings.seed;
        let kind = scene.settings.sampler;
        let radius = self.radius(self.iterations + 1);
        self.merged_radius = radius;
        let c = Constants::new(self.strategies, radius, self.light_paths, scene.settings.max_depth);
        let mut pass = Pass {
            scene,
            c,
            vertices: Vec::new(),
            starts: Vec::new(),
            positions: Vec::new(),
            grid: HashGrid::default(),
        };
        let film = SplatFilm::new(self.width, self.height);

        // 1. Light sub-paths (and light tracing), in tasks of PATHS_PER_TASK.
        let n = self.light_paths;
        let tasks: Vec<(Vec<LightVertex>, Vec<u32>, RayCounter)> = (0..n.div_ceil(PATHS_PER_TASK))
            .into_par_iter()
            .map_init(
                || AnySampler::new(kind, seed ^ streams::VCM_LIGHT),
                |sampler, t| {
                    let mut out = Vec::new();
                    let mut ends = Vec::new();
                    let mut counter = RayCounter::default();
                    if cancelled() {
                        return (out, ends, counter); // the iteration is dropped below
                    }
                    for j in t * PATHS_PER_TASK..((t + 1) * PATHS_PER_TASK).min(n) {
                        sampler.start_pixel_sample(j, k);
                        pass.trace_light_path(sampler, &film, &mut out, &mut counter);
                        ends.push(out.len() as u32);
                    }
                    (out, ends, counter)
                },
            )
            .collect();
        if cancelled() {
            return None;
        }
        let mut counter = RayCounter::default();
        pass.starts.push(0);
        for (vertices, ends, count) in tasks {
            let base = pass.vertices.len() as u32;
            pass.starts.extend(ends.iter().map(|e| base + e));
            pass.vertices.extend(vertices);
            counter.add(&count);
        }
        if c.merge {
            pass.positions = pass.vertices.iter().map(|v| v.hit.p).collect();
            pass.grid = HashGrid::build(&pass.positions, radius);
        }

        // 2. Camera sub-paths, one per pixel, each connected to one light sub-path.
        let (w, h) = (self.width, self.height);
        let pass = &pass;
        let camera: Vec<(Vec3, RayCounter)> = (0..w * h)
            .into_par_iter()
            .map_init(
                || AnySampler::new(kind, seed ^ streams::VCM_CAMERA),
                |sampler, i| {
                    let mut counter = RayCounter::default();
                    if cancelled() {
                        return (Vec3::ZERO, counter); // the iteration is dropped below
                    }
                    sampler.start_pixel_sample(i as u64, k);
                    let light_path = (i as u64 % n.max(1)) as usize;
                    let l =
                        pass.camera_path(i % w, i / w, light_path, k as u32, sampler, &mut counter);
                    (l, counter)
                },
            )
            .collect();
        if cancelled() {
            return None;
        }
        let splats = film.image();
        for ((px, (l, count)), splat) in self.pixels.iter_mut().zip(&camera).zip(splats) {
            px.add_numbered(*l + splat, self.iterations);
            counter.add(count);
        }
        counter.estimates += u64::from(w * h);
        self.iterations += 1;
        Some(counter)
    }

    /// The image so far: each pixel the mean of its iterations' estimates.
    fn film(&self) -> Film {
        Film {
            width: self.width,
            height: self.height,
            pixels: self.pixels.clone(),
            iterations: true,
        }
    }

    fn preview(&self) -> &Whitted {
        &self.preview
    }

    fn describe(&self) -> Report {
        let mut skipped = vec![Skip::new("anti-aliasing pass", "VCM jitters every iteration")];
        match self.strategies {
            VcmStrategies::All => {}
            VcmStrategies::Connect => {
                skipped.push(Skip::new("merging", "vcm_strategies = connect"))
            }
            VcmStrategies::Merge => {
                skipped.push(Skip::new("connections", "vcm_strategies = merge"))
            }
        }
        Report {
            figures: vec![format!(
                "vcm ({}): {} light paths per iteration; merging radius {:.4} m, shrinking with alpha {}",
                self.strategies.name(),
                self.light_paths,
                self.initial_radius,
                self.alpha
            )],
            skipped,
        }
    }
}
