//! General quadrics `Ax^2 + 2Bxy + 2Cxz + 2Dx + Ey^2 + 2Fyz + 2Gy + Hz^2 + 2Iz + J = 0`,
//! transformed by their matrix M (world `Q_world = M^-T Q M^-1`), optionally clipped to a
//! box in object space. Intersection runs in f64 in object space (the ray taken through
//! M^-1, so a large translation cancels once, exactly, instead of inside every term of a
//! world-space quadric) with the cancellation-free quadratic formula.

use super::{Aabb, PrimHit, PrimRef, SurfaceHit, spherical_uv::spherical_uv_if};
use crate::core::math::{Ray, gamma};
use glam::{DAffine3, DMat4, DVec3, DVec4, Vec3};

/// The ten coefficients A..J of a quadric, in the order of the scene format.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct QuadricCoefficients {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    pub d: f64,
    pub e: f64,
    pub f: f64,
    pub g: f64,
    pub h: f64,
    pub i: f64,
    pub j: f64,
}

impl QuadricCoefficients {
    /// The symmetric 4x4 matrix Q with `x^T Q x = 0` for homogeneous points x = (p, 1).
    pub fn matrix(&self) -> DMat4 {
        DMat4::from_cols(
            DVec4::new(self.a, self.b, self.c, self.d),
            DVec4::new(self.b, self.e, self.f, self.g),
            DVec4::new(self.c, self.f, self.h, self.i),
            DVec4::new(self.d, self.g, self.i, self.j),
        )
    }

    /// x^2 + y^2 + z^2 - 1 = 0: the unit sphere (an ellipsoid once transformed).
    pub fn unit_sphere() -> QuadricCoefficients {
        QuadricCoefficients { a: 1.0, e: 1.0, h: 1.0, j: -1.0, ..Default::default() }
    }

    /// The same quadric with every coefficient divided by the largest magnitude.
    pub fn normalised(&self) -> QuadricCoefficients {
        let largest = self.as_array().iter().fold(0.0f64, |m, x| m.max(x.abs()));
        if !(largest > 0.0 && largest.is_finite()) {
            return *self;
        }
        QuadricCoefficients::from_array(self.as_array().map(|x| x / largest))
    }

    /// The coefficients from A..J in the order of the scene format (`as_array`'s inverse).
    pub fn from_array([a, b, c, d, e, f, g, h, i, j]: [f64; 10]) -> QuadricCoefficients {
        QuadricCoefficients { a, b, c, d, e, f, g, h, i, j }
    }

    pub fn is_zero(&self) -> bool {
        self.as_array().iter().all(|&x| x == 0.0)
    }

    pub fn as_array(&self) -> [f64; 10] {
        [self.a, self.b, self.c, self.d, self.e, self.f, self.g, self.h, self.i, self.j]
    }
}

#[derive(Clone, Debug)]
pub struct Quadric {
    /// Object-space matrix Q, scaled so its largest coefficient is 1.
    pub q: DMat4,
    /// Q with every entry made positive: the magnitudes rounding errors are relative to.
    q_abs: DMat4,
    pub world_to_object: DAffine3,
    /// Object-space clip box (min, max).
    pub clip: Option<(DVec3, DVec3)>,
    pub material: u32,
}

/// A quadratic coefficient no larger than this many f64 epsilons of the magnitude of its
/// terms is rounding noise around zero: the equation is then solved as linear (a ray along
/// a cone's generator or a cylinder's axis). A small but genuine coefficient (a ray tilted
/// by 1e-6 from the axis) keeps the quadratic, whose formula loses nothing for it.
const LINEAR_CASE: f64 = 16.0 * f64::EPSILON;

impl Quadric {
    pub fn new(
        coefficients: &QuadricCoefficients,
        object_to_world: DAffine3,
        clip: Option<(DVec3, DVec3)>,
        material: u32,
    ) -> Quadric {
        Quadric {
            // Scaled so the largest coefficient is one (the surface does not change): huge
            // or tiny coefficients then neither overflow nor underflow in the discriminant.
            q: coefficients.normalised().matrix(),
            q_abs: coefficients.normalised().matrix().abs(),
            world_to_object: object_to_world.inverse(),
            clip,
            material,
        }
    }

