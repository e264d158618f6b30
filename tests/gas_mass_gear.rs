//! The draft gear with a variable gas quantity of chapter 8: the regulated characteristic
//! of Figure 8.2 (the gas force capped at S_GR by the maximum pressure valve, the nominal
//! pressure restored by the minimum pressure valve), critical flow at impacts, the safety
//! valve, the first law through random paths, and collisions through the packaged FMU.

mod common;

use railfmu::import::{collision_observed, Library, Slave};
use railfmu::models::gas_mass_gear::fmu::{params, META};
use railfmu::models::gas_mass_gear::Gear;
use std::sync::Arc;

fn vr(name: &str) -> usize {
    META.vr(name).unwrap_or_else(|| panic!("no variable {name}")) as usize
}

/// The FMU's defaults with `set` applied.
fn values(set: &[(&str, f64)]) -> Vec<f64> {
    let mut v: Vec<f64> = META.variables.iter().map(|x| x.start).collect();
    for (n, x) in set {
        v[vr(n)] = *x;
    }
    v
}

fn gear(set: &[(&str, f64)]) -> Gear {
    Gear::new(params(&values(set)).unwrap()).unwrap()
}

/// Drives one gear along compression `u(t)` with sub-steps `dt` up to `t_end`, calling
/// `each` after every sub-step.
fn drive(g: &mut Gear, u: impl Fn(f64) -> f64, dt: f64, t_end: f64, mut each: impl FnMut(f64, &Gear)) {
    let n = (t_end / dt).round() as usize;
    for i in 1..=n {
        let t = i as f64 * dt;
        g.move_to(u(t), dt);
        assert!(g.failure.is_none(), "{:?}", g.failure);
        each(t, g);
    }
}

/// A slow stroke to 115 mm and back at 5 mm/s, isothermal (line 1 of Figure 8.2).
fn slow_cycle(set: &[(&str, f64)]) -> (Gear, f64, f64, f64) {
    let mut all = vec![("thermal", 1.0)];
    all.extend_from_slice(set);
    let mut g = gear(&all);
    let moles0 = g.gas[0].moles + g.gas[1].moles;
    let (depth, rate) = (0.115, 5e-3);
    let t_turn = depth / rate;
    let (mut p_top, mut drift) = (0.0f64, 0.0f64);
    drive(
        &mut g,
        |t| if t < t_turn { rate * t } else { (depth - rate * (t - t_turn)).max(0.0) },
        1e-3,
        2.0 * t_turn + 5.0,
        |_, g| {
            p_top = p_top.max(g.gas[0].pressure);
            drift = drift.max(((g.gas[0].moles + g.gas[1].moles) / moles0 - 1.0).abs());
        },
    );
    (g, p_top, drift, moles0)
}

/// Figure 8.2, line 1: "As soon as the pressure in working chamber 13 exceeds the value
/// set by the maximum pressure valve ... gas partially goes from chamber 13 into chamber
/// 14. This process is accompanied by limitation of the maximum force" (line 1849), and
/// on the way back "the minimum pressure valve opens ... maintaining the nominal pressure
/// level" (line 1850). Measured: p₁ peaks at 8.03 MPa with the valve (setting 8 MPa, band
/// 5 %) and at 21.2 MPa without; back at rest p₁ is 2.500 MPa with the minimum pressure
/// valve and 0.99 MPa without.
#[test]
fn slow_stroke_is_capped_at_s_gr_and_returns_to_the_nominal_pressure() {
    let p_max = values(&[])[vr("p_max")];
    let p_min = values(&[])[vr("p_min")];
    let band = values(&[])[vr("valve_band")];
    let (g, p_top, drift, _) = slow_cycle(&[]);
    let (_, p_free, _, _) = slow_cycle(&[("area_max", 0.0)]);
    let (g_unfed, _, _, _) = slow_cycle(&[("area_min", 0.0)]);
    println!(
        "p1 peak {:.3} MPa (valve at {:.1}), {:.2} MPa without; at rest p1 {:.3} MPa, {:.3} MPa without the minimum pressure valve",
        p_top * 1e-6,
        p_max * 1e-6,
        p_free * 1e-6,
        g.gas[0].pressure * 1e-6,
        g_unfed.gas[0].pressure * 1e-6
    );
    assert!(drift < 1e-12, "gas lost or made: {drift}");
    assert!(p_top > p_max && p_top < p_max * (1.0 + band), "the gas force is capped: {p_top}");
    assert!(p_free > 2.5 * p_max, "without the valve the gas pressure rises on: {p_free}");
    assert!(g.x == 0.0 && g.s == 0.0, "back at rest");
    assert!(g.gas[0].pressure > p_min * (1.0 - band) && g.gas[0].pressure <= p_min * (1.0 + 1e-9), "refilled: {}", g.gas[0].pressure);
    assert!(g_unfed.gas[0].pressure < 0.5 * p_min, "without the valve the chamber stays short of gas");
}

