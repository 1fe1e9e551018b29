//! Axis-aligned bounding boxes and the robust slab test.

use glam::Vec3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    pub min: Vec3,
    pub max: Vec3,
}

impl Default for Aabb {
    fn default() -> Self {
        Aabb::EMPTY
    }
}

impl Aabb {
    pub const EMPTY: Aabb =
        Aabb { min: Vec3::splat(f32::INFINITY), max: Vec3::splat(f32::NEG_INFINITY) };

    pub fn from_points(points: &[Vec3]) -> Aabb {
        points.iter().fold(Aabb::EMPTY, |b, &p| b.grow(p))
    }

    #[inline]
    pub fn grow(self, p: Vec3) -> Aabb {
        Aabb { min: self.min.min(p), max: self.max.max(p) }
    }

    #[inline]
    pub fn union(self, o: Aabb) -> Aabb {
        Aabb { min: self.min.min(o.min), max: self.max.max(o.max) }
    }

    pub fn is_empty(&self) -> bool {
        self.min.x > self.max.x || self.min.y > self.max.y || self.min.z > self.max.z
    }

    #[inline]
    pub fn centroid(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    #[inline]
    pub fn extent(&self) -> Vec3 {
        (self.max - self.min).max(Vec3::ZERO)
    }

    /// Surface area (0 for an empty box).
    #[inline]
    pub fn area(&self) -> f32 {
        if self.is_empty() {
            return 0.0;
        }
        let e = self.extent();
        2.0 * (e.x * e.y + e.y * e.z + e.z * e.x)
    }

    /// Slab test against a ray given by origin and reciprocal direction; returns the entry
    /// distance if the box overlaps `[0, t_max]`. The exit distance is widened by
    /// `1 + 2 gamma(3)` so rounding never culls a box the ray touches (pbrt-v4). The near
    /// plane of each slab is chosen by the sign of 1/d (so d = -0 works), and a distance
    /// that is NaN (0 * inf: the ray lies in that face plane) is skipped, not culled: the
    /// scalar twin of the wide BVH's test, and the reference its tests compare with.
    #[inline]
    pub fn hit(&self, o: Vec3, inv_d: Vec3, t_max: f32) -> Option<f32> {
        let mut t_near = 0.0f32;
        let mut t_far = t_max;
        for a in 0..3 {
            let (near, far) = if inv_d[a].is_sign_negative() {
                (self.max[a], self.min[a])
            } else {
                (self.min[a], self.max[a])
            };
            // f32::max and min return the other operand when one is NaN.
            t_near = ((near - o[a]) * inv_d[a]).max(t_near);
            t_far = ((far - o[a]) * inv_d[a]).min(t_far);
        }
        let t_far = t_far * ROBUST_FAR;
        if t_near <= t_far { Some(t_near) } else { None }
    }
}

const ROBUST_FAR: f32 = 1.0 + 2.0 * (3.0 * f32::EPSILON * 0.5) / (1.0 - 3.0 * f32::EPSILON * 0.5);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slab_test_hits_and_misses() {
        let b = Aabb { min: Vec3::splat(-1.0), max: Vec3::splat(1.0) };
        let inv = |d: Vec3| Vec3::ONE / d;
        assert_eq!(b.hit(Vec3::new(0.0, 0.0, -5.0), inv(Vec3::Z), 100.0), Some(4.0));
        assert_eq!(b.hit(Vec3::new(0.0, 0.0, -5.0), inv(-Vec3::Z), 100.0), None);
        assert_eq!(b.hit(Vec3::new(0.0, 0.0, -5.0), inv(Vec3::Z), 3.0), None);
        // Axis-parallel ray exactly on a face plane: the NaN from 0 * inf must not cull it.
        assert!(b.hit(Vec3::new(1.0, 0.0, -5.0), inv(Vec3::Z), 100.0).is_some());
        assert_eq!(b.hit(Vec3::ZERO, inv(Vec3::X), 100.0), Some(0.0));
        // ... and in the min face plane too (the old test kept only the max face), and
        // with -0 direction components.
        for o in [Vec3::new(-1.0, 0.0, -5.0), Vec3::new(0.0, -1.0, -5.0)] {
            for d in [Vec3::Z, Vec3::new(-0.0, -0.0, 1.0)] {
                assert_eq!(b.hit(o, inv(d), 100.0), Some(4.0), "o {o:?} d {d:?}");
            }
        }
    }
}
