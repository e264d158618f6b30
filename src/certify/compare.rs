//! Comparisons between tools, for certification (issue 15, "`railfmu compare`"): the
//! same procedure's reports of two FMUs side by side (for example ours and another
//! tool's export of the same gear), or one FMU replayed on another tool's FMI Cross-Check
//! result files. Every figure and every recorded series is set against the other with
//! its difference and a verdict against a relative tolerance.
//!
//! A figure is within the tolerance when |B − A| ≤ tol·max(|A|, |B|) or below the last
//! digit the reports show (1e-6 in the display unit: a stroke change of 1e-13 mm against
//! 0 is no difference), or when neither side determines it; one side determining it and
//! the other not is a difference. A
//! series (a trace of the reports, or an output of the Cross-Check run) is within when
//! its largest difference, B taken at A's points by linear interpolation, is at most
//! tol times the largest |A|.

use super::{Device, Plot, Report, Series, Table};

/// The last digit a report shows, in display units: differences below it are none.
const SHOWN: f64 = 1e-6;

/// One figure of both reports.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureRow {
    pub key: String,
    pub label: String,
    /// Display unit; the values below are in it.
    pub display: String,
    pub a: f64,
    pub b: f64,
    pub within: bool,
}

impl FigureRow {
    pub fn difference(&self) -> f64 {
        self.b - self.a
    }
    /// |B − A| / max(|A|, |B|) (0 for two zeros, NaN where a side is undetermined).
    pub fn relative(&self) -> f64 {
        let scale = self.a.abs().max(self.b.abs());
        if scale == 0.0 {
            0.0
        } else {
            self.difference().abs() / scale
        }
    }
}

/// One series of both sides: its largest difference and where it occurs.
#[derive(Clone, Debug, PartialEq)]
pub struct SeriesRow {
    pub series: String,
    pub column: String,
    pub largest: f64,
    /// The abscissa (time) of the largest difference, and the largest |A| (the scale).
    pub at: f64,
    pub scale: f64,
    pub within: bool,
}

impl SeriesRow {
    pub fn relative(&self) -> f64 {
        if self.scale == 0.0 {
            if self.largest == 0.0 {
                0.0
            } else {
                f64::INFINITY
            }
        } else {
            self.largest / self.scale
        }
    }
}

/// A comparison, with everything its report shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Comparison {
    pub title: String,
    /// What A and B are (FMU paths, or the Cross-Check folder).
    pub a: String,
    pub b: String,
    pub tolerance: f64,
    pub settings: Vec<(String, String)>,
    pub figures: Vec<FigureRow>,
    pub series: Vec<SeriesRow>,
    pub plots: Vec<Plot>,
    pub notes: Vec<String>,
}

impl Comparison {
    /// Whether every figure and series is within the tolerance.
    pub fn passed(&self) -> bool {
        self.figures.iter().all(|f| f.within) && self.series.iter().all(|s| s.within)
    }

    /// The largest relative difference of a determined figure or of a series.
    pub fn worst(&self) -> f64 {
        let figures = self.figures.iter().map(FigureRow::relative).filter(|r| r.is_finite());
        figures.chain(self.series.iter().map(SeriesRow::relative)).fold(0.0, f64::max)
    }

