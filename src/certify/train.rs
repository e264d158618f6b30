//! A train as a chain of bodies (chapter 9, (9.25)-(9.43)): N equal cars coupled by
//! instances of one coupling FMU, loaded as the chapter's "train start" of an equivalent
//! rod: every coupling compressed at the force F₁ (> S₀) at rest, held at F₁ at the free
//! end, and a force F₀ added smoothly at the other end, (9.29)-(9.30). The compression
//! wave runs along the train; the master records the couplings' compressions and forces.
//!
//! Cars 0 … N−1 along x; coupling k joins car k+1 (body 1) and car k (body 2), so that its
//! q = q₀ + d_{k+1} − d_k with d the cars' displacements and q₀ the compression at F₁.
//! External forces: +F₁ on car 0, −(F₁ + F(t)) on car N−1, F(t) = F₀·(1 − cos(πt/t_r))/2
//! up to t_r. The master is velocity Verlet (as the collision master), every FMU given q
//! at the start of the step and the half-step velocity.

use super::{Device, Rig};

#[derive(Clone, Debug)]
pub struct RodStart {
    pub cars: usize,
    pub car_mass: f64,
    /// Pre-compression F₁ and the added force F₀ [N], its rise time t_r [s].
    pub f1: f64,
    pub f0: f64,
    pub rise: f64,
    pub step: f64,
    pub duration: f64,
    /// Record every `every`-th step.
    pub every: usize,
}

/// What the run recorded.
#[derive(Clone, Debug, Default)]
pub struct TrainRun {
    /// The compressions at F₁ and at F₁ + F₀ (static) [m], coupling compression −q.
    pub c1: f64,
    pub c2: f64,
    pub times: Vec<f64>,
    /// Per record, per coupling: compression −q [m] and force −S [N].
    pub compression: Vec<Vec<f64>>,
    pub force: Vec<Vec<f64>>,
    /// Largest force −S of each coupling over the run [N].
    pub peak: Vec<f64>,
}

/// The compression −q at which the coupling holds `force` statically (v = 0), by
/// bisection on the FMU's pure outputs (set q, read S; nothing is stepped).
pub fn static_compression(d: &Device, force: f64) -> Result<f64, String> {
    let [vq, vv, vs] = d.check_interface()?;
    let mut s = d.instance("static")?;
    let mut at = |c: f64| -> Result<f64, String> {
        s.set_real(&[vq, vv], &[-c, 0.0])?;
        Ok(-s.get_real(&[vs])?.1[0])
    };
    let (mut lo, mut hi) = (0.0, 1e-3);
    while at(hi)? < force {
        hi *= 2.0;
        if hi > 10.0 {
            return Err(format!("{}: the coupling does not reach {force} N within 10 m", d.model));
        }
    }
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if at(mid)? < force {
            lo = mid
        } else {
            hi = mid
        }
    }
    Ok(0.5 * (lo + hi))
}

