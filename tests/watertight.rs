//! Watertightness: rays aimed exactly at the vertices and along the shared edges of closed
//! meshes never pass through (Woop, Benthin and Wald's test with the shared-edge tie rule).

use caustic::core::math::Pcg32;
use caustic::core::stress::meshes::{cube, icosphere, torus};
use caustic::core::stress::rays::{jitter, leaks};
use glam::Vec3;
use std::path::Path;

#[test]
fn rays_at_vertices_and_shared_edges_never_leak() {
    let mut rng = Pcg32::new(99, 1);
    let check = |name: &str, c: caustic::core::stress::rays::RayCounts| {
        eprintln!("{name}: {} rays, {} leaks", c.rays, c.failures);
        assert!(
            c.rays > 100_000 && c.failures == 0,
            "{name}: {} of {} rays passed through",
            c.failures,
            c.rays
        );
    };
    check("icosphere", leaks(icosphere(3), 20, &mut rng, |_, r| jitter(r, 0.5)));
    check("cube", leaks(cube(), 2000, &mut rng, |_, r| jitter(r, 0.3)));
    // The torus (major radius 0.3, tube 0.12, axis y): start near the tube's centre line
    // beside the target.
    let tube = |t: Vec3, rng: &mut Pcg32| {
        let ring = Vec3::new(t.x, 0.0, t.z).normalize_or_zero() * 0.3;
        ring + jitter(rng, 0.05)
    };
    let assets = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    check("torus", leaks(torus(&assets).unwrap(), 8, &mut rng, tube));
}
