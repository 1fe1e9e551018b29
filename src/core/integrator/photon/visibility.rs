//! Shadow photons as a visibility cache (Jensen): where every nearby mark of a light says
//! "lit", the shadow ray to it is skipped as visible; where every mark says "shadowed", as
//! blocked; anywhere mixed or unmarked (shadow edges), the shadow ray is cast.

use super::map::PhotonTree;
use super::trace::ShadowMark;
use crate::core::integrator::nee::VisibilityCache;
use glam::Vec3;
use kiddo::SquaredEuclidean;
use std::num::NonZeroUsize;

/// Marks looked at per query, and how many of the light's own must agree.
const NEIGHBOURS: usize = 12;
const AGREEING: usize = 6;

pub struct VisibilityMap {
    marks: Vec<ShadowMark>,
    tree: PhotonTree,
    radius2: f32,
}

impl VisibilityMap {
    pub fn new(marks: Vec<ShadowMark>, radius: f32) -> Option<VisibilityMap> {
        let points: Vec<[f32; 3]> = marks.iter().map(|m| m.position.to_array()).collect();
        let tree = PhotonTree::new_from_slice(&points).ok()?;
        Some(VisibilityMap { marks, tree, radius2: radius * radius })
    }

    pub fn len(&self) -> usize {
        self.marks.len()
    }

    pub fn is_empty(&self) -> bool {
        self.marks.is_empty()
    }

    /// Some(visible) when the nearby marks of `light` agree, None when a ray must decide.
    pub fn visible_from_marks(&self, p: Vec3, light: u32) -> Option<bool> {
        let found = self
            .tree
            .query(&p.to_array())
            .nearest_n::<SquaredEuclidean<f32>>(NonZeroUsize::new(NEIGHBOURS)?)
            .within(self.radius2)
            .execute();
        let (mut lit, mut dark) = (0, 0);
        for r in &found {
            let m = &self.marks[r.item as usize];
            if m.light == light {
                if m.lit {
                    lit += 1;
                } else {
                    dark += 1;
                }
            }
        }
        match (lit, dark) {
            (n, 0) if n >= AGREEING => Some(true),
            (0, n) if n >= AGREEING => Some(false),
            _ => None,
        }
    }
}
impl VisibilityCache for VisibilityMap {
    fn visible(&self, p: Vec3, light: u32) -> Option<bool> {
        self.visible_from_marks(p, light)
    }
}
