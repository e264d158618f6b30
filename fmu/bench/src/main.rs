//! `railfmu`: the project's command. `railfmu bench <PROCEDURE> <FMU>` runs a test
//! method of monograph chapter 10 on any FMU with the coupling interface, loaded
//! through its C ABI like an external host, and writes a results folder: report.md,
//! results.json, CSV files, PNG plots and the FMI Cross-Check files. `railfmu estimate
//! collision` gives chapter 9's closed-form collision estimates; `railfmu train` runs a
//! longitudinal train of coupling FMUs described by a TOML file.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use clap::{Arg, ArgAction, ArgMatches, Command};
use railfmu::certify::{self, Device, Progress, Report};
use serde_json::{json, Map, Value};

mod compare;
mod estimate;
mod identify;
mod plot;
mod rod;
mod train;

pub(crate) const PROCEDURES: [&str; 7] = ["static", "drop-hammer", "collision", "damper", "damper-endurance", "endurance", "frf"];

pub(crate) fn number(name: &'static str, help: &'static str) -> Arg {
    Arg::new(name).long(name).value_name("NUMBER").value_parser(clap::value_parser!(f64)).help(help)
}

/// `-o/--out DIR`: the results folder of a command.
pub(crate) fn out_arg(help: &'static str) -> Arg {
    Arg::new("out").short('o').long("out").value_name("DIR").value_parser(clap::value_parser!(PathBuf)).help(help)
}

