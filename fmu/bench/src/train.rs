//! `railfmu train TRAIN.toml [-o DIR]`: a longitudinal train through packaged coupling
//! FMUs ([`railfmu::certify::consist`]), described by a TOML file; writes report.md,
//! results.json, the coupler forces per coupling over time (CSV), the largest forces per
//! position, and PNG plots. Nothing is written when the file, an FMU or the run fails.
//! A file with a `[rod_start]` section runs chapter 9's train start instead ([`crate::rod`]).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::{Arg, ArgAction, ArgMatches, Command};
use railfmu::certify::consist::{self, Braking, Link, Train, Vehicle};
use railfmu::certify::{Device, Plot, Report, Series, Table};
use serde::Deserialize;
use serde_json::{json, Map};

pub fn command() -> Command {
    Command::new("train")
        .about("Runs a longitudinal train of coupling FMUs described by a TOML file (traction, braking, impacts)")
        .arg(Arg::new("file").required(true).value_name("TRAIN.toml").value_parser(clap::value_parser!(PathBuf)))
        .arg(crate::out_arg("Results folder [default: target/train/<file stem>]"))
        .arg(Arg::new("quiet").short('q').long("quiet").action(ArgAction::SetTrue).help("No progress bar"))
}

/// An FMU and its parameter settings.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
struct GearSpec {
    fmu: PathBuf,
    #[serde(default)]
    set: BTreeMap<String, f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct VehicleSpec {
    name: String,
    mass: f64,
    #[serde(default = "one")]
    count: usize,
    #[serde(default)]
    traction: f64,
    #[serde(default)]
    brake: f64,
    #[serde(default = "car_length")]
    length: f64,
    #[serde(default)]
    speed: f64,
    /// The coupling behind each vehicle of the group (one-FMU couplings), or the
    /// vehicle's own gear at both ends (own-gear couplings).
    gear: Option<GearSpec>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TractionSpec {
    points: Vec<[f64; 2]>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct BrakingSpec {
    start: f64,
    #[serde(default = "wave")]
    wave_speed: f64,
    #[serde(default = "rise")]
    rise: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct TrainFile {
    step: f64,
    duration: f64,
    /// Time between records [s] (default 10 ms or the step).
    record: Option<f64>,
    /// "coupling": one FMU per coupling; "own_gears": each vehicle's gear at its ends.
    #[serde(default = "coupling_mode")]
    couplings: String,
    #[serde(default = "head")]
    head_mass: f64,
    /// The default gear.
    gear: Option<GearSpec>,
    vehicles: Vec<VehicleSpec>,
    traction: Option<TractionSpec>,
    braking: Option<BrakingSpec>,
    /// Couplings (1-based, from the front) whose force is plotted against time.
    #[serde(default)]
    plot: Vec<usize>,
}

fn one() -> usize {
    1
}
fn car_length() -> f64 {
    14.7
}
fn wave() -> f64 {
    250.0
}
fn rise() -> f64 {
    4.0
}
fn coupling_mode() -> String {
    "coupling".into()
}
fn head() -> f64 {
    500.0
}

/// Steps between records for a file's `record` [s] (default 10 ms) at its `step`.
pub(crate) fn record_every(record: Option<f64>, step: f64) -> Result<usize, String> {
    match record {
        Some(r) if !r.is_finite() || r <= 0.0 => Err(format!("record = {r} s: must be > 0 and finite")),
        Some(r) => Ok((r / step).round().max(1.0) as usize),
        None => Ok((0.01 / step).round().max(1.0) as usize),
    }
}

/// The train of a file, its devices opened and set (relative FMU paths from the file's
/// folder).
fn build(file: &TrainFile, base: &Path) -> Result<Train, String> {
    let own = match file.couplings.as_str() {
        "coupling" => false,
        "own_gears" => true,
        m => return Err(format!("couplings = \"{m}\": expected \"coupling\" or \"own_gears\"")),
    };
    let mut devices: Vec<Device> = vec![];
    let mut opened: Vec<GearSpec> = vec![];
    let mut open = |g: &GearSpec| -> Result<usize, String> {
        if let Some(i) = opened.iter().position(|o| o == g) {
            return Ok(i);
        }
        let path = if g.fmu.is_absolute() { g.fmu.clone() } else { base.join(&g.fmu) };
        let mut d = Device::open(&path)?;
        d.check_interface().map_err(|e| format!("{}: {e}", path.display()))?;
        for (n, v) in &g.set {
            d.set(n, *v).map_err(|e| format!("{}: {e}", path.display()))?;
        }
        if own {
            // Each vehicle's own gear: one gear between its body and the coupler head.
            d.set_default("n_gears", 1.0);
        }
        devices.push(d);
        opened.push(g.clone());
        Ok(devices.len() - 1)
    };
    let mut vehicles = vec![];
    let mut gears = vec![];
    for v in &file.vehicles {
        if v.count == 0 {
            return Err(format!("vehicle group `{}`: count = 0", v.name));
        }
        let gear =
            v.gear.as_ref().or(file.gear.as_ref()).ok_or_else(|| format!("vehicle group `{}`: no gear (and no default [gear])", v.name))?;
        let dev = open(gear)?;
        for k in 0..v.count {
            let name = if v.count > 1 { format!("{} {}", v.name, k + 1) } else { v.name.clone() };
            vehicles.push(Vehicle { name, mass: v.mass, traction: v.traction, brake: v.brake, length: v.length, speed: v.speed });
            gears.push(dev);
        }
    }
    let links = (0..vehicles.len().saturating_sub(1))
        .map(|k| {
            if own {
                Link::Pair { rear_of_front: gears[k], front_of_rear: gears[k + 1], head_mass: file.head_mass }
            } else {
                Link::One(gears[k])
            }
        })
        .collect();
    let every = record_every(file.record, file.step)?;
    Ok(Train {
        vehicles,
        links,
        devices,
        traction: file.traction.as_ref().map(|t| t.points.iter().map(|p| (p[0], p[1])).collect()).unwrap_or_default(),
        braking: file.braking.as_ref().map(|b| Braking { start: b.start, wave_speed: b.wave_speed, rise: b.rise }),
        step: file.step,
        duration: file.duration,
        every: if file.step.is_finite() && file.step > 0.0 { every } else { 1 },
    })
}

/// Runs the command; returns the results folder.
pub fn run(m: &ArgMatches) -> Result<PathBuf, String> {
    let path = m.get_one::<PathBuf>("file").expect("required");
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let stem = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "train".into());
    let out = m.get_one::<PathBuf>("out").cloned().unwrap_or_else(|| PathBuf::from("target/train").join(&stem));
    let value: toml::Table = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    if value.contains_key("rod_start") {
        crate::check_out(&out)?;
        let (mut report, config) = crate::rod::report(value, path)?;
        crate::write_folder(&out, |dir| crate::write(&mut report, dir, config))?;
        print!("{}", crate::summary(&report));
        return Ok(out);
    }
    let file: TrainFile = value.try_into().map_err(|e| format!("{}: {e}", path.display()))?;
    let base = path.parent().unwrap_or(Path::new("."));
    let train = build(&file, base)?;
    train.check()?;
    for &k in &file.plot {
        if k == 0 || k > train.links.len() {
            return Err(format!("plot = {k}: couplings are numbered 1 to {}", train.links.len()));
        }
    }
    crate::check_out(&out)?;
    let bar = indicatif::ProgressBar::new(1);
    if m.get_flag("quiet") {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    bar.set_style(indicatif::ProgressStyle::with_template("{bar:40} {percent}% {msg} [{elapsed}]").map_err(|e| e.to_string())?);
    let progress = crate::Bar(bar);
    let clock = Instant::now();
    let r = consist::run(&train, &progress)?;
    let wall = clock.elapsed().as_secs_f64();
    progress.0.finish_and_clear();
    let mut report = report(&file, &train, &r, wall, path);
    crate::write_folder(&out, |dir| {
        crate::write(&mut report, dir, config(&file, &train, base))?;
        if crate::plot::register_font() {
            let name = "force_map.png";
            crate::plot::heat_map(&r.times, &r.forces, "Coupler force along the train", &dir.join(name))?;
            let md = dir.join("report.md");
            let mut text = std::fs::read_to_string(&md).map_err(|e| format!("{}: {e}", md.display()))?;
            text.push_str(&format!("\n![Coupler force along the train]({name})\n"));
            std::fs::write(&md, text).map_err(|e| format!("{}: {e}", md.display()))?;
        }
        Ok(())
    })?;
    print!("{}", crate::summary(&report));
    Ok(out)
}

/// What a replay needs: the vehicles, the links and the scenario, resolved.
fn config(file: &TrainFile, train: &Train, base: &Path) -> Map<String, serde_json::Value> {
    let mut c = Map::new();
    let devices: Vec<_> = train
        .devices
        .iter()
        .map(|d| {
            let path = std::fs::canonicalize(&d.path).unwrap_or(d.path.clone());
            json!({ "fmu": path.display().to_string(), "set": d.sets.iter().map(|(n, v)| (n.clone(), json!(v))).collect::<Map<_, _>>() })
        })
        .collect();
    c.insert("devices".into(), json!(devices));
    c.insert(
        "vehicles".into(),
        json!(train
            .vehicles
            .iter()
            .map(
                |v| json!({"name": v.name, "mass": v.mass, "traction": v.traction, "brake": v.brake, "length": v.length, "speed": v.speed})
            )
            .collect::<Vec<_>>()),
    );
    c.insert(
        "links".into(),
        json!(train
            .links
            .iter()
            .map(|l| match l {
                Link::One(d) => json!({ "device": d }),
                Link::Pair { rear_of_front, front_of_rear, head_mass } =>
                    json!({ "rear_of_front": rear_of_front, "front_of_rear": front_of_rear, "head_mass": head_mass }),
            })
            .collect::<Vec<_>>()),
    );
    c.insert("traction".into(), json!(train.traction));
    c.insert(
        "braking".into(),
        json!(train.braking.as_ref().map(|b| json!({"start": b.start, "wave_speed": b.wave_speed, "rise": b.rise}))),
    );
    c.insert("step".into(), json!(train.step));
    c.insert("duration".into(), json!(train.duration));
    c.insert("every".into(), json!(train.every));
    c.insert("base".into(), json!(base.display().to_string()));
    c.insert("couplings".into(), json!(file.couplings));
    c
}

fn report(file: &TrainFile, train: &Train, r: &consist::TrainRun, wall: f64, path: &Path) -> Report {
    let models: Vec<String> = train.devices.iter().map(|d| d.model.clone()).collect();
    let mut rep = Report::new("train", "Longitudinal train", &models.join(", "), &path.display().to_string());
    let mass: f64 = train.vehicles.iter().map(|v| v.mass).sum();
    rep.setting("vehicles", train.vehicles.len());
    rep.setting("train mass [t]", format!("{:.1}", mass * 1e-3));
    rep.setting("couplings", &file.couplings);
    rep.setting("step [s]", train.step);
    rep.setting("duration [s]", train.duration);
    rep.setting(
        "master",
        "velocity Verlet; couplings get q at the step start and the half-step velocity, and kick with their impulse over the step (mean force dW/dq)",
    );
    let (kt, tt) = r.max_tension.iter().enumerate().fold((0, (0.0, 0.0)), |a, (k, &p)| if p.0 > a.1 .0 { (k, p) } else { a });
    let (kc, tc) = r.max_compression.iter().enumerate().fold((0, (0.0, 0.0)), |a, (k, &p)| if p.0 > a.1 .0 { (k, p) } else { a });
    rep.figure("max_tension", &format!("largest tension (coupling {}, t = {:.3} s)", kt + 1, tt.1), tt.0, "N", "kN", 1e-3);
    rep.figure("max_compression", &format!("largest compression (coupling {}, t = {:.3} s)", kc + 1, tc.1), tc.0, "N", "kN", 1e-3);
    let (ke, xe) = r.max_extension.iter().enumerate().fold((0, 0.0), |a, (k, &x)| if x > a.1 { (k, x) } else { a });
    let (kx, xc) = r.max_closing.iter().enumerate().fold((0, 0.0), |a, (k, &x)| if x > a.1 { (k, x) } else { a });
    rep.figure("max_extension", &format!("largest extension of a coupling's travel q (coupling {})", ke + 1), xe, "m", "mm", 1e3);
    rep.figure("max_closing", &format!("largest closing of a coupling's travel q (coupling {})", kx + 1), xc, "m", "mm", 1e3);
    rep.figure("traction_work", "work of the locomotives", r.traction_work, "J", "kJ", 1e-3);
    rep.figure("brake_work", "work of the brakes", r.brake_work, "J", "kJ", 1e-3);
    rep.figure("kinetic_start", "kinetic energy at the start", r.kinetic_start, "J", "kJ", 1e-3);
    rep.figure("kinetic_end", "kinetic energy at the end", r.kinetic_end, "J", "kJ", 1e-3);
    rep.figure("coupling_energy", "couplings: sum of (E_abs + E_stored)", r.coupling_energy, "J", "kJ", 1e-3);
    rep.figure("energy_balance", "energy balance error (of the energy turned over)", r.balance, "", "", 1.0);
    let turned = r.turned_over();
    rep.figure(
        "energy_balance_beyond_scheme",
        "energy balance error less the master scheme's own exact O(h^2) term (of the energy turned over)",
        r.balance + r.scheme_term / turned,
        "",
        "",
        1.0,
    );
    rep.figure(
        "couplings_work_against_trapezoid",
        "couplings' work (E_abs + E_stored) less the trapezoid of their end forces (of the energy turned over)",
        r.trapezoid_gap / turned,
        "",
        "",
        1.0,
    );
    rep.figure("wall_time", "wall time of the run", wall, "s", "s", 1.0);
    rep.figure("real_time_factor", "simulated time per wall time", train.duration / wall, "", "", 1.0);
    let mut peaks = Table::new(
        "largest_forces",
        &["coupling", "max tension [N]", "at [s]", "max compression [N]", "at [s]", "max extension [m]", "max closing [m]"],
    );
    for (k, (t, c)) in r.max_tension.iter().zip(&r.max_compression).enumerate() {
        peaks.rows.push(vec![(k + 1) as f64, t.0, t.1, c.0, c.1, r.max_extension[k], r.max_closing[k]]);
    }
    let mut cols: Vec<String> = vec!["time".into()];
    cols.extend((1..=train.links.len()).map(|k| format!("S_{k}")));
    let mut forces = Table { name: "coupler_forces".into(), columns: cols, rows: vec![] };
    for (t, f) in r.times.iter().zip(&r.forces) {
        let mut row = vec![*t];
        row.extend(f);
        forces.rows.push(row);
    }
    let position =
        |sel: fn(&(f64, f64)) -> f64, list: &[(f64, f64)]| list.iter().enumerate().map(|(k, p)| ((k + 1) as f64, sel(p) * 1e-3)).collect();
    rep.plots.push(Plot {
        file: "largest_forces.png".into(),
        title: "Largest coupler forces along the train".into(),
        x_label: "coupling (from the front)".into(),
        y_label: "force [kN]".into(),
        series: vec![
            Series { label: "tension".into(), points: position(|p| p.0, &r.max_tension), dots: false },
            Series { label: "compression".into(), points: position(|p| p.0, &r.max_compression), dots: false },
        ],
    });
    let chosen: Vec<usize> = if file.plot.is_empty() {
        let n = train.links.len();
        let mut c = vec![1, n.div_ceil(2), n];
        c.dedup();
        c
    } else {
        file.plot.clone()
    };
    rep.plots.push(Plot {
        file: "forces.png".into(),
        title: "Coupler forces".into(),
        x_label: "time [s]".into(),
        y_label: "force S [kN] (tension +)".into(),
        series: chosen
            .iter()
            .map(|&k| Series {
                label: format!("coupling {k}"),
                points: r.times.iter().zip(&r.forces).map(|(t, f)| (*t, f[k - 1] * 1e-3)).collect(),
                dots: false,
            })
            .collect(),
    });
    rep.tables.push(peaks);
    rep.traces.push(forces);
    if r.balance.is_nan() {
        rep.notes.push("An FMU has no E_abs or E_stored output: no energy balance.".into());
    }
    rep.notes.push(format!(
        "Energy: locomotives {:.1} kJ + brakes {:.1} kJ = kinetic {:+.1} kJ + couplings {:.1} kJ, to {:.1e} of the energy turned over: the master's own O(h^2) term, {:.1e} without it.",
        r.traction_work * 1e-3,
        r.brake_work * 1e-3,
        (r.kinetic_end - r.kinetic_start) * 1e-3,
        r.coupling_energy * 1e-3,
        r.balance,
        r.balance + r.scheme_term / turned
    ));
    rep
}
