//! The renderer: scene description, geometry, acceleration, materials, lights, cameras,
//! integrators and film. Nothing here knows about a GUI or a terminal.

pub mod aa;
pub mod accel;
pub mod adaptive;
pub mod camera;
pub mod color;
pub mod describe;
pub mod film;
pub mod geometry;
pub mod image_io;
pub mod integrator;
pub mod light;
pub mod material;
pub mod math;
pub mod metrics;
pub mod noise;
pub mod render;
pub mod sampler;
pub mod scene;
pub mod session;
pub mod splat_film;
pub mod stress;
