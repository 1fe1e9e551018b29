//! The progressive render session that the GUI and the CLI both drive. A worker thread
//! refines the image pass by pass (coarse previews of 8, 4 and 2 pixel blocks, the full image
//! at one sample, the adaptive anti-aliasing pass, then stratified passes until the budget is
//! met), each pass as tiles on a rayon pool. An edit (`update`) bumps a generation number;
//! work of an older generation stops within a tile, and only the stages the edit touched
//! run again. Snapshots of the image can be taken at any time without stopping the workers.

pub mod edit;

use crate::core::aa::{edge_mask, quadrant_jitter};
use crate::core::film::{Film, PixelSum};
use crate::core::image_io::to_srgb8;
use crate::core::integrator::photon::density::{DensityImage, photon_density};
use crate::core::integrator::photon::{PhotonMaps, PhotonSettings};
use crate::core::integrator::sppm::Sppm;
use crate::core::integrator::{self, Integrator, PhotonMapper, RayCounter};
use crate::core::math::Pcg32;
use crate::core::math::rng::mix64;
use crate::core::render::{Tile, sample_pixel, stratified_sample, tiles};
use crate::core::scene::features::SceneFeatures;
use crate::core::scene::{IntegratorKind, Scene, SceneDoc};
use edit::{Invalidation, classify};
use glam::Vec3;
use rayon::prelude::*;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// How long a session refines.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SessionBudget {
    /// Uniform samples per pixel (the anti-aliasing samples come on top).
    Samples(u32),
    /// Whole passes until this much time has passed since the last restart.
    Time(Duration),
    /// Until stopped.
    Unlimited,
}

#[derive(Clone, Debug)]
pub struct SessionOptions {
    pub budget: SessionBudget,
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// Render the coarse previews (the GUI wants them; the CLI does not).
    pub previews: bool,
    pub tile_size: u32,
    /// Compute the photon-density view (photon integrator only) for each new image.
    pub photon_density: bool,
    /// When the photon integrator traces fresh photon maps between refinement passes.
    pub retrace: PhotonRetrace,
}

/// When the photon integrator traces a fresh, independent pair of photon maps (a new seed)
/// for the next refinement pass. The image is the mean of its passes, so averaging passes
/// made with different maps averages the maps' noise away (the blotches of the global map,
/// the grain of the caustic map); the blur of the k-nearest estimate stays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhotonRetrace {
    /// One photon pass per image: passes differ only in their camera samples.
    Never,
    /// When the refinement passes since the last photon pass took as long as it did (four
    /// times as long with final gathering): about half of the time (a fifth) goes to
    /// photons, whatever the image size.
    Balanced,
    /// Before every refinement pass (for tests).
    EveryPass,
}

