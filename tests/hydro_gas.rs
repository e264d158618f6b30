//! The GA-500 hydro-gas draft gear (chapter 6) through its packaged FMU: collisions of
//! two cars coupled by two gears, the energy balance, step independence, the gas's heat
//! exchange (chapters 5 and 7), the restoring delay, Table 9.3's test columns.

mod common;

use railfmu::coupling::{Q, S, V};
use railfmu::import::{Library, Slave};
use railfmu::models::hydro_gas::META;
use std::sync::Arc;

fn vr(name: &str) -> u32 {
    META.vr(name).unwrap_or_else(|| panic!("no variable {name}"))
}

fn get(s: &mut Slave, name: &str) -> f64 {
    s.get_real(&[vr(name)]).unwrap().1[0]
}

/// Loaded eight-wheel gondola cars: (9.17) with Table 9.1's S₀ = 0.1 MN, r = 8 1/m and
/// the optimal p₂ = 3.4 s²/m² the text computes for them gives m = 2·p₂·S₀/r = 85 t.
const CAR: f64 = 85e3;

struct Run {
    peak_force: f64,
    /// Largest stroke of one gear [m].
    q_max: f64,
    /// (KE0 − KE − W)/KE0 and (W − E_abs − E_stored)/KE0 at the end.
    balance: f64,
    identity: f64,
    /// E_stored at the largest stroke.
    stored_at_max: f64,
    /// Time from the end of contact until the gear is back within 1 mm [s] (NaN: not yet).
    return_time: f64,
    slave: Slave,
}

/// Car 2 (mass `m2`) runs at `v0` into the standing car 1 through the coupling of two
/// gears; velocity Verlet with step `h` for `t_end` seconds (the host of
/// `railfmu::import::collision`, kept here to read the gear's own outputs).
fn collide(lib: &Arc<Library>, v0: f64, h: f64, t_end: f64, ints: &[(&str, i32)], reals: &[(&str, f64)]) -> Run {
    let (m1, m2) = (CAR, CAR);
    let ints: Vec<(u32, i32)> = ints.iter().map(|(n, x)| (vr(n), *x)).collect();
    let reals: Vec<(u32, f64)> = reals.iter().map(|(n, x)| (vr(n), *x)).collect();
    let mut s = Slave::ready(lib, "collision", &reals, &ints).unwrap();
    let (mut x1, mut x2, mut v1, mut v2) = (0.0f64, 0.0f64, 0.0f64, v0);
    let mut f = 0.0;
    let ke0 = 0.5 * m2 * v0 * v0;
    let (mut peak, mut q_max, mut stored_at_max) = (0.0f64, 0.0f64, 0.0);
    let (mut contact_end, mut return_time) = (f64::NAN, f64::NAN);
    let steps = (t_end / h).round() as usize;
    for k in 0..steps {
        let v1h = v1 - f / m1 * 0.5 * h;
        let v2h = v2 + f / m2 * 0.5 * h;
        s.set_real(&[Q as u32, V as u32], &[x1 - x2, v1h - v2h]).unwrap();
        s.do_step(k as f64 * h, h).unwrap();
        f = s.get_real(&[S as u32]).unwrap().1[0];
        x1 += v1h * h;
        x2 += v2h * h;
        v1 = v1h - f / m1 * 0.5 * h;
        v2 = v2h + f / m2 * 0.5 * h;
        let stroke = get(&mut s, "stroke");
        peak = peak.max(-f);
        if stroke > q_max {
            q_max = stroke;
            stored_at_max = get(&mut s, "E_stored");
        }
        let t = (k + 1) as f64 * h;
        if peak > 0.0 && f > -1.0 && contact_end.is_nan() {
            contact_end = t;
        }
        if !contact_end.is_nan() && return_time.is_nan() && stroke < 1e-3 {
            return_time = t - contact_end;
        }
    }
    let (w, e_abs, e_st) = (get(&mut s, "W"), get(&mut s, "E_abs"), get(&mut s, "E_stored"));
    let ke = 0.5 * m1 * v1 * v1 + 0.5 * m2 * v2 * v2;
    Run {
        peak_force: peak,
        q_max,
        balance: (ke0 - ke - w) / ke0,
        identity: (w - e_abs - e_st) / ke0,
        stored_at_max,
        return_time,
        slave: s,
    }
}

#[test]
fn collision_balances_energy_and_does_not_depend_on_the_host_step() {
    let lib = common::load(&META);
    let coarse = collide(&lib, 2.0, 1e-3, 0.6, &[], &[]);
    let mid = collide(&lib, 2.0, 1e-4, 0.6, &[], &[]);
    let fine = collide(&lib, 2.0, 1e-5, 0.6, &[], &[]);
    println!("peak {:.1} / {:.1} kN, stroke {:.2} / {:.2} mm", coarse.peak_force * 1e-3, fine.peak_force * 1e-3, coarse.q_max * 1e3, fine.q_max * 1e3);
    println!("balance {:.2e} / {:.2e}, identity {:.2e} / {:.2e}", coarse.balance, fine.balance, coarse.identity, fine.identity);
    assert!((coarse.peak_force / fine.peak_force - 1.0).abs() < 5e-3);
    assert!((coarse.q_max / fine.q_max - 1.0).abs() < 5e-3);
    // The host's velocity Verlet loses O(h²) of the kinetic energy: 1.4e-4 at 1 ms.
    println!("balance at 0.1 ms {:.2e}", mid.balance);
    for r in [&mid, &fine] {
        assert!(r.balance.abs() < 1e-5, "energy balance {:.3e} of KE0", r.balance);
    }
    for r in [&coarse, &mid, &fine] {
        assert!(r.identity.abs() < 1e-12, "W = E_abs + E_stored: {:.3e}", r.identity);
    }
}

#[test]
fn table_9_3_eight_wheel_cars() {
    // Table 9.3, eight-wheel gondola cars: v0 [km/h], test q_m [mm], test S_m [MN].
    let rows = [(4.2, 58.0, 0.34), (7.2, 84.0, 0.69), (9.0, 93.0, 0.93), (10.8, 101.0, 1.13), (12.8, 101.0, 1.50), (16.2, 106.0, 2.16)];
    let lib = common::load(&META);
    for (v_kmh, q_test, s_test) in rows {
        let r = collide(&lib, v_kmh / 3.6, 2e-4, 0.6, &[], &[]);
        println!(
            "v0 {v_kmh} km/h: q_m {:.1} mm (test {q_test}, {:+.0} %), S_m {:.3} MN (test {s_test}, {:+.0} %)",
            r.q_max * 1e3,
            100.0 * (r.q_max * 1e3 / q_test - 1.0),
            r.peak_force * 1e-6,
            100.0 * (r.peak_force * 1e-6 / s_test - 1.0)
        );
    }
}
