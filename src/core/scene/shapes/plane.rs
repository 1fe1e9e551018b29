//! An infinite plane through a point, UVs from world position along two tangent axes.

use super::{ShapeBuild, ShapeContext};
use crate::core::describe::{Description, Params, Range, Spec};
use crate::core::geometry::Plane;
use crate::core::geometry::plane::default_tangents;
use crate::core::scene::error::KeyError;
use glam::Vec3;

pub static DESCRIPTION: Description<ShapeBuild> = Description::new(
    "plane",
    "An infinite plane; UVs from world position along its tangent axes.",
    &[
        Spec::point("point", "Point", [0.0; 3]).required().unit("m"),
        Spec::direction("normal", "Normal", [0.0, 1.0, 0.0]).required(),
        Spec::float("uv_scale", "UV scale", 1.0, Range::Positive)
            .unit("1/m")
            .slider(1e-3, 1e3, 0.01)
            .doc("texture repeats per metre"),
    ],
    ShapeBuild {
        build,
        needs_material: true,
        cannot_emit: Some("a plane cannot be emissive (it would emit infinite power)"),
    },
);

fn build(p: &Params, cx: &mut ShapeContext) -> Result<(), KeyError> {
    let (point, normal) = (Vec3::from(p.triple("point")), Vec3::from(p.triple("normal")));
    let (uv_scale, m, material) = (p.f32("uv_scale"), cx.matrix, cx.material());
    let n_obj = normal.normalize();
    let (tu, tv) = default_tangents(n_obj);
    let normal_matrix = m.matrix3.inverse().transpose();
    let n = (normal_matrix * n_obj.as_dvec3()).normalize().as_vec3();
    let tu = (m.matrix3 * tu.as_dvec3()).as_vec3();
    let tu = (tu - n * tu.dot(n)).normalize();
    let tv_dir = (m.matrix3 * tv.as_dvec3()).as_vec3();
    let tv = n.cross(tu);
    let tv = if tv.dot(tv_dir) < 0.0 { -tv } else { tv };
    cx.shapes.planes.push(Plane {
        point: m.transform_point3(point.as_dvec3()).as_vec3(),
        normal: n,
        tangent_u: tu,
        tangent_v: tv,
        uv_scale,
        material,
    });
    Ok(())
}
