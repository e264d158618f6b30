//! Exact stepping between events (issue 16): the friction couplings followed from event
//! to event with element k in closed form, against the fine backward-Euler grid that
//! preceded it, and independent of how the host cuts a straight input path.

use railfmu::models::friction_gear::catalogue::{index, params_of, FITTED};
use railfmu::models::friction_gear::curve::Curve;
use railfmu::models::friction_gear::gear::GearLaw;
use railfmu::models::friction_gear::physics::{Coupling, CouplingParams, GearSet, Plastic};
use railfmu::thermal::ThermalParams;

fn preset(id: &str) -> CouplingParams {
    params_of(&FITTED[index(id)])
}

/// A pair coupling: the preset's gear (one) against a run-in Sh-2-V (one).
fn pair(id: &str) -> CouplingParams {
    let base = preset("DraftGear_Sh2V_RunIn");
    let g2 = GearSet { count: 1.0, ..base.gears[0].clone() };
    let g1 = GearSet { count: 1.0, ..preset(id).gears[0].clone() };
    CouplingParams { gears: vec![g1, g2], ..base }
}

/// Pseudo-random numbers in [0, 1) (xorshift), so that the paths are reproducible.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Breakpoints (t, q) of a random piecewise-linear path: compressions and releases of
/// random depth and speed (up to 3 m/s), some into closure, some into tension, with
/// holds; `n` legs.
fn random_path(seed: u64, n: usize, depth: f64) -> Vec<(f64, f64)> {
    let mut r = Rng(seed);
    let (mut t, mut q) = (0.0, 0.0);
    let mut pts = vec![(t, q)];
    for _ in 0..n {
        let target = if r.next() < 0.2 { depth * 0.3 * r.next() } else { -depth * r.next() };
        let speed = 0.02 + 3.0 * r.next() * r.next();
        // Breakpoints on a 10 ms grid, so that every host step of this test sees the
        // same straight pieces.
        t += ((target - q).abs() / speed / 0.01).ceil().max(1.0) * 0.01;
        q = target;
        pts.push((t, q));
        if r.next() < 0.3 {
            t += 0.01 * (1.0 + (5.0 * r.next()).floor());
            pts.push((t, q));
        }
    }
    pts
}

/// q at time t on the path.
fn at(path: &[(f64, f64)], t: f64) -> f64 {
    let i = path.partition_point(|p| p.0 <= t).clamp(1, path.len() - 1);
    let ((t0, q0), (t1, q1)) = (path[i - 1], path[i]);
    q0 + (q1 - q0) * ((t - t0) / (t1 - t0)).clamp(0.0, 1.0)
}

/// Runs `c` along the path at step h; `grid`: sub-steps of the old grid per step (0:
/// exact). Returns the forces at the steps.
fn run(c: &mut Coupling, path: &[(f64, f64)], h: f64, grid: usize) -> Vec<f64> {
    let t_end = path.last().unwrap().0;
    let n = (t_end / h).round() as usize;
    let mut out = Vec::with_capacity(n);
    for i in 1..=n {
        let t = (i as f64 * h).min(t_end);
        let t0 = ((i - 1) as f64 * h).min(t_end);
        if grid == 0 {
            c.advance(at(path, t), t - t0);
        } else {
            for k in 1..=grid {
                let tk = t0 + (t - t0) * k as f64 / grid as f64;
                c.move_to(at(path, tk), (t - t0) / grid as f64);
            }
        }
        out.push(c.force());
    }
    out
}

/// A bogie spring set with friction wedges (chapter 3): branches through the origin,
/// rigid wedges, the side frame and wheelsets as element k, lifting off in tension.
fn wedge_set() -> CouplingParams {
    let (c_load, c_unload, stroke) = (4.4e6, 3.6e6, 0.085);
    let law = GearLaw::new(Curve::linear(0.0, c_load, stroke), Curve::linear(0.0, c_unload, stroke), 1e10).unwrap();
    let thermal = ThermalParams { capacity: 6e4, conductance: 8.0, ambient: 293.15 };
    CouplingParams { compression_only: true, ..CouplingParams::single(law, 1.0, 6e7, 1.5e5, 0.0, thermal) }
}

