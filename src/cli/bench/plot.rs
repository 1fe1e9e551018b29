//! `caustic bench plot CSV -o PNG`: the log-log error-against-time plot of `bench error`, drawn
//! from any CSV with a series column, a seconds column and an error column (the equal-time
//! script's results against Mitsuba among them).

use crate::cli::plot::{Series, error_vs_time};
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug, Clone)]
pub struct PlotArgs {
    /// CSV file with a header line.
    pub csv: PathBuf,
    /// Output PNG.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Column naming each point's series (one line per series, in order of first appearance).
    #[arg(long, default_value = "renderer")]
    pub series: String,
    /// Column of the x values (seconds).
    #[arg(long, default_value = "seconds")]
    pub x: String,
    /// Column of the y values (the error).
    #[arg(long, default_value = "relMSE")]
    pub y: String,
    /// The plot's title.
    #[arg(long, default_value = "relMSE against render time")]
    pub title: String,
    /// The y axis's label.
    #[arg(long, default_value = "relMSE")]
    pub y_label: String,
}

pub fn run(args: &PlotArgs) -> Result<(), String> {
    let text = std::fs::read_to_string(&args.csv)
        .map_err(|e| format!("cannot read {}: {e}", args.csv.display()))?;
    let series = parse_series(&text, &args.series, &args.x, &args.y)
        .map_err(|e| format!("{}: {e}", args.csv.display()))?;
    error_vs_time(&args.output, &args.title, &args.y_label, &series)?;
    say!("wrote {}", args.output.display());
    Ok(())
}

/// The CSV's points grouped by the `series` column, each series sorted by x. Errors name the
/// line and the column.
pub fn parse_series(text: &str, series: &str, x: &str, y: &str) -> Result<Vec<Series>, String> {
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines.next().ok_or("the file is empty")?;
    let columns: Vec<&str> = header.split(',').map(str::trim).collect();
    let column = |name: &str| {
        columns.iter().position(|c| *c == name).ok_or_else(|| {
            format!("line 1: no column {name:?} (the header has {})", columns.join(", "))
        })
    };
    let (ks, kx, ky) = (column(series)?, column(x)?, column(y)?);
    let mut out: Vec<Series> = Vec::new();
    for (i, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let cell = |k: usize, name: &str| {
            cells.get(k).copied().ok_or_else(|| format!("line {}: no {name:?} value", i + 1))
        };
        let number = |k: usize, name: &str| -> Result<f64, String> {
            let v = cell(k, name)?;
            v.parse::<f64>().map_err(|_| format!("line {}: {name:?} is {v:?}, not a number", i + 1))
        };
        let (name, px, py) = (cell(ks, series)?, number(kx, x)?, number(ky, y)?);
        match out.iter_mut().find(|s| s.name == name) {
            Some(s) => s.points.push((px, py)),
            None => out.push(Series { name: name.to_string(), points: vec![(px, py)] }),
        }
    }
    for s in &mut out {
        s.points.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::parse_series;

    #[test]
    fn points_are_grouped_by_series_and_sorted_by_time() {
        let csv = "renderer,seconds,relMSE\nvcm,240,0.1\npath,30,2\nvcm,30,0.5\n";
        let s = parse_series(csv, "renderer", "seconds", "relMSE").unwrap();
        assert_eq!(s.len(), 2);
        assert_eq!(s[0].name, "vcm");
        assert_eq!(s[0].points, vec![(30.0, 0.5), (240.0, 0.1)]);
        assert_eq!(s[1].points, vec![(30.0, 2.0)]);
    }

    #[test]
    fn a_bad_cell_names_its_line_and_column() {
        let e =
            parse_series("renderer,seconds,relMSE\npath,x,1\n", "renderer", "seconds", "relMSE")
                .unwrap_err();
        assert!(e.contains("line 2") && e.contains("\"seconds\""), "{e}");
        let e = parse_series("a,b\n", "renderer", "seconds", "relMSE").unwrap_err();
        assert!(e.contains("no column \"renderer\""), "{e}");
    }
}
