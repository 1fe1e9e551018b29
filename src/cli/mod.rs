//! The command line: `caustic render`, `compare` and `bench`; without a subcommand it opens
//! the app (on a scene file, if one is given), or, built without the `gui` feature, renders
//! the scene (the built-in default one if none is given) to `caustic-default.png`.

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
    about = "A progressive, physically based ray tracer",
    args_conflicts_with_subcommands = true
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    /// A scene to open in the app (without a subcommand).
    pub scene: Option<PathBuf>,
    /// A reference image (EXR or PNG, the scene's size) for the app's comparison views.
    #[arg(long, value_name = "IMAGE")]
    pub reference: Option<PathBuf>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Render a scene file to a PNG (sRGB) or EXR (linear) image.
    Render(render::RenderArgs),
    /// Print relMSE, RMSE, MAPE and the non-finite count of an image against a reference.
    Compare(compare::CompareArgs),
    /// Benchmarks: `bench error`, `edit`, `stress`, `raycast` and `photons`.
    #[command(subcommand)]
    Bench(bench::BenchCommand),
}

/// Runs the command line; an error is the message `main` prints before exiting with status 1.
pub fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Some(Command::Render(args)) => render::run(&args),
        Some(Command::Compare(args)) => compare::run(&args),
        Some(Command::Bench(cmd)) => bench::run(&cmd),
        None => open_app(cli.scene, cli.reference),
    }
}

/// The integrator a command-line flag names, or an error that names the flag and lists the
/// integrators there are.
pub fn parse_integrator(
    flag: &str,
    name: &str,
) -> Result<crate::core::scene::IntegratorKind, String> {
    use crate::core::scene::IntegratorKind;
    IntegratorKind::parse(name.trim()).ok_or_else(|| {
        let names: Vec<&str> = IntegratorKind::ALL.iter().map(|k| k.name()).collect();
        format!("{flag}: unknown integrator {name:?} (expected one of {})", names.join(", "))
    })
}

#[cfg(feature = "gui")]
fn open_app(scene: Option<PathBuf>, reference: Option<PathBuf>) -> Result<(), String> {
    crate::app::run(scene, reference)
}

/// Without the GUI feature, no subcommand renders the scene given (or the built-in default
/// one) to `caustic-default.png`.
#[cfg(not(feature = "gui"))]
fn open_app(scene: Option<PathBuf>, reference: Option<PathBuf>) -> Result<(), String> {
    if reference.is_some() {
        return Err("--reference: the comparison views are the app's (built without it)".into());
    }
    let args = render::RenderArgs {
        scene,
        output: PathBuf::from("caustic-default.png"),
        ..render::RenderArgs::defaults()
    };
    render::run(&args)
}
