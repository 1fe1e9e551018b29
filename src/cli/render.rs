//! `caustic render`: loads a scene, renders it headlessly, writes PNG or EXR, prints figures.

use crate::core::image_io::write_image;
use crate::core::sampler::SamplerKind;
use crate::core::scene::{DEFAULT_SCENE, Scene, load_scene_doc, locate_error, parse_scene};
use crate::core::session::{Budget, Session, SessionOptions};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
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
    /// Sampler: sobol or independent (default: the scene's `sampler`).
    #[arg(long)]
    pub sampler: Option<String>,
    /// Also write the anti-aliasing edge mask (white: pixels that got four more samples).
    #[arg(long)]
    pub edge_mask: Option<PathBuf>,
    /// Also write the photon density each pixel sees (caustic and global maps, false colour
    /// with a legend in photons per m^2) to this PNG; photon integrator only.
    #[arg(long)]
    pub photon_density: Option<PathBuf>,
    /// Exposure for PNG output, in stops.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub exposure: f32,
    /// Stop when the estimated relative error (the root of relMSE) falls to this, 0.01 for
    /// 1%, or at --spp or --time if they come first (default: the scene's `noise`; 0: none).
    #[arg(long, allow_negative_numbers = true)]
    pub noise: Option<f64>,
    /// Adaptive sampling, on or off: passes sample where the estimated error is (with
    /// --time, or a noise target; default: the scene's `adaptive`).
    #[arg(long)]
    pub adaptive: Option<String>,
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
            sampler: None,
            photon_density: None,
            edge_mask: None,
            exposure: 0.0,
            noise: None,
            adaptive: None,
        }
    }
}

