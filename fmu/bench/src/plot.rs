//! PNG plots of the damper bench: the power characteristic P(V) and the working
//! diagrams P(S). Text needs a TrueType font: DejaVu Sans (Debian's fonts-dejavu-core)
//! or the file named by RAILFMU_FONT.

use std::path::Path;

use plotters::prelude::*;
use railfmu::bench::RateResult;

const COLORS: [RGBColor; 6] = [RGBColor(0, 90, 181), RGBColor(220, 50, 32), RGBColor(0, 140, 70), RGBColor(120, 60, 160), RGBColor(230, 120, 0), RGBColor(90, 90, 90)];

/// Registers a font for the labels; false if none is found.
pub fn register_font() -> bool {
    let path = std::env::var("RAILFMU_FONT").unwrap_or_else(|_| "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf".into());
    match std::fs::read(path) {
        Ok(bytes) => plotters::style::register_font("sans-serif", FontStyle::Normal, Box::leak(bytes.into_boxed_slice())).is_ok(),
        Err(_) => false,
    }
}

fn label(r: &RateResult) -> String {
    match r.t_oil {
        Some(t) => format!("V = {} m/s, {:.0} °C", r.rate, t - 273.15),
        None => format!("V = {} m/s", r.rate),
    }
}

/// P(V): the first method's curves (mean of acceleration and deceleration zones) for
/// both strokes at every control rate, and the second method's points.
pub fn power_characteristic(results: &[RateResult], path: &Path) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let v_max = results.iter().map(|r| r.rate).fold(0.0, f64::max) * 1.05;
    let p_max = results.iter().map(|r| r.p_extension.abs().max(r.p_compression.abs())).fold(0.0, f64::max) * 1.1e-3;
    let mut chart = ChartBuilder::on(&root)
        .caption("Power characteristic P(V) (10.1.1)", ("sans-serif", 24))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(65)
        .build_cartesian_2d(0.0..v_max, -p_max..p_max)
        .map_err(|x| e(&x))?;
    chart.configure_mesh().x_desc("rate V, m/s").y_desc("resistance force P, kN (extension > 0)").draw().map_err(|x| e(&x))?;
    for (r, c) in results.iter().zip(COLORS.iter().cycle()) {
        let ext: Vec<(f64, f64)> = r.pv.iter().map(|p| (p.0, p.1 * 1e-3)).collect();
        let comp: Vec<(f64, f64)> = r.pv.iter().map(|p| (p.0, p.2 * 1e-3)).collect();
        chart.draw_series(LineSeries::new(ext, c.stroke_width(2))).map_err(|x| e(&x))?.label(label(r)).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart.draw_series(LineSeries::new(comp, c.stroke_width(2))).map_err(|x| e(&x))?;
        let dots = [(r.rate, r.p_extension * 1e-3), (r.rate, r.p_compression * 1e-3)];
        chart.draw_series(dots.iter().map(|&p| Circle::new(p, 5, c.filled()))).map_err(|x| e(&x))?;
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(|x| e(&x))?;
    root.present().map_err(|x| e(&x))
}

/// P(S): the working diagram of every control rate, with its area.
pub fn working_diagrams(results: &[RateResult], path: &Path) -> Result<(), String> {
    let e = |e: &dyn std::fmt::Display| e.to_string();
    let root = BitMapBackend::new(path, (900, 600)).into_drawing_area();
    root.fill(&WHITE).map_err(|x| e(&x))?;
    let s_max = results.iter().flat_map(|r| r.cycle.iter().map(|c| c.1.abs())).fold(0.0, f64::max) * 1.05e3;
    let p_max = results.iter().flat_map(|r| r.cycle.iter().map(|c| c.3.abs())).fold(0.0, f64::max) * 1.1e-3;
    let mut chart = ChartBuilder::on(&root)
        .caption("Working diagrams P(S) (10.1.1)", ("sans-serif", 24))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(65)
        .build_cartesian_2d(-s_max..s_max, -p_max..p_max)
        .map_err(|x| e(&x))?;
    chart.configure_mesh().x_desc("extension S, mm").y_desc("resistance force P, kN").draw().map_err(|x| e(&x))?;
    for (r, c) in results.iter().zip(COLORS.iter().cycle()) {
        let pts: Vec<(f64, f64)> = r.cycle.iter().map(|p| (p.1 * 1e3, p.3 * 1e-3)).collect();
        chart
            .draw_series(LineSeries::new(pts, c.stroke_width(2)))
            .map_err(|x| e(&x))?
            .label(format!("{}: area {:.1} J", label(r), r.area))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(|x| e(&x))?;
    root.present().map_err(|x| e(&x))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plots_are_png_files() {
        if !register_font() {
            eprintln!("no font: plots not tested");
            return;
        }
        // A synthetic quadratic damper at two rates.
        let result = |rate: f64| {
            let (a, w) = (0.025, rate / 0.025);
            let cycle: Vec<_> = (0..200)
                .map(|k| {
                    let t = k as f64 * 2.0 * std::f64::consts::PI / w / 200.0;
                    let v = a * w * (w * t).cos();
                    (t, a * (w * t).sin(), v, 1e5 * v * v.abs())
                })
                .collect();
            RateResult { rate, cycle, p_extension: 1e5 * rate * rate, p_compression: -1e5 * rate * rate, area: 1.0, pv: vec![(rate / 2.0, 1e5 * rate * rate / 4.0, -1e5 * rate * rate / 4.0), (rate, 1e5 * rate * rate, -1e5 * rate * rate)], t_oil: Some(293.15) }
        };
        let results = [result(0.15), result(0.3)];
        let dir = std::env::temp_dir().join(format!("railfmu-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        power_characteristic(&results, &dir.join("pv.png")).unwrap();
        working_diagrams(&results, &dir.join("ps.png")).unwrap();
        for f in ["pv.png", "ps.png"] {
            let bytes = std::fs::read(dir.join(f)).unwrap();
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{f} is a PNG");
            assert!(bytes.len() > 10_000, "{f} has content");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}