/// Runs the train start on `cars` cars coupled by instances of `d`.
pub fn run(d: &Device, p: &RodStart) -> Result<TrainRun, String> {
    if p.cars < 2 {
        return Err(format!("cars = {}: a train start needs 2 cars or more", p.cars));
    }
    for (name, x) in [("car_mass", p.car_mass), ("f1", p.f1), ("f0", p.f0), ("step", p.step), ("duration", p.duration)] {
        if !(x > 0.0 && x.is_finite()) {
            return Err(format!("{name} = {x}: must be > 0 and finite"));
        }
    }
    if !(p.rise >= 0.0 && p.rise.is_finite()) {
        return Err(format!("rise = {}: must be >= 0 and finite", p.rise));
    }
    let [vq, ..] = d.check_interface()?;
    let (c1, c2) = (static_compression(d, p.f1)?, static_compression(d, p.f1 + p.f0)?);
    if c1 <= 1e-9 {
        return Err(format!(
            "{}: F1 = {} N does not compress the couplings (their pre-tension holds it): (9.29) needs F1 > S0",
            d.model, p.f1
        ));
    }
    let n = p.cars - 1;
    let mut rigs = Vec::with_capacity(n);
    for k in 0..n {
        rigs.push(Rig::from_slave(d, d.instance_with(&format!("coupling-{k}"), &[(vq, -c1)])?)?);
    }
    let (m, h) = (p.car_mass, p.step);
    let mut x = vec![0.0f64; p.cars];
    let mut v = vec![0.0f64; p.cars];
    let mut s: Vec<f64> = vec![-p.f1; n];
    let push = |t: f64| if t >= p.rise { p.f0 } else { p.f0 * 0.5 * (1.0 - (std::f64::consts::PI * t / p.rise).cos()) };
    let accel = |s: &[f64], t: f64, i: usize| -> f64 {
        let mut f = 0.0;
        if i > 0 {
            f -= s[i - 1]; // coupling i−1: car i is its body 1
        }
        if i < n {
            f += s[i]; // coupling i: car i is its body 2
        }
        if i == 0 {
            f += p.f1;
        }
        if i == n {
            f -= p.f1 + push(t);
        }
        f / m
    };
    let mut run = TrainRun { c1, c2, peak: vec![p.f1; n], ..Default::default() };
    let steps = (p.duration / h).ceil() as usize;
    for k in 0..steps {
        let t = k as f64 * h;
        let half: Vec<f64> = (0..p.cars).map(|i| v[i] + 0.5 * h * accel(&s, t, i)).collect();
        for (j, rig) in rigs.iter_mut().enumerate() {
            let q = -c1 + x[j + 1] - x[j];
            s[j] = rig.step(q, half[j + 1] - half[j], h).map_err(|e| format!("coupling {j} at t = {t} s: {e}"))?.s;
        }
        for i in 0..p.cars {
            x[i] += half[i] * h;
        }
        for i in 0..p.cars {
            v[i] = half[i] + 0.5 * h * accel(&s, t + h, i);
        }
        for (pk, &f) in run.peak.iter_mut().zip(&s) {
            *pk = pk.max(-f);
        }
        if (k + 1) % p.every.max(1) == 0 {
            run.times.push(t + h);
            run.compression.push((0..n).map(|j| c1 - (x[j + 1] - x[j])).collect());
            run.force.push(s.iter().map(|f| -f).collect());
        }
    }
    Ok(run)
}

/// The front's width in cars, measured at the record where its middle is nearest the
/// middle of the train: the distance between the 5 % and 95 % levels of the compression
/// between c₁ and c₂, over the share 2·asin(0.9)/π = 0.713 of the full width that a sine
/// front (9.41) spends between them; with the time of that record. `None` while no record
/// holds the whole front.
pub fn front_width(r: &TrainRun) -> Option<(f64, f64)> {
    let mut best: Option<(f64, f64, f64)> = None;
    let n = r.compression.first()?.len();
    for (i, row) in r.compression.iter().enumerate() {
        if let (Some(a), Some(b), Some(mid)) = (level(r, row, 0.05), level(r, row, 0.95), level(r, row, 0.5)) {
            let off = (mid - 0.5 * n as f64).abs();
            if best.is_none_or(|x| off < x.0) {
                best = Some((off, (b - a).abs() / (2.0 * 0.9f64.asin() / std::f64::consts::PI), r.times[i]));
            }
        }
    }
    best.map(|b| (b.1, b.2))
}

/// Where along a record (couplings from the free end, fractional) the compression first
/// crosses the level c₁ + f·(c₂ − c₁).
fn level(r: &TrainRun, row: &[f64], f: f64) -> Option<f64> {
    let c = r.c1 + f * (r.c2 - r.c1);
    (0..row.len().saturating_sub(1))
        .find(|&k| (row[k] - c) * (row[k + 1] - c) <= 0.0 && row[k + 1] != row[k])
        .map(|k| k as f64 + (c - row[k]) / (row[k + 1] - row[k]))
}

/// The front's speed in cars per second: its 50 % level timed from 70 % to 30 % of the
/// train's length (from the free end). `None` if the run does not see it pass both.
pub fn front_speed(r: &TrainRun) -> Option<f64> {
    let n = r.compression.first()?.len() as f64;
    let half = r.c1 + 0.5 * (r.c2 - r.c1);
    let position = |row: &[f64]| {
        (0..row.len().saturating_sub(1))
            .find(|&k| row[k] < half && row[k + 1] >= half)
            .map(|k| k as f64 + (half - row[k]) / (row[k + 1] - row[k]))
    };
    let track: Vec<(f64, f64)> = r.compression.iter().zip(&r.times).filter_map(|(row, &t)| position(row).map(|x| (t, x))).collect();
    let at = |frac: f64| track.iter().find(|(_, x)| *x <= frac * n).copied();
    let ((t0, x0), (t1, x1)) = (at(0.7)?, at(0.3)?);
    (t1 > t0).then(|| (x0 - x1) / (t1 - t0))
}
