//! A rectangle: the area light users expect (and a finite floor or card). It spans
//! `center +- u/2 +- v/2`, faces (and, emissive, emits to) the side of `u x v`, and compiles
//! into two triangles of a mesh with UVs from (0, 0) at `center - u/2 - v/2` to (1, 1), so
//! the BVH, the light sampling of emissive triangles and every integrator take it as they
//! are.

use super::{ShapeBuild, ShapeContext};
use crate::core::describe::{Description, KeyError, KeyPath, Params, Spec};
use crate::core::geometry::Mesh;
use glam::{Vec2, Vec3};

pub static DESCRIPTION: Description<ShapeBuild> = Description {
    name: "rectangle",
    doc: "A rectangle `center +- u/2 +- v/2` facing `u x v`; an area light when emissive.",
    params: &[
        Spec::point("center", [0.0, 1.9, 0.0]).required().label("Centre").unit("m"),
        Spec::direction("u", [0.5, 0.0, 0.0])
            .required()
            .label("Edge u")
            .unit("m")
            .doc("one edge, its full length (UV u runs along it)"),
        Spec::direction("v", [0.0, 0.0, 0.5])
            .required()
            .label("Edge v")
            .unit("m")
            .doc("the other edge, perpendicular to `u`; the front is `u x v`"),
    ],
    check,
    build: ShapeBuild { build, needs_material: true, cannot_emit: None },
};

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
    use crate::core::scene::parse_scene;
    use crate::core::scene::{Scene, default_scene_dir};

    const ROOM: &str = r#"
[camera]
position = [0.0, 1.0, 3.0]
look_at = [0.0, 1.0, 0.0]
fov_y = 50.0
width = 32
height = 24
[materials.white]
kind = "diffuse"
[materials.lamp]
kind = "emissive"
radiance = [4.0, 4.0, 4.0]
[[objects]]
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 1.0, 0.0]
material = "white"
[[objects]]
kind = "rectangle"
center = [0.0, 2.0, 0.0]
u = [0.5, 0.0, 0.0]
v = [0.0, 0.0, 0.25]
material = "lamp"
"#;

    /// Two triangles of the rectangle's area, facing u x v (down), each a light.
    #[test]
    fn an_emissive_rectangle_is_two_triangle_lights_of_its_area_facing_u_cross_v() {
        let doc = parse_scene(ROOM, None).unwrap();
        let scene = Scene::compile(&doc, &default_scene_dir()).unwrap();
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
        assert!(
            (scene.lights.lights.iter().map(|l| l.power()).sum::<f32>()
                - std::f32::consts::PI * 4.0 * 0.125)
                .abs()
                < 1e-4
        );
    }

    #[test]
    fn edges_that_are_not_perpendicular_are_refused_at_v() {
        let bad = ROOM.replace("v = [0.0, 0.0, 0.25]", "v = [0.1, 0.0, 0.25]");
        let e = parse_scene(&bad, None).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("objects[1].v"));
        assert!(e.message.contains("perpendicular"), "{e}");
        let zero = ROOM.replace("u = [0.5, 0.0, 0.0]", "u = [0.0, 0.0, 0.0]");
        assert!(parse_scene(&zero, None).unwrap_err().message.contains("must not be zero"));
    }
}
