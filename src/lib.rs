//! caustic: a progressive, physically based ray tracer. The renderer lives in [`core`]; the
//! command line in [`cli`]; the desktop app in `app` (feature `gui`).

#[cfg(feature = "gui")]
pub mod app;
pub mod cli;
pub mod core;
