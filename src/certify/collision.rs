//! Car-collision test (10.1.2): a 100 t hammer car with a Sh-2-V gear (the reference)
//! runs into a free-standing 100 t test car with the gear under test, from 0.83 m/s
//! upwards in steps of 0.27…0.55 m/s until the force reaches 3.0…3.5 MN. Per impact:
//! the maximum force, both strokes, the absorbed energy; then W(P_max), the nominal
//! energy capacity E_n at 2 MN, the maximum E_m at 3 MN or at closure (whichever comes
//! first), the nominal and maximum collision speeds V_n, V_m and the dynamic closing
//! force P_kd.
//!
//! The master algorithm (replayed step for step by `tests/fmpy/replay_collision.py`):
//! three bodies on a line, hammer car h (speed V), the coupler heads c (mass m_c, at
//! rest: they join at first contact) and the test car t (at rest). The reference gear
//! couples c (body 1) and h (body 2), the test gear t (body 1) and c (body 2); each
//! gear's force S acts −S on its body 1 and +S on its body 2. Velocity Verlet with step
//! h, every FMU given q at the start of the step and the half-step velocity:
//!
//! ```text
//! v_h' = v_h + S_r/m_h·(h/2);  v_c' = v_c + (S_t − S_r)/m_c·(h/2);  v_t' = v_t + (−S_t/m_t)·(h/2)
//! ref: q = x_c − x_h, v = v_c' − v_h';  test: q = x_t − x_c, v = v_t' − v_c';  doStep(t, h)
//! x += v'·h (each body);  S_r, S_t read;  the second half kicks as the first
//! ```
//!
//! An impact ends when the test gear's compression has been released (S > −1 N after
//! it was loaded), or after `t_max`: the coupled cars would go on into tension, which
//! the collision test does not measure. The same steps then go on until the test gear
//! is back within 1 mm of its rest position (its `x_gear` output where it has one, else
//! −q), for the return time of the report (the restoring delay of hydro-gas gears,
//! chapter 6); NaN when it is not back within `t_max`.

use super::static_test::area;
use super::{interpolate, CrossCheck, Device, Plot, Progress, Report, Rig, SavedState, Series, Table};

#[derive(Clone, Debug)]
pub struct CarCollision {
    pub hammer_mass: f64,
    pub test_mass: f64,
    pub coupler_mass: f64,
    pub v_start: f64,
    /// A uniform speed step [m/s]; None: the speed intervals of 10.1.2 (0.83-1.66,
    /// 1.66-2.5, 2.5-3.33 and over 3.33 m/s), `per_interval` collisions spread evenly
    /// across each (line 2818: at least five in each).
    pub v_step: Option<f64>,
    pub per_interval: usize,
    /// The campaign ends at the first impact reaching this force [N].
    pub p_stop: f64,
    pub max_impacts: usize,
    /// Communication step [s] and longest impact [s].
    pub step: f64,
    pub t_max: f64,
    /// Structural stroke of the test gear [m]; None: from its parameters (or none).
    pub stroke: Option<f64>,
    /// The range of the reference gear's nominal energy capacity [J] (10.1.2: a
    /// mass-produced gear of 40...60 kJ, line 2800); None: not checked.
    pub reference_capacity: Option<(f64, f64)>,
    /// Energy introduced in the impact machine before the campaign [J] (line 2785: not
    /// less than 0.5 MJ for spring-friction gears), for a test gear that runs in (one
    /// with a `run_in_energy` parameter above 0); 0: none.
    pub run_in: f64,
    /// Time the specimen rests between impacts [s] (the cars brought back and started
    /// again; our choice: 10 min), as the model cools at rest.
    pub rest: f64,
}

impl Default for CarCollision {
    fn default() -> Self {
        CarCollision {
            hammer_mass: 100e3,
            test_mass: 100e3,
            coupler_mass: 500.0,
            v_start: 0.83,
            v_step: None,
            per_interval: 5,
            p_stop: 3.0e6,
            max_impacts: 30,
            step: 1e-4,
            t_max: 3.0,
            stroke: None,
            reference_capacity: Some((40e3, 60e3)),
            run_in: 0.5e6,
            rest: 600.0,
        }
    }
}

