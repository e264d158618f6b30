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

/// Renders `plots` into the folder `out` and names their files in `files`; without a
/// font, says so in `notes` and drops the plots (the report then shows none).
pub fn render_all(plots: &mut Vec<Plot>, notes: &mut Vec<String>, out: &Path, files: &mut Vec<String>) -> Result<(), String> {
    if !register_font() {
        notes.push("No TrueType font found (install fonts-dejavu-core or set RAILFMU_FONT): no plots.".into());
        plots.clear();
        return Ok(());
    }
    for p in plots.iter() {
        render(p, &out.join(&p.file))?;
        files.push(p.file.clone());
    }
    Ok(())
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

/// A heat map of the coupler forces: time across, coupling (from the front) down,
/// tension red, compression blue, white at zero, scaled by the largest |S|. At most 800
/// time columns (each the force of largest magnitude in its bin).
pub fn heat_map(times: &[f64], forces: &[Vec<f64>], title: &str, path: &Path) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let (Some(&t_end), Some(first)) = (times.last(), forces.first()) else { return Err(e(&"no records to plot")) };
    let n = first.len();
    let scale = forces.iter().flatten().fold(0.0f64, |a, f| a.max(f.abs())).max(1.0);
    let columns = times.len().min(800);
    let root = BitMapBackend::new(path, (1000, 620)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let caption = format!("{title} (red tension, blue compression, full colour {:.0} kN)", scale * 1e-3);
    let t0 = times[0];
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(t0..t_end, (n as f64 + 0.5)..0.5)
        .map_err(|x| e(&x))?;
    chart.configure_mesh().disable_mesh().x_desc("time [s]").y_desc("coupling (from the front)").draw().map_err(|x| e(&x))?;
    let colour = |f: f64| {
        let a = (f / scale).clamp(-1.0, 1.0);
        let fade = |c: f64| (255.0 * (1.0 - a.abs() * (1.0 - c / 255.0))) as u8;
        if a >= 0.0 {
            RGBColor(fade(200.0), fade(30.0), fade(30.0))
        } else {
            RGBColor(fade(30.0), fade(60.0), fade(200.0))
        }
    };
    let per = times.len().div_ceil(columns);
    let mut cells = vec![];
    for (c, chunk) in times.chunks(per).enumerate() {
        let (ta, tb) = (chunk[0] - if c == 0 { 0.0 } else { times[c * per] - times[c * per - 1] }, *chunk.last().unwrap());
        for k in 0..n {
            let f = forces[c * per..c * per + chunk.len()].iter().map(|r| r[k]).fold(0.0f64, |a, f| if f.abs() > a.abs() { f } else { a });
            cells.push(Rectangle::new([(ta, k as f64 + 0.5), (tb, k as f64 + 1.5)], colour(f).filled()));
        }
    }
    chart.draw_series(cells).map_err(|x| e(&x))?;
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
