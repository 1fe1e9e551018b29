//! Triangle meshes in world space: positions, optional vertex normals and UVs, and a
//! material per face.

use super::{Aabb, PrimHit, PrimRef, SurfaceHit};
use crate::core::math::gamma;
use glam::{Vec2, Vec3};

#[derive(Clone, Debug, Default)]
pub struct Mesh {
    pub positions: Vec<Vec3>,
    /// Per-vertex normals (world space, unit), empty when the OBJ has none.
    pub normals: Vec<Vec3>,
    /// Per-vertex texture coordinates, empty when the OBJ has none.
    pub uvs: Vec<Vec2>,
    pub indices: Vec<[u32; 3]>,
    /// Material of each face.
    pub face_materials: Vec<u32>,
    /// Interpolate vertex normals for shading.
    pub smooth: bool,
}

impl Mesh {
    pub fn vertices(&self, face: usize) -> [Vec3; 3] {
        let [a, b, c] = self.indices[face];
        [self.positions[a as usize], self.positions[b as usize], self.positions[c as usize]]
    }

    pub fn face_bounds(&self, face: usize) -> Aabb {
        Aabb::from_points(&self.vertices(face))
    }

    /// The barycentrics (b1, b2) of `q` on or beside face `face`'s plane.
    fn barycentrics_near(&self, face: usize, q: Vec3) -> (f32, f32) {
        let [p0, p1, p2] = self.vertices(face);
        let (e1, e2, v) = (p1 - p0, p2 - p0, q - p0);
        let (d00, d01, d11) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
        let (d20, d21) = (v.dot(e1), v.dot(e2));
        let denom = d00 * d11 - d01 * d01;
        if denom != 0.0 {
            ((d11 * d20 - d01 * d21) / denom, (d00 * d21 - d01 * d20) / denom)
        } else {
            (0.0, 0.0)
        }
    }

    /// The shading normal of face `face` at `q` (on or beside its plane), interpolated by
    /// `q`'s barycentrics, which past an edge extend it.
    pub fn normal_near(&self, face: usize, q: Vec3) -> Vec3 {
        let (b1, b2) = self.barycentrics_near(face, q);
        self.surface(face, &PrimHit { t: 0.0, b1, b2 }, PrimRef::Triangle(0)).ns
    }

    /// The texture coordinates of face `face` at `q`, interpolated likewise.
    pub fn uv_near(&self, face: usize, q: Vec3) -> Vec2 {
        let (b1, b2) = self.barycentrics_near(face, q);
        let [i0, i1, i2] = self.indices[face].map(|i| i as usize);
        if self.uvs.is_empty() {
            Vec2::new(b1, b2)
        } else {
            self.uvs[i0] * (1.0 - b1 - b2) + self.uvs[i1] * b1 + self.uvs[i2] * b2
        }
    }

    /// Builds the surface record of a hit on face `face` (barycentrics in `hit`).
    pub fn surface(&self, face: usize, hit: &PrimHit, prim: PrimRef) -> SurfaceHit {
        let [i0, i1, i2] = self.indices[face].map(|i| i as usize);
        let (b1, b2) = (hit.b1, hit.b2);
        let b0 = 1.0 - b1 - b2;
        let [p0, p1, p2] = self.vertices(face);
        let p = p0 * b0 + p1 * b1 + p2 * b2;
        let p_err = gamma(7) * ((p0 * b0).abs() + (p1 * b1).abs() + (p2 * b2).abs());
        let n = (p1 - p0).cross(p2 - p0).normalize_or_zero();
        let mut ns = n;
        if self.smooth && !self.normals.is_empty() {
            let interp = self.normals[i0] * b0 + self.normals[i1] * b1 + self.normals[i2] * b2;
            let interp = interp.normalize_or_zero();
            if interp != Vec3::ZERO {
                ns = if interp.dot(n) < 0.0 { -interp } else { interp };
            }
        }
        let uv = if self.uvs.is_empty() {
            Vec2::new(b1, b2)
        } else {
            self.uvs[i0] * b0 + self.uvs[i1] * b1 + self.uvs[i2] * b2
        };
        SurfaceHit { t: hit.t, p, p_err, n, ns, uv, material: self.face_materials[face], prim }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hit one unit along the ray at barycentrics (b1, b2).
    fn hit_at(b1: f32, b2: f32) -> PrimHit {
        PrimHit { t: 1.0, b1, b2 }
    }

    fn one_triangle(smooth: bool) -> Mesh {
        Mesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: vec![Vec3::Z, Vec3::new(0.0, 0.6, 0.8), Vec3::new(0.6, 0.0, 0.8)],
            uvs: vec![Vec2::new(0.0, 0.0), Vec2::new(1.0, 0.0), Vec2::new(0.5, 1.0)],
            indices: vec![[0, 1, 2]],
            face_materials: vec![7],
            smooth,
        }
    }

    #[test]
    fn uv_and_position_are_barycentric_interpolations() {
        let m = one_triangle(true);
        let s = m.surface(0, &hit_at(0.2, 0.3), PrimRef::Triangle(0));
        assert!((s.p - Vec3::new(0.2, 0.3, 0.0)).length() < 1e-6);
        // uv = 0.5 * (0,0) + 0.2 * (1,0) + 0.3 * (0.5,1)
        assert!((s.uv - Vec2::new(0.35, 0.3)).length() < 1e-6, "{:?}", s.uv);
        assert_eq!(s.material, 7);
        assert!((s.n - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn smooth_shading_interpolates_normals_flat_does_not() {
        let s = one_triangle(true).surface(0, &hit_at(1.0, 0.0), PrimRef::Triangle(0));
        assert!((s.ns - Vec3::new(0.0, 0.6, 0.8)).length() < 1e-6);
        let f = one_triangle(false).surface(0, &hit_at(1.0, 0.0), PrimRef::Triangle(0));
        assert!((f.ns - Vec3::Z).length() < 1e-6);
    }
}
