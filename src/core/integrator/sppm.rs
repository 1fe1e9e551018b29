//! Stochastic progressive photon mapping (Hachisuka and Jensen 2009; after pbrt-v4's
//! SPPMIntegrator). Each iteration traces one camera path per pixel to its first non-delta
//! vertex (direct light there by next-event estimation; specular bounces followed) and keeps
//! that visible point; then traces a batch of photons, stored at every diffuse hit but the
//! first bounce, and adds each to the visible points within their pixel's radius of it: a
//! hashed grid over the visible points' balls, one lookup per photon (the first iteration,
//! whose radii come from the batch's k nearest photons, gathers through a kd-tree over the
//! batch instead). Where the scene has specular objects the batch is split in half, as the
//! photon mapper splits its maps: caustic photons aimed at those objects carry the light ->
//! specular+ -> diffuse paths, global photons the rest (stored only after a diffuse bounce),
//! so focused caustics get dense photons from the first iteration. The per-pixel update with
//! gamma = 2/3 shrinks the radius so the estimate converges: N' = N + gamma M,
//! r' = r sqrt(N' / (N + M)), tau' = (tau + Phi) r'^2 / r^2, L = Ld / iterations + tau /
//! (iterations pi r^2), each photon's power divided by the size of its batch (pbrt's tau /
//! (N_emitted pi r^2) when batches are equal). Since tau_N / r_N^2 is the sum over
//! iterations of Phi_k / r_k^2 (r_k the radius iteration k gathered in), L is the mean of
//! the iterations' own images Ld_k + Phi_k / (pi r_k^2): each pixel keeps those as numbered
//! samples, as VCM does, so the noise estimate reads SPPM's image as it reads the others'.
//! Memory is per pixel; photons of a batch are dropped after it.

use super::IntegratorBuild;
use super::counters::RayCounter;
use super::footprint::CameraRay;
use super::hash_grid::BallGrid;
use super::interface::Integrator;
use super::iterative::Iterative;
use super::nee::NextEvent;
use super::photon::map::{Photon, PhotonMap, photon_budget};
use super::photon::settings::{CAUSTIC_PHOTONS, K_NEAREST, PHOTONS};
use super::photon::trace::{CausticTargets, MapKind, TraceOptions, trace_photons};
use super::report::{Report, Skip};
use super::walk::walk_to_diffuse;
use super::whitted::Whitted;
use crate::core::describe::{Description, Range, Spec, Stage};
use crate::core::film::{Film, PixelSum};
use crate::core::material::bsdf::Shading;
use crate::core::sampler::{AnySampler, PixelSampler, streams};
use crate::core::scene::Scene;
use glam::Vec3;
use rayon::prelude::*;
use std::f32::consts::PI;

/// The radius-reduction parameter of progressive photon mapping.
pub const GAMMA: f32 = 2.0 / 3.0;

/// The most photons an iteration traces per pixel of the image.
pub const PHOTONS_PER_PIXEL: u64 = 16;

#[derive(Clone, Copy, Debug, Default)]
struct SppmPixel {
    /// The iterations' images, sample k the image of iteration k: direct light and emission
    /// seen by the camera path, and the photons' flux over the disc gathered in.
    image: PixelSum,
    radius: f32,
    n: f32,
}

/// The first non-delta vertex of this iteration's camera path through a pixel.
#[derive(Clone, Copy)]
struct VisiblePoint {
    hit: crate::core::geometry::SurfaceHit,
    sh: Shading,
    wo: Vec3,
    beta: Vec3,
    /// The most bounces a photon gathered here may have had (`photon_budget`).
    max_bounces: u32,
}

impl VisiblePoint {
    /// The flux `ph` brings towards the camera from here (times the camera path's
    /// throughput); None when it bounced more often than the path has events left.
    fn flux(&self, scene: &Scene, ph: &Photon) -> Option<Vec3> {
        let m = scene.material(self.hit.material);
        (u32::from(ph.bounces) <= self.max_bounces)
            .then(|| self.beta * m.eval_bsdf(&self.sh, self.wo, ph.incoming).0 * ph.power)
    }
}

