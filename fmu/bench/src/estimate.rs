//! `railfmu estimate collision`: the closed-form estimates (9.10)-(9.17) of chapter 9 for a
//! collision of two cars through approximated hydro-gas gears, from a preset of Table 9.1
//! or from the parameters of an FMU of that family.

use std::path::{Path, PathBuf};

use clap::{Arg, ArgAction, ArgMatches, Command};
use railfmu::certify::Device;
use railfmu::models::approx_hydro_gas::fmu::PRESETS;
use railfmu::models::approx_hydro_gas::{estimate, optimal_p2, Approx, Liquid};
use serde_json::json;

fn number(name: &'static str, help: &'static str) -> Arg {
    Arg::new(name).long(name).value_name("NUMBER").value_parser(clap::value_parser!(f64)).allow_negative_numbers(true).help(help)
}

pub fn command() -> Command {
    let collision = Command::new("collision")
        .about("Largest force and compression of a car collision through hydro-gas gears, (9.10)-(9.17)")
        .arg(
            Arg::new("fmu")
                .value_name("FMU")
                .value_parser(clap::value_parser!(PathBuf))
                .help("An ApproximatedHydroGasGear FMU: its S_0, r, n, p_2"),
        )
        .arg(Arg::new("preset").long("preset").value_name("NAME").help("A preset of Table 9.1: GA-100, GA-100-elastic, GA-500"))
        .arg(number("mass", "Mass of each of two equal cars [kg]"))
        .arg(number("mass-1", "Mass of car 1 [kg]"))
        .arg(number("mass-2", "Mass of car 2 [kg]"))
        .arg(number("speed", "Collision speed [m/s]").required(true))
        .arg(number("n-gears", "Gears in series between the cars [default: the FMU's n_gears, else 2]"))
        .arg(Arg::new("json").long("json").action(ArgAction::SetTrue).help("One JSON object, SI units"));
    Command::new("estimate").about("Closed-form estimates of monograph chapter 9").subcommand_required(true).subcommand(collision)
}

/// The parameters of the gear and where they came from.
struct Gear {
    name: String,
    a: Approx,
    n_gears: Option<f64>,
    liquid: Option<Liquid>,
}

fn preset(name: &str) -> Result<Gear, String> {
    let key = |s: &str| s.to_ascii_lowercase().replace(['-', '_', ' '], "");
    let p = PRESETS
        .iter()
        .find(|p| key(p.id.trim_start_matches("ApproximatedHydroGasGear_")) == key(name))
        .ok_or_else(|| format!("unknown preset `{name}`: GA-100, GA-100-elastic or GA-500"))?;
    Ok(Gear {
        name: p.name.to_string(),
        a: Approx { s0: p.s0, r: p.r, n: p.n, p2: p.p2, xi: 3.0 },
        n_gears: None,
        liquid: Some(Liquid { k: 320e6, stroke: p.stroke }),
    })
}

fn from_fmu(path: &Path) -> Result<Gear, String> {
    let d = Device::open(path)?;
    let get = |n: &str| d.value(n);
    let [Some(s0), Some(r), Some(n), Some(p2)] = ["S_0", "r", "n", "p_2"].map(get) else {
        return Err(format!("{}: no parameters S_0, r, n, p_2 (not an approximated hydro-gas gear, (9.9))", path.display()));
    };
    let liquid = match (get("k_liquid"), get("stroke")) {
        (Some(k), Some(stroke)) => Some(Liquid { k, stroke }),
        _ => None,
    };
    Ok(Gear { name: d.model.clone(), a: Approx { s0, r, n, p2, xi: get("xi").unwrap_or(3.0) }, n_gears: get("n_gears"), liquid })
}

/// Runs `estimate collision`; the text or JSON to print.
pub fn run(m: &ArgMatches) -> Result<String, String> {
    let Some(("collision", c)) = m.subcommand() else { return Err("expected `estimate collision`".into()) };
    let f = |k: &str| c.get_one::<f64>(k).copied();
    let gear = match (c.get_one::<PathBuf>("fmu"), c.get_one::<String>("preset")) {
        (Some(p), None) => from_fmu(p)?,
        (None, Some(name)) => preset(name)?,
        _ => return Err("give either an FMU or --preset NAME".into()),
    };
    let (m1, m2, given) = match (f("mass"), f("mass-1"), f("mass-2")) {
        (Some(m), None, None) => (m, m, vec![("mass", m)]),
        (None, Some(a), Some(b)) => (a, b, vec![("mass-1", a), ("mass-2", b)]),
        _ => return Err("give --mass M (two equal cars) or both --mass-1 and --mass-2".into()),
    };
    let speed = f("speed").expect("required");
    for (name, x) in given.into_iter().chain([("speed", speed)]) {
        if !(x > 0.0 && x.is_finite()) {
            return Err(format!("--{name} {x}: must be a positive number"));
        }
    }
    let n_gears = f("n-gears").or(gear.n_gears).unwrap_or(2.0);
    if !(n_gears >= 1.0 && n_gears.fract() == 0.0) {
        return Err(format!("--n-gears {n_gears}: must be a whole number >= 1"));
    }
    let a = gear.a;
    if !(a.s0 > 0.0 && a.r > 0.0 && a.n > 1.0 && a.p2 > 0.0) {
        return Err(format!("S_0 = {}, r = {}, n = {}, p_2 = {}: need S_0 > 0, r > 0, n > 1, p_2 > 0", a.s0, a.r, a.n, a.p2));
    }
    // Each gear: m·q̈ + S = 0 with m = n_gears·m₁m₂/(m₁ + m₂), q̇(0) = v₀/n_gears.
    let mass = n_gears * m1 * m2 / (m1 + m2);
    let v10 = speed / n_gears;
    let e = estimate(&a, mass, v10, gear.liquid);
    let p2_opt = optimal_p2(&a, mass);
    if c.get_flag("json") {
        let v = json!({
            "gear": gear.name, "mass_1": m1, "mass_2": m2, "speed": speed, "n_gears": n_gears, "m": mass, "v10": v10,
            "S_0": a.s0, "r": a.r, "n": a.n, "p_2": a.p2,
            "q_m": e.q_m, "q_star": e.q_star, "q_s": e.q_s, "S_m": e.s_m, "branch": e.branch.formula(), "p_2_optimal": p2_opt,
        });
        return serde_json::to_string_pretty(&v).map_err(|x| x.to_string());
    }
    let why = match e.branch.formula() {
        "(9.11)" => "the force is largest at the largest compression (q_s >= q_m)",
        "(9.12)" => "the force peaks at q_s, before the largest compression",
        _ => "q_s <= 0: the force is largest at contact (greatly overstated, line 2236)",
    };
    Ok(format!(
        "{}: cars {m1} kg and {m2} kg at {speed} m/s through {n_gears} gears (each: m = {mass:.0} kg, v10 = {v10:.4} m/s)\n\
         q_m    = {:.1} mm  largest compression of one gear (9.10)\n\
         q*     = {:.1} mm  with the liquid's compression (9.15)-(9.16)\n\
         q_s    = {:.1} mm  (9.10)\n\
         S_m    = {:.4} MN  {} {why}\n\
         p_2    = {} s2/m2; optimal for this mass {p2_opt:.3} s2/m2 (9.17)",
        gear.name,
        e.q_m * 1e3,
        e.q_star * 1e3,
        e.q_s * 1e3,
        e.s_m * 1e-6,
        e.branch.formula(),
        a.p2,
    ))
}
