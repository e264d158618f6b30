//! `railfmu train FILE` for a file with a `[rod_start]` section: chapter 9's train start
//! of an equivalent rod, (9.29)-(9.30) ([`railfmu::certify::train`]): N equal cars, every
//! coupling compressed at F₁ (> S₀) at rest, F₀ added smoothly at one end. Reports the
//! compression wave's front width and speed as measured along the train, against (9.42)
//! (for a gear with (9.9)'s S_0, r, p_2) and (9.33), and the largest coupling force.

use std::path::Path;

use railfmu::certify::train::{front_speed, front_width, run, RodStart};
use railfmu::certify::{Device, Report, Table};
use railfmu::models::approx_hydro_gas::{front_width_cars, wave_speed_cars, Approx};
use serde::Deserialize;
use serde_json::{json, Map};

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RodFile {
    step: f64,
    duration: f64,
    record: Option<f64>,
    gear: Gear,
    rod_start: Rod,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Gear {
    fmu: std::path::PathBuf,
    #[serde(default)]
    set: std::collections::BTreeMap<String, f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Rod {
    cars: usize,
    car_mass: f64,
    /// Pre-compression F₁ and the added force F₀ [N], its rise time [s].
    f1: f64,
    f0: f64,
    rise: f64,
}

/// Runs the rod start of the file `path`, parsed; the report and the settings to write.
pub fn report(table: toml::Table, path: &Path) -> Result<(Report, Map<String, serde_json::Value>), String> {
    let file: RodFile = table.try_into().map_err(|e| format!("{}: {e}", path.display()))?;
    let base = path.parent().unwrap_or(Path::new("."));
    let fmu = if file.gear.fmu.is_absolute() { file.gear.fmu.clone() } else { base.join(&file.gear.fmu) };
    let mut d = Device::open(&fmu)?;
    for (n, v) in &file.gear.set {
        d.set(n, *v).map_err(|e| format!("{}: {e}", fmu.display()))?;
    }
    let r = &file.rod_start;
    let every = crate::train::record_every(file.record, file.step)?;
    // The numbers are checked by the rod start itself.
    let p =
        RodStart { cars: r.cars, car_mass: r.car_mass, f1: r.f1, f0: r.f0, rise: r.rise, step: file.step, duration: file.duration, every };
    let run = run(&d, &p)?;
    let mut rep = Report::new("train", "Train start of chapter 9's equivalent rod (9.29)-(9.43)", &d.model, &fmu.display().to_string());
    rep.setting("cars", r.cars);
    rep.setting("car mass [t]", r.car_mass * 1e-3);
    rep.setting("F1 (every coupling at the start) [kN]", r.f1 * 1e-3);
    rep.setting("F0 (added at the last car) [kN]", r.f0 * 1e-3);
    rep.setting("rise [s]", r.rise);
    rep.setting("step [s]", file.step);
    rep.figure("c1", "static compression of a coupling at F1", run.c1, "m", "mm", 1e3);
    rep.figure("c2", "static compression of a coupling at F1 + F0", run.c2, "m", "mm", 1e3);
    let peak = run.peak.iter().cloned().fold(0.0, f64::max);
    rep.figure("max_force", "largest coupling force", peak, "N", "kN", 1e-3);
    rep.figure("max_force_excess", "(largest force - F1)/F0", (peak - r.f1) / r.f0, "", "", 1.0);
    let not_seen = "the front did not pass the middle of the train within the run (lengthen the train or the run)";
    match front_width(&run) {
        // Narrower than a car the chain does not resolve a width: the front is a jump
        // from one coupling to the next (a shock), or the gears stand closed.
        Some((w, _)) if w < 1.0 => rep.undetermined(
            "front_width",
            "front width measured",
            "",
            "",
            1.0,
            &format!("the front is narrower than one car ({w:.3} cars between its 5 % and 95 % levels): a jump from one coupling to the next, which a chain of cars does not resolve"),
        ),
        Some((w, t)) => rep.figure("front_width", &format!("front width measured (5-95 % of c1...c2, t = {t:.2} s)"), w, "", "", 1.0),
        None => rep.undetermined("front_width", "front width measured", "", "", 1.0, not_seen),
    }
    let gas = ["S_0", "r", "p_2"].map(|n| d.value(n));
    match gas {
        [Some(s0), Some(r_), Some(p2)] => {
            let a = Approx { s0, r: r_, n: d.value("n").unwrap_or(1.0), p2, xi: 0.0 };
            rep.figure(
                "front_width_9_42",
                "front width by (9.42)-(9.43), pi*sqrt(S0 p2/(2 m r))",
                front_width_cars(&a, r.car_mass),
                "",
                "",
                1.0,
            );
        }
        _ => rep.undetermined(
            "front_width_9_42",
            "front width by (9.42)-(9.43)",
            "",
            "",
            1.0,
            "the gear has no S_0, r and p_2 of (9.9): (9.42) is derived for the approximated hydro-gas gear",
        ),
    }
    match front_speed(&run) {
        Some(s) => rep.figure("front_speed", "front speed measured (50 % level, 70 % to 30 % of the train)", s, "1/s", "", 1.0),
        None => rep.undetermined(
            "front_speed",
            "front speed measured",
            "1/s",
            "",
            1.0,
            "the front did not pass 70 % and 30 % of the train within the run",
        ),
    }
    let d_933 = wave_speed_cars(r.f1, r.f1 + r.f0, run.c1, run.c2, r.car_mass);
    rep.figure("front_speed_9_33", "front speed by (9.33), sqrt((S2 - S1)/(m (c2 - c1))) [cars/s]", d_933, "1/s", "", 1.0);
    let mut peaks = Table::new("largest_forces", &["coupling", "max force [N]"]);
    for (k, f) in run.peak.iter().enumerate() {
        peaks.rows.push(vec![(k + 1) as f64, *f]);
    }
    rep.tables.push(peaks);
    let mut config = Map::new();
    config.insert("fmu".into(), json!(std::fs::canonicalize(&fmu).unwrap_or(fmu.clone()).display().to_string()));
    config.insert("set".into(), json!(file.gear.set));
    config.insert("rod_start".into(), json!({"cars": r.cars, "car_mass": r.car_mass, "f1": r.f1, "f0": r.f0, "rise": r.rise}));
    config.insert("step".into(), json!(file.step));
    config.insert("duration".into(), json!(file.duration));
    Ok((rep, config))
}