    /// The comparison as Markdown.
    pub fn markdown(&self) -> String {
        let num = |x: f64| {
            if x.is_nan() {
                "not determined".to_string()
            } else {
                format!("{x:.6}").trim_end_matches('0').trim_end_matches('.').to_string()
            }
        };
        let mark = |w: bool| if w { "yes" } else { "**no**" };
        let mut s =
            format!("# {}\n\n- A: `{}`\n- B: `{}`\n- tolerance: {} % (relative)\n", self.title, self.a, self.b, self.tolerance * 100.0);
        for (n, v) in &self.settings {
            s.push_str(&format!("- {n}: {v}\n"));
        }
        let verdict = if self.passed() { "PASS" } else { "FAIL" };
        s.push_str(&format!(
            "\n## Verdict: {verdict}\n\n{} of {} figures and {} of {} series within {} %; the largest relative difference {:.3e}.\n",
            self.figures.iter().filter(|f| f.within).count(),
            self.figures.len(),
            self.series.iter().filter(|f| f.within).count(),
            self.series.len(),
            self.tolerance * 100.0,
            self.worst()
        ));
        if !self.figures.is_empty() {
            s.push_str("\n## Figures\n\n| quantity | A | B | B − A | relative | unit | within |\n|---|---|---|---|---|---|---|\n");
            for f in &self.figures {
                s.push_str(&format!(
                    "| {} | {} | {} | {} | {} | {} | {} |\n",
                    f.label,
                    num(f.a),
                    num(f.b),
                    num(f.difference()),
                    if f.relative().is_nan() { "-".into() } else { format!("{:.2e}", f.relative()) },
                    f.display,
                    mark(f.within)
                ));
            }
        }
        if !self.series.is_empty() {
            s.push_str("\n## Series\n\n| series | quantity | largest difference | at | largest A | relative | within |\n|---|---|---|---|---|---|---|\n");
            for r in &self.series {
                s.push_str(&format!(
                    "| {} | {} | {:.4e} | {:.6} | {:.4e} | {:.2e} | {} |\n",
                    r.series,
                    r.column,
                    r.largest,
                    r.at,
                    r.scale,
                    r.relative(),
                    mark(r.within)
                ));
            }
        }
        s.push_str(&super::report::plots_and_notes(&self.plots, &self.notes));
        s
    }
}

fn check_tolerance(tolerance: f64) -> Result<(), String> {
    if tolerance > 0.0 && tolerance < 1.0 {
        Ok(())
    } else {
        Err(format!("--tolerance = {tolerance}: a relative tolerance between 0 and 1"))
    }
}

/// The same procedure's reports of two FMUs, side by side.
pub fn reports(a: &Report, b: &Report, tolerance: f64) -> Result<Comparison, String> {
    check_tolerance(tolerance)?;
    if a.procedure != b.procedure {
        return Err(format!("the reports are of different procedures: {} and {}", a.procedure, b.procedure));
    }
    let mut c = Comparison {
        title: format!("{}: {} against {}", a.title, a.model, b.model),
        a: a.fmu.clone(),
        b: b.fmu.clone(),
        tolerance,
        ..Default::default()
    };
    for (n, v) in &a.settings {
        match b.settings.iter().find(|(m, _)| m == n) {
            Some((_, w)) if w != v => c.settings.push((n.clone(), format!("A {v}, B {w}"))),
            _ => {}
        }
    }
    for f in &a.figures {
        let Some(g) = b.figures.iter().find(|g| g.key == f.key) else {
            c.notes.push(format!("{}: only A reports it", f.label));
            continue;
        };
        let (x, y) = (f.shown(), g.shown());
        let within = match (x.is_nan(), y.is_nan()) {
            (true, true) => true,
            (false, false) => (y - x).abs() <= (tolerance * x.abs().max(y.abs())).max(SHOWN),
            _ => false,
        };
        c.figures.push(FigureRow { key: f.key.clone(), label: f.label.clone(), display: f.display.to_string(), a: x, b: y, within });
    }
    for g in b.figures.iter().filter(|g| a.figures.iter().all(|f| f.key != g.key)) {
        c.notes.push(format!("{}: only B reports it", g.label));
    }
    for t in &a.traces {
        match b.traces.iter().find(|u| u.name == t.name) {
            Some(u) => c.series.extend(series_rows(t, u, tolerance, &mut c.notes)),
            None => c.notes.push(format!("series {}: only A records it", t.name)),
        }
    }
    for p in &a.plots {
        if let Some(q) = b.plots.iter().find(|q| q.file == p.file) {
            c.plots.push(overlay(p, q));
        }
    }
    Ok(c)
}

/// Both plots in one: A's curves, then B's, each labelled with its side.
fn overlay(a: &Plot, b: &Plot) -> Plot {
    let side = |s: &Series, label: &str| Series { label: format!("{label}: {}", s.label), ..s.clone() };
    let mut p = Plot { file: format!("compare_{}", a.file), ..a.clone() };
    p.series = a.series.iter().map(|s| side(s, "A")).chain(b.series.iter().map(|s| side(s, "B"))).collect();
    p
}

