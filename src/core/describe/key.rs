//! Key paths into a scene document (`objects[2].transform.scale`), the errors tied to one, and
//! those errors tied to a file and line.

use std::fmt;
use std::path::PathBuf;

/// One step of a path into the scene document: a table key or an array index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Seg {
    Key(String),
    Index(usize),
}

/// A path to a value in the scene document, printed as `objects[2].transform.scale`.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct KeyPath(pub Vec<Seg>);

impl KeyPath {
    pub fn root() -> KeyPath {
        KeyPath(Vec::new())
    }

    pub fn key(&self, k: &str) -> KeyPath {
        let mut v = self.0.clone();
        v.push(Seg::Key(k.to_string()));
        KeyPath(v)
    }

    pub fn index(&self, i: usize) -> KeyPath {
        let mut v = self.0.clone();
        v.push(Seg::Index(i));
        KeyPath(v)
    }
}

impl fmt::Display for KeyPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (n, seg) in self.0.iter().enumerate() {
            match seg {
                Seg::Key(k) if n == 0 => write!(f, "{k}")?,
                Seg::Key(k) => write!(f, ".{k}")?,
                Seg::Index(i) => write!(f, "[{i}]")?,
            }
        }
        Ok(())
    }
}

/// A problem with one value of a scene document, before it is tied to a file and line.
#[derive(Clone, Debug, PartialEq)]
pub struct KeyError {
    pub path: KeyPath,
    pub message: String,
}

impl KeyError {
    pub fn new(path: KeyPath, message: impl Into<String>) -> KeyError {
        KeyError { path, message: message.into() }
    }
}

impl fmt::Display for KeyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.path.0.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

/// A scene that could not be loaded: `file:line: key: message` on one line.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneError {
    pub file: Option<PathBuf>,
    pub line: Option<usize>,
    pub key: Option<String>,
    pub message: String,
}

impl SceneError {
    pub fn from_key_error(e: KeyError, file: Option<PathBuf>, line: Option<usize>) -> SceneError {
        SceneError {
            file,
            line,
            key: if e.path.0.is_empty() { None } else { Some(e.path.to_string()) },
            message: e.message,
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match (&self.file, self.line) {
            (Some(file), Some(line)) => write!(f, "{}:{line}: ", file.display())?,
            (Some(file), None) => write!(f, "{}: ", file.display())?,
            (None, Some(line)) => write!(f, "line {line}: ")?,
            (None, None) => {}
        }
        if let Some(key) = &self.key {
            write!(f, "{key}: ")?;
        }
        // Keep it on one line whatever the underlying library printed.
        let msg = self.message.split_whitespace().collect::<Vec<_>>().join(" ");
        write!(f, "{msg}")
    }
}

impl std::error::Error for SceneError {}