/// The reference gear's nominal energy capacity, taken statically: the energy of its
/// loading line on a press (one gear, the press for element k) up to 2 MN; an error if
/// it lies outside `range` [J] (with 1 % for the press's discretisation: Sh-2-V, the
/// reference 10.1.2 names, has 60 kJ at 2 MN, line 351, the range's upper end) or the
/// gear closes below 2 MN.
fn reference_capacity(reference: &Device, range: (f64, f64)) -> Result<f64, String> {
    let mut press = reference.clone();
    press.set_default("n_gears", 1.0);
    press.set_default("k_k", super::FIXTURE_STIFFNESS);
    let st_k = super::static_test::stroke_of(&press, None)
        .map_err(|e| format!("the reference gear's capacity cannot be checked ({e}); --unchecked-reference to use it anyway"))?;
    let mut rig = Rig::new(&press, "reference-capacity")?;
    let cycle = super::static_test::press_cycle(&mut rig, st_k, 0.01, 1e-3)?;
    let why = |what: String| {
        format!(
            "{}: {what}; 10.1.2 puts a mass-produced gear of {:.0}...{:.0} kJ nominal energy capacity on the hammer car (line 2800) \
(--unchecked-reference to use it anyway)",
            reference.path.display(),
            range.0 * 1e-3,
            range.1 * 1e-3
        )
    };
    let e = super::endurance::energy_at_force(&cycle, 2.0e6).ok_or_else(|| why("the reference gear closes below 2 MN".into()))?;
    if !(0.99 * range.0..=1.01 * range.1).contains(&e) {
        return Err(why(format!("the reference gear's static energy capacity at 2 MN is {:.1} kJ", e * 1e-3)));
    }
    Ok(e)
}

/// The edges of 10.1.2's collision speed intervals [m/s] (line 2818: 3, 6, 9, 12 km/h;
/// the printed "0.66 (6)" for the second interval's start is 1.66 m/s).
const INTERVALS: [f64; 4] = [0.83, 1.66, 2.5, 3.33];

/// The campaign's `i`-th collision speed: from `v_start`, on the uniform grid or spread
/// over the intervals of 10.1.2 (above the last, in steps of a fifth of an interval).
pub fn speed_of(p: &CarCollision, i: usize) -> f64 {
    if let Some(step) = p.v_step {
        return p.v_start + i as f64 * step;
    }
    let n = p.per_interval;
    // The schedule's k-th speed: n per interval, then on in steps of a fifth of one.
    let width = (INTERVALS[1] - INTERVALS[0]) / n as f64;
    let nth = |k: usize| -> f64 {
        if k < 3 * n {
            let (w, j) = (k / n, k % n);
            INTERVALS[w] + (INTERVALS[w + 1] - INTERVALS[w]) * j as f64 / n as f64
        } else {
            INTERVALS[3] + (k - 3 * n) as f64 * width
        }
    };
    // The first of them at or above v_start (found arithmetically above the intervals).
    let first = if p.v_start > INTERVALS[3] {
        3 * n + ((p.v_start - INTERVALS[3]) / width - 1e-9).ceil().max(0.0) as usize
    } else {
        (0..3 * n).find(|&k| nth(k) >= p.v_start - 1e-9).unwrap_or(3 * n)
    };
    let on = (nth(first) - p.v_start).abs() <= 1e-9;
    match (on, i) {
        (true, _) => nth(first + i),
        (false, 0) => p.v_start,
        (false, _) => nth(first + i - 1),
    }
}

/// The upper end of the force record's band [Hz] (10.1.2, line 2816: 0...125 Hz).
pub const RECORD_BAND: f64 = 125.0;

/// The force record in the band 0...`RECORD_BAND`: a second-order Butterworth low-pass
/// run forward and backward (zero phase, so that the peak is not shifted in time; the
/// two passes are a fourth-order response, -3 dB at 125 Hz with the design cut-off at
/// 125/(√2 − 1)^¼ = 155.8 Hz), each pass from steady state at its first sample. A record sampled too coarsely to
/// hold the band (1/(2h) below the cut-off) is returned as it is.
pub fn record_band(force: &[f64], h: f64) -> Vec<f64> {
    let fc = RECORD_BAND / (2f64.sqrt() - 1.0).powf(0.25);
    if force.len() < 3 || 0.5 / h <= fc {
        return force.to_vec();
    }
    // Bilinear transform of 1/(s² + √2·s + 1), prewarped.
    let k = (std::f64::consts::PI * fc * h).tan();
    let norm = 1.0 / (1.0 + std::f64::consts::SQRT_2 * k + k * k);
    let b0 = k * k * norm;
    let (b1, b2) = (2.0 * b0, b0);
    let (a1, a2) = (2.0 * (k * k - 1.0) * norm, (1.0 - std::f64::consts::SQRT_2 * k + k * k) * norm);
    // Each pass starts at rest at its first sample's value (the filter's gain at 0 Hz is
    // 1): the record begins at rest, and may end under load at the longest impact.
    let pass = |x: &mut dyn Iterator<Item = f64>| -> Vec<f64> {
        let mut x = x.peekable();
        let first = x.peek().copied().unwrap_or(0.0);
        let (mut x1, mut x2, mut y1, mut y2) = (first, first, first, first);
        x.map(|x0| {
            let y0 = b0 * x0 + b1 * x1 + b2 * x2 - a1 * y1 - a2 * y2;
            (x2, x1, y2, y1) = (x1, x0, y1, y0);
            y0
        })
        .collect()
    };
    let forward = pass(&mut force.iter().copied());
    let mut back = pass(&mut forward.iter().rev().copied());
    back.reverse();
    back
}

