//! The sphere that bounds what a distant light (a sun, the sky) shines on: the scene's finite
//! geometry and the camera. Photons and light sub-paths from a distant light leave a disc as
//! wide as this sphere, upstream of it and facing their direction, so that each carries the
//! radiance times the disc's area over the density of its direction (pbrt-v4's `SampleLe`
//! for distant and infinite lights, SmallVCM's `SceneSphere`); shadow rays towards a distant
//! light end beyond it.

use crate::core::geometry::Aabb;
use crate::core::math::Frame;
use crate::core::math::sampling::concentric_disk;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneSphere {
    pub center: Vec3,
    pub radius: f32,
}

impl Default for SceneSphere {
    fn default() -> Self {
        SceneSphere { center: Vec3::ZERO, radius: 1.0 }
    }
}

impl SceneSphere {
    /// The sphere around `bounds`; `self` as it is for empty or unbounded bounds.
    pub fn around(self, bounds: Aabb) -> SceneSphere {
        let (c, r) = (bounds.centroid(), 0.5 * bounds.extent().length());
        if !bounds.is_empty() && c.is_finite() && r.is_finite() {
            SceneSphere { center: c, radius: r.max(1e-3) }
        } else {
            self
        }
    }

    /// The area of the disc emission leaves: the sphere's cross-section.
    pub fn disc_area(&self) -> f32 {
        PI * self.radius * self.radius
    }

    /// A point from `p` along the unit direction `towards`, beyond everything in the scene
    /// (a shadow ray's target).
    pub fn beyond(&self, p: Vec3, towards: Vec3) -> Vec3 {
        p + towards * (2.0 * (self.radius + (p - self.center).length()))
    }

    /// A uniform point (for `u` in [0, 1)^2) on the disc upstream of the sphere whose light
    /// travels along the unit direction `w`, facing it.
    pub fn point_on_disc(&self, w: Vec3, u: Vec2) -> Vec3 {
        let d = concentric_disk(u) * self.radius;
        let frame = Frame::from_normal(w);
        self.center - w * self.radius + frame.to_world(Vec3::new(d.x, d.y, 0.0))
    }
}
