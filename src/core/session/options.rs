//! What a session is asked to do: its budget, threads, previews, tiles and overlays.

use crate::core::integrator::RefreshSchedule;
use crate::core::render::Budget;

#[derive(Clone, Debug)]
pub struct SessionOptions {
    /// When the render stops at first (`Session::set_budget` changes it).
    pub budget: Budget,
    /// Worker threads (None: all cores).
    pub threads: Option<usize>,
    /// Render the coarse previews (the GUI wants them; the CLI does not).
    pub previews: bool,
    pub tile_size: u32,
    /// Compute the photon-density view (integrators with photon maps) for each new image.
    pub photon_density: bool,
    /// When integrators with view-independent random state (photon maps) redraw it between
    /// uniform passes.
    pub refresh: RefreshSchedule,
    /// Called from the render threads whenever the image or the progress changed (a tile
    /// stored, a pass or an iteration done, the render finished, held or failed): a viewer
    /// that draws no frames while the render is idle wakes on it.
    pub on_change: Option<ChangeNotifier>,
}

/// A callback for `SessionOptions::on_change`.
#[derive(Clone)]
pub struct ChangeNotifier(pub std::sync::Arc<dyn Fn() + Send + Sync>);

impl std::fmt::Debug for ChangeNotifier {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ChangeNotifier")
    }
}

impl Default for SessionOptions {
    fn default() -> Self {
        SessionOptions {
            budget: Budget::Unlimited,
            threads: None,
            previews: true,
            tile_size: 32,
            photon_density: false,
            refresh: RefreshSchedule::Balanced,
            on_change: None,
        }
    }
}
