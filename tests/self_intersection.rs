//! Rays spawned from a hit point with the error-bound offset never find the surface they
//! left: for spheres, planes, quadrics and triangles, from many camera rays, at several
//! scales and distances from the origin.

use caustic::core::accel::Aggregate;
use caustic::core::geometry::plane::default_tangents;
use caustic::core::geometry::quadric::QuadricCoefficients;
use caustic::core::geometry::{Mesh, Plane, Quadric, Shapes, Sphere};
use caustic::core::math::offset::offset_ray_origin;
use caustic::core::math::sampling::uniform_sphere;
use caustic::core::math::{Pcg32, Ray};
use glam::{DAffine3, DVec3, Mat3, Vec3};

/// Shoots rays at the single shape in `shapes` from around it, spawns a ray into the
/// outgoing hemisphere of each hit, and counts spawned rays that hit within `near` of
/// their origin (a self-intersection: a genuine second hit of these convex or open shapes
/// cannot be that close).
fn self_hits(shapes: Shapes, centre: Vec3, size: f32) -> (usize, usize) {
    let agg = Aggregate::new(shapes);
    let mut rng = Pcg32::new(7, 11);
    let (mut hits, mut bad) = (0, 0);
    for _ in 0..20_000 {
        let from = centre + uniform_sphere(rng.next_2d()) * (3.0 * size);
        let aim = centre + uniform_sphere(rng.next_2d()) * (0.5 * size);
        let ray = Ray::new(from, (aim - from).normalize());
        let Some(h) = agg.intersect(&ray, f32::INFINITY) else {
            continue;
        };
        hits += 1;
        let n = if h.n.dot(ray.d) < 0.0 { h.n } else { -h.n };
        // A random direction on the side the ray came from.
        let mut w = uniform_sphere(rng.next_2d());
        if w.dot(n) < 0.0 {
            w = -w;
        }
        let o = offset_ray_origin(h.p, h.p_err, n, w);
        if let Some(h2) = agg.intersect(&Ray::new(o, w), f32::INFINITY)
            && h2.t < 1e-3 * size
        {
            bad += 1;
        }
    }
    (hits, bad)
}

fn cases() -> Vec<(f32, Vec3)> {
    let mut v = Vec::new();
    for scale in [1e-3f32, 1.0, 1e3] {
        for dist in [0.0f32, 1e2, 1e4] {
            v.push((scale, Vec3::new(dist, -0.5 * dist, 0.3 * dist)));
        }
    }
    v
}

#[test]
fn spheres_never_hit_themselves() {
    for (s, c) in cases() {
        let shapes = Shapes {
            spheres: vec![Sphere {
                center: c,
                radius: s,
                world_to_local: Mat3::IDENTITY,
                material: 0,
            }],
            ..Default::default()
        };
        let (hits, bad) = self_hits(shapes, c, s);
        assert!(hits > 1000);
        assert_eq!(bad, 0, "scale {s}, centre {c}");
    }
}

#[test]
fn planes_never_hit_themselves() {
    for (s, c) in cases() {
        let n = Vec3::new(0.3, 1.0, -0.2).normalize();
        let (tangent_u, tangent_v) = default_tangents(n);
        let shapes = Shapes {
            planes: vec![Plane {
                point: c,
                normal: n,
                tangent_u,
                tangent_v,
                uv_scale: 1.0,
                material: 0,
            }],
            ..Default::default()
        };
        let (hits, bad) = self_hits(shapes, c, s);
        assert!(hits > 1000);
        assert_eq!(bad, 0, "scale {s}, centre {c}");
    }
}

#[test]
fn quadrics_never_hit_themselves() {
    let ellipsoid = QuadricCoefficients {
        a: 1.0,
        e: 1.0,
        h: 1.0,
        j: -1.0,
        ..Default::default()
    };
    for (s, c) in cases() {
        let m = DAffine3::from_scale_rotation_translation(
            DVec3::new(1.0, 0.5, 0.7) * s as f64,
            glam::DQuat::from_rotation_z(0.4),
            c.as_dvec3(),
        );
        let shapes = Shapes {
            quadrics: vec![Quadric::new(&ellipsoid, m, None, 0)],
            ..Default::default()
        };
        let (hits, bad) = self_hits(shapes, c, s);
        assert!(hits > 1000);
        assert_eq!(bad, 0, "scale {s}, centre {c}");
    }
}

#[test]
fn triangles_never_hit_themselves() {
    for (s, c) in cases() {
        // An octahedron: closed and convex.
        let p = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z].map(|v| c + v * s);
        let faces = [
            [0, 2, 4],
            [2, 1, 4],
            [1, 3, 4],
            [3, 0, 4],
            [2, 0, 5],
            [1, 2, 5],
            [3, 1, 5],
            [0, 3, 5],
        ];
        let mut shapes = Shapes::default();
        shapes.add_mesh(Mesh {
            positions: p.to_vec(),
            indices: faces.to_vec(),
            face_materials: vec![0; 8],
            ..Default::default()
        });
        let (hits, bad) = self_hits(shapes, c, s);
        assert!(hits > 1000);
        assert_eq!(bad, 0, "scale {s}, centre {c}");
    }
}