/// One impact.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Impact {
    pub speed: f64,
    /// Largest force in the test gear [N], of the record in the band 0...125 Hz
    /// ([`record_band`]), and of the model's own force.
    pub p_max: f64,
    pub p_max_raw: f64,
    /// Largest strokes of the test and the reference gear [m].
    pub stroke_test: f64,
    pub stroke_ref: f64,
    /// Energy absorbed by the test gear: area under its loading line up to its largest
    /// stroke [J]; and its `E_abs` output at the end.
    pub w_a: f64,
    pub e_abs: f64,
    /// Force of the test gear when its stroke first reached St_k (NaN: not closed).
    pub p_close: f64,
    /// (KE0 − KE_end − work into both gears)/KE0.
    pub balance: f64,
    pub duration: f64,
    /// Time from the test gear's largest stroke until it is back within 1 mm of its rest
    /// position [s] (its own `x_gear` where it has one, which may lag after the cars
    /// part, as a hydro-gas gear's does); NaN: not within `t_max`.
    pub return_time: f64,
    /// (t, stroke test, force test, stroke ref, force ref) per step.
    pub trace: Vec<[f64; 5]>,
}

/// Hammer car, coupler heads, test car: masses, positions, speeds, and the last forces of
/// the reference gear (between heads and hammer) and the test gear (test car and heads).
struct Bodies {
    m: [f64; 3],
    x: [f64; 3],
    v: [f64; 3],
    fr: f64,
    ft: f64,
}

impl Bodies {
    /// One velocity Verlet step of the module documentation's master.
    fn step(&mut self, rr: &mut Rig, rt: &mut Rig, h: f64) -> Result<(), String> {
        let accel = |fr: f64, ft: f64, m: &[f64; 3]| [fr / m[0], (ft - fr) / m[1], -ft / m[2]];
        let a = accel(self.fr, self.ft, &self.m);
        let half: [f64; 3] = std::array::from_fn(|i| self.v[i] + a[i] * (0.5 * h));
        let sr = rr.step(self.x[1] - self.x[0], half[1] - half[0], h)?;
        let st = rt.step(self.x[2] - self.x[1], half[2] - half[1], h)?;
        for (x, v) in self.x.iter_mut().zip(half) {
            *x += v * h;
        }
        (self.fr, self.ft) = (sr.s, st.s);
        let a = accel(self.fr, self.ft, &self.m);
        self.v = std::array::from_fn(|i| half[i] + a[i] * (0.5 * h));
        Ok(())
    }
}

/// Within this of its rest position a gear has returned [m].
const RETURNED: f64 = 1e-3;

/// Largest |energy balance error| of an impact that is a result, not an unstable master.
pub const BALANCE_TOLERANCE: f64 = 1e-2;

/// The figures' speeds are bracketed to this [m/s].
const SPEED_RESOLUTION: f64 = 1e-4;

/// Runs one impact at `speed` on a fresh reference gear and a test gear fresh or in
/// the state `start` (the specimen after its preliminary running-in).
pub fn impact(
    reference: &Device,
    test: &Device,
    p: &CarCollision,
    st_k: Option<f64>,
    speed: f64,
    record: bool,
    start: Option<&SavedState>,
) -> Result<(Impact, Option<(Table, Table)>), String> {
    let mut rt = Rig::new(test, "test")?;
    if let Some(saved) = start {
        rt.start_from(saved)?;
    }
    impact_on(reference, &mut rt, p, st_k, speed, record)
}

/// Time over which the parted cars are brought back together after an impact, and
/// the time the test gear then rests, before the next impact [s].
const REJOIN: f64 = 0.05;

