//! Caustic photons from a distant light (a sun, the sky), aimed. Photons of one direction
//! travel in parallel, so where a finite light's are aimed by cones from their point (trace.rs)
//! these start on the discs that the specular objects' bounding spheres cast across their
//! direction, upstream of the scene. A disc is chosen by its area and a point on it
//! uniformly, so the point's density over the plane across the direction is the number of
//! discs covering it over their total area (overlaps are not counted twice). A photon's flux
//! is its light's radiance over that density and its direction's. A photon that would start
//! outside every disc could not meet a specular surface first, and no caustic path begins
//! with anything else: only the wasted ones are left out.

use super::trace::CausticTargets;
use crate::core::light::scene_sphere::SceneSphere;
use crate::core::math::Frame;
use crate::core::math::sampling::concentric_disk;
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// Where an aimed photon of a distant light starts, and the area of the plane across its
/// direction that it stands for (one over its density there).
#[derive(Clone, Copy, Debug)]
pub struct ParallelStart {
    pub x: Vec3,
    pub area: f32,
}

impl CausticTargets {
    /// A start for a photon travelling along the unit direction `w`, upstream of `scene`
    /// (the sphere around the finite geometry), from `u_disc` (which disc) and `u`; None
    /// where the targets cannot be aimed at (none, or an unbounded specular surface).
    pub fn parallel_start(
        &self,
        w: Vec3,
        scene: &SceneSphere,
        u_disc: f32,
        u: Vec2,
    ) -> Option<ParallelStart> {
        if self.everywhere || self.targets.is_empty() {
            return None;
        }
        let total: f32 = self.targets.iter().map(|t| t.radius * t.radius).sum();
        if !(total > 0.0 && total.is_finite()) {
            return None;
        }
        let mut pick = u_disc * total;
        let chosen = self
            .targets
            .iter()
            .find(|t| {
                pick -= t.radius * t.radius;
                pick < 0.0
            })
            .unwrap_or(&self.targets[self.targets.len() - 1]);
        let d = concentric_disk(u) * chosen.radius;
        let across = chosen.center + Frame::from_normal(w).to_world(Vec3::new(d.x, d.y, 0.0));
        let covering = self
            .targets
            .iter()
            .filter(|t| {
                let v = t.center - across;
                (v - w * v.dot(w)).length_squared() <= t.radius * t.radius
            })
            .count()
            .max(1);
        // Back along -w until outside the scene's sphere, so nothing upstream is skipped.
        let back = ((across - scene.center).dot(w) + scene.radius).max(0.0) * (1.0 + 1e-4);
        Some(ParallelStart { x: across - w * back, area: PI * total / covering as f32 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::integrator::photon::trace::Target;
    use crate::core::math::Pcg32;

    /// Two overlapping spheres' discs: the starts lie upstream and on the discs, and the
    /// area each stands for averages, over the starts, to the area of the discs' union (its
    /// density's reciprocal integrated over where it is drawn). A density that counted the
    /// overlap twice would read less, one that ignored it more.
    #[test]
    fn starts_cover_the_discs_union_once() {
        let targets = CausticTargets {
            targets: vec![
                Target { center: Vec3::new(0.0, 1.0, 0.0), radius: 1.0 },
                Target { center: Vec3::new(1.0, 1.0, 0.0), radius: 1.0 },
            ],
            ..Default::default()
        };
        let scene = SceneSphere { center: Vec3::new(0.5, 1.0, 0.0), radius: 3.0 };
        let mut rng = Pcg32::new(3, 5);
        let n = 200_000;
        let mut area = 0.0f64;
        for _ in 0..n {
            let u = Vec2::new(rng.next_f32(), rng.next_f32());
            let s =
                targets.parallel_start(Vec3::NEG_Y, &scene, rng.next_f32(), u).expect("a start");
            assert!(s.x.y >= 4.0 - 1e-3, "upstream of the scene: {:?}", s.x);
            let on = |c: Vec3| Vec2::new(s.x.x - c.x, s.x.z - c.z).length() <= 1.0 + 1e-5;
            assert!(on(targets.targets[0].center) || on(targets.targets[1].center));
            area += s.area as f64;
        }
        // Two unit discs whose centres are 1 apart: 2 pi less their lens, 2 pi / 3 - sqrt(3) / 2.
        let pi = std::f64::consts::PI;
        let union = 2.0 * pi - (2.0 * pi / 3.0 - 3f64.sqrt() / 2.0);
        let mean = area / n as f64;
        assert!((mean / union - 1.0).abs() < 0.01, "{mean} against the union's {union}");
    }
}