/// Chapter 8: "at dynamic loading, the liquid resistance force ... is added to the gas
/// resistance force" and the valve, passing gas at the critical rate, cannot hold the
/// pressure at its setting: the gas force follows the adiabatic line 3 above S_GR.
#[test]
fn impact_overruns_s_gr_with_choked_flow() {
    let mut g = gear(&[]);
    let (mut p_top, mut choked, mut moved) = (0.0f64, false, 0.0f64);
    // One gear at 1 m/s (two gears of a 2 m/s collision) to 100 mm.
    drive(
        &mut g,
        |t| (1.0 * t).min(0.1),
        1e-5,
        0.15,
        |_, g| {
            p_top = p_top.max(g.gas[0].pressure);
            choked |= g.choked;
            moved += g.flow.max(0.0) * 1e-5;
        },
    );
    let m = g.gas[0].moles + moved;
    println!("p1 peak {:.2} MPa, {:.0} % of the gas moved to the receiver, choked: {choked}", p_top * 1e-6, 100.0 * moved / m);
    assert!(p_top > 1.5 * values(&[])[vr("p_max")], "{p_top}");
    assert!(choked && moved > 0.2 * m);
}

/// The safety valve 4: "if the force compressing the gear exceeds the permissible level,
/// safety valve 4 is opened to reduce the hydraulic resistance ... and maintain the force
/// at the constant level". One gear at 2.5 m/s: the oil's share of the force.
#[test]
fn safety_valve_caps_the_oil_force() {
    let oil_force = |set: &[(&str, f64)]| {
        let mut g = gear(set);
        let mut top = 0.0f64;
        drive(
            &mut g,
            |t| 2.5 * t,
            1e-5,
            0.02,
            |_, g| {
                let (k0, k) = (g.p.kappa_0, g.p.kappa);
                top = top.max(g.s / (1.0 + k0) - g.gas_force() * (1.0 + k));
            },
        );
        top
    };
    let (with, without) = (oil_force(&[]), oil_force(&[("S_safety", 1e8)]));
    let s_g = values(&[])[vr("S_safety")];
    println!(
        "oil force at 2.5 m/s: {:.3} MN with the safety valve (S_g {:.2} MN), {:.3} MN without",
        with * 1e-6,
        s_g * 1e-6,
        without * 1e-6
    );
    assert!(with < 1.15 * s_g && with > s_g, "{with}");
    assert!(without > 1.5 * with, "{without}");
}

/// The first law through random paths: the work done on the gear is the change of the
/// internal energy of the gases, the housing and the liquid plus the heat given to the
/// car. Exact in the limit of small steps for the laws whose C_v does not depend on the
/// volume (ideal, (7.2)): measured 1-3e-6 of the work turned over. For the z-laws the
/// isentrope with the ideal C_v is consistent with their energy only to the measured
/// 6.3e-3 ((8.40)) and 2.6e-2 (Table 5.1, whose (∂z/∂T) is piecewise constant).
#[test]
fn first_law_through_random_paths() {
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for (code, tol) in [(0.0, 1e-5), (3.0, 1e-5), (4.0, 1e-5), (2.0, 0.01), (1.0, 0.04)] {
        let mut worst = 0.0f64;
        for _ in 0..3 {
            let mut g = gear(&[("gas_law", code), ("alpha_gas_1", 50.0), ("alpha_gas_2", 50.0), ("C_housing", 2e3)]);
            let u0 = g.internal_energy().unwrap();
            // Piecewise-linear targets: strokes up to 115 mm at rates up to 1 m/s, holds.
            let mut u = 0.0;
            let mut turnover = 0.0;
            for _ in 0..8 {
                let target = 0.115 * next();
                let rate = 0.02 + next();
                let dur = (target - u).abs() / rate + 0.5 * next();
                let u_from = u;
                let dt = 2e-5;
                let steps = (dur / dt).ceil() as usize;
                for i in 1..=steps {
                    let tau = i as f64 * dt;
                    let uu = if (target - u_from).abs() > rate * tau { u_from + (target - u_from).signum() * rate * tau } else { target };
                    let w0 = g.work;
                    g.move_to(uu, dt);
                    assert!(g.failure.is_none(), "{:?}", g.failure);
                    turnover += (g.work - w0).abs();
                }
                u = target;
            }
            let balance = g.work - (g.internal_energy().unwrap() - u0) - g.housing.heat_lost;
            worst = worst.max((balance / turnover).abs());
        }
        println!("gas_law {code}: first-law residual {worst:.2e} of the work turned over");
        assert!(worst < tol, "gas_law {code}: {worst}");
    }
}

