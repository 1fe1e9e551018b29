//! The render thread's state machine: for the current generation it compiles the scene,
//! prepares the integrator, then runs the passes in order (previews, the one-sample image,
//! the anti-aliasing pass, uniform passes, or an integrator's own iterations) until the
//! budget is met. An edit is classified (`scene::edit`); the integrator says what it must
//! redo; only those stages run again. The worker names no integrator: it drives them all
//! through `integrator::Integrator`.

use super::options::SessionOptions;
use super::progress::PassKind;
use super::state::{Shared, State};
use crate::core::integrator::{self, Integrator, PassStyle, Redo, Report, Skip};
use crate::core::render::Budget;
use crate::core::scene::camera_from_doc;
use crate::core::scene::edit::{Invalidation, classify};
use crate::core::scene::features::SceneFeatures;
use crate::core::scene::{IntegratorKind, Scene, SceneDoc};
use crate::core::{adaptive, noise};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

/// Where the worker is in the sequence of stages for the current generation.
#[derive(Clone, Copy, Debug, Default)]
struct Steps {
    compiled: bool,
    prepared: bool,
    estimator: bool,
    previews_done: usize,
    base_done: bool,
    aa_done: bool,
    /// The next uniform pass (or iteration, for integrators that own their image).
    refine_next: u32,
}

impl Steps {
    fn fresh(compiled: bool) -> Steps {
        Steps { compiled, refine_next: 1, ..Default::default() }
    }
}

pub(super) const PREVIEW_BLOCKS: [u32; 3] = [8, 4, 2];

/// The render thread's own state: the compiled scene and integrator, and how far the
/// current generation has got.
pub(super) struct Worker {
    pub(super) shared: Arc<Shared>,
    base_dir: PathBuf,
    pub(super) options: SessionOptions,
    doc: SceneDoc,
    pub(super) scene: Option<Scene>,
    /// The integrator, and the kind it was made for.
    pub(super) integrator: Option<(IntegratorKind, Box<dyn Integrator>)>,
    steps: Steps,
    generation: u64,
    /// A uniform pass was interrupted part-way: its samples are in the film for some pixels
    /// only, so the image must restart before it continues.
    film_dirty: bool,
    /// Time spent in uniform passes since the integrator last prepared or refreshed.
    since_refresh: Duration,
    /// The pass at which adaptive sampling last chose its pixels.
    sampled_at: Option<u32>,
}

impl Worker {
    pub(super) fn new(
        shared: Arc<Shared>,
        doc: SceneDoc,
        scene: Option<Scene>,
        base_dir: PathBuf,
        options: SessionOptions,
    ) -> Worker {
        let compiled = scene.is_some();
        if let Some(scene) = &scene {
            let mut st = shared.lock();
            st.stats.runs.compile += 1;
            st.stats.features = SceneFeatures::of(scene).summary();
            st.stats.textures = scene.stats.texture_summary();
        }
        Worker {
            shared,
            base_dir,
            options,
            doc,
            scene,
            integrator: None,
            steps: Steps::fresh(compiled),
            generation: 1,
            film_dirty: false,
            since_refresh: Duration::ZERO,
            sampled_at: None,
        }
    }

    pub(super) fn stale(&self) -> bool {
        self.shared.generation.load(Ordering::SeqCst) != self.generation
    }

