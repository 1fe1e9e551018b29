//! A reference image and convergence: the reference loaded from an EXR (off the UI thread),
//! the view switch between the render, the reference, the relMSE heat map and a split view
//! with a draggable divider, the relMSE against the reference (or the image's estimated
//! noise without one) recorded as the image refines, and its log-log plot.

use crate::core::color::to_srgba8;
use crate::core::metrics::{compare, heatmap};
use glam::Vec3;
use std::path::PathBuf;

/// What the viewport shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ImageView {
    Render,
    Reference,
    /// Per-pixel relMSE against the reference, false colour from 1e-4 to 1.
    HeatMap,
    /// The render left of the divider, the reference right of it.
    Split,
}

/// A reference image as loaded.
#[derive(Clone, Debug)]
pub struct Reference {
    pub path: PathBuf,
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<Vec3>,
}

/// One point of the convergence record.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ErrorPoint {
    pub seconds: f64,
    pub spp: u32,
    /// relMSE against the reference, when there is one of the image's size.
    pub rel_mse: Option<f64>,
    /// The image's own estimated relMSE (from its second moments).
    pub estimated: Option<f64>,
}

pub struct Comparison {
    pub reference: Option<Reference>,
    pub view: ImageView,
    /// The split view's divider, as a fraction of the image's width.
    pub divider: f32,
    /// The convergence record of the current image (cleared when a new image starts).
    pub history: Vec<ErrorPoint>,
    /// The (generation, spp) the last point was taken at.
    taken: Option<(u64, u32)>,
    pub show_plot: bool,
}

impl Default for Comparison {
    fn default() -> Self {
        Comparison {
            reference: None,
            view: ImageView::Render,
            divider: 0.5,
            history: Vec::new(),
            taken: None,
            show_plot: false,
        }
    }
}

impl Comparison {
    /// Keeps `reference` if it is of the image's size; else an error naming both sizes.
    pub fn set_reference(&mut self, reference: Reference, w: u32, h: u32) -> Result<(), String> {
        if (reference.width, reference.height) != (w, h) {
            return Err(format!(
                "{}: the reference is {}x{}, the image {w}x{h}",
                reference.path.display(),
                reference.width,
                reference.height
            ));
        }
        self.reference = Some(reference);
        // Earlier points were measured without it.
        self.history.clear();
        self.taken = None;
        Ok(())
    }

    /// The reference's pixels if it matches a `w` x `h` image.
    fn matching(&self, w: u32, h: u32) -> Option<&[Vec3]> {
        self.reference
            .as_ref()
            .filter(|r| (r.width, r.height) == (w, h))
            .map(|r| r.pixels.as_slice())
    }

    /// Records a point at (generation, spp) if it has new samples: the `width` x `height`
    /// `image`'s relMSE against the reference and the `estimated` one; a new generation
    /// starts a new record.
    pub fn record(
        &mut self,
        (generation, spp, seconds): (u64, u32, f64),
        (width, height): (u32, u32),
        image: &[Vec3],
        estimated: Option<f64>,
    ) {
        if self.taken == Some((generation, spp)) || spp == 0 {
            return;
        }
        if self.taken.is_some_and(|(g, _)| g != generation) {
            self.history.clear();
        }
        self.taken = Some((generation, spp));
        let rel_mse =
            self.matching(width, height).and_then(|r| compare(image, r).ok()).map(|m| m.rel_mse);
        self.history.push(ErrorPoint { seconds, spp, rel_mse, estimated });
    }

    /// The latest point.
    pub fn latest(&self) -> Option<&ErrorPoint> {
        self.history.last()
    }

    /// The RGBA8 pixels to show for the view, from the render's tone-mapped `rgba` and its
    /// linear `image` (None: show the render as it is).
    pub fn view_pixels(
        &self,
        rgba: &[u8],
        image: &[Vec3],
        w: u32,
        h: u32,
        exposure: f32,
    ) -> Option<Vec<u8>> {
        let reference = self.matching(w, h)?;
        match self.view {
            ImageView::Render => None,
            ImageView::Reference => Some(to_srgba8(reference, exposure)),
            // An image of another size (a frame that raced an edit of the size) shows as it is.
            ImageView::HeatMap if image.len() != reference.len() => None,
            ImageView::HeatMap => Some(
                heatmap(image, reference)
                    .chunks_exact(3)
                    .flat_map(|c| [c[0], c[1], c[2], 255])
                    .collect(),
            ),
            ImageView::Split if rgba.len() != reference.len() * 4 => None,
            ImageView::Split => {
                let cut = (self.divider.clamp(0.0, 1.0) * w as f32) as usize;
                let right = to_srgba8(reference, exposure);
                let mut out = rgba.to_vec();
                for (i, (px, r)) in out.chunks_exact_mut(4).zip(right.chunks_exact(4)).enumerate() {
                    if i % w as usize >= cut {
                        px.copy_from_slice(r);
                    }
                }
                Some(out)
            }
        }
    }
}

