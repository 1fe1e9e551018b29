//! The photon-density view's image: for each pixel, the density of stored photons (photons
//! per m^2) around the first diffuse surface its camera ray reaches, for the caustic map and
//! the global map, and its false-colour rendering. The CLI writes it as a PNG; the GUI
//! overlays it.

#[derive(Clone, Debug)]
pub struct DensityImage {
    pub width: u32,
    pub height: u32,
    /// Photons per m^2 of the caustic map seen by each pixel (0: no diffuse surface).
    pub caustic: Vec<f32>,
    /// The same for the global map.
    pub global: Vec<f32>,
}

/// Log-scale false colour of densities between `lo` and `hi` (RGB8); zero is black.
pub fn false_colour_log(values: &[f32], lo: f32, hi: f32) -> Vec<u8> {
    let (l0, l1) = (lo.max(1e-12).log10(), hi.max(lo * 10.0).log10());
    values
        .iter()
        .flat_map(|&v| {
            if v <= 0.0 {
                [0, 0, 0]
            } else {
                crate::core::color::false_colour((v.log10() - l0) / (l1 - l0))
            }
        })
        .collect()
}
