//! Long runs (robustness issue, section 8), not timed tests: a friction gear through 10⁶
//! random load cycles and a hydraulic damper through 10⁷ steps, through the packaged
//! binaries. Each must keep W = E_abs + E_stored to 1e-6 of W, return to its rest
//! position (no drift), and cost the same per step at the end as at the start. Then the
//! damper's bench endurance test of 10.1.1 (2·10⁶ cycles at 25 mm, its wall time).
//! Run: `cargo bench --bench long_run [-- cycles steps damper_cycles]` (after packaging;
//! 0 skips a part).

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use common::suite::Rng;
use railfmu::coupling::{E_ABS, E_STORED, Q, S, V, W};
use railfmu::fmi::meta::ModelMeta;
use railfmu::import::Slave;
use railfmu::models::friction_gear::{self as fg, X_GEAR};
use railfmu::models::hydraulic::fmu::{self as hd, DAMPER_META};

fn energies(s: &mut Slave) -> [f64; 4] {
    let (_, e) = s.get_real(&[W as u32, E_ABS as u32, E_STORED as u32, S as u32]).unwrap();
    [e[0], e[1], e[2], e[3]]
}

/// Steps (q, v) through the slave; returns the host time spent.
struct Driver {
    s: Slave,
    t: f64,
    q: f64,
    steps: u64,
}
impl Driver {
    fn step(&mut self, v: f64, h: f64) {
        self.s.set_real(&[Q as u32, V as u32], &[self.q, v]).unwrap();
        let st = self.s.do_step(self.t, h).unwrap();
        assert!(st <= railfmu::fmi::log::Status::Warning, "{:?}", self.s.messages());
        self.q += v * h;
        self.t += h;
        self.steps += 1;
    }
}

fn report(name: &str, d: &mut Driver, costs: &[f64], rest_check: impl Fn(&mut Slave) -> (f64, f64)) -> bool {
    let [w, e_abs, e_st, s] = energies(&mut d.s);
    let balance = (w - e_abs - e_st).abs() / w.abs().max(1.0);
    let (rest_force, rest_position) = rest_check(&mut d.s);
    let k = (costs.len() / 10).max(1);
    let (first, last) = (costs[..k].iter().sum::<f64>() / k as f64, costs[costs.len() - k..].iter().sum::<f64>() / k as f64);
    println!(
        "{name}: {} steps, {:.0} s simulated; W = {w:.6e} J, |W - E_abs - E_stored| / W = {balance:.1e}; at rest S = {s:.3e} N, \
residual force {rest_force:.3e} N, residual position {rest_position:.3e} m; cost per step first/last tenth {:.0}/{:.0} ns (ratio {:.3})",
        d.steps,
        d.t,
        first,
        last,
        last / first
    );
    balance <= 1e-6 && rest_force.abs() <= 1e-3 && rest_position.abs() <= 1e-9 && last / first < 1.25
}

fn friction_gear(cycles: usize) -> bool {
    let meta: &ModelMeta = &fg::META;
    let lib = common::load(meta);
    // A coarser internal step than the default (1e-4 s): the run is about drift, not detail.
    let s = Slave::ready(&lib, "long-gear", &[(fg::H_MAX as u32, 1e-4)], &[]).unwrap();
    let mut d = Driver { s, t: 0.0, q: 0.0, steps: 0 };
    let mut rng = Rng(42);
    let mut costs = Vec::with_capacity(cycles / 1000 + 1);
    let (mut clock, mut block_start) = (Instant::now(), 0u64);
    let h = 1e-3;
    for c in 0..cycles {
        // Compress at 0.3-2 m/s to 5-110 % of the two gears' stroke (some close), back to 0.
        let v = 0.3 + 1.7 * rng.next();
        let depth = (0.05 + 1.05 * rng.next()) * 2.0 * fg::SH2V_STROKE;
        let n = (depth / (v * h)).ceil() as usize;
        for _ in 0..n {
            d.step(-v, h);
        }
        while d.q < 0.0 {
            let vb = (-d.q / h).min(v);
            d.step(vb, h);
        }
        if c % 1000 == 999 {
            costs.push(clock.elapsed().as_nanos() as f64 / (d.steps - block_start) as f64);
            (clock, block_start) = (Instant::now(), d.steps);
        }
    }
    d.step(0.0, h);
    report(&format!("FrictionDraftGear, {cycles} load cycles"), &mut d, &costs, |s| {
        let (_, x) = s.get_real(&[S as u32, X_GEAR as u32]).unwrap();
        (x[0], x[1])
    })
}

