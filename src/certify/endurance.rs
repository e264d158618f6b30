//! Endurance test (10.1.2): on a pulsator, three cycles of 3000 loadings absorbing 25 %,
//! 1200 absorbing 50 % and 200 absorbing 85 % of the nominal energy capacity E_n
//! (at least 250 MJ in all); the static closing force before and after (a change of at
//! most 20 % is allowed) and the gear's temperature through the run. No more than
//! 600 kJ go into the gear in any 30 minutes (line 2727) and no more than 800 kJ in any
//! hour (recommended for endurance runs, line 2779), both as sliding windows: the
//! pulsator waits until the next loading fits, and the gear cools on its own thermal
//! model meanwhile. A programme that closes the gear (E_n above its capacity) or, at full
//! scale, absorbs less than 250 MJ gets no verdict.
//!
//! A loading compresses at the pulsator rate until the area under the loading line
//! reaches its target, then returns to q = 0 at the same rate. The run is quasi-static:
//! the sub-step is the communication step (`h_max`, where the FMU has it).

use super::static_test::{area, press_cycle, stroke_of, unload_to_zero, PressCycle};
use super::{CrossCheck, Device, Plot, Progress, Report, Rig, Series, Table};

#[derive(Clone, Debug)]
pub struct Endurance {
    /// (loadings, fraction of E_n) of one cycle.
    pub programme: Vec<(usize, f64)>,
    pub cycles: usize,
    /// Scales the numbers of loadings (1: the full programme).
    pub scale: f64,
    /// Nominal energy capacity [J]; None: the static loading line's energy at 2 MN.
    pub nominal_energy: Option<f64>,
    /// Pulsator rate [m/s] and communication step [s].
    pub rate: f64,
    pub step: f64,
    /// Thermal limits: at most this energy [J] in any window of this length [s] (sliding
    /// windows, each loading counted at its end); step while resting [s].
    pub limits: Vec<(f64, f64)>,
    pub rest_step: f64,
    pub stroke: Option<f64>,
}

impl Default for Endurance {
    fn default() -> Self {
        Endurance {
            programme: vec![(3000, 0.25), (1200, 0.50), (200, 0.85)],
            cycles: 3,
            scale: 1.0,
            nominal_energy: None,
            rate: 0.05,
            step: 1e-2,
            // 600 kJ in 30 min (line 2727) and the 800 kJ in an hour recommended for
            // endurance runs (line 2779).
            limits: vec![(600e3, 1800.0), (800e3, 3600.0)],
            rest_step: 60.0,
            stroke: None,
        }
    }
}

/// Energies introduced on a test's time line, held to thermal limits (at most `energy`
/// in any `window` sliding along it): the endurance test's and the drop test's.
#[derive(Clone, Debug, Default)]
pub struct HeatWindows {
    limits: Vec<(f64, f64)>,
    /// (time, energy) of the loadings that still fall in the longest window.
    recent: std::collections::VecDeque<(f64, f64)>,
    longest: f64,
}

impl HeatWindows {
    /// The limits (energy [J], window [s]), each a finite number > 0, or the error naming one.
    pub fn new(limits: &[(f64, f64)]) -> Result<HeatWindows, String> {
        if let Some((e, w)) = limits.iter().find(|(e, w)| !(*e > 0.0 && e.is_finite() && *w > 0.0 && w.is_finite())) {
            return Err(format!("thermal limit {e} J per {w} s: both must be finite numbers > 0"));
        }
        let longest = limits.iter().map(|l| l.1).fold(0.0, f64::max);
        Ok(HeatWindows { limits: limits.to_vec(), recent: Default::default(), longest })
    }

