//! The damper's bench endurance test (10.1.1): one specimen driven until the base number
//! of loadings, its oil kept at or below 80 °C by the bench's cooling stops, its
//! working diagram and control force checked at intervals.
//! * Single frequency: 2·10⁶ cycles at 25 mm amplitude, checked every 5·10⁵ cycles. The
//!   method gives the amplitude, not the frequency: 1.6 Hz by default (the double
//!   mode's lower frequency; our choice), `frequency` to set another.
//! * Double frequency: 10⁶ cycles of the lower frequency 1.6 Hz with 4.8 Hz on top, each
//!   at 0.15 m/s (0.3 m/s in all), checked every 2.5·10⁵ cycles.
//!
//! A check is one cycle of the endurance drive recorded (its working diagram's area and
//! the forces at the greatest rates), and one cycle of the bench's V2 drive (0.15 m/s at
//! 25 mm) for the control forces; the last check is at the end of the programme. The figures are the changes of these against the
//! first check. The drive runs at `step`: results do not depend on the host's step, and
//! the cost grows with the damper's events, so 2·10⁶ cycles take minutes, not days
//! (`cargo bench --bench long_run`; the tests run a few thousand).

use super::damper_rig::{diagram, oil_temperature, Bench, Cooling, HOT};
use super::{Device, Plot, Progress, Report, Series, Table};

/// The loading mode of the endurance test.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    /// One frequency [Hz] at the amplitude [m].
    Single { frequency: f64, amplitude: f64 },
    /// Two frequencies [Hz], each at the rate amplitude [m/s].
    Double { low: f64, high: f64, rate: f64 },
}

#[derive(Clone, Debug)]
pub struct DamperEndurance {
    pub mode: Mode,
    /// Cycles of the (lower) frequency in all, and between checks.
    pub cycles: u64,
    pub check_every: u64,
    /// Communication step [s].
    pub step: f64,
}

impl DamperEndurance {
    /// 10.1.1's single-frequency programme.
    pub fn single() -> Self {
        DamperEndurance { mode: Mode::Single { frequency: 1.6, amplitude: 0.025 }, cycles: 2_000_000, check_every: 500_000, step: 2e-3 }
    }
    /// 10.1.1's double-frequency programme.
    pub fn double() -> Self {
        DamperEndurance { mode: Mode::Double { low: 1.6, high: 4.8, rate: 0.15 }, cycles: 1_000_000, check_every: 250_000, step: 1e-3 }
    }

    /// Period of one (lower-frequency) cycle [s] and the drive (q, v) at time τ into it.
    fn drive(&self) -> (f64, impl Fn(f64) -> (f64, f64)) {
        let tau = 2.0 * std::f64::consts::PI;
        let mode = self.mode;
        let period = match mode {
            Mode::Single { frequency, .. } => 1.0 / frequency,
            Mode::Double { low, .. } => 1.0 / low,
        };
        (period, move |t: f64| match mode {
            Mode::Single { frequency, amplitude } => {
                let w = tau * frequency;
                (amplitude * (w * t).sin(), amplitude * w * (w * t).cos())
            }
            Mode::Double { low, high, rate } => {
                let (w1, w2) = (tau * low, tau * high);
                (rate / w1 * (w1 * t).sin() + rate / w2 * (w2 * t).sin(), rate * ((w1 * t).cos() + (w2 * t).cos()))
            }
        })
    }
}

impl Default for DamperEndurance {
    fn default() -> Self {
        DamperEndurance::single()
    }
}

/// One check: (cycle, area of the endurance drive's diagram [J], its forces at the
/// greatest rates [N], the V2 control forces [N], oil temperature [K]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Check {
    cycle: u64,
    area: f64,
    p_ext: f64,
    p_comp: f64,
    v2_ext: f64,
    v2_comp: f64,
    t_oil: f64,
}

