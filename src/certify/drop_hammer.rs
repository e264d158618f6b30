//! Drop-hammer test (10.1.2, impact machine): a 12.8 t weight (G = 126.2 kN) falls from
//! height H onto the gear standing on the anvil.
//! * Energy capacity as delivered: first height H0 = (0.6…0.8)·E0/G − St_k, raised by
//!   0.02 m until the gear closes (St = St_k); E0 = (H + St_k)·G at the closing drop.
//! * Running-in: cycles of drops from 0.02 m upwards in steps of 0.02 m until the gear
//!   closes or the force reaches 3.5 MN; the energy of the last drop is the cycle's
//!   capacity; run in when three successive cycles lie within 5 % of their mean.
//! * After running-in (lines 2703-2705): the nominal energy capacity E_kn, the energy
//!   introduced by the drop under which the force reaches 2 MN, and the maximum E_km, at
//!   3 MN or at the full stroke, whichever comes first; each found by bisection on the
//!   height between the drops of the last running-in cycle that bracket it.
//! * Wear (line 2735): basic cycles until the energy introduced in all (running-in
//!   included) reaches the rated 50 MJ; E_kn and E_km again, and their change.
//! * Ultimate load (lines 2741-2745): from 10 mm above the height that closes the gear,
//!   raised by 10 mm until the force reaches 3.3 MN, then 20 drops from that height;
//!   E_kn and E_km again.
//! * The thermal limits, 600 kJ in any 30 min and 800 kJ in any hour (sliding windows, as
//!   the endurance test keeps them): drops are spaced by the interval, and pauses
//!   inserted, on the test's time line ([`Machine`]).
//!
//! One instance of the gear goes through the whole programme, as one specimen goes
//! through the machine: what a drop does to it (running-in, wear, residual deformation,
//! heat) stays for the next. After each drop the weight is lifted off, and the gear
//! rests until the next drop (the interval and the pauses), cooling as the model cools
//! at rest. The bisections for E_kn, E_km and the search for a first drop that does not
//! close are probes: drops from a saved state of the instance, which is put back after
//! each.
//!
//! The weight's motion is integrated by velocity Verlet with gravity; body 1 of the
//! coupling is the anvil, body 2 the weight: q = −d (d the weight's travel from
//! contact), force P = −S on the weight, upwards.

use super::rig::Snapshot;
use super::static_test::stroke_of;
use super::{Carried, CrossCheck, Device, Plot, Progress, Report, Rig, Series, Table};

#[derive(Clone, Debug)]
pub struct DropHammer {
    /// Weight G [N] and gravity [m/s²].
    pub weight: f64,
    pub gravity: f64,
    /// Rated energy capacity as delivered for H0 [J], and the factor of H0.
    pub rated_energy: f64,
    pub h0_factor: f64,
    /// Height increment [m].
    pub increment: f64,
    /// Force that ends a running-in cycle [N].
    pub cycle_force: f64,
    pub max_cycles: usize,
    /// Communication step [s].
    pub step: f64,
    /// Time between drops on the test's time line [s], and the thermal limits (energy
    /// [J] in any window [s] sliding along it).
    pub interval: f64,
    pub limits: Vec<(f64, f64)>,
    pub stroke: Option<f64>,
    /// Energy introduced in all by the end of the wear stage [J] (0: no wear stage).
    pub wear_energy: f64,
    /// Drops from the ultimate-load height (0: no ultimate-load stage), the force that
    /// sets that height [N], and its height step [m].
    pub ultimate_drops: usize,
    pub ultimate_force: f64,
    pub ultimate_increment: f64,
}

impl Default for DropHammer {
    fn default() -> Self {
        DropHammer {
            weight: 126.2e3,
            gravity: 9.81,
            rated_energy: 30e3,
            h0_factor: 0.7,
            increment: 0.02,
            cycle_force: 3.5e6,
            max_cycles: 10,
            step: 1e-4,
            interval: 60.0,
            // 600 kJ in any 30 min and the 800 kJ per hour recommended (10.1.2).
            limits: vec![(600e3, 1800.0), (800e3, 3600.0)],
            stroke: None,
            wear_energy: 50e6,
            ultimate_drops: 20,
            ultimate_force: 3.3e6,
            ultimate_increment: 0.01,
        }
    }
}

