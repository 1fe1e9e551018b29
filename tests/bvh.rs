//! The BVH finds exactly what brute force finds, on random rays against real meshes.

use caustic::core::accel::Aggregate;
use caustic::core::geometry::{Mesh, Shapes};
use caustic::core::math::sampling::uniform_sphere;
use caustic::core::math::{Pcg32, Ray};
use glam::Vec3;
use std::path::Path;

fn load_mesh(file: &str) -> Mesh {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets").join(file);
    let (models, _) = tobj::load_obj(&path, &tobj::GPU_LOAD_OPTIONS).unwrap();
    let mut mesh = Mesh::default();
    for m in models {
        let base = mesh.positions.len() as u32;
        mesh.positions.extend(m.mesh.positions.chunks(3).map(|p| Vec3::new(p[0], p[1], p[2])));
        mesh.indices
            .extend(m.mesh.indices.chunks(3).map(|t| [t[0] + base, t[1] + base, t[2] + base]));
    }
    mesh.face_materials = vec![0; mesh.indices.len()];
    mesh
}

#[test]
fn bvh_agrees_with_brute_force_on_the_bunny() {
    let mesh = load_mesh("bunny.obj");
    let mut shapes = Shapes::default();
    shapes.add_mesh(mesh);
    let agg = Aggregate::new(shapes);
    let b = agg.bounds();
    let (c, r) = (b.centroid(), b.extent().length());
    let mut rng = Pcg32::new(2, 5);
    let mut hits = 0;
    for _ in 0..20_000 {
        // From outside towards a random point in the box, and from inside the box outwards.
        let o = if rng.next_f32() < 0.5 {
            c + uniform_sphere(rng.next_2d()) * r
        } else {
            b.min + (b.max - b.min) * Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32())
        };
        let target =
            b.min + (b.max - b.min) * Vec3::new(rng.next_f32(), rng.next_f32(), rng.next_f32());
        let ray = Ray::new(o, (target - o).normalize());
        let fast = agg.intersect_prim(&ray, f32::INFINITY);
        let slow = agg.intersect_brute_force(&ray, f32::INFINITY);
        match (fast, slow) {
            (None, None) => {}
            (Some((pf, hf)), Some((ps, hs))) => {
                hits += 1;
                // The same distance (two primitives may meet there: either is right).
                assert_eq!(hf.t, hs.t, "different hits: {pf:?} vs {ps:?}");
                assert!(agg.occluded(&ray, hf.t * 1.0001));
                assert!(!agg.occluded(&ray, hf.t * 0.9999));
            }
            (f, s) => panic!("BVH {f:?} vs brute force {s:?}"),
        }
    }
    assert!(hits > 5000, "{hits} hits");
}