/// Every photon of the batch adds its flux to each visible point whose ball (of the pixel's
/// radius, 0 for none) holds it, found in a grid over the balls (pbrt-v4's SPPM: no tree
/// over the batch, one grid lookup per photon). The batch is cut into SPLAT_CHUNKS runs,
/// each summed into its own image, and those are added in order: no atomics, and the same
/// sums whatever the number of threads. Returns each pixel's flux and photon count.
fn splat(
    scene: &Scene,
    points: &[Option<VisiblePoint>],
    radii: &[f32],
    photons: &[Photon],
) -> Vec<(Vec3, u32)> {
    let centers: Vec<Vec3> = points.iter().map(|v| v.map_or(Vec3::ZERO, |v| v.hit.p)).collect();
    let grid = BallGrid::build(&centers, radii);
    let run = photons.len().div_ceil(SPLAT_CHUNKS).max(1);
    let parts: Vec<Vec<(Vec3, u32)>> = photons
        .par_chunks(run)
        .map(|chunk| {
            let mut sums = vec![(Vec3::ZERO, 0u32); points.len()];
            for ph in chunk {
                grid.for_each_containing(ph.position, |i, _| {
                    if let Some(f) = points[i].as_ref().and_then(|vp| vp.flux(scene, ph)) {
                        sums[i].0 += f;
                        sums[i].1 += 1;
                    }
                });
            }
            sums
        })
        .collect();
    let mut total = vec![(Vec3::ZERO, 0u32); points.len()];
    for part in parts {
        for (t, p) in total.iter_mut().zip(part) {
            t.0 += p.0;
            t.1 += p.1;
        }
    }
    total
}

/// Runs the photon batch is splatted in (fixed, so the sums do not depend on the threads).
const SPLAT_CHUNKS: usize = 8;

pub struct Sppm {
    pub width: u32,
    pub height: u32,
    pixels: Vec<SppmPixel>,
    pub iterations: u32,
    /// Photons per iteration, global and caustic together.
    pub photons_per_iteration: u64,
    /// Of those, aimed at the specular objects (0 when the scene has none).
    pub caustic_per_iteration: u64,
    pub photons_emitted: u64,
    targets: CausticTargets,
    /// Fixed initial radius (metres); 0 chooses it per pixel: the radius of the first
    /// batch's `initial_photons` nearest photons, at most twice the pixel footprint.
    pub initial_radius: f32,
    pub initial_photons: usize,
    /// Quick Whitted rays for the coarse previews before the first iteration.
    preview: Whitted,
}

pub static DESCRIPTION: Description<IntegratorBuild> = Description::new(
    "sppm",
    "Stochastic progressive photon mapping: one photon pass an iteration into the pixels' visible points.",
    &[
        PHOTONS.doc("photons an iteration (at most 16 a pixel)"),
        CAUSTIC_PHOTONS.doc("0 aims no photons at the specular objects; else half of them are"),
        K_NEAREST.doc("photons the first iteration's radius gathers at each visible point"),
        Spec::float("sppm_radius", "SPPM radius (0: auto)", 0.0, Range::NonNegative)
            .unit("m")
            .slider(0.0, 10.0, 0.001)
            .invalidates(Stage::Image)
            .doc("initial gather radius; 0 picks it from the first batch at each pixel"),
    ],
    build_sppm,
);

fn build_sppm(scene: &Scene) -> Box<dyn Integrator> {
    Box::new(Sppm::new(scene))
}

impl Sppm {
    pub fn new(scene: &Scene) -> Sppm {
        let (w, h) = (scene.camera.width, scene.camera.height);
        let s = &scene.settings.params;
        let targets = CausticTargets::of(scene, false);
        // `photons` per iteration, but no more than PHOTONS_PER_PIXEL per pixel: on a small
        // image a big batch would spend the time on photons its few pixels cannot use,
        // where more iterations (camera samples, radius reduction) pay more.
        let total = s.u64("photons").min(PHOTONS_PER_PIXEL * u64::from(w) * u64::from(h)).max(1);
        // Half the batch aimed at the specular objects (none when there are none, or when
        // `caustic_photons = 0` asks for no caustic photons). Measured on caustic_glass.toml
        // at 64x48, 64 s: relMSE less the reference's noise 3.5e-5 with half, 9.7e-5 with
        // the photon mapper's 5:1 split (its global photons too few for indirect light).
        let caustic =
            if targets.is_empty() || s.u64("caustic_photons") == 0 { 0 } else { total / 2 };
        Sppm {
            width: w,
            height: h,
            pixels: vec![SppmPixel::default(); (w * h) as usize],
            iterations: 0,
            photons_per_iteration: total,
            caustic_per_iteration: caustic,
            photons_emitted: 0,
            targets,
            initial_radius: s.f32("sppm_radius"),
            initial_photons: s.u32("k_nearest").max(1) as usize,
            preview: Whitted::new(scene.settings.max_depth),
        }
    }