impl Default for SessionOptions {
    fn default() -> Self {
        SessionOptions {
            budget: SessionBudget::Unlimited,
            threads: None,
            previews: true,
            tile_size: 32,
            photon_density: false,
            retrace: PhotonRetrace::Balanced,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PassKind {
    #[default]
    Preparing,
    /// A coarse preview with one sample per block of this many pixels.
    Preview(u32),
    /// The full image at one sample per pixel.
    Base,
    AntiAlias,
    /// A further uniform pass: sample index k.
    Refine(u32),
    Done,
}

#[derive(Clone, Debug, Default)]
pub struct Progress {
    pub generation: u64,
    pub pass: PassKind,
    /// Uniform samples per pixel finished.
    pub spp: u32,
    pub elapsed: Duration,
    pub rays_per_second: f64,
    pub remaining: Option<Duration>,
    pub done: bool,
    pub error: Option<String>,
}

/// How many times each stage ran: what makes "an edit redoes only what it touches" testable.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StageRuns {
    pub compile: u32,
    pub camera: u32,
    pub photon_trace: u32,
    /// Fresh photon maps traced between refinement passes (`PhotonRetrace`).
    pub photon_retrace: u32,
    pub estimator: u32,
    pub preview: u32,
    pub base_pass: u32,
    pub edge_mask: u32,
    pub aa_pass: u32,
    pub refine_pass: u32,
    /// Tiles rendered in all passes.
    pub tiles: u64,
}

#[derive(Clone, Debug, Default)]
pub struct SessionStats {
    pub runs: StageRuns,
    /// Every stage skipped, with its reason.
    pub skipped: Vec<String>,
    /// Pixels in the current edge mask.
    pub edge_pixels: usize,
    /// What the scene contains.
    pub features: String,
    /// The integrator's own report (photon counts and timings).
    pub report: Vec<String>,
    pub rays: u64,
    pub estimates: u64,
    pub non_finite: u64,
}

/// A tone-mapped copy of the image.
#[derive(Clone, Debug)]
pub struct Snapshot {
    pub width: u32,
    pub height: u32,
    /// RGBA8, row-major from the top.
    pub rgba: Vec<u8>,
    pub progress: Progress,
}

struct State {
    doc: SceneDoc,
    pending: Option<SceneDoc>,
    stop: bool,
    film: Film,
    /// Sums of the anti-aliasing samples, kept apart so a new threshold can replace them.
    aa: Film,
    /// The one-sample image the edge mask is computed from.
    base: Vec<Vec3>,
    mask: Vec<bool>,
    preview: Vec<Vec3>,
    preview_block: u32,
    progress: Progress,
    stats: SessionStats,
    started: Instant,
    idle: bool,
    /// The photon density each pixel sees, when photon mapping and asked for.
    density: Option<DensityImage>,
}

struct Shared {
    state: Mutex<State>,
    wake: Condvar,
    generation: AtomicU64,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }
}

pub struct Session {
    shared: Arc<Shared>,
    worker: Option<JoinHandle<()>>,
}

/// Where the worker is in the sequence of stages for the current generation.
#[derive(Clone, Copy, Debug, Default)]
struct Steps {
    compiled: bool,
    photons: bool,
    estimator: bool,
    previews_done: usize,
    base_done: bool,
    aa_done: bool,
    refine_next: u32,
}

const PREVIEW_BLOCKS: [u32; 3] = [8, 4, 2];
const AA_STREAM: u64 = 0xaa5a_3b1e;

impl Session {
    /// Starts refining `doc` (relative paths against `base_dir`) on a worker thread.
    pub fn new(doc: SceneDoc, base_dir: PathBuf, options: SessionOptions) -> Session {
        Session::start(doc, None, base_dir, options)
    }

    /// Like `new`, for a scene the caller has already compiled from `doc`.
    pub fn from_compiled(
        doc: SceneDoc,
        scene: Scene,
        base_dir: PathBuf,
        options: SessionOptions,
    ) -> Session {
        Session::start(doc, Some(scene), base_dir, options)
    }

