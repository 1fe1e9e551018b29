//! Ray queries over a whole scene: a BVH over the bounded primitives, with the unbounded
//! ones (planes, unclipped quadrics) tested beside it.

pub mod bvh;
pub mod plane_set;
pub mod wide_bvh;

pub use bvh::Bvh;
pub use plane_set::PlaneSet;
pub use wide_bvh::WideBvh;

use rayon::prelude::*;
use wide_bvh::LeafRange;

use crate::core::geometry::triangle_pack::{PACK, TrianglePack, TriangleRay};
use crate::core::geometry::{Aabb, PrimHit, PrimRef, Shapes, SurfaceHit};
use crate::core::math::Ray;

/// What a BVH leaf holds: up to eight triangles packed for the SIMD test, or any other run
/// of primitives (spheres, quadrics, or a mix), tested one by one.
/// Packs are stored inline (boxing them would add a pointer chase to every leaf visit).
#[derive(Clone, Copy, Debug)]
#[allow(clippy::large_enum_variant)]
enum LeafPrims {
    Triangles(TrianglePack),
    Mixed { first: u32, count: u32 },
}

pub struct Aggregate {
    pub shapes: Shapes,
    bvh: WideBvh,
    /// What each leaf of `bvh` holds.
    leaves: Vec<LeafPrims>,
    /// Bounded primitives in BVH leaf order.
    bounded: Vec<PrimRef>,
    /// The unbounded primitives other than planes (open quadrics), tested one by one.
    unbounded: Vec<PrimRef>,
    /// The planes, tested eight at a time; `PrimRef::Plane(i)` is lane `i`.
    planes: PlaneSet,
    bounds: Aabb,
}

/// What the leaf over `bounded[range]` holds: a pack when it is one to eight triangles.
fn leaf_prims(shapes: &Shapes, bounded: &[PrimRef], range: &LeafRange) -> LeafPrims {
    let prims = &bounded[range.first as usize..(range.first + range.count) as usize];
    let mut ids = [0u32; PACK];
    let mut tris = [[glam::Vec3::ZERO; 3]; PACK];
    if prims.len() > PACK {
        return LeafPrims::Mixed { first: range.first, count: range.count };
    }
    for (k, p) in prims.iter().enumerate() {
        let PrimRef::Triangle(i) = *p else {
            return LeafPrims::Mixed { first: range.first, count: range.count };
        };
        ids[k] = i;
        tris[k] = shapes.triangle(i);
    }
    let n = prims.len();
    LeafPrims::Triangles(TrianglePack::new(&tris[..n], &ids[..n]))
}

impl Aggregate {
    pub fn new(shapes: Shapes) -> Aggregate {
        let (bounded, boxes, mut unbounded) = shapes.partition();
        unbounded.retain(|p| !matches!(p, PrimRef::Plane(_)));
        let planes = PlaneSet::new(&shapes.planes);
        let bvh = WideBvh::build(&boxes);
        let bounded: Vec<PrimRef> = bvh.order().par_iter().map(|&i| bounded[i as usize]).collect();
        let leaves = bvh.leaves().par_iter().map(|r| leaf_prims(&shapes, &bounded, r)).collect();
        let bounds = boxes.iter().fold(Aabb::EMPTY, |b, x| b.union(*x));
        Aggregate { shapes, bvh, leaves, bounded, unbounded, planes, bounds }
    }

    /// Bounds of the bounded primitives (empty if there are none).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    pub fn bvh(&self) -> &WideBvh {
        &self.bvh
    }

    /// Bytes of the BVH and of its leaves' primitive records (the triangle packs).
    pub fn memory_bytes(&self) -> usize {
        self.bvh.memory_bytes()
            + self.leaves.len() * std::mem::size_of::<LeafPrims>()
            + self.bounded.len() * std::mem::size_of::<PrimRef>()
    }

    /// The closest primitive hit in `(0, t_max)`.
    #[inline]
    pub fn intersect_prim(&self, ray: &Ray, t_max: f32) -> Option<(PrimRef, PrimHit)> {
        let mut best: Option<(PrimRef, PrimHit)> = None;
        let mut t_best = t_max;
        for &prim in &self.unbounded {
            if let Some(h) = self.shapes.intersect(prim, ray, t_best) {
                t_best = h.t;
                best = Some((prim, h));
            }
        }
        if let Some((i, h)) = self.planes.intersect(ray, t_best) {
            t_best = h.t;
            best = Some((PrimRef::Plane(i), h));
        }
        let tri_ray = TriangleRay::new(ray);
        self.bvh.intersect(ray, t_best, |leaf, t| match &self.leaves[leaf as usize] {
            LeafPrims::Triangles(pack) => {
                let (lane, h) = pack.intersect(&tri_ray, t)?;
                best = Some((PrimRef::Triangle(pack.ids[lane]), h));
                Some(h.t)
            }
            LeafPrims::Mixed { first, count } => {
                let mut t_leaf = t;
                let mut found = false;
                for &prim in &self.bounded[*first as usize..(*first + *count) as usize] {
                    if let Some(h) = self.shapes.intersect(prim, ray, t_leaf) {
                        t_leaf = h.t;
                        found = true;
                        best = Some((prim, h));
                    }
                }
                found.then_some(t_leaf)
            }
        });
        best
    }

    /// The closest surface hit in `(0, t_max)`.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_max: f32) -> Option<SurfaceHit> {
        let (prim, hit) = self.intersect_prim(ray, t_max)?;
        Some(self.shapes.surface(prim, ray, &hit))
    }

    /// Whether anything lies on the ray in `(0, t_max)`; stops at the first hit found.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        if self.planes.hits_any(ray, t_max)
            || self.unbounded.iter().any(|&p| self.shapes.intersect(p, ray, t_max).is_some())
        {
            return true;
        }
        let tri_ray = TriangleRay::new(ray);
        self.bvh.any_hit(ray, t_max, |leaf| match &self.leaves[leaf as usize] {
            LeafPrims::Triangles(pack) => pack.hits_any(&tri_ray, t_max),
            LeafPrims::Mixed { first, count } => self.bounded
                [*first as usize..(*first + *count) as usize]
                .iter()
                .any(|&p| self.shapes.intersect(p, ray, t_max).is_some()),
        })
    }

    /// Closest hit by testing every primitive: the reference the BVH is tested against.
    pub fn intersect_brute_force(&self, ray: &Ray, t_max: f32) -> Option<(PrimRef, PrimHit)> {
        let mut best: Option<(PrimRef, PrimHit)> = None;
        let mut t_best = t_max;
        let planes = (0..self.shapes.planes.len() as u32).map(PrimRef::Plane);
        for prim in self.unbounded.iter().copied().chain(planes).chain(self.bounded.iter().copied())
        {
            if let Some(h) = self.shapes.intersect(prim, ray, t_best) {
                t_best = h.t;
                best = Some((prim, h));
            }
        }
        best
    }
}
