//! Spheres, intersected with a root selection that cannot return the surface a ray starts on.

use super::{Aabb, PrimHit, PrimRef, SurfaceHit, spherical_uv::spherical_uv_if};
use crate::core::math::{Ray, gamma};
use glam::{Mat3, Vec3};

#[derive(Clone, Debug)]
pub struct Sphere {
    pub center: Vec3,
    pub radius: f32,
    /// Rotation from world to the sphere's own frame, used only for texture coordinates.
    pub world_to_local: Mat3,
    pub material: u32,
}

impl Sphere {
    pub fn bounds(&self) -> Aabb {
        Aabb {
            min: self.center - Vec3::splat(self.radius),
            max: self.center + Vec3::splat(self.radius),
        }
    }

    /// Nearest hit in `(0, t_max)`. The side of the surface the origin lies on (sign of
    /// |o - c|^2 - r^2, computed as a product of a difference) decides which root counts, so
    /// a ray spawned just off the surface never finds the surface it left. The discriminant
    /// is computed from the perpendicular distance (Haines et al., Ray Tracing Gems ch. 7),
    /// which avoids the cancellation of b^2 - 4ac.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<PrimHit> {
        let f = ray.o - self.center;
        let b = f.dot(ray.d);
        let dist = f.length();
        let c = (dist - self.radius) * (dist + self.radius);
        let l = f - ray.d * b;
        let disc = (self.radius - l.length()) * (self.radius + l.length());
        if disc < 0.0 {
            return None;
        }
        let root = disc.sqrt();
        let t = if c > 0.0 {
            // Outside: only the near root, and only when moving towards the centre.
            if b >= 0.0 {
                return None;
            }
            c / (-b + root)
        } else {
            // Inside or on the surface: only the far root.
            let q = -b - b.signum() * root;
            if q == 0.0 {
                return None;
            }
            q.max(c / q)
        };
        PrimHit::within(t, t_max)
    }

    /// The surface at a hit; texture coordinates only `with_uv` (else zero).
    pub fn surface(&self, ray: &Ray, hit: &PrimHit, prim: PrimRef, with_uv: bool) -> SurfaceHit {
        let raw = ray.at(hit.t) - self.center;
        let n = raw.normalize_or_zero();
        let n = if n == Vec3::ZERO { Vec3::Y } else { n };
        // Re-project onto the surface: the error is then that of r * n plus the add.
        let rn = n * self.radius;
        let p = self.center + rn;
        let p_err = gamma(5) * rn.abs() + gamma(2) * (self.center.abs() + rn.abs());
        SurfaceHit {
            t: hit.t,
            p,
            p_err,
            n,
            ns: n,
            uv: spherical_uv_if(with_uv, || self.world_to_local * n),
            material: self.material,
            prim,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> Sphere {
        Sphere { center: Vec3::ZERO, radius: 1.0, world_to_local: Mat3::IDENTITY, material: 0 }
    }

    #[test]
    fn ray_from_outside_hits_near_side() {
        let s = unit();
        let h = s.intersect(&Ray::new(Vec3::new(0.0, 0.0, -3.0), Vec3::Z), 100.0).unwrap();
        assert!((h.t - 2.0).abs() < 1e-6);
        let sh =
            s.surface(&Ray::new(Vec3::new(0.0, 0.0, -3.0), Vec3::Z), &h, PrimRef::Sphere(0), true);
        assert!((sh.n - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6);
    }

    #[test]
    fn ray_from_inside_hits_far_side() {
        let s = unit();
        let h = s.intersect(&Ray::new(Vec3::new(0.0, 0.5, 0.0), Vec3::Y), 100.0).unwrap();
        assert!((h.t - 0.5).abs() < 1e-6);
        let h = s.intersect(&Ray::new(Vec3::new(0.0, 0.5, 0.0), -Vec3::Y), 100.0).unwrap();
        assert!((h.t - 1.5).abs() < 1e-6);
    }

    #[test]
    fn tangent_ray_touches_and_offset_ray_misses() {
        let s = unit();
        let h = s.intersect(&Ray::new(Vec3::new(1.0, 0.0, -3.0), Vec3::Z), 100.0);
        assert!(h.is_some_and(|h| (h.t - 3.0).abs() < 1e-3));
        assert!(s.intersect(&Ray::new(Vec3::new(1.0001, 0.0, -3.0), Vec3::Z), 100.0).is_none());
    }

    #[test]
    fn ray_pointing_away_misses() {
        let s = unit();
        assert!(s.intersect(&Ray::new(Vec3::new(0.0, 0.0, -3.0), -Vec3::Z), 100.0).is_none());
        assert!(s.intersect(&Ray::new(Vec3::new(0.0, 0.0, -3.0), Vec3::Z), 1.5).is_none());
    }
}
