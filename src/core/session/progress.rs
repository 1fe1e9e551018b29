//! What a session tells its callers: the pass it is in, how far it has got, how many times
//! each stage ran, what it skipped, and tone-mapped snapshots of the image.

use crate::core::film::PixelSum;
use crate::core::integrator::{Report, Skip};
use glam::Vec3;
use std::time::Duration;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PassKind {
    #[default]
    Preparing,
    /// A coarse preview with one sample per block of this many pixels.
    Preview(u32),
    /// The full image at one sample per pixel (or the first iteration).
    Base,
    AntiAlias,
    /// A further uniform pass (or iteration): sample index k.
    Refine(u32),
    Done,
}

#[derive(Clone, Debug, Default)]
pub struct Progress {
    pub generation: u64,
    pub pass: PassKind,
    /// Uniform samples per pixel (or iterations) finished.
    pub spp: u32,
    pub elapsed: Duration,
    pub rays_per_second: f64,
    pub remaining: Option<Duration>,
    pub done: bool,
    /// Held by `Session::pause` (elapsed time stands still meanwhile).
    pub paused: bool,
    pub error: Option<String>,
}

impl Progress {
    /// Finished, or held by the user: a viewer can stop drawing frames. (Tiles already being
    /// shaded when a pause came still land; `SessionOptions::on_change` tells of them.)
    pub fn idle(&self) -> bool {
        self.done || self.paused
    }
}

/// How many times each stage ran: what makes "an edit redoes only what it touches" testable.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StageRuns {
    pub compile: u32,
    pub camera: u32,
    /// The integrator's view-independent state built (photon maps traced, SPPM's pixel
    /// statistics started); integrators with none do not count.
    pub prepare: u32,
    /// That state redrawn between uniform passes (fresh photon maps, `RefreshSchedule`).
    pub refresh: u32,
    /// The integrator's estimate settings taken (after each prepare, and after edits of k,
    /// the kernel, the depth...).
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
    pub skipped: Vec<Skip>,
    /// Pixels in the current edge mask.
    pub edge_pixels: usize,
    /// The share of the pixels the last adaptive pass sampled (None: no pass was adaptive).
    pub adaptive_share: Option<f32>,
    /// What the scene contains.
    pub features: String,
    /// The scene's textures: files, memory and build time (None: no texture).
    pub textures: Option<crate::core::scene::TextureSummary>,
    /// The integrator's own report (photon counts and timings, its skips).
    pub report: Report,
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
    /// The linear pixel means the RGBA shows (the preview's where no sample is in yet).
    pub linear: Vec<Vec3>,
    /// `noise::estimated_rel_mse` of the samples (None before two samples a pixel).
    pub noise: Option<f64>,
    pub progress: Progress,
}

/// What the session knows of one pixel: the viewer's pixel inspector.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PixelInfo {
    /// Uniform and anti-aliasing samples together.
    pub samples: PixelSum,
    /// Of those, the anti-aliasing pass's.
    pub aa_samples: u32,
    /// The pixel is in the edge mask.
    pub edge: bool,
    /// Photons per m^2 of the caustic and the global map seen there (integrators with
    /// photon maps, once traced).
    pub density: Option<(f32, f32)>,
}

impl PixelInfo {
    /// The pixel's value: the mean of its samples (linear RGB).
    pub fn mean(&self) -> Vec3 {
        self.samples.mean()
    }

    /// The standard error of that mean per channel, from the samples' second moment (None
    /// with fewer than two samples).
    pub fn standard_error(&self) -> Option<Vec3> {
        self.samples.mean_variance().map(|v| v.map(f32::sqrt))
    }
}
