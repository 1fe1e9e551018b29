//! Spawning the next ray of a path from a surface hit: the origin offset off the surface by
//! the hit point's error bound, to the side the new direction leaves on.

use super::SurfaceHit;
use crate::core::math::Ray;
use crate::core::math::offset::offset_ray_origin;
use glam::Vec3;

impl SurfaceHit {
    /// The ray leaving this hit in direction `dir`. `ng` is the geometric normal (either
    /// orientation): the origin moves along it to the side `dir` points to, so reflected and
    /// transmitted rays alike start off the surface on their own side.
    #[inline]
    pub fn spawn_ray(&self, ng: Vec3, dir: Vec3) -> Ray {
        Ray::new(offset_ray_origin(self.p, self.p_err, ng, dir), dir)
    }
}

#[cfg(test)]
mod tests {
    use crate::core::geometry::{PrimRef, SurfaceHit};
    use glam::{Vec2, Vec3};

    #[test]
    fn reflected_and_transmitted_rays_start_on_their_own_side() {
        let hit = SurfaceHit {
            t: 1.0,
            p: Vec3::new(0.0, 1.0, 0.0),
            p_err: Vec3::splat(1e-6),
            n: Vec3::Y,
            ns: Vec3::Y,
            uv: Vec2::ZERO,
            material: 0,
            prim: PrimRef::Sphere(0),
        };
        let up = hit.spawn_ray(Vec3::Y, Vec3::new(0.6, 0.8, 0.0));
        let down = hit.spawn_ray(Vec3::Y, Vec3::new(0.6, -0.8, 0.0));
        assert!(up.o.y > 1.0 && down.o.y < 1.0, "{:?} {:?}", up.o, down.o);
        // Either orientation of the normal gives the same origin.
        assert_eq!(hit.spawn_ray(-Vec3::Y, down.d).o, down.o);
    }
}