pub fn run(args: &RenderArgs) -> Result<(), String> {
    check_output_path(&args.output)?;
    let t_load = Instant::now();
    // Parse only: the scene is compiled once, below, with the command line's overrides.
    let default_name = Path::new("<built-in default scene>");
    let (mut doc, src, name) = match &args.scene {
        Some(path) => {
            let (doc, src) = load_scene_doc(path).map_err(|e| e.to_string())?;
            (doc, src, path.as_path())
        }
        None => (
            parse_scene(DEFAULT_SCENE, Some(default_name)).map_err(|e| e.to_string())?,
            DEFAULT_SCENE.to_string(),
            default_name,
        ),
    };
    let overridden = args.width.is_some()
        || args.height.is_some()
        || args.integrator.is_some()
        || args.seed.is_some()
        || args.sampler.is_some()
        || args.spp.is_some();
    if let Some(w) = args.width {
        doc.camera.width = w;
    }
    if let Some(h) = args.height {
        doc.camera.height = h;
    }
    if let Some(name) = &args.integrator {
        doc.render.integrator = super::parse_integrator("--integrator", name)?;
    }
    if let Some(seed) = args.seed {
        doc.render.seed = seed;
    }
    if let Some(name) = &args.sampler {
        doc.render.sampler = SamplerKind::parse(name).ok_or_else(|| {
            format!("--sampler: unknown sampler {name:?} (expected sobol or independent)")
        })?;
    }
    if let Some(spp) = args.spp {
        doc.render.samples = spp;
    }
    if let Some(x) = args.noise {
        if !(0.0..=1.0).contains(&x) {
            return Err(format!(
                "--noise must be a relative error from 0 to 1 (0.01 is 1%; 0: no target), got {x}"
            ));
        }
        doc.render.noise = x as f32;
    }
    if let Some(word) = &args.adaptive {
        doc.render.adaptive = match word.as_str() {
            "on" => true,
            "off" => false,
            _ => return Err(format!("--adaptive: expected on or off, got {word:?}")),
        };
    }
    // Compiled with the overrides, so they are validated like the file's own values.
    let base = args
        .scene
        .as_ref()
        .and_then(|p| p.parent().map(PathBuf::from))
        .unwrap_or_else(crate::core::scene::default_scene_dir);
    let scene = Scene::compile(&doc, &base).map_err(|e| {
        let located = locate_error(e, &src, Some(name));
        if overridden { format!("command line: {located}") } else { located.to_string() }
    })?;
    let load_time = t_load.elapsed();

    let budget = match args.time {
        Some(t) if t.is_finite() && t > 0.0 => Budget::Time(Duration::from_secs_f64(t)),
        Some(t) => {
            return Err(format!("--time must be a positive number of seconds, got {t}"));
        }
        None => Budget::Samples(doc.render.samples),
    };
    let threads =
        args.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let triangles = scene.stats.triangles;
    let bvh_time = scene.stats.bvh_time;
    let textures = scene.stats.texture_summary();
    let options = SessionOptions {
        budget,
        threads: Some(threads),
        previews: false,
        photon_density: args.photon_density.is_some(),
        ..Default::default()
    };
    let session = Session::from_compiled(doc.clone(), scene, base, options);
    let bar = progress_bar(budget);
    loop {
        let p = session.progress();
        match budget {
            Budget::Time(_) => bar.set_position(p.elapsed.as_millis() as u64),
            _ => bar.set_position(p.spp as u64),
        }
        if p.done || p.error.is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let film = session.wait()?;
    bar.finish_and_clear();
    let progress = session.progress();
    let stats = session.stats();
    let spp = progress.spp;
    let noise = session.noise_estimate();
    write_image(&args.output, film.width, film.height, &film.image(), args.exposure)?;
    say!(
        "{}: {}x{}, {} spp (+4 on {} edge pixels), {} integrator, {} threads; load {:.3} s ({} triangles, BVH {:.3} s); render {:.3} s, {:.2} Mrays/s",
        args.output.display(),
        film.width,
        film.height,
        spp,
        stats.edge_pixels,
        doc.render.integrator.name(),
        threads,
        load_time.as_secs_f64(),
        triangles,
        bvh_time.as_secs_f64(),
        progress.elapsed.as_secs_f64(),
        progress.rays_per_second / 1e6,
    );
    if let Some(textures) = textures {
        say!("  textures: {textures}");
    }
    if let Some(path) = &args.edge_mask {
        write_mask(path, film.width, film.height, &session.edge_mask())?;
        say!("  edge mask ({} pixels) written to {}", stats.edge_pixels, path.display());
    }
    if let Some(path) = &args.photon_density {
        let d = session
            .photon_density()
            .ok_or("--photon-density needs the photon integrator (--integrator photon)")?;
        write_density(path, &d)?;
        say!("  photon density written to {}", path.display());
    }
    // The report's skips are among `stats.skipped`, printed below.
    for line in &stats.report.figures {
        say!("  {line}");
    }
    if stats.runs.refresh > 0 {
        say!(
            "  {} more photon passes between refinement passes (fresh maps, averaged)",
            stats.runs.refresh
        );
    }
    if stats.estimates > 0 {
        say!(
            "  {} radiance estimates ({:.2} M/s of render time)",
            stats.estimates,
            stats.estimates as f64 / progress.elapsed.as_secs_f64().max(1e-9) / 1e6
        );
    }
    if stats.adaptive_share.is_some() {
        let samples: u64 = session.film_counts().iter().map(|&c| c as u64).sum();
        say!(
            "  adaptive sampling: {:.1} samples a pixel on average, the last pass sampled {:.0}% of the pixels",
            samples as f64 / (film.width * film.height).max(1) as f64,
            100.0 * stats.adaptive_share.unwrap_or(1.0)
        );
    }
    for skip in &stats.skipped {
        say!("  skipped: {skip}");
    }
    match noise {
        Some(e) => {
            say!("noise estimate: relMSE {e:.4e} in {:.3} s", progress.elapsed.as_secs_f64())
        }
        None => say!("noise estimate: none (fewer than two samples a pixel)"),
    }
    if stats.non_finite > 0 {
        eprintln!("warning: {} samples were NaN or infinite and were dropped", stats.non_finite);
    }
    Ok(())
}

/// Rejects an output name that could not be written, before any time is spent rendering.
fn check_output_path(path: &std::path::Path) -> Result<(), String> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if !matches!(ext.as_deref(), Some("png" | "exr")) {
        return Err(format!("{}: output must end in .png or .exr", path.display()));
    }
    let dir =
        path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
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
        Budget::Time(t) => (t.as_millis() as u64, "{bar:40} {elapsed} of the time budget"),
        Budget::Samples(n) => (n as u64, "{bar:40} {pos}/{len} spp, {elapsed} elapsed, {eta} left"),
        Budget::Unlimited => (0, "{spinner} {pos} spp"),
    };
    let bar = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template(template) {
        bar.set_style(style);
    }
    bar
}

fn write_density(
    path: &std::path::Path,
    d: &crate::core::integrator::DensityImage,
) -> Result<(), String> {
    use crate::core::integrator::density_image::false_colour_log;
    let max = d.caustic.iter().chain(&d.global).fold(0.0f32, |m, &v| m.max(v));
    let hi = 10f32.powf(max.max(1.0).log10().ceil());
    let lo = hi * 1e-4;
    let panels = [
        ("caustic map, photons/m^2", false_colour_log(&d.caustic, lo, hi)),
        ("global map, photons/m^2", false_colour_log(&d.global, lo, hi)),
    ];
    crate::cli::plot::density_panels(path, d.width, d.height, &panels, lo, hi, "photons/m^2")
}

/// Writes the edge mask as a black and white PNG (white: the pixel got the extra samples).
fn write_mask(
    path: &std::path::Path,
    width: u32,
    height: u32,
    mask: &[bool],
) -> Result<(), String> {
    let px: Vec<u8> = if mask.is_empty() {
        vec![0; (width * height) as usize]
    } else {
        mask.iter().map(|&m| if m { 255 } else { 0 }).collect()
    };
    let img = image::GrayImage::from_raw(width, height, px).ok_or("edge mask size")?;
    img.save(path).map_err(|e| format!("cannot write {}: {e}", path.display()))
}
