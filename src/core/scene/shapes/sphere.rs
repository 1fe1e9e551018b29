//! A sphere: kept a sphere under a similarity transform (its rotation kept for the
//! texture's spherical angles), compiled as a clipped quadric (an ellipsoid) under any other.

use super::{ShapeBuild, ShapeContext};
use crate::core::describe::{Description, Params, Range, Spec};
use crate::core::geometry::quadric::QuadricCoefficients;
use crate::core::geometry::{Quadric, Sphere};
use crate::core::scene::error::KeyError;
use glam::{DAffine3, DVec3, Mat3, Vec3};

pub static DESCRIPTION: Description<ShapeBuild> = Description::new(
    "sphere",
    "A sphere; UVs from its spherical angles.",
    &[
        Spec::point("center", "Centre", [0.0, 0.5, 0.0]).required().unit("m"),
        Spec::float("radius", "Radius", 0.3, Range::Positive)
            .required()
            .unit("m")
            .slider(1e-4, 1e4, 0.005),
    ],
    ShapeBuild { build, needs_material: true, cannot_emit: None },
);

fn build(p: &Params, cx: &mut ShapeContext) -> Result<(), KeyError> {
    let (center, radius) = (Vec3::from(p.triple("center")), p.f32("radius"));
    let material = cx.material();
    let m = cx.matrix;
    if cx.transform.is_similarity() {
        let (scale, rotation, _) = m.to_scale_rotation_translation();
        let world_center = m.transform_point3(center.as_dvec3()).as_vec3();
        cx.shapes.spheres.push(Sphere {
            center: world_center,
            radius: radius * scale.x.abs() as f32,
            world_to_local: Mat3::from_quat(rotation.inverse().as_quat()),
            material,
        });
    } else {
        let unit = QuadricCoefficients::unit_sphere();
        let to_world = m * DAffine3::from_scale_rotation_translation(
            DVec3::splat(radius as f64),
            glam::DQuat::IDENTITY,
            center.as_dvec3(),
        );
        let pad = 1.0 + 1e-9;
        cx.shapes.quadrics.push(Quadric::new(
            &unit,
            to_world,
            Some((DVec3::splat(-pad), DVec3::splat(pad))),
            material,
        ));
    }
    Ok(())
}