/// The options of the procedures, shared by `bench` and `compare`.
pub(crate) fn procedure_options(c: Command) -> Command {
    c.arg(
        Arg::new("reference")
            .long("reference")
            .value_name("FMU")
            .value_parser(clap::value_parser!(PathBuf))
            .help("collision: the hammer car's gear [default: DraftGear_Sh2V_RunIn.fmu next to FMU]"),
    )
    .arg(
        Arg::new("reference-set")
            .long("reference-set")
            .value_name("NAME=VALUE")
            .action(ArgAction::Append)
            .help("collision: sets a parameter of the reference gear"),
    )
    .arg(
        Arg::new("unchecked-reference")
            .long("unchecked-reference")
            .action(ArgAction::SetTrue)
            .help("collision: take a reference gear outside the 40...60 kJ nominal energy capacity of 10.1.2"),
    )
    .arg(
        Arg::new("limits")
            .long("limits")
            .value_name("FILE")
            .value_parser(clap::value_parser!(PathBuf))
            .help("TOML criteria ([[criterion]] key, min, max, source; SI units) in place of the monograph's"),
    )
    .arg(number("stroke", "Structural stroke St_k [m], if the FMU has no `stroke` parameter"))
    .arg(number("step", "Communication step [s]"))
    .arg(number("rate", "static/endurance: press or pulsator rate [m/s]"))
    .arg(number("hold", "static: time the 1.2 MN force is held [s] (default 1800)"))
    .arg(number("rated-energy", "drop-hammer: rated capacity as delivered E0 for the first height [J] (default 30e3)"))
    .arg(number("wear-energy", "drop-hammer: energy introduced in all by the end of the wear stage [J] (default 50e6; 0: no wear stage)"))
    .arg(number("ultimate-drops", "drop-hammer: drops from the ultimate-load height (default 20; 0: no ultimate-load stage)"))
    .arg(number("hammer-mass", "collision: hammer car [kg] (default 100e3)"))
    .arg(Arg::new("rates").long("rates").value_name("V1,V2,V3,V4").help(
        "damper: the control rates [m/s] (default Table 10.1's axle-box row 0.075,0.15,0.3,0.6; the print lost the second-stage row)",
    ))
    .arg(
        Arg::new("climate")
            .long("climate")
            .value_name("VERSION")
            .help("damper: climatic version for the cold test: U (-45 degC), UHL or HL (-60 degC, the default)"),
    )
    .arg(number("cold-temperature", "damper: the cold test's temperature [K] (default 213.15)"))
    .arg(
        Arg::new("mode")
            .long("mode")
            .value_name("single|double")
            .help("damper-endurance: 2e6 cycles at 25 mm (single, the default) or 1e6 cycles of 1.6 + 4.8 Hz at 0.15 + 0.15 m/s (double)"),
    )
    .arg(number("cycles", "damper-endurance: cycles in all (default 2e6 single, 1e6 double; the checks at a quarter of them)"))
    .arg(number(
        "frequency",
        "damper-endurance: the single mode's frequency [Hz] (default 1.6, our choice: the method gives the amplitude only)",
    ))
    .arg(number("rest", "collision: time the specimen rests between impacts [s] (default 600)"))
    .arg(number("run-in", "collision: energy of the preliminary running-in of a test gear that runs in [J] (default 0.5e6; 0: none)"))
    .arg(number("test-mass", "collision: test car [kg] (default 100e3)"))
    .arg(number("coupler-mass", "collision: the two coupler heads [kg] (default 500)"))
    .arg(number("v-start", "collision: first speed [m/s] (default 0.83)"))
    .arg(number("v-step", "collision: speed step [m/s] (default 0.27)"))
    .arg(number("p-stop", "collision: the campaign ends at this force [N] (default 3e6)"))
    .arg(number("max-impacts", "collision: the most impacts of the campaign (default 30); not reaching --p-stop by then is an error"))
    .arg(number("amplitude", "damper: drive amplitude [m] (default 0.025)"))
    .arg(number("bleed", "damper: bleeding before recording [s] (default 30)"))
    .arg(number("scale", "endurance: scales the numbers of loadings (default 1: 3 x (3000 + 1200 + 200))"))
    .arg(number("nominal-energy", "endurance: nominal energy capacity E_n [J] [default: static energy at 2 MN]"))
    .arg(number("mass", "frf: sprung mass carried by the FMU [kg] (default 21e3)"))
    .arg(number("drop", "frf: wedge height H [m] (default 0.01)"))
    .arg(number("settle", "frf: settling time before the drop [s] (default 20)"))
    .arg(number("duration", "frf: time recorded after the drop [s] (default 40)"))
    .arg(number("sample-rate", "frf: recording rate f_qu [Hz] (default 200)"))
    .arg(
        Arg::new("signal")
            .long("signal")
            .value_parser(["displacement", "force"])
            .help("frf: analysed signal (default force: the reaction's dynamic part)"),
    )
    .args(identify::analysis_args())
    .arg(Arg::new("quiet").short('q').long("quiet").action(ArgAction::SetTrue).help("No progress bar"))
}

fn cli() -> Command {
    let bench = Command::new("bench")
        .about("Runs a certification procedure of monograph 10.1 on a packaged FMU")
        .arg(
            Arg::new("procedure")
                .required(true)
                .value_parser(PROCEDURES)
                .help("static | drop-hammer | collision | damper | endurance | frf"),
        )
        .arg(Arg::new("fmu").required(true).value_name("FMU").value_parser(clap::value_parser!(PathBuf)).help("The FMU under test (.fmu)"))
        .arg(out_arg("Results folder [default: target/bench/<procedure>-<model>]"))
        .arg(
            Arg::new("set")
                .long("set")
                .value_name("NAME=VALUE")
                .action(ArgAction::Append)
                .help("Sets a parameter of the FMU under test (repeatable)"),
        );
    let bench = procedure_options(bench);
    Command::new("railfmu")
        .about("railfmu: railway draft gears and dampers as FMI 2.0 Co-Simulation units")
        .subcommand_required(true)
        .subcommand(bench)
        .subcommand(estimate::command())
        .subcommand(train::command())
        .subcommand(identify::command())
        .subcommand(compare::command())
}

