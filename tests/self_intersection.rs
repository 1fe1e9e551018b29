//! Rays spawned from a hit point with the error-bound offset never find the surface they
//! left: for spheres, planes, quadrics and triangles, from many camera rays, at sizes from
//! 1e-4 to 1e5 and distances up to 1e5 from the origin.

use caustic::core::math::Pcg32;
use caustic::core::stress::rays::{PrimitiveKind, self_hits};
use glam::Vec3;

/// Sizes from 1e-4 to 1e5 at distances up to 1e5 from the origin, leaving out shapes
/// smaller than 1e-7 of their distance (f32 cannot place points on them apart).
fn cases() -> Vec<(f32, Vec3)> {
    let mut v = Vec::new();
    for scale in [1e-4f32, 1e-2, 1.0, 1e3, 1e5] {
        for dist in [0.0f32, 1e2, 1e4, 1e5] {
            if scale >= 1e-7 * dist {
                v.push((scale, Vec3::new(dist, -0.5 * dist, 0.3 * dist)));
            }
        }
    }
    v
}

fn never_hit_themselves(kind: PrimitiveKind) {
    let mut rng = Pcg32::new(7, 11);
    for (s, c) in cases() {
        let counts = self_hits(kind.shapes(c, s), c, s, 20_000, &mut rng);
        assert!(counts.rays > 1000, "{kind:?}: only {} hits", counts.rays);
        assert_eq!(counts.failures, 0, "{kind:?}: scale {s}, centre {c}");
    }
}

/// One test per primitive kind, so that a failure names the kind.
macro_rules! one_test_per_kind {
    ($($name:ident: $kind:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                never_hit_themselves(PrimitiveKind::$kind);
            }
        )*
    };
}

one_test_per_kind! {
    spheres_never_hit_themselves: Sphere,
    planes_never_hit_themselves: Plane,
    quadrics_never_hit_themselves: Quadric,
    triangles_never_hit_themselves: Triangle,
}
