//! Maps between positions in a TOML source and key paths in the document, so that every
//! error can name both the line and the key.

use super::error::{KeyPath, Seg};
use toml::de::{DeTable, DeValue};

/// 1-based line number of a byte offset.
pub fn line_of_offset(src: &str, offset: usize) -> usize {
    src.as_bytes()[..offset.min(src.len())].iter().filter(|&&b| b == b'\n').count() + 1
}

/// A parsed source that answers "which line is this key on" and "which key is at this
/// offset". Built only when an error needs a location.
pub struct Locator<'a> {
    src: &'a str,
    root: Option<DeTable<'a>>,
}

impl<'a> Locator<'a> {
    pub fn new(src: &'a str) -> Locator<'a> {
        let root = DeTable::parse(src).ok().map(|t| t.into_inner());
        Locator { src, root }
    }

    /// The line of the deepest part of `path` present in the source: the key itself, or the
    /// table that should have held it.
    pub fn line_of(&self, path: &KeyPath) -> Option<usize> {
        let root = self.root.as_ref()?;
        let mut best: Option<usize> = None;
        let mut table: Option<&DeTable> = Some(root);
        let mut value: Option<&DeValue> = None;
        for seg in &path.0 {
            match seg {
                Seg::Key(k) => {
                    let t = match (table, value) {
                        (Some(t), _) => t,
                        (None, Some(v)) => match v.as_table() {
                            Some(t) => t,
                            None => break,
                        },
                        _ => break,
                    };
                    let Some((key, v)) =
                        t.iter().find(|(key, _)| key.get_ref().as_ref() == k.as_str())
                    else {
                        break;
                    };
                    best = Some(key.span().start);
                    table = None;
                    value = Some(v.get_ref());
                }
                Seg::Index(i) => {
                    let Some(arr) = value.and_then(|v| v.as_array()) else {
                        break;
                    };
                    let Some(item) = arr.get(*i) else { break };
                    best = Some(item.span().start);
                    table = None;
                    value = Some(item.get_ref());
                }
            }
        }
        best.map(|o| line_of_offset(self.src, o))
    }

    /// The path of the innermost key whose key or value spans `offset`.
    pub fn path_at(&self, offset: usize) -> Option<KeyPath> {
        let root = self.root.as_ref()?;
        let mut path = KeyPath::root();
        find_in_table(root, offset, &mut path).then_some(path)
    }
}

fn find_in_table(t: &DeTable, offset: usize, path: &mut KeyPath) -> bool {
    for (key, value) in t.iter() {
        let ks = key.span();
        let vs = value.span();
        let inside = ks.contains(&offset) || vs.contains(&offset);
        // Array-of-tables elements have spans of their own; look into arrays and tables
        // even when the key's span does not cover the offset.
        let mut sub = path.key(key.get_ref());
        if find_in_value(value.get_ref(), offset, &mut sub) {
            *path = sub;
            return true;
        }
        if inside {
            *path = path.key(key.get_ref());
            return true;
        }
    }
    false
}

fn find_in_value(v: &DeValue, offset: usize, path: &mut KeyPath) -> bool {
    match v {
        DeValue::Table(t) => find_in_table(t, offset, path),
        DeValue::Array(a) => {
            for (i, item) in a.iter().enumerate() {
                let mut sub = path.index(i);
                if find_in_value(item.get_ref(), offset, &mut sub) {
                    *path = sub;
                    return true;
                }
                if item.span().contains(&offset) {
                    *path = sub;
                    return true;
                }
            }
            false
        }
        _ => false,
    }
}
