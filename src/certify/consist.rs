//! A longitudinal train of vehicles in a row (issue 16's `railfmu train`): each pair of
//! neighbours joined by a coupling of packaged FMUs loaded through their C ABI as an
//! external host loads them, under a scenario of traction, braking with a brake wave
//! and initial speeds (a shunting impact), in any combination in time.
//!
//! Vehicles are numbered from the front (0), positions x grow forwards. A coupling
//! element joins a front body a and a rear body b with q = x_a − x_b (elongation from
//! the unloaded start, tension positive) and pulls a back with S, b forward. A coupling
//! is one FMU instance (its own `n_gears`, slack and structure element), or the two
//! vehicles' own gears in series: the front vehicle's rear gear, a coupler head of
//! mass `head_mass` (the two heads moving as one), the rear vehicle's front gear.
//!
//! The master is velocity Verlet at a fixed step h. The couplings see q at the start of
//! the step and the half-step velocity, and q is carried on as q + v·h, so that their
//! input path meets the next step's q to the last bit (no jumps). Traction and brakes are held constant over a step at
//! their values at mid-step (time t + h/2, velocities after the coupling half kick), so
//! their work is exactly force × displacement. A brake pulls against its vehicle's
//! motion, proportionally below 0.01 m/s (a vehicle at rest is held, not jerked).
//!
//! Energy: the work of traction and brakes equals the change of kinetic energy plus
//! Σ(E_abs + E_stored) of the couplings up to the master's own O(h²) error, which is
//! measured and reported.

use super::{Device, Progress, Rig, Sample};

/// One vehicle of the consist.
#[derive(Clone, Debug, PartialEq)]
pub struct Vehicle {
    pub name: String,
    pub mass: f64,
    /// Share of the locomotive force (0 for a car).
    pub traction: f64,
    /// Full brake force [N].
    pub brake: f64,
    /// Length over couplers [m] (where the brake wave is).
    pub length: f64,
    /// Speed at the start [m/s], forwards positive.
    pub speed: f64,
}

/// The coupling behind vehicle k, by index into [`Train::devices`].
#[derive(Clone, Debug, PartialEq)]
pub enum Link {
    /// One FMU instance for the whole coupling.
    One(usize),
    /// The front vehicle's rear gear and the rear vehicle's front gear, with the coupler
    /// heads between them [kg].
    Pair { rear_of_front: usize, front_of_rear: usize, head_mass: f64 },
}

/// Service or emergency braking, started at the front.
#[derive(Clone, Debug, PartialEq)]
pub struct Braking {
    /// When the front vehicle's brake starts to apply [s].
    pub start: f64,
    /// Speed of the brake wave along the train [m/s].
    pub wave_speed: f64,
    /// Time a vehicle's brake force takes to ramp to its full value [s].
    pub rise: f64,
}

/// A train and its scenario.
#[derive(Clone)]
pub struct Train {
    pub vehicles: Vec<Vehicle>,
    /// Links between vehicle k and k + 1.
    pub links: Vec<Link>,
    pub devices: Vec<Device>,
    /// Total locomotive force against time: points (t, F), linear between, the last
    /// value held [N].
    pub traction: Vec<(f64, f64)>,
    pub braking: Option<Braking>,
    pub step: f64,
    pub duration: f64,
    /// Record every this many steps.
    pub every: usize,
}

/// What a run recorded.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrainRun {
    pub times: Vec<f64>,
    /// Per record, per coupling: force S [N] (of the front element of a pair).
    pub forces: Vec<Vec<f64>>,
    /// Per coupling: largest tension and compression (positive) [N] and when [s].
    pub max_tension: Vec<(f64, f64)>,
    pub max_compression: Vec<(f64, f64)>,
    /// Per coupling: largest extension and closing of its travel q (positive) [m], the
    /// relative displacement of the two vehicles (both gears and the heads of a pair).
    pub max_extension: Vec<f64>,
    pub max_closing: Vec<f64>,
    /// Work of traction and of the brakes [J] (the brakes' negative).
    pub traction_work: f64,
    pub brake_work: f64,
    pub kinetic_start: f64,
    pub kinetic_end: f64,
    /// Σ(E_abs + E_stored) of all coupling elements at the end [J] (NaN if an FMU has
    /// no E_abs or E_stored).
    pub coupling_energy: f64,
    /// (traction + brakes − ΔE_kin − Σ(E_abs + E_stored)) / the energy turned over.
    pub balance: f64,
    /// The part of ΔE_kin the master's scheme makes by itself [J], exactly: per step and
    /// body, ΔE_kin exceeds the work of the mid-step external force F_e and of the
    /// couplings' mean force F̄ over the body's displacement h·v_half by
    /// h²/(2m)·(F_e + F̄)·(F̄ − F₀) (F₀: the couplings' force at the step's start). It
    /// sums to a bounded O(h²) term (for forces linear in the step, the telescoping
    /// h²/(8m)·(F₁² − F₀²) + h²/(4m)·F_e·(F₁ − F₀) of velocity Verlet); the balance less
    /// it is the master's bookkeeping to rounding (the kick uses the couplings' own work:
    /// [`TrainRun::trapezoid_gap`] is the check on the FMUs).
    pub scheme_term: f64,
    /// Σ over couplings and steps of ΔW − ½(S₀ + S₁)·Δq [J]: the couplings' own work
    /// (E_abs + E_stored) against the trapezoid of their end forces, a check on the FMUs
    /// that the master's kick (which uses their work) cannot make: O(h²) for an FMU whose
    /// W is ∫S dq, large for one whose energies are wrong.
    pub trapezoid_gap: f64,
    /// Speeds of the vehicles at the end [m/s].
    pub speeds: Vec<f64>,
}

