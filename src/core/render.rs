//! Renders a whole image in tiles on the rayon pool. Each sample of each pixel draws from
//! its own random stream, so the image is the same whatever the number of threads.

use crate::core::film::{Film, PixelSum};
use crate::core::integrator::{Integrator, RayCounter};
use crate::core::math::Pcg32;
use crate::core::scene::Scene;
use rayon::prelude::*;
use std::time::{Duration, Instant};

#[derive(Clone, Debug)]
pub struct RenderOptions {
    /// Samples per pixel.
    pub spp: u32,
    pub seed: u64,
    pub tile_size: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            spp: 1,
            seed: 1,
            tile_size: 32,
        }
    }
}

#[derive(Clone, Debug, Default)]
pub struct RenderStats {
    pub rays: u64,
    /// Samples that came out NaN or infinite (and were dropped).
    pub non_finite: u64,
    pub estimates: u64,
    pub shadow_rays_avoided: u64,
    pub samples: u64,
    pub elapsed: Duration,
}

impl RenderStats {
    pub fn rays_per_second(&self) -> f64 {
        self.rays as f64 / self.elapsed.as_secs_f64().max(1e-9)
    }
}

/// A rectangle of pixels `[x0, x1) x [y0, y1)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Tile {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
}

/// Samples of one pixel are stratified over a 4x4 grid of its area, in a random order per
/// pixel and per group of 16 samples.
const STRATA: u64 = 16;

/// The jitter inside the pixel for sample `k` of pixel `pixel`, and the random stream the
/// sample continues with.
pub fn stratified_sample(seed: u64, pixel: u64, k: u64) -> (glam::Vec2, Pcg32) {
    let mut order = Pcg32::for_sample(seed ^ 0x57a7_1f1e_d000, pixel, k / STRATA);
    let mut perm: [u8; STRATA as usize] = std::array::from_fn(|i| i as u8);
    for i in (1..perm.len()).rev() {
        let j = (order.next_u32() as usize) % (i + 1);
        perm.swap(i, j);
    }
    let s = perm[(k % STRATA) as usize] as f32;
    let mut rng = Pcg32::for_sample(seed, pixel, k);
    let u = rng.next_2d();
    (
        glam::Vec2::new(((s % 4.0) + u.x) / 4.0, ((s / 4.0).floor() + u.y) / 4.0),
        rng,
    )
}

/// The radiance of one camera sample through film position (x, y) + jitter.
#[inline]
pub fn sample_pixel(
    scene: &Scene,
    integrator: &dyn Integrator,
    x: u32,
    y: u32,
    jitter: glam::Vec2,
    rng: &mut Pcg32,
    counter: &mut RayCounter,
) -> glam::Vec3 {
    let ray = scene.camera.ray(x as f32 + jitter.x, y as f32 + jitter.y);
    let l = integrator.radiance(scene, &ray, rng, counter);
    // A non-finite sample is a bug: count it (the tests require zero) and keep it out of
    // the film, so one bad path cannot blank a pixel for the rest of the render.
    if l.is_finite() {
        l
    } else {
        counter.non_finite += 1;
        glam::Vec3::ZERO
    }
}

/// Splits the image into tiles of `size` pixels.
pub fn tiles(width: u32, height: u32, size: u32) -> Vec<Tile> {
    let size = size.max(1);
    let mut v = Vec::new();
    for y0 in (0..height).step_by(size as usize) {
        for x0 in (0..width).step_by(size as usize) {
            v.push(Tile {
                x0,
                y0,
                x1: (x0 + size).min(width),
                y1: (y0 + size).min(height),
            });
        }
    }
    v
}

/// Adds `spp` samples, numbered from `first_sample`, to every pixel of `film`.
pub fn render_samples(
    scene: &Scene,
    integrator: &dyn Integrator,
    film: &mut Film,
    first_sample: u32,
    opts: &RenderOptions,
) -> RenderStats {
    let start = Instant::now();
    let (w, h) = (film.width, film.height);
    let results: Vec<(Tile, Vec<PixelSum>, RayCounter)> = tiles(w, h, opts.tile_size)
        .into_par_iter()
        .map(|tile| {
            let mut counter = RayCounter::default();
            let mut out = Vec::with_capacity(((tile.x1 - tile.x0) * (tile.y1 - tile.y0)) as usize);
            for y in tile.y0..tile.y1 {
                for x in tile.x0..tile.x1 {
                    let mut px = film.pixels[(y * w + x) as usize];
                    let pixel_index = (y as u64) * w as u64 + x as u64;
                    for s in first_sample..first_sample + opts.spp {
                        let (j, mut rng) = stratified_sample(opts.seed, pixel_index, s as u64);
                        px.add(sample_pixel(
                            scene,
                            integrator,
                            x,
                            y,
                            j,
                            &mut rng,
                            &mut counter,
                        ));
                    }
                    out.push(px);
                }
            }
            (tile, out, counter)
        })
        .collect();
    let mut counter = RayCounter::default();
    for (tile, out, c) in results {
        counter.add(&c);
        let mut k = 0;
        for y in tile.y0..tile.y1 {
            for x in tile.x0..tile.x1 {
                film.pixels[(y * w + x) as usize] = out[k];
                k += 1;
            }
        }
    }
    RenderStats {
        rays: counter.rays,
        non_finite: counter.non_finite,
        estimates: counter.estimates,
        shadow_rays_avoided: counter.shadow_rays_avoided,
        samples: w as u64 * h as u64 * opts.spp as u64,
        elapsed: start.elapsed(),
    }
}

/// Renders a fresh image at the scene camera's resolution.
pub fn render(
    scene: &Scene,
    integrator: &dyn Integrator,
    opts: &RenderOptions,
) -> (Film, RenderStats) {
    let mut film = Film::new(scene.camera.width, scene.camera.height);
    let stats = render_samples(scene, integrator, &mut film, 0, opts);
    (film, stats)
}

/// How long a render runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Budget {
    /// This many samples per pixel.
    Samples(u32),
    /// Whole one-sample passes until this much time has passed (at least one pass).
    Time(Duration),
}

/// Renders one-sample passes until `budget` is met; `on_pass(passes_done, elapsed)` is
/// called after each pass (the CLI drives its progress bar from it). Sample `k` of every
/// pixel is the same whether the image is rendered in one call or pass by pass.
pub fn render_to_budget(
    scene: &Scene,
    integrator: &dyn Integrator,
    budget: Budget,
    seed: u64,
    mut on_pass: impl FnMut(u32, Duration),
) -> (Film, RenderStats) {
    let mut film = Film::new(scene.camera.width, scene.camera.height);
    let opts = RenderOptions {
        spp: 1,
        seed,
        ..Default::default()
    };
    let start = Instant::now();
    let mut total = RenderStats::default();
    let mut pass = 0u32;
    loop {
        match budget {
            Budget::Samples(n) if pass >= n => break,
            Budget::Time(t) if pass > 0 && start.elapsed() >= t => break,
            _ => {}
        }
        let s = render_samples(scene, integrator, &mut film, pass, &opts);
        total.rays += s.rays;
        total.non_finite += s.non_finite;
        total.estimates += s.estimates;
        total.shadow_rays_avoided += s.shadow_rays_avoided;
        total.samples += s.samples;
        pass += 1;
        on_pass(pass, start.elapsed());
    }
    total.elapsed = start.elapsed();
    (film, total)
}