/// One impact at `speed` on a fresh reference gear and the test gear `rt` as it is (the
/// specimen of the campaign); afterwards the cars are brought back to the gear's free
/// position (its q from where they parted to 0 at a steady rate over 50 ms, then 50 ms
/// at rest), so that the specimen is ready for the next impact.
pub fn impact_on(
    reference: &Device,
    rt: &mut Rig,
    p: &CarCollision,
    st_k: Option<f64>,
    speed: f64,
    record: bool,
) -> Result<(Impact, Option<(Table, Table)>), String> {
    let mut rr = Rig::new(reference, "reference")?;
    // The test gear's energies so far: the impact's are their change.
    let (held_abs, held) = (rt.last.e_abs, rt.last.e_abs + rt.last.e_stored);
    if record {
        rt.record();
    }
    let h = p.step;
    let mut b = Bodies { m: [p.hammer_mass, p.coupler_mass, p.test_mass], x: [0.0; 3], v: [speed, 0.0, 0.0], fr: rr.last.s, ft: rt.last.s };
    let mut im = Impact { speed, p_close: f64::NAN, ..Default::default() };
    let mut loaded = false;
    let steps = (p.t_max / h).ceil() as usize;
    for k in 1..=steps {
        b.step(&mut rr, rt, h)?;
        let (fr, ft) = (b.fr, b.ft);
        let t = k as f64 * h;
        let (x_t, x_r) = (rt.stroke(b.x[2] - b.x[1]), rr.stroke(b.x[1] - b.x[0]));
        im.trace.push([t, x_t, -ft, x_r, -fr]);
        im.p_max_raw = im.p_max_raw.max(-ft);
        im.stroke_ref = im.stroke_ref.max(x_r);
        if let Some(s) = st_k {
            if im.p_close.is_nan() && x_t >= s * (1.0 - 1e-6) {
                im.p_close = -ft;
            }
        }
        loaded |= ft <= -1.0;
        if loaded && ft > -1.0 {
            break;
        }
    }
    let t_top = im.trace.iter().max_by(|a, b| a[1].total_cmp(&b[1])).map_or(0.0, |r| r[0]);
    // After the cars part, on until the test gear is back within 1 mm (the restoring
    // delay chapter 6 names), the same Verlet steps, outside the loading trace.
    im.return_time = f64::NAN;
    let mut t = im.trace.last().map_or(0.0, |r| r[0]);
    while t < p.t_max {
        if rt.stroke(b.x[2] - b.x[1]) <= RETURNED {
            im.return_time = t - t_top;
            break;
        }
        b.step(&mut rr, rt, h)?;
        t += h;
    }
    // The force as 10.1.2's recorder has it (0...125 Hz), from the rest before the impact.
    let recorded: Vec<f64> = std::iter::once(0.0).chain(im.trace.iter().map(|r| r[2])).collect();
    im.p_max = record_band(&recorded, h).into_iter().fold(0.0, f64::max);
    // Loading line of the test gear: up to its largest stroke.
    let top = im.trace.iter().enumerate().max_by(|a, b| a.1[1].total_cmp(&b.1[1])).map_or(0, |(i, _)| i);
    im.stroke_test = im.trace.get(top).map_or(0.0, |r| r[1]);
    let line: Vec<(f64, f64)> = std::iter::once((0.0, 0.0)).chain(im.trace.iter().take(top + 1).map(|r| (r[1], r[2]))).collect();
    im.w_a = area(&line);
    im.e_abs = rt.last.e_abs - held_abs;
    im.duration = im.trace.last().map_or(0.0, |r| r[0]);
    let ke0 = 0.5 * p.hammer_mass * speed * speed;
    let ke1: f64 = (0..3).map(|i| 0.5 * b.m[i] * b.v[i] * b.v[i]).sum();
    let work = rr.last.e_abs + rr.last.e_stored + rt.last.e_abs + rt.last.e_stored - held;
    im.balance = (ke0 - ke1 - work) / ke0;
    // The cars back together: the specimen at rest for the next impact.
    rt.return_to_rest(b.x[2] - b.x[1], REJOIN, h)?;
    Ok((im, rt.recorded()))
}

/// The name of the specimen's FMU state (`fmi2SerializeFMUstate` bytes) in the results.
pub const SPECIMEN_STATE: &str = "test_gear_state.fmustate";

/// Runs the test gear in before the campaign (line 2785: "not less than 0.5 MJ ...
/// directly in a car or in the impact machine"): drops of 10.1.2's 12.8 t weight on the
/// gear as it is fitted in its car (its element k in series), the basic cycle's heights
/// from 0.02 m up by 0.02 m and again from the start after each closure, on the drop
/// test's time line (its interval and thermal limits), until the energy introduced
/// reaches `p.run_in`. Returns the specimen's state, the drops and the energy.
fn preliminary_run_in(test: &Device, p: &CarCollision, st_k: Option<f64>) -> Result<(SavedState, usize, f64), String> {
    use super::drop_hammer::{DropHammer, Machine};
    let machine = DropHammer { step: p.step, ..Default::default() };
    let st_k = st_k.unwrap_or(f64::INFINITY);
    let mut m = Machine::new(Rig::new(test, "running-in")?, &machine, st_k)?;
    let (mut energy, mut drops, mut h) = (0.0, 0, machine.increment);
    while energy < p.run_in {
        let d = m.drop(h)?;
        if d.balance.abs() > BALANCE_TOLERANCE || d.balance.is_nan() {
            return Err(format!(
                "the energy balance of a running-in drop from {h:.2} m is off by {:.3e}: the communication step {} s is too long for this gear",
                d.balance, p.step
            ));
        }
        energy += d.energy;
        drops += 1;
        h = if d.closed || d.p_max >= machine.cycle_force { machine.increment } else { h + machine.increment };
        if drops > 100_000 {
            return Err(format!("--run-in = {} J: not introduced in 100000 drops", p.run_in));
        }
    }
    Ok((m.rig.saved()?, drops, energy))
}

