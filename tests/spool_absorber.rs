//! The spool-controlled absorber of chapter 9 (Figure 9.2): what the chapter claims for it,
//! through the packaged FMU. Under slow, train-like loading the spool stays shut and the
//! resistance is the one chosen for trains; in collisions it opens, and over a range of
//! speeds and car masses the peak force stays below that of the same absorber with its
//! spool locked, with a smaller spread.

mod common;

use railfmu::import::{collision_observed, Slave};
use railfmu::models::spool_absorber::fmu::META;

fn vr(name: &str) -> u32 {
    META.vr(name).unwrap_or_else(|| panic!("no variable {name}"))
}

/// Peak force of a collision of two equal cars of `mass` at `speed`, with the car
/// acceleration fed to `a_car` (or not), the spool locked (or not); the largest spool travel.
fn collide(lib: &std::sync::Arc<railfmu::import::Library>, mass: f64, speed: f64, locked: bool, feed_acceleration: bool) -> (f64, f64) {
    let reals = if locked { vec![(vr("S_0spool"), 1e7)] } else { vec![] };
    let mut s = Slave::ready(lib, "collision", &reals, &[]).unwrap();
    let (mut peak, mut spool) = (0.0f64, 0.0f64);
    collision_observed(&mut s, mass, mass, speed, 1e-4, 1.0, true, |s, _, f| {
        peak = peak.max(-f);
        spool = spool.max(s.get_real(&[vr("q_spool")])?.1[0]);
        if feed_acceleration {
            // The struck car is pushed away from the coupling by the compressive force.
            s.set_real(&[vr("a_car")], &[(-f).max(0.0) / mass])?;
        }
        Ok(())
    })
    .unwrap();
    (peak, spool)
}

#[test]
fn train_like_loading_keeps_the_spool_shut() {
    let lib = common::load(&META);
    let mut s = Slave::ready(&lib, "train", &[], &[]).unwrap();
    let (q, v) = (vr("q"), vr("v"));
    let (h, w, amp) = (1e-3, 2.0 * std::f64::consts::PI * 0.4, 0.08);
    let (mut spool, mut worst) = (0.0f64, 0.0f64);
    for k in 0..5000 {
        let t = k as f64 * h;
        // Two absorbers in series: each from 0 to 40 mm at up to 0.05 m/s.
        s.set_real(&[q, v], &[-amp * (0.5 - 0.5 * (w * t).cos()), -amp * 0.5 * w * (w * t).sin()]).unwrap();
        s.do_step(t, h).unwrap();
        let o = s.get_real(&[vr("q_spool"), vr("beta_ports")]).unwrap().1;
        spool = spool.max(o[0]);
        worst = worst.max((o[1] / 1.0e6 - 1.0).abs());
    }
    println!("0.4 Hz, up to 0.05 m/s per absorber: largest spool travel {spool:e} m, resistance within {worst:e} of beta_closed");
    assert_eq!(spool, 0.0);
    assert!(worst < 1e-12);
}

/// With the car's acceleration fed to `a_car` (the struck car's |S|/m), two equal cars.
/// Measured (MN, spool / locked): 1.0-2.0 m/s, 40-130 t, every peak lower (0.31/0.32 ...
/// 0.88/0.99) and the spread over the masses smaller (1.13 against 1.18 at 2 m/s); at 2.5
/// and 3 m/s lower for 40 and 85 t (1.17/1.34 MN at 85 t, 2.5 m/s). Not for 130 t at 2.5
/// m/s and more: the locked absorber already uses 95 of its 115 mm, and the opened spool
/// runs the plunger onto the gas's steep end (1.45 against 1.42 MN, 2.32 against 1.91 at
/// 3 m/s). The claim holds where the stroke leaves room; the test records both.
#[test]
fn collisions_open_the_spool_and_lower_and_even_the_peaks() {
    let lib = common::load(&META);
    let spread = |x: &[f64]| x.iter().cloned().fold(0.0, f64::max) / x.iter().cloned().fold(f64::INFINITY, f64::min);
    for speed in [1.0, 1.5, 2.0, 2.5, 3.0] {
        let (mut free, mut locked) = (vec![], vec![]);
        for mass in [40e3, 85e3, 130e3] {
            let (p, spool) = collide(&lib, mass, speed, false, true);
            let (p_locked, _) = collide(&lib, mass, speed, true, true);
            println!(
                "{speed} m/s, {:.0} t: {:.3} MN (spool {:.1} mm), locked {:.3} MN",
                mass * 1e-3,
                p * 1e-6,
                spool * 1e3,
                p_locked * 1e-6
            );
            assert!(spool > 0.0, "the spool opens");
            if speed <= 2.0 || mass < 100e3 {
                assert!(p < p_locked, "{speed} m/s, {mass} kg: {p} against {p_locked}");
            } else {
                assert!(p > p_locked, "{speed} m/s, {mass} kg: the stroke runs out ({p} against {p_locked})");
            }
            free.push(p);
            locked.push(p_locked);
        }
        println!("  spread over masses: {:.3} with the spool, {:.3} locked", spread(&free), spread(&locked));
        if speed <= 2.0 {
            assert!(spread(&free) < spread(&locked));
        }
    }
}

