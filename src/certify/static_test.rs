//! Static test (10.1.2): quasi-static compression to the full stroke and unloading, three
//! times, at a rate ≤ 0.05 m/s on a press; the figures from the third: initial force P0,
//! closing force P_st,max, static energy capacity W_st (area under the loading line),
//! back-stroke energy W_B (area under the unloading line), η = (W_a − W_B)/W_a; then a
//! fourth loading to 1.2 MN held for 30 min under force control: the stroke change ε.

use super::{Device, Plot, Progress, Report, Rig, Series, Table};

#[derive(Clone, Debug)]
pub struct StaticTest {
    /// Press rate [m/s] (at most 0.05).
    pub rate: f64,
    /// Communication step [s].
    pub step: f64,
    pub cycles: usize,
    /// Held force [N] and time [s] of the fourth loading.
    pub hold_force: f64,
    pub hold_time: f64,
    /// Structural stroke St_k [m]; None: from the FMU's parameters.
    pub stroke: Option<f64>,
    /// The extreme temperatures [K] of the runs after the normal one (line 2684: −60 ± 5 °C
    /// and +50 ± 5 °C), applied to every temperature parameter of [`TEMPERATURES`] the FMU
    /// has; empty: none.
    pub extremes: Vec<f64>,
}

impl Default for StaticTest {
    fn default() -> Self {
        StaticTest { rate: 0.01, step: 1e-3, cycles: 3, hold_force: 1.2e6, hold_time: 1800.0, stroke: None, extremes: vec![213.15, 323.15] }
    }
}

/// The temperature parameters an extreme-temperature run sets: the gear's start
/// temperature and its surroundings' (a gas chamber's filling temperature stays: it was
/// filled in the works).
pub const TEMPERATURES: [&str; 2] = ["T_start", "T_ambient"];

/// One press cycle: (stroke, force) along the loading and the unloading line.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PressCycle {
    pub loading: Vec<(f64, f64)>,
    pub unloading: Vec<(f64, f64)>,
    /// Force at the structural stroke, the loading line extrapolated to St_k from its
    /// last two points before closure (the press stops there).
    pub closing_force: f64,
}

/// Area under a (stroke, force) line, in the order of its points: positive for a
/// loading line, and for an unloading line taken from St_max down.
pub fn area(line: &[(f64, f64)]) -> f64 {
    line.windows(2).map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0)).sum::<f64>().abs()
}

/// The structural stroke from the settings or the FMU, or a named error.
pub fn stroke_of(device: &Device, given: Option<f64>) -> Result<f64, String> {
    device.check_interface()?;
    given.or_else(|| device.structural_stroke()).filter(|s| *s > 0.0).ok_or_else(|| {
        format!("{}: no structural stroke in the FMU's parameters (`stroke` or `x_<n_points>`): give --stroke", device.model)
    })
}

/// Compresses from q = 0 at `rate` until the gear stroke reaches `st_k`, then returns
/// to q = 0. Stops with an error if the stroke is not reached within 3·St_k of press
/// travel.
pub fn press_cycle(rig: &mut Rig, st_k: f64, rate: f64, h: f64) -> Result<PressCycle, String> {
    let mut c = PressCycle::default();
    let dq = rate * h;
    let mut q = 0.0;
    c.loading.push((rig.stroke(q).max(0.0), -rig.last.s));
    let limit = (3.0 * st_k / dq).ceil() as usize + 10;
    for _ in 0..limit {
        let s = rig.step(q, -rate, h)?;
        q -= dq;
        let x = rig.stroke(q);
        if x >= st_k * (1.0 - 1e-9) {
            // Closure within this step: the press stops at St_k on the loading line.
            let n = c.loading.len();
            let p = if n >= 2 {
                let ((x1, p1), (x2, p2)) = (c.loading[n - 2], c.loading[n - 1]);
                if x2 > x1 {
                    p2 + (p2 - p1) / (x2 - x1) * (st_k - x2)
                } else {
                    p2
                }
            } else {
                -s.s
            };
            c.closing_force = p;
            c.loading.push((st_k, p));
            c.unloading.push((st_k, p));
            c.unloading.extend(unload_to_zero(rig, q, rate, h)?);
            return Ok(c);
        }
        c.loading.push((x, -s.s));
    }
    Err(format!("the gear did not reach its structural stroke {st_k} m within {} m of press travel", 3.0 * st_k))
}

