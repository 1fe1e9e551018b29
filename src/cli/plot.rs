//! Log-log plots of error against time (plotters, with an embedded DejaVu Sans font).

use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// One line of the plot: a name and its (seconds, error) points.
#[derive(Debug)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64)>,
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Writes a log-log plot of `series` to a PNG.
pub fn error_vs_time(
    path: &Path,
    title: &str,
    y_label: &str,
    series: &[Series],
) -> Result<(), String> {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
    let pts = series.iter().flat_map(|s| s.points.iter()).filter(|(x, y)| *x > 0.0 && *y > 0.0);
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    if x0 > x1 {
        return Err("nothing to plot".into());
    }
    let (x0, x1, y0, y1) = (x0 / 1.5, x1 * 1.5, y0 / 2.0, y1 * 2.0);
    let err = |e: String| format!("cannot plot {}: {e}", path.display());
    let root = BitMapBackend::new(path, (800, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 22))
        .margin(16)
        .x_label_area_size(44)
        .y_label_area_size(72)
        .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
        .map_err(|e| err(e.to_string()))?;
    chart
        .configure_mesh()
        .x_desc("render time (s)")
        .y_desc(y_label)
        .x_labels(12)
        .y_labels(12)
        .x_label_formatter(&|x| {
            // Only 1, 2 and 5 of each decade: the others crowd into each other near its end.
            let mantissa = x / 10f64.powf(x.log10().floor());
            if [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-6 * m) {
                format!("{x:.3}").trim_end_matches('0').trim_end_matches('.').to_string()
            } else {
                String::new()
            }
        })
        .y_label_formatter(&|y| format!("{y:.0e}"))
        .label_style(("sans-serif", 14))
        .draw()
        .map_err(|e| err(e.to_string()))?;
    for (i, s) in series.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        let pts: Vec<(f64, f64)> =
            s.points.iter().copied().filter(|(x, y)| *x > 0.0 && *y > 0.0).collect();
        chart
            .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
            .map_err(|e| err(e.to_string()))?
            .label(s.name.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart
            .draw_series(pts.iter().map(|&p| Circle::new(p, 4, c.filled())))
            .map_err(|e| err(e.to_string()))?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 15))
        .draw()
        .map_err(|e| err(e.to_string()))?;
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}

/// Writes false-colour panels (each `width` x `height` RGB8 with a title) side by side,
/// each with a log-scale colour bar labelled from `lo` to `hi` in `unit`.
pub fn density_panels(
    path: &Path,
    width: u32,
    height: u32,
    panels: &[(&str, Vec<u8>)],
    lo: f32,
    hi: f32,
    unit: &str,
) -> Result<(), String> {
    REGISTER.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
    let err = |e: String| format!("cannot write {}: {e}", path.display());
    let bar = 90u32;
    let top = 28u32;
    let (pw, ph) = (width + bar, height + top);
    let root = BitMapBackend::new(path, (pw * panels.len() as u32, ph)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    for (k, (title, rgb)) in panels.iter().enumerate() {
        let x0 = k as u32 * pw;
        root.draw_text(title, &("sans-serif", 16).into_font().color(&BLACK), (x0 as i32 + 6, 6))
            .map_err(|e| err(e.to_string()))?;
        for y in 0..height {
            for x in 0..width {
                let i = ((y * width + x) * 3) as usize;
                root.draw_pixel(
                    ((x0 + x) as i32, (top + y) as i32),
                    &RGBColor(rgb[i], rgb[i + 1], rgb[i + 2]),
                )
                .map_err(|e| err(e.to_string()))?;
            }
        }
        // Colour bar: bottom = lo, top = hi, log scale, with a label per decade.
        let bx = (x0 + width + 10) as i32;
        for y in 0..height {
            let t = 1.0 - y as f32 / (height - 1).max(1) as f32;
            let [r, g, b] = crate::core::color::false_colour(t);
            root.draw(&Rectangle::new(
                [(bx, (top + y) as i32), (bx + 14, (top + y + 1) as i32)],
                RGBColor(r, g, b).filled(),
            ))
            .map_err(|e| err(e.to_string()))?;
        }
        let (l0, l1) = (lo.log10(), hi.log10());
        let mut d = l0.ceil() as i32;
        while d as f32 <= l1 {
            let t = (d as f32 - l0) / (l1 - l0);
            let y = top as i32 + ((1.0 - t) * (height - 1) as f32) as i32;
            root.draw_text(
                &format!("1e{d}"),
                &("sans-serif", 12).into_font().color(&BLACK),
                (bx + 18, y - 6),
            )
            .map_err(|e| err(e.to_string()))?;
            d += 1;
        }
        let _ = unit;
    }
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}