    fn start(
        doc: SceneDoc,
        scene: Option<Scene>,
        base_dir: PathBuf,
        options: SessionOptions,
    ) -> Session {
        let (w, h) = (doc.camera.width, doc.camera.height);
        let shared = Arc::new(Shared {
            state: Mutex::new(State {
                doc: doc.clone(),
                pending: None,
                stop: false,
                film: Film::new(w, h),
                aa: Film::new(w, h),
                base: Vec::new(),
                mask: Vec::new(),
                preview: Vec::new(),
                preview_block: 0,
                progress: Progress::default(),
                stats: SessionStats::default(),
                started: Instant::now(),
                idle: false,
                density: None,
            }),
            wake: Condvar::new(),
            generation: AtomicU64::new(1),
        });
        let worker_shared = shared.clone();
        let worker = std::thread::Builder::new()
            .name("caustic-render".into())
            .spawn(move || {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(options.threads.unwrap_or(0))
                    .thread_name(|i| format!("caustic-worker-{i}"))
                    .start_handler(|_| lower_priority())
                    .build();
                let run =
                    || Worker::new(worker_shared.clone(), doc, scene, base_dir, options).run();
                let outcome = match pool {
                    Ok(pool) => {
                        std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| pool.install(run)))
                    }
                    Err(e) => {
                        let mut st = worker_shared.lock();
                        st.progress.error = Some(format!("cannot start worker threads: {e}"));
                        st.progress.done = true;
                        st.idle = true;
                        Ok(())
                    }
                };
                if let Err(panic) = outcome {
                    let msg = panic
                        .downcast_ref::<String>()
                        .cloned()
                        .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                        .unwrap_or_else(|| "unknown panic".into());
                    let mut st = worker_shared.lock();
                    st.progress.error = Some(format!("the render thread failed: {msg}"));
                    st.progress.done = true;
                    st.idle = true;
                    worker_shared.wake.notify_all();
                }
            })
            .expect("spawn the render thread");
        Session {
            shared,
            worker: Some(worker),
        }
    }

    /// Hands the worker a new document; stale work stops within one tile.
    pub fn update(&self, doc: SceneDoc) {
        let mut st = self.shared.lock();
        self.shared.generation.fetch_add(1, Ordering::SeqCst);
        st.pending = Some(doc);
        st.idle = false;
        st.progress.done = false;
        self.shared.wake.notify_all();
    }

    /// Stops the current work (the image so far stays) until the next `update`.
    pub fn cancel(&self) {
        let mut st = self.shared.lock();
        self.shared.generation.fetch_add(1, Ordering::SeqCst);
        st.pending = None;
        self.shared.wake.notify_all();
    }

    pub fn progress(&self) -> Progress {
        self.shared.lock().progress.clone()
    }

    pub fn stats(&self) -> SessionStats {
        self.shared.lock().stats.clone()
    }

    /// The document the session is rendering (after any pending edit).
    pub fn doc(&self) -> SceneDoc {
        let st = self.shared.lock();
        st.pending.clone().unwrap_or_else(|| st.doc.clone())
    }

    /// The film so far: uniform samples and anti-aliasing samples together.
    pub fn film(&self) -> Film {
        let st = self.shared.lock();
        combined(&st.film, &st.aa)
    }

    /// The photon-density view of the current image (with `SessionOptions::photon_density`
    /// and the photon integrator), once the photon pass has run.
    pub fn photon_density(&self) -> Option<DensityImage> {
        self.shared.lock().density.clone()
    }

    /// The current edge mask (empty before the base pass).
    pub fn edge_mask(&self) -> Vec<bool> {
        self.shared.lock().mask.clone()
    }

    /// A tone-mapped RGBA8 copy of the image: rendered pixels where the base pass has
    /// reached them, the coarse preview elsewhere.
    pub fn snapshot(&self, exposure: f32) -> Snapshot {
        let st = self.shared.lock();
        let film = combined(&st.film, &st.aa);
        let pixels: Vec<Vec3> = film
            .pixels
            .iter()
            .enumerate()
            .map(|(i, p)| {
                if p.count > 0 {
                    p.mean()
                } else {
                    st.preview.get(i).copied().unwrap_or(Vec3::ZERO)
                }
            })
            .collect();
        let rgb = to_srgb8(&pixels, exposure);
        let mut rgba = Vec::with_capacity(pixels.len() * 4);
        for c in rgb.chunks_exact(3) {
            rgba.extend_from_slice(&[c[0], c[1], c[2], 255]);
        }
        Snapshot {
            width: film.width,
            height: film.height,
            rgba,
            progress: st.progress.clone(),
        }
    }

    /// Blocks until the budget is met (or an error), then returns the film.
    pub fn wait(&self) -> Result<Film, String> {
        let mut st = self.shared.lock();
        while !(st.idle && st.pending.is_none()) {
            st = self.shared.wake.wait(st).unwrap_or_else(|p| p.into_inner());
        }
        if let Some(e) = &st.progress.error {
            return Err(e.clone());
        }
        Ok(combined(&st.film, &st.aa))
    }

    /// Waits until the worker has nothing to do (budget met, cancelled, or failed).
    pub fn wait_idle(&self) {
        let mut st = self.shared.lock();
        while !(st.idle && st.pending.is_none()) {
            st = self.shared.wake.wait(st).unwrap_or_else(|p| p.into_inner());
        }
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        {
            let mut st = self.shared.lock();
            st.stop = true;
            self.shared.generation.fetch_add(1, Ordering::SeqCst);
            self.shared.wake.notify_all();
        }
        if let Some(w) = self.worker.take() {
            let _ = w.join();
        }
    }
}

fn combined(film: &Film, aa: &Film) -> Film {
    let mut out = film.clone();
    if aa.pixels.len() == out.pixels.len() {
        for (p, a) in out.pixels.iter_mut().zip(&aa.pixels) {
            p.sum += a.sum;
            p.sum_sq += a.sum_sq;
            p.count += a.count;
        }
    }
    out
}

