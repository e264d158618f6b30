//! The fit of a spec to parameters (closed-form tables, bisection on simulated
//! collisions), its evaluation against the statements, and the calibration outputs.

use super::*;

/// Compression at which the loading curve first reaches `force`, or None beyond the table.
fn x_at_force(c: &Curve, force: f64) -> Option<f64> {
    for w in c.points().windows(2) {
        if w[1].1 >= force && w[0].1 < force {
            return Some(w[0].0 + (force - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0));
        }
        if w[0].1 >= force {
            return Some(w[0].0);
        }
    }
    None
}

/// Quasi-static energy capacity up to `force`: area under the loading line to where it
/// reaches the force, or to the stroke if it closes first (10.1, line 2688).
pub fn capacity(c: &Curve, force: f64) -> f64 {
    c.area(x_at_force(c, force).unwrap_or(c.stroke()))
}

/// Loading table of a spec.
fn loading_curve(s: &Spec) -> Result<Curve, String> {
    match s.shape {
        Shape::Capacities { s0, at } => {
            let mut pts = vec![(0.0, s0)];
            let mut e_prev = 0.0;
            for &(f, e) in at {
                let (x0, f0) = *pts.last().unwrap();
                pts.push((x0 + 2.0 * (e - e_prev) / (f + f0), f));
                e_prev = e;
            }
            let (xl, fl) = *pts.last().unwrap();
            if xl > s.stroke {
                return Err(format!("{}: the stated capacity needs {xl} m, more than the stroke", s.id));
            }
            let (xp, fp) = pts[pts.len() - 2];
            let slope = (fl - fp) / (xl - xp);
            if xl < s.stroke {
                pts.push((s.stroke, fl + slope * (s.stroke - xl)));
            }
            Curve::new(pts)
        }
        Shape::ClosureEnergy { s0, energy } => {
            let end = 2.0 * energy / s.stroke - s0;
            if end < s0 {
                return Err(format!("{}: {energy} J over {} m cannot start from {s0} N", s.id, s.stroke));
            }
            Curve::new(vec![(0.0, s0), (s.stroke, end)])
        }
        Shape::PowerLaw { s0, energy, fullness } => {
            let smax = energy / (fullness * s.stroke);
            let table = |n: f64| {
                let pts = (0..MAX_POINTS)
                    .map(|j| {
                        let r = j as f64 / (MAX_POINTS - 1) as f64;
                        (s.stroke * r, s0 + (smax - s0) * r.powf(n))
                    })
                    .collect();
                Curve::new(pts)
            };
            // Area decreases with the exponent: bisection for the stated energy.
            let (mut lo, mut hi) = (0.0, 50.0);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if table(mid)?.area(s.stroke) > energy {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            table(0.5 * (lo + hi))
        }
        Shape::Stages { pts, energy } => {
            let fixed: Vec<(f64, f64)> = pts[..pts.len() - 1].to_vec();
            let known = Curve::new(fixed.clone())?;
            let (xl, fl) = *fixed.last().unwrap();
            let f_end = pts[pts.len() - 1].1;
            let rest = energy - known.area(xl);
            let mut all = fixed;
            all.push((xl + 2.0 * rest / (fl + f_end), f_end));
            Curve::new(all)
        }
    }
}

fn data_from(loading: &Curve, s: &Spec, k_k: f64) -> GearData {
    let mut table = [(0.0, 0.0); MAX_POINTS];
    for (t, p) in table.iter_mut().zip(loading.points()) {
        *t = *p;
    }
    // Unused rows repeat the stroke so every start value stays in range.
    let n = loading.points().len();
    let last = loading.points()[n - 1];
    for t in table.iter_mut().skip(n) {
        *t = last;
    }
    GearData {
        loading: table,
        n,
        eta: s.eta,
        unloading: table,
        n_u: 0,
        k_b: s.k_b,
        k_k,
        beta_k: 5.0e4,
        gap: 0.0,
        n_gears: 2,
        c_housing: s.c_housing,
        g_housing: 8.0,
    }
}

/// Coupling parameters of fitted data.
pub fn params_of(d: &GearData) -> CouplingParams {
    let mut values: Vec<f64> = variables(d).iter().map(|v| v.start).collect();
    values[crate::coupling::Q] = 0.0;
    super::super::tabulated::params(&values).expect("fitted presets are valid")
}

/// Peak force and whether the gears closed when two cars of `mass` collide at `speed`
/// (the physics directly, velocity Verlet with 0.1 ms steps and 10 µs sub-steps).
pub fn collide(p: &CouplingParams, mass: f64, speed: f64) -> (f64, bool) {
    let i = two_car_collision(&mut Coupling::new(p.clone(), 0.0, 293.15), mass, speed, 1e-4, 10);
    (i.peak_force, i.closed)
}

/// Speed at which two cars of `mass` reach `force` (bisection on simulated collisions).
pub fn speed_for_force(p: &CouplingParams, mass: f64, force: f64) -> f64 {
    let (mut lo, mut hi) = (0.01, 20.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if collide(p, mass, mid).0 < force {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Lowest speed at which two cars of `mass` close the gears.
pub fn closing_speed(p: &CouplingParams, mass: f64) -> f64 {
    let (mut lo, mut hi) = (0.01, 20.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if collide(p, mass, mid).1 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Fits a spec: loading table in closed form, then k_k by bisection on the collision.
pub fn fit(s: &Spec) -> Result<GearData, String> {
    let loading = loading_curve(s)?;
    let k_k = match s.fit_k_k {
        Some(Claim::Collision { mass, speed, force }) => {
            // A stiffer structure stores less: the force at the stated speed rises
            // with k_k. Bisection in log k_k; the fit uses the run-in loading line.
            let fit_loading = match s.shape {
                Shape::ClosureEnergy { .. } => {
                    let run_in = SPECS.iter().find(|o| o.id == s.id.replace("AsDelivered", "RunIn")).ok_or("no run-in twin")?;
                    loading_curve(run_in)?
                }
                _ => loading.clone(),
            };
            let (mut lo, mut hi) = (1e6f64.ln(), 1e11f64.ln());
            for _ in 0..50 {
                let mid = 0.5 * (lo + hi);
                let d = data_from(&fit_loading, s, mid.exp());
                if collide(&params_of(&d), mass, speed).0 < force {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            (0.5 * (lo + hi)).exp()
        }
        _ => s.k_k,
    };
    Ok(data_from(&loading, s, k_k))
}

/// One row of the calibration table.
#[derive(Clone, Debug)]
pub struct Row {
    pub statement: &'static str,
    pub line: u32,
    pub stated: String,
    pub preset: String,
    /// Relative error, or None for a bound that holds.
    pub error: Option<f64>,
}

/// Evaluates every statement of a spec against fitted data.
pub fn evaluate(s: &Spec, d: &GearData) -> Vec<Row> {
    let p = params_of(d);
    let c = &p.gear().loading;
    let stroke = c.stroke();
    s.statements
        .iter()
        .map(|st| {
            let (stated, preset, error) = match st.claim {
                Claim::Capacity { force, energy } => {
                    let e = capacity(c, force);
                    (format!("{:.1} kJ at {:.2} MN", energy * 1e-3, force * 1e-6), format!("{:.1} kJ", e * 1e-3), Some(e / energy - 1.0))
                }
                Claim::ClosureEnergy { energy } => {
                    let e = c.area(stroke);
                    (format!("{:.1} kJ at closure", energy * 1e-3), format!("{:.1} kJ", e * 1e-3), Some(e / energy - 1.0))
                }
                Claim::Collision { mass, speed, force } => {
                    let v = speed_for_force(&p, mass, force);
                    (
                        format!("{:.2} MN at {:.2} m/s ({:.0} t)", force * 1e-6, speed, mass * 1e-3),
                        format!("{:.2} MN at {:.3} m/s", force * 1e-6, v),
                        Some(v / speed - 1.0),
                    )
                }
                Claim::ClosesAbove { mass, speed } => {
                    let v = closing_speed(&p, mass);
                    let holds = v >= speed;
                    (
                        format!("closes above {speed:.2} m/s"),
                        format!("closes at {v:.3} m/s"),
                        if holds { None } else { Some(v / speed - 1.0) },
                    )
                }
                Claim::InitialForce { force } => {
                    let f = c.eval(0.0);
                    (format!("{:.0} kN", force * 1e-3), format!("{:.0} kN", f * 1e-3), Some(f / force - 1.0))
                }
                Claim::MaxStaticForce { force } => {
                    let f = c.eval(stroke);
                    (
                        format!("at most {:.2} MN", force * 1e-6),
                        format!("{:.3} MN", f * 1e-6),
                        if f <= force { None } else { Some(f / force - 1.0) },
                    )
                }
                Claim::FinalForce { force } => {
                    let f = c.eval(stroke);
                    (format!("{:.2} MN", force * 1e-6), format!("{:.3} MN", f * 1e-6), Some(f / force - 1.0))
                }
                Claim::Fullness { value } => {
                    let f = c.area(stroke) / (c.eval(stroke) * stroke);
                    (format!("{value:.2}"), format!("{f:.3}"), Some(f / value - 1.0))
                }
                Claim::Eta { value } => (format!("{value:.2}"), format!("{:.3}", d.eta), Some(d.eta / value - 1.0)),
            };
            Row { statement: st.text, line: st.line, stated, preset, error }
        })
        .collect()
}

/// The calibration table of one preset as HTML rows (for its documentation page).
pub fn table_html(s: &Spec, rows: &[Row]) -> String {
    let mut h = format!("<h3>Calibration of {}</h3><table><tr><th>monograph statement</th><th>line</th><th>stated</th><th>preset gives</th><th>error</th></tr>", s.name);
    for r in rows {
        let e = r.error.map_or("bound holds".to_string(), |e| format!("{:+.2} %", 100.0 * e));
        h.push_str(&format!("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{e}</td></tr>", r.statement, r.line, r.stated, r.preset));
    }
    h.push_str(&format!("</table><p>Choices: {} {}</p>", s.choices, COMMON_CHOICES));
    h
}

/// Rust source of `catalogue/fitted.rs` for fitted data (written by the calibration tool).
pub fn fitted_source(fitted: &[GearData]) -> String {
    let table = |t: &[(f64, f64); MAX_POINTS]| {
        let cells: Vec<String> = t.iter().map(|(x, s)| format!("({x:?}, {s:?})")).collect();
        format!("[{}]", cells.join(", "))
    };
    let mut out = String::from(
        "// Written by `cargo run --release -p railfmu-calibrate` from `SPECS`: do not edit.\n\
// The test `catalogue_is_current` re-runs the fit and fails when this file is stale.\n\n\
/// Fitted presets, in `SPECS` order.\npub const FITTED: [GearData; ",
    );
    out.push_str(&format!("{}] = [\n", fitted.len()));
    for (d, s) in fitted.iter().zip(SPECS.iter()) {
        out.push_str(&format!(
            "    // {}\n    GearData {{\n        loading: {},\n        n: {},\n        eta: {:?},\n        unloading: {},\n        n_u: {},\n        k_b: {:?},\n        k_k: {:?},\n        beta_k: {:?},\n        gap: {:?},\n        n_gears: {},\n        c_housing: {:?},\n        g_housing: {:?},\n    }},\n",
            s.name,
            table(&d.loading),
            d.n,
            d.eta,
            table(&d.unloading),
            d.n_u,
            d.k_b,
            d.k_k,
            d.beta_k,
            d.gap,
            d.n_gears,
            d.c_housing,
            d.g_housing
        ));
    }
    out.push_str("];\n");
    out
}

/// The calibration table of every preset as Markdown (`fmu/CALIBRATION.md`).
pub fn calibration_markdown(fitted: &[GearData]) -> String {
    let mut md = String::from(
        "# Draft-gear catalogue: calibration against the monograph\n\n\
Written by `cargo run --release -p railfmu-calibrate`; the test `catalogue_is_current` checks it is current.\n\
Each preset is fitted without hand tuning (`src/models/friction_gear/catalogue/`): the loading line through the\n\
stated energy capacities in closed form, and the structure stiffness k_k by bisection on simulated collisions of\n\
two cars of the stated mass. Energy capacity is the area under the quasi-static loading line up to the force\n\
(10.1, line 2688); collision speeds come from collisions of two equal cars, one at rest, both with the preset's gear.\n\n",
    );
    md.push_str(&format!("Common choices: {COMMON_CHOICES}\n\n"));
    md.push_str("| preset | statement | line | stated | preset gives | error |\n|---|---|---|---|---|---|\n");
    for (d, s) in fitted.iter().zip(SPECS.iter()) {
        for r in evaluate(s, d) {
            let e = r.error.map_or("bound holds".to_string(), |e| format!("{:+.2} %", 100.0 * e));
            md.push_str(&format!("| {} | {} | {} | {} | {} | {} |\n", s.id, r.statement, r.line, r.stated, r.preset, e));
        }
    }
    md.push_str("\n| preset | stroke mm | S_l(0) kN | S_l(stroke) kN | eta | k_k MN/m | choices |\n|---|---|---|---|---|---|---|\n");
    for (d, s) in fitted.iter().zip(SPECS.iter()) {
        let p = params_of(d);
        let c = &p.gear().loading;
        md.push_str(&format!(
            "| {} | {:.1} | {:.0} | {:.0} | {:.3} | {:.1} | {} |\n",
            s.id,
            c.stroke() * 1e3,
            c.eval(0.0) * 1e-3,
            c.eval(c.stroke()) * 1e-3,
            d.eta,
            d.k_k * 1e-6,
            s.choices
        ));
    }
    md
}

/// The statements to check through the packaged FMUs, as JSON (`fmu/catalogue_claims.json`,
/// read by the fmpy suite): preset id → list of claims with SI numbers.
pub fn claims_json() -> String {
    let mut out = String::from("{\n");
    for (i, s) in SPECS.iter().enumerate() {
        let claims: Vec<String> = s
            .statements
            .iter()
            .filter_map(|st| match st.claim {
                Claim::Capacity { force, energy } => {
                    Some(format!("{{\"kind\": \"capacity\", \"force\": {force:?}, \"energy\": {energy:?}, \"line\": {}}}", st.line))
                }
                Claim::ClosureEnergy { energy } => {
                    Some(format!("{{\"kind\": \"closure_energy\", \"energy\": {energy:?}, \"line\": {}}}", st.line))
                }
                Claim::Collision { mass, speed, force } => Some(format!(
                    "{{\"kind\": \"collision\", \"mass\": {mass:?}, \"speed\": {speed:?}, \"force\": {force:?}, \"line\": {}}}",
                    st.line
                )),
                _ => None,
            })
            .collect();
        out.push_str(&format!("  \"{}\": [{}]{}\n", s.id, claims.join(", "), if i + 1 < SPECS.len() { "," } else { "" }));
    }
    out.push_str("}\n");
    out
}
