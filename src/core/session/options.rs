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
        }
    }
}
