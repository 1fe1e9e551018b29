//! Errors in scene input, each naming the file, the line where the file has one, and the key.
//! The key paths and key errors themselves belong to the descriptions (`describe::key`),
//! which every kind of thing uses to read its parameters.

pub use crate::core::describe::key::{KeyError, KeyPath, SceneError, Seg};
