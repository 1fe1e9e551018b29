//! The scene model the GUI edits: the document and its file, undo and redo (a drag merged
//! into one step), the render session it drives, the recovery file, and the last error to
//! show. No egui here: the panels, menus and viewport change it through `edit` and
//! `edit_merging`.

use crate::core::scene::{Scene, SceneDoc, parse_scene};
use crate::core::session::{Budget, ChangeNotifier, Session, SessionOptions};
use std::path::{Path, PathBuf};
use std::sync::{Arc, OnceLock};

/// Most undo steps kept.
const UNDO_LIMIT: usize = 200;

/// When the window's render stops: never (the default: it refines until paused or
/// stopped), at the scene's `samples` (the command line's budget), or after a time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StopAt {
    Never,
    Samples,
    Seconds(f32),
}

pub struct Editor {
    pub doc: SceneDoc,
    /// The file the document came from or was saved to.
    pub path: Option<PathBuf>,
    /// Folder relative asset paths resolve against.
    pub base_dir: PathBuf,
    /// Unsaved edits exist.
    pub dirty: bool,
    undo: Vec<SceneDoc>,
    redo: Vec<SceneDoc>,
    pub session: Session,
    /// Edits sent to the session (each bumps its generation).
    pub generation: u64,
    /// The last error to show (a bad file, a failed render).
    pub error: Option<String>,
    pub selected_object: Option<usize>,
    /// Where unsaved work is written after each edit, to be offered at the next start.
    pub recovery_path: Option<PathBuf>,
    /// The widget of the last edit: consecutive edits by one drag make one undo step.
    last_tag: Option<u64>,
    /// When the render stops.
    pub stop_at: StopAt,
    /// How to wake the window when the render changes (the app sets it at its first frame).
    pub wake_window: Arc<OnceLock<ChangeNotifier>>,
}

impl Editor {
    /// An editor on `doc`; rendering starts at once and goes on until paused or stopped.
    pub fn new(doc: SceneDoc, path: Option<PathBuf>, base_dir: PathBuf) -> Editor {
        Editor::start(doc, None, path, base_dir)
    }

    /// An editor on a scene already compiled from `doc` (loaded off the UI thread).
    pub fn from_compiled(doc: SceneDoc, scene: Scene, path: PathBuf) -> Editor {
        let base = path.parent().unwrap_or(Path::new(".")).to_path_buf();
        Editor::start(doc, Some(scene), Some(path), base)
    }

    fn start(
        doc: SceneDoc,
        scene: Option<Scene>,
        path: Option<PathBuf>,
        base_dir: PathBuf,
    ) -> Editor {
        let stop_at = StopAt::Never;
        // Tiles stored after a pause, a render finishing during a frame: the session wakes
        // the window through whatever the app has set by then.
        let wake_window: Arc<OnceLock<ChangeNotifier>> = Arc::default();
        let wake = wake_window.clone();
        let on_change = ChangeNotifier(Arc::new(move || {
            if let Some(w) = wake.get() {
                (w.0)();
            }
        }));
        let options = SessionOptions {
            budget: budget(stop_at, &doc),
            previews: true,
            photon_density: true,
            on_change: Some(on_change),
            ..Default::default()
        };
        let session = match scene {
            Some(scene) => Session::from_compiled(doc.clone(), scene, base_dir.clone(), options),
            None => Session::new(doc.clone(), base_dir.clone(), options),
        };
        Editor {
            doc,
            path,
            base_dir,
            dirty: false,
            undo: Vec::new(),
            redo: Vec::new(),
            session,
            generation: 1,
            error: None,
            selected_object: None,
            recovery_path: None,
            last_tag: None,
            stop_at,
            wake_window,
        }
    }

    /// Changes when the render stops; a render stopped at a smaller budget goes on.
    pub fn set_stop_at(&mut self, stop_at: StopAt) {
        self.stop_at = stop_at;
        self.session.set_budget(budget(stop_at, &self.doc));
    }

    /// Holds the render, or lets a held one go on.
    pub fn toggle_pause(&self) {
        if self.session.progress().paused {
            self.session.resume();
        } else {
            self.session.pause();
        }
    }

    /// The built-in default scene.
    pub fn default_scene() -> Editor {
        let doc = parse_scene(crate::core::scene::DEFAULT_SCENE, None)
            .expect("the built-in scene parses");
        Editor::new(doc, None, crate::core::scene::default_scene_dir())
    }

    /// Applies an edit: remembered for undo, sent to the session (which redoes only what it
    /// touches), written to the recovery file.
    pub fn edit(&mut self, f: impl FnOnce(&mut SceneDoc)) {
        self.edit_merging(None, f);
    }