impl TrainRun {
    /// The energy turned over [J] (at least 1 J), the measure of the balance's errors:
    /// the work of locomotives and brakes and the kinetic energies at both ends.
    pub fn turned_over(&self) -> f64 {
        (self.traction_work.abs() + self.brake_work.abs() + self.kinetic_start + self.kinetic_end).max(1.0)
    }
}

/// Below this speed a brake's force is proportional to the speed [m/s].
const BRAKE_CREEP: f64 = 0.01;

/// One FMU element between two bodies, with its input q kept as the FMU itself moves
/// it (q + v·h each step): the same number to the last bit, where q recomputed from the
/// positions would differ by their rounding (a jump at every step, and beyond a few km
/// of travel more than the FMU's picometre resolution).
struct Element {
    rig: Rig,
    front: usize,
    rear: usize,
    q: f64,
}

impl Train {
    /// Checks the numbers; errors name the vehicle or setting and the value.
    pub fn check(&self) -> Result<(), String> {
        if self.vehicles.len() < 2 {
            return Err(format!("a train of {} vehicle(s): a train needs 2 or more", self.vehicles.len()));
        }
        if self.links.len() != self.vehicles.len() - 1 {
            return Err(format!("{} couplings for {} vehicles", self.links.len(), self.vehicles.len()));
        }
        for (i, v) in self.vehicles.iter().enumerate() {
            let bad = |what: &str, x: f64, rule: &str| Err(format!("vehicle {} ({}): {what} = {x}: {rule}", i + 1, v.name));
            if !(v.mass > 0.0 && v.mass.is_finite()) {
                return bad("mass", v.mass, "must be > 0 kg");
            }
            if !(v.traction >= 0.0 && v.traction.is_finite()) {
                return bad("traction", v.traction, "must be a share >= 0");
            }
            if !(v.brake >= 0.0 && v.brake.is_finite()) {
                return bad("brake", v.brake, "must be >= 0 N");
            }
            if !(v.length > 0.0 && v.length.is_finite()) {
                return bad("length", v.length, "must be > 0 m");
            }
            if !v.speed.is_finite() {
                return bad("speed", v.speed, "must be finite");
            }
        }
        for l in &self.links {
            if let Link::Pair { head_mass, .. } = l {
                if !(*head_mass > 0.0 && head_mass.is_finite()) {
                    return Err(format!("head_mass = {head_mass}: must be > 0 kg"));
                }
            }
        }
        if !(self.step > 0.0 && self.step.is_finite()) {
            return Err(format!("step = {} s: must be > 0", self.step));
        }
        if !(self.duration > 0.0 && self.duration.is_finite()) {
            return Err(format!("duration = {} s: must be > 0", self.duration));
        }
        if self.traction.iter().any(|p| !p.0.is_finite() || !p.1.is_finite()) || self.traction.windows(2).any(|w| w[1].0 < w[0].0) {
            return Err("traction points: times must be finite and increasing".into());
        }
        if self.traction.iter().any(|p| p.1 != 0.0) && self.vehicles.iter().all(|v| v.traction == 0.0) {
            return Err("a traction force but no vehicle with a traction share (a locomotive has traction > 0)".into());
        }
        if let Some(b) = &self.braking {
            if !(b.wave_speed > 0.0 && b.wave_speed.is_finite() && b.rise >= 0.0 && b.rise.is_finite() && b.start.is_finite()) {
                return Err(format!(
                    "braking: wave_speed = {} m/s, rise = {} s: need a wave speed > 0 and a rise >= 0",
                    b.wave_speed, b.rise
                ));
            }
        }
        Ok(())
    }

