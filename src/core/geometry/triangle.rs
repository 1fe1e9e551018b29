//! The watertight ray-triangle test of Woop, Benthin and Wald (2013), as in pbrt-v4: no ray
//! slips between two triangles that share an edge, with a tie rule so that a ray through a
//! shared edge is owned by exactly one of them, and a conservative bound on t.

use super::PrimHit;
use crate::core::math::{Ray, gamma};
use glam::{DVec3, Vec3};

/// `a*b - c*d` with the rounding error of the products compensated (Kahan's FMA trick).
#[inline]
fn difference_of_products(a: f32, b: f32, c: f32, d: f32) -> f32 {
    let cd = c * d;
    let dop = a.mul_add(b, -cd);
    let err = (-c).mul_add(d, cd);
    dop + err
}

#[inline]
fn permute(v: Vec3, kx: usize, ky: usize, kz: usize) -> Vec3 {
    Vec3::new(v[kx], v[ky], v[kz])
}

/// Whether an edge function that is exactly zero counts as inside: an edge shared by two
/// consistently wound triangles runs in opposite directions in each, so exactly one of them
/// owns it (the top-left rule of rasterisers, applied in the sheared ray space).
#[inline]
fn owns_edge(from: Vec3, to: Vec3, det: f32) -> bool {
    let s = det.signum();
    let ex = (to.x - from.x) * s;
    let ey = (to.y - from.y) * s;
    ey > 0.0 || (ey == 0.0 && ex < 0.0)
}

/// The axis permutation of the watertight test: z the direction's largest component, x and
/// y the next two in cyclic order (so the permutation keeps the handedness).
#[inline]
pub fn ray_space_axes(d: Vec3) -> [usize; 3] {
    let d_abs = d.abs();
    let kz = if d_abs.x > d_abs.y {
        if d_abs.x > d_abs.z { 0 } else { 2 }
    } else if d_abs.y > d_abs.z {
        1
    } else {
        2
    };
    let kx = if kz == 2 { 0 } else { kz + 1 };
    let ky = if kx == 2 { 0 } else { kx + 1 };
    [kx, ky, kz]
}

