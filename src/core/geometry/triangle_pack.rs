//! Up to eight triangles tested against one ray at once: the watertight test of
//! [`super::triangle`] evaluated lane by lane in SIMD (`wide::f32x8`), with the same
//! operations in the same order, so each lane's answer is the scalar test's answer. Lanes
//! where an edge function is exactly zero (the ray through an edge or vertex, where the
//! scalar test recomputes in double precision and applies its tie rule) are handed to the
//! scalar test.

use super::PrimHit;
use super::triangle::{intersect_triangle, ray_space_axes};
use crate::core::math::{Ray, gamma};
use glam::Vec3;
use wide::f32x8 as Lanes;

/// Triangles per pack: one AVX register of lanes.
pub const PACK: usize = 8;

/// Up to eight triangles, vertices stored axis by axis (`p[vertex][axis]` holds the eight
/// triangles' coordinates). Unused lanes repeat the first triangle.
#[derive(Clone, Copy, Debug)]
pub struct TrianglePack {
    p: [[Lanes; 3]; 3],
    /// Caller's index of the triangle in each lane.
    pub ids: [u32; PACK],
    /// Lanes holding a triangle (the rest are padding).
    pub len: u8,
}

/// What the watertight test needs of a ray, computed once per ray: the axis permutation
/// that makes z the dominant direction and the shear that maps the ray onto +z.
#[derive(Clone, Copy, Debug)]
pub struct TriangleRay {
    ray: Ray,
    k: [usize; 3],
    o: [Lanes; 3],
    sx: Lanes,
    sy: Lanes,
    sz: Lanes,
}

impl TriangleRay {
    #[inline]
    pub fn new(ray: &Ray) -> TriangleRay {
        let [kx, ky, kz] = ray_space_axes(ray.d);
        let (dx, dy, dz) = (ray.d[kx], ray.d[ky], ray.d[kz]);
        TriangleRay {
            ray: *ray,
            k: [kx, ky, kz],
            o: [Lanes::splat(ray.o[kx]), Lanes::splat(ray.o[ky]), Lanes::splat(ray.o[kz])],
            sx: Lanes::splat(-dx / dz),
            sy: Lanes::splat(-dy / dz),
            sz: Lanes::splat(1.0 / dz),
        }
    }
}

/// Lane-wise `a*b - c*d` with the products' rounding compensated, as the scalar test does.
#[inline(always)]
fn difference_of_products(a: Lanes, b: Lanes, c: Lanes, d: Lanes) -> Lanes {
    let cd = c * d;
    let dop = a.mul_add(b, -cd);
    let err = (-c).mul_add(d, cd);
    dop + err
}

#[inline(always)]
fn max3(a: Lanes, b: Lanes, c: Lanes) -> Lanes {
    a.max(b).max(c)
}

impl TrianglePack {
    /// Packs one to eight triangles; `ids[i]` names `triangles[i]`.
    pub fn new(triangles: &[[Vec3; 3]], ids: &[u32]) -> TrianglePack {
        assert!((1..=PACK).contains(&triangles.len()) && triangles.len() == ids.len());
        let lane = |i: usize| triangles[i.min(triangles.len() - 1)];
        let coord = |v: usize, axis: usize| Lanes::new(std::array::from_fn(|i| lane(i)[v][axis]));
        let mut lane_ids = [ids[0]; PACK];
        lane_ids[..ids.len()].copy_from_slice(ids);
        TrianglePack {
            p: [0, 1, 2].map(|v| [coord(v, 0), coord(v, 1), coord(v, 2)]),
            ids: lane_ids,
            len: triangles.len() as u8,
        }
    }

    /// The vertices of lane `lane`.
    pub fn triangle(&self, lane: usize) -> [Vec3; 3] {
        self.p
            .map(|v| Vec3::new(v[0].to_array()[lane], v[1].to_array()[lane], v[2].to_array()[lane]))
    }

