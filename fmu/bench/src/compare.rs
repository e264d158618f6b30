//! `railfmu compare`: the same procedure on two FMUs, or one FMU against another tool's
//! FMI Cross-Check result files, with every figure and series side by side and a verdict
//! (library: `railfmu::certify::compare`). Exit code 0 when everything is within the
//! tolerance, 2 when not, 1 on an error.

use std::path::{Path, PathBuf};

use clap::{Arg, ArgAction, ArgMatches, Command};
use railfmu::certify::compare::{self, Comparison};
use railfmu::certify::{Device, Table};
use serde_json::{json, Map, Value};

use crate::{apply_sets, number, out_arg, plot, procedure_options, progress_bar, run_procedure, write_folder, PROCEDURES};

pub fn command() -> Command {
    let mut kinds: Vec<&str> = PROCEDURES.to_vec();
    kinds.push("crosscheck");
    let c = Command::new("compare")
        .about("The same procedure on two FMUs, or an FMU against Cross-Check result files, side by side with a verdict")
        .arg(Arg::new("procedure").required(true).value_parser(kinds).help("A procedure of `railfmu bench`, or crosscheck"))
        .arg(Arg::new("a").required(true).value_name("A").value_parser(clap::value_parser!(PathBuf)).help("The first FMU (.fmu)"))
        .arg(
            Arg::new("b")
                .required(true)
                .value_name("B")
                .value_parser(clap::value_parser!(PathBuf))
                .help("The second FMU; for crosscheck, the folder with <Model>_in.csv and <Model>_ref.csv of the other tool"),
        )
        .arg(out_arg("Results folder [default: target/compare/<procedure>-<A>-<B>]"))
        .arg(
            Arg::new("set")
                .long("set")
                .value_name("NAME=VALUE")
                .action(ArgAction::Append)
                .help("Sets a parameter of both FMUs (of A alone where B lacks it)"),
        )
        .arg(Arg::new("set-b").long("set-b").value_name("NAME=VALUE").action(ArgAction::Append).help("Sets a parameter of FMU B"))
        .arg(number("tolerance", "Relative tolerance of the verdict (default 0.02)"));
    procedure_options(c)
}

/// Runs the comparison and writes its folder: the folder and whether it passed.
pub fn run(m: &ArgMatches) -> Result<(PathBuf, bool), String> {
    let procedure = m.get_one::<String>("procedure").expect("required").as_str();
    let (a, b) = (m.get_one::<PathBuf>("a").expect("required"), m.get_one::<PathBuf>("b").expect("required"));
    let tolerance = m.get_one::<f64>("tolerance").copied().unwrap_or(0.02);
    let stem = |p: &Path| p.file_stem().map_or_else(|| "b".into(), |s| s.to_string_lossy().into_owned());
    let out = m
        .get_one::<PathBuf>("out")
        .cloned()
        .unwrap_or_else(|| PathBuf::from("target/compare").join(format!("{procedure}-{}-{}", stem(a), stem(b))));
    // Before anything runs: the results folder, the settings.
    crate::check_out(&out)?;
    if procedure == "crosscheck" && m.get_many::<String>("set-b").is_some() {
        return Err("--set-b: crosscheck replays one FMU (A); give its settings with --set".into());
    }
    let mut da = Device::open(a)?;
    apply_sets(&mut da, m, "set")?;
    let c = if procedure == "crosscheck" {
        let (inputs, reference) = read_crosscheck(b, &da.model)?;
        compare::crosscheck(&da, &inputs, &reference, tolerance, &b.display().to_string())?
    } else {
        let mut db = Device::open(b)?;
        for s in m.get_many::<String>("set").into_iter().flatten() {
            // A setting B lacks stays A's (the two FMUs need not share every parameter).
            let name = s.split_once('=').map_or(s.as_str(), |(n, _)| n.trim());
            if db.var(name).is_some() {
                apply_one(&mut db, s, "set")?;
            }
        }
        apply_sets(&mut db, m, "set-b")?;
        let progress = progress_bar(m)?;
        let (ra, _) = run_procedure(procedure, &mut da, a, m, &progress)?;
        let (rb, _) = run_procedure(procedure, &mut db, b, m, &progress)?;
        progress_finish(&progress);
        compare::reports(&ra, &rb, tolerance)?
    };
    let passed = c.passed();
    let mut c = c;
    write_folder(&out, |dir| write(&mut c, procedure, dir))?;
    print!("{}", summary(&c));
    Ok((out, passed))
}

fn apply_one(d: &mut Device, s: &str, key: &str) -> Result<(), String> {
    let (n, v) = s.split_once('=').ok_or_else(|| format!("--{key} {s}: expected NAME=VALUE"))?;
    let v: f64 = v.trim().parse().map_err(|_| format!("--{key} {s}: `{v}` is not a number"))?;
    d.set(n.trim(), v)
}

fn progress_finish(p: &crate::Bar) {
    p.0.finish_and_clear();
}