    /// The earliest time from `now` at which a loading of `energy` keeps every limit: the
    /// loadings so far leave a window as it slides past them.
    pub fn ready(&self, now: f64, energy: f64) -> f64 {
        let mut t = now;
        loop {
            let mut moved = false;
            for &(limit, window) in &self.limits {
                let inside: Vec<&(f64, f64)> = self.recent.iter().filter(|(te, _)| te + window > t).collect();
                let mut sum: f64 = inside.iter().map(|x| x.1).sum::<f64>() + energy;
                // Wait for the oldest loadings to leave the window until the new one fits
                // (a loading bigger than the limit alone goes when the window is empty).
                for &&(te, e) in &inside {
                    if sum <= limit || sum - energy <= 0.0 {
                        break;
                    }
                    sum -= e;
                    if te + window > t {
                        t = te + window;
                        moved = true;
                    }
                }
            }
            if !moved {
                return t;
            }
        }
    }

    /// A loading of `energy` at time `t`; loadings older than the longest window leave.
    pub fn add(&mut self, t: f64, energy: f64) {
        self.recent.push_back((t, energy));
        while self.recent.front().is_some_and(|&(te, _)| te + self.longest <= t) {
            self.recent.pop_front();
        }
    }
}

/// Fastest pulsator rate the test accepts [m/s] (10.1.2's quasi-static loading).
const MAX_RATE: f64 = 0.1;

/// One pulsator loading to loading-line energy `target`; (energy, stroke) reached.
fn loading(rig: &mut Rig, target: f64, st_k: f64, rate: f64, h: f64) -> Result<(f64, f64), String> {
    let (mut q, mut w) = (0.0, 0.0);
    let mut prev = (rig.stroke(0.0).max(0.0), -rig.last.s);
    let limit = (3.0 * st_k / (rate * h)).ceil() as usize;
    for _ in 0..limit {
        // The last step is shortened to land on the target (at the present force).
        let ahead = prev.1.max(1.0) * rate * h;
        let dt = if w + ahead > target { (h * (target - w) / ahead).max(1e-6 * h) } else { h };
        let s = rig.step(q, -rate, dt)?;
        q -= rate * dt;
        let x = rig.stroke(q);
        w += 0.5 * (prev.1 - s.s) * (x - prev.0);
        prev = (x, -s.s);
        if w >= target * (1.0 - 1e-3) || x >= st_k * (1.0 - 1e-9) {
            break;
        }
    }
    unload_to_zero(rig, q, rate, h)?;
    Ok((w, prev.0))
}

/// The cross-check run: three pulsator loadings of a fresh instance to 60 % of the
/// stroke and back, at the pulsator rate on a fixed step (the programme itself lands on
/// its energy targets with shortened steps, which a fixed-step replay cannot follow).
fn crosscheck_run(device: &Device, st_k: f64, rate: f64, h: f64) -> Result<Option<(Table, Table)>, String> {
    let mut rig = Rig::new(device, "crosscheck")?;
    rig.record();
    let n = (0.6 * st_k / (rate * h)).ceil() as usize;
    let mut q = 0.0;
    for _ in 0..3 {
        for v in [-rate, rate] {
            for _ in 0..n {
                rig.step(q, v, h)?;
                q += v * h;
            }
        }
    }
    Ok(rig.recorded())
}

/// Rests at q = 0 for `time`.
fn rest(rig: &mut Rig, time: f64, h: f64) -> Result<(), String> {
    let end = rig.t + time;
    while rig.t < end - 1e-9 {
        let dt = h.min(end - rig.t);
        rig.step(0.0, 0.0, dt)?;
    }
    Ok(())
}

/// Energy under the loading line up to force `p` (None: the line stays below it).
/// The energy along the loading line of `c` up to force `p` [N]; None where the line
/// ends below it (the gear closes first).
pub fn energy_at_force(c: &PressCycle, p: f64) -> Option<f64> {
    let i = c.loading.iter().position(|x| x.1 >= p)?;
    if i == 0 {
        return Some(0.0);
    }
    let ((x0, f0), (x1, f1)) = (c.loading[i - 1], c.loading[i]);
    let x = x0 + (x1 - x0) * (p - f0) / (f1 - f0);
    let mut line = c.loading[..i].to_vec();
    line.push((x, p));
    Some(area(&line))
}