    /// The initial radius of a pixel whose visible point lies `distance` from the camera:
    /// twice the pixel's footprint there.
    fn footprint_radius(&self, scene: &Scene, distance: f32) -> f32 {
        2.0 * scene.camera.pixel_footprint(distance)
    }

    /// Per-pixel radii (metres), for the density overlay.
    pub fn radii(&self) -> Vec<f32> {
        self.pixels.iter().map(|p| p.radius).collect()
    }
}

impl Iterative for Sppm {
    fn fresh(scene: &Scene) -> Sppm {
        Sppm::new(scene)
    }

    /// One camera pass, one photon pass, one update. Returns the work counters, or None
    /// (and no change to the estimate) if `cancelled` said to stop part-way.
    fn iterate_once(
        &mut self,
        scene: &Scene,
        cancelled: &(dyn Fn() -> bool + Sync),
    ) -> Option<RayCounter> {
        let seed = scene.settings.seed;
        let k = self.iterations as u64;
        let (w, h) = (self.width, self.height);
        // 1. Camera paths to visible points.
        let camera: Vec<(Option<VisiblePoint>, Vec3, f32, RayCounter)> = (0..w * h)
            .into_par_iter()
            .map_init(
                || AnySampler::new(scene.settings.sampler, seed ^ streams::SPPM_CAMERA),
                |sampler, i| {
                    let mut counter = RayCounter::default();
                    if cancelled() {
                        return (None, Vec3::ZERO, 0.0, counter); // dropped below
                    }
                    let (x, y) = (i % w, i / w);
                    sampler.start_pixel_sample(i as u64, k);
                    let j = sampler.get_pixel_2d();
                    let (fx, fy) = (x as f32 + j.x, y as f32 + j.y);
                    let ray = CameraRay::through(scene, fx, fy, k as u32);
                    let mut ld = Vec3::ZERO;
                    let depth = scene.settings.max_depth + 1;
                    let end = walk_to_diffuse(
                        scene,
                        ray,
                        Vec3::ONE,
                        depth,
                        sampler,
                        &mut counter,
                        Some(&mut ld),
                    );
                    // A vertex reached with no scattering left shows only its emission.
                    let max_depth = scene.settings.max_depth;
                    let vp = end.vertex.and_then(|v| {
                        let max_bounces = photon_budget(max_depth, v.index)?;
                        let m = scene.material(v.hit.material);
                        ld += v.beta
                            * NextEvent::LIGHT_ONLY.estimate(
                                scene,
                                &v.hit,
                                m,
                                &v.sh,
                                v.wo,
                                sampler,
                                &mut counter,
                            );
                        Some(VisiblePoint {
                            hit: v.hit,
                            sh: v.sh,
                            wo: v.wo,
                            beta: v.beta,
                            max_bounces,
                        })
                    });
                    let ld = counter.finite_or_counted(ld);
                    (vp, ld, end.distance, counter)
                },
            )
            .collect();
        if cancelled() {
            return None;
        }

        // 2. A batch of photons, not stored at the first bounce.
        let opts = TraceOptions {
            max_depth: scene.settings.max_depth,
            seed: seed.wrapping_add(streams::SPPM_PHOTON_STEP.wrapping_mul(k + 1)),
            keep_first_hits: false,
            shadow_photons: false,
            split_highlights: false,
        };
        let global_count = self.photons_per_iteration - self.caustic_per_iteration;
        let (photons, rays) = if self.caustic_per_iteration > 0 {
            let caustic = trace_photons(
                scene,
                MapKind::Caustic,
                self.caustic_per_iteration,
                &self.targets,
                &opts,
            );
            let mut global =
                trace_photons(scene, MapKind::Global, global_count, &self.targets, &opts);
            global.indirect.extend(caustic.caustic);
            (global.indirect, global.rays + caustic.rays)
        } else {
            let all =
                trace_photons(scene, MapKind::Progressive, global_count, &self.targets, &opts);
            (all.indirect, all.rays)
        };
        // Each photon's power is already divided by its batch's size: one iteration's
        // gathered flux is an estimate on its own, and the estimate averages iterations.
        let mut counter = RayCounter { rays, ..Default::default() };
        if cancelled() {
            return None;
        }

        // 3. Gather into visible points and update.
        let first = self.iterations == 0;
        let initial = self.initial_radius;
        let footprints: Vec<f32> =
            camera.iter().map(|c| self.footprint_radius(scene, c.2.max(1e-3))).collect();
        let k = self.initial_photons;
        let gathered: Vec<(Vec3, u32, f32)> = if first && initial <= 0.0 {
            // The radius holding the first batch's k nearest photons, at most the footprint
            // radius: small where photons crowd (a caustic), so the estimate is sharp from
            // the first iteration. This needs the batch's photons in a tree, once.
            let map = PhotonMap::new(photons);
            camera
                .par_iter()
                .zip(footprints.par_iter())
                .map_init(Vec::new, |scratch, (cam, &fp)| {
                    let Some(vp) = &cam.0 else {
                        return (Vec3::ZERO, 0, 0.0);
                    };
                    let r = map.nearest(vp.hit.p, k, fp, scratch).sqrt();
                    let (mut phi, mut found) = (Vec3::ZERO, 0);
                    for &(i, _) in scratch.iter() {
                        if let Some(f) = vp.flux(scene, &map.photons[i as usize]) {
                            phi += f;
                            found += 1;
                        }
                    }
                    (phi, found, r)
                })
                .collect()
        } else {
            let radii: Vec<f32> = camera
                .iter()
                .zip(&self.pixels)
                .map(|(c, px)| match c.0 {
                    None => 0.0,
                    Some(_) if first => initial,
                    Some(_) => px.radius,
                })
                .collect();
            let points: Vec<Option<VisiblePoint>> = camera.iter().map(|c| c.0).collect();
            let splats = splat(scene, &points, &radii, &photons);
            splats.into_iter().zip(radii).map(|((phi, m), r)| (phi, m, r)).collect()
        };
        for (i, px) in self.pixels.iter_mut().enumerate() {
            counter.add(&camera[i].3);
            let (phi, m, r) = gathered[i];
            if first {
                px.radius = if camera[i].0.is_some() {
                    r
                } else if initial > 0.0 {
                    initial
                } else {
                    footprints[i]
                };
            }
            let mut image = camera[i].1;
            if m > 0 {
                image += phi / (PI * px.radius * px.radius);
                let n_new = px.n + GAMMA * m as f32;
                px.radius *= (n_new / (px.n + m as f32)).sqrt();
                px.n = n_new;
            }
            px.image.add_numbered(image, self.iterations);
        }
        counter.estimates += (w * h) as u64;
        self.iterations += 1;
        self.photons_emitted += self.photons_per_iteration;
        Some(counter)
    }