    /// World bounds when clipped; unclipped quadrics are treated as unbounded.
    pub fn bounds(&self) -> Option<Aabb> {
        let (lo, hi) = self.clip?;
        let to_world = self.world_to_object.inverse();
        let mut b = Aabb::EMPTY;
        for k in 0..8 {
            let corner = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            b = b.grow(to_world.transform_point3(corner).as_vec3());
        }
        // Pad by the f64 -> f32 rounding of the corners.
        let pad = (b.min.abs().max(b.max.abs())) * gamma(2);
        Some(Aabb { min: b.min - pad, max: b.max + pad })
    }

    /// The value of the implicit function at a world point (positive outside), on the
    /// scale of the normalised coefficients.
    pub fn value(&self, p: DVec3) -> f64 {
        let ph = self.world_to_object.transform_point3(p).extend(1.0);
        ph.dot(self.q * ph)
    }

    fn inside_clip(&self, p_world: DVec3) -> bool {
        match self.clip {
            None => true,
            Some((lo, hi)) => {
                let p = self.world_to_object.transform_point3(p_world);
                p.cmpge(lo).all() && p.cmple(hi).all()
            }
        }
    }

    /// The real roots of the ray's quadratic in increasing order (none, one or two).
    /// `o`, `d` are in world space; t is the same parameter in both spaces.
    pub fn roots(&self, o: DVec3, d: DVec3) -> ([f64; 2], usize) {
        let d_obj = self.world_to_object.transform_vector3(d);
        let oh = self.world_to_object.transform_point3(o).extend(1.0);
        let dh = d_obj.extend(0.0);
        let qo = self.q * oh;
        let qd = self.q * dh;
        let a = dh.dot(qd);
        let b = 2.0 * dh.dot(qo);
        let c = oh.dot(qo);
        let dh_abs = dh.abs();
        if a.abs() <= LINEAR_CASE * dh_abs.dot(self.q_abs * dh_abs) {
            if b == 0.0 {
                return ([0.0; 2], 0);
            }
            return ([-c / b, 0.0], 1);
        }
        let disc = b * b - 4.0 * a * c;
        if disc < 0.0 {
            return ([0.0; 2], 0);
        }
        let q = -0.5 * (b + b.signum() * disc.sqrt());
        if q == 0.0 {
            // b = 0 and c = 0: a double root at t = 0.
            return ([0.0, 0.0], 2);
        }
        let (t0, t1) = (q / a, c / q);
        if t0 <= t1 { ([t0, t1], 2) } else { ([t1, t0], 2) }
    }

    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<PrimHit> {
        let o = ray.o.as_dvec3();
        let d = ray.d.as_dvec3();
        let (roots, n) = self.roots(o, d);
        for &t in &roots[..n] {
            if t > 0.0 && t < t_max as f64 && self.inside_clip(o + d * t) {
                let t32 = t as f32;
                if t32 > 0.0 {
                    // Keep the f64 root exactly: the f32 rounding of t alone would move the
                    // hit point along the ray by more than its error bound.
                    let t_low = (t - t32 as f64) as f32;
                    return Some(PrimHit { t: t32, b1: t_low, b2: 0.0 });
                }
            }
        }
        None
    }

    /// Unit gradient of the implicit function at a world point: M^-T applied to the
    /// object-space gradient.
    pub fn normal_at(&self, p: DVec3) -> DVec3 {
        let y = self.world_to_object.transform_point3(p).extend(1.0);
        let g = (self.q * y).truncate();
        (self.world_to_object.matrix3.transpose() * g).normalize_or_zero()
    }