/// Held compressed, the gases come to the wall's temperature and the wall to the car's:
/// the isothermal state of line 1 (chapter 7's claim for this gear too).
#[test]
fn held_compression_tends_to_the_ambient_temperature() {
    let mut g = gear(&[("alpha_gas_1", 20.0), ("alpha_gas_2", 20.0), ("C_housing", 5e3), ("alpha", 50.0)]);
    let t_amb = values(&[])[vr("T_ambient")];
    let mut t_hot = 0.0f64;
    drive(&mut g, |t| (1.0 * t).min(0.09), 1e-4, 0.1, |_, g| t_hot = t_hot.max(g.gas[0].temperature));
    drive(&mut g, |_| 0.09, 1e-2, 2000.0, |_, _| {});
    let [g1, g2] = g.gas;
    println!(
        "T1 peak {:.1} K; after 2000 s: T1 {:.3} K, T2 {:.3} K, housing {:.3} K",
        t_hot, g1.temperature, g2.temperature, g.housing.temperature
    );
    assert!(t_hot > t_amb + 50.0);
    for t in [g1.temperature, g2.temperature, g.housing.temperature] {
        assert!((t - t_amb).abs() < 0.05, "{t}");
    }
}

struct Run {
    peak: f64,
    stroke: f64,
    balance: f64,
    identity: f64,
}

fn collide(lib: &Arc<Library>, speed: f64, h: f64) -> Run {
    let mut s = Slave::ready(lib, "collision", &[], &[]).unwrap();
    let stroke_vr = [vr("x_gear") as u32];
    let (mut peak, mut stroke) = (0.0f64, 0.0f64);
    let c = collision_observed(&mut s, 85e3, 85e3, speed, h, 0.6, false, |s, _, f| {
        peak = peak.max(-f);
        stroke = stroke.max(s.get_real(&stroke_vr)?.1[0]);
        Ok(())
    })
    .unwrap();
    let w = s.get_real(&[railfmu::coupling::W as u32]).unwrap().1[0];
    let ke0 = c.kinetic_before;
    Run { peak, stroke, balance: (ke0 - c.kinetic_after - w) / ke0, identity: (w - c.absorbed - c.stored) / ke0 }
}

/// Two loaded 85 t cars at 2 m/s through two gears: peak force and stroke at host steps
/// of 1 ms and 10 µs within 0.5 % (measured 1177.8 / 1178.0 kN, 70.46 mm both), the energy
/// balance within 1e-5 of the kinetic energy (1.3e-6 at 0.1 ms; the host's velocity
/// Verlet loses 1.9e-4 at 1 ms).
#[test]
fn collision_balances_energy_and_does_not_depend_on_the_host_step() {
    let lib = common::load(&META);
    let coarse = collide(&lib, 2.0, 1e-3);
    let fine = collide(&lib, 2.0, 1e-5);
    let mid = collide(&lib, 2.0, 1e-4);
    println!(
        "peak {:.1} / {:.1} kN, stroke {:.2} / {:.2} mm, balance {:.2e} / {:.2e} / {:.2e}",
        coarse.peak * 1e-3,
        fine.peak * 1e-3,
        coarse.stroke * 1e3,
        fine.stroke * 1e3,
        coarse.balance,
        mid.balance,
        fine.balance
    );
    assert!((coarse.peak / fine.peak - 1.0).abs() < 5e-3);
    assert!((coarse.stroke / fine.stroke - 1.0).abs() < 5e-3);
    for r in [&mid, &fine] {
        assert!(r.balance.abs() < 1e-5, "energy balance {:.3e}", r.balance);
    }
    for r in [&coarse, &mid, &fine] {
        assert!(r.identity.abs() < 1e-12);
    }
}
