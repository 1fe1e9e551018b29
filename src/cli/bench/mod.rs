//! `caustic bench`: measurements, one file each. `error` (error against render time per
//! integrator), `edit` (latency of edits in the session), `stress` (a numerical soak),
//! `raycast` (ray-casting throughput on a mesh), `photons` (the photon mapper's parts timed
//! apart) and `plot` (a log-log plot of error against time from a CSV).

pub mod edit;
pub mod error;
pub mod photons;
pub mod plot;
pub mod raycast;
pub mod stress;

use clap::Subcommand;

#[derive(Subcommand, Debug, Clone)]
pub enum BenchCommand {
    /// Error against a reference as a function of render time, per integrator.
    Error(error::ErrorArgs),
    /// Latency of edits: time from `update` to the first coarse preview and to the full
    /// one-sample image, for camera moves on a scene.
    Edit(edit::EditArgs),
    /// A numerical soak: random scenes through every integrator (non-finite samples), rays
    /// spawned from every primitive kind at random scales and distances (self-hits), rays
    /// at the vertices and edges of closed meshes (leaks), until the time is up.
    Stress(stress::StressArgs),
    /// Ray-casting throughput on a mesh with the Embree yardstick's camera rule.
    Raycast(raycast::RaycastArgs),
    /// The photon mapper's parts timed apart: photon pass, kd-trees, irradiance
    /// precompute, k-nearest estimates per second.
    Photons(photons::PhotonBenchArgs),
    /// A log-log plot of error against time from a CSV (series, seconds, error columns).
    Plot(plot::PlotArgs),
}

pub fn run(cmd: &BenchCommand) -> Result<(), String> {
    match cmd {
        BenchCommand::Error(args) => error::run(args),
        BenchCommand::Edit(args) => edit::run(args),
        BenchCommand::Stress(args) => stress::run(args),
        BenchCommand::Raycast(args) => raycast::run(args),
        BenchCommand::Photons(args) => photons::run(args),
        BenchCommand::Plot(args) => plot::run(args),
    }
}

/// The median (the mean of the middle two for an even count; NaN for none).
fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}