/// Back from q to 0 at `rate`; the (stroke, force) points passed on the way.
pub fn unload_to_zero(rig: &mut Rig, mut q: f64, rate: f64, h: f64) -> Result<Vec<(f64, f64)>, String> {
    let n = (-q / (rate * h)).ceil().max(1.0) as usize;
    let dq = -q / n as f64;
    let mut line = Vec::with_capacity(n);
    for i in 0..n {
        let s = rig.step(q, dq / h, h)?;
        q = if i + 1 == n { 0.0 } else { q + dq };
        line.push((rig.stroke(q).max(0.0), -s.s));
    }
    Ok(line)
}

/// Initial force P0: the force where the loading line turns from the steep start onto
/// the working branch (the first point after which the slope falls below three times
/// the median slope of the line between 10 % and 90 % of the stroke).
pub fn initial_force(loading: &[(f64, f64)], st_k: f64) -> f64 {
    let slopes: Vec<(f64, f64)> =
        loading.windows(2).filter(|w| w[1].0 > w[0].0).map(|w| (w[1].0, (w[1].1 - w[0].1) / (w[1].0 - w[0].0))).collect();
    let mut mid: Vec<f64> = slopes.iter().filter(|s| s.0 > 0.1 * st_k && s.0 < 0.9 * st_k).map(|s| s.1).collect();
    if mid.is_empty() {
        return f64::NAN;
    }
    mid.sort_by(f64::total_cmp);
    let median = mid[mid.len() / 2];
    for w in loading.windows(2) {
        if w[1].0 > w[0].0 && (w[1].1 - w[0].1) / (w[1].0 - w[0].0) < 3.0 * median.abs() {
            return w[0].1;
        }
    }
    f64::NAN
}

/// Loads to `force` and holds it for `time` under force control; the stroke change.
fn hold(rig: &mut Rig, force: f64, time: f64, rate: f64, h: f64, st_k: f64) -> Result<Option<(f64, Table)>, String> {
    let dq = rate * h;
    let (mut q, mut k_max) = (0.0, 0.0f64);
    let mut prev = (0.0, -rig.last.s);
    loop {
        let s = rig.step(q, -rate, h)?;
        q -= dq;
        let p = -s.s;
        if -q > prev.0 {
            k_max = k_max.max((p - prev.1) / (-q - prev.0));
        }
        prev = (-q, p);
        if p >= force {
            break;
        }
        if rig.stroke(q) >= st_k * (1.0 - 1e-9) || -q > 3.0 * st_k {
            unload_to_zero(rig, q, rate, h)?;
            return Ok(None);
        }
    }
    // Force control: the press corrects by (P* − P)/k_max per step, k_max the steepest
    // slope met on the way up (stable on every branch of the characteristic).
    let x0 = rig.stroke(q);
    let mut trace = Table::new("hold", &["time [s]", "stroke [m]", "force [N]"]);
    let h_hold = 1.0f64.min(time / 10.0).max(h);
    let n = (time / h_hold).round() as usize;
    for _ in 0..n {
        let target = q - (force - (-rig.last.s)) / k_max.max(1.0);
        let s = rig.step(q, (target - q) / h_hold, h_hold)?;
        q = target;
        trace.rows.push(vec![rig.t, rig.stroke(q), -s.s]);
    }
    let change = rig.stroke(q) - x0;
    unload_to_zero(rig, q, rate, h)?;
    Ok(Some((change, trace)))
}