/// Highest first drop the test accepts [m].
const MAX_HEIGHT: f64 = 10.0;

/// One drop.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Drop {
    pub height: f64,
    /// Largest gear stroke St and weight travel d [m].
    pub stroke: f64,
    pub travel: f64,
    pub p_max: f64,
    /// Area under the loading line [J].
    pub w_a: f64,
    /// Introduced energy E = (H + St)·G [J].
    pub energy: f64,
    /// (E_abs + E_stored) / (G·(H + d) − ½·m·ḋ²) − 1 at the largest travel.
    pub balance: f64,
    pub closed: bool,
    /// (stroke, force) of the impact.
    pub line: Vec<(f64, f64)>,
}

/// Height resolution of the E_kn, E_km bisections [m].
const HEIGHT_RESOLUTION: f64 = 1e-4;

/// The drops, from those of `series` (heights rising), that bracket where `reached`
/// turns true, narrowed by bisection on the height; None if no drop reaches it, the
/// first drop alone (and a default below it) if the first already does.
fn bracket(
    rig: &mut Rig,
    from: &Snapshot,
    p: &DropHammer,
    st_k: f64,
    series: &[Drop],
    reached: &dyn Fn(&Drop) -> bool,
) -> Result<Option<(Drop, Drop)>, String> {
    let Some(j) = series.iter().position(reached) else { return Ok(None) };
    if j == 0 {
        return Ok(Some((Drop { height: f64::NAN, ..Default::default() }, series[0].clone())));
    }
    let (mut lo, mut hi) = (series[j - 1].clone(), series[j].clone());
    while hi.height - lo.height > HEIGHT_RESOLUTION {
        let d = probe(rig, from, p, st_k, 0.5 * (lo.height + hi.height))?;
        if reached(&d) {
            hi = d;
        } else {
            lo = d;
        }
    }
    Ok(Some((lo, hi)))
}

/// The introduced energy where a drop's `at(drop)` reaches `value`, between a bracket.
fn energy_at(lo: &Drop, hi: &Drop, at: impl Fn(&Drop) -> f64, value: f64) -> f64 {
    super::interpolate(&[(at(lo), lo.energy), (at(hi), hi.energy)], value).unwrap_or(hi.energy)
}

/// One drop from `height` on the gear as the programme has left it, then the weight
/// lifted off and the gear back at rest.
pub fn drop_on(rig: &mut Rig, p: &DropHammer, st_k: f64, height: f64) -> Result<Drop, String> {
    let (g, h) = (p.weight, p.step);
    let m = g / p.gravity;
    // The energies are the instance's totals: this drop's are their change.
    let held = rig.last.e_abs + rig.last.e_stored;
    let mut body = Carried { m, weight: g, z: 0.0, zd: (2.0 * p.gravity * height).sqrt(), s: rig.last.s };
    let mut r = Drop { height, ..Default::default() };
    let mut loading = true;
    let mut t_top = f64::INFINITY;
    let steps = (2.0 / h).ceil() as usize;
    for k in 0..steps {
        let s = body.step(rig, h, 0.0)?;
        let (d, vd, force) = (body.z, body.zd, -s.s);
        let x = rig.stroke(-d);
        if loading && d > r.travel {
            if let Some(&(x0, f0)) = r.line.last() {
                r.w_a += 0.5 * (f0 + force) * (x - x0);
            }
            r.travel = d;
            let input = g * (height + d) - 0.5 * m * vd * vd;
            r.balance = (s.e_abs + s.e_stored - held) / input - 1.0;
        } else if loading && d < r.travel {
            loading = false;
            t_top = k as f64 * h;
        }
        r.stroke = r.stroke.max(x);
        r.p_max = r.p_max.max(force);
        r.closed |= x >= st_k * (1.0 - 1e-6);
        r.line.push((x, force));
        // The weight leaves the gear, or comes to rest on it (held by friction).
        if !loading && (d <= 0.0 || (force <= 0.0 && vd < 0.0) || k as f64 * h > t_top + 0.05) {
            break;
        }
    }
    r.energy = (height + r.stroke.min(st_k)) * g;
    // The weight lifted off over 50 ms and the gear 50 ms at rest, back at its free
    // length (from the contact point where the weight has left: the gear does not pull).
    rig.return_to_rest((-body.z).min(0.0), 0.05, h)?;
    Ok(r)
}

