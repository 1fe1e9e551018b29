//! A rectangle: the area light users expect (and a finite floor or card). It spans
//! `center +- u/2 +- v/2`, faces (and, emissive, emits to) the side of `u x v`, and compiles
//! into two triangles of a mesh with UVs from (0, 0) at `center - u/2 - v/2` to (1, 1), so
//! the BVH, the light sampling of emissive triangles and every integrator take it as they
//! are.

use super::{ShapeBuild, ShapeContext};
use crate::core::describe::{Description, KeyError, KeyPath, Params, Spec};
use crate::core::geometry::Mesh;
use glam::{Vec2, Vec3};

pub static DESCRIPTION: Description<ShapeBuild> = Description::<ShapeBuild>::new(
    "rectangle",
    "A rectangle `center +- u/2 +- v/2` facing `u x v`; an area light when emissive.",
    &[
        Spec::point("center", "Centre", [0.0, 1.9, 0.0]).required().unit("m"),
        Spec::direction("u", "Edge u", [0.5, 0.0, 0.0])
            .required()
            .unit("m")
            .doc("one edge, its full length (UV u runs along it)"),
        Spec::direction("v", "Edge v", [0.0, 0.0, 0.5])
            .required()
            .unit("m")
            .doc("the other edge, perpendicular to `u`; the front is `u x v`"),
    ],
    ShapeBuild { build, needs_material: true, cannot_emit: None },
)
.checked(check);

fn check(p: &Params, path: &KeyPath) -> Result<(), KeyError> {
    let (u, v) = (Vec3::from(p.triple("u")), Vec3::from(p.triple("v")));
    if u.dot(v).abs() > 1e-4 * u.length() * v.length() {
        return Err(KeyError::new(path.key("v"), "`u` and `v` must be perpendicular"));
    }
    Ok(())
}

fn build(p: &Params, cx: &mut ShapeContext) -> Result<(), KeyError> {
    let c = Vec3::from(p.triple("center"));
    let (u, v) = (Vec3::from(p.triple("u")) * 0.5, Vec3::from(p.triple("v")) * 0.5);
    let corners = [c - u - v, c + u - v, c + u + v, c - u + v];
    let m = cx.matrix;
    cx.shapes.add_mesh(Mesh {
        positions: corners.map(|q| m.transform_point3(q.as_dvec3()).as_vec3()).to_vec(),
        normals: Vec::new(),
        uvs: vec![Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y],
        // (p1 - p0) x (p2 - p0) = u x (u + v) = u x v: the winding faces u x v.
        indices: vec![[0, 1, 2], [0, 2, 3]],
        face_materials: vec![cx.material(); 2],
        smooth: false,
    });
    Ok(())
}

#[cfg(test)]
mod tests {
    use crate::core::scene::{Scene, parse_scene};
    use std::path::{Path, PathBuf};

    /// tests/scenes/rectangle_lamp.toml: a floor under a 0.5 m x 0.25 m emissive rectangle
    /// facing down.
    fn room() -> (String, PathBuf) {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/scenes");
        (std::fs::read_to_string(dir.join("rectangle_lamp.toml")).unwrap(), dir)
    }

    /// Two triangles of the rectangle's area, facing u x v (down), each a light.
    #[test]
    fn an_emissive_rectangle_is_two_triangle_lights_of_its_area_facing_u_cross_v() {
        let (src, dir) = room();
        let scene = Scene::compile(&parse_scene(&src, None).unwrap(), &dir).unwrap();
        let mesh = &scene.geometry.shapes.meshes[0];
        assert_eq!(mesh.indices.len(), 2);
        let mut area = 0.0;
        for f in 0..2 {
            let [a, b, c] = mesh.vertices(f);
            let n = (b - a).cross(c - a);
            area += 0.5 * n.length();
            assert!(n.normalize().y < -0.999, "face {f} faces {n:?}");
        }
        assert!((area - 0.125).abs() < 1e-6, "area {area}");
        assert_eq!(scene.lights.lights.len(), 2);
        let power: f32 = scene.lights.lights.iter().map(|l| l.power()).sum();
        assert!((power - std::f32::consts::PI * 4.0 * 0.125).abs() < 1e-4, "power {power}");
    }

    #[test]
    fn edges_that_are_not_perpendicular_are_refused_at_v() {
        let (src, _) = room();
        let bad = src.replace("v = [0.0, 0.0, 0.25]", "v = [0.1, 0.0, 0.25]");
        let e = parse_scene(&bad, None).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("objects[1].v"));
        assert!(e.message.contains("perpendicular"), "{e}");
        let zero = src.replace("u = [0.5, 0.0, 0.0]", "u = [0.0, 0.0, 0.0]");
        assert!(parse_scene(&zero, None).unwrap_err().message.contains("must not be zero"));
    }
}
