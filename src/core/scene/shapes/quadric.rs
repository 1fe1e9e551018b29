//! A general quadric `Ax^2 + 2Bxy + 2Cxz + 2Dx + Ey^2 + 2Fyz + 2Gy + Hz^2 + 2Iz + J = 0` in
//! object space, transformed by the object's matrix and optionally clipped to a box.

use super::{ShapeBuild, ShapeContext};
use crate::core::describe::{Description, Params, Spec};
use crate::core::geometry::Quadric;
use crate::core::geometry::quadric::QuadricCoefficients;
use crate::core::scene::error::{KeyError, KeyPath};
use glam::DVec3;

pub static DESCRIPTION: Description<ShapeBuild> = Description::<ShapeBuild>::new(
    "quadric",
    "A general quadric in object space, optionally clipped to a box.",
    &[
        Spec::coefficients(
            "coefficients",
            "Coefficients",
            [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, -0.25],
        )
        .required()
        .doc("`a`..`j` of the equation (absent ones 0)"),
        Spec::clip("clip", "Clip box (object space)")
            .unit("m")
            .doc("`{ min = [..], max = [..] }`: keep the part inside"),
    ],
    ShapeBuild {
        build,
        needs_material: true,
        cannot_emit: Some("only spheres and meshes can be emissive"),
    },
)
.checked(check);

fn check(p: &Params, path: &KeyPath) -> Result<(), KeyError> {
    let c = p.coefficients("coefficients");
    let cp = path.key("coefficients");
    if c.iter().all(|&x| x == 0.0) {
        return Err(KeyError::new(cp, "all coefficients are zero: that is not a surface"));
    }
    if c[..9].iter().all(|&x| x == 0.0) {
        return Err(KeyError::new(cp, "only j is non-zero: the equation has no solutions"));
    }
    Ok(())
}

fn build(p: &Params, cx: &mut ShapeContext) -> Result<(), KeyError> {
    let coefficients = QuadricCoefficients::from_array(p.coefficients("coefficients"));
    let clip = p.clip("clip").map(|[min, max]| (DVec3::from(min), DVec3::from(max)));
    let material = cx.material();
    cx.shapes.quadrics.push(Quadric::new(&coefficients, cx.matrix, clip, material));
    Ok(())
}