fn hydraulic_damper(steps: usize) -> bool {
    let meta: &ModelMeta = &DAMPER_META;
    let lib = common::load(meta);
    let s = Slave::ready(&lib, "long-damper", &[], &[]).unwrap();
    let mut d = Driver { s, t: 0.0, q: 0.0, steps: 0 };
    let mut rng = Rng(7);
    let (h, mut v, mut hold) = (1e-3, 0.0, 0usize);
    let mut costs = Vec::with_capacity(steps / 10_000 + 1);
    let mut clock = Instant::now();
    for k in 0..steps {
        if hold == 0 {
            v = 0.6 * (2.0 * rng.next() - 1.0);
            hold = 5 + (rng.next() * 60.0) as usize;
        }
        if d.q.abs() > 0.05 {
            v = -0.3 * d.q.signum();
        }
        d.step(v, h);
        hold -= 1;
        if k % 10_000 == 9_999 {
            costs.push(clock.elapsed().as_nanos() as f64 / 10_000.0);
            clock = Instant::now();
        }
    }
    // Back to q = 0 and rest there: the force and element k relax to zero.
    while d.q.abs() > 1e-12 {
        let vb = (-d.q / h).clamp(-0.1, 0.1);
        d.step(vb, h);
    }
    d.q = 0.0;
    for _ in 0..2000 {
        d.step(0.0, h);
    }
    report(&format!("HydraulicDamper, {steps} random steps"), &mut d, &costs, |s| {
        let (_, x) = s.get_real(&[S as u32, hd::Q_K as u32]).unwrap();
        (x[0], x[1])
    })
}

fn main() {
    let args: Vec<usize> = std::env::args().skip(1).filter_map(|a| a.parse().ok()).collect();
    let cycles = args.first().copied().unwrap_or(1_000_000);
    let steps = args.get(1).copied().unwrap_or(10_000_000);
    let damper_cycles = args.get(2).copied().unwrap_or(2_000_000);
    // 0 skips a part.
    let ok = [cycles == 0 || friction_gear(cycles), steps == 0 || hydraulic_damper(steps), damper_endurance(damper_cycles as u64)];
    if ok.contains(&false) {
        eprintln!("long run: a check failed (balance <= 1e-6 of W, back at rest, cost ratio < 1.25)");
        std::process::exit(1);
    }
}

/// The damper endurance programme of 10.1.1 (single frequency) on the packaged damper.
fn damper_endurance(cycles: u64) -> bool {
    if cycles == 0 {
        return true;
    }
    use railfmu::certify::{damper_endurance, Device};
    let mut d = Device::open(&common::fmu_path(DAMPER_META.model_identifier)).unwrap();
    let base = damper_endurance::DamperEndurance::single();
    let p = damper_endurance::DamperEndurance { cycles, check_every: (cycles * base.check_every / base.cycles).max(1), ..base };
    let t0 = Instant::now();
    let r = damper_endurance::run(&mut d, &p, &()).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "damper endurance: {cycles} cycles in {wall:.1} s wall ({:.1} h on the bench, {:.0} cooling stops): V2 force change {:+.3} %, area {:+.3} %",
        r.get("duration").unwrap() / 3600.0,
        r.get("pauses").unwrap(),
        100.0 * r.get("dP_ext_V2").unwrap(),
        100.0 * r.get("dArea").unwrap()
    );
    r.get("T_max").is_none_or(|t| t <= 353.15 + 1e-6)
}