/// Intersects `ray` with triangle (p0, p1, p2) in `(0, t_max)`. On a hit, `b1` and `b2` are
/// the barycentric weights of p1 and p2.
#[inline]
pub fn intersect_triangle(ray: &Ray, t_max: f32, p0: Vec3, p1: Vec3, p2: Vec3) -> Option<PrimHit> {
    let [kx, ky, kz] = ray_space_axes(ray.d);
    let d = permute(ray.d, kx, ky, kz);
    let mut p0t = permute(p0 - ray.o, kx, ky, kz);
    let mut p1t = permute(p1 - ray.o, kx, ky, kz);
    let mut p2t = permute(p2 - ray.o, kx, ky, kz);
    let sx = -d.x / d.z;
    let sy = -d.y / d.z;
    let sz = 1.0 / d.z;
    p0t.x += sx * p0t.z;
    p0t.y += sy * p0t.z;
    p1t.x += sx * p1t.z;
    p1t.y += sy * p1t.z;
    p2t.x += sx * p2t.z;
    p2t.y += sy * p2t.z;

    let mut e0 = difference_of_products(p1t.x, p2t.y, p1t.y, p2t.x);
    let mut e1 = difference_of_products(p2t.x, p0t.y, p2t.y, p0t.x);
    let mut e2 = difference_of_products(p0t.x, p1t.y, p0t.y, p1t.x);
    if e0 == 0.0 || e1 == 0.0 || e2 == 0.0 {
        let (a, b, c) = (p0t.as_dvec3(), p1t.as_dvec3(), p2t.as_dvec3());
        let edge = |u: DVec3, v: DVec3| (u.x * v.y - u.y * v.x) as f32;
        e0 = edge(b, c);
        e1 = edge(c, a);
        e2 = edge(a, b);
    }
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 {
        return None;
    }
    if (e0 == 0.0 && !owns_edge(p1t, p2t, det))
        || (e1 == 0.0 && !owns_edge(p2t, p0t, det))
        || (e2 == 0.0 && !owns_edge(p0t, p1t, det))
    {
        return None;
    }

    p0t.z *= sz;
    p1t.z *= sz;
    p2t.z *= sz;
    let t_scaled = e0 * p0t.z + e1 * p1t.z + e2 * p2t.z;
    if det < 0.0 && (t_scaled >= 0.0 || t_scaled < t_max * det) {
        return None;
    }
    if det > 0.0 && (t_scaled <= 0.0 || t_scaled > t_max * det) {
        return None;
    }
    let inv_det = 1.0 / det;
    let t = t_scaled * inv_det;

    // Reject t that is not provably positive given the rounding error of the computation.
    let max_zt = p0t.z.abs().max(p1t.z.abs()).max(p2t.z.abs());
    let delta_z = gamma(3) * max_zt;
    let max_xt = p0t.x.abs().max(p1t.x.abs()).max(p2t.x.abs());
    let max_yt = p0t.y.abs().max(p1t.y.abs()).max(p2t.y.abs());
    let delta_x = gamma(5) * (max_xt + max_zt);
    let delta_y = gamma(5) * (max_yt + max_zt);
    let delta_e = 2.0 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    let max_e = e0.abs().max(e1.abs()).max(e2.abs());
    let delta_t =
        3.0 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * inv_det.abs();
    if t <= delta_t {
        return None;
    }
    Some(PrimHit { t, b1: e1 * inv_det, b2: e2 * inv_det })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_inside_and_misses_outside() {
        let (a, b, c) =
            (Vec3::new(0.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
        let h = intersect_triangle(&Ray::new(Vec3::new(0.25, 0.25, 2.0), -Vec3::Z), 10.0, a, b, c)
            .unwrap();
        assert!((h.t - 2.0).abs() < 1e-6);
        assert!((h.b1 - 0.25).abs() < 1e-6 && (h.b2 - 0.25).abs() < 1e-6);
        // Both facing directions hit (the test is two-sided).
        assert!(
            intersect_triangle(&Ray::new(Vec3::new(0.25, 0.25, -2.0), Vec3::Z), 10.0, a, b, c)
                .is_some()
        );
        assert!(
            intersect_triangle(&Ray::new(Vec3::new(0.75, 0.75, 2.0), -Vec3::Z), 10.0, a, b, c)
                .is_none()
        );
        assert!(
            intersect_triangle(&Ray::new(Vec3::new(0.25, 0.25, 2.0), -Vec3::Z), 1.0, a, b, c)
                .is_none()
        );
        assert!(
            intersect_triangle(&Ray::new(Vec3::new(0.25, 0.25, 2.0), Vec3::Z), 10.0, a, b, c)
                .is_none()
        );
    }

    #[test]
    fn ray_through_shared_edge_hits_exactly_one_triangle() {
        // Quad split along the diagonal from (0,0) to (1,1), consistently wound.
        let v = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
        ];
        let t1 = (v[0], v[1], v[2]);
        let t2 = (v[0], v[2], v[3]);
        for k in 1..100 {
            let s = k as f32 / 100.0;
            for dir in [-Vec3::Z, Vec3::new(0.1, 0.2, -1.0).normalize(), Vec3::Z] {
                let o = Vec3::new(s, s, 0.0) - dir * 3.0;
                let r = Ray::new(o, dir);
                let h1 = intersect_triangle(&r, 10.0, t1.0, t1.1, t1.2).is_some();
                let h2 = intersect_triangle(&r, 10.0, t2.0, t2.1, t2.2).is_some();
                assert!(h1 ^ h2, "s = {s}, dir = {dir:?}: hits {h1} {h2}");
            }
        }
    }

    #[test]
    fn degenerate_triangle_is_never_hit() {
        let a = Vec3::ZERO;
        let b = Vec3::X;
        assert!(
            intersect_triangle(&Ray::new(Vec3::new(0.5, 0.0, 1.0), -Vec3::Z), 10.0, a, b, b * 2.0)
                .is_none()
        );
    }
}
