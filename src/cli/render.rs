//! `caustic render`: loads a scene, renders it headlessly, writes PNG or EXR, prints figures.

use crate::core::image_io::write_image;
use crate::core::integrator;
use crate::core::render::{Budget, render_to_budget};
use crate::core::scene::{IntegratorKind, load_default_scene, load_scene};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use std::time::{Duration, Instant};

#[derive(Args, Debug, Clone)]
pub struct RenderArgs {
    /// Scene file (TOML); the built-in default scene when left out.
    pub scene: Option<PathBuf>,
    /// Output image: .png (sRGB, clamped) or .exr (linear radiance).
    #[arg(short, long)]
    pub output: PathBuf,
    /// Samples per pixel (default: the scene's `samples`).
    #[arg(long, conflicts_with = "time")]
    pub spp: Option<u32>,
    /// Render whole passes until this many seconds have passed, instead of a sample count.
    #[arg(long)]
    pub time: Option<f64>,
    /// Integrator (default: the scene's `integrator`).
    #[arg(long)]
    pub integrator: Option<String>,
    /// Image width (default: the camera's).
    #[arg(long)]
    pub width: Option<u32>,
    /// Image height (default: the camera's).
    #[arg(long)]
    pub height: Option<u32>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Random seed (default: the scene's `seed`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Also write the photon density each pixel sees (caustic and global maps, false colour
    /// with a legend in photons per m^2) to this PNG; photon integrator only.
    #[arg(long)]
    pub photon_density: Option<PathBuf>,
    /// Exposure for PNG output, in stops.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
}

impl RenderArgs {
    pub fn defaults() -> RenderArgs {
        RenderArgs {
            scene: None,
            output: PathBuf::new(),
            spp: None,
            time: None,
            integrator: None,
            width: None,
            height: None,
            threads: None,
            seed: None,
            photon_density: None,
            exposure: 0.0,
        }
    }
}

pub fn run(args: &RenderArgs) -> Result<(), String> {
    check_output_path(&args.output)?;
    let t_load = Instant::now();
    let (mut doc, _) = match &args.scene {
        Some(path) => load_scene(path),
        None => load_default_scene(),
    }
    .map_err(|e| e.to_string())?;
    if let Some(w) = args.width {
        doc.camera.width = w;
    }
    if let Some(h) = args.height {
        doc.camera.height = h;
    }
    if let Some(name) = &args.integrator {
        doc.render.integrator = IntegratorKind::parse(name).ok_or_else(|| {
            format!(
                "--integrator: unknown integrator {name:?} (expected whitted, photon, sppm or path)"
            )
        })?;
    }
    if let Some(seed) = args.seed {
        doc.render.seed = seed;
    }
    if let Some(spp) = args.spp {
        doc.render.samples = spp;
    }
    // Recompile with the overrides so they are validated like the file's own values.
    let base = args
        .scene
        .as_ref()
        .and_then(|p| p.parent().map(PathBuf::from))
        .unwrap_or_else(crate::core::scene::default_scene_dir);
    let scene = crate::core::scene::Scene::compile(&doc, &base)
        .map_err(|e| format!("command line: {e}"))?;
    let load_time = t_load.elapsed();

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| format!("cannot start worker threads: {e}"))?;
    let threads = pool.current_num_threads();
    let t_prepare = Instant::now();
    let integrator = pool.install(|| integrator::create(doc.render.integrator, &scene))?;
    let prepare_time = t_prepare.elapsed();
    let budget = match args.time {
        Some(t) if t.is_finite() && t > 0.0 => Budget::Time(Duration::from_secs_f64(t)),
        Some(t) => {
            return Err(format!(
                "--time must be a positive number of seconds, got {t}"
            ));
        }
        None => Budget::Samples(doc.render.samples),
    };
    let bar = progress_bar(budget);
    let (film, stats) = pool.install(|| {
        render_to_budget(
            &scene,
            integrator.as_ref(),
            budget,
            doc.render.seed,
            |pass, elapsed| match budget {
                Budget::Samples(_) => bar.set_position(pass as u64),
                Budget::Time(_) => bar.set_position(elapsed.as_millis() as u64),
            },
        )
    });
    bar.finish_and_clear();
    let spp = film.pixels.first().map_or(0, |p| p.count);
    write_image(
        &args.output,
        film.width,
        film.height,
        &film.image(),
        args.exposure,
    )?;
    println!(
        "{}: {}x{}, {} spp, {} integrator, {} threads; load {:.3} s ({} triangles, BVH {:.3} s); render {:.3} s, {:.2} Mrays/s",
        args.output.display(),
        film.width,
        film.height,
        spp,
        doc.render.integrator.name(),
        threads,
        load_time.as_secs_f64(),
        scene.stats.triangles,
        scene.stats.bvh_time.as_secs_f64(),
        stats.elapsed.as_secs_f64(),
        stats.rays_per_second() / 1e6,
    );
    if let Some(path) = &args.photon_density {
        let pm = integrator
            .photon_mapper()
            .ok_or("--photon-density needs the photon integrator (--integrator photon)")?;
        write_density(path, &scene, pm)?;
        println!("  photon density written to {}", path.display());
    }
    for line in integrator.report() {
        println!("  {line}");
    }
    if stats.estimates > 0 {
        println!(
            "  photon pass {:.3} s; {} radiance estimates ({:.2} M/s of render time), {} shadow rays avoided by shadow photons",
            prepare_time.as_secs_f64(),
            stats.estimates,
            stats.estimates as f64 / stats.elapsed.as_secs_f64().max(1e-9) / 1e6,
            stats.shadow_rays_avoided
        );
    }
    let bad = film.non_finite_count();
    if bad > 0 {
        eprintln!("warning: {bad} pixels are not finite");
    }
    Ok(())
}