fn cases() -> Vec<(String, CouplingParams)> {
    let mut out = vec![];
    for id in ["DraftGear_Sh2V_RunIn", "DraftGear_PMK110A_RunIn", "DraftGear_R2P_Dynamic", "DraftGear_TsNIIN6"] {
        out.push((id.to_string(), preset(id)));
    }
    let mut gap = preset("DraftGear_Sh2V_RunIn");
    gap.gap = 0.02;
    out.push(("Sh2V with 20 mm slack".into(), gap));
    let mut plastic = preset("DraftGear_Sh2V_RunIn");
    plastic.plastic = Some(Plastic { s_s: 1.5e6, k_ks: 2.0e7 });
    out.push(("Sh2V, element k yielding".into(), plastic));
    // A loading table with a grasp at 30 mm released to 0.7 MN (2.9).
    let loading = Curve::new(vec![(0.0, 1e5), (0.03, 1.0e6), (0.04, 0.7e6), (0.09, 1.8e6)]).unwrap();
    let law = GearLaw::new(loading.clone(), loading.scaled(0.2), 2e9).unwrap();
    let thermal = ThermalParams { capacity: 6e4, conductance: 8.0, ambient: 293.15 };
    out.push(("grasping table".into(), CouplingParams::single(law.clone(), 1.0, 1e8, 5e4, 0.0, thermal)));
    let sh2v = preset("DraftGear_Sh2V_RunIn");
    let grasp = GearSet { law, count: 1.0, thermal, running_in: None, booster: None };
    out.push((
        "pair grasping + Sh2V".into(),
        CouplingParams { gears: vec![grasp, GearSet { count: 1.0, ..sh2v.gears[0].clone() }], ..sh2v },
    ));
    out.push(("wedge spring set, compression only".into(), wedge_set()));
    out.push(("pair PMK110A + Sh2V".into(), pair("DraftGear_PMK110A_RunIn")));
    out.push(("pair R2P + Sh2V".into(), pair("DraftGear_R2P_Dynamic")));
    out
}

#[test]
fn exact_steps_agree_with_the_fine_grid_and_keep_the_energy_balance() {
    for (name, p) in cases() {
        // Free play: a slack, the one a residual deformation of element k opens, or a
        // one-sided coupling's lift-off (the bodies part as across a slack).
        let slack = p.gap > 0.0 || p.plastic.is_some() || p.compression_only;
        for seed in 1..=2u64 {
            let path = random_path(seed * 7919, 12, if seed == 1 { 0.12 } else { 0.2 });
            let mut exact = Coupling::new(p.clone(), 0.0, 293.15);
            let mut grid = Coupling::new(p.clone(), 0.0, 293.15);
            let fe = run(&mut exact, &path, 1e-3, 0);
            let fg = run(&mut grid, &path, 1e-3, 1000);
            let peak = fg.iter().fold(0.0f64, |a, f| a.max(f.abs()));
            // With free play the grid chatters for a sub-step as the cars part (it snaps
            // element k to rest and touches again, 20-40 kN); the exact solution parts
            // once, where k_k*w + beta_k*dw/dt reaches 0. Compared where both carry
            // more than 5 % of the peak there.
            let worst = fe
                .iter()
                .zip(&fg)
                .filter(|(a, b)| !slack || a.abs().min(b.abs()) > 0.05 * peak)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            let balance = (exact.work() - exact.dissipated() - exact.stored()).abs() / exact.work().abs().max(1.0);
            let absorbed = (exact.dissipated() - grid.dissipated()).abs() / grid.dissipated().max(1.0);
            let peak_e = fe.iter().fold(0.0f64, |a, f| a.max(f.abs()));
            if p.compression_only {
                // Lifted off in tension: never a pulling force, exact or on the grid.
                assert!(fe.iter().chain(&fg).all(|f| *f <= 0.0), "{name}, seed {seed}: a one-sided coupling pulled");
            }
            assert_eq!(exact.jumps(), grid.jumps(), "{name}, seed {seed}: grasp releases");
            assert_eq!(exact.grid_fallbacks(), 0, "{name}, seed {seed}: a step fell back to the grid");
            eprintln!(
                "{name:28} seed {seed}: {} releases, peak {:7.1} kN ({:+.1e}), worst |exact - grid 1 us| {:.1e} of peak, E_abs {absorbed:.1e}, balance {balance:.0e}",
                exact.jumps(),
                peak * 1e-3,
                peak_e / peak - 1.0,
                worst / peak,
            );
            assert!(worst < 2e-3 * peak, "{name}, seed {seed}: worst force difference {worst} N, peak {peak} N");
            assert!((peak_e - peak).abs() < 1e-3 * peak, "{name}, seed {seed}: peak {peak_e} against the grid's {peak}");
            assert!(absorbed < if slack { 5e-3 } else { 2e-5 }, "{name}, seed {seed}: absorbed energy differs by {absorbed:e}");
            assert!(balance < 1e-12, "{name}, seed {seed}: W - E_abs - E_stored = {balance:e} of W");
        }
    }
}

