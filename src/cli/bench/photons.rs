//! `caustic bench photons SCENE`: the photon mapper's parts timed apart. The photon pass
//! (photons emitted and stored per second), the kd-tree builds, the irradiance precompute,
//! and k-nearest radiance estimates per second from each map at the first surface hit of
//! every camera ray (one thread, so the figure is per core). Medians of the repeats.

use crate::core::geometry::SurfaceHit;
use crate::core::integrator::photon::map::PhotonMap;
use crate::core::integrator::photon::{PhotonMaps, PhotonSettings};
use crate::core::material::bsdf::Shading;
use crate::core::scene::{Scene, load_scene};
use clap::Args;
use glam::Vec3;
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Args, Debug, Clone)]
pub struct PhotonBenchArgs {
    /// Scene file.
    pub scene: PathBuf,
    /// Timed repeats; medians are reported.
    #[arg(long, default_value_t = 5)]
    pub reps: usize,
    /// Threads for the photon pass and the tree builds (estimates run on one).
    #[arg(long)]
    pub threads: Option<usize>,
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

/// A surface hit and the direction back along the ray that found it.
type QueryPoint = (SurfaceHit, Vec3);

/// First surface hits of the camera rays through the pixel centres.
fn query_points(scene: &Scene) -> Vec<QueryPoint> {
    let (w, h) = (scene.camera.width, scene.camera.height);
    (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .filter_map(|(x, y)| {
            let ray = scene.camera.ray(x as f32 + 0.5, y as f32 + 0.5);
            let hit = scene.geometry.intersect(&ray, f32::INFINITY)?;
            Some((hit, -ray.d))
        })
        .collect()
}

/// Runs every estimate once; returns the time and a checksum (so nothing is optimised away).
fn time_estimates(
    scene: &Scene,
    map: &PhotonMap,
    s: &PhotonSettings,
    points: &[QueryPoint],
) -> (Duration, f32) {
    let mut scratch = Vec::with_capacity(s.k_nearest);
    let t0 = Instant::now();
    let mut sum = 0.0;
    for (hit, wo) in points {
        let sh = Shading::new(hit, *wo, scene.material(hit.material));
        let material = scene.material(hit.material);
        sum += PhotonMaps::estimate(map, s, hit, material, &sh, *wo, 0..=u32::MAX, &mut scratch)
            .element_sum();
    }
    (t0.elapsed(), sum)
}

pub fn run(args: &PhotonBenchArgs) -> Result<(), String> {
    let (_, scene) = load_scene(&args.scene).map_err(|e| e.to_string())?;
    let threads =
        args.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| format!("thread pool: {e}"))?;
    let settings = PhotonSettings::of(&scene);
    let reps = args.reps.max(1);
    let mut trace = Vec::new();
    let mut build = Vec::new();
    let mut irradiance = Vec::new();
    let mut maps = None;
    for _ in 0..reps {
        let m = pool.install(|| PhotonMaps::build(&scene, &settings));
        trace.push(m.stats.trace_time);
        build.push(m.stats.build_time);
        irradiance.push(m.stats.irradiance_time);
        maps = Some(m);
    }
    let maps = maps.expect("at least one repeat");
    let emitted = maps.stats.global_emitted + maps.stats.caustic_emitted;
    let stored = maps.global_all.len().max(maps.global.len()) + maps.caustic.len();
    let trace = median(trace);
    say!(
        "scene={} threads={threads} photons emitted={emitted} stored={stored} (global {}, gather {}, caustic {})",
        args.scene.display(),
        maps.global.len(),
        maps.global_all.len(),
        maps.caustic.len()
    );
    say!(
        "RESULT photon pass: {:.3} s, {:.2} M emitted/s, {:.2} M stored/s",
        trace.as_secs_f64(),
        emitted as f64 / trace.as_secs_f64() / 1e6,
        stored as f64 / trace.as_secs_f64() / 1e6
    );
    say!(
        "RESULT kd-trees: {:.1} ms; irradiance precompute: {:.1} ms ({} points)",
        median(build).as_secs_f64() * 1e3,
        median(irradiance).as_secs_f64() * 1e3,
        maps.irradiance.len()
    );
    let points = query_points(&scene);
    for (name, map) in [("caustic", &maps.caustic), ("global", &maps.global)] {
        if map.is_empty() {
            say!("{name} map empty: no estimates");
            continue;
        }
        let runs: Vec<(Duration, f32)> =
            (0..reps).map(|_| time_estimates(&scene, map, &settings, &points)).collect();
        let check = runs[0].1;
        let t = median(runs.into_iter().map(|r| r.0).collect());
        say!(
            "RESULT {name} estimates: {:.3} M/s (k = {}, {} photons, {} points, 1 thread; checksum {check:.6e})",
            points.len() as f64 / t.as_secs_f64() / 1e6,
            settings.k_nearest,
            map.len(),
            points.len()
        );
    }
    Ok(())
}
