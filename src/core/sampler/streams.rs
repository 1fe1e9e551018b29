//! The random streams of a render, named in one table. Each is a salt mixed into the scene's
//! seed, so that two uses of randomness never share a stream (a shared stream would correlate
//! the estimates it feeds). Changing a value changes every image rendered with it.

/// Camera samples of the uniform passes (the film's samples: no salt, as in every earlier
/// version, so the images of a seed stay what they were). The coarse previews take the first
/// of these at each block's centre pixel, so the base pass can keep them.
pub const CAMERA: u64 = 0;
/// The order in which each group of 16 camera samples visits the 4 x 4 pixel strata.
pub const STRATA_ORDER: u64 = 0x57a7_1f1e_d000;
/// The four extra samples of edge pixels (adaptive anti-aliasing).
pub const ANTI_ALIAS: u64 = 0xaa5a_3b1e;
/// The camera paths of stochastic progressive photon mapping.
pub const SPPM_CAMERA: u64 = 0x5bb3;
/// Photon batches of SPPM iteration k are seeded with `seed + SPPM_PHOTON_STEP * (k + 1)`.
pub const SPPM_PHOTON_STEP: u64 = 0x9e37_79b9_7f4a_7c15;
/// Photons aimed at the specular objects (caustic map and SPPM's caustic half).
pub const CAUSTIC_PHOTONS: u64 = 0xca05_71c0;
/// Photons emitted everywhere (global map and SPPM's global half).
pub const GLOBAL_PHOTONS: u64 = 0x610b_a100;
/// The seed of the references `caustic bench error` renders for itself.
pub const BENCH_REFERENCE: u64 = 0x5eed_0f7e57;
/// The random directions of `caustic bench raycast --incoherent` (one stream per pixel).
pub const BENCH_INCOHERENT: u64 = 0x1c0e;
/// The camera sub-paths of vertex connection and merging.
pub const VCM_CAMERA: u64 = 0x7c3c_a3e0;
/// The light sub-paths of vertex connection and merging.
pub const VCM_LIGHT: u64 = 0x7c31_9e70;
