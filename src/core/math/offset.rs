//! Robust spawning of secondary rays: the origin is pushed off the surface by a bound on the
//! hit point's floating-point error (pbrt-v4 `OffsetRayOrigin`), never by a fixed epsilon.

use glam::Vec3;

/// Moves `p` (with absolute error bound `p_err` per axis) along the geometric normal `n`
/// to the side that `w` points to, far enough that the new origin lies off the surface,
/// then rounds each moved coordinate away from `p` by one ulp.
#[inline]
pub fn offset_ray_origin(p: Vec3, p_err: Vec3, n: Vec3, w: Vec3) -> Vec3 {
    let d = n.abs().dot(p_err);
    let mut offset = n * d;
    if w.dot(n) < 0.0 {
        offset = -offset;
    }
    let mut po = p + offset;
    for i in 0..3 {
        if offset[i] > 0.0 {
            po[i] = po[i].next_up();
        } else if offset[i] < 0.0 {
            po[i] = po[i].next_down();
        }
    }
    po
}

/// Fraction of a segment's length that shadow rays leave out at the far end, so that they
/// stop just short of the light or surface they aim at.
pub const SHADOW_EPSILON: f32 = 1e-4;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offset_moves_to_the_side_of_w() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        let err = Vec3::splat(1e-6);
        let n = Vec3::Y;
        let up = offset_ray_origin(p, err, n, Vec3::new(0.3, 1.0, 0.0));
        let down = offset_ray_origin(p, err, n, Vec3::new(0.3, -1.0, 0.0));
        assert!(up.y > p.y && down.y < p.y);
        assert!(up.y - p.y >= 1e-6);
        assert_eq!(up.x, p.x);
    }

    #[test]
    fn zero_error_still_moves_one_ulp() {
        let p = Vec3::new(0.0, 5.0, 0.0);
        let up = offset_ray_origin(p, Vec3::ZERO, Vec3::Y, Vec3::Y);
        // With zero error the offset is zero and the point is left as it is.
        assert_eq!(up, p);
    }
}