fn main() {
    let m = cli().get_matches();
    if let Some(("estimate", e)) = m.subcommand() {
        match estimate::run(e) {
            Ok(text) => {
                let _ = writeln!(std::io::stdout(), "{text}");
            }
            Err(e) => {
                eprintln!("railfmu estimate: {e}");
                std::process::exit(1);
            }
        }
    }
    if let Some(("identify", i)) = m.subcommand() {
        if let Err(e) = identify::run(i) {
            eprintln!("railfmu identify: {e}");
            std::process::exit(1);
        }
    }
    if let Some(("train", t)) = m.subcommand() {
        match train::run(t) {
            Ok(dir) => {
                let _ = writeln!(std::io::stdout(), "written to {}", dir.display());
            }
            Err(e) => {
                eprintln!("railfmu train: {e}");
                std::process::exit(1);
            }
        }
    }
    if let Some(("compare", c)) = m.subcommand() {
        match compare::run(c) {
            Ok((dir, passed)) => {
                let _ = writeln!(std::io::stdout(), "written to {}", dir.display());
                if !passed {
                    std::process::exit(2);
                }
            }
            Err(e) => {
                eprintln!("railfmu compare: {e}");
                std::process::exit(1);
            }
        }
    }
    if let Some(("bench", b)) = m.subcommand() {
        match bench(b) {
            // A closed pipe (`| head`) is not an error of the bench.
            Ok(dir) => {
                let _ = writeln!(std::io::stdout(), "written to {}", dir.display());
            }
            Err(e) => {
                eprintln!("railfmu bench: {e}");
                std::process::exit(1);
            }
        }
    }
}

/// A progress bar on stderr (hidden when stderr is not a terminal).
pub(crate) struct Bar(indicatif::ProgressBar);

impl Progress for Bar {
    fn update(&self, done: u64, total: u64, message: &str) {
        self.0.set_length(total);
        self.0.set_position(done);
        self.0.set_message(message.to_string());
    }
}

pub(crate) fn apply_sets(d: &mut Device, m: &ArgMatches, key: &str) -> Result<(), String> {
    for s in m.get_many::<String>(key).into_iter().flatten() {
        let (n, v) = s.split_once('=').ok_or_else(|| format!("--{key} {s}: expected NAME=VALUE"))?;
        let v: f64 = v.trim().parse().map_err(|_| format!("--{key} {s}: `{v}` is not a number"))?;
        d.set(n.trim(), v)?;
    }
    Ok(())
}

fn bench(m: &ArgMatches) -> Result<PathBuf, String> {
    let procedure = m.get_one::<String>("procedure").expect("required").as_str();
    let fmu = m.get_one::<PathBuf>("fmu").expect("required");
    let mut test = Device::open(fmu)?;
    apply_sets(&mut test, m, "set")?;
    let out =
        m.get_one::<PathBuf>("out").cloned().unwrap_or_else(|| PathBuf::from("target/bench").join(format!("{procedure}-{}", test.model)));
    check_out(&out)?;
    let criteria = match m.get_one::<PathBuf>("limits") {
        Some(path) => read_limits(path)?,
        None => certify::monograph_criteria(procedure),
    };
    let progress = progress_bar(m)?;
    let (mut report, config) = run_procedure(procedure, &mut test, fmu, m, &progress)?;
    progress.0.finish_and_clear();
    report.judge(&criteria);
    write_folder(&out, |dir| write(&mut report, dir, config))?;
    let _ = write!(std::io::stdout(), "{}", summary(&report));
    Ok(out)
}

/// A `--limits` file: criteria on figures, in their SI units, replacing the monograph's.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Limits {
    criterion: Vec<LimitEntry>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct LimitEntry {
    key: String,
    min: Option<f64>,
    max: Option<f64>,
    source: Option<String>,
}

