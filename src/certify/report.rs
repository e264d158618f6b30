//! What a procedure hands back: plain data, written out by the `railfmu bench` command
//! as report.md, results.json, CSV files, PNG plots and the FMI Cross-Check files.

/// One figure of the report, in SI units, with the monograph's display unit.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Key in results.json.
    pub key: String,
    pub label: String,
    /// SI value (NaN: not determined).
    pub value: f64,
    pub unit: &'static str,
    /// Display unit and factor: shown as value·factor.
    pub display: &'static str,
    pub factor: f64,
    /// Added after the factor (temperatures in degC: −273.15).
    pub offset: f64,
    /// Why the value is not determined (with a NaN value; empty: not reached).
    pub reason: String,
}

impl Figure {
    /// The value in its display unit.
    pub fn shown(&self) -> f64 {
        self.value * self.factor + self.offset
    }

    /// What to print for a value that is not determined.
    pub fn missing(&self) -> &str {
        if self.reason.is_empty() {
            "not reached"
        } else {
            "not determined"
        }
    }
}

/// A table of numbers (CSV, and in results.json).
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub name: String,
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    pub fn new(name: &str, columns: &[&str]) -> Table {
        Table { name: name.to_string(), columns: columns.iter().map(|c| c.to_string()).collect(), rows: vec![] }
    }

    /// The table as CSV, full precision.
    pub fn csv(&self) -> String {
        let mut s = self.columns.iter().map(|c| format!("\"{c}\"")).collect::<Vec<_>>().join(",");
        s.push('\n');
        for r in &self.rows {
            s.push_str(&r.iter().map(|x| if x.is_nan() { String::new() } else { format!("{x:e}") }).collect::<Vec<_>>().join(","));
            s.push('\n');
        }
        s
    }

    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// One curve of a plot.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
    /// Markers instead of a line.
    pub dots: bool,
}

/// A plot, in display units already.
#[derive(Clone, Debug, PartialEq)]
pub struct Plot {
    /// File name (PNG).
    pub file: String,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

/// The FMI Cross-Check files of one run: `<Model>_in.csv`, `<Model>_ref.csv`,
/// `<Model>_ref.opt`.
#[derive(Clone, Debug, PartialEq)]
pub struct CrossCheck {
    pub model: String,
    pub inputs: Table,
    pub reference: Table,
    pub step: f64,
    pub stop: f64,
}

impl CrossCheck {
    pub fn opt(&self) -> String {
        let start = self.inputs.rows.first().map_or(0.0, |r| r[0]);
        format!("StartTime,{start:e}\nStopTime,{:e}\nStepSize,{:e}\nRelTol,1e-6\n", self.stop, self.step)
    }
}

/// A criterion on one figure of a report: bounds in the figure's SI unit, and where the
/// criterion comes from.
#[derive(Clone, Debug, PartialEq)]
pub struct Criterion {
    pub key: String,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub source: String,
}

/// A figure judged against its criterion; `passed` is None where the figure is not
/// determined (or the report has no such figure), with the reason in `why`.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    pub criterion: Criterion,
    pub label: String,
    pub value: f64,
    pub passed: Option<bool>,
    pub why: String,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    /// Procedure key (static, drop-hammer, collision, damper, endurance).
    pub procedure: String,
    pub title: String,
    /// The FMU's model identifier and path.
    pub model: String,
    pub fmu: String,
    /// Bench settings: (name, value as text).
    pub settings: Vec<(String, String)>,
    pub figures: Vec<Figure>,
    /// Result tables (CSV and in the report).
    pub tables: Vec<Table>,
    /// Time series (CSV only).
    pub traces: Vec<Table>,
    pub plots: Vec<Plot>,
    pub notes: Vec<String>,
    pub crosscheck: Option<CrossCheck>,
    /// The figures judged against their criteria ([`Report::judge`]), and the reasons
    /// why the run as a whole cannot be judged (a programme the standard does not
    /// prescribe): with any, there is no overall verdict.
    pub verdicts: Vec<Verdict>,
    pub no_verdict: Vec<String>,
    /// Parameter settings of the FMU under test (for the cross-check replay).
    pub parameters: Vec<(String, f64)>,
    /// Files written beside the report: (name, bytes), such as a specimen's FMU state.
    pub files: Vec<(String, Vec<u8>)>,
}

impl Report {
    pub fn new(procedure: &str, title: &str, model: &str, fmu: &str) -> Report {
        Report { procedure: procedure.into(), title: title.into(), model: model.into(), fmu: fmu.into(), ..Default::default() }
    }

    pub fn setting(&mut self, name: &str, value: impl std::fmt::Display) {
        self.settings.push((name.into(), value.to_string()));
    }

    pub fn figure(&mut self, key: &str, label: &str, value: f64, unit: &'static str, display: &'static str, factor: f64) {
        self.figures.push(Figure {
            key: key.into(),
            label: label.into(),
            value,
            unit,
            display,
            factor,
            offset: 0.0,
            reason: String::new(),
        });
    }

    /// A figure that the procedure cannot determine, with the reason (also a note).
    pub fn undetermined(&mut self, key: &str, label: &str, unit: &'static str, display: &'static str, factor: f64, reason: &str) {
        self.figure(key, label, f64::NAN, unit, display, factor);
        self.figures.last_mut().expect("just pushed").reason = reason.into();
        self.notes.push(format!("{label}: not determined, {reason}."));
    }