/// Runs the campaign.
pub fn run(reference: &mut Device, test: &mut Device, p: &CarCollision, progress: &dyn Progress) -> Result<Report, String> {
    reference.check_interface()?;
    test.check_interface()?;
    use crate::fmi::meta::DeviceKind;
    test.require_kind(DeviceKind::DraftGear, "the collision test of 10.1.2")?;
    reference.require_kind(DeviceKind::DraftGear, "the hammer car of the collision test (10.1.2)")?;
    for (name, v) in [
        ("--v-start", p.v_start),
        ("--v-step", p.v_step.unwrap_or(1.0)),
        ("--hammer-mass", p.hammer_mass),
        ("--test-mass", p.test_mass),
        ("--coupler-mass", p.coupler_mass),
        ("--step", p.step),
        ("the longest impact t_max", p.t_max),
        ("--p-stop", p.p_stop),
    ] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(format!("{name} = {v}: must be a finite number > 0"));
        }
    }
    if !(1..=100).contains(&p.per_interval) {
        return Err(format!("per_interval = {}: from 1 to 100 collisions per speed interval", p.per_interval));
    }
    if p.max_impacts < 2 {
        return Err(format!("--max-impacts = {}: at least 2 impacts are needed to bracket a figure", p.max_impacts));
    }
    let mut r = Report::new("collision", "Car-collision test (monograph 10.1.2)", &test.model, &test.path.display().to_string());
    if let Some(range) = p.reference_capacity {
        let e = reference_capacity(reference, range)?;
        r.setting("reference gear's nominal energy capacity (static, at 2 MN)", format!("{:.2} kJ", e * 1e-3));
    }
    for (d, which) in [(&mut *reference, "reference"), (&mut *test, "test")] {
        if d.set_default("n_gears", 1.0) {
            r.notes.push(format!("{which} gear: n_gears = 1 (one gear per car)."));
        }
    }
    let st_k = p.stroke.or_else(|| test.structural_stroke());
    r.setting("hammer car", format!("{} t, reference gear {}", p.hammer_mass * 1e-3, reference.path.display()));
    r.setting("test car", format!("{} t", p.test_mass * 1e-3));
    r.setting("coupler heads", format!("{} kg", p.coupler_mass));
    r.setting(
        "speeds",
        match p.v_step {
            Some(step) => format!("from {} m/s in steps of {step} m/s until {} MN", p.v_start, p.p_stop * 1e-6),
            None => format!(
                "from {} m/s, {} collisions spread over each interval 0.83-1.66, 1.66-2.5, 2.5-3.33 m/s and in steps of {:.3} m/s above, until {} MN",
                p.v_start,
                p.per_interval,
                INTERVALS[1] - INTERVALS[0],
                p.p_stop * 1e-6
            ),
        },
    );
    r.setting("force record", format!("low-pass 0...{RECORD_BAND} Hz (10.1.2), zero phase"));
    r.setting("communication step", format!("{} s", p.step));
    r.setting("structural stroke of the test gear", st_k.map_or("unknown: closure not detected".into(), |s| format!("{} mm", s * 1e3)));
    for (d, which) in [(&*reference, "reference"), (&*test, "test")] {
        for (n, v) in &d.sets {
            r.setting(&format!("{which} parameter {n}"), v);
        }
    }
    if !(p.rest >= 0.0 && p.rest.is_finite()) {
        return Err(format!("--rest = {} s: must be a finite time >= 0", p.rest));
    }
    if !(p.run_in >= 0.0 && p.run_in.is_finite()) {
        return Err(format!("--run-in = {}: must be a finite energy >= 0 J (0: no preliminary running-in)", p.run_in));
    }
    // The specimen: run in first where the gear runs in (line 2785).
    let runs_in = test.value("run_in_energy").is_some_and(|e_r| e_r > 0.0) && p.run_in > 0.0;
    test.require_states(
        runs_in,
        "the collision campaign",
        "one instance of the test gear goes through it, and its bisections are impacts from saved states",
    )?;
    let start = match test.value("run_in_energy") {
        Some(e_r) if e_r > 0.0 && p.run_in > 0.0 => {
            progress.update(0, 1, "preliminary running-in");
            let (saved, drops, energy) = preliminary_run_in(test, p, st_k)?;
            r.setting(
                "preliminary running-in",
                format!(
                    "{:.3} MJ introduced by {drops} drops of the 12.8 t weight of 10.1.2 on the test gear as fitted in its car (line 2785: not less than 0.5 MJ); every impact starts from this specimen",
                    energy * 1e-6
                ),
            );
            r.figure("run_in_energy", "energy introduced in the preliminary running-in", energy, "J", "MJ", 1e-6);
            r.figure("run_in_time", "time of the specimen's state after the preliminary running-in", saved.t, "s", "s", 1.0);
            r.files.push((SPECIMEN_STATE.into(), saved.bytes.clone()));
            Some(saved)
        }
        _ => None,
    };
    // The specimen: one instance of the test gear through the campaign, each impact
    // leaving it as the next finds it; the state before each impact is kept for the
    // bisections between impacts.
    let mut specimen = Rig::new(test, "test")?;
    if let Some(saved) = &start {
        specimen.start_from(saved)?;
    }
    let mut impacts: Vec<Impact> = vec![];
    let mut before: Vec<super::rig::Snapshot> = vec![];
    let mut rec = None;
    for i in 0..p.max_impacts {
        progress.update(i as u64, p.max_impacts as u64, "impacts");
        let speed = speed_of(p, i);
        before.push(specimen.snapshot()?);
        // The cross-check files hold a fresh instance's impact (other tools start there).
        let fresh = start.is_none() && i == 0;
        let (im, recorded) = impact_on(reference, &mut specimen, p, st_k, speed, fresh)?;
        // Between the campaign's impacts the specimen rests (the cars are brought back for
        // the next run); a probe or a lone impact needs no rest after it.
        specimen.rest(p.rest)?;
        let recorded = match (&start, i) {
            (Some(_), 0) => impact(reference, test, p, st_k, speed, true, None)?.1,
            _ => recorded,
        };
        let done = im.p_max >= p.p_stop;
        impacts.push(im);
        if recorded.is_some() {
            rec = recorded;
        }
        if done {
            break;
        }
    }
    let last = impacts.last().expect("at least one impact");
    if last.p_max < p.p_stop {
        return Err(format!(
            "the programme was not completed: {} impacts up to {:.2} m/s reached at most {:.3} MN of the {:.2} MN that end it \
(raise --max-impacts or --v-step; a device that never takes that force is not a draft gear for this test)",
            impacts.len(),
            last.speed,
            impacts.iter().map(|i| i.p_max).fold(0.0, f64::max) * 1e-6,
            p.p_stop * 1e-6
        ));
    }
    if let Some(bad) = impacts.iter().find(|i| i.balance.abs() > BALANCE_TOLERANCE || i.balance.is_nan()) {
        return Err(format!(
            "the energy balance of the impact at {:.2} m/s is off by {:.3e} of its kinetic energy (more than {BALANCE_TOLERANCE:e}): \
the communication step {} s is too long for these gears, the integration is unstable; nothing is reported",
            bad.speed, bad.balance, p.step
        ));
    }
    // The figures at their defining force or closure, between the two impacts that
    // bracket it: bisection on the collision speed (not the campaign's grid).
    let mut at = |reached: &dyn Fn(&Impact) -> bool| -> Result<Option<(Impact, Impact)>, String> {
        let Some(j) = impacts.iter().position(reached) else { return Ok(None) };
        if j == 0 {
            return Ok(Some((Impact { speed: f64::NAN, ..Default::default() }, impacts[0].clone())));
        }
        let (mut lo, mut hi) = (impacts[j - 1].clone(), impacts[j].clone());
        while hi.speed - lo.speed > SPEED_RESOLUTION {
            // A probe: from the specimen as the campaign's impact j found it (the campaign
            // is over: the probes leave it where the last one ends).
            specimen.restore(&before[j])?;
            let (im, _) = impact_on(reference, &mut specimen, p, st_k, 0.5 * (lo.speed + hi.speed), false)?;
            if im.balance.abs() > BALANCE_TOLERANCE || im.balance.is_nan() {
                return Err(format!(
                    "the energy balance of the impact at {:.4} m/s is off by {:.3e} (more than {BALANCE_TOLERANCE:e}): the communication step {} s is too long for these gears; nothing is reported",
                    im.speed, im.balance, p.step
                ));
            }
            if reached(&im) {
                hi = im;
            } else {
                lo = im;
            }
        }
        Ok(Some((lo, hi)))
    };
    let nominal = 2.0e6;
    let n_bracket = at(&|i: &Impact| i.p_max >= nominal)?;
    let closed_bracket = match st_k {
        Some(_) => at(&|i: &Impact| !i.p_close.is_nan())?,
        None => None,
    };
    let m_bracket = at(&|i: &Impact| i.p_max >= 3.0e6)?;
    let too_fast = |what: &str| format!("the first impact at {:.2} m/s already passes {what}: start lower (--v-start)", p.v_start);
    // Closure before the 2 MN of E_n: the nominal figures do not exist for this gear.
    let closes_first = match (&closed_bracket, &n_bracket) {
        (Some((_, c)), Some((_, n))) => c.speed <= n.speed && c.p_close < nominal,
        (Some(_), None) => true,
        _ => false,
    };
    let (e_n_label, v_n_label) = ("nominal energy capacity E_n (W at 2 MN)", "nominal collision speed V_n (2 MN)");
    if closes_first {
        let (lo, c) = closed_bracket.as_ref().expect("closes first");
        let why = if lo.speed.is_nan() {
            format!("{}, under {:.3} MN, before the 2 MN that define it", too_fast("closure"), c.p_close * 1e-6)
        } else {
            format!("the gear closes at {:.3} m/s under {:.3} MN, before the 2 MN that define it", c.speed, c.p_close * 1e-6)
        };
        r.undetermined("E_n", e_n_label, "J", "kJ", 1e-3, &why);
        r.undetermined("V_n", v_n_label, "m/s", "m/s", 1.0, &why);
    } else if let Some((lo, hi)) = &n_bracket {
        if lo.speed.is_nan() {
            let why = too_fast("2 MN");
            r.undetermined("E_n", e_n_label, "J", "kJ", 1e-3, &why);
            r.undetermined("V_n", v_n_label, "m/s", "m/s", 1.0, &why);
        } else {
            let e_n = interpolate(&[(lo.p_max, lo.w_a), (hi.p_max, hi.w_a)], nominal).unwrap_or(hi.w_a);
            r.figure("E_n", e_n_label, e_n, "J", "kJ", 1e-3);
            r.figure("V_n", v_n_label, 0.5 * (lo.speed + hi.speed), "m/s", "m/s", 1.0);
        }
    }
    // Maximum: at 3 MN or at closure, whichever comes first.
    let by_closure = match (&closed_bracket, &m_bracket) {
        (Some((_, c)), Some((_, m))) => c.speed <= m.speed,
        (Some(_), None) => true,
        _ => false,
    };
    let (bracket, by) = if by_closure { (&closed_bracket, "closure") } else { (&m_bracket, "3 MN") };
    let (e_m_label, v_m_label) = (format!("maximum energy capacity E_m (at {by})"), format!("maximum collision speed V_m (at {by})"));
    match bracket {
        Some((lo, hi)) if lo.speed.is_nan() => {
            let why = too_fast(if by_closure { "closure" } else { "3 MN" });
            r.undetermined("E_m", &e_m_label, "J", "kJ", 1e-3, &why);
            r.undetermined("V_m", &v_m_label, "m/s", "m/s", 1.0, &why);
        }
        Some((lo, hi)) => {
            let e_m = if by_closure {
                let s = st_k.expect("closure needs the stroke") * (1.0 - 1e-6);
                interpolate(&[(lo.stroke_test, lo.w_a), (hi.stroke_test, hi.w_a)], s).unwrap_or(hi.w_a)
            } else {
                interpolate(&[(lo.p_max, lo.w_a), (hi.p_max, hi.w_a)], 3.0e6).unwrap_or(hi.w_a)
            };
            r.figure("E_m", &e_m_label, e_m, "J", "kJ", 1e-3);
            r.figure("V_m", &v_m_label, 0.5 * (lo.speed + hi.speed), "m/s", "m/s", 1.0);
        }
        None => {
            r.figure("E_m", &e_m_label, f64::NAN, "J", "kJ", 1e-3);
            r.figure("V_m", &v_m_label, f64::NAN, "m/s", "m/s", 1.0);
        }
    }
    let p_kd = closed_bracket.as_ref().map_or(f64::NAN, |(_, c)| c.p_close);
    // The restoring delay (chapter 6): the slowest return of the campaign.
    let slowest = impacts.iter().map(|i| if i.return_time.is_nan() { f64::INFINITY } else { i.return_time }).fold(0.0, f64::max);
    r.figure(
        "t_return",
        "longest return to within 1 mm of rest after an impact",
        if slowest.is_finite() { slowest } else { f64::NAN },
        "s",
        "s",
        1.0,
    );
    r.figure("P_kd", "dynamic closing force P_kd", p_kd, "N", "MN", 1e-6);
    r.figure("impacts", "impacts", impacts.len() as f64, "", "", 1.0);
    r.figure(
        "balance_worst",
        "largest |energy balance error| (KE0 − KE − gear work)/KE0",
        impacts.iter().map(|i| i.balance.abs()).fold(0.0, f64::max),
        "",
        "",
        1.0,
    );
    let mut table = Table::new(
        "impacts",
        &[
            "speed [m/s]",
            "P_max [N]",
            "St test [m]",
            "St reference [m]",
            "W_a [J]",
            "E_abs test [J]",
            "eta [%]",
            "J test car [m/s2]",
            "P_max unfiltered [N]",
            "P at closure [N]",
            "energy balance",
            "return to 1 mm [s]",
        ],
    );
    // η per impact (line 2820): the part of the absorbed energy W_a the gear keeps; J: the
    // test car body's largest acceleration, the gear force over its mass.
    let eta = |i: &Impact| 100.0 * i.e_abs / i.w_a;
    let accel = |i: &Impact| i.p_max / p.test_mass;
    for i in &impacts {
        table.rows.push(vec![
            i.speed,
            i.p_max,
            i.stroke_test,
            i.stroke_ref,
            i.w_a,
            i.e_abs,
            eta(i),
            accel(i),
            i.p_max_raw,
            i.p_close,
            i.balance,
            i.return_time,
        ]);
    }
    // Per speed interval of 10.1.2: the collisions in it and the range of their forces.
    let mut intervals =
        Table::new("speed_intervals", &["from [m/s]", "to [m/s]", "collisions", "P_max least [N]", "P_max largest [N]", "eta mean [%]"]);
    for w in INTERVALS.windows(2).map(|w| (w[0], w[1])).chain(std::iter::once((INTERVALS[3], f64::INFINITY))) {
        let inside: Vec<&Impact> = impacts.iter().filter(|i| i.speed >= w.0 - 1e-9 && i.speed < w.1 - 1e-9).collect();
        let (lo, hi) = inside.iter().fold((f64::INFINITY, 0.0f64), |(lo, hi), i| (lo.min(i.p_max), hi.max(i.p_max)));
        let mean = inside.iter().map(|i| eta(i)).sum::<f64>() / inside.len() as f64;
        let n = inside.len() as f64;
        intervals.rows.push(vec![w.0, w.1, n, if n > 0.0 { lo } else { f64::NAN }, if n > 0.0 { hi } else { f64::NAN }, mean]);
        if n > 0.0 && n < 5.0 && w.1.is_finite() && impacts.last().is_some_and(|l| l.speed >= w.1) {
            r.notes.push(format!("{:.2}-{:.2} m/s: {} collisions, fewer than the five 10.1.2 asks for.", w.0, w.1, n));
        }
    }
    r.tables.push(intervals);
    r.tables.push(table);
    let mut trace =
        Table::new("force_stroke", &["speed [m/s]", "t [s]", "St test [m]", "P test [N]", "St reference [m]", "P reference [N]"]);
    let mut loops = Plot {
        file: "force_stroke.png".into(),
        title: "Car collisions: test gear".into(),
        x_label: "stroke St, mm".into(),
        y_label: "force P, kN".into(),
        series: vec![],
    };
    for i in &impacts {
        trace.rows.extend(i.trace.iter().map(|x| vec![i.speed, x[0], x[1], x[2], x[3], x[4]]));
        loops.series.push(Series {
            label: format!("{:.2} m/s", i.speed),
            points: i.trace.iter().map(|x| (x[1] * 1e3, x[2] * 1e-3)).collect(),
            dots: false,
        });
    }
    r.traces.push(trace);
    r.plots.push(loops);
    r.plots.push(Plot {
        file: "energy_force.png".into(),
        title: "Absorbed energy against maximum force W(P_max)".into(),
        x_label: "P_max, MN".into(),
        y_label: "W_a, kJ".into(),
        series: vec![Series {
            label: "impacts".into(),
            points: impacts.iter().map(|i| (i.p_max * 1e-6, i.w_a * 1e-3)).collect(),
            dots: true,
        }],
    });
    r.plots.push(Plot {
        file: "acceleration_speed.png".into(),
        title: "Largest acceleration of the test car body J(V)".into(),
        x_label: "collision speed V, m/s".into(),
        y_label: "J, g".into(),
        series: vec![Series { label: "impacts".into(), points: impacts.iter().map(|i| (i.speed, accel(i) / 9.81)).collect(), dots: true }],
    });
    r.plots.push(Plot {
        file: "force_speed.png".into(),
        title: "Maximum force against collision speed".into(),
        x_label: "collision speed V, m/s".into(),
        y_label: "P_max, MN".into(),
        series: vec![Series { label: "impacts".into(), points: impacts.iter().map(|i| (i.speed, i.p_max * 1e-6)).collect(), dots: true }],
    });
    r.notes.push(
        "The simulation is deterministic: the collisions of an interval are spread over its speeds instead of repeated at one.".into(),
    );
    if let Some((inputs, reference)) = rec {
        let stop = inputs.rows.last().map_or(0.0, |x| x[0]);
        r.crosscheck = Some(CrossCheck { model: test.model.clone(), inputs, reference, step: p.step, stop });
    }
    progress.update(1, 1, "done");
    // The monograph's criteria (a standard's replace them: `Report::judge`).
    let criteria = super::monograph_criteria(&r.procedure);
    r.judge(&criteria);
    for snap in before {
        specimen.forget(snap)?;
    }
    r.notes.push(
        "One instance of the test gear goes through the campaign: each impact finds it as the last left it (the cars brought back together over 50 ms and 50 ms at rest between impacts); the bisections between impacts are probes from the state before the upper impact.".into(),
    );
    Ok(r)
}