fn read_limits(path: &Path) -> Result<Vec<certify::Criterion>, String> {
    let shown = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("--limits {shown}: {e}"))?;
    let l: Limits = toml::from_str(&text).map_err(|e| format!("--limits {shown}: {e}"))?;
    let mut out = vec![];
    for c in l.criterion {
        let bad = |b: Option<f64>| b.is_some_and(|x| !x.is_finite());
        if (c.min.is_none() && c.max.is_none()) || bad(c.min) || bad(c.max) || c.min.zip(c.max).is_some_and(|(a, b)| a > b) {
            return Err(format!("--limits {shown}: criterion `{}` needs finite bounds min <= max (at least one of them)", c.key));
        }
        out.push(certify::Criterion { key: c.key, min: c.min, max: c.max, source: c.source.unwrap_or_else(|| shown.to_string()) });
    }
    Ok(out)
}

/// The progress bar (hidden with `--quiet`).
pub(crate) fn progress_bar(m: &ArgMatches) -> Result<Bar, String> {
    let bar = indicatif::ProgressBar::new(1);
    if m.get_flag("quiet") {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} {msg} [{elapsed}]").map_err(|e| e.to_string())?);
    Ok(Bar(bar))
}

/// Runs `procedure` on `test` (opened from `fmu`) with the options of `m`: the report,
/// with the device's parameter settings, and what a replay needs.
pub(crate) fn run_procedure(
    procedure: &str,
    test: &mut Device,
    fmu: &Path,
    m: &ArgMatches,
    progress: &Bar,
) -> Result<(Report, Map<String, Value>), String> {
    let f = |k: &str| m.get_one::<f64>(k).copied();
    let mut config = Map::new();
    let mut report = match procedure {
        "static" => {
            let mut p = certify::static_test::StaticTest { stroke: f("stroke"), ..Default::default() };
            p.rate = f("rate").unwrap_or(p.rate);
            p.step = f("step").unwrap_or(p.step);
            p.hold_time = f("hold").unwrap_or(p.hold_time);
            certify::static_test::run(test, &p, progress)?
        }
        "drop-hammer" => {
            let mut p = certify::drop_hammer::DropHammer { stroke: f("stroke"), ..Default::default() };
            p.step = f("step").unwrap_or(p.step);
            p.rated_energy = f("rated-energy").unwrap_or(p.rated_energy);
            p.wear_energy = f("wear-energy").unwrap_or(p.wear_energy);
            if let Some(n) = f("ultimate-drops") {
                if !(n >= 0.0 && n.fract() == 0.0 && n <= 1e4) {
                    return Err(format!("--ultimate-drops = {n}: must be a whole number of drops from 0 to 10000"));
                }
                p.ultimate_drops = n as usize;
            }
            certify::drop_hammer::run(test, &p, progress)?
        }
        "collision" => {
            let path = match m.get_one::<PathBuf>("reference") {
                Some(p) => p.clone(),
                None => fmu.parent().unwrap_or(Path::new(".")).join("DraftGear_Sh2V_RunIn.fmu"),
            };
            if !path.exists() {
                return Err(format!("reference gear {} not found: give --reference FMU", path.display()));
            }
            let mut reference = Device::open(&path)?;
            apply_sets(&mut reference, m, "reference-set")?;
            let mut p = certify::collision::CarCollision { stroke: f("stroke"), ..Default::default() };
            if m.get_flag("unchecked-reference") {
                p.reference_capacity = None;
            }
            p.step = f("step").unwrap_or(p.step);
            p.hammer_mass = f("hammer-mass").unwrap_or(p.hammer_mass);
            p.test_mass = f("test-mass").unwrap_or(p.test_mass);
            p.coupler_mass = f("coupler-mass").unwrap_or(p.coupler_mass);
            p.v_start = f("v-start").unwrap_or(p.v_start);
            p.v_step = f("v-step").or(p.v_step);
            p.p_stop = f("p-stop").unwrap_or(p.p_stop);
            p.run_in = f("run-in").unwrap_or(p.run_in);
            p.rest = f("rest").unwrap_or(p.rest);
            if let Some(n) = f("max-impacts") {
                if !((2.0..=10_000.0).contains(&n) && n.fract() == 0.0) {
                    return Err(format!("--max-impacts = {n}: must be a whole number from 2 to 10000"));
                }
                p.max_impacts = n as usize;
            }
            let r = certify::collision::run(&mut reference, test, &p, progress)?;
            // What a replay needs to run the same impacts (tests/fmpy/replay_collision.py).
            let sets = |d: &Device| Value::Object(d.sets.iter().map(|(n, v)| (n.clone(), json!(v))).collect());
            config.insert("reference".into(), json!(std::fs::canonicalize(&path).unwrap_or(path).display().to_string()));
            config.insert("reference_sets".into(), sets(&reference));
            config.insert("test_sets".into(), sets(test));
            for (k, v) in [
                ("hammer_mass", p.hammer_mass),
                ("test_mass", p.test_mass),
                ("coupler_mass", p.coupler_mass),
                ("step", p.step),
                ("t_max", p.t_max),
                ("rest", p.rest),
            ] {
                config.insert(k.into(), json!(v));
            }
            config.insert("stroke".into(), json!(p.stroke.or_else(|| test.structural_stroke())));
            if let Some(t0) = r.get("run_in_time") {
                // The specimen after its preliminary running-in: every impact starts there.
                config.insert("test_state".into(), json!(certify::collision::SPECIMEN_STATE));
                config.insert("test_state_time".into(), json!(t0));
            }
            r
        }
        "damper" => {
            let mut b = railfmu::certify::damper_rig::Bench::default();
            b.step = f("step").unwrap_or(b.step);
            b.amplitude = f("amplitude").unwrap_or(b.amplitude);
            b.bleed = f("bleed").unwrap_or(b.bleed);
            if let Some(list) = m.get_one::<String>("rates") {
                let v: Vec<f64> = list
                    .split(',')
                    .map(|x| x.trim().parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|e| format!("--rates {list}: {e}"))?;
                b.rates =
                    v.try_into().map_err(|v: Vec<f64>| format!("--rates {list}: four control rates V1,V2,V3,V4 [m/s], got {}", v.len()))?;
            }
            if let Some(c) = m.get_one::<String>("climate") {
                b.cold =
                    certify::damper_rig::climate_minimum(c).ok_or_else(|| format!("--climate {c}: U (-45 degC) or UHL, HL (-60 degC)"))?;
            }
            b.cold = f("cold-temperature").unwrap_or(b.cold);
            certify::damper::run(test, &b, progress)?
        }
        "damper-endurance" => {
            let mut p = match m.get_one::<String>("mode").map(String::as_str) {
                None | Some("single") => certify::damper_endurance::DamperEndurance::single(),
                Some("double") => certify::damper_endurance::DamperEndurance::double(),
                Some(other) => return Err(format!("--mode {other}: single (2e6 cycles at 25 mm) or double (1e6 cycles, 1.6 + 4.8 Hz)")),
            };
            p.step = f("step").unwrap_or(p.step);
            if let Some(c) = f("cycles") {
                if !(c >= 1.0 && c.fract() == 0.0 && c <= 1e9) {
                    return Err(format!("--cycles = {c}: a whole number of cycles from 1 to 1e9"));
                }
                // The checks keep their share of the programme (4 intervals).
                p.check_every = ((c as u64) * p.check_every / p.cycles).max(1);
                p.cycles = c as u64;
            }
            match (f("frequency"), &mut p.mode) {
                (Some(fr), certify::damper_endurance::Mode::Single { frequency, .. }) => *frequency = fr,
                (Some(fr), _) => {
                    return Err(format!("--frequency {fr}: only for --mode single (the double mode's frequencies are 10.1.1's)"))
                }
                (None, _) => {}
            }
            certify::damper_endurance::run(test, &p, progress)?
        }
        "endurance" => {
            let mut p = certify::endurance::Endurance { stroke: f("stroke"), nominal_energy: f("nominal-energy"), ..Default::default() };
            p.rate = f("rate").unwrap_or(p.rate);
            p.step = f("step").unwrap_or(p.step);
            p.scale = f("scale").unwrap_or(p.scale);
            certify::endurance::run(test, &p, progress)?
        }
        "frf" => {
            let mut p = certify::wedge_drop::WedgeDrop::default();
            p.mass = f("mass").unwrap_or(p.mass);
            p.drop = f("drop").unwrap_or(p.drop);
            p.step = f("step").unwrap_or(p.step);
            p.settle = f("settle").unwrap_or(p.settle);
            p.duration = f("duration").unwrap_or(p.duration);
            p.sample_rate = f("sample-rate").unwrap_or(p.sample_rate);
            match m.get_one::<String>("signal").map(String::as_str) {
                Some("force") => p.signal = certify::wedge_drop::Signal::Force,
                Some("displacement") => p.signal = certify::wedge_drop::Signal::Displacement,
                _ => {}
            }
            p.analysis = identify::analysis(m);
            certify::wedge_drop::run(test, &p, progress)?
        }
        _ => unreachable!("clap checks the procedure"),
    };
    report.parameters = test.sets.clone();
    Ok((report, config))
}

