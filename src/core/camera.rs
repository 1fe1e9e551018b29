//! A pinhole camera with a vertical field of view, placed by look-at.

use crate::core::math::Ray;
use glam::{Vec2, Vec3};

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

    /// The offset rays of a ray differential toward `q`: from the pinhole through the film
    /// positions `step` pixels to the right of and below the one `q` is seen at (None when
    /// `q` is behind the camera). Their directions are not unit: a tangent plane is met
    /// along any multiple of them.
    pub fn offset_rays(&self, q: Vec3, step: f32) -> Option<[Ray; 2]> {
        let d = q - self.position;
        let z = d.dot(self.forward);
        if z <= 0.0 || !z.is_finite() {
            return None;
        }
        // On the image plane at distance 1, a pixel is 2 |right| / width wide.
        let on_plane = d / z;
        let dx = self.right * (2.0 * step / self.width as f32);
        let dy = -self.up * (2.0 * step / self.height as f32);
        Some([Ray::new(self.position, on_plane + dx), Ray::new(self.position, on_plane + dy)])
    }

    pub fn forward(&self) -> Vec3 {
        self.forward
    }

    /// The height of one pixel on a plane facing the camera at `distance`.
    pub fn pixel_footprint(&self, distance: f32) -> f32 {
        2.0 * distance * self.up.length() / self.height as f32
    }

    /// Where the world point `q` lands on the image, in the pixel coordinates [`Camera::ray`]
    /// takes (x right, y down), or None when it is behind the camera or off the image.
    pub fn raster(&self, q: Vec3) -> Option<Vec2> {
        let d = q - self.position;
        let z = d.dot(self.forward);
        if z <= 0.0 {
            return None;
        }
        let sx = d.dot(self.right) / (z * self.right.length_squared());
        let sy = d.dot(self.up) / (z * self.up.length_squared());
        let x = (sx + 1.0) * 0.5 * self.width as f32;
        let y = (1.0 - sy) * 0.5 * self.height as f32;
        let inside =
            (0.0..self.width as f32).contains(&x) && (0.0..self.height as f32).contains(&y);
        inside.then_some(Vec2::new(x, y))
    }

    /// The distance from the pinhole of an image plane on which a pixel has unit area: the
    /// density of a camera ray's direction per pixel is then (D / cos)^2 / cos, with cos the
    /// angle to the view axis (what light tracing divides by).
    pub fn unit_pixel_plane_distance(&self) -> f32 {
        self.height as f32 / (2.0 * self.up.length())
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

    #[test]
    fn raster_inverts_ray() {
        let c = Camera::look_at(
            Vec3::new(0.3, 1.0, 3.0),
            Vec3::new(0.0, 0.8, 0.0),
            Vec3::Y,
            40.0,
            64,
            48,
        );
        for &(x, y) in &[(0.5f32, 0.5f32), (31.2, 20.7), (63.9, 47.9), (10.0, 40.0)] {
            let q = c.ray(x, y).at(2.7);
            let r = c.raster(q).expect("on the image");
            assert!((r.x - x).abs() < 1e-3 && (r.y - y).abs() < 1e-3, "{r} vs ({x}, {y})");
        }
        assert!(c.raster(Vec3::new(0.3, 1.0, 5.0)).is_none(), "behind the camera");
        assert!(c.raster(c.ray(-3.0, 10.0).at(1.0)).is_none(), "off the image");
        // A pixel's solid angle on the axis is 1 / D^2.
        let d = c.unit_pixel_plane_distance();
        let a = c.ray(32.0, 24.0).d;
        let b = c.ray(33.0, 24.0).d;
        assert!(((a.angle_between(b)) * d - 1.0).abs() < 1e-3);
    }
}
