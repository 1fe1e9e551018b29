//! A scene's infinite planes tested against a ray eight at a time (`wide::f32x8`, points
//! and normals stored axis by axis), lane for lane the operations of
//! [`Plane::intersect`](crate::core::geometry::Plane::intersect) and the rule of
//! [`PrimHit::within`], so the hits are bit for bit the scalar test's.

use crate::core::geometry::{Plane, PrimHit};
use crate::core::math::Ray;
use wide::f32x8 as Lanes;

const LANES: usize = 8;

/// Eight planes: points and unit normals axis by axis. Unused lanes have a zero normal,
/// so no ray meets them (`denom == 0`).
#[derive(Clone, Copy, Debug)]
struct Chunk {
    point: [Lanes; 3],
    normal: [Lanes; 3],
}

/// The planes of a scene in order, in chunks of eight.
#[derive(Clone, Debug, Default)]
pub struct PlaneSet {
    chunks: Vec<Chunk>,
}

impl PlaneSet {
    pub fn new(planes: &[Plane]) -> PlaneSet {
        let chunks = planes
            .chunks(LANES)
            .map(|group| {
                let mut point = [[0.0f32; LANES]; 3];
                let mut normal = [[0.0f32; LANES]; 3];
                for (lane, p) in group.iter().enumerate() {
                    for axis in 0..3 {
                        point[axis][lane] = p.point[axis];
                        normal[axis][lane] = p.normal[axis];
                    }
                }
                Chunk { point: point.map(Lanes::new), normal: normal.map(Lanes::new) }
            })
            .collect();
        PlaneSet { chunks }
    }

    pub fn is_empty(&self) -> bool {
        self.chunks.is_empty()
    }

    /// Each lane's `t` and a mask of the lanes whose hit lies in `(0, t_max)`: for each
    /// plane, `denom = d . n`, none if it is 0, else `t = ((point - o) . n) / denom`, with
    /// the dot products summed x, y, z in that order as `Vec3::dot` does.
    #[inline(always)]
    fn chunk_hits(chunk: &Chunk, o: &[Lanes; 3], d: &[Lanes; 3], t_max: Lanes) -> (Lanes, u32) {
        let n = &chunk.normal;
        let denom = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
        let num = (chunk.point[0] - o[0]) * n[0]
            + (chunk.point[1] - o[1]) * n[1]
            + (chunk.point[2] - o[2]) * n[2];
        let t = num / denom;
        let ok = !denom.simd_eq(Lanes::ZERO) & t.simd_gt(Lanes::ZERO) & t.simd_lt(t_max);
        (t, ok.to_bitmask())
    }

    #[inline(always)]
    fn ray_lanes(ray: &Ray) -> ([Lanes; 3], [Lanes; 3]) {
        ([0, 1, 2].map(|a| Lanes::splat(ray.o[a])), [0, 1, 2].map(|a| Lanes::splat(ray.d[a])))
    }

    /// The closest plane hit in `(0, t_max)` and the plane's index: what testing the planes
    /// one by one in order with [`Plane::intersect`], each against the closest hit so far,
    /// finds (on equal distances the first plane).
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<(u32, PrimHit)> {
        let (o, d) = Self::ray_lanes(ray);
        let mut best = None;
        let mut t_best = t_max;
        for (c, chunk) in self.chunks.iter().enumerate() {
            let (t, mut mask) = Self::chunk_hits(chunk, &o, &d, Lanes::splat(t_best));
            if mask == 0 {
                continue;
            }
            let t = t.to_array();
            while mask != 0 {
                let lane = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                if t[lane] < t_best {
                    t_best = t[lane];
                    best = Some((c * LANES + lane) as u32);
                }
            }
        }
        best.map(|i| (i, PrimHit { t: t_best, b1: 0.0, b2: 0.0 }))
    }

    /// Whether any plane is hit in `(0, t_max)`.
    #[inline]
    pub fn hits_any(&self, ray: &Ray, t_max: f32) -> bool {
        let (o, d) = Self::ray_lanes(ray);
        let t_max = Lanes::splat(t_max);
        self.chunks.iter().any(|chunk| Self::chunk_hits(chunk, &o, &d, t_max).1 != 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::geometry::plane::default_tangents;
    use crate::core::math::Pcg32;
    use glam::Vec3;

    fn plane(point: Vec3, normal: Vec3) -> Plane {
        let (tangent_u, tangent_v) = default_tangents(normal);
        Plane { point, normal, tangent_u, tangent_v, uv_scale: 1.0, material: 0 }
    }

    /// The scalar rule, plane by plane: the reference.
    fn one_by_one(planes: &[Plane], ray: &Ray, t_max: f32) -> Option<(u32, PrimHit)> {
        let mut best = None;
        let mut t_best = t_max;
        for (i, p) in planes.iter().enumerate() {
            if let Some(h) = p.intersect(ray, t_best) {
                t_best = h.t;
                best = Some((i as u32, h));
            }
        }
        best
    }

    /// Random planes (1 to 19, so one to three chunks), among them axis-aligned ones, ones
    /// repeated (equal distances) and rays parallel to some: same plane, t bit for bit, and
    /// the same any-hit answer as the scalar test, for finite and infinite t_max.
    #[test]
    fn agrees_bit_for_bit_with_the_scalar_test() {
        let mut rng = Pcg32::new(17, 4);
        let r3 = |rng: &mut Pcg32| Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
        let axes = [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z];
        for round in 0..3000 {
            let n = 1 + round % 19;
            let mut planes: Vec<Plane> = (0..n)
                .map(|k| {
                    let normal = if k % 2 == 0 {
                        axes[k % 6]
                    } else {
                        (r3(&mut rng) - 0.5).normalize_or(Vec3::Y)
                    };
                    plane((r3(&mut rng) - 0.5) * 4.0, normal)
                })
                .collect();
            if n > 3 {
                planes[n - 1] = planes[1].clone();
            }
            let set = PlaneSet::new(&planes);
            let o = (r3(&mut rng) - 0.5) * 2.0;
            let d =
                if round % 5 == 0 { Vec3::X } else { (r3(&mut rng) - 0.5).normalize_or(Vec3::Z) };
            let ray = Ray::new(o, d);
            for t_max in [f32::INFINITY, 1.5] {
                let want = one_by_one(&planes, &ray, t_max);
                let got = set.intersect(&ray, t_max);
                assert_eq!(
                    got.map(|(i, h)| (i, h.t.to_bits())),
                    want.map(|(i, h)| (i, h.t.to_bits())),
                    "round {round}"
                );
                assert_eq!(set.hits_any(&ray, t_max), want.is_some());
            }
        }
        assert!(PlaneSet::new(&[]).intersect(&Ray::new(Vec3::ZERO, Vec3::X), 1.0).is_none());
    }
}