pub fn run(device: &mut Device, p: &Endurance, progress: &dyn Progress) -> Result<Report, String> {
    device.require_kind(crate::fmi::meta::DeviceKind::DraftGear, "the endurance test of 10.1.2")?;
    let st_k = stroke_of(device, p.stroke)?;
    for (name, v) in [("--scale", p.scale), ("--rate", p.rate), ("--step", p.step)] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(format!("{name} = {v}: must be a finite number > 0"));
        }
    }
    if let Some(e) = p.nominal_energy {
        if !(e > 0.0 && e.is_finite()) {
            return Err(format!("--nominal-energy = {e}: must be a finite number > 0"));
        }
    }
    let mut heat = HeatWindows::new(&p.limits)?;
    // A pulsator presses quasi-statically: the static test's rates.
    if p.rate > MAX_RATE {
        return Err(format!("--rate = {} m/s: a pulsator loads quasi-statically, at most {MAX_RATE} m/s", p.rate));
    }
    let mut r = Report::new("endurance", "Endurance test (monograph 10.1.2)", &device.model, &device.path.display().to_string());
    super::fixture(device, &mut r, "pulsator");
    device.set_default("h_max", p.step.min(1e-2));
    r.setting(
        "programme per cycle",
        p.programme
            .iter()
            .map(|(n, f)| format!("{} x {:.0} %", ((*n as f64 * p.scale).round() as usize).max(1), f * 100.0))
            .collect::<Vec<_>>()
            .join(", "),
    );
    r.setting("cycles", p.cycles);
    r.setting("pulsator rate, step", format!("{} m/s, {} s", p.rate, p.step));
    r.setting(
        "thermal limits (any window)",
        p.limits.iter().map(|(e, w)| format!("{} kJ per {} min", e * 1e-3, w / 60.0)).collect::<Vec<_>>().join(", "),
    );
    for (n, v) in &device.sets {
        r.setting(&format!("parameter {n}"), v);
    }
    let static_rate = 0.01f64.min(p.rate);
    let mut rig = Rig::new(device, "endurance")?;
    let before = press_cycle(&mut rig, st_k, static_rate, 1e-3)?;
    let e_n = match p.nominal_energy {
        Some(e) => e,
        None => energy_at_force(&before, 2.0e6).unwrap_or_else(|| {
            r.notes.push("The gear closes below 2 MN: E_n is its static energy capacity.".into());
            area(&before.loading)
        }),
    };
    let total_loadings: usize = p.programme.iter().map(|(n, _)| ((*n as f64 * p.scale).round() as usize).max(1)).sum::<usize>() * p.cycles;
    let mut log = Table::new("loadings", &["time [s]", "level", "energy [J]", "stroke [m]", "total energy [J]", "temperature [K]"]);
    let (mut total, mut pauses, mut done, mut closed) = (0.0, 0usize, 0usize, 0usize);
    let mut t_max = rig.last.temperature;
    for _ in 0..p.cycles {
        for &(count, level) in &p.programme {
            let target = level * e_n;
            for _ in 0..((count as f64 * p.scale).round() as usize).max(1) {
                let ready = heat.ready(rig.t, target);
                if ready > rig.t {
                    let wait = ready - rig.t;
                    rest(&mut rig, wait, p.rest_step)?;
                    pauses += 1;
                }
                let (w, x) = loading(&mut rig, target, st_k, p.rate, p.step)?;
                closed += (x >= st_k * (1.0 - 1e-9)) as usize;
                total += w;
                heat.add(rig.t, w);
                done += 1;
                t_max = t_max.max(rig.last.temperature);
                log.rows.push(vec![rig.t, level, w, x, total, rig.last.temperature]);
                if done % 50 == 0 {
                    progress.update(done as u64, total_loadings as u64, "loadings");
                }
            }
        }
    }
    let after = press_cycle(&mut rig, st_k, static_rate, 1e-3)?;
    let change = after.closing_force / before.closing_force - 1.0;
    r.figure("E_n", "nominal energy capacity E_n used", e_n, "J", "kJ", 1e-3);
    r.figure("loadings", "loadings", done as f64, "", "", 1.0);
    r.figure("total_energy", "energy absorbed in all (loading lines)", total, "J", "MJ", 1e-6);
    r.figure("duration", "test duration", rig.t, "s", "h", 1.0 / 3600.0);
    r.figure("pauses", "cooling pauses", pauses as f64, "", "", 1.0);
    r.figure("closed_loadings", "loadings that closed the gear", closed as f64, "", "", 1.0);
    r.figure("P_before", "static closing force before", before.closing_force, "N", "MN", 1e-6);
    r.figure("P_after", "static closing force after", after.closing_force, "N", "MN", 1e-6);
    r.figure("P_change", "closing force change (allowed: 20 %)", change, "", "%", 100.0);
    r.temperature("T_max", "highest gear temperature", t_max);
    r.temperature("T_end", "gear temperature at the end", rig.last.temperature);
    // The verdict holds only for the programme the standard prescribes.
    let mut invalid = vec![];
    if closed > 0 {
        invalid.push(format!(
            "{closed} of {done} loadings closed the gear before absorbing their share of E_n = {:.1} kJ (E_n is more than this gear takes)",
            e_n * 1e-3
        ));
    }
    if p.scale == 1.0 && total < 250e6 {
        invalid.push(format!(
            "the programme absorbed {:.1} MJ, less than the 250 MJ required (E_n is too small for this programme)",
            total * 1e-6
        ));
    }
    // The verdict itself is the report's (the criteria of `monograph_criteria` or a
    // standard's); a programme the standard does not prescribe gets none.
    r.no_verdict = invalid;
    let pts_t: Vec<(f64, f64)> = log.rows.iter().map(|x| (x[0] / 3600.0, x[5] - 273.15)).collect();
    let pts_e: Vec<(f64, f64)> = log.rows.iter().map(|x| (x[0] / 3600.0, x[4] * 1e-6)).collect();
    if pts_t.iter().all(|p| p.1.is_finite()) {
        r.plots.push(Plot {
            file: "temperature.png".into(),
            title: "Gear temperature through the endurance run".into(),
            x_label: "time, h".into(),
            y_label: "temperature, °C".into(),
            series: vec![Series { label: "after each loading".into(), points: pts_t, dots: false }],
        });
    }
    r.plots.push(Plot {
        file: "energy.png".into(),
        title: "Energy absorbed through the endurance run".into(),
        x_label: "time, h".into(),
        y_label: "energy, MJ".into(),
        series: vec![Series { label: "total".into(), points: pts_e, dots: false }],
    });
    let mut chars = Plot {
        file: "force_stroke.png".into(),
        title: "Static characteristic before and after".into(),
        x_label: "stroke St, mm".into(),
        y_label: "force P, kN".into(),
        series: vec![],
    };
    for (c, label) in [(&before, "before"), (&after, "after")] {
        chars.series.push(Series {
            label: label.into(),
            points: c.loading.iter().chain(&c.unloading).map(|&(x, f)| (x * 1e3, f * 1e-3)).collect(),
            dots: false,
        });
    }
    r.plots.push(chars);
    r.traces.push(log);
    if let Some((inputs, reference)) = crosscheck_run(device, st_k, p.rate, p.step)? {
        let stop = inputs.rows.last().map_or(0.0, |x| x[0]);
        r.crosscheck = Some(CrossCheck { model: device.model.clone(), inputs, reference, step: p.step, stop });
    }
    progress.update(1, 1, "done");
    // The monograph's criteria (a standard's replace them: `Report::judge`).
    let criteria = super::monograph_criteria(&r.procedure);
    r.judge(&criteria);
    Ok(r)
}
