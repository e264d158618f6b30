//! The Maxwell element's physics (its conformance is the generic suite's): relaxation
//! with τ = c/k, creep towards c·v, the dissipated energy, all in closed form.

mod common;

use railfmu::coupling::{E_ABS, E_STORED, Q, S, V, W};
use railfmu::import::Slave;
use railfmu::models::maxwell::META;

const K: f64 = 1.0e7;
const C: f64 = 1.0e5;
const TAU: f64 = C / K;

fn get(s: &mut Slave, vr: usize) -> f64 {
    s.get_real(&[vr as u32]).unwrap().1[0]
}

#[test]
fn a_held_displacement_relaxes_with_tau_and_all_its_energy_is_dissipated() {
    let lib = common::load(&META);
    // Start displaced by 10 mm: the spring holds S0 = k*q0.
    let mut s = Slave::ready(&lib, "relax", &[(Q as u32, 0.01)], &[]).unwrap();
    let s0 = get(&mut s, S);
    assert_eq!(s0, K * 0.01);
    let mut t = 0.0;
    for _ in 0..30 {
        s.set_real(&[Q as u32, V as u32], &[0.01, 0.0]).unwrap();
        s.do_step(t, TAU / 10.0).unwrap();
        t += TAU / 10.0;
        let exact = s0 * (-t / TAU).exp();
        assert!((get(&mut s, S) - exact).abs() <= 1e-9 * s0, "t = {t}: {} against {exact}", get(&mut s, S));
    }
    // The stored energy went into heat: E_abs = (S0² - S²)/2k.
    let (e_abs, st) = (get(&mut s, E_ABS), get(&mut s, E_STORED));
    let sn = get(&mut s, S);
    assert!((e_abs - (s0 * s0 - sn * sn) / (2.0 * K)).abs() <= 1e-9 * e_abs);
    assert!((get(&mut s, W) - e_abs - st).abs() <= 1e-9 * get(&mut s, W));
}

#[test]
fn a_steady_motion_creeps_at_c_v_and_one_long_step_equals_many_short_ones() {
    let lib = common::load(&META);
    let v = -0.1;
    let run = |n: usize| {
        let mut s = Slave::ready(&lib, &format!("creep-{n}"), &[], &[]).unwrap();
        let h = 0.05 / n as f64;
        for k in 0..n {
            s.set_real(&[Q as u32, V as u32], &[v * k as f64 * h, v]).unwrap();
            s.do_step(k as f64 * h, h).unwrap();
        }
        (get(&mut s, S), get(&mut s, E_ABS))
    };
    let (one, many) = (run(1), run(1000));
    let exact = C * v * (1.0 - (-0.05 / TAU).exp());
    assert!((one.0 - exact).abs() <= 1e-12 * exact.abs(), "{} against {exact}", one.0);
    assert!((many.0 - one.0).abs() <= 1e-9 * exact.abs() && (many.1 - one.1).abs() <= 1e-9 * one.1);
    // Dissipation ∫S²/c dt with S = cv(1 - e^(-t/τ)): cv²·[t - 2τ(1 - e) + τ/2(1 - e²)].
    let e = (-0.05 / TAU).exp();
    let heat = C * v * v * (0.05 - 2.0 * TAU * (1.0 - e) + TAU / 2.0 * (1.0 - e * e));
    assert!((one.1 - heat).abs() <= 1e-9 * heat, "{} against {heat}", one.1);
}
