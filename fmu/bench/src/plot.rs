//! PNG plots of the bench's reports: any [`Plot`] (lines or markers, in display units).
//! Text needs a TrueType font: DejaVu Sans (Debian's fonts-dejavu-core) or the file
//! named by RAILFMU_FONT.

use std::path::Path;

use plotters::prelude::*;
use railfmu::certify::Plot;

const COLORS: [RGBColor; 8] = [
    RGBColor(0, 90, 181),
    RGBColor(220, 50, 32),
    RGBColor(0, 140, 70),
    RGBColor(120, 60, 160),
    RGBColor(230, 120, 0),
    RGBColor(90, 90, 90),
    RGBColor(0, 160, 200),
    RGBColor(170, 120, 40),
];

/// Registers a font for the labels; false if none is found.
pub fn register_font() -> bool {
    let path = std::env::var("RAILFMU_FONT").unwrap_or_else(|_| "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf".into());
    match std::fs::read(path) {
        Ok(bytes) => plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(bytes.into_boxed_slice())).is_ok(),
        Err(_) => false,
    }
}

/// The range of the finite values, widened by 5 % (and never empty).
fn range(values: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (lo, hi) = values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * hi.abs().max(1.0));
    (lo - pad)..(hi + pad)
}

/// Draws `plot` into the PNG file `path`.
pub fn render(plot: &Plot, path: &Path) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let xs = range(plot.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)));
    let ys = range(plot.series.iter().flat_map(|s| s.points.iter().map(|p| p.1)));
    let mut chart = ChartBuilder::on(&root)
        .caption(&plot.title, ("sans-serif", 22))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(xs, ys)
        .map_err(|x| e(&x))?;
    chart.configure_mesh().x_desc(&plot.x_label).y_desc(&plot.y_label).draw().map_err(|x| e(&x))?;
    let legend = plot.series.len() <= 16;
    for (s, c) in plot.series.iter().zip(COLORS.iter().cycle()) {
        let pts: Vec<(f64, f64)> = s.points.iter().copied().filter(|p| p.0.is_finite() && p.1.is_finite()).collect();
        let drawn = if s.dots {
            chart.draw_series(pts.into_iter().map(|p| Circle::new(p, 4, c.filled()))).map_err(|x| e(&x))?
        } else {
            chart.draw_series(LineSeries::new(pts, c.stroke_width(2))).map_err(|x| e(&x))?
        };
        if legend {
            drawn.label(s.label.clone()).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(3)));
        }
    }
    if legend {
        chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(|x| e(&x))?;
    }
    root.present().map_err(|x| e(&x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use railfmu::certify::Series;

    #[test]
    fn plots_are_png_files() {
        if !register_font() {
            eprintln!("no font: plots not tested");
            return;
        }
        let line = (0..200).map(|k| (k as f64, (k as f64 * 0.05).sin())).collect();
        let plot = Plot {
            file: "t.png".into(),
            title: "test".into(),
            x_label: "x".into(),
            y_label: "y".into(),
            series: vec![
                Series { label: "sine".into(), points: line, dots: false },
                Series { label: "dots".into(), points: vec![(1.0, 0.5), (50.0, -0.5)], dots: true },
            ],
        };
        let dir = std::env::temp_dir().join(format!("railfmu-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        render(&plot, &dir.join("t.png")).unwrap();
        let bytes = std::fs::read(dir.join("t.png")).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert!(bytes.len() > 10_000, "the plot has content");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
