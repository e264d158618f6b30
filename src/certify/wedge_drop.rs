//! "Dropping from wedges" (monograph 10.3): a sprung mass on the FMU under test is
//! settled on it under gravity, dropped, and its transient analysed into frequency
//! characteristics and the natural frequencies and damping of (10.8)-(10.12) (see
//! [`super::frf`]). The same analysis serves a user's own recorded series
//! ([`analyse`], the `railfmu identify` command).
//!
//! # The master
//! One body of mass M on the FMU, its displacement z downwards (compression), the
//! FMU's q = −z, v = −ż and its force S (negative in compression) acting on the body:
//! `M·z̈ = M·g + S`, velocity Verlet at the communication step.
//! * **Settling.** The body is lowered onto the FMU at 10 mm/s until the FMU carries
//!   M·g (a friction set then sits on its loading branch, as a car lowered onto its
//!   springs), then let go with a damper to ground of time constant 50 ms
//!   (c = M/0.05 s) for `settle` seconds, which takes out what the lowering's rate left
//!   in the force.
//! * **Drop.** At t₀ the damper is gone and the body gets the speed √(2gH) of a fall
//!   from the wedge height H. This is the idealisation the method rests on: the
//!   record starts at x(t₀) = 0 with a non-zero rate, so it is an impulse response
//!   (the wheel's own fall and landing are far shorter than the body's period).
//! * **Record.** The reaction's dynamic part R − R(t₀) (the default, as the
//!   monograph's Figure 10.3 records a force: a friction set comes to rest shifted from
//!   its start, but carrying the weight again) or x(t) = z(t) − z(t₀) (for an elastic
//!   suspension the impulse response itself, x(t₀) = 0). The force of a damped
//!   suspension is (k + iωc)·Z rather than ∝ Z: the AFC estimates stay within 2.5 % up
//!   to ζ = 0.3, but k_im is 20 % low there (tests/frf.rs); where the displacement dies
//!   out, it is the better signal.
//!   sampled at the recording rate f_qu, padded with zeros to N = 2ⁿ ≥ 16 384 points.
//!   The whole record is used by default; the 5 % end of 10.3 (the recorder switched
//!   off at T, after which the record stays within 5 % of its largest value) is an
//!   option, for it biases the damping of a lightly damped system (tests/frf.rs).

use super::frf::{self, Spectrum};
use super::{Carried, Device, Plot, Progress, Report, Rig, Series, Table};

use crate::models::units::GRAVITY as G;

/// Time constant of the settling damper [s].
const SETTLE_TAU: f64 = 0.05;
/// The rate the body is lowered at before it is let go [m/s], and how far at most [m].
const LOWER_RATE: f64 = 0.01;
const LOWER_LIMIT: f64 = 2.0;
/// The largest error of the drop's energy balance a valid run may have.
const BALANCE_LIMIT: f64 = 1e-2;

/// Which signal of the drop is analysed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// The body's displacement from its position at the drop [m].
    Displacement,
    /// The reaction's dynamic part R − R(t₀) [N] (R = −S).
    Force,
}

/// Settings of the analysis of one record.
#[derive(Clone, Debug, PartialEq)]
pub struct Analysis {
    /// The record counts as ended once it stays within this share of its largest
    /// magnitude (10.3: 0.05); 0 (the default) keeps the whole record.
    pub cut: f64,
    /// Least number of transform points (10.3 prefers 16 384).
    pub points: usize,
    /// Resonances below this share of the largest amplitude are not listed.
    pub min_level: f64,
}

impl Default for Analysis {
    fn default() -> Self {
        // The whole record: the 5 % end of 10.3 is there for measured records, and on a
        // lightly damped transient its truncation costs the damping estimates dearly
        // (tests/frf.rs: k_a 38 % off at ζ = 0.05). `cut = 0.05` gives it.
        Analysis { cut: 0.0, points: frf::PREFERRED_POINTS, min_level: frf::FIVE_PERCENT }
    }
}

/// The drop test's settings.
#[derive(Clone, Debug, PartialEq)]
pub struct WedgeDrop {
    /// Sprung mass carried by the FMU [kg].
    pub mass: f64,
    /// Wedge height H [m].
    pub drop: f64,
    /// Communication step [s].
    pub step: f64,
    /// Settling time before the drop [s].
    pub settle: f64,
    /// Time recorded after the drop [s].
    pub duration: f64,
    /// Recording (quantization) rate f_qu [Hz] (10.3: 100-200 Hz).
    pub sample_rate: f64,
    pub signal: Signal,
    pub analysis: Analysis,
}