    pub(super) fn run(mut self) {
        let shared = self.shared.clone();
        loop {
            {
                let mut st = shared.lock();
                if st.stop {
                    return;
                }
                if let Some(doc) = st.pending.take() {
                    let inv = classify(&self.doc, &doc);
                    self.generation = self.shared.generation.load(Ordering::SeqCst);
                    self.apply(inv, &doc, &mut st);
                    self.doc = doc.clone();
                    st.doc = doc;
                } else if self.stale() {
                    // Cancelled: keep the image, wait for an edit.
                    self.generation = self.shared.generation.load(Ordering::SeqCst);
                    st.progress.done = true;
                }
                if st.progress.done {
                    st.idle = true;
                    shared.wake.notify_all();
                    // The callback runs unlocked (it may take the caller's own locks).
                    drop(st);
                    shared.changed();
                    st = shared.lock();
                    while st.pending.is_none() && !st.stop && !st.resume {
                        st = shared.wake.wait(st).unwrap_or_else(|p| p.into_inner());
                    }
                    if std::mem::take(&mut st.resume) && st.pending.is_none() {
                        // Going on after a stop: a pass cut short left some pixels a
                        // sample ahead, so that image starts again.
                        st.progress.done = false;
                        let doc = self.doc.clone();
                        self.apply(Invalidation::default(), &doc, &mut st);
                    }
                    continue;
                }
                if st.paused_since.is_some() && st.pending.is_none() {
                    // Held by the user: nothing to do until a resume or an edit.
                    st.idle = true;
                    shared.wake.notify_all();
                    drop(st);
                    shared.changed();
                    st = shared.lock();
                    while st.paused_since.is_some() && st.pending.is_none() && !st.stop {
                        st = shared.wake.wait(st).unwrap_or_else(|p| p.into_inner());
                    }
                    continue;
                }
                st.idle = false;
            }
            if let Err(e) = self.step() {
                let mut st = shared.lock();
                st.progress.error = Some(e);
                st.progress.done = true;
            }
        }
    }

    /// Resets the stages an edit touched.
    fn apply(&mut self, mut inv: Invalidation, doc: &SceneDoc, st: &mut State) {
        if self.film_dirty {
            inv.restart_image = true;
            self.film_dirty = false;
        }
        st.progress.error = None;
        st.progress.done = false;
        st.progress.generation = self.generation;
        match &mut self.scene {
            Some(scene) if !inv.recompile => {
                if inv.camera {
                    scene.camera = camera_from_doc(&doc.camera);
                    st.stats.runs.camera += 1;
                }
                scene.settings = doc.render.clone();
                match self.integrator.as_ref().map(|(_, i)| i.redo(&inv)) {
                    Some(Redo::Prepare) => self.steps.prepared = false,
                    Some(Redo::Estimate) => self.steps.estimator = false,
                    _ => {}
                }
                if inv.restart_image {
                    self.steps = Steps {
                        previews_done: 0,
                        base_done: false,
                        aa_done: false,
                        refine_next: 1,
                        ..self.steps
                    };
                }
                if inv.redo_aa {
                    self.steps.aa_done = false;
                }
            }
            _ => self.steps = Steps::default(),
        }
        if inv.restart_image || inv.recompile {
            let (w, h) = (doc.camera.width, doc.camera.height);
            st.restart_image(w, h);
            st.density = None;
        }
        if inv.redo_aa {
            let (w, h) = (st.film.width, st.film.height);
            st.aa = crate::core::film::Film::new(w, h);
        }
    }