    /// A temperature [K], shown in degC.
    pub fn temperature(&mut self, key: &str, label: &str, value: f64) {
        self.figures.push(Figure {
            key: key.into(),
            label: label.into(),
            value,
            unit: "K",
            display: "degC",
            factor: 1.0,
            offset: -273.15,
            reason: String::new(),
        });
    }

    /// Judges the figures against `criteria` (replacing earlier verdicts).
    pub fn judge(&mut self, criteria: &[Criterion]) {
        self.verdicts = criteria
            .iter()
            .map(|c| {
                let Some(f) = self.figures.iter().find(|f| f.key == c.key) else {
                    return Verdict {
                        criterion: c.clone(),
                        label: c.key.clone(),
                        value: f64::NAN,
                        passed: None,
                        why: "no such figure in this report".into(),
                    };
                };
                let (v, label) = (f.value, f.label.clone());
                if v.is_nan() {
                    let why = if f.reason.is_empty() { "not determined".to_string() } else { format!("not determined: {}", f.reason) };
                    return Verdict { criterion: c.clone(), label, value: v, passed: None, why };
                }
                let passed = c.min.is_none_or(|m| v >= m) && c.max.is_none_or(|m| v <= m);
                Verdict { criterion: c.clone(), label, value: v, passed: Some(passed), why: String::new() }
            })
            .collect();
    }

    /// The overall verdict: None without criteria, with a figure not determined, or with
    /// a reason the run cannot be judged; else whether every criterion holds.
    pub fn passed(&self) -> Option<bool> {
        if self.verdicts.is_empty() || !self.no_verdict.is_empty() {
            return None;
        }
        if self.verdicts.iter().any(|v| v.passed == Some(false)) {
            return Some(false);
        }
        self.verdicts.iter().all(|v| v.passed == Some(true)).then_some(true)
    }

    pub fn get(&self, key: &str) -> Option<f64> {
        self.figures.iter().find(|f| f.key == key).map(|f| f.value)
    }

    pub fn table(&self, name: &str) -> Option<&Table> {
        self.tables.iter().find(|t| t.name == name)
    }

    /// The verdict section: the overall verdict and each criterion (values in the
    /// figures' display units).
    fn verdict_markdown(&self) -> String {
        if self.verdicts.is_empty() && self.no_verdict.is_empty() {
            return "\n## Verdict: none\n\nNo criterion for this procedure (the monograph states none; `--limits FILE` gives a standard's).\n".into();
        }
        let overall = match self.passed() {
            Some(true) => "PASS",
            Some(false) => "FAIL",
            None => "none",
        };
        let mut s = format!("\n## Verdict: {overall}\n\n");
        for n in &self.no_verdict {
            s.push_str(&format!("No verdict: {n}.\n\n"));
        }
        s.push_str("| criterion | value | bounds | source | met |\n|---|---|---|---|---|\n");
        for v in &self.verdicts {
            let f = self.figures.iter().find(|f| f.key == v.criterion.key);
            let shown = |x: f64| f.map_or(x, |f| x * f.factor + f.offset);
            let unit = f.map_or("", |f| f.display);
            let bound = |b: Option<f64>, op: &str| b.map(|x| format!("{op} {:.4} {unit}", shown(x)));
            let bounds = [bound(v.criterion.min, "≥"), bound(v.criterion.max, "≤")].into_iter().flatten().collect::<Vec<_>>().join(", ");
            let met = match v.passed {
                Some(true) => "yes".to_string(),
                Some(false) => "**no**".to_string(),
                None => v.why.clone(),
            };
            let value = if v.value.is_nan() { "-".into() } else { format!("{:.4} {unit}", shown(v.value)) };
            s.push_str(&format!("| {} | {value} | {bounds} | {} | {met} |\n", v.label, v.criterion.source));
        }
        s
    }

    /// The report as Markdown.
    pub fn markdown(&self) -> String {
        let mut s = format!("# {}\n\nFMU: `{}` ({})\n\n## Settings\n\n", self.title, self.fmu, self.model);
        for (n, v) in &self.settings {
            s.push_str(&format!("- {n}: {v}\n"));
        }
        s.push_str("\n## Results\n\n| quantity | value | unit |\n|---|---|---|\n");
        for f in &self.figures {
            let v = if f.value.is_nan() {
                f.missing().to_string()
            } else {
                format!("{:.4}", f.shown()).trim_end_matches('0').trim_end_matches('.').to_string()
            };
            s.push_str(&format!("| {} | {} | {} |\n", f.label, v, f.display));
        }
        s.push_str(&self.verdict_markdown());
        for t in &self.tables {
            s.push_str(&format!("\n### {}\n\n| {} |\n|{}\n", t.name, t.columns.join(" | "), "---|".repeat(t.columns.len())));
            for r in &t.rows {
                s.push_str(&format!(
                    "| {} |\n",
                    r.iter().map(|x| if x.is_nan() { "-".into() } else { format!("{x:.5}") }).collect::<Vec<_>>().join(" | ")
                ));
            }
        }
        s.push_str(&plots_and_notes(&self.plots, &self.notes));
        s
    }
}

/// The Markdown sections of a report's plots and notes (none where empty).
pub fn plots_and_notes(plots: &[Plot], notes: &[String]) -> String {
    let mut s = String::new();
    if !plots.is_empty() {
        s.push_str("\n## Plots\n\n");
        for p in plots {
            s.push_str(&format!("![{}]({})\n\n", p.title, p.file));
        }
    }
    if !notes.is_empty() {
        s.push_str("\n## Notes\n\n");
        for n in notes {
            s.push_str(&format!("- {n}\n"));
        }
    }
    s
}
