//! Watertightness: rays aimed exactly at the vertices and along the shared edges of closed
//! meshes never pass through (Woop, Benthin and Wald's test with the shared-edge tie rule).

mod common;

use caustic::core::accel::Aggregate;
use caustic::core::geometry::{Mesh, Shapes};
use caustic::core::math::sampling::uniform_sphere;
use caustic::core::math::{Pcg32, Ray};
use common::icosphere;
use glam::Vec3;
use std::path::Path;

fn cube() -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let v: Vec<Vec3> = (0..8)
        .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32) - 0.5)
        .collect();
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let f = quads
        .iter()
        .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
        .collect();
    (v, f)
}

fn torus() -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/torus.obj");
    let (models, _) = tobj::load_obj(&path, &tobj::GPU_LOAD_OPTIONS).unwrap();
    let m = &models[0].mesh;
    let v = m
        .positions
        .chunks(3)
        .map(|p| Vec3::new(p[0], p[1], p[2]))
        .collect();
    let f = m.indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
    (v, f)
}

/// Rays from random points inside the solid (`inside(target, rng)` picks one from which the
/// target on the surface is seen straight through the interior) at vertices, edge midpoints
/// and random points on edges: each must leave through the surface. Returns (rays, leaks).
fn leaks(
    name: &str,
    (v, f): (Vec<Vec3>, Vec<[u32; 3]>),
    rays_per_target: usize,
    inside: impl Fn(Vec3, &mut Pcg32) -> Vec3,
) -> (usize, usize) {
    let mut shapes = Shapes::default();
    shapes.add_mesh(Mesh {
        positions: v.clone(),
        indices: f.clone(),
        face_materials: vec![0; f.len()],
        ..Default::default()
    });
    let agg = Aggregate::new(shapes);
    let mut targets: Vec<Vec3> = v.clone();
    let mut rng = Pcg32::new(99, 1);
    for t in &f {
        for k in 0..3 {
            let (a, bb) = (v[t[k] as usize], v[t[(k + 1) % 3] as usize]);
            targets.push((a + bb) * 0.5);
            targets.push(a.lerp(bb, rng.next_f32()));
        }
    }
    let (mut n, mut bad) = (0, 0);
    for &target in &targets {
        for _ in 0..rays_per_target {
            let o = inside(target, &mut rng);
            let ray = Ray::new(o, (target - o).normalize());
            n += 1;
            if agg.intersect_prim(&ray, f32::INFINITY).is_none() {
                bad += 1;
            }
        }
    }
    eprintln!("{name}: {n} rays, {bad} leaks");
    (n, bad)
}

fn jitter(rng: &mut Pcg32, r: f32) -> Vec3 {
    uniform_sphere(rng.next_2d()) * (r * rng.next_f32())
}

#[test]
fn rays_at_vertices_and_shared_edges_never_leak() {
    let (n, bad) = leaks("icosphere", icosphere(3), 20, |_, rng| jitter(rng, 0.5));
    assert!(
        n > 100_000 && bad == 0,
        "icosphere: {bad} of {n} rays passed through"
    );
    let (n, bad) = leaks("cube", cube(), 2000, |_, rng| jitter(rng, 0.3));
    assert!(
        n > 100_000 && bad == 0,
        "cube: {bad} of {n} rays passed through"
    );
    // The torus (major radius 0.3, tube 0.12, axis y): start near the tube's centre line
    // beside the target.
    let tube = |t: Vec3, rng: &mut Pcg32| {
        let ring = Vec3::new(t.x, 0.0, t.z).normalize_or_zero() * 0.3;
        ring + jitter(rng, 0.05)
    };
    let (n, bad) = leaks("torus", torus(), 8, tube);
    assert!(
        n > 100_000 && bad == 0,
        "torus: {bad} of {n} rays passed through"
    );
}