/// The columns two tables share, beyond the first (the abscissa): row by row where both
/// have the same abscissae (a loop of force against stroke goes back on itself), else at
/// A's points with B interpolated (both abscissae rising: times).
fn series_rows(a: &Table, b: &Table, tolerance: f64, notes: &mut Vec<String>) -> Vec<SeriesRow> {
    // A series the two sides cannot set against each other is a difference, not a pass.
    let differs = |column: &str, why: String, notes: &mut Vec<String>| {
        notes.push(format!("series {} {column}: {why}", a.name));
        SeriesRow { series: a.name.clone(), column: column.into(), largest: f64::INFINITY, at: f64::NAN, scale: 0.0, within: false }
    };
    if a.columns.is_empty() || a.columns.first() != b.columns.first() {
        return vec![differs("", "the two sides have different abscissae".into(), notes)];
    }
    // Abscissae that differ by rounding (times summed step by step, or as start + k·h)
    // are the same points.
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1.0);
    let same_points = a.rows.len() == b.rows.len() && a.rows.iter().zip(&b.rows).all(|(x, y)| close(x[0], y[0]));
    let rising = |t: &Table| t.rows.windows(2).all(|w| w[1][0] > w[0][0]);
    if !(same_points || (rising(a) && rising(b))) {
        let why = format!("{} and {} points on abscissae neither the same nor rising on both sides", a.rows.len(), b.rows.len());
        return vec![differs("", why, notes)];
    }
    let mut rows = vec![];
    for (i, column) in a.columns.iter().enumerate().skip(1) {
        let Some(j) = b.columns.iter().position(|c| c == column) else {
            rows.push(differs(column, "only A has it".into(), notes));
            continue;
        };
        let line: Vec<(f64, f64)> = b.rows.iter().map(|r| (r[0], r[j])).filter(|p| p.1.is_finite()).collect();
        let (mut largest, mut at, mut scale, mut compared, mut wanted) = (0.0f64, f64::NAN, 0.0f64, 0usize, 0usize);
        // B's segment for A's point: a cursor, both abscissae rising (or the same row).
        let mut seg = 0usize;
        for (k, r) in a.rows.iter().enumerate().filter(|(_, r)| r[i].is_finite()) {
            wanted += 1;
            let y = if same_points {
                Some(b.rows[k][j]).filter(|y| y.is_finite())
            } else {
                while seg + 2 < line.len() && line[seg + 1].0 < r[0] {
                    seg += 1;
                }
                match (line.get(seg), line.get(seg + 1)) {
                    (Some(p0), _) if close(p0.0, r[0]) => Some(p0.1),
                    (_, Some(p1)) if close(p1.0, r[0]) => Some(p1.1),
                    (Some(p0), Some(p1)) if p0.0 <= r[0] && r[0] <= p1.0 => {
                        Some(if p1.0 == p0.0 { p0.1 } else { p0.1 + (p1.1 - p0.1) * (r[0] - p0.0) / (p1.0 - p0.0) })
                    }
                    _ => None,
                }
            };
            let Some(y) = y else { continue };
            compared += 1;
            scale = scale.max(r[i].abs());
            if (y - r[i]).abs() > largest || at.is_nan() {
                (largest, at) = ((y - r[i]).abs(), r[0]);
            }
        }
        if compared < wanted {
            rows.push(differs(column, format!("B covers {compared} of A's {wanted} points"), notes));
            continue;
        }
        rows.push(SeriesRow { series: a.name.clone(), column: column.clone(), largest, at, scale, within: largest <= tolerance * scale });
    }
    rows
}