/// Refuses, before anything runs, a results folder that would overwrite what is not a
/// results folder: a file, or a folder with other things in it than a railfmu run left.
pub(crate) fn check_out(out: &Path) -> Result<(), String> {
    if out.is_file() {
        return Err(format!("-o {}: is a file, not a folder", out.display()));
    }
    let foreign = out.is_dir()
        && !out.join("results.json").is_file()
        && std::fs::read_dir(out).map_err(|e| format!("-o {}: {e}", out.display()))?.next().is_some();
    if foreign {
        return Err(format!("-o {}: holds other files and no results.json; give a new or a results folder", out.display()));
    }
    Ok(())
}

/// Writes a results folder in one go: everything into `<out>.partial`, which replaces
/// `<out>` (a previous run's, old files and all) only once complete, so that a failure
/// leaves no half-written results and a reused folder no stale files.
pub(crate) fn write_folder(out: &Path, fill: impl FnOnce(&Path) -> Result<(), String>) -> Result<(), String> {
    check_out(out)?;
    let mut partial = out.to_path_buf().into_os_string();
    partial.push(".partial");
    let partial = PathBuf::from(partial);
    let _ = std::fs::remove_dir_all(&partial);
    let written = fill(&partial).and_then(|()| {
        if out.exists() {
            std::fs::remove_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
        }
        std::fs::rename(&partial, out).map_err(|e| format!("{}: {e}", out.display()))
    });
    if written.is_err() {
        let _ = std::fs::remove_dir_all(&partial);
    }
    written
}