/// Rejects an output name that could not be written, before any time is spent rendering.
fn check_output_path(path: &std::path::Path) -> Result<(), String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("png" | "exr")) {
        return Err(format!(
            "{}: output must end in .png or .exr",
            path.display()
        ));
    }
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    if !dir.is_dir() {
        return Err(format!(
            "cannot write {}: folder {} does not exist",
            path.display(),
            dir.display()
        ));
    }
    Ok(())
}

/// A progress bar on stderr; indicatif draws nothing when stderr is not a terminal.
fn progress_bar(budget: Budget) -> ProgressBar {
    let (len, template) = match budget {
        Budget::Samples(n) => (
            n as u64,
            "{bar:40} {pos}/{len} spp, {elapsed} elapsed, {eta} left",
        ),
        Budget::Time(t) => (
            t.as_millis() as u64,
            "{bar:40} {elapsed} of the time budget",
        ),
    };
    let bar = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar
}

fn write_density(
    path: &std::path::Path,
    scene: &crate::core::scene::Scene,
    pm: &crate::core::integrator::PhotonMapper,
) -> Result<(), String> {
    use crate::core::integrator::photon::density::{false_colour_log, photon_density};
    let d = photon_density(
        scene,
        &pm.maps,
        pm.settings.k_nearest,
        pm.settings.max_radius,
    );
    let max = d
        .caustic
        .iter()
        .chain(&d.global)
        .fold(0.0f32, |m, &v| m.max(v));
    let hi = 10f32.powf(max.max(1.0).log10().ceil());
    let lo = hi * 1e-4;
    let panels = [
        (
            "caustic map, photons/m^2",
            false_colour_log(&d.caustic, lo, hi),
        ),
        (
            "global map, photons/m^2",
            false_colour_log(&d.global, lo, hi),
        ),
    ];
    crate::cli::plot::density_panels(path, d.width, d.height, &panels, lo, hi, "photons/m^2")
}
