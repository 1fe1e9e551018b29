//! The shapes caustic renders (sphere, infinite plane, general quadric, triangle mesh), their
//! bounding boxes, and the hit records they share.

pub mod aabb;
pub mod mesh;
pub mod plane;
pub mod quadric;
pub mod shapes;
pub mod spawn;
pub mod sphere;
pub mod spherical_uv;
pub mod triangle;
pub mod triangle_pack;

pub use aabb::Aabb;
pub use mesh::Mesh;
pub use plane::Plane;
pub use quadric::Quadric;
pub use shapes::{PrimRef, Shapes};
pub use sphere::Sphere;

use glam::{Vec2, Vec3};

/// What the intersection routines return: the ray parameter and two shape-specific numbers
/// (barycentrics for triangles), enough to build the full [`SurfaceHit`] later, once, for
/// the closest hit only.
#[derive(Clone, Copy, Debug)]
pub struct PrimHit {
    pub t: f32,
    pub b1: f32,
    pub b2: f32,
}

impl PrimHit {
    /// The hit at distance `t` of a shape that needs nothing more (a sphere, a plane), if
    /// `t` lies in `(0, t_max)`.
    #[inline]
    pub fn within(t: f32, t_max: f32) -> Option<PrimHit> {
        if t > 0.0 && t < t_max { Some(PrimHit { t, b1: 0.0, b2: 0.0 }) } else { None }
    }
}

/// A full description of the surface at a ray hit.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceHit {
    /// Ray parameter of the hit.
    pub t: f32,
    /// Hit point, world space.
    pub p: Vec3,
    /// Conservative bound on the absolute floating-point error of `p`, per axis.
    pub p_err: Vec3,
    /// Unit geometric normal: outward for spheres and quadric gradients, the winding
    /// normal for triangles, the given normal for planes. Not flipped towards the ray.
    pub n: Vec3,
    /// Unit shading normal (interpolated vertex normal for smooth meshes), on the same
    /// side as `n`.
    pub ns: Vec3,
    /// Texture coordinates.
    pub uv: Vec2,
    /// Index into the scene's material table.
    pub material: u32,
    /// The primitive that was hit.
    pub prim: PrimRef,
}
