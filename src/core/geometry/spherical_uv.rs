//! Texture coordinates from spherical angles, shared by spheres and quadrics.

use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// Maps a direction from the centre (object space, y up) to (u, v): u runs once around the
/// y axis (u = 0.5 faces +z, increasing towards +x), v = 0 at the south pole, 1 at the north.
pub fn spherical_uv(local: Vec3) -> Vec2 {
    let d = local.normalize_or_zero();
    let u = 0.5 + d.x.atan2(d.z) / (2.0 * PI);
    let v = 1.0 - d.y.clamp(-1.0, 1.0).acos() / PI;
    Vec2::new(u, v)
}

/// How far [`spherical_uv`] moves from unit direction `from` to the nearby unit direction
/// `to`, to first order (by the angles' derivatives at `from`): no atan2 or acos, and no
/// seam where u wraps.
pub fn spherical_uv_step(from: Vec3, to: Vec3) -> Vec2 {
    let d = to - from;
    let around = from.x * from.x + from.z * from.z;
    let du = (from.z * d.x - from.x * d.z) / (2.0 * PI * around);
    let dv = d.y / (PI * around.sqrt());
    Vec2::new(du, dv)
}

/// [`spherical_uv`] of the direction `local()` when texture coordinates are wanted, else
/// zero without computing the direction or the angles.
#[inline]
pub fn spherical_uv_if(with_uv: bool, local: impl FnOnce() -> Vec3) -> Vec2 {
    if with_uv { spherical_uv(local()) } else { Vec2::ZERO }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn poles_and_front() {
        assert!((spherical_uv(Vec3::Y).y - 1.0).abs() < 1e-6);
        assert!(spherical_uv(-Vec3::Y).y.abs() < 1e-6);
        let f = spherical_uv(Vec3::Z);
        assert!((f.x - 0.5).abs() < 1e-6 && (f.y - 0.5).abs() < 1e-6);
        assert!((spherical_uv(Vec3::X).x - 0.75).abs() < 1e-6);
    }
}
