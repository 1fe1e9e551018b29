//! `caustic compare`: error metrics of an image against a reference, and an error map.

use crate::core::image_io::read_linear_image;
use crate::core::metrics::{compare, heatmap};
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct CompareArgs {
    /// The image to judge (EXR, linear).
    pub image: PathBuf,
    /// The reference (EXR, linear).
    pub reference: PathBuf,
    /// Write a false-colour per-pixel relMSE map (log scale 1e-4..1) to this PNG.
    #[arg(long)]
    pub heatmap: Option<PathBuf>,
}

pub fn run(args: &CompareArgs) -> Result<(), String> {
    let (w, h, img) = read_linear_image(&args.image)?;
    let (rw, rh, reference) = read_linear_image(&args.reference)?;
    if (w, h) != (rw, rh) {
        return Err(format!(
            "{} is {w}x{h} but {} is {rw}x{rh}",
            args.image.display(),
            args.reference.display()
        ));
    }
    let m = compare(&img, &reference)?;
    say!(
        "relMSE {:.6e}  RMSE {:.6e}  MAPE {:.6e}  non-finite {}",
        m.rel_mse,
        m.rmse,
        m.mape,
        m.non_finite
    );
    if let Some(path) = &args.heatmap {
        let rgb =
            image::RgbImage::from_raw(w, h, heatmap(&img, &reference)).ok_or("heatmap size")?;
        rgb.save(path).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    }
    Ok(())
}
