//! Small numeric building blocks: rays, shading frames, robust ray offsets, random numbers
//! and sampling routines.

pub mod equirect;
pub mod frame;
pub mod offset;
pub mod piecewise;
pub mod ray;
pub mod rng;
pub mod sampling;

pub use frame::Frame;
pub use ray::Ray;
pub use rng::Pcg32;

/// Half an ulp of 1.0 in f32: the unit roundoff used by the error bounds.
pub const MACHINE_EPSILON: f32 = f32::EPSILON * 0.5;

/// The classic error-bound factor gamma(n) = n u / (1 - n u) (Higham; pbrt-v4 `gamma`).
#[inline]
pub fn gamma(n: i32) -> f32 {
    let nu = n as f32 * MACHINE_EPSILON;
    nu / (1.0 - nu)
}