    /// Runs the next stage of the current generation.
    fn step(&mut self) -> Result<(), String> {
        if !self.steps.compiled {
            self.set_pass(PassKind::Preparing);
            let scene = Scene::compile(&self.doc, &self.base_dir).map_err(|e| e.to_string())?;
            let features = SceneFeatures::of(&scene);
            let (w, h) = (scene.camera.width, scene.camera.height);
            {
                let mut st = self.shared.lock();
                st.stats.runs.compile += 1;
                st.stats.features = features.summary();
                st.stats.textures = scene.stats.texture_summary();
                st.restart_image(w, h);
            }
            self.scene = Some(scene);
            self.integrator = None;
            self.steps = Steps::fresh(true);
            return Ok(());
        }
        let scene = self.scene.as_ref().expect("compiled");
        let kind = scene.settings.integrator;
        if self.integrator.as_ref().is_none_or(|(k, _)| *k != kind) {
            self.integrator = Some((kind, integrator::unprepared(kind, scene)));
            self.steps.prepared = false;
        }
        if !self.steps.prepared {
            self.set_pass(PassKind::Preparing);
            let (_, integ) = self.integrator.as_mut().expect("made");
            if integ.prepare(scene) {
                self.shared.lock().stats.runs.prepare += 1;
            }
            self.since_refresh = Duration::ZERO;
            self.steps.prepared = true;
            self.steps.estimator = false;
            return Ok(());
        }
        if !self.steps.estimator {
            let (_, integ) = self.integrator.as_mut().expect("made");
            integ.reestimate(scene);
            let report = integ.report();
            let mut st = self.shared.lock();
            st.stats.skipped = skips(scene, &report);
            st.stats.report = report;
            st.stats.runs.estimator += 1;
            drop(st);
            self.steps.estimator = true;
            return Ok(());
        }
        if self.options.previews && self.steps.previews_done < PREVIEW_BLOCKS.len() {
            let block = PREVIEW_BLOCKS[self.steps.previews_done];
            self.preview_pass(block);
            if !self.stale() {
                self.steps.previews_done += 1;
                self.shared.lock().stats.runs.preview += 1;
            }
            return Ok(());
        }
        if self.integ().pass_style() == PassStyle::Iterations {
            self.iteration();
            return Ok(());
        }
        if !self.steps.base_done {
            if self.options.photon_density
                && let Some(d) = self.integ().photon_density(scene)
            {
                self.shared.lock().density = Some(d);
            }
            self.uniform_pass(0, PassKind::Base, None);
            if self.stale() {
                self.film_dirty = true;
            } else {
                let mut st = self.shared.lock();
                st.base = st.film.image();
                st.stats.runs.base_pass += 1;
                st.progress.spp = 1;
                drop(st);
                self.steps.base_done = true;
            }
            return Ok(());
        }
        if !self.steps.aa_done {
            self.aa_pass();
            if !self.stale() {
                self.steps.aa_done = true;
            }
            return Ok(());
        }
        let k = self.steps.refine_next;
        if self.budget_met(k) {
            self.finish();
            return Ok(());
        }
        let (_, integ) = self.integrator.as_mut().expect("made");
        if integ.refresh(scene, self.options.refresh, self.since_refresh) {
            self.since_refresh = Duration::ZERO;
            self.shared.lock().stats.runs.refresh += 1;
        }
        let sampled = self.adaptive_mask();
        let t0 = Instant::now();
        self.uniform_pass(k, PassKind::Refine(k), sampled.as_deref());
        self.since_refresh += t0.elapsed();
        if self.stale() {
            self.film_dirty = true;
        } else {
            let mut st = self.shared.lock();
            st.stats.runs.refine_pass += 1;
            st.progress.spp = k + 1;
            drop(st);
            self.steps.refine_next += 1;
        }
        Ok(())
    }

    /// One iteration of an integrator that owns its image; its image replaces the film.
    fn iteration(&mut self) {
        let done = self.steps.refine_next - 1;
        if self.budget_met(done) {
            self.finish();
            return;
        }
        self.set_pass(if done == 0 { PassKind::Base } else { PassKind::Refine(done) });
        let scene = self.scene.as_ref().expect("compiled");
        let shared = &self.shared;
        let generation = self.generation;
        let cancelled = || shared.generation.load(Ordering::SeqCst) != generation;
        let (_, integ) = self.integrator.as_mut().expect("made");
        // Cancelled part-way, the integrator keeps its state as it was.
        let Some((film, counter)) = integ.iterate(scene, &cancelled) else {
            return;
        };
        self.steps.refine_next += 1;
        let mut st = self.shared.lock();
        st.film = film;
        st.aa = crate::core::film::Film::new(st.film.width, st.film.height);
        st.progress.spp = done + 1;
        if done == 0 {
            st.stats.runs.base_pass += 1;
            st.base = st.film.image();
        } else {
            st.stats.runs.refine_pass += 1;
        }
        st.count(&counter);
        drop(st);
        self.shared.changed();
    }