impl Default for WedgeDrop {
    fn default() -> Self {
        WedgeDrop {
            // One spring set's share of a loaded eight-wheel gondola (about 84 t sprung).
            mass: 21e3,
            drop: 0.01,
            step: 1e-3,
            settle: 20.0,
            duration: 40.0,
            sample_rate: 200.0,
            // The reaction, as Figure 10.3's record: it returns to 0 once the body rests,
            // where a friction set's displacement stays shifted (10.3 says so).
            signal: Signal::Force,
            analysis: Analysis::default(),
        }
    }
}

fn check(name: &str, value: f64, ok: bool, what: &str) -> Result<(), String> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(format!("{name} = {value}: {what}"))
    }
}

impl WedgeDrop {
    /// Every setting in its range, before anything runs.
    pub fn validate(&self) -> Result<(), String> {
        check("mass", self.mass, self.mass > 0.0, "must be > 0 kg")?;
        check("drop", self.drop, self.drop > 0.0 && self.drop <= 0.1, "the wedge height must be in (0, 0.1] m")?;
        check("step", self.step, self.step > 0.0 && self.step <= 0.01, "must be in (0, 0.01] s")?;
        check("settle", self.settle, (0.0..=3600.0).contains(&self.settle), "must be in [0, 3600] s")?;
        check("duration", self.duration, self.duration > 0.0 && self.duration <= 3600.0, "must be in (0, 3600] s")?;
        let per_sample = 1.0 / (self.sample_rate * self.step);
        check(
            "sample-rate",
            self.sample_rate,
            self.sample_rate > 0.0 && per_sample >= 1.0 && (per_sample - per_sample.round()).abs() < 1e-9,
            &format!("must divide the communication rate 1/step = {} Hz", 1.0 / self.step),
        )?;
        self.analysis.validate()
    }
}

impl Analysis {
    pub fn validate(&self) -> Result<(), String> {
        check("cut", self.cut, (0.0..1.0).contains(&self.cut), "must be in [0, 1)")?;
        check("min-level", self.min_level, self.min_level > 0.0 && self.min_level <= 1.0, "must be in (0, 1]")?;
        if !(16..=1 << 24).contains(&self.points) {
            return Err(format!("points = {}: must be in 16 ... 16777216", self.points));
        }
        Ok(())
    }
}