/// The figures, one per line, for the terminal.
fn summary(r: &Report) -> String {
    let verdict = match r.passed() {
        Some(true) => "PASS",
        Some(false) => "FAIL",
        None => "none",
    };
    let mut s = format!("{} — {} (verdict: {verdict})\n", r.title, r.model);
    for f in &r.figures {
        if f.value.is_nan() {
            s.push_str(&format!("  {:<66} {:>14}\n", f.label, f.missing()));
        } else {
            s.push_str(&format!("  {:<66} {:>14.6} {}\n", f.label, f.shown(), f.display));
        }
    }
    s
}

fn file_name(name: &str) -> String {
    name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect()
}

/// Writes the results folder; notes in `r` what could not be written (the plots
/// without a font).
pub(crate) fn write(r: &mut Report, out: &Path, config: Map<String, Value>) -> Result<(), String> {
    let e = |p: &Path, x: std::io::Error| format!("{}: {x}", p.display());
    std::fs::create_dir_all(out).map_err(|x| e(out, x))?;
    let put = |name: &str, text: &str| -> Result<(), String> {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|x| e(&p, x))
    };
    let mut files = vec!["report.md".to_string(), "results.json".to_string()];
    for t in r.tables.iter().chain(&r.traces) {
        let name = format!("{}.csv", file_name(&t.name));
        put(&name, &t.csv())?;
        files.push(name);
    }
    plot::render_all(&mut r.plots, &mut r.notes, out, &mut files)?;
    for (name, bytes) in &r.files {
        let p = out.join(name);
        std::fs::write(&p, bytes).map_err(|x| e(&p, x))?;
        files.push(name.clone());
    }
    if let Some(x) = &r.crosscheck {
        let dir = out.join("crosscheck");
        std::fs::create_dir_all(&dir).map_err(|y| e(&dir, y))?;
        let mut reference = x.reference.clone();
        // Only the outputs the FMU has.
        let keep: Vec<usize> = (0..reference.columns.len()).filter(|&i| reference.rows.iter().all(|row| row[i].is_finite())).collect();
        reference.columns = keep.iter().map(|&i| reference.columns[i].clone()).collect();
        reference.rows = reference.rows.iter().map(|row| keep.iter().map(|&i| row[i]).collect()).collect();
        // The FMI Cross-Check files carry no parameters: the settings go in ReadMe.md.
        let mut readme = format!(
            "# {} cross-check: {}\n\nInputs `{}_in.csv`, reference outputs `{}_ref.csv`, options `{}_ref.opt`. ",
            x.model, r.title, x.model, x.model, x.model
        );
        if r.parameters.is_empty() {
            readme.push_str("All parameters at their start values.\n");
        } else {
            readme.push_str("Set these parameters (start values) before initialization:\n\n");
            for (n, v) in &r.parameters {
                readme.push_str(&format!("- `{n}` = {v:e}\n"));
            }
        }
        for (name, text) in [
            (format!("{}_in.csv", x.model), x.inputs.csv()),
            (format!("{}_ref.csv", x.model), reference.csv()),
            (format!("{}_ref.opt", x.model), x.opt()),
            ("ReadMe.md".to_string(), readme),
        ] {
            let p = dir.join(&name);
            std::fs::write(&p, text).map_err(|y| e(&p, y))?;
            files.push(format!("crosscheck/{name}"));
        }
    }
    put("report.md", &r.markdown())?;
    let figures: Map<String, Value> = r
        .figures
        .iter()
        .map(|f| {
            (
                f.key.clone(),
                json!({ "value": if f.value.is_finite() { json!(f.value) } else { Value::Null }, "unit": f.unit, "label": f.label, "reason": if f.reason.is_empty() { Value::Null } else { json!(f.reason) } }),
            )
        })
        .collect();
    let num = |x: f64| if x.is_finite() { json!(x) } else { Value::Null };
    let tables: Map<String, Value> = r
        .tables
        .iter()
        .map(|t| (t.name.clone(), json!({ "columns": t.columns, "rows": t.rows.iter().map(|row| row.iter().map(|&x| num(x)).collect::<Vec<_>>()).collect::<Vec<_>>() })))
        .collect();
    let results = json!({
        "procedure": r.procedure,
        "title": r.title,
        "model": r.model,
        "fmu": r.fmu,
        "settings": r.settings.iter().map(|(n, v)| (n.clone(), json!(v))).collect::<Map<_, _>>(),
        "figures": figures,
        "tables": tables,
        "notes": r.notes,
        "verdict": json!({
            "passed": r.passed(),
            "no_verdict": r.no_verdict,
            "criteria": r.verdicts.iter().map(|v| json!({
                "key": v.criterion.key, "min": v.criterion.min, "max": v.criterion.max, "source": v.criterion.source,
                "value": num(v.value), "passed": v.passed, "why": v.why,
            })).collect::<Vec<_>>(),
        }),
        "config": config,
        "parameters": r.parameters.iter().map(|(n, v)| (n.clone(), json!(v))).collect::<Map<_, _>>(),
        "files": files,
    });
    put("results.json", &serde_json::to_string_pretty(&results).map_err(|x| x.to_string())?)
}
