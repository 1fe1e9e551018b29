//! Rendering tile by tile on the rayon pool: the one tile loop under the CLI, the benchmarks
//! and the session, the camera sample, and whole renders to a budget. Each sample of each
//! pixel draws from its own sampler stream, so an image is the same whatever the number of
//! threads and whether it is rendered in one call or pass by pass.

use crate::core::film::{Film, PixelSum};
use crate::core::integrator::footprint::CameraRay;
use crate::core::integrator::{Integrator, PassStyle, RayCounter};
use crate::core::sampler::{AnySampler, PixelSampler, streams};
use crate::core::scene::Scene;
use glam::Vec3;
use rayon::prelude::*;
use std::sync::Mutex;
use std::time::{Duration, Instant};

#[derive(Clone, Debug)]
pub struct RenderOptions {
    /// Samples per pixel (iterations, for integrators that own their image).
    pub spp: u32,
    pub seed: u64,
    pub tile_size: u32,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions { spp: 1, seed: 1, tile_size: 32 }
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

    fn merge(&mut self, o: &RenderStats) {
        self.rays += o.rays;
        self.non_finite += o.non_finite;
        self.estimates += o.estimates;
        self.shadow_rays_avoided += o.shadow_rays_avoided;
        self.samples += o.samples;
    }

    fn add(&mut self, c: &RayCounter, samples: u64) {
        self.rays += c.rays;
        self.non_finite += c.non_finite;
        self.estimates += c.estimates;
        self.shadow_rays_avoided += c.shadow_rays_avoided;
        self.samples += samples;
    }
}

/// How long a render runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Budget {
    /// This many uniform samples per pixel (iterations, for integrators that own their
    /// image); at least one.
    Samples(u32),
    /// Whole passes until this much time has passed (at least one pass).
    Time(Duration),
    /// Until stopped.
    Unlimited,
}

