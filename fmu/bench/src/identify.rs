//! `railfmu identify SERIES.csv --column NAME`: the frequency characteristics and the
//! one-degree-of-freedom identification of 10.3 on a recorded series (the analysis of
//! `railfmu bench frf`, on a user's own measurement).

use std::path::{Path, PathBuf};

use clap::{Arg, ArgAction, ArgMatches, Command};
use railfmu::certify::{wedge_drop, Report};
use serde_json::{json, Map, Value};

use crate::{number, out_arg};

/// The analysis settings both commands take.
pub fn analysis_args() -> Vec<Arg> {
    vec![
        number("cut", "Uses the record up to where it stays within this share of its maximum (10.3: 0.05) [default: 0, the whole record]"),
        Arg::new("points")
            .long("points")
            .value_name("N")
            .value_parser(clap::value_parser!(usize))
            .help("Least number of transform points, padded to a power of two (default 16384)"),
        number("min-level", "Lists resonances of at least this share of the largest amplitude (default 0.05)"),
    ]
}

pub fn analysis(m: &ArgMatches) -> wedge_drop::Analysis {
    let mut a = wedge_drop::Analysis::default();
    a.cut = m.get_one::<f64>("cut").copied().unwrap_or(a.cut);
    a.points = m.get_one::<usize>("points").copied().unwrap_or(a.points);
    a.min_level = m.get_one::<f64>("min-level").copied().unwrap_or(a.min_level);
    // Checked where it is used: by the drop test before it runs, by the analysis.
    a
}

pub fn command() -> Command {
    Command::new("identify")
        .about("Natural frequencies and damping of a recorded transient by the frequency-response method of 10.3")
        .arg(
            Arg::new("series")
                .required(true)
                .value_name("SERIES.csv")
                .value_parser(clap::value_parser!(PathBuf))
                .help("CSV file with a header row"),
        )
        .arg(Arg::new("column").long("column").required(true).value_name("NAME").help("The column to analyse"))
        .arg(number("dt", "Sample interval [s] [default: from the `time` column, which must be uniform]"))
        .arg(Arg::new("json").long("json").action(ArgAction::SetTrue).help("One JSON object on stdout instead of the table"))
        .arg(out_arg("Results folder [default: target/identify/<file stem>]"))
        .args(analysis_args())
}

/// The column `name` and the sample interval, from the CSV file.
fn read_series(path: &Path, name: &str, dt: Option<f64>) -> Result<(Vec<f64>, f64), String> {
    let shown = path.display();
    let mut r = csv::ReaderBuilder::new().trim(csv::Trim::All).from_path(path).map_err(|e| format!("{shown}: {e}"))?;
    let headers: Vec<String> = r.headers().map_err(|e| format!("{shown}: {e}"))?.iter().map(str::to_string).collect();
    let col = headers.iter().position(|h| h == name).ok_or_else(|| {
        format!("{shown}: no column `{name}` (the columns are {})", headers.iter().map(|h| format!("`{h}`")).collect::<Vec<_>>().join(", "))
    })?;
    let time = ["time", "t", "Time"].iter().find_map(|t| headers.iter().position(|h| h == t)).filter(|&i| i != col);
    if dt.is_none() && time.is_none() {
        return Err(format!("{shown}: no `time` column: give the sample interval with --dt"));
    }
    let (mut x, mut t) = (vec![], vec![]);
    for (i, rec) in r.records().enumerate() {
        let rec = rec.map_err(|e| format!("{shown}: {e}"))?;
        let value = |c: usize| -> Result<f64, String> {
            let cell = rec.get(c).unwrap_or("");
            cell.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("{shown}: row {} column `{}`: `{cell}` is not a finite number", i + 2, headers[c]))
        };
        x.push(value(col)?);
        if let (None, Some(tc)) = (dt, time) {
            t.push(value(tc)?);
        }
    }
    let dt = match dt {
        Some(d) if d > 0.0 && d.is_finite() => d,
        Some(d) => return Err(format!("--dt {d}: must be > 0 s")),
        None => {
            if t.len() < 2 {
                return Err(format!("{shown}: {} rows: too few to tell the sample interval", t.len()));
            }
            let d = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
            if d.is_nan() || d <= 0.0 {
                return Err(format!("{shown}: the time column does not increase"));
            }
            if let Some(k) = (1..t.len()).find(|&k| ((t[k] - t[k - 1]) - d).abs() > 1e-6 * d) {
                return Err(format!(
                    "{shown}: the time steps are not uniform (row {}: step {:e} s against the mean {d:e} s); resample the series or give --dt",
                    k + 2,
                    t[k] - t[k - 1]
                ));
            }
            d
        }
    };
    Ok((x, dt))
}

pub fn run(m: &ArgMatches) -> Result<(), String> {
    let path = m.get_one::<PathBuf>("series").expect("required");
    let name = m.get_one::<String>("column").expect("required");
    let a = analysis(m);
    let (x, dt) = read_series(path, name, m.get_one::<f64>("dt").copied())?;
    let stem = path.file_stem().map_or("series".into(), |s| s.to_string_lossy().to_string());
    let out = m.get_one::<PathBuf>("out").cloned().unwrap_or_else(|| PathBuf::from("target/identify").join(&stem));
    crate::check_out(&out)?;
    let mut report =
        Report::new("identify", "Frequency characteristics and damping identification (10.3)", &stem, &path.display().to_string());
    report.setting("column", name);
    report.setting("sample interval [s]", dt);
    let list = wedge_drop::analyse(&mut report, &x, dt, &a, name)?;
    crate::write_folder(&out, |dir| crate::write(&mut report, dir, Map::new()))?;
    let opt = |o: Option<f64>| o.map_or(Value::Null, |v| json!(v));
    if m.get_flag("json") {
        let resonances: Vec<Value> = list
            .iter()
            .map(|r| json!({ "f_r": r.f_r, "f_a": opt(r.f_a), "k_a": opt(r.k_a), "f_im": opt(r.f_im), "k_im": opt(r.k_im), "h": opt(r.h), "A": r.a_r }))
            .collect();
        let v = json!({ "series": path.display().to_string(), "column": name, "dt": dt, "out": out.display().to_string(), "resonances": resonances });
        println!("{v}");
    } else {
        let cell = |o: Option<f64>| o.map_or("*".to_string(), |v| format!("{v:.4}"));
        println!("{:>9} {:>9} {:>9} {:>9} {:>9} {:>11} {:>9}", "f_r Hz", "f_a Hz", "f_im Hz", "k_a 1/s", "k_im 1/s", "A(f_r)", "h 1/s");
        for r in &list {
            println!(
                "{:>9.4} {:>9} {:>9} {:>9} {:>9} {:>11.4e} {:>9}",
                r.f_r,
                cell(r.f_a),
                cell(r.f_im),
                cell(r.k_a),
                cell(r.k_im),
                r.a_r,
                cell(r.h)
            );
        }
        println!("written to {}", out.display());
    }
    Ok(())
}