    /// The total locomotive force at `t`.
    fn traction_at(&self, t: f64) -> f64 {
        match self.traction.as_slice() {
            [] => 0.0,
            [p, ..] if t <= p.0 => p.1,
            pts => super::interpolate(pts, t).unwrap_or(pts[pts.len() - 1].1),
        }
    }

    /// Each vehicle's middle, measured from the front [m]: the brake wave reaches it
    /// after this distance over the wave speed, and its brake force then ramps in.
    fn midpoints(&self) -> Vec<f64> {
        let mut at = 0.0;
        self.vehicles
            .iter()
            .map(|v| {
                let mid = at + 0.5 * v.length;
                at += v.length;
                mid
            })
            .collect()
    }
}

/// Runs the train. The FMU instances are made here; an FMU that fails names its
/// coupling, the time and its own log.
pub fn run(train: &Train, progress: &dyn Progress) -> Result<TrainRun, String> {
    train.check()?;
    let n_veh = train.vehicles.len();
    let mut mass: Vec<f64> = train.vehicles.iter().map(|v| v.mass).collect();
    let mut v: Vec<f64> = train.vehicles.iter().map(|v| v.speed).collect();
    // Elements; a pair adds a head body.
    let mut elements: Vec<Element> = vec![];
    let mut coupling_element = vec![]; // the element whose force stands for coupling k
    for (k, link) in train.links.iter().enumerate() {
        let name = |what: &str| format!("coupling {} ({} - {}){what}", k + 1, train.vehicles[k].name, train.vehicles[k + 1].name);
        let make = |dev: usize, label: String| -> Result<Rig, String> {
            let d = train.devices.get(dev).ok_or_else(|| format!("{label}: no device {dev}"))?;
            Rig::from_slave(d, d.instance(&label)?).map(Rig::energies_only).map_err(|e| format!("{label}: {e}"))
        };
        coupling_element.push(elements.len());
        match link {
            Link::One(dev) => elements.push(Element { rig: make(*dev, name(""))?, front: k, rear: k + 1, q: 0.0 }),
            Link::Pair { rear_of_front, front_of_rear, head_mass } => {
                let head = mass.len();
                mass.push(*head_mass);
                // The heads start at the speed of the faster neighbour's mean (in contact).
                let vh = 0.5 * (v[k] + v[k + 1]);
                v.push(vh);
                elements.push(Element {
                    rig: make(*rear_of_front, name(", rear gear of the front vehicle"))?,
                    front: k,
                    rear: head,
                    q: 0.0,
                });
                elements.push(Element {
                    rig: make(*front_of_rear, name(", front gear of the rear vehicle"))?,
                    front: head,
                    rear: k + 1,
                    q: 0.0,
                });
            }
        }
    }
    let n_body = mass.len();
    let e0: f64 = elements.iter().map(|e| e.rig.last.e_abs + e.rig.last.e_stored).sum();
    let kinetic = |v: &[f64]| -> f64 { v.iter().zip(&mass).map(|(v, m)| 0.5 * m * v * v).sum() };
    let shares: f64 = train.vehicles.iter().map(|v| v.traction).sum();
    let mids = train.midpoints();
    let h = train.step;
    let steps = (train.duration / h).round().max(1.0) as usize;
    let mut out = TrainRun {
        max_tension: vec![(0.0, 0.0); train.links.len()],
        max_compression: vec![(0.0, 0.0); train.links.len()],
        max_extension: vec![0.0; train.links.len()],
        max_closing: vec![0.0; train.links.len()],
        kinetic_start: kinetic(&v),
        ..Default::default()
    };
    let mut s: Vec<f64> = elements.iter().map(|e| e.rig.last.s).collect();
    let mut fc = vec![0.0; n_body];
    coupling_forces(&elements, &s, &mut fc);
    let mut fe = vec![0.0; n_body];
    let (mut s_mean, mut fc_mean) = (s.clone(), vec![0.0; n_body]);
    let report_every = (steps / 200).max(1);
    for step in 0..steps {
        let t = step as f64 * h;
        // Half kick by the couplings, then the external forces at mid-step.
        let v_star: Vec<f64> = (0..n_body).map(|i| v[i] + 0.5 * h * fc[i] / mass[i]).collect();
        let traction = train.traction_at(t + 0.5 * h);
        for (i, veh) in train.vehicles.iter().enumerate() {
            let mut f = if shares > 0.0 { traction * veh.traction / shares } else { 0.0 };
            if let Some(b) = &train.braking {
                let since = t + 0.5 * h - b.start - mids[i] / b.wave_speed;
                let factor = if since <= 0.0 {
                    0.0
                } else if b.rise > 0.0 {
                    (since / b.rise).min(1.0)
                } else {
                    1.0
                };
                f -= veh.brake * factor * (v_star[i] / BRAKE_CREEP).clamp(-1.0, 1.0);
            }
            fe[i] = f;
        }
        let half: Vec<f64> = (0..n_body).map(|i| v_star[i] + 0.5 * h * fe[i] / mass[i]).collect();
        for (i, e) in elements.iter_mut().enumerate() {
            let rate = half[e.front] - half[e.rear];
            let before = e.rig.last;
            let sample = e.rig.step(e.q, rate, h).map_err(|err| {
                let which = coupling_element.iter().rposition(|&c| c <= i).map_or(i + 1, |k| k + 1);
                format!("coupling {which} ({} - {}) at t = {t} s: {err}", train.vehicles[which - 1].name, train.vehicles[which].name)
            })?;
            s[i] = sample.s;
            s_mean[i] = mean_force(&before, &sample, rate * h);
            let dw = (sample.e_abs + sample.e_stored) - (before.e_abs + before.e_stored);
            out.trapezoid_gap += dw - 0.5 * (before.s + sample.s) * rate * h;
            e.q += rate * h;
        }
        for (i, veh) in train.vehicles.iter().enumerate() {
            let tr = if shares > 0.0 { traction * veh.traction / shares } else { 0.0 };
            out.traction_work += tr * half[i] * h;
            out.brake_work += (fe[i] - tr) * half[i] * h;
        }
        // The step's kick by the couplings is their impulse over the step, h·S̄ (the
        // first half-kick gave h/2·S₀ of it): momentum and, to the scheme's term below,
        // energy as the FMUs' own paths have them, events inside the step included.
        coupling_forces(&elements, &s_mean, &mut fc_mean);
        for i in 0..n_body {
            let f0 = fc[i];
            v[i] = half[i] + 0.5 * h * fe[i] / mass[i] + h * (fc_mean[i] - 0.5 * f0) / mass[i];
            out.scheme_term += h * h / (2.0 * mass[i]) * (fe[i] + fc_mean[i]) * (fc_mean[i] - f0);
        }
        coupling_forces(&elements, &s, &mut fc);
        let t1 = t + h;
        for (k, &c) in coupling_element.iter().enumerate() {
            let f = s[c];
            if f > out.max_tension[k].0 {
                out.max_tension[k] = (f, t1);
            }
            if -f > out.max_compression[k].0 {
                out.max_compression[k] = (-f, t1);
            }
            let parts = if matches!(train.links[k], Link::Pair { .. }) { 2 } else { 1 };
            let q: f64 = elements[c..c + parts].iter().map(|e| e.q).sum();
            out.max_extension[k] = out.max_extension[k].max(q);
            out.max_closing[k] = out.max_closing[k].max(-q);
        }
        if (step + 1) % train.every.max(1) == 0 || step + 1 == steps {
            out.times.push(t1);
            out.forces.push(coupling_element.iter().map(|&c| s[c]).collect());
        }
        if step % report_every == 0 {
            progress.update(step as u64, steps as u64, &format!("t = {t1:.2} s"));
        }
    }
    out.kinetic_end = kinetic(&v);
    out.speeds = v[..n_veh].to_vec();
    let e_end: f64 = elements.iter().map(|e| e.rig.last.e_abs + e.rig.last.e_stored).sum();
    out.coupling_energy = e_end - e0;
    let external = out.traction_work + out.brake_work;
    out.balance = (external - (out.kinetic_end - out.kinetic_start) - out.coupling_energy) / out.turned_over();
    Ok(out)
}