impl Budget {
    /// Whether a render that has finished `passes` passes in `elapsed` is done.
    pub fn met(&self, passes: u32, elapsed: Duration) -> bool {
        match *self {
            Budget::Samples(n) => passes >= n.max(1),
            Budget::Time(t) => passes > 0 && elapsed >= t,
            Budget::Unlimited => false,
        }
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

impl Tile {
    /// The tile's pixels in row-major order.
    pub fn pixels(&self) -> impl Iterator<Item = (u32, u32)> + '_ {
        (self.y0..self.y1).flat_map(move |y| (self.x0..self.x1).map(move |x| (x, y)))
    }

    pub fn area(&self) -> usize {
        ((self.x1 - self.x0) * (self.y1 - self.y0)) as usize
    }
}

/// Splits the image into tiles of `size` pixels.
pub fn tiles(width: u32, height: u32, size: u32) -> Vec<Tile> {
    let size = size.max(1);
    let mut v = Vec::new();
    for y0 in (0..height).step_by(size as usize) {
        for x0 in (0..width).step_by(size as usize) {
            v.push(Tile { x0, y0, x1: (x0 + size).min(width), y1: (y0 + size).min(height) });
        }
    }
    v
}

/// The one tile loop: `shade` runs on every tile in parallel and `store` receives each
/// result with the tile's work counts as soon as it is done. Once `cancelled()` is true,
/// tiles not yet started are skipped and results that finish after are dropped.
pub fn for_each_tile<T: Send>(
    tiles: &[Tile],
    cancelled: &(dyn Fn() -> bool + Sync),
    shade: impl Fn(&Tile, &mut RayCounter) -> T + Sync,
    store: impl Fn(&Tile, T, &RayCounter) + Sync,
) {
    tiles.par_iter().for_each(|tile| {
        if cancelled() {
            return;
        }
        let mut counter = RayCounter::default();
        let out = shade(tile, &mut counter);
        if cancelled() {
            return;
        }
        store(tile, out, &counter);
    });
}

/// Never cancelled.
pub fn never() -> bool {
    false
}

/// The radiance of one camera sample along `ray`; a non-finite sample is counted and comes
/// back as zero.
#[inline]
pub fn sample_at(
    scene: &Scene,
    integrator: &dyn Integrator,
    ray: &CameraRay,
    sampler: &mut AnySampler,
    counter: &mut RayCounter,
) -> Vec3 {
    let l = integrator.radiance(scene, ray, sampler, counter);
    counter.finite_or_counted(l)
}

/// The sums of uniform samples `first..first + spp` of every pixel of `tile` (row-major),
/// each sample stratified in its pixel.
#[allow(clippy::too_many_arguments)]
pub fn shade_tile(
    scene: &Scene,
    integrator: &dyn Integrator,
    tile: &Tile,
    first: u32,
    spp: u32,
    seed: u64,
    counter: &mut RayCounter,
) -> Vec<PixelSum> {
    let mut sampler = uniform_sampler(scene, seed);
    tile.pixels()
        .map(|(x, y)| {
            let mut px = PixelSum::default();
            for s in first..first + spp {
                px.add_numbered(
                    uniform_sample(scene, integrator, x, y, s, &mut sampler, counter),
                    s,
                );
            }
            px
        })
        .collect()
}

/// The sampler that uniform samples draw from (`uniform_sample`), for the render's `seed`.
pub fn uniform_sampler(scene: &Scene, seed: u64) -> AnySampler {
    AnySampler::new(scene.settings.sampler, seed ^ streams::CAMERA)
}

/// Uniform sample `s` of pixel (x, y), stratified in the pixel: the same value whichever
/// pass takes it, given a sampler from `uniform_sampler` with the same seed.
pub fn uniform_sample(
    scene: &Scene,
    integrator: &dyn Integrator,
    x: u32,
    y: u32,
    s: u32,
    sampler: &mut AnySampler,
    counter: &mut RayCounter,
) -> Vec3 {
    sampler.start_pixel_sample(y as u64 * scene.camera.width as u64 + x as u64, s as u64);
    let j = sampler.get_pixel_2d();
    let ray = CameraRay::through(scene, x as f32 + j.x, y as f32 + j.y, s);
    sample_at(scene, integrator, &ray, sampler, counter)
}

/// Adds the sums of one tile (row-major, as `shade_tile` makes them) to `film`.
pub fn add_tile(film: &mut Film, tile: &Tile, sums: &[PixelSum]) {
    for ((x, y), s) in tile.pixels().zip(sums) {
        film.pixel_mut(x, y).merge(s);
    }
}

/// Adds `spp` uniform samples, numbered from `first_sample`, to every pixel of `film`.
pub fn render_samples(
    scene: &Scene,
    integrator: &dyn Integrator,
    film: &mut Film,
    first_sample: u32,
    opts: &RenderOptions,
) -> RenderStats {
    let start = Instant::now();
    let list = tiles(film.width, film.height, opts.tile_size);
    let shared = Mutex::new((film, RenderStats::default()));
    for_each_tile(
        &list,
        &never,
        |tile, counter| {
            shade_tile(scene, integrator, tile, first_sample, opts.spp, opts.seed, counter)
        },
        |tile, sums, counter| {
            let mut guard = shared.lock().unwrap_or_else(|p| p.into_inner());
            let (film, stats) = &mut *guard;
            add_tile(film, tile, &sums);
            stats.add(counter, tile.area() as u64 * opts.spp as u64);
        },
    );
    let (_, mut stats) = shared.into_inner().unwrap_or_else(|p| p.into_inner());
    stats.elapsed = start.elapsed();
    stats
}

/// Renders a fresh image at the scene camera's resolution: `opts.spp` samples per pixel, or
/// as many iterations of an integrator that owns its image (which seeds itself from the
/// scene).
pub fn render(
    scene: &Scene,
    integrator: &mut dyn Integrator,
    opts: &RenderOptions,
) -> (Film, RenderStats) {
    render_to_budget(scene, integrator, Budget::Samples(opts.spp), opts, |_, _| true)
}

/// Renders passes until `budget` is met or `on_pass(passes_done, elapsed)` returns false;
/// the CLI drives its progress bar from it. Sample `k` of every pixel is the same whether
/// the image is rendered in one call or pass by pass.
pub fn render_to_budget(
    scene: &Scene,
    integrator: &mut dyn Integrator,
    budget: Budget,
    opts: &RenderOptions,
    mut on_pass: impl FnMut(u32, Duration) -> bool,
) -> (Film, RenderStats) {
    let mut film = Film::new(scene.camera.width, scene.camera.height);
    let start = Instant::now();
    let mut total = RenderStats::default();
    let mut pass = 0u32;
    // With a sample budget, one call renders every sample of a tile at once.
    let per_pass = match (budget, integrator.pass_style()) {
        (Budget::Samples(n), PassStyle::Samples) => n.max(1),
        _ => 1,
    };
    while !budget.met(pass, start.elapsed()) {
        match integrator.pass_style() {
            PassStyle::Samples => {
                let o = RenderOptions { spp: per_pass, ..opts.clone() };
                let s = render_samples(scene, &*integrator, &mut film, pass, &o);
                total.merge(&s);
                pass += per_pass;
            }
            PassStyle::Iterations => {
                let Some((f, c)) = integrator.iterate(scene, &never) else {
                    break;
                };
                film = f;
                total.add(&c, film.pixels.len() as u64);
                pass += 1;
            }
        }
        if !on_pass(pass, start.elapsed()) {
            break;
        }
    }
    total.elapsed = start.elapsed();
    (film, total)
}
