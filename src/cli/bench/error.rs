//! `caustic bench error SCENE`: renders the scene with each integrator at each time budget
//! (several seeds, the integrator's set-up counted against the budget) and records the error
//! against a reference as time grows: a CSV, a table of medians and a log-log plot.

use super::median;
use crate::cli::plot::{Series, error_vs_time};
use crate::core::image_io::{read_linear_image, write_image};
use crate::core::integrator;
use crate::core::metrics::{compare_with_noise, twin_reference};
use crate::core::render::{Budget, RenderOptions, render_to_budget};
use crate::core::sampler::streams;
use crate::core::scene::{IntegratorKind, Scene, load_scene};
use crate::core::session::{Session, SessionOptions};
use clap::Args;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Duration;

#[derive(Args, Debug, Clone)]
pub struct ErrorArgs {
    /// Scene file.
    pub scene: PathBuf,
    /// Reference image (EXR). Without it, one is rendered with the path tracer.
    #[arg(long)]
    pub reference: Option<PathBuf>,
    /// A second reference rendered like --reference with another seed: the bench compares
    /// against their mean and reports the reference's own noise (estimated per pixel from
    /// their difference) and the relMSE less that noise, which it plots.
    #[arg(long, requires = "reference")]
    pub reference_twin: Option<PathBuf>,
    /// Samples per pixel of the path-traced reference made when no --reference is given.
    #[arg(long, default_value_t = 1024)]
    pub reference_spp: u32,
    /// Integrators to compare, by name.
    #[arg(long, value_delimiter = ',', default_value = "whitted,path")]
    pub integrators: Vec<String>,
    /// Time budgets in seconds.
    #[arg(long, value_delimiter = ',', default_value = "1,2,4,8,16")]
    pub times: Vec<f64>,
    /// Renders (seeds) per integrator and budget; the table and plot show the median.
    #[arg(long, default_value_t = 3)]
    pub repeats: u32,
    /// Output folder; results go to OUT/<scene>/.
    #[arg(long, default_value = "bench")]
    pub out: PathBuf,
    /// Image width (default: the camera's); the height follows the camera's aspect ratio.
    #[arg(long)]
    pub width: Option<u32>,
    /// Anti-aliasing threshold for every render (default: the scene's; a large value turns
    /// the adaptive pass off, for comparisons).
    #[arg(long)]
    pub aa_threshold: Option<f32>,
    /// Integrator of the reference made when no --reference is given.
    #[arg(long, default_value = "path")]
    pub reference_integrator: String,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Name of the output folder under --out (default: the scene's file name).
    #[arg(long)]
    pub name: Option<String>,
}

/// One measured render.
struct Row {
    integrator: &'static str,
    budget: f64,
    seconds: f64,
    spp: u32,
    rel_mse: f64,
    rmse: f64,
    mape: f64,
    reference_noise: f64,
}

impl Row {
    /// relMSE less the reference's own noise: the error against the noiseless image.
    fn excess(&self) -> f64 {
        self.rel_mse - self.reference_noise
    }
}

pub fn run(args: &ErrorArgs) -> Result<(), String> {
    let (mut doc, scene) = load_scene(&args.scene).map_err(|e| e.to_string())?;
    // Scene loading (meshes, BVH) is not timed; the integrator's own preparation is.
    let scene = match args.width {
        Some(w) if w != doc.camera.width => {
            let aspect = doc.camera.height as f64 / doc.camera.width as f64;
            doc.camera.width = w;
            doc.camera.height = ((w as f64 * aspect).round() as u32).max(1);
            let base = args.scene.parent().unwrap_or(Path::new("."));
            Scene::compile(&doc, base).map_err(|e| format!("--width: {e}"))?
        }
        _ => scene,
    };
    let name = match &args.name {
        Some(n) => n.clone(),
        None => args.scene.file_stem().and_then(|s| s.to_str()).unwrap_or("scene").to_string(),
    };
    let dir = args.out.join(&name);
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let kinds: Vec<IntegratorKind> = args
        .integrators
        .iter()
        .map(|n| crate::cli::parse_integrator("--integrators", n))
        .collect::<Result<_, _>>()?;
    if args.times.iter().any(|t| !(t.is_finite() && *t > 0.0)) {
        return Err("--times must be positive numbers of seconds".into());
    }
    let read_reference = |path: &Path| -> Result<Vec<glam::Vec3>, String> {
        let (w, h, px) = read_linear_image(path)?;
        if (w, h) != (scene.camera.width, scene.camera.height) {
            return Err(format!(
                "reference {} is {w}x{h}, the scene renders {}x{}",
                path.display(),
                scene.camera.width,
                scene.camera.height
            ));
        }
        Ok(px)
    };
    let mut noise = None;
    let reference = match &args.reference {
        Some(path) => {
            let px = read_reference(path)?;
            match &args.reference_twin {
                Some(twin) => {
                    let (mean, var) = twin_reference(&px, &read_reference(twin)?)?;
                    noise = Some(var);
                    mean
                }
                None => px,
            }
        }
        None => {
            let kind =
                crate::cli::parse_integrator("--reference-integrator", &args.reference_integrator)?;
            make_reference(&scene, kind, args.reference_spp, &dir)?
        }
    };

    let mut rows = Vec::new();
    let base = args.scene.parent().unwrap_or(Path::new(".")).to_path_buf();
    for &kind in &kinds {
        for &t in &args.times {
            for r in 0..args.repeats {
                // Each repeat is a fresh render with its own seed, photon pass included: the
                // time to build the integrator counts against the budget.
                let seed = doc.render.seed.wrapping_add(1000 + r as u64);
                let mut seeded = doc.clone();
                seeded.render.seed = seed;
                seeded.render.integrator = kind;
                if let Some(a) = args.aa_threshold {
                    seeded.render.aa_threshold = a;
                }
                let scene_r = Scene::compile(&seeded, &base).map_err(|e| e.to_string())?;
                let start = std::time::Instant::now();
                let options = SessionOptions {
                    budget: Budget::Time(Duration::from_secs_f64(t)),
                    threads: args.threads,
                    previews: false,
                    ..Default::default()
                };
                let session =
                    Session::from_compiled(seeded.clone(), scene_r, base.clone(), options);
                let film = session.wait()?;
                let seconds = start.elapsed().as_secs_f64();
                let m = compare_with_noise(&film.image(), &reference, noise.as_deref())?;
                rows.push(Row {
                    integrator: kind.name(),
                    budget: t,
                    seconds,
                    spp: session.progress().spp,
                    rel_mse: m.rel_mse,
                    rmse: m.rmse,
                    mape: m.mape,
                    reference_noise: m.reference_noise,
                });
                eprintln!(
                    "{name}: {} {t} s seed {seed}: {} spp in {seconds:.2} s, relMSE {:.4e} (reference noise {:.2e})",
                    kind.name(),
                    rows.last().unwrap().spp,
                    m.rel_mse,
                    m.reference_noise
                );
            }
        }
    }

    let mut csv = String::from(
        "integrator,budget,seconds,samples,relMSE,RMSE,MAPE,reference_noise,relMSE_less_noise\n",
    );
    for r in &rows {
        let _ = writeln!(
            csv,
            "{},{},{:.4},{},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
            r.integrator,
            r.budget,
            r.seconds,
            r.spp,
            r.rel_mse,
            r.rmse,
            r.mape,
            r.reference_noise,
            r.excess()
        );
    }
    // With a noise estimate the figure of merit is the relMSE less the reference's noise.
    let twin = noise.is_some();
    let merit: fn(&Row) -> f64 = if twin { Row::excess } else { |r| r.rel_mse };
    let merit_name = if twin { "relMSE-noise" } else { "relMSE" };
    let csv_path = dir.join("error_vs_time.csv");
    std::fs::write(&csv_path, csv)
        .map_err(|e| format!("cannot write {}: {e}", csv_path.display()))?;

    say!("{name}: median of {} renders per cell", args.repeats);
    say!(
        "{:<10} {:>8} {:>9} {:>7} {:>12} {:>12} {:>12} {:>12}",
        "integrator",
        "budget",
        "seconds",
        "spp",
        "relMSE",
        "RMSE",
        "MAPE",
        merit_name
    );
    let mut series = Vec::new();
    for &kind in &kinds {
        let mut points = Vec::new();
        for &t in &args.times {
            let cell: Vec<&Row> =
                rows.iter().filter(|r| r.integrator == kind.name() && r.budget == t).collect();
            let med = |f: fn(&Row) -> f64| median(cell.iter().map(|r| f(r)).collect());
            let secs = med(|r| r.seconds);
            let score = median(cell.iter().map(|r| merit(r)).collect());
            say!(
                "{:<10} {:>8} {:>9.3} {:>7} {:>12.4e} {:>12.4e} {:>12.4e} {:>12.4e}",
                kind.name(),
                t,
                secs,
                med(|r| r.spp as f64) as u32,
                med(|r| r.rel_mse),
                med(|r| r.rmse),
                med(|r| r.mape),
                score
            );
            // A log axis cannot show an excess at or below zero (within the noise estimate).
            if score > 0.0 {
                points.push((secs, score));
            }
        }
        if let [(x0, y0), .., (x1, y1)] = points[..] {
            let slope = (y1.ln() - y0.ln()) / (x1.ln() - x0.ln());
            say!("{:<10} log-log slope of {merit_name} against time: {slope:.2}", kind.name());
        }
        series.push(Series { name: kind.name().to_string(), points });
    }
    let plot = dir.join("error_vs_time.png");
    error_vs_time(
        &plot,
        &format!("{name}: {merit_name} against render time"),
        if twin { "relMSE less the reference's noise (median)" } else { "relMSE (median)" },
        &series,
    )?;
    say!("wrote {} and {}", csv_path.display(), plot.display());
    Ok(())
}

fn make_reference(
    scene: &Scene,
    kind: IntegratorKind,
    spp: u32,
    dir: &Path,
) -> Result<Vec<glam::Vec3>, String> {
    let path = dir.join(format!("reference_{}_{spp}spp.exr", kind.name()));
    if let Ok((w, h, px)) = read_linear_image(&path)
        && (w, h) == (scene.camera.width, scene.camera.height)
    {
        eprintln!("using the reference {}", path.display());
        return Ok(px);
    }
    eprintln!("rendering a {spp} spp {} reference to {}", kind.name(), path.display());
    let mut integ = integrator::create(kind, scene);
    let opts = RenderOptions { seed: streams::BENCH_REFERENCE, ..Default::default() };
    let (film, _) =
        render_to_budget(scene, integ.as_mut(), Budget::Samples(spp), &opts, |_, _| true);
    let img = film.image();
    write_image(&path, film.width, film.height, &img, 0.0)?;
    Ok(img)
}
