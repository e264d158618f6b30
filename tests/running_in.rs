//! Running-in of the as-delivered presets (chapter 1, 10.1.2): the characteristic moves
//! from the as-delivered tables to the run-in tables as friction work accumulates,
//! α = 1 − e^(−(W_f/E_r)ⁿ), renewed at each return to rest.

mod common;

use railfmu::models::friction_gear::catalogue::{index, VARIANTS};
use railfmu::models::friction_gear::curve::Curve;
use railfmu::models::friction_gear::physics::Coupling;
use railfmu::models::friction_gear::tabulated::{self, running_in_energy};

/// The start values of preset `id`, one gear against a rigid stop (as in the impact
/// machine), and a stiff element k so that the gear's compression is nearly q.
fn values(id: &str) -> Vec<f64> {
    let meta = VARIANTS[index(id)];
    let mut v: Vec<f64> = meta.variables.iter().map(|v| v.start).collect();
    v[tabulated::N_GEARS] = 1.0;
    v[tabulated::K_K] = 1e10;
    v
}

fn loading_of(v: &[f64], n: usize, x: usize, s: usize) -> Curve {
    Curve::new((0..v[n] as usize).map(|j| (v[x + j], v[s + j])).collect()).unwrap()
}

/// One loading from rest to `depth` of gear compression and back to rest, on the grid
/// (`exact` false) or stepped exactly, in `n` steps each way of `dt`; the largest force.
fn cycle(c: &mut Coupling, depth: f64, n: usize, dt: f64, exact: bool) -> f64 {
    let mut peak: f64 = 0.0;
    for k in (1..=n).chain((0..n).rev()) {
        let q = -depth * k as f64 / n as f64;
        if exact {
            c.advance(q, dt)
        } else {
            c.move_to(q, dt)
        }
        peak = peak.max(-c.force());
    }
    // And a little into the free side, so that the gear is surely back at rest.
    for _ in 0..3 {
        if exact {
            c.advance(0.0, dt)
        } else {
            c.move_to(0.0, dt)
        }
    }
    peak
}

#[test]
fn the_loading_line_is_the_blend_of_friction_work_before_each_cycle() {
    for id in ["DraftGear_Sh2V_AsDelivered", "DraftGear_PMK110A_AsDelivered"] {
        let v = values(id);
        let p = tabulated::params(&v).unwrap();
        let e_r = v[tabulated::RUN_IN_ENERGY];
        assert_eq!(e_r, running_in_energy(v[tabulated::ETA]), "{id}: the default E_r");
        let delivered = loading_of(&v, tabulated::N_POINTS, tabulated::X_1, tabulated::S_1);
        let run_in = loading_of(&v, tabulated::R_N_POINTS, tabulated::R_X_1, tabulated::R_S_1);
        let mut c = Coupling::new(p, 0.0, 293.15);
        // Loadings to 60 mm: below closure for both tables.
        let depth = 0.060;
        let mut last_alpha = -1.0;
        for k in 0..30 {
            let w_f = c.friction_work();
            let alpha = -(-(w_f / e_r).powi(3)).exp_m1();
            let peak = cycle(&mut c, depth, 600, 1e-3, k % 2 == 1);
            // The top of the loading: the gear at its deepest compression.
            let x = depth - peak / 1e10;
            let expected = (1.0 - alpha) * delivered.eval(x) + alpha * run_in.eval(x);
            assert!(
                (peak / expected - 1.0).abs() < 1e-6,
                "{id}, cycle {k}: peak {peak} N, the blend at alpha = {alpha} gives {expected} N"
            );
            assert!(alpha > last_alpha || (alpha == 0.0 && k == 0), "{id}: running-in must go on");
            assert_eq!(c.sets[0].run_in, -(-(c.friction_work() / e_r).powf(3.0)).exp_m1(), "{id}: renewed at the return to rest");
            assert_eq!(v[tabulated::RUN_IN_EXPONENT], 3.0);
            last_alpha = alpha;
        }
        assert!(last_alpha > 0.5, "{id}: alpha = {last_alpha} after 30 loadings");
    }
}

#[test]
fn a_gear_as_delivered_ends_on_its_run_in_partner() {
    // Full-stroke loadings until the gear is run in: its closure energy (area under the
    // loading line to the stroke) goes from the as-delivered 25 kJ to the run-in one.
    let v = values("DraftGear_Sh2V_AsDelivered");
    let run_in = loading_of(&v, tabulated::R_N_POINTS, tabulated::R_X_1, tabulated::R_S_1);
    let delivered = loading_of(&v, tabulated::N_POINTS, tabulated::X_1, tabulated::S_1);
    let stroke = delivered.stroke();
    assert!((delivered.area(stroke) - 25e3).abs() < 1.0, "as delivered: {} J", delivered.area(stroke));
    let mut c = Coupling::new(tabulated::params(&v).unwrap(), 0.0, 293.15);
    let mut loads = 0;
    while c.sets[0].run_in < 1.0 - 1e-4 {
        cycle(&mut c, stroke * 0.999, 300, 1e-3, false);
        loads += 1;
        assert!(loads < 200, "not run in after 200 loadings");
    }
    let now = run_in.area(stroke) * c.sets[0].run_in + delivered.area(stroke) * (1.0 - c.sets[0].run_in);
    eprintln!("Sh-2-V as delivered: run in to 1e-4 after {loads} full-stroke loadings, {:.1} MJ of friction", c.friction_work() * 1e-6);
    assert!((now / run_in.area(stroke) - 1.0).abs() < 1e-4);
}

