//! Numerical stress checks, shared by the tests (a bounded number of cases) and
//! `caustic bench stress --minutes N` (a soak of millions): random scenes rendered by
//! every integrator (non-finite samples), rays spawned from every primitive kind at scales
//! from 1e-4 to 1e5 and distances up to 1e5 (self-hits), and rays at the vertices and
//! shared edges of closed meshes (leaks).

pub mod meshes;
pub mod random_scene;
pub mod rays;

use crate::core::math::Pcg32;
use crate::core::math::sampling::uniform_sphere;
use glam::Vec3;
use random_scene::{SceneCounts, render_random_scene};
use rays::{PrimitiveKind, RayCounts, jitter, leaks, self_hits};
use std::path::Path;
use std::time::{Duration, Instant};

/// Everything a soak counted.
#[derive(Clone, Debug, Default)]
pub struct StressReport {
    pub rounds: u64,
    pub scenes: SceneCounts,
    /// Self-intersection counts per primitive kind, in `PrimitiveKind::ALL` order.
    pub self_hits: [RayCounts; 4],
    pub leaks: RayCounts,
    /// The first failures, described (scene text or the case's parameters).
    pub failures: Vec<String>,
    pub elapsed: Duration,
}

const KEPT_FAILURES: usize = 10;

impl StressReport {
    pub fn failure_count(&self) -> u64 {
        self.scenes.non_finite
            + self.self_hits.iter().map(|c| c.failures).sum::<u64>()
            + self.leaks.failures
    }

    fn fail(&mut self, what: String) {
        if self.failures.len() < KEPT_FAILURES {
            self.failures.push(what);
        }
    }
}

/// One round of every check, from seed `round`: a random scene, 2000 spawned rays per
/// primitive kind at a random scale and distance, and leak rays at three closed meshes.
pub fn stress_round(round: u64, scenes: &Path, report: &mut StressReport) -> Result<(), String> {
    if let Some(result) = render_random_scene(round, scenes) {
        match result {
            Ok(c) => {
                report.scenes.scenes += c.scenes;
                report.scenes.samples += c.samples;
            }
            Err(e) => {
                report.scenes.non_finite += 1;
                report.fail(e);
            }
        }
    }
    let mut rng = Pcg32::new(round, 0x57e5);
    for (k, kind) in PrimitiveKind::ALL.iter().enumerate() {
        let distance = if rng.next_f32() < 0.2 { 0.0 } else { 10f32.powf(5.0 * rng.next_f32()) };
        // Sizes down to 1e-4, and no smaller than 1e-4 of the distance (below that f32
        // cannot place points on the shape apart).
        let lo = (-4.0f32).max(distance.max(1.0).log10() - 4.0);
        let size = 10f32.powf(lo + (5.0 - lo) * rng.next_f32());
        let centre = uniform_sphere(rng.next_2d()) * distance;
        let c = self_hits(kind.shapes(centre, size), centre, size, 2000, &mut rng);
        if c.failures > 0 {
            report.fail(format!(
                "{kind:?} of size {size:e} at {centre}: {} of {} spawned rays hit their own surface",
                c.failures, c.rays
            ));
        }
        report.self_hits[k].add(c);
    }
    let assets = scenes.join("../assets");
    let torus = meshes::torus(&assets)?;
    let tube = |t: Vec3, rng: &mut Pcg32| {
        let ring = Vec3::new(t.x, 0.0, t.z).normalize_or_zero() * 0.3;
        ring + jitter(rng, 0.05)
    };
    for (name, counts) in [
        ("icosphere", leaks(meshes::icosphere(3), 1, &mut rng, |_, r| jitter(r, 0.5))),
        ("cube", leaks(meshes::cube(), 100, &mut rng, |_, r| jitter(r, 0.3))),
        ("torus", leaks(torus, 1, &mut rng, tube)),
    ] {
        if counts.failures > 0 {
            report.fail(format!(
                "{name}: {} of {} rays passed through",
                counts.failures, counts.rays
            ));
        }
        report.leaks.add(counts);
    }
    report.rounds += 1;
    Ok(())
}

/// Runs rounds until `duration` has passed; `progress` sees the report after each round.
pub fn soak(
    duration: Duration,
    scenes: &Path,
    mut progress: impl FnMut(&StressReport),
) -> Result<StressReport, String> {
    let start = Instant::now();
    let mut report = StressReport::default();
    let mut round = 0;
    while start.elapsed() < duration || round == 0 {
        stress_round(round, scenes, &mut report)?;
        report.elapsed = start.elapsed();
        progress(&report);
        round += 1;
    }
    Ok(report)
}