/// The render thread's own state: the compiled scene and integrator, and how far the
/// current generation has got.
struct Worker {
    shared: Arc<Shared>,
    base_dir: PathBuf,
    options: SessionOptions,
    doc: SceneDoc,
    scene: Option<Scene>,
    maps: Option<Arc<PhotonMaps>>,
    integrator: Option<Box<dyn Integrator>>,
    /// The progressive photon mapper's per-pixel state, when the integrator is SPPM.
    sppm: Option<Sppm>,
    steps: Steps,
    generation: u64,
    /// A uniform pass was interrupted part-way: its samples are in the film for some pixels
    /// only, so the image must restart before it continues.
    film_dirty: bool,
    /// Photon maps traced for this scene so far (the seed of the next ones).
    photon_round: u64,
    /// How long the last photon pass took, and the refinement passes since.
    trace_cost: Duration,
    camera_cost: Duration,
}

impl Worker {
    fn new(
        shared: Arc<Shared>,
        doc: SceneDoc,
        scene: Option<Scene>,
        base_dir: PathBuf,
        options: SessionOptions,
    ) -> Worker {
        let compiled = scene.is_some();
        if let Some(scene) = &scene {
            let mut st = shared.lock();
            st.stats.runs.compile += 1;
            st.stats.features = SceneFeatures::of(scene).summary();
        }
        Worker {
            shared,
            base_dir,
            options,
            doc,
            scene,
            maps: None,
            integrator: None,
            sppm: None,
            steps: Steps {
                compiled,
                refine_next: 1,
                ..Default::default()
            },
            generation: 1,
            film_dirty: false,
            photon_round: 0,
            trace_cost: Duration::ZERO,
            camera_cost: Duration::ZERO,
        }
    }

    fn stale(&self) -> bool {
        self.shared.generation.load(Ordering::SeqCst) != self.generation
    }

    fn run(mut self) {
        let shared = self.shared.clone();
        loop {
            {
                let mut st = shared.lock();
                if st.stop {
                    return;
                }
                if let Some(doc) = st.pending.take() {
                    let inv = classify(&self.doc, &doc);
                    self.generation = self.shared.generation.load(Ordering::SeqCst);
                    self.apply(inv, &doc, &mut st);
                    self.doc = doc.clone();
                    st.doc = doc;
                } else if self.stale() {
                    // Cancelled: keep the image, wait for an edit.
                    self.generation = self.shared.generation.load(Ordering::SeqCst);
                    st.idle = true;
                    st.progress.done = true;
                    shared.wake.notify_all();
                    while st.pending.is_none() && !st.stop {
                        st = shared.wake.wait(st).unwrap_or_else(|p| p.into_inner());
                    }
                    continue;
                }
                if st.progress.done {
                    st.idle = true;
                    shared.wake.notify_all();
                    while st.pending.is_none() && !st.stop {
                        st = shared.wake.wait(st).unwrap_or_else(|p| p.into_inner());
                    }
                    continue;
                }
                st.idle = false;
            }
            if let Err(e) = self.step() {
                let mut st = shared.lock();
                st.progress.error = Some(e);
                st.progress.done = true;
            }
        }
    }

