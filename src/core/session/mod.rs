//! The progressive render session that the GUI and the CLI both drive. A worker thread
//! refines the image pass by pass (coarse previews of 8, 4 and 2 pixel blocks, the full image
//! at one sample, the adaptive anti-aliasing pass, then stratified passes until the budget is
//! met, or an integrator's own iterations), each pass as tiles on a rayon pool. An edit
//! (`update`) bumps a generation number; work of an older generation stops within a tile,
//! and only the stages the edit touched run again. Snapshots of the image can be taken at
//! any time without stopping the workers.
//!
//! `options` (what it is asked), `progress` (what it tells), `handle` (the `Session` callers
//! hold), `state` (what the handle and the thread share), `worker` (the thread's stage
//! machine) and `passes` (the passes over tiles).

mod handle;
pub mod options;
mod passes;
pub mod progress;
mod state;
mod worker;

pub use crate::core::render::Budget;
pub use handle::Session;
pub use options::{ChangeNotifier, SessionOptions};
pub use progress::{PassKind, PixelInfo, Progress, SessionStats, Snapshot, StageRuns};