/// Runs the drop on `device` and analyses it.
pub fn run(device: &mut Device, p: &WedgeDrop, progress: &dyn Progress) -> Result<Report, String> {
    p.validate()?;
    device.check_interface()?;
    let mut report =
        Report::new("frf", "Dropping from wedges: frequency characteristics (10.3)", &device.model, &device.path.display().to_string());
    if device.set_default("R_ST", p.mass * G) {
        report.notes.push(format!("R_ST = {:.1} N: the static load of the sprung mass.", p.mass * G));
    }
    let mut rig = Rig::new(device, "wedge-drop")?;
    let h = p.step;
    let m = p.mass;
    // The body, z down: M·z̈ = M·g + S.
    let mut body = Carried { m, weight: m * G, z: 0.0, zd: 0.0, s: rig.last.s };
    let settle_steps = (p.settle / h).round() as usize;
    let record_steps = (p.duration / h).round() as usize;
    let total = (settle_steps + record_steps) as u64;
    // Lowered onto the FMU at a slow, steady rate until it carries the weight (a
    // friction set then sits on its loading branch)...
    let mut lowered = 0.0;
    while body.s > -m * G {
        if lowered > LOWER_LIMIT {
            return Err(format!(
                "the FMU does not carry the weight M g = {:.1} kN within {LOWER_LIMIT} m of compression (it reaches {:.1} kN)",
                m * G * 1e-3,
                -body.s * 1e-3
            ));
        }
        body.s = rig.step(-body.z, -LOWER_RATE, h)?.s;
        body.z += LOWER_RATE * h;
        lowered += LOWER_RATE * h;
    }
    // ...then let go, with a damper to ground that takes out what the lowering's rate
    // left over (the viscous part of the force), from rest.
    for k in 0..settle_steps {
        body.step(&mut rig, h, m / SETTLE_TAU)?;
        if k % 1000 == 0 {
            progress.update(k as u64, total, "settling");
        }
    }
    let (z0, r0) = (body.z, -body.s);
    report.figure("z_static", "Static compression under M g", z0, "m", "mm", 1e3);
    report.figure("R_static", "Static reaction R(t0)", r0, "N", "kN", 1e-3);
    if (r0 - m * G).abs() > 0.01 * m * G {
        report.notes.push(format!(
            "After settling the FMU carries {:.1} kN of the {:.1} kN weight (the friction's dead zone holds the rest, or settle longer).",
            r0 * 1e-3,
            m * G * 1e-3
        ));
    }
    body.zd = (2.0 * G * p.drop).sqrt();
    let every = (1.0 / (p.sample_rate * h)).round() as usize;
    let mut trace = Table::new("drop_record", &["time", "x", "R_D"]);
    trace.rows.push(vec![0.0, 0.0, 0.0]);
    // The drop's energy: the body's kinetic and potential energy and the work the FMU
    // took stay at ½·M·v₀²; a master step too long for the FMU's stiffness breaks it.
    let e0 = 0.5 * m * body.zd * body.zd;
    let fmu_energy = |rig: &Rig| rig.last.e_abs + rig.last.e_stored;
    let w0 = fmu_energy(&rig);
    let mut worst = 0.0f64;
    for k in 1..=record_steps {
        body.step(&mut rig, h, 0.0)?;
        if k % every == 0 {
            trace.rows.push(vec![k as f64 * h, body.z - z0, -body.s - r0]);
        }
        if w0.is_finite() {
            let balance = 0.5 * m * body.zd * body.zd - m * G * (body.z - z0) + fmu_energy(&rig) - w0 - e0;
            worst = worst.max(balance.abs() / e0);
            if balance.is_nan() || worst > BALANCE_LIMIT {
                return Err(format!(
                    "the drop's energy balance is off by {:.3e} of the drop energy at t = {:.4} s (limit {BALANCE_LIMIT:e}): the master's step {h} s is too long for the FMU's stiffness under this mass; use a smaller --step",
                    worst,
                    k as f64 * h
                ));
            }
        }
        if k % 1000 == 0 {
            progress.update((settle_steps + k) as u64, total, "recording");
        }
    }
    if w0.is_finite() {
        report.figure("balance", "Energy balance of the drop (share of M v0^2/2, worst)", worst, "", "", 1.0);
    }
    report.setting("sprung mass M [kg]", p.mass);
    report.setting("wedge height H [m]", p.drop);
    report.setting("drop speed sqrt(2 g H) [m/s]", (2.0 * G * p.drop).sqrt());
    report.setting("communication step [s]", p.step);
    report.setting("settling [s]", p.settle);
    report.setting("recorded [s]", p.duration);
    report.setting("recording rate f_qu [Hz]", p.sample_rate);
    let column = match p.signal {
        Signal::Displacement => "x",
        Signal::Force => "R_D",
    };
    report.setting("analysed signal", column);
    let x = trace.column(column).expect("recorded");
    let dt = 1.0 / p.sample_rate;
    report.traces.push(trace);
    analyse(&mut report, &x, dt, &p.analysis, column)?;
    Ok(report)
}