/// Reads an EXR (or any image the image crate reads) as a reference, named after its file.
pub fn load_reference(path: &std::path::Path) -> Result<Reference, String> {
    let (width, height, pixels) = crate::core::image_io::read_linear_image(path)?;
    Ok(Reference { path: path.to_path_buf(), width, height, pixels })
}

/// The convergence plot: relMSE (or the estimated noise) against render time, log-log.
pub fn plot(ui: &mut egui::Ui, history: &[ErrorPoint]) {
    use egui_plot::{Legend, Line, Plot, PlotPoints};
    let series = |f: fn(&ErrorPoint) -> Option<f64>| -> Vec<[f64; 2]> {
        history
            .iter()
            .filter_map(|p| {
                f(p).filter(|v| *v > 0.0 && p.seconds > 0.0).map(|v| [p.seconds.log10(), v.log10()])
            })
            .collect()
    };
    let measured = series(|p| p.rel_mse);
    let estimated = series(|p| p.estimated);
    Plot::new("convergence")
        .legend(Legend::default())
        .height(180.0)
        .x_axis_label("log10 seconds")
        .y_axis_label("log10 relMSE")
        .allow_scroll(false)
        .show(ui, |p| {
            if !measured.is_empty() {
                p.line(Line::new("relMSE against the reference", PlotPoints::from(measured)));
            }
            if !estimated.is_empty() {
                p.line(Line::new(
                    "estimated from the samples (as if independent)",
                    PlotPoints::from(estimated),
                ));
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::film::Film;
    use crate::core::noise::estimated_rel_mse;

    fn film(w: u32, h: u32, v: Vec3, samples: u32) -> Film {
        let mut f = Film::new(w, h);
        for (i, p) in f.pixels.iter_mut().enumerate() {
            for s in 0..samples {
                // Alternating about v: a known spread.
                let d = if (i as u32 + s).is_multiple_of(2) { 0.1 } else { -0.1 };
                p.add_numbered(v + Vec3::splat(d), s);
            }
        }
        f
    }

    #[test]
    fn a_reference_of_another_size_is_refused_with_both_sizes() {
        let mut c = Comparison::default();
        let r = Reference { path: "r.exr".into(), width: 4, height: 2, pixels: vec![Vec3::ONE; 8] };
        let e = c.set_reference(r, 8, 8).unwrap_err();
        assert!(e.contains("r.exr") && e.contains("4x2") && e.contains("8x8"), "{e}");
        assert!(c.reference.is_none());
    }

    #[test]
    fn the_record_matches_compare_and_starts_again_with_each_image() {
        let mut c = Comparison::default();
        let truth = vec![Vec3::splat(0.5); 16];
        let r = Reference { path: "r.exr".into(), width: 4, height: 4, pixels: truth.clone() };
        c.set_reference(r, 4, 4).unwrap();
        let f = film(4, 4, Vec3::splat(0.6), 3);
        let (image, noise) = (f.image(), estimated_rel_mse(&f));
        c.record((1, 3, 1.0), (4, 4), &image, noise);
        c.record((1, 3, 1.5), (4, 4), &[], None);
        assert_eq!(c.history.len(), 1, "the same samples were measured twice");
        let want = compare(&f.image(), &truth).unwrap().rel_mse;
        assert_eq!(c.latest().unwrap().rel_mse, Some(want));
        assert_eq!(c.latest().unwrap().estimated, estimated_rel_mse(&f));
        c.record((1, 4, 2.0), (4, 4), &image, noise);
        assert_eq!(c.history.len(), 2);
        c.record((2, 1, 0.1), (4, 4), &image, noise);
        assert_eq!(c.history.len(), 1, "a new image keeps the old image's points");
    }

    #[test]
    fn the_split_view_shows_the_reference_right_of_the_divider() {
        let mut c = Comparison::default();
        let r = Reference { path: "r.exr".into(), width: 4, height: 1, pixels: vec![Vec3::ONE; 4] };
        c.set_reference(r, 4, 1).unwrap();
        c.view = ImageView::Split;
        c.divider = 0.5;
        let rgba = vec![0u8; 16];
        let out = c.view_pixels(&rgba, &[Vec3::ZERO; 4], 4, 1, 0.0).unwrap();
        let red: Vec<u8> = out.chunks(4).map(|p| p[0]).collect();
        assert_eq!(red, vec![0, 0, 255, 255]);
        c.view = ImageView::Render;
        assert!(c.view_pixels(&rgba, &[Vec3::ZERO; 4], 4, 1, 0.0).is_none());
    }
}