    /// Like `edit`, but successive edits with the same `tag` (one widget being dragged)
    /// merge into a single undo step.
    pub fn edit_merging(&mut self, tag: Option<u64>, f: impl FnOnce(&mut SceneDoc)) {
        let mut next = self.doc.clone();
        f(&mut next);
        if next == self.doc {
            return;
        }
        let merge = tag.is_some() && tag == self.last_tag && !self.undo.is_empty();
        self.last_tag = tag;
        let prev = std::mem::replace(&mut self.doc, next);
        if !merge {
            self.undo.push(prev);
        }
        if self.undo.len() > UNDO_LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
        self.changed();
    }

    fn changed(&mut self) {
        self.dirty = true;
        self.error = self.doc.validate().err().map(|e| e.to_string());
        self.session.update(self.doc.clone());
        // The scene's `samples` may be the stop condition.
        self.session.set_budget(budget(self.stop_at, &self.doc));
        self.generation += 1;
        self.write_recovery();
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }

    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }

    pub fn undo(&mut self) {
        self.last_tag = None;
        if let Some(prev) = self.undo.pop() {
            self.redo.push(std::mem::replace(&mut self.doc, prev));
            self.changed();
        }
    }

    pub fn redo(&mut self) {
        self.last_tag = None;
        if let Some(next) = self.redo.pop() {
            self.undo.push(std::mem::replace(&mut self.doc, next));
            self.changed();
        }
    }

    /// Takes the outcome of loading `path` (parsed and compiled, meshes and textures read:
    /// `load_scene`, run off the UI thread). On any error the current scene stays and the
    /// error is shown.
    pub fn opened(&mut self, path: &Path, loaded: Result<(SceneDoc, Scene), String>) -> bool {
        match loaded {
            Ok((doc, scene)) => {
                let (recovery, stop_at) = (self.recovery_path.take(), self.stop_at);
                *self = Editor::from_compiled(doc, scene, path.to_path_buf());
                self.recovery_path = recovery;
                self.set_stop_at(stop_at);
                true
            }
            Err(e) => {
                self.error = Some(e);
                false
            }
        }
    }

    /// Saves to `path` through a temporary file and a rename, so a crash mid-save cannot
    /// leave a half-written scene.
    pub fn save_as(&mut self, path: &Path) -> Result<(), String> {
        write_atomically(path, &self.doc.to_toml())?;
        self.path = Some(path.to_path_buf());
        self.dirty = false;
        if let Some(r) = &self.recovery_path {
            let _ = std::fs::remove_file(r);
        }
        Ok(())
    }

    fn write_recovery(&self) {
        if let Some(r) = &self.recovery_path {
            let _ = write_atomically(r, &self.doc.to_toml());
        }
    }

    /// Adds an OBJ file (dropped on the window) as a mesh object using its MTL materials.
    pub fn add_mesh(&mut self, obj: &Path) {
        let file = obj.to_string_lossy().to_string();
        let name = obj.file_stem().map(|s| s.to_string_lossy().to_string());
        self.edit(|d| {
            d.objects.push(crate::core::scene::doc::ObjectDoc {
                name,
                shape: crate::core::scene::doc::ShapeDoc::named("mesh")
                    .expect("the mesh shape")
                    .with("file", crate::core::describe::Value::File(Some(file))),
                material: None,
                transform: None,
            })
        });
        self.selected_object = Some(self.doc.objects.len() - 1);
    }
}

/// The session's budget for a stop condition.
fn budget(stop_at: StopAt, doc: &SceneDoc) -> Budget {
    match stop_at {
        StopAt::Never => Budget::Unlimited,
        StopAt::Samples => Budget::Samples(doc.render.samples.max(1)),
        StopAt::Seconds(s) => Budget::Time(std::time::Duration::from_secs_f32(s.max(0.1))),
    }
}

/// Writes `text` to `path` via a temporary file in the same folder and a rename.
pub fn write_atomically(path: &Path, text: &str) -> Result<(), String> {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default(),
        std::process::id()
    ));
    std::fs::write(&tmp, text).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        format!("cannot save {}: {e}", path.display())
    })
}

/// Where unsaved work is kept between runs.
pub fn default_recovery_path() -> Option<PathBuf> {
    let base = std::env::var_os("XDG_STATE_HOME").map(PathBuf::from).or_else(|| {
        std::env::var_os("HOME").map(|h| PathBuf::from(h).join(".local").join("state"))
    })?;
    let dir = base.join("caustic");
    std::fs::create_dir_all(&dir).ok()?;
    Some(dir.join("recovery.toml"))
}
