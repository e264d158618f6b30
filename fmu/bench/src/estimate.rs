//! `railfmu estimate collision`: the closed-form estimates (9.10)-(9.17) of chapter 9 for a
//! collision of two cars through approximated hydro-gas gears, from a preset of Table 9.1
//! or from the parameters of an FMU of that family.

use std::path::{Path, PathBuf};

use clap::{Arg, ArgAction, ArgMatches, Command};
use railfmu::certify::Device;
use railfmu::models::approx_hydro_gas::fmu::PRESETS;
use railfmu::models::approx_hydro_gas::general::{collision, rebound_speed, Dissipation};
use railfmu::models::approx_hydro_gas::{estimate, optimal_p2, Approx, Liquid};
use serde_json::json;

fn number(name: &'static str, help: &'static str) -> Arg {
    Arg::new(name).long(name).value_name("NUMBER").value_parser(clap::value_parser!(f64)).allow_negative_numbers(true).help(help)
}

/// The gear's source (an FMU or a preset of Table 9.1) and `--json`, alike in every
/// subcommand.
fn with_gear(c: Command, uses: &str) -> Command {
    c.arg(
        Arg::new("fmu")
            .value_name("FMU")
            .value_parser(clap::value_parser!(PathBuf))
            .help(format!("An ApproximatedHydroGasGear FMU: its {uses}")),
    )
    .arg(Arg::new("preset").long("preset").value_name("NAME").help("A preset of Table 9.1: GA-100, GA-100-elastic, GA-500"))
    .arg(Arg::new("json").long("json").action(ArgAction::SetTrue).help("One JSON object, SI units"))
}