    /// Resets the stages an edit touched.
    fn apply(&mut self, mut inv: Invalidation, doc: &SceneDoc, st: &mut State) {
        if self.film_dirty {
            inv.restart_image = true;
            self.film_dirty = false;
        }
        st.progress.error = None;
        st.progress.done = false;
        st.progress.generation = self.generation;
        if inv.recompile || self.scene.is_none() {
            self.steps = Steps::default();
        } else {
            if inv.camera {
                if let Some(scene) = &mut self.scene {
                    let c = &doc.camera;
                    scene.camera = crate::core::scene::compile::camera_from_doc(c);
                }
                st.stats.runs.camera += 1;
            }
            if let Some(scene) = &mut self.scene {
                scene.settings = doc.render.clone();
                scene.background = Vec3::from(doc.render.background);
            }
            if inv.retrace {
                self.steps.photons = false;
            }
            if inv.retrace || inv.reestimate {
                self.steps.estimator = false;
            }
            if inv.restart_image && self.sppm.is_some() {
                // SPPM's state is the image: start it again.
                self.steps.estimator = false;
            }
            if inv.restart_image {
                self.steps.previews_done = 0;
                self.steps.base_done = false;
                self.steps.aa_done = false;
                self.steps.refine_next = 1;
            }
            if inv.redo_aa {
                self.steps.aa_done = false;
            }
        }
        if inv.restart_image || inv.recompile {
            let (w, h) = (doc.camera.width, doc.camera.height);
            st.film = Film::new(w, h);
            st.aa = Film::new(w, h);
            st.base.clear();
            st.mask.clear();
            st.preview.clear();
            st.preview_block = 0;
            st.progress.spp = 0;
            st.started = Instant::now();
            st.density = None;
        }
        if inv.redo_aa {
            let (w, h) = (st.film.width, st.film.height);
            st.aa = Film::new(w, h);
        }
    }

    /// Runs the next stage of the current generation.
    fn step(&mut self) -> Result<(), String> {
        if !self.steps.compiled {
            self.set_pass(PassKind::Preparing);
            let scene = Scene::compile(&self.doc, &self.base_dir).map_err(|e| e.to_string())?;
            let features = SceneFeatures::of(&scene);
            {
                let mut st = self.shared.lock();
                st.stats.runs.compile += 1;
                st.stats.features = features.summary();
            }
            self.scene = Some(scene);
            self.maps = None;
            self.steps = Steps {
                compiled: true,
                refine_next: 1,
                ..Default::default()
            };
            self.reset_image();
            return Ok(());
        }
        let scene = self.scene.as_ref().expect("compiled");
        if !self.steps.photons {
            if scene.settings.integrator == IntegratorKind::Photon {
                self.set_pass(PassKind::Preparing);
                let t0 = Instant::now();
                let maps = PhotonMaps::build(scene, &PhotonSettings::of(scene));
                self.maps = Some(Arc::new(maps));
                self.photon_round = 1;
                self.trace_cost = t0.elapsed();
                self.camera_cost = Duration::ZERO;
                self.shared.lock().stats.runs.photon_trace += 1;
            }
            self.steps.photons = true;
            self.steps.estimator = false;
            return Ok(());
        }
        if !self.steps.estimator {
            let integ: Box<dyn Integrator> = match (scene.settings.integrator, &self.maps) {
                (IntegratorKind::Photon, Some(maps)) => {
                    Box::new(PhotonMapper::with_maps(scene, maps.clone()))
                }
                // SPPM refines its own per-pixel state; previews use quick Whitted rays.
                (IntegratorKind::Sppm, _) => integrator::create(IntegratorKind::Whitted, scene)?,
                (kind, _) => integrator::create(kind, scene)?,
            };
            self.sppm =
                (scene.settings.integrator == IntegratorKind::Sppm).then(|| Sppm::new(scene));
            let mut st = self.shared.lock();
            st.stats.report = integ.report();
            st.stats.skipped = skips(scene, &st.stats.report);
            st.stats.runs.estimator += 1;
            drop(st);
            self.integrator = Some(integ);
            self.steps.estimator = true;
            return Ok(());
        }
        if self.options.previews && self.steps.previews_done < PREVIEW_BLOCKS.len() {
            let block = PREVIEW_BLOCKS[self.steps.previews_done];
            self.preview_pass(block);
            if !self.stale() {
                self.steps.previews_done += 1;
                self.shared.lock().stats.runs.preview += 1;
            }
            return Ok(());
        }
        if self.sppm.is_some() {
            self.sppm_iteration();
            return Ok(());
        }
        if !self.steps.base_done {
            if self.options.photon_density
                && let (Some(maps), Some(pm)) = (
                    &self.maps,
                    self.integrator.as_deref().and_then(|i| i.photon_mapper()),
                )
            {
                let d = photon_density(scene, maps, pm.settings.k_nearest, pm.settings.max_radius);
                self.shared.lock().density = Some(d);
            }
            self.uniform_pass(0, PassKind::Base);
            if self.stale() {
                self.film_dirty = true;
            } else {
                let mut st = self.shared.lock();
                st.base = st.film.image();
                st.stats.runs.base_pass += 1;
                st.progress.spp = 1;
                drop(st);
                self.steps.base_done = true;
            }
            return Ok(());
        }
        if !self.steps.aa_done {
            self.aa_pass();
            if !self.stale() {
                self.steps.aa_done = true;
            }
            return Ok(());
        }
        let k = self.steps.refine_next;
        if self.budget_met(k) {
            let mut st = self.shared.lock();
            st.progress.done = true;
            st.progress.pass = PassKind::Done;
            st.progress.remaining = Some(Duration::ZERO);
            return Ok(());
        }
        self.retrace_if_due();
        let t0 = Instant::now();
        self.uniform_pass(k, PassKind::Refine(k));
        self.camera_cost += t0.elapsed();
        if self.stale() {
            self.film_dirty = true;
        } else {
            let mut st = self.shared.lock();
            st.stats.runs.refine_pass += 1;
            st.progress.spp = k + 1;
            drop(st);
            self.steps.refine_next += 1;
        }
        Ok(())
    }