pub fn run(device: &mut Device, p: &DamperEndurance, progress: &dyn Progress) -> Result<Report, String> {
    let ([vq, vv, vs], mount) = device.drive_interface()?;
    device.require_kind(crate::fmi::meta::DeviceKind::Damper, "the damper endurance test of 10.1.1")?;
    let ok = |x: f64| x > 0.0 && x.is_finite();
    let mode_ok = match p.mode {
        Mode::Single { frequency, amplitude } => ok(frequency) && ok(amplitude),
        Mode::Double { low, high, rate } => ok(low) && ok(high) && ok(rate) && high > low,
    };
    if !mode_ok || !ok(p.step) || p.cycles == 0 || p.check_every == 0 || p.check_every > p.cycles {
        return Err(format!(
            "damper endurance: {:?}, {} cycles checked every {}, step {} s: frequencies, amplitudes and the step must be > 0 (the higher frequency above the lower), and the checks at most the cycles",
            p.mode, p.cycles, p.check_every, p.step
        ));
    }
    let (period, drive) = p.drive();
    let n = (period / p.step).round().max(8.0) as usize;
    let h = period / n as f64;
    let mut r = Report::new(
        "damper-endurance",
        "Hydraulic damper bench endurance test (monograph 10.1.1)",
        &device.model,
        &device.path.display().to_string(),
    );
    r.setting("mount", device.mount_description(mount));
    r.setting("mode", format!("{:?}", p.mode));
    r.setting("cycles", format!("{} (checked every {})", p.cycles, p.check_every));
    r.setting("communication step", format!("{h} s ({n} per cycle)"));
    r.setting("cooling", "the drive stops at the end of a cycle where the next would heat the oil past 80 degC, until 10 K below");
    for (name, v) in &device.sets {
        r.setting(&format!("parameter {name}"), v);
    }
    let oil = oil_temperature(device);
    let mut s = device.instance("damper-endurance")?;
    let mut t = 0.0;
    let mut t_max = f64::NEG_INFINITY;
    let mut cooling = Cooling::new(HOT, [vq, vv]);
    let mut checks: Vec<Check> = vec![];
    // One step of the drive; the force after it.
    let step = |s: &mut crate::import::Slave, t: &mut f64, q: f64, v: f64, h: f64| -> Result<f64, String> {
        let st = s.set_real(&[vq, vv], &[q, v])?;
        s.check(st, "fmi2SetReal")?;
        let st = s.do_step(*t, h)?;
        s.check(st, "fmi2DoStep")?;
        *t += h;
        Ok(s.get_real(&[vs])?.1[0])
    };
    // Before each cycle (every drive, endurance or V2, starts at q = 0): the bench's
    // cooling stop where needed; and the oil's highest temperature seen.
    let mut before = |s: &mut crate::import::Slave, t: &mut f64, t_max: &mut f64| -> Result<(), String> {
        if let Some(vr) = oil {
            cooling.before_cycle(s, t, vr, 0.0)?;
            *t_max = t_max.max(s.get_real(&[vr])?.1[0]);
        }
        Ok(())
    };
    // One cycle of a drive (n steps of h from τ = 0), the oil's highest temperature
    // sampled; with `record`, the samples (S, v, P) at the steps' ends. The force after it.
    let cycle = |s: &mut crate::import::Slave,
                 t: &mut f64,
                 t_max: &mut f64,
                 drive: &dyn Fn(f64) -> (f64, f64),
                 (n, h): (usize, f64),
                 samples: Option<&mut Vec<(f64, f64, f64)>>|
     -> Result<f64, String> {
        let mut force = 0.0;
        let mut record = samples;
        for k in 0..n {
            let (q, v) = drive(k as f64 * h);
            force = step(s, t, q, v, h)?;
            if let Some(out) = record.as_deref_mut() {
                let (q1, v1) = drive((k + 1) as f64 * h);
                out.push((q1, v1, force));
            }
            if let (0, Some(vr)) = (k % 64, oil) {
                *t_max = t_max.max(s.get_real(&[vr])?.1[0]);
            }
        }
        Ok(force)
    };
    let v2 = Bench::default();
    let (a2, w2) = (v2.amplitude, v2.rates[1] / v2.amplitude);
    let m = ((2.0 * std::f64::consts::PI / w2) / p.step).round().max(8.0) as usize;
    let hv = 2.0 * std::f64::consts::PI / w2 / m as f64;
    let v2_drive = |tau: f64| (a2 * (w2 * tau).sin(), a2 * w2 * (w2 * tau).cos());
    let mut force = 0.0;
    let mut samples = Vec::with_capacity(n.max(m));
    for cycle_no in 0..=p.cycles {
        if cycle_no % 1000 == 0 {
            progress.update(cycle_no, p.cycles, "cycles");
        }
        if cycle_no % p.check_every == 0 || cycle_no == p.cycles {
            // The endurance drive's cycle recorded (its diagram from the force it starts
            // with), then one V2 cycle for the control forces (each after its cooling check).
            before(&mut s, &mut t, &mut t_max)?;
            let mut c = Check { cycle: cycle_no, ..Default::default() };
            samples.clear();
            let start = (drive(0.0).0, force);
            cycle(&mut s, &mut t, &mut t_max, &drive, (n, h), Some(&mut samples))?;
            (c.p_ext, c.p_comp, c.area) = diagram(Some(start), &samples);
            before(&mut s, &mut t, &mut t_max)?;
            samples.clear();
            cycle(&mut s, &mut t, &mut t_max, &v2_drive, (m, hv), Some(&mut samples))?;
            (c.v2_ext, c.v2_comp, _) = diagram(None, &samples);
            c.t_oil = oil.map_or(Ok(f64::NAN), |vr| s.get_real(&[vr]).map(|x| x.1[0]))?;
            checks.push(c);
        }
        if cycle_no == p.cycles {
            break;
        }
        before(&mut s, &mut t, &mut t_max)?;
        force = cycle(&mut s, &mut t, &mut t_max, &drive, (n, h), None)?;
    }
    let (pauses, paused) = (cooling.stops, cooling.time);
    let first = checks[0];
    let last = *checks.last().expect("the first check is made");
    let change = |a: f64, b: f64| b / a - 1.0;
    r.figure("cycles", "cycles of the (lower) frequency", p.cycles as f64, "", "", 1.0);
    r.figure("dArea", "change of the working diagram's area, last check against the first", change(first.area, last.area), "", "%", 100.0);
    r.figure("dP_ext_V2", "change of the V2 control force in extension", change(first.v2_ext, last.v2_ext), "", "%", 100.0);
    r.figure("dP_comp_V2", "change of the V2 control force in compression", change(first.v2_comp, last.v2_comp), "", "%", 100.0);
    if t_max.is_finite() {
        r.temperature("T_max", "highest oil temperature", t_max);
    }
    r.figure("pauses", "cooling stops", pauses as f64, "", "", 1.0);
    r.figure("duration", "test duration with the cooling stops", t, "s", "h", 1.0 / 3600.0);
    r.figure("cooling_time", "time of the cooling stops", paused, "s", "h", 1.0 / 3600.0);
    let mut table = Table::new(
        "checks",
        &["cycle", "area [J]", "P extension [N]", "P compression [N]", "V2 P extension [N]", "V2 P compression [N]", "T_oil [K]"],
    );
    table.rows = checks.iter().map(|c| vec![c.cycle as f64, c.area, c.p_ext, c.p_comp, c.v2_ext, c.v2_comp, c.t_oil]).collect();
    r.tables.push(table);
    r.plots.push(Plot {
        file: "checks.png".into(),
        title: "V2 control forces at the checks".into(),
        x_label: "cycles, thousands".into(),
        y_label: "force P, kN".into(),
        series: vec![
            Series {
                label: "extension".into(),
                points: checks.iter().map(|c| (c.cycle as f64 * 1e-3, c.v2_ext * 1e-3)).collect(),
                dots: true,
            },
            Series {
                label: "compression".into(),
                points: checks.iter().map(|c| (c.cycle as f64 * 1e-3, c.v2_comp * 1e-3)).collect(),
                dots: true,
            },
        ],
    });
    r.notes.push(
        "The damper models have no wear law: their characteristics change over the test only through the oil temperature at the checks."
            .into(),
    );
    progress.update(p.cycles, p.cycles, "done");
    let criteria = super::monograph_criteria(&r.procedure);
    r.judge(&criteria);
    Ok(r)
}