pub fn command() -> Command {
    let collision = with_gear(Command::new("collision"), "S_0, r, n, p_2")
        .about("Largest force and compression of a car collision through hydro-gas gears, (9.10)-(9.17)")
        .arg(number("mass", "Mass of each of two equal cars [kg]"))
        .arg(number("mass-1", "Mass of car 1 [kg]"))
        .arg(number("mass-2", "Mass of car 2 [kg]"))
        .arg(number("speed", "Collision speed [m/s]").required(true))
        .arg(number("n-gears", "Gears in series between the cars [default: the FMU's n_gears, else 2]"))
        .arg(
            Arg::new("phi")
                .long("phi")
                .value_name("C1,C2,...")
                .allow_hyphen_values(true)
                .help("A general dissipation phi(v) = C1 v + C2 v^2 + ... of one gear's rate in place of (9.9)'s p_2 v^2, solved by (9.3)-(9.7); xi*phi on release"),
        );
    let train = with_gear(Command::new("train"), "S_0, r, p_2")
        .about("Hydraulic resistance p_2 of hydro-gas gears for trains, (9.42)-(9.43), against the shunting optimum (9.17)")
        .arg(number("mass", "Mass of a car [kg]").required(true))
        .arg(number("front-cars", "Width n_f of the compression wave's front to lay p_2 out for [cars] [default: 3]"));
    Command::new("estimate")
        .about("Closed-form estimates of monograph chapter 9")
        .subcommand_required(true)
        .subcommand(collision)
        .subcommand(train)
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
    if let Some(("train", t)) = m.subcommand() {
        return train(t);
    }
    let Some(("collision", c)) = m.subcommand() else { return Err("expected `estimate collision` or `estimate train`".into()) };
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
    if let Some(text) = c.get_one::<String>("phi") {
        return general(&gear.name, &a, text, mass, v10, speed, n_gears, c.get_flag("json"));
    }
    let e = estimate(&a, mass, v10, gear.liquid);
    let p2_opt = optimal_p2(&a, mass);
    // (9.5): the rebound of one gear, the cars' at n_gears times it.
    let v1 = rebound_speed(&a, mass, e.q_m);
    let eta = 1.0 - (v1 / v10).powi(2);
    if c.get_flag("json") {
        let v = json!({
            "gear": gear.name, "mass_1": m1, "mass_2": m2, "speed": speed, "n_gears": n_gears, "m": mass, "v10": v10,
            "S_0": a.s0, "r": a.r, "n": a.n, "p_2": a.p2, "xi": a.xi,
            "q_m": e.q_m, "q_star": e.q_star, "q_s": e.q_s, "S_m": e.s_m, "branch": e.branch.formula(), "p_2_optimal": p2_opt,
            "v1": v1, "rebound_speed": n_gears * v1, "eta": eta,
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
         v_1    = {:.4} m/s rebound of the cars ({v1:.4} m/s per gear, xi = {}), eta = {eta:.3} (9.5)\n\
         p_2    = {} s2/m2; optimal for this mass {p2_opt:.3} s2/m2 (9.17)",
        gear.name,
        e.q_m * 1e3,
        e.q_star * 1e3,
        e.q_s * 1e3,
        e.s_m * 1e-6,
        e.branch.formula(),
        n_gears * v1,
        a.xi,
        a.p2,
    ))
}

/// `--phi`: (9.3)-(9.7) for φ(v) = Σ c_k v^k, ξ·φ on release.
#[allow(clippy::too_many_arguments)]
fn general(name: &str, a: &Approx, text: &str, mass: f64, v10: f64, speed: f64, n_gears: f64, as_json: bool) -> Result<String, String> {
    let coefficients: Vec<f64> = text
        .split(',')
        .map(|x| x.trim().parse::<f64>().map_err(|_| format!("--phi {text}: `{x}` is not a number")))
        .collect::<Result<_, _>>()?;
    if coefficients.is_empty() || coefficients.iter().any(|c| !(c.is_finite() && *c >= 0.0)) || coefficients.iter().all(|&c| c == 0.0) {
        return Err(format!("--phi {text}: the coefficients of v, v^2, ... must be >= 0, not all 0"));
    }
    let phi = |v: f64| coefficients.iter().enumerate().map(|(k, c)| c * v.powi(k as i32 + 1)).sum::<f64>();
    let up = |v: f64| phi(v);
    let down = |v: f64| -a.xi * phi(v);
    let g = collision(a, &Dissipation { compressing: &up, releasing: &down }, mass, v10);
    if as_json {
        let v = json!({
            "gear": name, "speed": speed, "n_gears": n_gears, "m": mass, "v10": v10, "phi": coefficients, "xi": a.xi,
            "q_m": g.q_m, "q_s": g.q_s, "S_m": g.s_m, "v1": g.v1, "rebound_speed": n_gears * g.v1, "eta": g.eta,
        });
        return serde_json::to_string_pretty(&v).map_err(|x| x.to_string());
    }
    Ok(format!(
        "{name} with phi(v) = {text} (coefficients of v, v^2, ...): {speed} m/s through {n_gears} gears (each: m = {mass:.0} kg, v10 = {v10:.4} m/s)\n\
         q_m    = {:.1} mm  largest compression of one gear (9.3)\n\
         q_s    = {:.1} mm  where the force peaks (9.7)\n\
         S_m    = {:.4} MN  (9.6)\n\
         v_1    = {:.4} m/s rebound of the cars ({:.4} m/s per gear), eta = {:.3} (9.5)",
        g.q_m * 1e3,
        g.q_s * 1e3,
        g.s_m * 1e-6,
        n_gears * g.v1,
        g.v1,
        g.eta
    ))
}

/// `estimate train`: the front width (9.42) of the gear's own p₂, the p₂ (9.43) for a front
/// n_f cars wide, and the shunting optimum (9.17): p₂(n_f)/p₂(9.17) = 4·n_f²/π², which is
/// 1 at n_f = π/2 = 1.57 (line 2488's "n_f ≈ 1.6").
fn train(t: &ArgMatches) -> Result<String, String> {
    use railfmu::models::approx_hydro_gas::{front_width_cars, p2_for_front_width};
    let gear = match (t.get_one::<PathBuf>("fmu"), t.get_one::<String>("preset")) {
        (Some(p), None) => from_fmu(p)?,
        (None, Some(name)) => preset(name)?,
        _ => return Err("give either an FMU or --preset NAME".into()),
    };
    let mass = *t.get_one::<f64>("mass").expect("required");
    let n_f = t.get_one::<f64>("front-cars").copied().unwrap_or(3.0);
    for (name, x) in [("mass", mass), ("front-cars", n_f)] {
        if !(x > 0.0 && x.is_finite()) {
            return Err(format!("--{name} {x}: must be a positive number"));
        }
    }
    let a = gear.a;
    if !(a.s0 > 0.0 && a.r > 0.0) {
        return Err(format!("S_0 = {}, r = {}: need S_0 > 0, r > 0", a.s0, a.r));
    }
    let (own, p2_train, p2_shunting) = (front_width_cars(&a, mass), p2_for_front_width(&a, mass, n_f), optimal_p2(&a, mass));
    let ratio = p2_train / p2_shunting;
    let shunting_front = front_width_cars(&Approx { p2: p2_shunting, ..a }, mass);
    if t.get_flag("json") {
        let v = json!({
            "gear": gear.name, "mass": mass, "S_0": a.s0, "r": a.r, "p_2": a.p2, "front_cars": own,
            "n_f": n_f, "p_2_train": p2_train, "p_2_shunting": p2_shunting, "ratio": ratio, "shunting_front_cars": shunting_front,
        });
        return serde_json::to_string_pretty(&v).map_err(|x| x.to_string());
    }
    Ok(format!(
        "{}: cars of {mass} kg\n\
         n_f    = {own:.2} cars  front width of the gear's p_2 = {} s2/m2 (9.42)\n\
         p_2    = {p2_train:.3} s2/m2  for a front {n_f} cars wide (9.43)\n\
         p_2    = {p2_shunting:.3} s2/m2  the shunting optimum (9.17), a front {shunting_front:.2} cars wide\n\
         ratio  = {ratio:.2}  (the text: 2.5-4 for trains, fronts of 2.5-3.1 cars; at n_f = 3-4 the largest force is about F_0)",
        gear.name, a.p2
    ))
}