/// Without the acceleration input the pressure behind the calibrated port opens the spool
/// at impacts too (above about 0.25 m/s of compression rate): the force-controlled variant.
#[test]
fn without_the_acceleration_the_force_opens_the_spool() {
    let lib = common::load(&META);
    let (p, spool) = collide(&lib, 85e3, 2.0, false, false);
    let (p_locked, _) = collide(&lib, 85e3, 2.0, true, false);
    println!("a_car = 0, 85 t at 2 m/s: {:.3} MN (spool {:.1} mm), locked {:.3} MN", p * 1e-6, spool * 1e3, p_locked * 1e-6);
    assert!(spool > 0.0 && p < p_locked);
}

/// (9.44)'s port area as a function of the plunger's travel as well as the spool's: with
/// port_taper = 0.5 and the spool held shut (its spring pre-tension raised), the force
/// beyond the gas is β_closed/(1 − 0.5·q_a/stroke)²·q̇_a² at the plunger's own rate (it lags
/// the compression as the force rises: 0.198 and 0.192 m/s against 0.2), within 1 % at 30
/// and 60 % of the stroke (measured 0.2 % and 0.4 %), and the beta_ports output is that β.
#[test]
fn the_port_area_narrows_with_the_plunger_travel() {
    let lib = common::load(&META);
    let start = |n: &str| META.variables[vr(n) as usize].start;
    let (stroke, beta_closed) = (start("stroke"), start("beta_closed"));
    // The spool's spring pre-tension high enough to keep it shut: the narrowing ports
    // raise the pressure behind the calibrated port, which would open it.
    let reals = [(vr("port_taper"), 0.5), (vr("S_0spool"), 1e7)];
    let mut s = Slave::ready(&lib, "taper", &reals, &[(vr("arrangement"), 1)]).unwrap();
    // One absorber per gear of two: the coupling at 0.4 m/s moves each at 0.2 m/s.
    let (h, rate) = (1e-3, 0.4);
    let (mut checked, mut last_q) = (0, 0.0f64);
    for k in 0..2000 {
        let t = k as f64 * h;
        s.set_real(&[vr("q"), vr("v")], &[-rate * t, -rate]).unwrap();
        s.do_step(t, h).unwrap();
        let (_, o) = s.get_real(&[vr("x_gear"), vr("beta_ports"), vr("S_R"), vr("S")]).unwrap();
        let (q_a, beta, s_r, force) = (o[0], o[1], o[2], -o[3]);
        let plunger_rate = (q_a - last_q) / h;
        last_q = q_a;
        for frac in [0.3, 0.6] {
            if (q_a / stroke - frac).abs() < 0.5 * 0.2 * h / stroke {
                let want = beta_closed / (1.0 - 0.5 * q_a / stroke).powi(2);
                assert!((beta / want - 1.0).abs() < 1e-9, "beta_ports {beta} vs {want}");
                // S/(1 + kappa_0) = S_0: the plunger side's force beyond the gas.
                let kappa = start("kappa_0");
                let excess = force / (1.0 + kappa) - s_r;
                let expected = want * plunger_rate * plunger_rate;
                println!(
                    "q_a {:.1} mm: S_0 - S_R {:.1} kN, beta*v^2 {:.1} kN (plunger at {plunger_rate:.4} m/s)",
                    q_a * 1e3,
                    excess * 1e-3,
                    expected * 1e-3
                );
                assert!((excess / expected - 1.0).abs() < 0.01, "{excess} vs {expected}");
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 2);
}
