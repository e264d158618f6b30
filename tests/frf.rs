//! Frequency characteristics and damping identification (monograph 10.3) on a linear
//! one-degree-of-freedom system: a mass on the packaged SpringDamper, dropped from
//! wedges, against its exact natural frequency and damping coefficient.

mod common;

use std::f64::consts::PI;

use railfmu::certify::wedge_drop::{self, Analysis, Signal, WedgeDrop};

/// The 0.7-level width estimate π·(f_a − f_b) of the exact characteristic
/// 1/(ω₀² − ω² + 2ihω): what the bandwidth formula gives without any numerics.
fn exact_bandwidth(f0: f64, h: f64) -> f64 {
    let g = h / PI;
    let d = |f: f64| (f0 * f0 - f * f).powi(2) + g * g * f * f;
    // The peak of A: the minimum of d, at f² = f0² − g²/2.
    let fr = (f0 * f0 - 0.5 * g * g).max(0.0).sqrt();
    let target = d(fr) / (0.7 * 0.7);
    let solve = |mut lo: f64, mut hi: f64| {
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if (d(mid) - target) * (d(lo) - target) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    };
    PI * (solve(fr, 10.0 * f0) - solve(1e-9, fr))
}

#[test]
fn identifies_frequency_and_damping_of_one_degree_of_freedom() {
    let m = 21e3;
    let f0 = 2.0;
    let k = m * (2.0 * PI * f0).powi(2);
    println!("zeta    f_a/f0-1   f_im/f0-1   k_a/h-1    k_im/h-1   h07/h-1   h07/exact-1");
    for zeta in [0.02, 0.05, 0.1, 0.2, 0.3] {
        let h = zeta * 2.0 * PI * f0;
        let mut d = common::device("SpringDamper");
        d.set("k", k).unwrap();
        d.set("c", 2.0 * m * h).unwrap();
        // The whole record (it dies out to 1e-5 and below within 40 s for ζ ≥ 0.02).
        let p = WedgeDrop {
            mass: m,
            duration: 60.0,
            step: 1e-4,
            signal: Signal::Displacement,
            analysis: Analysis { cut: 0.0, ..Default::default() },
            ..Default::default()
        };
        let r = wedge_drop::run(&mut d, &p, &()).unwrap();
        let get = |key: &str| r.get(key).unwrap();
        let e = [get("f_a") / f0 - 1.0, get("f_im") / f0 - 1.0, get("k_a") / h - 1.0, get("k_im") / h - 1.0];
        let h07 = get("h");
        let h07_exact = exact_bandwidth(f0, h);
        println!(
            "{zeta:<6} {:+.2e}  {:+.2e}  {:+.2e}  {:+.2e}  {:+.3}    {:+.2e}",
            e[0],
            e[1],
            e[2],
            e[3],
            h07 / h - 1.0,
            h07 / h07_exact - 1.0
        );
        // The three-point formulas are exact for one degree of freedom: what is left is
        // the master's (the damper's force lags its rate by half a step: at 1 ms the
        // errors are 6.4e-3·ζ, at 0.1 ms ten times less) and the transform's.
        for (i, err) in e.iter().enumerate() {
            assert!(err.abs() < 2.5e-3 * zeta, "zeta {zeta}: identification {i} off by {err:e}");
        }
        // The 0.7-level estimate is what the exact characteristic gives (bin
        // interpolation), and that is h only for light damping.
        assert!((h07 / h07_exact - 1.0).abs() < 0.02, "zeta {zeta}: h {h07} against {h07_exact}");
        // Static compression M·g/k.
        assert!((get("z_static") / (m * railfmu::models::units::GRAVITY / k) - 1.0).abs() < 1e-6);
    }
}

#[test]
fn the_five_percent_cut_costs_accuracy_at_light_damping() {
    // The monograph's record end (5 % of the maximum) truncates a lightly damped
    // transient: the identification then carries the truncation's leakage.
    let (m, f0, zeta) = (21e3, 2.0, 0.05);
    let k = m * (2.0 * PI * f0).powi(2);
    let h = zeta * 2.0 * PI * f0;
    let mut err = vec![];
    for cut in [0.0, 0.05] {
        let mut d = common::device("SpringDamper");
        d.set("k", k).unwrap();
        d.set("c", 2.0 * m * h).unwrap();
        let p = WedgeDrop { mass: m, signal: Signal::Displacement, analysis: Analysis { cut, ..Default::default() }, ..Default::default() };
        let r = wedge_drop::run(&mut d, &p, &()).unwrap();
        err.push(r.get("k_a").unwrap() / h - 1.0);
    }
    println!("k_a error: whole record {:+.2e}, cut at 5 % {:+.2e}", err[0], err[1]);
    assert!(err[1].abs() > 10.0 * err[0].abs());
}

#[test]
fn bad_settings_are_refused_by_name() {
    let mut d = common::device("SpringDamper");
    for (p, name) in [
        (WedgeDrop { mass: -1.0, ..Default::default() }, "mass"),
        (WedgeDrop { drop: 0.0, ..Default::default() }, "drop"),
        (WedgeDrop { sample_rate: 300.0, ..Default::default() }, "sample-rate"),
        (WedgeDrop { analysis: Analysis { cut: 1.5, ..Default::default() }, ..Default::default() }, "cut"),
    ] {
        let e = wedge_drop::run(&mut d, &p, &()).expect_err("refused");
        assert!(e.starts_with(name), "{e}");
    }
}

#[test]
fn the_force_signal_carries_the_dampers_zero() {
    // R_D = k·x + c·ẋ of one degree of freedom: its characteristic is (k + iωc)·Z, not
    // ∝ Z, so the three-point formulas are biased by the damping; measured here.
    let (m, f0) = (21e3, 2.0);
    let k = m * (2.0 * PI * f0).powi(2);
    println!("zeta    f_a/f0-1   f_im/f0-1   k_a/h-1    k_im/h-1");
    let mut k_im_errors = vec![];
    for zeta in [0.02, 0.1, 0.3] {
        let h = zeta * 2.0 * PI * f0;
        let mut d = common::device("SpringDamper");
        d.set("k", k).unwrap();
        d.set("c", 2.0 * m * h).unwrap();
        let p = WedgeDrop { mass: m, duration: 60.0, step: 1e-4, signal: Signal::Force, ..Default::default() };
        let r = wedge_drop::run(&mut d, &p, &()).unwrap();
        let e = [
            r.get("f_a").unwrap() / f0 - 1.0,
            r.get("f_im").unwrap() / f0 - 1.0,
            r.get("k_a").unwrap() / h - 1.0,
            r.get("k_im").unwrap() / h - 1.0,
        ];
        println!("{zeta:<6} {:+.2e}  {:+.2e}  {:+.2e}  {:+.2e}", e[0], e[1], e[2], e[3]);
        // The amplitude characteristic hardly feels the zero (|k + iωc|² varies slowly
        // across the peak): within 2.5 % up to ζ = 0.3. The imaginary one does.
        assert!(e[0].abs() < 0.025 && e[2].abs() < 0.025, "zeta {zeta}: AFC {e:?}");
        assert!(e[1].abs() < 0.05, "zeta {zeta}: f_im {e:?}");
        k_im_errors.push(e[3].abs());
    }
    // k_im's bias grows with the damping (0.3 % at ζ = 0.02, 20 % at 0.3).
    assert!(k_im_errors.windows(2).all(|w| w[1] > w[0]) && k_im_errors[0] < 5e-3 && k_im_errors[2] < 0.25, "{k_im_errors:?}");
}
