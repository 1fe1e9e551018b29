//! The shapes the scene format knows, one a file: each declares its keys and compiles
//! itself into the flat primitive arrays ([`Shapes`]) the BVH is built over. The registry
//! below is the one list of them. A new shape is its own file and one line here; one that
//! compiles into existing primitives (the rectangle, two triangles) needs nothing else.

pub mod mesh;
pub mod plane;
pub mod quadric;
pub mod rectangle;
pub mod sphere;

use super::doc::TransformDoc;
use super::error::{KeyError, KeyPath};
use super::textures::TextureCache;
use crate::core::describe::Params;
use crate::core::geometry::Shapes;
use crate::core::material::Material;
use glam::DAffine3;
use std::path::Path;

/// What a shape's description carries beside its parameters.
#[derive(Clone, Copy)]
pub struct ShapeBuild {
    /// Adds the shape's primitives for one object.
    pub build: fn(&Params, &mut ShapeContext) -> Result<(), KeyError>,
    /// An object of this shape must name a material (meshes may take their OBJ's).
    pub needs_material: bool,
    /// Why the shape cannot carry an emissive material, if it cannot (no way to sample it).
    pub cannot_emit: Option<&'static str>,
}

/// Where a shape compiles to, and what it compiles with.
pub struct ShapeContext<'a> {
    pub shapes: &'a mut Shapes,
    pub transform: TransformDoc,
    /// The object-to-world matrix of `transform`.
    pub matrix: DAffine3,
    /// The object's material, if it names one.
    pub material: Option<u32>,
    /// Relative file names resolve against it.
    pub base_dir: &'a Path,
    /// The scene's materials so far (a mesh's MTL materials are appended).
    pub materials: &'a mut Vec<(String, Material)>,
    pub textures: &'a mut TextureCache,
    /// The object's key path, for errors.
    pub path: KeyPath,
}

impl ShapeContext<'_> {
    /// The object's material; shapes whose description says `needs_material` have one.
    pub fn material(&self) -> u32 {
        self.material.expect("validated: the shape needs a material and has one")
    }
}

crate::kinds! {
    /// The kinds of object shape the scene format knows.
    pub enum ShapeKind: ShapeBuild, "object" {
        Sphere => sphere::DESCRIPTION,
        Plane => plane::DESCRIPTION,
        Quadric => quadric::DESCRIPTION,
        Mesh => mesh::DESCRIPTION,
        Rectangle => rectangle::DESCRIPTION,
    }
}
