//! Light sources. Point lights here; emissive shapes join them as area lights with the path
//! tracer.

use glam::Vec3;

/// An isotropic point light with radiant intensity `intensity` (W/sr).
#[derive(Clone, Debug)]
pub struct PointLight {
    pub position: Vec3,
    pub intensity: Vec3,
}
