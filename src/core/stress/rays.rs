//! Ray checks: rays spawned from a hit point with the error-bound offset must not find the
//! surface they left (self-hits), and rays from inside a closed mesh aimed exactly at its
//! vertices and shared edges must not pass through it (leaks).

use crate::core::accel::Aggregate;
use crate::core::geometry::plane::default_tangents;
use crate::core::geometry::quadric::QuadricCoefficients;
use crate::core::geometry::{Mesh, Plane, Quadric, Shapes, Sphere};
use crate::core::math::offset::offset_ray_origin;
use crate::core::math::sampling::uniform_sphere;
use crate::core::math::{Pcg32, Ray};
use glam::{DAffine3, DVec3, Mat3, Vec3};

/// The primitive kinds the self-intersection check covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrimitiveKind {
    Sphere,
    Plane,
    Quadric,
    Triangle,
}

impl PrimitiveKind {
    pub const ALL: [PrimitiveKind; 4] = [
        PrimitiveKind::Sphere,
        PrimitiveKind::Plane,
        PrimitiveKind::Quadric,
        PrimitiveKind::Triangle,
    ];

    /// One primitive of this kind of size `size` around `centre`: a sphere, a tilted
    /// plane, a rotated ellipsoid quadric, a closed octahedron of triangles.
    pub fn shapes(self, centre: Vec3, size: f32) -> Shapes {
        match self {
            PrimitiveKind::Sphere => Shapes {
                spheres: vec![Sphere {
                    center: centre,
                    radius: size,
                    world_to_local: Mat3::IDENTITY,
                    material: 0,
                }],
                ..Default::default()
            },
            PrimitiveKind::Plane => {
                let n = Vec3::new(0.3, 1.0, -0.2).normalize();
                let (tangent_u, tangent_v) = default_tangents(n);
                Shapes {
                    planes: vec![Plane {
                        point: centre,
                        normal: n,
                        tangent_u,
                        tangent_v,
                        uv_scale: 1.0,
                        material: 0,
                    }],
                    ..Default::default()
                }
            }
            PrimitiveKind::Quadric => {
                let ellipsoid = QuadricCoefficients::unit_sphere();
                let m = DAffine3::from_scale_rotation_translation(
                    DVec3::new(1.0, 0.5, 0.7) * size as f64,
                    glam::DQuat::from_rotation_z(0.4),
                    centre.as_dvec3(),
                );
                Shapes {
                    quadrics: vec![Quadric::new(&ellipsoid, m, None, 0)],
                    ..Default::default()
                }
            }
            PrimitiveKind::Triangle => {
                let (positions, indices) = super::meshes::octahedron(centre, size);
                let mut shapes = Shapes::default();
                shapes.add_mesh(Mesh {
                    face_materials: vec![0; indices.len()],
                    positions,
                    indices,
                    ..Default::default()
                });
                shapes
            }
        }
    }
}

/// Counts of a ray check.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounts {
    /// Rays that found the surface and spawned a secondary ray (self-hits), or rays cast
    /// from inside (leaks).
    pub rays: u64,
    /// Failures: spawned rays that hit their own surface at the spawn point, or rays that
    /// passed through the closed surface.
    pub failures: u64,
}

impl RayCounts {
    pub fn add(&mut self, o: RayCounts) {
        self.rays += o.rays;
        self.failures += o.failures;
    }
}

/// Shoots `n` rays at the single shape in `shapes` from around it, spawns a ray into the
/// outgoing hemisphere of each hit and counts spawned rays that hit within 1e-3 `size` of
/// their origin (these convex or open shapes have no genuine second hit that close).
pub fn self_hits(shapes: Shapes, centre: Vec3, size: f32, n: usize, rng: &mut Pcg32) -> RayCounts {
    let agg = Aggregate::new(shapes);
    let mut counts = RayCounts::default();
    for _ in 0..n {
        let from = centre + uniform_sphere(rng.next_2d()) * (3.0 * size);
        let aim = centre + uniform_sphere(rng.next_2d()) * (0.5 * size);
        let ray = Ray::new(from, (aim - from).normalize());
        let Some(h) = agg.intersect(&ray, f32::INFINITY) else {
            continue;
        };
        counts.rays += 1;
        let normal = if h.n.dot(ray.d) < 0.0 { h.n } else { -h.n };
        let mut w = uniform_sphere(rng.next_2d());
        if w.dot(normal) < 0.0 {
            w = -w;
        }
        let o = offset_ray_origin(h.p, h.p_err, normal, w);
        if let Some(h2) = agg.intersect(&Ray::new(o, w), f32::INFINITY)
            && h2.t < 1e-3 * size
        {
            counts.failures += 1;
        }
    }
    counts
}

/// Rays from points inside a closed mesh (`inside(target, rng)` picks one from which the
/// target is seen straight through the interior) at its vertices, edge midpoints and
/// random points on its edges, `per_target` each: every one must hit the surface.
pub fn leaks(
    (v, f): (Vec<Vec3>, Vec<[u32; 3]>),
    per_target: usize,
    rng: &mut Pcg32,
    inside: impl Fn(Vec3, &mut Pcg32) -> Vec3,
) -> RayCounts {
    let mut shapes = Shapes::default();
    shapes.add_mesh(Mesh {
        positions: v.clone(),
        indices: f.clone(),
        face_materials: vec![0; f.len()],
        ..Default::default()
    });
    let agg = Aggregate::new(shapes);
    let mut targets: Vec<Vec3> = v.clone();
    for t in &f {
        for k in 0..3 {
            let (a, b) = (v[t[k] as usize], v[t[(k + 1) % 3] as usize]);
            targets.push((a + b) * 0.5);
            targets.push(a.lerp(b, rng.next_f32()));
        }
    }
    let mut counts = RayCounts::default();
    for &target in &targets {
        for _ in 0..per_target {
            let o = inside(target, rng);
            let ray = Ray::new(o, (target - o).normalize());
            counts.rays += 1;
            if agg.intersect_prim(&ray, f32::INFINITY).is_none() {
                counts.failures += 1;
            }
        }
    }
    counts
}

/// A random point within distance `r` of the origin.
pub fn jitter(rng: &mut Pcg32, r: f32) -> Vec3 {
    uniform_sphere(rng.next_2d()) * (r * rng.next_f32())
}