#[test]
fn results_do_not_depend_on_how_the_host_cuts_a_straight_path() {
    // Breakpoints on a 10 ms grid: hosts at 10, 1 and 0.1 ms see the same input, and
    // exact stepping must give them the same forces at the common instants (to the
    // rounding of the event times and of the paths' vertices: up to 1.4e-10 of the peak).
    for (name, p) in cases() {
        let path = random_path(104_729, 10, 0.12);
        let runs: Vec<Vec<f64>> = [1e-2, 1e-3, 1e-4]
            .iter()
            .map(|&h| {
                let f = run(&mut Coupling::new(p.clone(), 0.0, 293.15), &path, h, 0);
                let every = (1e-2 / h).round() as usize;
                f.iter().skip(every - 1).step_by(every).copied().collect()
            })
            .collect();
        let peak = runs[2].iter().fold(0.0f64, |a, f| a.max(f.abs()));
        for r in &runs[..2] {
            let worst = r.iter().zip(&runs[2]).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            eprintln!("{name:28}: worst force difference to 0.1 ms {:.1e} of the peak", worst / peak);
            assert!(worst < 1e-8 * peak, "{name}: {worst} N");
        }
    }
}

#[test]
fn small_jumps_at_communication_points_walk_the_track_as_move_to_would() {
    // A host whose q at each communication point is a little off the last step's end
    // (a Verlet master sets q from its positions, v from its velocities): the jump in no
    // time along the kept path must give what the series solution of move_to(q, 0)
    // gives, and W = E_abs + E_stored must still hold.
    let mut r = Rng(2_147_483_647);
    for (name, p) in cases() {
        let path = random_path(15_485_863, 8, 0.2);
        let (mut a, mut b) = (Coupling::new(p.clone(), 0.0, 293.15), Coupling::new(p.clone(), 0.0, 293.15));
        let h = 1e-3;
        let n = (path.last().unwrap().0 / h).round() as usize;
        let mut worst: f64 = 0.0;
        let mut peak: f64 = 0.0;
        for i in 1..=n {
            let off = 2e-6 * (r.next() - 0.5);
            let q0 = at(&path, (i - 1) as f64 * h) + off;
            a.jump(q0);
            b.move_to(q0, 0.0);
            worst = worst.max((a.force() - b.force()).abs());
            let q1 = at(&path, i as f64 * h);
            a.advance(q1, h);
            b.advance(q1, h);
            worst = worst.max((a.force() - b.force()).abs());
            peak = peak.max(b.force().abs());
        }
        let balance = (a.work() - a.dissipated() - a.stored()).abs() / a.work().abs().max(1.0);
        eprintln!("{name:28}: jump on the track against move_to(q, 0): worst {:.1e} of the peak, balance {balance:.0e}", worst / peak);
        assert!(worst < 1e-8 * peak, "{name}: {worst} N");
        assert!(balance < 1e-12, "{name}: {balance:e}");
        assert_eq!(a.grid_fallbacks(), 0, "{name}: a step fell back to the grid");
    }
}

#[test]
fn long_communication_steps_with_turns_inside_them_give_the_same_forces() {
    // A sine-like path through straight pieces 0.25 s long (a slow load cycle of a train
    // coupling): steps of 0.25 s see the gear turn inside them; the forces at their ends
    // must equal those of 50 ms and 1 ms steps along the same path.
    let mut pts = vec![(0.0, 0.0)];
    for i in 1..=24 {
        let t = 0.25 * i as f64;
        pts.push((t, -0.06 * (1.0 - (std::f64::consts::PI * t / 1.5).cos()) + 0.01 * (3.0 * t).sin()));
    }
    for (name, p) in cases() {
        let runs: Vec<Vec<f64>> = [0.25, 0.05, 1e-3]
            .iter()
            .map(|&h| {
                let mut c = Coupling::new(p.clone(), 0.0, 293.15);
                let f = run(&mut c, &pts, h, 0);
                assert_eq!(c.grid_fallbacks(), 0, "{name}, h = {h}: a step fell back to the grid");
                let every = (0.25 / h).round() as usize;
                f.iter().skip(every - 1).step_by(every).copied().collect()
            })
            .collect();
        let peak = runs[2].iter().fold(0.0f64, |a, f| a.max(f.abs()));
        let worst = runs[..2].iter().flat_map(|r| r.iter().zip(&runs[2]).map(|(a, b)| (a - b).abs())).fold(0.0, f64::max);
        eprintln!("{name:28}: steps of 0.25 s and 50 ms against 1 ms: worst {:.1e} of the peak {:.0} kN", worst / peak, peak * 1e-3);
        assert!(worst < 1e-8 * peak, "{name}: {worst} N");
    }
}
