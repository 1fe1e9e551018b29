//! The state the render thread shares with the session handle: the image, the edge mask,
//! the previews, progress and stats, behind one mutex, and the generation counter that
//! tells the workers their work has gone stale.

use super::progress::{Progress, SessionStats};
use crate::core::film::{Film, PixelSum};
use crate::core::integrator::{DensityImage, RayCounter};
use crate::core::render::Budget;
use crate::core::scene::SceneDoc;
use glam::Vec3;
use std::sync::atomic::AtomicU64;
use std::sync::{Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

/// Each pixel's estimated share of relMSE (`noise::pixel_errors`), shared with viewers.
pub type PixelErrors = std::sync::Arc<Vec<Option<f32>>>;

pub(super) struct State {
    pub doc: SceneDoc,
    pub pending: Option<SceneDoc>,
    pub stop: bool,
    pub film: Film,
    /// Sums of the anti-aliasing samples, kept apart so a new threshold can replace them.
    pub aa: Film,
    /// The one-sample image the edge mask is computed from.
    pub base: Vec<Vec3>,
    pub mask: Vec<bool>,
    pub preview: Vec<Vec3>,
    /// The base pass's own samples of the pixels the previews sampled (count 0 elsewhere):
    /// a preview takes its block's centre pixel's first uniform sample, so the base pass
    /// reuses it instead of tracing it again (a third of a one-sample image).
    pub preview_samples: Vec<PixelSum>,
    pub progress: Progress,
    pub stats: SessionStats,
    pub started: Instant,
    pub idle: bool,
    /// When the render stops: the options' budget, changed by `Session::set_budget`.
    pub budget: Budget,
    /// Since when the user has held the render (`Session::pause`); no tile starts meanwhile.
    pub paused_since: Option<Instant>,
    /// The worker is asked to go on after it stopped (a larger budget, a resume).
    pub resume: bool,
    /// The photon density each pixel sees, when asked for and the integrator has photons.
    pub density: Option<DensityImage>,
    /// The pixels the last adaptive pass sampled (empty before the first).
    pub sampled: Vec<bool>,
    /// The per-pixel errors at (generation, spp), for the error overlay: computed once per
    /// sample count, not once per frame.
    pub pixel_errors: Option<((u64, u32), PixelErrors)>,
}

impl State {
    /// The per-pixel errors of the current film if they are kept for its sample count, else
    /// the key to keep them under and a copy of the film to compute them from (unlocked).
    pub fn cached_pixel_errors(&self) -> Result<PixelErrors, ((u64, u32), Film)> {
        let key = (self.progress.generation, self.progress.spp);
        match &self.pixel_errors {
            Some((k, e)) if *k == key => Ok(e.clone()),
            _ => Err((key, self.film.clone())),
        }
    }

    pub fn new(doc: SceneDoc, budget: Budget) -> State {
        let (w, h) = (doc.camera.width, doc.camera.height);
        State {
            doc,
            pending: None,
            stop: false,
            film: Film::new(w, h),
            aa: Film::new(w, h),
            base: Vec::new(),
            mask: Vec::new(),
            preview: Vec::new(),
            preview_samples: Vec::new(),
            progress: Progress::default(),
            stats: SessionStats::default(),
            started: Instant::now(),
            idle: false,
            budget,
            paused_since: None,
            resume: false,
            density: None,
            sampled: Vec::new(),
            pixel_errors: None,
        }
    }

    /// A fresh image of `w` x `h`: no samples, no mask, no preview, the clock restarted.
    pub fn restart_image(&mut self, w: u32, h: u32) {
        self.film = Film::new(w, h);
        self.aa = Film::new(w, h);
        self.base.clear();
        self.mask.clear();
        self.preview.clear();
        self.preview_samples.clear();
        self.sampled.clear();
        self.stats.adaptive_share = None;
        self.progress.spp = 0;
        self.started = Instant::now();
        if self.paused_since.is_some() {
            self.paused_since = Some(self.started);
        }
    }

    /// The uniform samples and the anti-aliasing samples together.
    pub fn combined(&self) -> Film {
        let mut out = self.film.clone();
        for (i, p) in out.pixels.iter_mut().enumerate() {
            *p = self.combined_pixel(i);
        }
        out
    }

    /// Pixel `i`'s uniform and anti-aliasing samples together.
    #[inline]
    pub fn combined_pixel(&self, i: usize) -> PixelSum {
        let mut p = self.film.pixels[i];
        if self.aa.pixels.len() == self.film.pixels.len() {
            p.merge(&self.aa.pixels[i]);
        }
        p
    }

    /// Render time of the current image, paused time left out.
    pub fn elapsed(&self) -> Duration {
        let paused = self.paused_since.map_or(Duration::ZERO, |t| t.elapsed());
        self.started.elapsed().saturating_sub(paused)
    }

    /// Counts `work` into the stats and updates the progress figures (elapsed time, rays
    /// per second).
    pub fn count(&mut self, work: &RayCounter) {
        self.stats.rays += work.rays;
        self.stats.estimates += work.estimates;
        self.stats.non_finite += work.non_finite;
        self.progress.elapsed = self.elapsed();
        let secs = self.progress.elapsed.as_secs_f64().max(1e-9);
        self.progress.rays_per_second = self.stats.rays as f64 / secs;
    }
}

pub(super) struct Shared {
    pub state: Mutex<State>,
    pub wake: Condvar,
    pub generation: AtomicU64,
    pub on_change: Option<super::options::ChangeNotifier>,
}

impl Shared {
    pub fn lock(&self) -> MutexGuard<'_, State> {
        self.state.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Tells the caller's `SessionOptions::on_change` that the image or progress changed.
    pub fn changed(&self) {
        if let Some(notify) = &self.on_change {
            (notify.0)();
        }
    }
}