    /// The image so far: each pixel the mean of its iterations' images.
    fn film(&self) -> Film {
        let pixels = self.pixels.iter().map(|px| px.image).collect();
        Film { width: self.width, height: self.height, pixels, iterations: true }
    }

    fn preview(&self) -> &Whitted {
        &self.preview
    }

    fn describe(&self) -> Report {
        Report {
            figures: vec![format!(
                "sppm: {} photons per iteration, {} of them aimed at specular objects",
                self.photons_per_iteration, self.caustic_per_iteration
            )],
            skipped: vec![Skip::new("anti-aliasing pass", "SPPM jitters every iteration")],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::render::never;
    use crate::core::scene::{DEFAULT_SCENE, parse_scene};

    /// A camera path that meets a non-finite radiance is counted and kept out of the
    /// estimate, as the film's samples are.
    #[test]
    fn non_finite_camera_samples_are_counted_and_dropped() {
        let mut doc = parse_scene(DEFAULT_SCENE, None).unwrap();
        doc.camera.width = 16;
        doc.camera.height = 12;
        doc.render.params.set("photons", crate::core::describe::Value::Int(2_000));
        let mut scene = Scene::compile(&doc, &crate::core::scene::default_scene_dir()).unwrap();
        let mut sppm = Sppm::new(&scene);
        let clean = sppm.iterate_once(&scene, &never).unwrap();
        assert_eq!(clean.non_finite, 0);
        use crate::core::material::{Material, emissive::Emissive};
        for m in &mut scene.materials {
            *m = Material::Emissive(Emissive { radiance: Vec3::NAN, albedo: Vec3::ZERO });
        }
        let mut sppm = Sppm::new(&scene);
        let counted = sppm.iterate_once(&scene, &never).unwrap();
        assert!(counted.non_finite > 0, "{counted:?}");
        assert_eq!(sppm.film().non_finite_count(), 0);
    }

    /// The grid splat gives every visible point the flux and count a brute-force scan of
    /// the batch gives it: radii from 0 (no visible point) to a hundredfold apart, photons
    /// of several bounce counts against the points' budgets.
    #[test]
    fn the_grid_splat_matches_a_brute_force_gather() {
        use crate::core::math::Pcg32;
        use crate::core::sampler::MostLikely;
        let src = "[camera]\nposition = [0.0, 2.0, 2.0]\nlook_at = [0.0, 0.0, 0.0]\nfov_y = 40.0\nwidth = 24\nheight = 16\n\
            [materials.floor]\nkind = \"diffuse\"\ncolor = [0.6, 0.5, 0.4]\n\
            [[objects]]\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]\nmaterial = \"floor\"\n";
        let scene =
            Scene::compile(&parse_scene(src, None).unwrap(), std::path::Path::new(".")).unwrap();
        let (w, h) = (24u32, 16u32);
        let mut rng = Pcg32::new(6, 1);
        let mut counter = RayCounter::default();
        let points: Vec<Option<VisiblePoint>> = (0..w * h)
            .map(|i| {
                let ray = scene.camera.ray((i % w) as f32 + 0.5, (i / w) as f32 + 0.5);
                let v = walk_to_diffuse(
                    &scene,
                    ray.into(),
                    Vec3::ONE,
                    4,
                    &mut MostLikely,
                    &mut counter,
                    None,
                )
                .vertex?;
                let max_bounces = i % 3;
                Some(VisiblePoint { hit: v.hit, sh: v.sh, wo: v.wo, beta: v.beta, max_bounces })
            })
            .collect();
        let radii: Vec<f32> = (0..w * h)
            .map(|i| if i % 11 == 0 { 0.0 } else { 0.01 + 0.3 * rng.next_f32().powi(3) })
            .collect();
        let photons: Vec<Photon> = (0..20_000)
            .map(|i| Photon {
                position: Vec3::new(rng.next_f32() * 4.0 - 2.0, 0.0, rng.next_f32() * 4.0 - 2.0),
                incoming: Vec3::new(rng.next_f32() - 0.5, 1.0, rng.next_f32() - 0.5).normalize(),
                power: Vec3::new(1.0, 0.5, 0.25) * 1e-3,
                normal: Vec3::Y,
                bounces: (i % 4) as u16,
            })
            .collect();
        let splats = splat(&scene, &points, &radii, &photons);
        for (i, vp) in points.iter().enumerate() {
            let (mut want, mut count) = (Vec3::ZERO, 0);
            if let Some(vp) = vp {
                for ph in &photons {
                    if (ph.position - vp.hit.p).length_squared() <= radii[i] * radii[i]
                        && let Some(f) = vp.flux(&scene, ph)
                    {
                        want += f;
                        count += 1;
                    }
                }
            }
            let (got, n) = splats[i];
            assert_eq!(n, count, "pixel {i}: photons");
            assert!(
                (got - want).length() <= 1e-4 * want.length().max(1e-6),
                "pixel {i}: {got} vs {want}"
            );
        }
        assert!(splats.iter().filter(|s| s.1 > 0).count() > 100, "most pixels gather photons");
    }
}