/// A drop from `height` on the gear as it was at `from`, which it is put back to.
fn probe(rig: &mut Rig, from: &Snapshot, p: &DropHammer, st_k: f64, height: f64) -> Result<Drop, String> {
    rig.restore(from)?;
    let d = drop_on(rig, p, st_k, height)?;
    rig.restore(from)?;
    Ok(d)
}

/// The impact machine with its specimen: each drop on the test's time line, the gear
/// resting between drops (the interval, and the pauses the thermal limits need, with the
/// next drop's energy bounded by (H + St_k)·G), as the model cools at rest.
pub struct Machine<'a> {
    pub rig: Rig,
    p: &'a DropHammer,
    st_k: f64,
    heat: super::endurance::HeatWindows,
    /// The time of each drop on the specimen's clock [s], and the cooling pauses.
    pub times: Vec<f64>,
    pub pauses: usize,
}

impl<'a> Machine<'a> {
    pub fn new(rig: Rig, p: &'a DropHammer, st_k: f64) -> Result<Machine<'a>, String> {
        Ok(Machine { rig, p, st_k, heat: super::endurance::HeatWindows::new(&p.limits)?, times: vec![], pauses: 0 })
    }

    /// One drop from `height` when the time line allows it.
    pub fn drop(&mut self, height: f64) -> Result<Drop, String> {
        let earliest = self.times.last().map_or(self.rig.t, |&t| (t + self.p.interval).max(self.rig.t));
        let at = self.heat.ready(earliest, (height + self.st_k) * self.p.weight);
        if at > earliest {
            self.pauses += 1;
        }
        self.rig.rest(at - self.rig.t)?;
        let d = drop_on(&mut self.rig, self.p, self.st_k, height)?;
        self.heat.add(at, d.energy);
        self.times.push(at);
        Ok(d)
    }
}

/// One basic cycle (line 2729): drops from one increment upwards, raised by one
/// increment, until the gear closes or the force reaches `cycle_force`.
pub fn basic_cycle(m: &mut Machine, guard: usize) -> Result<Vec<Drop>, String> {
    let p = m.p;
    let mut cycle = vec![];
    let mut h = p.increment;
    for _ in 0..guard {
        let d = m.drop(h)?;
        let end = d.closed || d.p_max >= p.cycle_force;
        cycle.push(d);
        if end {
            break;
        }
        h += p.increment;
    }
    Ok(cycle)
}

/// E_kn (2 MN) and E_km (3 MN or the full stroke) of the gear as it is now, by
/// bisection between the drops of `cycle` (its last basic cycle) that bracket them,
/// written as figures `E_kn{suffix}`, `E_km{suffix}`; their values.
fn capacities_of(
    rig: &mut Rig,
    p: &DropHammer,
    st_k: f64,
    cycle: &[Drop],
    r: &mut Report,
    suffix: &str,
    stage: &str,
) -> Result<(f64, f64), String> {
    let from = rig.snapshot()?;
    let lower = "the first drop of the last basic cycle already passes it: a smaller --increment";
    let kn_label = format!("nominal energy capacity E_kn (2 MN) {stage}");
    let km_label = format!("maximum energy capacity E_km {stage}");
    let (kn_key, km_key) = (format!("E_kn{suffix}"), format!("E_km{suffix}"));
    let mut kn = f64::NAN;
    match bracket(rig, &from, p, st_k, cycle, &|d: &Drop| d.p_max >= 2.0e6 || d.closed)? {
        Some((lo, _)) if lo.height.is_nan() => r.undetermined(&kn_key, &kn_label, "J", "kJ", 1e-3, lower),
        Some((_, hi)) if hi.closed && hi.p_max < 2.0e6 => {
            let why = format!("the gear closes under {:.3} MN, before the 2 MN that define it", hi.p_max * 1e-6);
            r.undetermined(&kn_key, &kn_label, "J", "kJ", 1e-3, &why)
        }
        Some((lo, hi)) => {
            kn = energy_at(&lo, &hi, |d| d.p_max, 2.0e6);
            r.figure(&kn_key, &kn_label, kn, "J", "kJ", 1e-3)
        }
        None => r.undetermined(&kn_key, &kn_label, "J", "kJ", 1e-3, "no drop of the last cycle reaches 2 MN"),
    }
    let mut km = f64::NAN;
    match bracket(rig, &from, p, st_k, cycle, &|d: &Drop| d.p_max >= 3.0e6 || d.closed)? {
        Some((lo, _)) if lo.height.is_nan() => r.undetermined(&km_key, &km_label, "J", "kJ", 1e-3, lower),
        Some((lo, hi)) => {
            km = if hi.closed && hi.p_max < 3.0e6 {
                energy_at(&lo, &hi, |d| d.stroke, st_k * (1.0 - 1e-6))
            } else {
                energy_at(&lo, &hi, |d| d.p_max, 3.0e6)
            };
            let by = if hi.closed && hi.p_max < 3.0e6 { "at the full stroke" } else { "at 3 MN" };
            r.figure(&km_key, &format!("{km_label} ({by})"), km, "J", "kJ", 1e-3);
        }
        None => r.undetermined(&km_key, &km_label, "J", "kJ", 1e-3, "no drop of the last cycle reaches 3 MN or the full stroke"),
    }
    rig.restore(&from)?;
    rig.forget(from)?;
    Ok((kn, km))
}

/// Runs the drop-hammer test.
pub fn run(device: &mut Device, p: &DropHammer, progress: &dyn Progress) -> Result<Report, String> {
    device.require_kind(crate::fmi::meta::DeviceKind::DraftGear, "the drop-hammer test of 10.1.2")?;
    let st_k = stroke_of(device, p.stroke)?;
    let mut r = Report::new("drop-hammer", "Drop-hammer test (monograph 10.1.2)", &device.model, &device.path.display().to_string());
    r.setting("weight G", format!("{} kN ({:.0} kg)", p.weight * 1e-3, p.weight / p.gravity));
    r.setting("rated capacity for H0", format!("{} kJ x {}", p.rated_energy * 1e-3, p.h0_factor));
    r.setting("height increment", format!("{} m", p.increment));
    r.setting("running-in cycle ends at", format!("closure or {} MN", p.cycle_force * 1e-6));
    r.setting("structural stroke St_k", format!("{} mm", st_k * 1e3));
    r.setting("communication step", format!("{} s", p.step));
    super::fixture(device, &mut r, "anvil");
    for (n, v) in &device.sets {
        r.setting(&format!("parameter {n}"), v);
    }
    for (name, v) in
        [("--rated-energy", p.rated_energy), ("--step", p.step), ("the height increment", p.increment), ("the weight", p.weight)]
    {
        if !(v > 0.0 && v.is_finite()) {
            return Err(format!("{name} = {v}: must be a finite number > 0"));
        }
    }
    // The thermal limits checked before anything runs.
    super::endurance::HeatWindows::new(&p.limits)?;
    // Enough drops to climb from the lowest height to the highest.
    let guard = 200usize.max(((MAX_HEIGHT + st_k) / p.increment).ceil() as usize + 1);
    // Energy capacity as delivered.
    let mut h = (p.h0_factor * p.rated_energy / p.weight - st_k).max(p.increment);
    if h > MAX_HEIGHT {
        return Err(format!(
            "--rated-energy = {} J: the first drop would fall from H0 = {h:.1} m; an impact machine drops from a few metres (at most {MAX_HEIGHT} m here)",
            p.rated_energy
        ));
    }
    for (name, v) in [("--ultimate-force", p.ultimate_force), ("--ultimate-increment", p.ultimate_increment)] {
        if !(v > 0.0 && v.is_finite()) {
            return Err(format!("{name} = {v}: must be a finite number > 0"));
        }
    }
    if !(p.wear_energy >= 0.0 && p.wear_energy.is_finite()) {
        return Err(format!("--wear-energy = {}: must be a finite energy >= 0 J (0: no wear stage)", p.wear_energy));
    }
    device.require_states(
        false,
        "the drop-hammer programme",
        "one instance goes through it, and its bisections are drops from saved states",
    )?;
    // The one specimen of the programme.
    let mut rig = Rig::new(device, "drop-hammer")?;
    let fresh = rig.snapshot()?;
    // A first drop that already closes the gear measures nothing (E0 would be the
    // rated energy it was started from): start lower until the first drop stays open.
    let mut lowered = 0;
    while h > p.increment && probe(&mut rig, &fresh, p, st_k, h)?.closed {
        h = (0.5 * h).max(p.increment);
        lowered += 1;
    }
    rig.forget(fresh)?;
    let mut m = Machine::new(rig, p, st_k)?;
    if lowered > 0 {
        r.notes.push(format!(
            "The first drop from H0 = (0.7·E_rated/G − St_k) closed the gear: the series starts {lowered} halvings lower, from {h:.3} m (--rated-energy is above this gear's capacity)."
        ));
    }
    // The series as delivered; its first drop, from the fresh instance at a uniform
    // step, gives the cross-check files (the rests between drops take longer steps).
    m.rig.record();
    let mut delivered = vec![];
    let mut rec = None;
    for i in 0..guard {
        progress.update(i as u64, guard as u64, "capacity as delivered");
        let d = m.drop(h)?;
        if i == 0 {
            rec = m.rig.recorded();
        }
        let closed = d.closed;
        delivered.push(d);
        if closed {
            break;
        }
        h += p.increment;
    }
    let closing = delivered.last().cloned().unwrap_or_default();
    if !closing.closed {
        return Err(format!("the gear did not close from heights up to {h:.2} m"));
    }
    if delivered.len() == 1 {
        return Err(format!(
            "the gear closes from the lowest height, {:.3} m: E0 is not determined (a smaller --increment, or not a draft gear for this machine)",
            closing.height
        ));
    }
    let introduced = |drops: &[Drop]| drops.iter().map(|d| d.energy).sum::<f64>();
    // Running-in cycles.
    let mut cycles: Vec<Vec<Drop>> = vec![];
    let mut capacities: Vec<f64> = vec![];
    let mut run_in = None;
    while cycles.len() < p.max_cycles && run_in.is_none() {
        progress.update(cycles.len() as u64, p.max_cycles as u64, "running-in cycles");
        let cycle = basic_cycle(&mut m, guard)?;
        capacities.push(cycle.last().map_or(0.0, |d| d.energy));
        cycles.push(cycle);
        if capacities.len() >= 3 {
            let last3 = &capacities[capacities.len() - 3..];
            let mean = last3.iter().sum::<f64>() / 3.0;
            if last3.iter().all(|c| (c / mean - 1.0).abs() <= 0.05) {
                run_in = Some(capacities.len());
            }
        }
    }
    let last_cycle = cycles.last().cloned().unwrap_or_default();
    let (kn, km) = capacities_of(&mut m.rig, p, st_k, &last_cycle, &mut r, "", "after running-in")?;
    // Wear: basic cycles until the energy introduced in all reaches the rated energy.
    let mut wear: Vec<Vec<Drop>> = vec![];
    let so_far = introduced(&delivered) + cycles.iter().map(|c| introduced(c)).sum::<f64>();
    let mut total = so_far;
    while total < p.wear_energy {
        progress.update(((total - so_far) / 1e3) as u64, ((p.wear_energy - so_far) / 1e3) as u64, "wear cycles (kJ introduced)");
        let cycle = basic_cycle(&mut m, guard)?;
        total += introduced(&cycle);
        wear.push(cycle);
    }
    let (mut kn_ref, mut km_ref) = (kn, km);
    if let Some(last) = wear.last().cloned() {
        let (kn_w, km_w) = capacities_of(&mut m.rig, p, st_k, &last, &mut r, "_wear", &format!("after {:.1} MJ introduced", total * 1e-6))?;
        r.figure("E_wear", "energy introduced by the end of the wear stage", total, "J", "MJ", 1e-6);
        r.figure("wear_cycles", "basic cycles of the wear stage", wear.len() as f64, "", "", 1.0);
        r.figure("dE_kn_wear", "change of E_kn over the wear stage", kn_w / kn - 1.0, "", "%", 100.0);
        r.figure("dE_km_wear", "change of E_km over the wear stage", km_w / km - 1.0, "", "%", 100.0);
        (kn_ref, km_ref) = (kn_w, km_w);
    }
    // Ultimate load: 10 mm above the closing height, raised until the force reaches the
    // ultimate force, then the drops from there.
    let mut ultimate: Vec<Drop> = vec![];
    if p.ultimate_drops > 0 {
        let basis = wear.last().unwrap_or(&last_cycle);
        let close = basis.iter().find(|d| d.closed).map_or(basis.last().map_or(p.increment, |d| d.height), |d| d.height);
        let mut h = close + p.ultimate_increment;
        let mut climb = vec![];
        loop {
            progress.update(climb.len() as u64, guard as u64, "ultimate-load height");
            let d = m.drop(h)?;
            let reached = d.p_max >= p.ultimate_force;
            climb.push(d);
            if reached {
                break;
            }
            if climb.len() >= guard || h > MAX_HEIGHT {
                return Err(format!(
                    "the ultimate-load force {:.2} MN is not reached from heights up to {h:.2} m (largest force {:.3} MN)",
                    p.ultimate_force * 1e-6,
                    climb.iter().map(|d| d.p_max).fold(0.0, f64::max) * 1e-6
                ));
            }
            h += p.ultimate_increment;
        }
        r.figure("H_ultimate", "ultimate-load drop height", h, "m", "m", 1.0);
        for k in 0..p.ultimate_drops {
            progress.update(k as u64, p.ultimate_drops as u64, "ultimate-load drops");
            ultimate.push(m.drop(h)?);
        }
        r.figure(
            "P_ultimate",
            "largest force of the ultimate-load drops",
            ultimate.iter().map(|d| d.p_max).fold(0.0, f64::max),
            "N",
            "MN",
            1e-6,
        );
        ultimate.splice(0..0, climb);
        progress.update(0, 1, "capacities after the ultimate load");
        let after = basic_cycle(&mut m, guard)?;
        let (kn_u, km_u) = capacities_of(&mut m.rig, p, st_k, &after, &mut r, "_ultimate", "after the ultimate-load drops")?;
        r.figure("dE_kn_ultimate", "change of E_kn over the ultimate-load drops", kn_u / kn_ref - 1.0, "", "%", 100.0);
        r.figure("dE_km_ultimate", "change of E_km over the ultimate-load drops", km_u / km_ref - 1.0, "", "%", 100.0);
        ultimate.extend(after);
    }
    // The time line the specimen went through (the machine kept the thermal limits).
    let all: Vec<&Drop> = delivered.iter().chain(cycles.iter().flatten()).chain(wear.iter().flatten()).chain(&ultimate).collect();
    let (t, pauses, times) = (m.rig.t, m.pauses, m.times.clone());
    let worst = all.iter().map(|d| d.balance.abs()).fold(0.0, f64::max);
    if let Some(bad) = all.iter().find(|d| d.balance.abs() > super::collision::BALANCE_TOLERANCE || d.balance.is_nan()) {
        return Err(format!(
            "the energy balance of the drop from {:.3} m is off by {:.3e} (more than {:e}): the communication step {} s is too long for this gear, the integration is unstable; nothing is reported",
            bad.height,
            bad.balance,
            super::collision::BALANCE_TOLERANCE,
            p.step
        ));
    }
    r.figure("H_close", "closing drop height H (energy capacity series)", closing.height, "m", "m", 1.0);
    r.figure("E0", "energy capacity as delivered E0 = (H + St_k)·G", closing.energy, "J", "kJ", 1e-3);
    r.figure("P_close", "force of the closing drop", closing.p_max, "N", "MN", 1e-6);
    r.figure("W_a_close", "energy absorbed in the closing drop (area under loading)", closing.w_a, "J", "kJ", 1e-3);
    r.figure("balance_close", "(E_abs + E_stored)/(G·(H + d)) − 1 at the largest travel, closing drop", closing.balance, "", "", 1.0);
    r.figure("balance_worst", "largest |energy balance error| of all drops", worst, "", "", 1.0);
    r.figure("cycles", "running-in cycles", cycles.len() as f64, "", "", 1.0);
    r.figure("run_in_after", "running-in criterion met after cycle", run_in.map_or(f64::NAN, |c| c as f64), "", "", 1.0);
    r.figure("E_cycle", "energy capacity of the last running-in cycle", capacities.last().copied().unwrap_or(f64::NAN), "J", "kJ", 1e-3);
    r.figure("drops", "drops in all", all.len() as f64, "", "", 1.0);
    r.figure("duration", "test duration with the thermal-limit pauses", t, "s", "h", 1.0 / 3600.0);
    r.figure("pauses", "cooling pauses (600 kJ per 30 min, 800 kJ per hour)", pauses as f64, "", "", 1.0);
    let mut table = Table::new(
        "drops",
        &[
            "phase (0 as delivered, n basic cycle: running-in, then wear; the last the ultimate load)",
            "H [m]",
            "St [m]",
            "P_max [N]",
            "W_a [J]",
            "E [J]",
            "closed",
            "time [s]",
        ],
    );
    let mut at = times.iter();
    for (phase, drops) in std::iter::once(&delivered).chain(cycles.iter()).chain(wear.iter()).chain(std::iter::once(&ultimate)).enumerate()
    {
        for d in drops {
            let time = at.next().copied().unwrap_or(f64::NAN);
            table.rows.push(vec![phase as f64, d.height, d.stroke, d.p_max, d.w_a, d.energy, d.closed as u8 as f64, time]);
        }
    }
    r.tables.push(Table {
        name: "running-in cycles".into(),
        columns: vec!["cycle".into(), "capacity E [J]".into()],
        rows: capacities.iter().enumerate().map(|(i, c)| vec![(i + 1) as f64, *c]).collect(),
    });
    r.traces.push(table);
    let mut loops = Table::new("force_stroke", &["H [m]", "stroke [m]", "force [N]"]);
    let mut plot = Plot {
        file: "force_stroke.png".into(),
        title: "Drop-hammer impacts, as delivered".into(),
        x_label: "stroke St, mm".into(),
        y_label: "force P, kN".into(),
        series: vec![],
    };
    for d in &delivered {
        loops.rows.extend(d.line.iter().map(|&(x, f)| vec![d.height, x, f]));
        plot.series.push(Series {
            label: format!("H = {:.2} m", d.height),
            points: d.line.iter().map(|&(x, f)| (x * 1e3, f * 1e-3)).collect(),
            dots: false,
        });
    }
    r.traces.push(loops);
    r.plots.push(plot);
    if let Some(last) = cycles.last() {
        let pts = last.iter().map(|d| (d.p_max * 1e-6, d.w_a * 1e-3)).collect();
        r.plots.push(Plot {
            file: "energy_force.png".into(),
            title: "Absorbed energy against maximum force, last running-in cycle".into(),
            x_label: "P_max, MN".into(),
            y_label: "W_a, kJ".into(),
            series: vec![Series { label: "drops".into(), points: pts, dots: true }],
        });
    }
    r.notes.push(
        "One instance of the gear goes through the whole programme: what each drop does to it (running-in, wear, heat) stays for the next; between drops it rests on the time line (the interval and the cooling pauses)."
            .into(),
    );
    if let Some((inputs, reference)) = rec {
        let stop = inputs.rows.last().map_or(0.0, |x| x[0]);
        r.crosscheck = Some(CrossCheck { model: device.model.clone(), inputs, reference, step: p.step, stop });
    }
    progress.update(1, 1, "done");
    // The monograph's criteria (a standard's replace them: `Report::judge`).
    let criteria = super::monograph_criteria(&r.procedure);
    r.judge(&criteria);
    Ok(r)
}