    pub(super) fn integ(&self) -> &dyn Integrator {
        self.integrator.as_ref().expect("made").1.as_ref()
    }

    fn finish(&self) {
        let mut st = self.shared.lock();
        st.progress.done = true;
        st.progress.pass = PassKind::Done;
        st.progress.remaining = Some(Duration::ZERO);
    }

    /// Whether the render is done after `passes` passes: its budget met, or the scene's
    /// noise target (a relative error, the root of relMSE) reached by the estimate, once
    /// every pixel has had the samples adaptive sampling starts from.
    fn budget_met(&self, passes: u32) -> bool {
        let st = self.shared.lock();
        if st.budget.met(passes, st.elapsed()) {
            return true;
        }
        // The estimate is read after every sixteenth of the passes so far (a pass over a
        // small image can take less time than the estimate), so the render may go up to 6%
        // past the target.
        let target = self.scene.as_ref().map_or(0.0, |s| s.settings.noise as f64);
        target > 0.0
            && passes >= adaptive::MIN_SAMPLES
            && passes.is_multiple_of((passes / 16).max(1))
            && noise::estimated_rel_mse(&st.film).is_some_and(|e| e <= target * target)
    }

    /// The pixels the next uniform pass samples, when adaptive sampling is on and the
    /// budget leaves it room (a time budget, none, or a noise target: a budget of samples
    /// alone gives every pixel its samples); None: every pixel.
    fn adaptive_mask(&mut self) -> Option<Vec<bool>> {
        let scene = self.scene.as_ref()?;
        if !scene.settings.adaptive || !self.integ().adaptive_sampling() {
            return None;
        }
        let mut st = self.shared.lock();
        if matches!(st.budget, Budget::Samples(_)) && scene.settings.noise <= 0.0 {
            return None;
        }
        // The choice is made again after every eighth of the passes so far: the image
        // changes slowly, and a choice costs about as much as a pass over a third of it.
        let k = self.steps.refine_next;
        let again = self.sampled_at.is_none_or(|at| k >= at + (at / 8).max(1));
        if st.sampled.len() == st.film.pixels.len() && !again {
            return Some(st.sampled.clone());
        }
        let mask = adaptive::pixels_to_sample(&st.film)?;
        let sampled = mask.iter().filter(|&&m| m).count();
        st.stats.adaptive_share = Some(sampled as f32 / mask.len().max(1) as f32);
        st.sampled = mask.clone();
        drop(st);
        self.sampled_at = Some(k);
        Some(mask)
    }

    /// Blocks a tile from starting while the user holds the render (an edit, a resume or
    /// the session's end lets it go).
    pub(super) fn hold_while_paused(&self) {
        let mut st = self.shared.lock();
        while st.paused_since.is_some() && !st.stop && !self.stale() {
            st = self.shared.wake.wait(st).unwrap_or_else(|p| p.into_inner());
        }
    }

    pub(super) fn set_pass(&self, pass: PassKind) {
        let mut st = self.shared.lock();
        st.progress.pass = pass;
        st.progress.elapsed = st.elapsed();
    }
}

/// Stages that cannot contribute to this scene, with the reason: the integrator's own, then
/// what the scene lacks.
fn skips(scene: &Scene, report: &Report) -> Vec<Skip> {
    let f = SceneFeatures::of(scene);
    let mut v = report.skipped.clone();
    if !f.area_lights {
        v.push(Skip::new("area-light sampling", "no emissive spheres or triangles"));
    }
    if !f.textures {
        v.push(Skip::new("texture lookups and ray differentials", "no textures"));
    }
    if !f.unbounded {
        v.push(Skip::new("unbounded-object tests", "no planes or unclipped quadrics"));
    }
    v
}