    /// The surface at a hit; texture coordinates only `with_uv` (else zero).
    pub fn surface(&self, ray: &Ray, hit: &PrimHit, prim: PrimRef, with_uv: bool) -> SurfaceHit {
        let t = hit.t as f64 + hit.b1 as f64;
        let p64 = ray.o.as_dvec3() + ray.d.as_dvec3() * t;
        let n = self.normal_at(p64).as_vec3();
        let n = if n == Vec3::ZERO { -ray.d } else { n };
        let p = p64.as_vec3();
        SurfaceHit {
            t: hit.t,
            p,
            p_err: gamma(3) * p.abs(),
            n,
            ns: n,
            uv: spherical_uv_if(with_uv, || self.world_to_object.transform_point3(p64).as_vec3()),
            material: self.material,
            prim,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DQuat;

    /// The cylinder x^2 + z^2 = r2 about the y axis.
    fn y_cylinder(r2: f64) -> QuadricCoefficients {
        QuadricCoefficients { a: 1.0, h: 1.0, j: -r2, ..Default::default() }
    }

    /// The unit sphere stretched twice as long in x: x^2/4 + y^2 + z^2 = 1.
    fn ellipsoid() -> Quadric {
        Quadric::new(
            &QuadricCoefficients::unit_sphere(),
            DAffine3::from_scale(DVec3::new(2.0, 1.0, 1.0)),
            None,
            0,
        )
    }

    #[test]
    fn scaled_unit_sphere_is_the_ellipsoid() {
        let q = ellipsoid();
        // x^2/4 + y^2 + z^2 = 1: points on it evaluate to zero.
        for &(x, y, z) in
            &[(2.0, 0.0, 0.0), (0.0, 1.0, 0.0), (1.0, 0.0, 0.75f64.sqrt()), (-1.2, 0.6, 0.4)]
        {
            let expected = x * x / 4.0 + y * y + z * z - 1.0;
            assert!((q.value(DVec3::new(x, y, z)) - expected).abs() < 1e-12);
        }
        let h = q.intersect(&Ray::new(Vec3::new(-5.0, 0.0, 0.0), Vec3::X), 100.0).unwrap();
        assert!((h.t - 3.0).abs() < 1e-5);
    }

    #[test]
    fn normal_is_normalised_gradient() {
        let q = ellipsoid();
        let p = DVec3::new(1.0, 0.5, 0.5f64.sqrt());
        // gradient of x^2/4 + y^2 + z^2 - 1 is (x/2, 2y, 2z)
        let g = DVec3::new(p.x / 2.0, 2.0 * p.y, 2.0 * p.z).normalize();
        assert!((q.normal_at(p) - g).length() < 1e-12);
    }

    #[test]
    fn clip_box_removes_the_cut_part() {
        // Cylinder x^2 + z^2 = 1 clipped to 0 <= y <= 1.
        let cyl = y_cylinder(1.0);
        let clip = Some((DVec3::new(-1.0, 0.0, -1.0), DVec3::new(1.0, 1.0, 1.0)));
        let q = Quadric::new(&cyl, DAffine3::IDENTITY, clip, 0);
        assert!(q.intersect(&Ray::new(Vec3::new(-5.0, 0.5, 0.0), Vec3::X), 100.0).is_some());
        assert!(q.intersect(&Ray::new(Vec3::new(-5.0, 1.5, 0.0), Vec3::X), 100.0).is_none());
        assert!(q.intersect(&Ray::new(Vec3::new(-5.0, -0.5, 0.0), Vec3::X), 100.0).is_none());
        // A ray down into the open tube from above hits the inside wall below y = 1 only if
        // it is slanted; straight down the axis it escapes through both open ends.
        assert!(q.intersect(&Ray::new(Vec3::new(0.0, 3.0, 0.0), -Vec3::Y), 100.0).is_none());
        let slant = Vec3::new(1.0, -1.0, 0.0).normalize();
        let h = q.intersect(&Ray::new(Vec3::new(0.0, 1.5, 0.0), slant), 100.0).unwrap();
        let p = Ray::new(Vec3::new(0.0, 1.5, 0.0), slant).at(h.t);
        assert!((p.x - 1.0).abs() < 1e-5 && p.y < 1.0 && p.y > 0.0);
    }

    #[test]
    fn rotated_and_translated_cylinder() {
        // A y-axis cylinder rotated 90 degrees about z becomes an x-axis cylinder.
        let cyl = y_cylinder(0.25);
        let m = DAffine3::from_rotation_translation(
            DQuat::from_rotation_z(std::f64::consts::FRAC_PI_2),
            DVec3::new(0.0, 2.0, 0.0),
        );
        let q = Quadric::new(&cyl, m, None, 0);
        let h = q.intersect(&Ray::new(Vec3::new(3.0, 5.0, 0.0), -Vec3::Y), 100.0).unwrap();
        assert!((h.t - 2.5).abs() < 1e-5, "{}", h.t);
    }

    #[test]
    fn linear_case_when_ray_runs_along_a_cone_generator_direction() {
        // A paraboloid y = x^2 + z^2 (x^2 + z^2 - y = 0, G = -0.5): a vertical ray meets it
        // once, with a = 0.
        let para = QuadricCoefficients { a: 1.0, h: 1.0, g: -0.5, ..Default::default() };
        let q = Quadric::new(&para, DAffine3::IDENTITY, None, 0);
        let h = q.intersect(&Ray::new(Vec3::new(1.0, 10.0, 1.0), -Vec3::Y), 100.0).unwrap();
        assert!((h.t - 8.0).abs() < 1e-5, "{}", h.t);
    }
}
