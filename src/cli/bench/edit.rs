//! `caustic bench edit [SCENE]`: the latency of edits in the progressive session, from
//! `update` to the first coarse preview and to the full one-sample image, for camera moves.

use super::median;
use crate::core::scene::load_scene;
use crate::core::session::{Session, SessionOptions};
use clap::Args;
use std::path::{Path, PathBuf};
use std::time::Duration;

#[derive(Args, Debug, Clone)]
pub struct EditArgs {
    /// Scene file (default: the built-in default scene).
    pub scene: Option<PathBuf>,
    /// Camera edits to time.
    #[arg(long, default_value_t = 9)]
    pub edits: u32,
    /// Integrator (default: the scene's `integrator`).
    #[arg(long)]
    pub integrator: Option<String>,
}

pub fn run(args: &EditArgs) -> Result<(), String> {
    let (doc, base) = match &args.scene {
        Some(p) => (
            load_scene(p).map_err(|e| e.to_string())?.0,
            p.parent().unwrap_or(Path::new(".")).to_path_buf(),
        ),
        None => (
            crate::core::scene::load_default_scene().map_err(|e| e.to_string())?.0,
            crate::core::scene::default_scene_dir(),
        ),
    };
    let mut doc = doc;
    if let Some(name) = &args.integrator {
        doc.render.integrator = crate::cli::parse_integrator("--integrator", name)?;
    }
    let session = Session::new(doc.clone(), base, SessionOptions::default());
    let wait_for = |what: &dyn Fn(&crate::core::session::StageRuns) -> u32, target: u32| {
        let t0 = std::time::Instant::now();
        while what(&session.stats().runs) < target && t0.elapsed() < Duration::from_secs(120) {
            std::thread::sleep(Duration::from_micros(200));
        }
    };
    wait_for(&|r| r.base_pass, 1);
    let (mut preview, mut full) = (Vec::new(), Vec::new());
    for i in 0..args.edits {
        let runs = session.stats().runs;
        let mut d = doc.clone();
        d.camera.position[0] += 0.02 * (i + 1) as f32;
        let t0 = std::time::Instant::now();
        session.update(d);
        wait_for(&|r| r.preview, runs.preview + 1);
        preview.push(t0.elapsed().as_secs_f64() * 1e3);
        wait_for(&|r| r.base_pass, runs.base_pass + 1);
        full.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    let fmt = |v: &[f64]| v.iter().map(|x| format!("{x:.1}")).collect::<Vec<_>>().join(" ");
    say!(
        "{}x{}, {} integrator, {} camera edits",
        doc.camera.width,
        doc.camera.height,
        doc.render.integrator.name(),
        args.edits
    );
    say!(
        "update -> first preview (8x8 blocks), ms: median {:.1}  [{}]",
        median(preview.clone()),
        fmt(&preview)
    );
    say!(
        "update -> full one-sample image, ms:     median {:.1}  [{}]",
        median(full.clone()),
        fmt(&full)
    );
    Ok(())
}
