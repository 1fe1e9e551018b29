//! Finding the object under a click off the UI thread: a thread keeps a scene compiled for
//! picking (recompiled only when the objects or materials change; a camera move only moves
//! its camera) and answers each click through a channel, so a click after an edit of an
//! 871k-triangle mesh never freezes the window.

use crate::core::scene::doc::{MaterialDoc, ObjectDoc};
use crate::core::scene::{Scene, SceneDoc};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, Sender, channel};

struct Request {
    doc: SceneDoc,
    base_dir: PathBuf,
    x: f32,
    y: f32,
}

/// The answer to a click: the object under it (None: background), or why no scene could
/// be compiled.
pub type Picked = Result<Option<usize>, String>;

pub struct Picker {
    requests: Sender<Request>,
    /// Each answer with the number of clicks it answers (older clicks are dropped).
    answers: Receiver<(usize, Picked)>,
    /// Clicks sent and not yet answered.
    pub waiting: usize,
}

impl Default for Picker {
    fn default() -> Self {
        Picker::new()
    }
}

impl Picker {
    pub fn new() -> Picker {
        let (requests, rx) = channel::<Request>();
        let (tx, answers) = channel();
        std::thread::Builder::new()
            .name("caustic-picker".into())
            .spawn(move || serve(rx, tx))
            .expect("spawn the picking thread");
        Picker { requests, answers, waiting: 0 }
    }

    /// Asks for the object under film position (x, y) of `doc`'s camera.
    pub fn pick(&mut self, doc: &SceneDoc, base_dir: &std::path::Path, x: f32, y: f32) {
        let request = Request { doc: doc.clone(), base_dir: base_dir.to_path_buf(), x, y };
        if self.requests.send(request).is_ok() {
            self.waiting += 1;
        }
    }

    /// The newest answer that has arrived, if any (without waiting).
    pub fn poll(&mut self) -> Option<Picked> {
        let mut last = None;
        while let Ok((n, a)) = self.answers.try_recv() {
            self.waiting = self.waiting.saturating_sub(n);
            last = Some(a);
        }
        last
    }

    /// Waits for the answer to the last click (tests).
    pub fn wait(&mut self) -> Option<Picked> {
        let mut last = None;
        while self.waiting > 0 {
            let (n, a) = self.answers.recv().ok()?;
            self.waiting = self.waiting.saturating_sub(n);
            last = Some(a);
        }
        last
    }
}

fn serve(requests: Receiver<Request>, answers: Sender<(usize, Picked)>) {
    let mut compiled: Option<(Vec<ObjectDoc>, BTreeMap<String, MaterialDoc>, Scene)> = None;
    while let Ok(mut r) = requests.recv() {
        // Only the newest click matters.
        let mut clicks = 1;
        while let Ok(newer) = requests.try_recv() {
            clicks += 1;
            r = newer;
        }
        let stale = compiled.as_ref().is_none_or(|(objects, materials, _)| {
            objects != &r.doc.objects || materials != &r.doc.materials
        });
        if stale {
            // Picking needs the geometry alone: no integrator is made.
            let d = r.doc.clone();
            match Scene::compile(&d, &r.base_dir) {
                Ok(scene) => compiled = Some((d.objects, d.materials, scene)),
                Err(e) => {
                    let _ = answers.send((clicks, Err(e.to_string())));
                    continue;
                }
            }
        }
        let (_, _, scene) = compiled.as_mut().expect("compiled above");
        scene.camera = crate::core::scene::compile::camera_from_doc(&r.doc.camera);
        let _ = answers.send((clicks, Ok(scene.object_at(r.x, r.y))));
    }
}
