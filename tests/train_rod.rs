//! Chapter 9's train as an equivalent rod, (9.25)-(9.43): the width of the compression
//! wave's front at a train start with hydro-gas gears, (9.42)-(9.43), against N-car trains
//! simulated through the packaged approximated-gear FMU (`railfmu::certify::train`), and
//! the chapter's claims on the largest coupling forces.

mod common;

use railfmu::certify::train::{front_speed, front_width, run, RodStart};
use railfmu::models::approx_hydro_gas::fmu::{METAS, PRESETS};
use railfmu::models::approx_hydro_gas::{front_width_cars, p2_for_front_width, wave_speed_cars, Approx};

const CAR: f64 = 85e3;

/// One train start: the measured front width and the largest coupling force's excess over
/// F₁ in units of F₀.
fn start(cars: usize, p2: f64, n: f64, rise: f64) -> (f64, f64) {
    let meta = &METAS[2];
    let mut d = common::device(meta.model_identifier);
    d.set("n", n).unwrap();
    d.set("p_2", p2).unwrap();
    let (f1, f0) = (0.15e6, 0.3e6);
    // The wave runs at about 5.6 cars/s ((9.33) with these forces): stop at 3/4 of the train.
    let p = RodStart { cars, car_mass: CAR, f1, f0, rise, step: 1e-3, duration: rise + 0.75 * cars as f64 / 5.6, every: 10 };
    let r = run(&d, &p).unwrap();
    let peak = r.peak.iter().cloned().fold(0.0, f64::max);
    (front_width(&r).expect("the front passes the middle").0, (peak - f1) / f0)
}

/// Trains of 20, 40 and 80 loaded 85 t cars with the GA-500's S₀ and r (n = 1.01: the
/// derivation's n = 1), p₂ from (9.43) for fronts 2, 3, 4 and 8 cars wide; F₁ = 0.15 MN,
/// F₀ = 0.3 MN rising over 0.2 s. Measured (the README's table):
///
/// | n_f (9.42) | 20 cars | 40 cars | 80 cars | (S_max − F₁)/F₀ |
/// |---|---|---|---|---|
/// | 2 | 3.34 | 3.34 | 3.35 | 1.25 |
/// | 3 | 3.69 | 3.70 | 3.70 | 1.11 |
/// | 4 | 4.38 | 4.40 | 4.36 | 1.08 |
/// | 8 | 8.18 | 8.32 | 8.37 | 1.04 |
///
/// The width depends neither on the train's length nor on the rise time (0.05 and 1 s
/// give the same to 2 %), as line 2486 says, and tends to (9.42) as the front spans more
/// cars: the formula is the continuum limit; a chain of cars adds about 1.3 cars at
/// n_f = 2. The largest force exceeds F₁ + F₀ by 25 % of F₀
/// at n_f = 2 and by 8 % at n_f = 4 ("at n_f = 3...4 and more S_m ≈ F₀", line 2489);
/// without hydraulic resistance (p₂ = 0) the chain rings far above it (5.4·F₀).
#[test]
fn front_width_against_trains_of_three_lengths() {
    let a = Approx { s0: PRESETS[2].s0, r: PRESETS[2].r, n: 1.01, p2: 0.0, xi: 3.0 };
    let mut last_error = f64::INFINITY;
    let mut last_excess = f64::INFINITY;
    for n_f in [2.0, 3.0, 4.0, 8.0] {
        let p2 = p2_for_front_width(&a, CAR, n_f);
        assert!((front_width_cars(&Approx { p2, ..a }, CAR) / n_f - 1.0).abs() < 1e-12);
        let runs: Vec<(f64, f64)> = [20, 40, 80].iter().map(|&cars| start(cars, p2, a.n, 0.2)).collect();
        let widths: Vec<f64> = runs.iter().map(|r| r.0).collect();
        let excess = runs.iter().map(|r| r.1).fold(0.0, f64::max);
        println!("n_f {n_f} (p_2 {p2:.2} s2/m2): measured {widths:.2?}, (S_max - F1)/F0 = {excess:.3}");
        let (lo, hi) = (widths.iter().cloned().fold(f64::INFINITY, f64::min), widths.iter().cloned().fold(0.0, f64::max));
        assert!(hi / lo < 1.03, "the width does not depend on the train's length: {widths:?}");
        let error = widths[2] / n_f - 1.0;
        assert!(error > 0.0 && error < last_error, "n_f {n_f}: {error}");
        assert!(excess < last_excess && excess > 1.0, "n_f {n_f}: {excess}");
        if n_f >= 3.0 {
            assert!(excess < 1.12, "n_f {n_f}: {excess}");
        }
        (last_error, last_excess) = (error, excess);
    }
    assert!(last_error < 0.05, "at n_f = 8 within 5 % of (9.42): {last_error}");
    let (_, elastic) = start(40, 0.0, a.n, 0.2);
    println!("p_2 = 0: (S_max - F1)/F0 = {elastic:.3}");
    assert!(elastic > 3.0, "{elastic}");
    // Nor on how fast the force rises (line 2486).
    let p2 = p2_for_front_width(&a, CAR, 3.0);
    let (fast, slow) = (start(40, p2, a.n, 0.05).0, start(40, p2, a.n, 1.0).0);
    println!("n_f 3, rise 0.05 s / 1 s: {fast:.2} / {slow:.2}");
    assert!((fast / slow - 1.0).abs() < 0.02);
}

/// (9.33): the front runs at D/l = √((S₂ − S₁)/(m·(c₂ − c₁))) cars per second: the 50 %
/// level of the compression along 80 cars (n_f = 3), timed between 70 % and 30 % of the
/// train. Measured 5.647 cars/s against 5.640 by (9.33).
#[test]
fn front_speed_9_33() {
    let meta = &METAS[2];
    let a = Approx { s0: PRESETS[2].s0, r: PRESETS[2].r, n: 1.01, p2: 0.0, xi: 3.0 };
    let mut d = common::device(meta.model_identifier);
    d.set("n", a.n).unwrap();
    d.set("p_2", p2_for_front_width(&a, CAR, 3.0)).unwrap();
    let (f1, f0, cars) = (0.15e6, 0.3e6, 80);
    let r = run(&d, &RodStart { cars, car_mass: CAR, f1, f0, rise: 0.2, step: 1e-3, duration: 12.0, every: 10 }).unwrap();
    let measured = front_speed(&r).expect("the front passes 70 % and 30 % of the train");
    let want = wave_speed_cars(f1, f1 + f0, r.c1, r.c2, CAR);
    println!("front speed {measured:.3} cars/s, (9.33) {want:.3}");
    assert!((measured / want - 1.0).abs() < 0.02, "{measured} against {want}");
}
