//! Every shape of a compiled scene in flat arrays, addressed by a compact [`PrimRef`].

use super::spherical_uv::spherical_uv_step;
use super::{
    Aabb, Mesh, Plane, PrimHit, Quadric, Sphere, SurfaceHit, triangle::intersect_triangle,
};
use crate::core::math::Ray;
use glam::{Vec2, Vec3};

/// A reference to one primitive: a kind tag and an index into that kind's array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PrimRef {
    Triangle(u32),
    Sphere(u32),
    Quadric(u32),
    Plane(u32),
}

/// All shapes of a scene. Triangles of every mesh are numbered in one sequence, each
/// naming the mesh and face it came from; their vertices stay in the meshes (the BVH keeps
/// its own packed copy for the hot path, so a second world-space array would only cost
/// 36 bytes per triangle).
#[derive(Clone, Debug, Default)]
pub struct Shapes {
    pub spheres: Vec<Sphere>,
    pub planes: Vec<Plane>,
    pub quadrics: Vec<Quadric>,
    pub meshes: Vec<Mesh>,
    /// (mesh index, face index) of each triangle.
    pub triangle_faces: Vec<(u32, u32)>,
    /// Leave the texture coordinates of spheres and quadrics at zero (no material reads
    /// them): spares an atan2 and an acos per hit.
    pub skip_spherical_uvs: bool,
}

impl Shapes {
    /// Appends a mesh and numbers its faces as triangles.
    pub fn add_mesh(&mut self, mesh: Mesh) {
        let mesh_index = self.meshes.len() as u32;
        self.triangle_faces.extend((0..mesh.indices.len() as u32).map(|face| (mesh_index, face)));
        self.meshes.push(mesh);
    }

    pub fn triangle_count(&self) -> usize {
        self.triangle_faces.len()
    }

    /// World-space vertices of triangle `i`.
    #[inline]
    pub fn triangle(&self, i: u32) -> [Vec3; 3] {
        let (mesh, face) = self.triangle_faces[i as usize];
        self.meshes[mesh as usize].vertices(face as usize)
    }

    /// Bounded primitives with their boxes, and the unbounded ones.
    pub fn partition(&self) -> (Vec<PrimRef>, Vec<Aabb>, Vec<PrimRef>) {
        let mut bounded = Vec::with_capacity(self.triangle_count() + self.spheres.len());
        let mut boxes = Vec::with_capacity(bounded.capacity());
        let mut unbounded = Vec::new();
        for i in 0..self.triangle_count() as u32 {
            bounded.push(PrimRef::Triangle(i));
            boxes.push(Aabb::from_points(&self.triangle(i)));
        }
        for (i, s) in self.spheres.iter().enumerate() {
            bounded.push(PrimRef::Sphere(i as u32));
            boxes.push(s.bounds());
        }
        for (i, q) in self.quadrics.iter().enumerate() {
            match q.bounds() {
                Some(b) => {
                    bounded.push(PrimRef::Quadric(i as u32));
                    boxes.push(b);
                }
                None => unbounded.push(PrimRef::Quadric(i as u32)),
            }
        }
        for i in 0..self.planes.len() {
            unbounded.push(PrimRef::Plane(i as u32));
        }
        (bounded, boxes, unbounded)
    }

    /// The shading normal (not turned to any side) of `prim`'s surface continued to `q`, a
    /// point on or beside it near a hit (on the hit's tangent plane): what a ray
    /// differential's offset ray is reflected or refracted by there. A triangle's normals are
    /// extended linearly past its edges; a sphere's and a quadric's are their own at `q`.
    pub fn normal_near(&self, prim: PrimRef, q: Vec3) -> Vec3 {
        match prim {
            PrimRef::Triangle(i) => {
                let (mesh, face) = self.triangle_faces[i as usize];
                self.meshes[mesh as usize].normal_near(face as usize, q)
            }
            PrimRef::Sphere(i) => (q - self.spheres[i as usize].center).normalize_or_zero(),
            PrimRef::Quadric(i) => self.quadrics[i as usize].normal_at(q.as_dvec3()).as_vec3(),
            PrimRef::Plane(i) => self.planes[i as usize].normal,
        }
    }

    /// How far the texture coordinates move from `hit` (on `hit.prim`) to `q` beside it, on
    /// its tangent plane: exact on planes and triangles (extended linearly past their
    /// edges); on spheres and quadrics, spherical angles to first order in the direction's
    /// change (no seam: u's step is taken the short way round).
    pub fn uv_step(&self, hit: &SurfaceHit, q: Vec3) -> Vec2 {
        match hit.prim {
            PrimRef::Triangle(i) => {
                let (mesh, face) = self.triangle_faces[i as usize];
                self.meshes[mesh as usize].uv_near(face as usize, q) - hit.uv
            }
            PrimRef::Sphere(i) => {
                let s = &self.spheres[i as usize];
                let to = s.world_to_local * (q - s.center).normalize_or_zero();
                spherical_uv_step(s.world_to_local * hit.n, to)
            }
            PrimRef::Quadric(i) => {
                let quadric = &self.quadrics[i as usize];
                let local = |p: Vec3| {
                    quadric.world_to_object.transform_point3(p.as_dvec3()).as_vec3().normalize()
                };
                spherical_uv_step(local(hit.p), local(q))
            }
            PrimRef::Plane(i) => {
                let plane = &self.planes[i as usize];
                let d = q - hit.p;
                Vec2::new(d.dot(plane.tangent_u), d.dot(plane.tangent_v)) * plane.uv_scale
            }
        }
    }

    #[inline]
    pub fn intersect(&self, prim: PrimRef, ray: &Ray, t_max: f32) -> Option<PrimHit> {
        match prim {
            PrimRef::Triangle(i) => {
                let [a, b, c] = self.triangle(i);
                intersect_triangle(ray, t_max, a, b, c)
            }
            PrimRef::Sphere(i) => self.spheres[i as usize].intersect(ray, t_max),
            PrimRef::Quadric(i) => self.quadrics[i as usize].intersect(ray, t_max),
            PrimRef::Plane(i) => self.planes[i as usize].intersect(ray, t_max),
        }
    }

    pub fn surface(&self, prim: PrimRef, ray: &Ray, hit: &PrimHit) -> SurfaceHit {
        match prim {
            PrimRef::Triangle(i) => {
                let (mesh, face) = self.triangle_faces[i as usize];
                self.meshes[mesh as usize].surface(face as usize, hit, prim)
            }
            PrimRef::Sphere(i) => {
                self.spheres[i as usize].surface(ray, hit, prim, !self.skip_spherical_uvs)
            }
            PrimRef::Quadric(i) => {
                self.quadrics[i as usize].surface(ray, hit, prim, !self.skip_spherical_uvs)
            }
            PrimRef::Plane(i) => self.planes[i as usize].surface(ray, hit, prim),
        }
    }
}