/// Runs the static test. Where the FMU has them, element k is made a rigid press
/// fixture (`k_k`) and the sub-step is the communication step (`h_max`), unless set.
pub fn run(device: &mut Device, p: &StaticTest, progress: &dyn Progress) -> Result<Report, String> {
    device.require_kind(crate::fmi::meta::DeviceKind::DraftGear, "the static test of 10.1.2")?;
    if !(p.rate > 0.0 && p.rate <= 0.05) {
        return Err(format!("rate = {} m/s: the static test presses at 0 < rate <= 0.05 m/s", p.rate));
    }
    if !(p.hold_time >= 0.0 && p.hold_time.is_finite()) {
        return Err(format!("--hold = {} s: the time the force is held must be a finite number >= 0", p.hold_time));
    }
    if !(p.hold_force > 0.0 && p.hold_force.is_finite() && p.step > 0.0 && p.step.is_finite()) {
        return Err(format!("held force {} N, step {} s: must be finite numbers > 0", p.hold_force, p.step));
    }
    let st_k = stroke_of(device, p.stroke)?;
    device.set_default("h_max", p.step);
    let mut r = Report::new("static", "Static test (monograph 10.1.2)", &device.model, &device.path.display().to_string());
    r.setting("press rate", format!("{} m/s", p.rate));
    r.setting("communication step", format!("{} s", p.step));
    r.setting("structural stroke St_k", format!("{} mm", st_k * 1e3));
    r.setting("loadings", p.cycles);
    r.setting("held force, time", format!("{} kN, {} s", p.hold_force * 1e-3, p.hold_time));
    super::fixture(device, &mut r, "press");
    for (n, v) in &device.sets {
        r.setting(&format!("parameter {n}"), v);
    }
    let mut rig = Rig::new(device, "static")?;
    rig.record();
    let mut cycles = vec![];
    for i in 0..p.cycles.max(1) {
        progress.update(i as u64, p.cycles as u64 + 1, "press cycles");
        cycles.push(press_cycle(&mut rig, st_k, p.rate, p.step)?);
    }
    let (inputs, reference) = rig.recorded().unwrap_or_else(|| (Table::new("", &[]), Table::new("", &[])));
    let last = cycles.last().cloned().unwrap_or_default();
    progress.update(p.cycles as u64, p.cycles as u64 + 1, "held force");
    let held = hold(&mut rig, p.hold_force, p.hold_time, p.rate, p.step, st_k)?;
    let w_a = area(&last.loading);
    let w_b = area(&last.unloading);
    r.figure("P0", "initial force P0", initial_force(&last.loading, st_k), "N", "kN", 1e-3);
    r.figure("P_st_max", "closing force P_st,max", last.closing_force, "N", "kN", 1e-3);
    r.figure("W_st", "static energy capacity W_st = W_a", w_a, "J", "kJ", 1e-3);
    r.figure("W_B", "back-stroke energy W_B", w_b, "J", "kJ", 1e-3);
    r.figure("eta", "irreversible absorption coefficient eta", (w_a - w_b) / w_a, "", "%", 100.0);
    match &held {
        Some((change, _)) => r.figure("stroke_change", "stroke change under the held force", *change, "m", "mm", 1e-3),
        None => {
            r.figure("stroke_change", "stroke change under the held force", f64::NAN, "m", "mm", 1e-3);
            r.notes.push(format!("The gear closes below {} kN: no held-force test.", p.hold_force * 1e-3));
        }
    }
    // The extreme temperatures (line 2690): the closing force as a percentage of the
    // normal one, and η, from the third loading at each.
    let present: Vec<&str> = TEMPERATURES.iter().copied().filter(|n| device.var(n).is_some_and(|v| v.causality == "parameter")).collect();
    if !p.extremes.is_empty() && present.is_empty() {
        r.notes.push("The FMU has no temperature parameter (T_start, T_ambient): no extreme-temperature runs.".into());
    } else if !p.extremes.is_empty() {
        let mut extremes =
            Table::new("extreme_temperatures", &["temperature [K]", "closing force [N]", "closing force [% of normal]", "eta [%]"]);
        for (k, &temp) in p.extremes.iter().enumerate() {
            if !(temp > 0.0 && temp.is_finite()) {
                return Err(format!("extreme temperature {temp} K: must be a finite number > 0"));
            }
            progress.update(k as u64, p.extremes.len() as u64, "extreme temperatures");
            let mut cold = device.clone();
            for n in &present {
                cold.set(n, temp)?;
            }
            let at = format!("{:+.0} degC", temp - 273.15);
            // A temperature the FMU refuses (outside its parameter's range, or its gas
            // law's data) is no run: said, and the others go on.
            let mut rig = match Rig::new(&cold, "extreme") {
                Ok(rig) => rig,
                Err(e) => {
                    r.notes.push(format!("No run at {at}: {e}"));
                    r.undetermined(
                        &format!("P_st_max_{k}"),
                        &format!("closing force at {at}, of the normal one"),
                        "",
                        "%",
                        100.0,
                        "the FMU does not take this temperature",
                    );
                    r.undetermined(&format!("eta_{k}"), &format!("eta at {at}"), "", "%", 100.0, "the FMU does not take this temperature");
                    continue;
                }
            };
            let mut c = PressCycle::default();
            for _ in 0..p.cycles.max(1) {
                c = press_cycle(&mut rig, st_k, p.rate, p.step)?;
            }
            let (wa, wb) = (area(&c.loading), area(&c.unloading));
            let (share, eta) = (c.closing_force / last.closing_force, (wa - wb) / wa);
            extremes.rows.push(vec![temp, c.closing_force, 100.0 * share, 100.0 * eta]);
            r.figure(&format!("P_st_max_{k}"), &format!("closing force at {at}, of the normal one"), share, "", "%", 100.0);
            r.figure(&format!("eta_{k}"), &format!("eta at {at}"), eta, "", "%", 100.0);
        }
        r.setting(
            "extreme temperatures",
            format!("{} (set: {})", p.extremes.iter().map(|t| format!("{:.2} K", t)).collect::<Vec<_>>().join(", "), present.join(", ")),
        );
        r.tables.push(extremes);
    }
    let mut diagram = Table::new("power_characteristic", &["cycle", "branch (0 loading, 1 unloading)", "stroke [m]", "force [N]"]);
    let mut plot = Plot {
        file: "force_stroke.png".into(),
        title: "Static power characteristic".into(),
        x_label: "stroke St, mm".into(),
        y_label: "force P, kN".into(),
        series: vec![],
    };
    for (i, c) in cycles.iter().enumerate() {
        for (b, line) in [&c.loading, &c.unloading].into_iter().enumerate() {
            for &(x, f) in line {
                diagram.rows.push(vec![(i + 1) as f64, b as f64, x, f]);
            }
        }
        let pts = c.loading.iter().chain(&c.unloading).map(|&(x, f)| (x * 1e3, f * 1e-3)).collect();
        plot.series.push(Series { label: format!("loading {}", i + 1), points: pts, dots: false });
    }
    r.traces.push(diagram);
    if let Some((_, t)) = held {
        r.traces.push(t);
    }
    r.plots.push(plot);
    let stop = inputs.rows.last().map_or(0.0, |x| x[0]);
    r.crosscheck = Some(super::CrossCheck { model: device.model.clone(), inputs, reference, step: p.step, stop });
    progress.update(p.cycles as u64 + 1, p.cycles as u64 + 1, "done");
    // The monograph's criteria (a standard's replace them: `Report::judge`).
    let criteria = super::monograph_criteria(&r.procedure);
    r.judge(&criteria);
    Ok(r)
}
