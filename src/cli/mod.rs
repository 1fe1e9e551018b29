//! The command line: `caustic render`, and (until the GUI lands) a default-scene render when
//! run without a subcommand.

/// `println!` that ignores a closed stdout (`caustic render ... | head -1` must not panic).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($arg)*);
    }};
}

pub mod bench;
pub mod compare;
pub mod plot;
pub mod render;

use clap::{Parser, Subcommand};
use std::path::PathBuf;

#[derive(Parser, Debug)]
#[command(
    name = "caustic",
    version,
    about = "A progressive, physically based ray tracer"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// A scene to open in the app (without a subcommand).
    pub scene: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a scene file to a PNG (sRGB) or EXR (linear) image.
    Render(render::RenderArgs),
    /// Print relMSE, RMSE, MAPE and the non-finite count of an image against a reference.
    Compare(compare::CompareArgs),
    /// Benchmarks: `bench error` (error against render time per integrator).
    #[command(subcommand)]
    Bench(bench::BenchCommand),
}

/// Runs the command line; returns the process exit code.
pub fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Some(Command::Render(args)) => render::run(&args),
        Some(Command::Compare(args)) => compare::run(&args),
        Some(Command::Bench(cmd)) => bench::run(&cmd),
        None => open_app(cli.scene),
    }
}

#[cfg(feature = "gui")]
fn open_app(scene: Option<PathBuf>) -> Result<(), String> {
    crate::app::run(scene)
}

/// Without the GUI feature, no subcommand renders the default scene to a PNG.
#[cfg(not(feature = "gui"))]
fn open_app(scene: Option<PathBuf>) -> Result<(), String> {
    let args = render::RenderArgs {
        scene,
        output: PathBuf::from("caustic-default.png"),
        ..render::RenderArgs::defaults()
    };
    render::run(&args)
}