#[test]
fn energy_balance_holds_through_the_law_changes_on_random_paths() {
    let v = values("DraftGear_Sh2V_AsDelivered");
    let mut rng = common::suite::Rng(0x2545_f491_4f6c_dd1d);
    let mut rand = move || rng.next();
    for exact in [false, true] {
        let mut c = Coupling::new(tabulated::params(&v).unwrap(), 0.0, 293.15);
        let mut q = 0.0;
        let mut changes = 0;
        let mut alpha = 0.0;
        for _ in 0..400 {
            // Random targets, every third one exactly back at rest (q = 0 at a step end).
            let target = if rand() < 0.33 { 0.0 } else { -0.09 * rand() + 0.01 };
            let n = 1 + (rand() * 40.0) as usize;
            let q0 = q;
            for k in 1..=n {
                q = q0 + (target - q0) * k as f64 / n as f64;
                if exact {
                    c.advance(q, 1e-3)
                } else {
                    c.move_to(q, 1e-3)
                }
                let balance = c.work() - c.dissipated() - c.stored();
                assert!(balance.abs() <= 1e-9 * c.work().abs().max(1.0), "exact {exact}: W − E_abs − E_stored = {balance} J");
            }
            if c.sets[0].run_in != alpha {
                changes += 1;
                alpha = c.sets[0].run_in;
            }
        }
        eprintln!("exact {exact}: {changes} law renewals, alpha = {alpha:.3}");
        assert!(changes > 10 && alpha > 0.1);
    }
}

#[test]
fn a_saved_state_restores_the_law_it_had_run_in_to() {
    let v = values("DraftGear_Sh2V_AsDelivered");
    let mut a = Coupling::new(tabulated::params(&v).unwrap(), 0.0, 293.15);
    for _ in 0..3 {
        cycle(&mut a, 0.07, 200, 1e-3, true);
    }
    let saved = a.save();
    let mut b = Coupling::new(tabulated::params(&v).unwrap(), 0.0, 293.15);
    b.load(&saved).unwrap();
    assert_eq!(b.sets[0].run_in, a.sets[0].run_in);
    let (pa, pb) = (cycle(&mut a, 0.07, 200, 1e-3, true), cycle(&mut b, 0.07, 200, 1e-3, true));
    assert_eq!(pa, pb);
    assert_eq!(a.save(), b.save());
    // A share a gear cannot have is refused, and the state is left as it was.
    let mut bad = saved.clone();
    *bad.last_mut().unwrap() = 1.5;
    assert!(b.load(&bad).is_err());
    assert_eq!(b.save(), a.save());
}

#[test]
fn run_in_parameters_are_validated_by_name() {
    let base = values("DraftGear_Sh2V_AsDelivered");
    let with = |i: usize, x: f64| {
        let mut v = base.clone();
        v[i] = x;
        tabulated::params(&v).err().unwrap_or_default()
    };
    assert!(with(tabulated::RUN_IN_ENERGY, -1.0).contains("run_in_energy"));
    assert!(with(tabulated::RUN_IN_ENERGY, f64::NAN).contains("run_in_energy"));
    assert!(with(tabulated::R_ETA, 1.0).contains("r_eta"));
    assert!(with(tabulated::RUN_IN_EXPONENT, 0.0).contains("run_in_exponent"));
    let last = tabulated::R_X_1 + base[tabulated::R_N_POINTS] as usize - 1;
    assert!(with(last, 0.2).contains("r_x_"), "{}", with(last, 0.2));
    // No running-in: the run-in table is not used, nor checked.
    let mut off = base.clone();
    off[tabulated::RUN_IN_ENERGY] = 0.0;
    off[last] = 0.2;
    assert!(tabulated::params(&off).unwrap().gears[0].running_in.is_none());
    // The run-in presets do not run in.
    assert_eq!(values("DraftGear_Sh2V_RunIn")[tabulated::RUN_IN_ENERGY], 0.0);
}

#[test]
fn states_taken_mid_motion_continue_bit_for_bit_in_any_instance() {
    // As a host steps (a jump to q, then q + v·h): loadings that come back to rest now
    // and then; states taken before and after the first renewal, each loaded into an
    // instance that has run in further.
    let v = values("DraftGear_Sh1TM_AsDelivered");
    let path: Vec<f64> = (0..900).map(|k| (-0.07 * ((k as f64) * 0.021).sin() - 0.01 * ((k as f64) * 0.31).sin()).min(0.0)).collect();
    let step = |c: &mut Coupling, q: f64| {
        c.jump(q);
        c.advance(q - 1e-4, 1e-3);
    };
    let mut a = Coupling::new(tabulated::params(&v).unwrap(), 0.0, 293.15);
    let mut b = Coupling::new(tabulated::params(&v).unwrap(), 0.0, 293.15);
    for &q in &path {
        step(&mut b, q);
    }
    assert!(b.sets[0].run_in > 0.0);
    for cut in [100, 400, 700] {
        for &q in &path[..cut] {
            step(&mut a, q);
        }
        let saved = a.save();
        b.load(&saved).unwrap();
        for (i, &q) in path[cut..].iter().enumerate() {
            step(&mut a, q);
            step(&mut b, q);
            assert_eq!(a.force(), b.force(), "cut {cut}, step {i}: run_in {} and {}", a.sets[0].run_in, b.sets[0].run_in);
        }
        assert_eq!(a.save(), b.save());
        a = Coupling::new(tabulated::params(&v).unwrap(), 0.0, 293.15);
    }
}
