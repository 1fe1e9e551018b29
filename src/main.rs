//! The `caustic` executable: a thin face over the library's core.

use clap::Parser;

fn main() {
    let cli = caustic::cli::Cli::parse();
    if let Err(e) = caustic::cli::run(cli) {
        eprintln!("caustic: {e}");
        std::process::exit(1);
    }
}