/// A coupling's mean force over a step in which its input moved by `dq` along a
/// straight line [N]: its work's change over `dq`, ΔW/Δq with W = E_abs + E_stored
/// (= ∫S dq, exactly along the FMU's own path, kinks inside the step included); the
/// trapezoid of the end forces where the work is not known or `dq` too small for the
/// quotient to be accurate to 1e-6 of the force.
pub fn mean_force(before: &Sample, after: &Sample, dq: f64) -> f64 {
    let trapezoid = 0.5 * (before.s + after.s);
    let (w0, w1) = (before.e_abs + before.e_stored, after.e_abs + after.e_stored);
    let rounding = 4.0 * f64::EPSILON * (w0.abs() + w1.abs());
    let tolerance = 1e-6 * before.s.abs().max(after.s.abs()).max(1.0);
    if w0.is_finite() && w1.is_finite() && dq != 0.0 && rounding <= tolerance * dq.abs() {
        (w1 - w0) / dq
    } else {
        trapezoid
    }
}

/// The coupling forces on the bodies: S pulls the front body back, the rear forward.
fn coupling_forces(elements: &[Element], s: &[f64], f: &mut [f64]) {
    f.iter_mut().for_each(|x| *x = 0.0);
    for (e, s) in elements.iter().zip(s) {
        f[e.front] -= s;
        f[e.rear] += s;
    }
}