    /// The closest hit among the pack's triangles in `(0, t_max)`: its lane and hit.
    #[inline]
    pub fn intersect(&self, r: &TriangleRay, t_max: f32) -> Option<(usize, PrimHit)> {
        let (valid, t, e1, e2, inv_det) = match self.test(r, t_max) {
            LaneTest::Vector { valid, t, e1, e2, inv_det } => (valid, t, e1, e2, inv_det),
            LaneTest::Scalar => return self.intersect_scalar(&r.ray, t_max),
        };
        if valid == 0 {
            return None;
        }
        let t = t.to_array();
        let mut best = valid.trailing_zeros() as usize;
        let mut rest = valid & (valid - 1);
        while rest != 0 {
            let lane = rest.trailing_zeros() as usize;
            if t[lane] < t[best] {
                best = lane;
            }
            rest &= rest - 1;
        }
        let inv = inv_det.to_array()[best];
        Some((
            best,
            PrimHit { t: t[best], b1: e1.to_array()[best] * inv, b2: e2.to_array()[best] * inv },
        ))
    }

    /// Whether any of the pack's triangles is hit in `(0, t_max)`.
    #[inline]
    pub fn hits_any(&self, r: &TriangleRay, t_max: f32) -> bool {
        match self.test(r, t_max) {
            LaneTest::Vector { valid, .. } => valid != 0,
            LaneTest::Scalar => self.intersect_scalar(&r.ray, t_max).is_some(),
        }
    }

    /// Every lane through the scalar test, nearest hit kept.
    fn intersect_scalar(&self, ray: &Ray, t_max: f32) -> Option<(usize, PrimHit)> {
        let mut best = None;
        let mut t_best = t_max;
        for lane in 0..self.len as usize {
            let [a, b, c] = self.triangle(lane);
            if let Some(h) = intersect_triangle(ray, t_best, a, b, c) {
                t_best = h.t;
                best = Some((lane, h));
            }
        }
        best
    }

    #[inline(always)]
    fn test(&self, r: &TriangleRay, t_max: f32) -> LaneTest {
        let [kx, ky, kz] = r.k;
        let zero = Lanes::ZERO;
        // Translate, permute and shear the vertices into ray space.
        let vertex = |v: usize| {
            let x = self.p[v][kx] - r.o[0];
            let y = self.p[v][ky] - r.o[1];
            let z = self.p[v][kz] - r.o[2];
            (x + r.sx * z, y + r.sy * z, z)
        };
        let (x0, y0, z0) = vertex(0);
        let (x1, y1, z1) = vertex(1);
        let (x2, y2, z2) = vertex(2);
        let e0 = difference_of_products(x1, y2, y1, x2);
        let e1 = difference_of_products(x2, y0, y2, x0);
        let e2 = difference_of_products(x0, y1, y0, x1);
        let on_edge = e0.simd_eq(zero) | e1.simd_eq(zero) | e2.simd_eq(zero);
        let lanes = (1u32 << self.len) - 1;
        if on_edge.to_bitmask() & lanes != 0 {
            return LaneTest::Scalar;
        }
        let any_neg = e0.simd_lt(zero) | e1.simd_lt(zero) | e2.simd_lt(zero);
        let any_pos = e0.simd_gt(zero) | e1.simd_gt(zero) | e2.simd_gt(zero);
        let det = e0 + e1 + e2;
        let (z0, z1, z2) = (z0 * r.sz, z1 * r.sz, z2 * r.sz);
        let t_scaled = e0 * z0 + e1 * z1 + e2 * z2;
        let t_max_det = Lanes::splat(t_max) * det;
        let neg_det = det.simd_lt(zero);
        let pos_det = det.simd_gt(zero);
        let out_neg = neg_det & (t_scaled.simd_ge(zero) | t_scaled.simd_lt(t_max_det));
        let out_pos = pos_det & (t_scaled.simd_le(zero) | t_scaled.simd_gt(t_max_det));
        let rejected = (any_neg & any_pos) | det.simd_eq(zero) | out_neg | out_pos;
        let mut valid = !rejected.to_bitmask() & lanes;
        if valid == 0 {
            return LaneTest::Vector { valid, t: zero, e1, e2, inv_det: zero };
        }
        let inv_det = Lanes::ONE / det;
        let t = t_scaled * inv_det;
        // Reject t that is not provably positive given the rounding error.
        let max_zt = max3(z0.abs(), z1.abs(), z2.abs());
        let max_xt = max3(x0.abs(), x1.abs(), x2.abs());
        let max_yt = max3(y0.abs(), y1.abs(), y2.abs());
        let delta_z = Lanes::splat(gamma(3)) * max_zt;
        let delta_x = Lanes::splat(gamma(5)) * (max_xt + max_zt);
        let delta_y = Lanes::splat(gamma(5)) * (max_yt + max_zt);
        let delta_e = Lanes::splat(2.0)
            * (Lanes::splat(gamma(2)) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
        let max_e = max3(e0.abs(), e1.abs(), e2.abs());
        let delta_t = Lanes::splat(3.0)
            * (Lanes::splat(gamma(3)) * max_e * max_zt + delta_e * max_zt + delta_z * max_e)
            * inv_det.abs();
        valid &= !t.simd_le(delta_t).to_bitmask();
        LaneTest::Vector { valid, t, e1, e2, inv_det }
    }
}

/// The outcome of the SIMD pass: lanes that hit (bit i for lane i) with their t, edge
/// functions and 1/det; or "ask the scalar test" when a lane lies exactly on an edge.
enum LaneTest {
    Vector { valid: u32, t: Lanes, e1: Lanes, e2: Lanes, inv_det: Lanes },
    Scalar,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::math::Pcg32;

