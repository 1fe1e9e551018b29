//! The session handle the GUI and the CLI hold: it starts the render thread, hands it edits,
//! cancels, and reads progress, stats and images without stopping the workers.

use super::options::SessionOptions;
use super::progress::{PixelInfo, Progress, SessionStats, Snapshot};
use super::state::{Shared, State};
use super::worker::Worker;
use crate::core::color::to_srgba8;
use crate::core::film::Film;
use crate::core::integrator::DensityImage;
use crate::core::render::Budget;
use crate::core::scene::{Scene, SceneDoc};
use glam::Vec3;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;

pub struct Session {
    shared: Arc<Shared>,
    worker: Option<JoinHandle<()>>,
}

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
        let shared = Arc::new(Shared {
            state: Mutex::new(State::new(doc.clone(), options.budget)),
            wake: Condvar::new(),
            generation: AtomicU64::new(1),
            on_change: options.on_change.clone(),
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
                    drop(st);
                    worker_shared.changed();
                }
            })
            .expect("spawn the render thread");
        Session { shared, worker: Some(worker) }
    }

    /// Hands the worker a new document; stale work stops within one tile.
    pub fn update(&self, doc: SceneDoc) {
        let mut st = self.shared.lock();
        self.shared.generation.fetch_add(1, Ordering::SeqCst);
        st.pending = Some(doc);
        st.idle = false;
        st.progress.done = false;
        // An edit asks for a new image: a held render goes on (its paused time left out).
        if let Some(t) = st.paused_since.take() {
            st.started += t.elapsed();
        }
        st.progress.paused = false;
        self.shared.wake.notify_all();
    }

    /// Holds the render: no tile starts (an integrator's own iteration finishes first) and
    /// the clock stands still, until `resume` or an edit.
    pub fn pause(&self) {
        let mut st = self.shared.lock();
        if st.paused_since.is_none() {
            st.paused_since = Some(std::time::Instant::now());
        }
        st.progress.paused = true;
    }

    /// Lets a held render go on; after a `cancel`, or a budget met, goes on refining if the
    /// budget allows more.
    pub fn resume(&self) {
        let mut st = self.shared.lock();
        if let Some(t) = st.paused_since.take() {
            st.started += t.elapsed();
        }
        st.progress.paused = false;
        self.go_on_if_allowed(&mut st);
        self.shared.wake.notify_all();
    }

    /// Changes when the render stops (a sample count, a time, or never). A render that had
    /// stopped at a smaller budget goes on.
    pub fn set_budget(&self, budget: Budget) {
        let mut st = self.shared.lock();
        st.budget = budget;
        self.go_on_if_allowed(&mut st);
        self.shared.wake.notify_all();
    }

    /// The budget the render stops at.
    pub fn budget(&self) -> Budget {
        self.shared.lock().budget
    }

    fn go_on_if_allowed(&self, st: &mut State) {
        let stopped = st.progress.done && st.pending.is_none() && st.progress.error.is_none();
        if stopped && st.paused_since.is_none() && !st.budget.met(st.progress.spp, st.elapsed()) {
            st.resume = true;
            st.idle = false;
        }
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
        self.shared.lock().combined()
    }

    /// The photon-density view of the current image (with `SessionOptions::photon_density`
    /// and an integrator with photon maps), once the photon pass has run.
    pub fn photon_density(&self) -> Option<DensityImage> {
        self.shared.lock().density.clone()
    }

    /// Pixel (x, y) of the current image (None outside it).
    pub fn pixel(&self, x: u32, y: u32) -> Option<PixelInfo> {
        let st = self.shared.lock();
        let (w, h) = (st.film.width, st.film.height);
        if x >= w || y >= h {
            return None;
        }
        let i = (y * w + x) as usize;
        let samples = st.combined_pixel(i);
        let aa = st.aa.pixels.get(i).copied().unwrap_or_default();
        let density = st
            .density
            .as_ref()
            .and_then(|d| (d.width == w && d.height == h).then(|| (d.caustic[i], d.global[i])));
        Some(PixelInfo {
            samples,
            aa_samples: aa.count,
            edge: st.mask.get(i).copied().unwrap_or(false),
            density,
        })
    }

    /// The estimated relMSE of the image (`noise::estimated_rel_mse` of its uniform
    /// samples; the anti-aliasing samples are outside the pixels' sequences).
    pub fn noise_estimate(&self) -> Option<f64> {
        crate::core::noise::rel_mse_of(&self.pixel_errors())
    }

    /// Each pixel's uniform samples so far (row-major).
    pub fn film_counts(&self) -> Vec<u32> {
        self.shared.lock().film.pixels.iter().map(|p| p.count).collect()
    }

    /// Each pixel's estimated share of relMSE (`noise::pixel_errors`; None below two
    /// samples), row-major: computed once per sample count, from a copy of the film taken
    /// under the lock and read outside it, so a viewer drawing the overlay every frame
    /// neither repeats the work nor holds the render threads.
    pub fn pixel_errors(&self) -> super::state::PixelErrors {
        let cached = self.shared.lock().cached_pixel_errors();
        cached.unwrap_or_else(|(key, film)| self.store_pixel_errors(key, &film))
    }

    /// Computes the per-pixel errors of `film` (unlocked) and keeps them for `key`
    /// (generation, spp) if the render is still there.
    fn store_pixel_errors(&self, key: (u64, u32), film: &Film) -> super::state::PixelErrors {
        let errors = std::sync::Arc::new(crate::core::noise::pixel_errors(film));
        let mut st = self.shared.lock();
        if (st.progress.generation, st.progress.spp) == key {
            st.pixel_errors = Some((key, errors.clone()));
        }
        errors
    }

    /// The pixels the last adaptive pass sampled (empty when no pass was adaptive).
    pub fn adaptive_mask(&self) -> Vec<bool> {
        self.shared.lock().sampled.clone()
    }

    /// The current edge mask (empty before the base pass).
    pub fn edge_mask(&self) -> Vec<bool> {
        self.shared.lock().mask.clone()
    }

    /// A tone-mapped RGBA8 copy of the image (rendered pixels where the base pass has
    /// reached them, the coarse preview elsewhere), its linear means, and the estimated
    /// relMSE of its samples (`noise::estimated_rel_mse`, computed once per sample count).
    /// All from one look under the lock, so they agree with each other and the progress.
    pub fn snapshot(&self, exposure: f32) -> Snapshot {
        // Only the means (and once per sample count a copy of the uniform samples, for the
        // noise) are read under the lock (the render threads wait on it to add their
        // tiles); the rest comes after.
        let (width, height, linear, errors, progress) = {
            let st = self.shared.lock();
            let n = st.film.pixels.len();
            let linear: Vec<Vec3> = (0..n)
                .map(|i| {
                    let p = st.combined_pixel(i);
                    if p.count > 0 {
                        p.mean()
                    } else {
                        st.preview.get(i).copied().unwrap_or(Vec3::ZERO)
                    }
                })
                .collect();
            // The anti-aliasing samples are outside the pixels' numbered sequences.
            (st.film.width, st.film.height, linear, st.cached_pixel_errors(), st.progress.clone())
        };
        let errors = errors.unwrap_or_else(|(key, film)| self.store_pixel_errors(key, &film));
        let noise = crate::core::noise::rel_mse_of(&errors);
        let rgba = to_srgba8(&linear, exposure);
        Snapshot { width, height, rgba, linear, noise, progress }
    }

    /// Blocks until the budget is met (or an error), then returns the film.
    pub fn wait(&self) -> Result<Film, String> {
        let st = self.wait_for_idle();
        if let Some(e) = &st.progress.error {
            return Err(e.clone());
        }
        Ok(st.combined())
    }

    /// Waits until the worker has nothing to do (budget met, cancelled, paused, or failed).
    pub fn wait_idle(&self) {
        drop(self.wait_for_idle());
    }

    fn wait_for_idle(&self) -> std::sync::MutexGuard<'_, State> {
        let mut st = self.shared.lock();
        while !(st.idle && st.pending.is_none()) {
            st = self.shared.wake.wait(st).unwrap_or_else(|p| p.into_inner());
        }
        st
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