    /// Traces fresh photon maps (the next seed) for the next refinement pass when the
    /// schedule says so, and puts an estimator over them in place.
    fn retrace_if_due(&mut self) {
        let scene = self.scene.as_ref().expect("compiled");
        let due = match self.options.retrace {
            PhotonRetrace::Never => false,
            PhotonRetrace::Balanced => {
                // Read directly, the maps' noise is the image's; behind a final gather it is
                // one bounce away and matters less than camera samples.
                let camera_share = if scene.settings.final_gather > 0 {
                    4
                } else {
                    1
                };
                self.camera_cost >= self.trace_cost * camera_share
            }
            PhotonRetrace::EveryPass => true,
        };
        if !due || self.maps.is_none() || scene.settings.integrator != IntegratorKind::Photon {
            return;
        }
        let mut settings = PhotonSettings::of(scene);
        settings.seed = mix64(settings.seed ^ mix64(self.photon_round));
        let t0 = Instant::now();
        let maps = Arc::new(PhotonMaps::build(scene, &settings));
        self.trace_cost = t0.elapsed();
        self.camera_cost = Duration::ZERO;
        self.photon_round += 1;
        self.integrator = Some(Box::new(PhotonMapper::with_maps(scene, maps.clone())));
        self.maps = Some(maps);
        self.shared.lock().stats.runs.photon_retrace += 1;
    }

    /// One SPPM iteration (camera pass, photon pass, update), then the new estimate.
    fn sppm_iteration(&mut self) {
        let done = self.sppm.as_ref().map_or(0, |s| s.iterations);
        if self.budget_met(done) {
            let mut st = self.shared.lock();
            st.progress.done = true;
            st.progress.pass = PassKind::Done;
            return;
        }
        self.set_pass(if done == 0 {
            PassKind::Base
        } else {
            PassKind::Refine(done)
        });
        let scene = self.scene.as_ref().expect("compiled");
        let sppm = self.sppm.as_mut().expect("sppm state");
        let counter = sppm.iterate(scene);
        if self.shared.generation.load(Ordering::SeqCst) != self.generation {
            return;
        }
        let film = sppm.film();
        let iterations = sppm.iterations;
        let mut st = self.shared.lock();
        st.film = film;
        st.aa = Film::new(st.film.width, st.film.height);
        st.progress.spp = iterations;
        st.stats.rays += counter.rays;
        st.stats.estimates += counter.estimates;
        if iterations == 1 {
            st.stats.runs.base_pass += 1;
            st.base = st.film.image();
            if !st
                .stats
                .skipped
                .iter()
                .any(|s| s.starts_with("anti-aliasing pass"))
            {
                st.stats
                    .skipped
                    .push("anti-aliasing pass (SPPM jitters every iteration)".into());
            }
        } else {
            st.stats.runs.refine_pass += 1;
        }
        let secs = st.started.elapsed().as_secs_f64().max(1e-9);
        st.progress.elapsed = st.started.elapsed();
        st.progress.rays_per_second = st.stats.rays as f64 / secs;
    }

