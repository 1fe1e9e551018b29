//! caustic: a progressive, physically based ray tracer. The renderer lives in [`core`]; the
//! command line in [`cli`].

pub mod cli;
pub mod core;