/// `<model>_in.csv` and `<model>_ref.csv` of the folder, as tables.
fn read_crosscheck(dir: &Path, model: &str) -> Result<(Table, Table), String> {
    if !dir.is_dir() {
        return Err(format!("{}: not a folder (crosscheck compares an FMU with the Cross-Check files in a folder)", dir.display()));
    }
    let read = |name: String| -> Result<Table, String> {
        let path = dir.join(&name);
        let shown = path.display().to_string();
        let mut r = csv::ReaderBuilder::new().trim(csv::Trim::All).from_path(&path).map_err(|e| format!("{shown}: {e}"))?;
        let columns: Vec<String> = r.headers().map_err(|e| format!("{shown}: {e}"))?.iter().map(str::to_string).collect();
        let mut t = Table::new(&name, &columns.iter().map(String::as_str).collect::<Vec<_>>());
        for (i, rec) in r.records().enumerate() {
            let rec = rec.map_err(|e| format!("{shown}: {e}"))?;
            let row: Result<Vec<f64>, String> = (0..columns.len())
                .map(|c| {
                    let cell = rec.get(c).unwrap_or("");
                    cell.parse::<f64>().map_err(|_| format!("{shown}: row {} column `{}`: `{cell}` is not a number", i + 2, columns[c]))
                })
                .collect();
            t.rows.push(row?);
        }
        Ok(t)
    };
    Ok((read(format!("{model}_in.csv"))?, read(format!("{model}_ref.csv"))?))
}

fn summary(c: &Comparison) -> String {
    format!(
        "{}\n  verdict {} at {} %: {} of {} figures, {} of {} series within; largest relative difference {:.3e}\n",
        c.title,
        if c.passed() { "PASS" } else { "FAIL" },
        c.tolerance * 100.0,
        c.figures.iter().filter(|f| f.within).count(),
        c.figures.len(),
        c.series.iter().filter(|s| s.within).count(),
        c.series.len(),
        c.worst()
    )
}

/// report.md, results.json, figures.csv and series.csv, the overlaid plots.
fn write(c: &mut Comparison, procedure: &str, out: &Path) -> Result<(), String> {
    let e = |p: &Path, x: std::io::Error| format!("{}: {x}", p.display());
    std::fs::create_dir_all(out).map_err(|x| e(out, x))?;
    let mut files = vec!["report.md".to_string(), "results.json".to_string(), "figures.csv".into(), "series.csv".into()];
    plot::render_all(&mut c.plots, &mut c.notes, out, &mut files)?;
    let num = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
    let mut figures = Table::new("figures", &["A", "B", "B - A", "relative difference", "within"]);
    let mut fig_json = Map::new();
    for f in &c.figures {
        figures.rows.push(vec![f.a, f.b, f.difference(), f.relative(), f64::from(u8::from(f.within))]);
        fig_json.insert(
            f.key.clone(),
            json!({ "label": f.label, "unit": f.display, "a": num(f.a), "b": num(f.b), "difference": num(f.difference()), "relative": num(f.relative()), "within": f.within }),
        );
    }
    let mut series = Table::new("series", &["largest difference", "at", "largest A", "relative difference", "within"]);
    let mut series_json = vec![];
    for s in &c.series {
        series.rows.push(vec![s.largest, s.at, s.scale, s.relative(), f64::from(u8::from(s.within))]);
        series_json.push(json!({ "series": s.series, "quantity": s.column, "largest": s.largest, "at": num(s.at), "scale": s.scale, "relative": num(s.relative()), "within": s.within }));
    }
    // The CSV rows follow the report's order; the names are in the first column.
    let named = |t: &Table, names: Vec<String>| {
        let mut text = format!("\"name\",{}", t.csv());
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        for (line, name) in lines.iter_mut().skip(1).zip(names) {
            *line = format!("\"{name}\",{line}");
        }
        text = lines.join("\n");
        text.push('\n');
        text
    };
    let put = |name: &str, text: &str| -> Result<(), String> {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|x| e(&p, x))
    };
    put("figures.csv", &named(&figures, c.figures.iter().map(|f| f.key.clone()).collect()))?;
    put("series.csv", &named(&series, c.series.iter().map(|s| format!("{} {}", s.series, s.column)).collect()))?;
    put("report.md", &c.markdown())?;
    let results = json!({
        "procedure": format!("compare {procedure}"),
        "title": c.title,
        "a": c.a,
        "b": c.b,
        "tolerance": c.tolerance,
        "passed": c.passed(),
        "worst_relative_difference": c.worst(),
        "settings": c.settings.iter().map(|(n, v)| (n.clone(), json!(v))).collect::<Map<_, _>>(),
        "figures": fig_json,
        "series": series_json,
        "notes": c.notes,
        "files": files,
    });
    put("results.json", &serde_json::to_string_pretty(&results).map_err(|x| x.to_string())?)
}