    fn random_triangle(rng: &mut Pcg32) -> [Vec3; 3] {
        let mut p = || Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32()) * 2.0 - 1.0;
        [p(), p(), p()]
    }

    /// Every lane answers exactly as the scalar test: same hit or miss, same t and
    /// barycentrics bit for bit, for random rays and triangles and rays through the
    /// triangles' vertices and edges.
    #[test]
    fn lanes_agree_with_the_scalar_test_bit_for_bit() {
        let mut rng = Pcg32::new(3, 9);
        let mut hits = 0;
        for round in 0..20_000 {
            let len = 1 + round % PACK;
            let tris: Vec<[Vec3; 3]> = (0..len).map(|_| random_triangle(&mut rng)).collect();
            let ids: Vec<u32> = (0..len as u32).collect();
            let pack = TrianglePack::new(&tris, &ids);
            let uv = rng.next_2d();
            let o = Vec3::new(uv.x, uv.y, 1.0) * 6.0 - 3.0;
            // Aim at a vertex, an edge midpoint or a random point of the first triangle.
            let t0 = tris[0];
            let target = match round % 3 {
                0 => t0[round % 3],
                1 => (t0[0] + t0[1]) * 0.5,
                _ => t0[0] * 0.2 + t0[1] * 0.3 + t0[2] * 0.5,
            };
            let ray = Ray::new(o, (target - o).normalize());
            let t_max = if round % 5 == 0 { 2.0 } else { f32::INFINITY };
            let scalar = {
                let mut best = None;
                let mut t_best = t_max;
                for (i, [a, b, c]) in tris.iter().enumerate() {
                    if let Some(h) = intersect_triangle(&ray, t_best, *a, *b, *c) {
                        t_best = h.t;
                        best = Some((i, h));
                    }
                }
                best
            };
            let packed = pack.intersect(&TriangleRay::new(&ray), t_max);
            match (scalar, packed) {
                (None, None) => {}
                (Some((_, s)), Some((lane, p))) => {
                    hits += 1;
                    assert_eq!(s.t.to_bits(), p.t.to_bits(), "round {round}");
                    let [a, b, c] = tris[lane];
                    let own = intersect_triangle(&ray, f32::INFINITY, a, b, c).unwrap();
                    assert_eq!(
                        (own.t.to_bits(), own.b1.to_bits(), own.b2.to_bits()),
                        (p.t.to_bits(), p.b1.to_bits(), p.b2.to_bits()),
                        "round {round}"
                    );
                }
                other => panic!("round {round}: scalar and pack disagree: {other:?}"),
            }
            assert_eq!(pack.hits_any(&TriangleRay::new(&ray), t_max), scalar.is_some());
        }
        assert!(hits > 5_000, "only {hits} hits: the test would not see a wrong pack");
    }

    #[test]
    fn padding_lanes_repeat_the_first_triangle_and_report_its_id() {
        let tri = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let pack = TrianglePack::new(&[tri], &[42]);
        let ray = Ray::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z);
        let (lane, h) = pack.intersect(&TriangleRay::new(&ray), 10.0).unwrap();
        assert_eq!(pack.ids[lane], 42);
        assert!((h.t - 1.0).abs() < 1e-6);
        assert_eq!(pack.triangle(3), tri);
    }
}
