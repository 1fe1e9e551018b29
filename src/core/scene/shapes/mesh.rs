//! A triangle mesh from an OBJ file (with its MTL materials when the object names none) or
//! a PLY file, possibly gzipped; UVs from the file.

use super::{ShapeBuild, ShapeContext};
use crate::core::describe::{Description, Params, Spec};
use crate::core::scene::error::KeyError;
use crate::core::scene::obj::{MeshMaterials, load_obj};
use crate::core::scene::ply::{is_ply, load_ply};

pub static DESCRIPTION: Description<ShapeBuild> = Description::new(
    "mesh",
    "A triangle mesh from an OBJ (its MTL materials when the object names none) or a PLY (.ply or .ply.gz).",
    &[
        Spec::file("file", "File").required().doc("the OBJ or PLY file"),
        Spec::bool("smooth", "Smooth normals", true)
            .doc("interpolate the file's vertex normals (false: flat faces)"),
    ],
    ShapeBuild { build, needs_material: false, cannot_emit: None },
);

fn build(p: &Params, cx: &mut ShapeContext) -> Result<(), KeyError> {
    let file = p.file("file").expect("validated: a mesh has a file");
    let smooth = p.bool("smooth");
    let path = cx.base_dir.join(file);
    let at_file = |e: String| KeyError::new(cx.path.key("file"), e);
    let mesh = if is_ply(&path) {
        let material = cx.material.ok_or_else(|| {
            format!(
                "PLY {} has no materials of its own: give the object a material",
                path.display()
            )
        });
        material
            .and_then(|id| Ok(load_ply(&path)?.into_world(&cx.matrix, smooth, id)))
            .map_err(at_file)?
    } else {
        let which = match cx.material {
            Some(id) => MeshMaterials::Fixed(id),
            None => MeshMaterials::FromMtl,
        };
        load_obj(&path, &cx.matrix, smooth, which, cx.materials, cx.textures).map_err(at_file)?
    };
    cx.shapes.add_mesh(mesh);
    Ok(())
}
