//! Infinite planes, with texture coordinates from the position along two tangent axes.

use super::{PrimHit, PrimRef, SurfaceHit};
use crate::core::math::{Ray, gamma};
use glam::{Vec2, Vec3};

#[derive(Clone, Debug)]
pub struct Plane {
    pub point: Vec3,
    /// Unit normal.
    pub normal: Vec3,
    /// Unit tangent along which u grows.
    pub tangent_u: Vec3,
    /// Unit tangent along which v grows.
    pub tangent_v: Vec3,
    /// Texture repeats per metre.
    pub uv_scale: f32,
    pub material: u32,
}

/// The default tangents of a plane with unit normal `n`, in its own space: for floors and
/// ceilings u runs along +x and v away from a viewer on +z; for walls v runs up (+y).
pub fn default_tangents(n: Vec3) -> (Vec3, Vec3) {
    if n.y.abs() > 0.9 {
        let tu = (Vec3::X - n * n.x).normalize();
        (tu, n.cross(tu).normalize())
    } else {
        let tv = (Vec3::Y - n * n.y).normalize();
        (tv.cross(n).normalize(), tv)
    }
}

impl Plane {
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<PrimHit> {
        let denom = ray.d.dot(self.normal);
        if denom == 0.0 {
            return None;
        }
        let t = (self.point - ray.o).dot(self.normal) / denom;
        PrimHit::within(t, t_max)
    }

    pub fn surface(&self, ray: &Ray, hit: &PrimHit, prim: PrimRef) -> SurfaceHit {
        let raw = ray.at(hit.t);
        // Project onto the plane to remove the error along the normal that o + t d carries.
        let rel = raw - self.point;
        let rel = rel - self.normal * rel.dot(self.normal);
        let p = self.point + rel;
        let p_err =
            gamma(6) * (self.point.abs() + rel.abs()) + gamma(2) * raw.abs() * self.normal.abs();
        let uv = Vec2::new(rel.dot(self.tangent_u), rel.dot(self.tangent_v)) * self.uv_scale;
        SurfaceHit {
            t: hit.t,
            p,
            p_err,
            n: self.normal,
            ns: self.normal,
            uv,
            material: self.material,
            prim,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn floor() -> Plane {
        let (tangent_u, tangent_v) = default_tangents(Vec3::Y);
        Plane {
            point: Vec3::ZERO,
            normal: Vec3::Y,
            tangent_u,
            tangent_v,
            uv_scale: 2.0,
            material: 0,
        }
    }

    #[test]
    fn hits_from_above_and_below() {
        let p = floor();
        let down = Ray::new(Vec3::new(0.5, 2.0, -1.0), -Vec3::Y);
        let h = p.intersect(&down, 10.0).unwrap();
        assert!((h.t - 2.0).abs() < 1e-6);
        let s = p.surface(&down, &h, PrimRef::Plane(0));
        assert_eq!(s.p.y, 0.0);
        assert!((s.uv - Vec2::new(1.0, 2.0)).length() < 1e-6, "{:?}", s.uv);
        assert!(p.intersect(&Ray::new(Vec3::new(0.0, -1.0, 0.0), Vec3::Y), 10.0).is_some());
    }

    #[test]
    fn parallel_ray_misses() {
        let p = floor();
        assert!(p.intersect(&Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::X), 1e30).is_none());
        assert!(p.intersect(&Ray::new(Vec3::ZERO, Vec3::X), 1e30).is_none());
    }

    #[test]
    fn tangents_are_orthonormal() {
        for n in [Vec3::Y, -Vec3::Y, Vec3::Z, Vec3::X, Vec3::new(1.0, 1.0, 0.0).normalize()] {
            let (u, v) = default_tangents(n);
            assert!(u.dot(v).abs() < 1e-6 && u.dot(n).abs() < 1e-6 && v.dot(n).abs() < 1e-6);
            assert!((u.length() - 1.0).abs() < 1e-6 && (v.length() - 1.0).abs() < 1e-6);
        }
    }
}
