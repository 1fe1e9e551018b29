//! Counts of the work an integrator does, summed over tiles and passes for per-second figures.

/// What a pass (or a tile of one) did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RayCounter {
    pub rays: u64,
    /// Photon-map radiance estimates made.
    pub estimates: u64,
    /// Shadow rays that shadow photons made unnecessary.
    pub shadow_rays_avoided: u64,
    /// Camera samples that came out NaN or infinite (and were left out of the film).
    pub non_finite: u64,
}

impl RayCounter {
    pub fn add(&mut self, o: &RayCounter) {
        self.rays += o.rays;
        self.estimates += o.estimates;
        self.shadow_rays_avoided += o.shadow_rays_avoided;
        self.non_finite += o.non_finite;
    }

    /// `l` if it is finite; otherwise zero, counted as a non-finite sample. A non-finite
    /// sample is a bug (the tests require none), and one must not blank a pixel for the rest
    /// of the render.
    #[inline]
    pub fn finite_or_counted(&mut self, l: glam::Vec3) -> glam::Vec3 {
        if l.is_finite() {
            l
        } else {
            self.non_finite += 1;
            glam::Vec3::ZERO
        }
    }
}
