//! The certification bench (monograph 10.1) on the packaged FMUs.

mod common;

use railfmu::certify::{self, Device};

fn device(id: &str) -> Device {
    let scratch = std::env::temp_dir().join(format!("railfmu-certify-{}", std::process::id()));
    Device::open(&common::fmu_path(id), &scratch).expect("the packaged FMU opens")
}

#[test]
fn static_test_of_a_linear_friction_gear_gives_the_closed_form_figures() {
    let mut d = device("FrictionDraftGear");
    // A known gear: S0 = 150 kN, k = 25 MN/m, eta = 0.7, 80 mm; a rigid stuck branch.
    for (n, v) in [("S_0l", 150e3), ("k_gear", 25e6), ("eta", 0.7), ("stroke", 0.08), ("k_b", 1e12)] {
        d.set(n, v).unwrap();
    }
    let p = certify::static_test::StaticTest { hold_time: 60.0, ..Default::default() };
    let r = certify::static_test::run(&mut d, &p, &()).unwrap();
    let (s0, k, eta, st) = (150e3, 25e6, 0.7, 0.08);
    let w_a = (s0 + 0.5 * k * st) * st;
    for (key, expected) in [("P0", s0), ("P_st_max", s0 + k * st), ("W_st", w_a), ("W_B", (1.0 - eta) * w_a), ("eta", eta)] {
        let got = r.get(key).unwrap();
        println!("{key}: {got:.6e} vs {expected:.6e} ({:+.3e})", got / expected - 1.0);
        assert!((got / expected - 1.0).abs() < 5e-3, "{key}: {got} vs {expected}");
    }
    // A friction gear does not creep under the held force.
    assert!(r.get("stroke_change").unwrap().abs() < 1e-6);
}

#[test]
fn drop_hammer_energy_bookkeeping_closes() {
    let mut d = device("DraftGear_Sh2V_AsDelivered");
    let p = certify::drop_hammer::DropHammer { max_cycles: 3, ..Default::default() };
    let r = certify::drop_hammer::run(&mut d, &p, &()).unwrap();
    for k in ["H_close", "E0", "P_close", "balance_close", "balance_worst", "cycles", "run_in_after", "E_cycle", "drops", "duration", "pauses"] {
        println!("{k}: {:.6e}", r.get(k).unwrap());
    }
    // E = (H + St)·G against the FMU's absorbed and stored energies.
    assert!(r.get("balance_worst").unwrap() < 5e-3);
    // As delivered, the preset's 25 kJ: the closing drop lies within one 0.02 m step above it.
    let e0 = r.get("E0").unwrap();
    assert!(e0 >= 25e3 * 0.995 && e0 <= 25e3 + 0.02 * 126.2e3 * 1.01, "E0 = {e0}");
    assert_eq!(r.get("run_in_after"), Some(3.0), "a gear without wear is run in after three cycles");
}