    fn reset_image(&self) {
        let mut st = self.shared.lock();
        let (w, h) = (self.doc.camera.width, self.doc.camera.height);
        st.film = Film::new(w, h);
        st.aa = Film::new(w, h);
        st.base.clear();
        st.mask.clear();
        st.preview.clear();
        st.progress.spp = 0;
        st.started = Instant::now();
    }

    fn budget_met(&self, next_sample: u32) -> bool {
        let st = self.shared.lock();
        match self.options.budget {
            SessionBudget::Samples(n) => next_sample >= n.max(1),
            SessionBudget::Time(t) => st.started.elapsed() >= t,
            SessionBudget::Unlimited => false,
        }
    }

    fn set_pass(&self, pass: PassKind) {
        let mut st = self.shared.lock();
        st.progress.pass = pass;
        st.progress.elapsed = st.started.elapsed();
    }

    /// Renders `tiles` with `f(tile, counter) -> pixel sums`, writing each finished tile into
    /// the shared state with `store`; stops at the first tile of a stale generation.
    fn run_tiles<F, S>(&self, tiles: &[Tile], f: F, store: S)
    where
        F: Fn(&Tile, &mut RayCounter) -> Vec<PixelSum> + Sync,
        S: Fn(&mut State, &Tile, &[PixelSum]) + Sync,
    {
        tiles.par_iter().for_each(|tile| {
            if self.stale() {
                return;
            }
            let mut counter = RayCounter::default();
            let out = f(tile, &mut counter);
            if self.stale() {
                return;
            }
            let mut st = self.shared.lock();
            store(&mut st, tile, &out);
            st.stats.runs.tiles += 1;
            st.stats.rays += counter.rays;
            st.stats.estimates += counter.estimates;
            st.stats.non_finite += counter.non_finite;
            let secs = st.started.elapsed().as_secs_f64().max(1e-9);
            st.progress.elapsed = st.started.elapsed();
            st.progress.rays_per_second = st.stats.rays as f64 / secs;
        });
    }

    fn preview_pass(&self, block: u32) {
        self.set_pass(PassKind::Preview(block));
        let scene = self.scene.as_ref().expect("compiled");
        let integ = self.integrator.as_deref().expect("estimator");
        let (w, h) = (scene.camera.width, scene.camera.height);
        let seed = scene.settings.seed ^ 0x9e37_79b9;
        {
            let mut st = self.shared.lock();
            if st.preview.len() != (w * h) as usize {
                st.preview = vec![Vec3::ZERO; (w * h) as usize];
            }
            st.preview_block = block;
        }
        let list = tiles(w, h, self.options.tile_size.max(block) / block * block);
        self.run_tiles(
            &list,
            |t, counter| {
                let mut out = Vec::new();
                for by in (t.y0..t.y1).step_by(block as usize) {
                    for bx in (t.x0..t.x1).step_by(block as usize) {
                        let (cx, cy) = ((bx + block / 2).min(w - 1), (by + block / 2).min(h - 1));
                        let mut rng = Pcg32::for_sample(seed, (cy * w + cx) as u64, block as u64);
                        let l = sample_pixel(
                            scene,
                            integ,
                            cx,
                            cy,
                            glam::Vec2::splat(0.5),
                            &mut rng,
                            counter,
                        );
                        out.push(PixelSum {
                            sum: l,
                            sum_sq: l * l,
                            count: 1,
                        });
                    }
                }
                out
            },
            |st, t, out| {
                let mut k = 0;
                for by in (t.y0..t.y1).step_by(block as usize) {
                    for bx in (t.x0..t.x1).step_by(block as usize) {
                        let l = out[k].sum;
                        k += 1;
                        for y in by..(by + block).min(t.y1) {
                            for x in bx..(bx + block).min(t.x1) {
                                st.preview[(y * w + x) as usize] = l;
                            }
                        }
                    }
                }
            },
        );
    }

