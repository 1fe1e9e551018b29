//! Ray queries over a whole scene: a BVH over the bounded primitives, with the unbounded
//! ones (planes, unclipped quadrics) tested beside it.

pub mod bvh;

pub use bvh::Bvh;

use crate::core::geometry::{Aabb, PrimHit, PrimRef, Shapes, SurfaceHit};
use crate::core::math::Ray;

pub struct Aggregate {
    pub shapes: Shapes,
    bvh: Bvh,
    /// Bounded primitives in BVH leaf order.
    bounded: Vec<PrimRef>,
    unbounded: Vec<PrimRef>,
    bounds: Aabb,
}

impl Aggregate {
    pub fn new(shapes: Shapes) -> Aggregate {
        let (bounded, boxes, unbounded) = shapes.partition();
        let bvh = Bvh::build(&boxes);
        let bounded = bvh.order().iter().map(|&i| bounded[i as usize]).collect();
        let bounds = boxes.iter().fold(Aabb::EMPTY, |b, x| b.union(*x));
        Aggregate {
            shapes,
            bvh,
            bounded,
            unbounded,
            bounds,
        }
    }

    /// Bounds of the bounded primitives (empty if there are none).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    pub fn bvh(&self) -> &Bvh {
        &self.bvh
    }

    pub fn has_unbounded(&self) -> bool {
        !self.unbounded.is_empty()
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
        self.bvh.intersect(ray, t_best, |i, t| {
            let prim = self.bounded[i as usize];
            let h = self.shapes.intersect(prim, ray, t)?;
            best = Some((prim, h));
            Some(h.t)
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
        if self
            .unbounded
            .iter()
            .any(|&p| self.shapes.intersect(p, ray, t_max).is_some())
        {
            return true;
        }
        self.bvh.any_hit(ray, t_max, |i| {
            self.shapes
                .intersect(self.bounded[i as usize], ray, t_max)
                .is_some()
        })
    }

    /// Closest hit by testing every primitive: the reference the BVH is tested against.
    pub fn intersect_brute_force(&self, ray: &Ray, t_max: f32) -> Option<(PrimRef, PrimHit)> {
        let mut best: Option<(PrimRef, PrimHit)> = None;
        let mut t_best = t_max;
        for &prim in self.unbounded.iter().chain(self.bounded.iter()) {
            if let Some(h) = self.shapes.intersect(prim, ray, t_best) {
                t_best = h.t;
                best = Some((prim, h));
            }
        }
        best
    }
}