/// `device` replayed on another tool's FMI Cross-Check files: the inputs (`time` and
/// the FMU's input names) set at each communication point, the step taken to the next,
/// and the outputs the reference has (`time` and output names) compared there. The
/// outputs at the first point are those at the first inputs; at every later point those
/// right after the step that ends there (the layout `railfmu bench` writes and fmpy's
/// `simulate_fmu` produces).
pub fn crosscheck(device: &Device, inputs: &Table, reference: &Table, tolerance: f64, origin: &str) -> Result<Comparison, String> {
    check_tolerance(tolerance)?;
    let named = |t: &Table, what: &str, causality: &str| -> Result<Vec<(usize, u32)>, String> {
        if t.columns.first().map(String::as_str) != Some("time") {
            return Err(format!("the {what} file's first column must be `time`"));
        }
        let mut out = vec![];
        for (i, c) in t.columns.iter().enumerate().skip(1) {
            match device.var(c) {
                Some(v) if v.causality == causality && v.kind == "Real" => out.push((i, v.vr)),
                Some(v) => {
                    return Err(format!(
                        "{what} column `{c}`: {} has it as a {} {}, not a Real {causality}",
                        device.model, v.causality, v.kind
                    ))
                }
                None => return Err(format!("{what} column `{c}`: {} has no such variable", device.model)),
            }
        }
        Ok(out)
    };
    let ins = named(inputs, "input", "input")?;
    let outs = named(reference, "reference", "output")?;
    if inputs.rows.len() < 2 || reference.rows.is_empty() {
        return Err("the input file needs at least two time points and the reference one".into());
    }
    if inputs.rows.iter().flatten().chain(reference.rows.iter().flatten()).any(|x| !x.is_finite())
        || inputs.rows.windows(2).any(|w| w[1][0] <= w[0][0])
    {
        return Err("the input and reference files must hold finite numbers, the input times rising".into());
    }
    let row0 = &inputs.rows[0];
    let start: Vec<(u32, f64)> = ins.iter().map(|&(i, vr)| (vr, row0[i])).collect();
    let mut s = device.instance_with("compare", &start)?;
    let out_vrs: Vec<u32> = outs.iter().map(|o| o.1).collect();
    let mut got = Table::new("outputs", &reference.columns.iter().map(String::as_str).collect::<Vec<_>>());
    let mut read = |s: &mut crate::import::Slave, t: f64| -> Result<(), String> {
        let (st, y) = s.get_real(&out_vrs)?;
        s.check(st, "fmi2GetReal")?;
        let mut row = vec![t];
        row.extend(y);
        got.rows.push(row);
        Ok(())
    };
    read(&mut s, row0[0])?;
    for w in inputs.rows.windows(2) {
        let (t, next) = (w[0][0], w[1][0]);
        let values: Vec<f64> = ins.iter().map(|&(i, _)| w[0][i]).collect();
        let vrs: Vec<u32> = ins.iter().map(|o| o.1).collect();
        let st = s.set_real(&vrs, &values)?;
        s.check(st, "fmi2SetReal")?;
        let st = s.do_step(t, next - t)?;
        s.check(st, &format!("fmi2DoStep at t = {t} s"))?;
        read(&mut s, next)?;
    }
    let mut c = Comparison {
        title: format!("{} against Cross-Check results", device.model),
        a: origin.to_string(),
        b: device.path.display().to_string(),
        tolerance,
        ..Default::default()
    };
    c.settings.push((
        "communication points".into(),
        format!("{} from {} s to {} s", inputs.rows.len(), row0[0], inputs.rows.last().expect("two rows")[0]),
    ));
    for (n, v) in &device.sets {
        c.settings.push((format!("parameter {n}"), v.to_string()));
    }
    let reference = Table { name: "Cross-Check".into(), ..reference.clone() };
    let got = Table { name: "Cross-Check".into(), ..got };
    c.series = series_rows(&reference, &got, tolerance, &mut c.notes);
    for (i, column) in reference.columns.iter().enumerate().skip(1) {
        let line = |t: &Table, label: &str| Series {
            label: format!("{label}: {column}"),
            points: t.rows.iter().map(|r| (r[0], r[i])).collect(),
            dots: false,
        };
        c.plots.push(Plot {
            file: format!("compare_{}.png", column.chars().map(|ch| if ch.is_ascii_alphanumeric() { ch } else { '_' }).collect::<String>()),
            title: format!("{column}: reference (A) and {} (B)", device.model),
            x_label: "time [s]".into(),
            y_label: column.clone(),
            series: vec![line(&reference, "A"), line(&got, "B")],
        });
    }
    Ok(c)
}
