//! `caustic bench stress`: a numerical soak (`core::stress::soak`) for a number of minutes:
//! random scenes through every integrator, self-intersection and watertightness rays; prints
//! the counts and fails if anything failed.

use crate::core::scene::IntegratorKind;
use clap::Args;
use std::time::Duration;

#[derive(Args, Debug, Clone)]
pub struct StressArgs {
    /// Minutes to run.
    #[arg(long, default_value_t = 1.0)]
    pub minutes: f64,
}

pub fn run(args: &StressArgs) -> Result<(), String> {
    use crate::core::stress::{rays::PrimitiveKind, soak};
    if !(args.minutes.is_finite() && args.minutes > 0.0) {
        return Err("--minutes must be a positive number".into());
    }
    let duration = Duration::from_secs_f64(args.minutes * 60.0);
    let mut last = std::time::Instant::now();
    let report = soak(duration, &crate::core::scene::default_scene_dir(), |r| {
        if last.elapsed() >= Duration::from_secs(10) {
            last = std::time::Instant::now();
            eprintln!(
                "{:.0} s: {} rounds, {} failures so far",
                r.elapsed.as_secs_f64(),
                r.rounds,
                r.failure_count()
            );
        }
    })?;
    say!("stress: {} rounds in {:.1} s", report.rounds, report.elapsed.as_secs_f64());
    say!(
        "  random scenes: {} rendered by {}, {} samples, {} non-finite",
        report.scenes.scenes,
        IntegratorKind::ALL.iter().map(|k| k.name()).collect::<Vec<_>>().join(", "),
        report.scenes.samples,
        report.scenes.non_finite
    );
    for (kind, c) in PrimitiveKind::ALL.iter().zip(&report.self_hits) {
        say!(
            "  self-intersection, {:<8}: {} spawned rays, {} self-hits",
            format!("{kind:?}").to_lowercase(),
            c.rays,
            c.failures
        );
    }
    say!(
        "  watertightness (icosphere, cube, torus): {} rays at vertices and edges, {} leaks",
        report.leaks.rays,
        report.leaks.failures
    );
    for f in &report.failures {
        say!("  failure: {f}");
    }
    if report.failure_count() > 0 {
        return Err(format!("{} failures", report.failure_count()));
    }
    Ok(())
}