    /// Adds uniform (stratified) sample `k` to every pixel.
    fn uniform_pass(&self, k: u32, pass: PassKind) {
        self.set_pass(pass);
        let scene = self.scene.as_ref().expect("compiled");
        let integ = self.integrator.as_deref().expect("estimator");
        let (w, h) = (scene.camera.width, scene.camera.height);
        let seed = scene.settings.seed;
        let list = tiles(w, h, self.options.tile_size);
        self.run_tiles(
            &list,
            |t, counter| {
                let mut out = Vec::with_capacity(((t.x1 - t.x0) * (t.y1 - t.y0)) as usize);
                for y in t.y0..t.y1 {
                    for x in t.x0..t.x1 {
                        let (j, mut rng) = stratified_sample(seed, (y * w + x) as u64, k as u64);
                        let l = sample_pixel(scene, integ, x, y, j, &mut rng, counter);
                        out.push(PixelSum {
                            sum: l,
                            sum_sq: l * l,
                            count: 1,
                        });
                    }
                }
                out
            },
            |st, t, out| {
                let mut i = 0;
                for y in t.y0..t.y1 {
                    for x in t.x0..t.x1 {
                        let p = st.film.pixel_mut(x, y);
                        p.sum += out[i].sum;
                        p.sum_sq += out[i].sum_sq;
                        p.count += 1;
                        i += 1;
                    }
                }
            },
        );
    }

    /// The edge mask from the one-sample image, then four quadrant samples per edge pixel.
    fn aa_pass(&self) {
        self.set_pass(PassKind::AntiAlias);
        let scene = self.scene.as_ref().expect("compiled");
        let integ = self.integrator.as_deref().expect("estimator");
        let (w, h) = (scene.camera.width, scene.camera.height);
        let mask = {
            let mut st = self.shared.lock();
            let mask = edge_mask(&st.base, w, h, scene.settings.aa_threshold);
            st.stats.edge_pixels = mask.iter().filter(|&&m| m).count();
            st.stats.runs.edge_mask += 1;
            st.mask = mask.clone();
            st.stats
                .skipped
                .retain(|s| !s.starts_with("anti-aliasing pass"));
            if st.stats.edge_pixels == 0 {
                st.stats
                    .skipped
                    .push("anti-aliasing pass (the edge mask is empty)".into());
                return;
            }
            mask
        };
        let seed = scene.settings.seed ^ AA_STREAM;
        let list = tiles(w, h, self.options.tile_size);
        self.run_tiles(
            &list,
            |t, counter| {
                let mut out = Vec::new();
                for y in t.y0..t.y1 {
                    for x in t.x0..t.x1 {
                        let i = (y * w + x) as usize;
                        let mut px = PixelSum::default();
                        if mask[i] {
                            for q in 0..4 {
                                let mut rng = Pcg32::for_sample(seed, i as u64, q as u64);
                                let j = quadrant_jitter(q, rng.next_2d());
                                px.add(sample_pixel(scene, integ, x, y, j, &mut rng, counter));
                            }
                        }
                        out.push(px);
                    }
                }
                out
            },
            |st, t, out| {
                let mut i = 0;
                for y in t.y0..t.y1 {
                    for x in t.x0..t.x1 {
                        *st.aa.pixel_mut(x, y) = out[i];
                        i += 1;
                    }
                }
            },
        );
        if !self.stale() {
            self.shared.lock().stats.runs.aa_pass += 1;
        }
    }
}

/// Stages that cannot contribute to this scene, with the reason.
fn skips(scene: &Scene, report: &[String]) -> Vec<String> {
    let f = SceneFeatures::of(scene);
    let mut v: Vec<String> = report
        .iter()
        .filter_map(|l| l.strip_prefix("skipped: ").map(str::to_string))
        .collect();
    if matches!(
        scene.settings.integrator,
        IntegratorKind::Whitted | IntegratorKind::Path
    ) {
        v.push(format!(
            "photon tracing (the {} integrator does not use photons)",
            scene.settings.integrator.name()
        ));
    }
    if !f.area_lights {
        v.push("area-light sampling (no emissive spheres or triangles)".into());
    }
    if !f.textures {
        v.push("texture lookups (no textures)".into());
    }
    if !f.unbounded {
        v.push("unbounded-object tests (no planes or unclipped quadrics)".into());
    }
    v
}

/// Render workers run at a lower scheduling priority than the thread that created the
/// session, so a window stays responsive while every core renders (Linux nice values are
/// per thread).
fn lower_priority() {
    #[cfg(target_os = "linux")]
    // SAFETY: nice() only changes the calling thread's scheduling priority.
    unsafe {
        libc::nice(5);
    }
}