/// Analyses the record `x` sampled every `dt` seconds into `report`: the resonances'
/// table and figures, the characteristics (CSV, AFC and IFC plots).
pub fn analyse(report: &mut Report, x: &[f64], dt: f64, a: &Analysis, name: &str) -> Result<Vec<frf::Resonance>, String> {
    a.validate()?;
    if x.len() < 8 {
        return Err(format!("the series `{name}` has {} samples: at least 8 are needed", x.len()));
    }
    if x.iter().any(|v| !v.is_finite()) {
        return Err(format!("the series `{name}` holds a value that is not a finite number"));
    }
    // 10.3's record is a transient that has died out (x(t > T) ≈ 0): one that still
    // swings at its end is truncated, and its characteristics are those of the cut.
    let max = x.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let tail = x[x.len() - x.len().div_ceil(20)..].iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if tail > frf::FIVE_PERCENT * max {
        return Err(format!(
            "the series `{name}` is too short: it has not died out (its last 5 % of samples reach {:.1} % of its largest value; 10.3 needs a record that ends below 5 %, returning to zero)",
            100.0 * tail / max
        ));
    }
    let end = if a.cut > 0.0 { frf::record_end(x, a.cut) } else { x.len() };
    if end < 8 {
        return Err(format!("the series `{name}` is zero or dies out within {end} samples"));
    }
    let record = &x[..end];
    let spectrum = Spectrum::of(record, dt, a.points);
    let n = spectrum.z.len();
    report.setting("record used T [s]", format!("{} ({} of {} samples)", end as f64 * dt, end, x.len()));
    report.setting("transform points N", 2 * (n - 1));
    report.setting("frequency resolution [Hz]", spectrum.df);
    let found = frf::resonances(&spectrum, a.min_level);
    let Some(main) = found.iter().max_by(|p, q| p.a_r.total_cmp(&q.a_r)) else {
        return Err(format!("the series `{name}` shows no resonance (no local maximum of its amplitude characteristic)"));
    };
    // A resonance must be carried by the record, not by its padding: two periods of it
    // within T. Below that a maximum is the ripple of the record's end.
    let t_record = end as f64 * dt;
    if t_record * main.f_r < 2.0 {
        return Err(format!(
            "the series `{name}` is too short for its resonance: {t_record:.4} s recorded, two periods of {:.4} Hz need {:.4} s",
            main.f_r,
            2.0 / main.f_r
        ));
    }
    let main = main.clone();
    let (list, ripple): (Vec<_>, Vec<_>) = found.into_iter().partition(|r| t_record * r.f_r >= 2.0);
    if !ripple.is_empty() {
        report.notes.push(format!(
            "{} maxima below {:.4} Hz (fewer than two periods in the {t_record:.3} s record) are left out as the ripple of the record's end.",
            ripple.len(),
            2.0 / t_record
        ));
    }
    let nan = |o: Option<f64>| o.unwrap_or(f64::NAN);
    let mut table = Table::new("resonances", &["f_r [Hz]", "f_a [Hz]", "f_im [Hz]", "k_a [1/s]", "k_im [1/s]", "A(f_r)", "h [1/s]"]);
    for r in &list {
        table.rows.push(vec![r.f_r, nan(r.f_a), nan(r.f_im), nan(r.k_a), nan(r.k_im), r.a_r, nan(r.h)]);
    }
    for (key, label, v, unit) in [
        ("f_r", "Main resonance f_r (10.12)", main.f_r, "Hz"),
        ("f_a", "Natural frequency from the AFC f_a (10.9)", nan(main.f_a), "Hz"),
        ("f_im", "Natural frequency from the IFC f_im (10.11)", nan(main.f_im), "Hz"),
        ("k_a", "Damping coefficient from the AFC k_a (10.8)", nan(main.k_a), "1/s"),
        ("k_im", "Damping coefficient from the IFC k_im (10.10)", nan(main.k_im), "1/s"),
        ("h", "Damping coefficient from the 0.7 level h", nan(main.h), "1/s"),
    ] {
        report.figure(key, label, v, unit, unit, 1.0);
    }
    if main.k_im.is_none() {
        report.notes.push("k_im: (10.10) has no solution at the main resonance (the asterisk of Table 10.2).".into());
    }
    if let (Some(ka), Some(ki)) = (main.k_a, main.k_im) {
        report.notes.push(format!(
            "k_a and k_im differ by {:.1} % at the main resonance: the closer, the better the system is described there as one degree of freedom (10.3).",
            100.0 * (ka - ki).abs() / ka.max(ki)
        ));
    }
    report.tables.push(table);
    // The characteristics up to five times the highest listed resonance.
    let f_top = 5.0 * list.iter().map(|r| r.f_r).fold(0.0, f64::max);
    let shown = ((f_top / spectrum.df).ceil() as usize).min(n - 1);
    let mut chars = Table::new("frequency_characteristics", &["f", "A", "I", "Re"]);
    for k in 0..=shown {
        chars.rows.push(vec![spectrum.frequency(k), spectrum.amplitude(k), spectrum.imaginary(k), spectrum.z[k].re]);
    }
    // One plot per characteristic: the curve and the resonances marked on it.
    for (col, file, what, axis, label) in
        [(1, "afc.png", "Amplitude", "A(f)", "A(f) = |Z(f)|"), (2, "ifc.png", "Imaginary", "I(f)", "I(f) = Im Z(f)")]
    {
        let at = |f: f64| chars.rows[((f / spectrum.df).round() as usize).min(shown)][col];
        report.plots.push(Plot {
            file: file.into(),
            title: format!("{what}-frequency characteristic of {name}"),
            x_label: "f [Hz]".into(),
            y_label: axis.into(),
            series: vec![
                Series { label: label.into(), points: chars.rows.iter().map(|r| (r[0], r[col])).collect(), dots: false },
                Series { label: "resonances".into(), points: list.iter().map(|r| (r.f_r, at(r.f_r))).collect(), dots: true },
            ],
        });
    }
    report.traces.push(chars);
    Ok(list)
}
