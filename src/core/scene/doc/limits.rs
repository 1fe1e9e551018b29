//! The bounds a scene's values must keep to be renderable: what [`SceneDoc::validate`]
//! enforces and the editors' widgets offer.
//!
//! [`SceneDoc::validate`]: super::SceneDoc::validate

/// The deepest recursion a scene may ask for (`max_depth`).
pub const MAX_DEPTH_LIMIT: u32 = 1024;
/// Bytes a stored photon takes: position, incoming direction, power and normal (48), its
/// bounce count (4 with padding), and its share of the kd-tree.
pub const PHOTON_BYTES: u64 = 68;
/// Photon counts above this would not fit in memory (6.8 GB of photons, twice that with the
/// final-gather map, on a 24 GB machine).
pub const MAX_PHOTONS: u64 = 100_000_000;
/// Largest image side accepted.
pub const MAX_IMAGE_SIDE: u32 = 16384;
