//! A pinhole camera with a vertical field of view, placed by look-at.

use crate::core::math::Ray;
use glam::Vec3;

#[derive(Clone, Debug)]
pub struct Camera {
    pub position: Vec3,
    pub width: u32,
    pub height: u32,
    forward: Vec3,
    /// Right and up axes scaled to the image plane at distance 1.
    right: Vec3,
    up: Vec3,
}

impl Camera {
    /// `fov_y` in degrees. The caller has checked that the view direction is non-zero and not
    /// parallel to `up`.
    pub fn look_at(
        position: Vec3,
        target: Vec3,
        up: Vec3,
        fov_y: f32,
        width: u32,
        height: u32,
    ) -> Camera {
        let forward = (target - position).normalize();
        let right = forward.cross(up).normalize();
        let true_up = right.cross(forward);
        let tan_half = (fov_y.to_radians() * 0.5).tan();
        let aspect = width as f32 / height as f32;
        Camera {
            position,
            width,
            height,
            forward,
            right: right * (tan_half * aspect),
            up: true_up * tan_half,
        }
    }

    /// The primary ray through film position (x, y) in pixels, y growing downwards.
    #[inline]
    pub fn ray(&self, x: f32, y: f32) -> Ray {
        let sx = 2.0 * x / self.width as f32 - 1.0;
        let sy = 1.0 - 2.0 * y / self.height as f32;
        let d = (self.forward + self.right * sx + self.up * sy).normalize();
        Ray::new(self.position, d)
    }

    pub fn forward(&self) -> Vec3 {
        self.forward
    }

    /// The height of one pixel on a plane facing the camera at `distance`.
    pub fn pixel_footprint(&self, distance: f32) -> f32 {
        2.0 * distance * self.up.length() / self.height as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_ray_looks_at_target_and_fov_is_vertical() {
        let c = Camera::look_at(
            Vec3::new(0.0, 1.0, 3.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::Y,
            90.0,
            200,
            100,
        );
        let r = c.ray(100.0, 50.0);
        assert!((r.d - -Vec3::Z).length() < 1e-6);
        // Top edge at 45 degrees up for a 90 degree vertical fov.
        let top = c.ray(100.0, 0.0);
        assert!((top.d.y - top.d.z.abs()).abs() < 1e-6);
        // Right edge: the aspect ratio 2 widens it to atan(2).
        let right = c.ray(200.0, 50.0);
        assert!((right.d.x / right.d.z.abs() - 2.0).abs() < 1e-5);
        assert!(right.d.x > 0.0);
    }
}
