//! The GA-500 hydro-gas draft gear (chapter 6) through its packaged FMU: collisions of
//! two cars coupled by two gears, the energy balance, step independence, the gas's heat
//! exchange (chapters 5 and 7), the restoring delay, Table 9.3's test columns.

mod common;

use railfmu::coupling::{Q, V};
use railfmu::import::{collision_observed, Library, Slave};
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
    /// Time from the largest stroke until the gear is back within 1 mm [s] (NaN: not
    /// within the run), and the stroke left when the cars part (force back to 0).
    return_time: f64,
    stroke_at_parting: f64,
}

/// Car 2 runs at `v0` into the standing car 1 through the coupling of two gears: the
/// project's collision host (`railfmu::import::collision_observed`, velocity Verlet at
/// step `h`), run on for `t_end` seconds after the cars part, reading the gear's stroke.
fn collide(lib: &Arc<Library>, v0: f64, h: f64, t_end: f64, ints: &[(&str, i32)], reals: &[(&str, f64)]) -> Run {
    let ints: Vec<(u32, i32)> = ints.iter().map(|(n, x)| (vr(n), *x)).collect();
    let reals: Vec<(u32, f64)> = reals.iter().map(|(n, x)| (vr(n), *x)).collect();
    let mut s = Slave::ready(lib, "collision", &reals, &ints).unwrap();
    let (mut peak, mut q_max, mut stored_at_max) = (0.0f64, 0.0f64, 0.0);
    let (mut contact_end, mut return_time, mut t_max, mut stroke_at_parting) = (f64::NAN, f64::NAN, 0.0, f64::NAN);
    let observe = |s: &mut Slave, t: f64, f: f64| {
        let stroke = get(s, "x_gear");
        peak = peak.max(-f);
        if stroke > q_max {
            q_max = stroke;
            t_max = t;
            stored_at_max = get(s, "E_stored");
        }
        if peak > 0.0 && f > -1.0 && contact_end.is_nan() {
            contact_end = t;
            stroke_at_parting = stroke;
        }
        if q_max > 2e-3 && return_time.is_nan() && stroke < 1e-3 {
            return_time = t - t_max;
        }
        Ok(())
    };
    let c = collision_observed(&mut s, CAR, CAR, v0, h, t_end, false, observe).unwrap();
    let w = get(&mut s, "W");
    let ke0 = c.kinetic_before;
    Run {
        peak_force: peak,
        q_max,
        balance: (ke0 - c.kinetic_after - w) / ke0,
        identity: (w - c.absorbed - c.stored) / ke0,
        stored_at_max,
        return_time,
        stroke_at_parting,
    }
}

#[test]
fn collision_balances_energy_and_does_not_depend_on_the_host_step() {
    let lib = common::load(&META);
    let coarse = collide(&lib, 2.0, 1e-3, 0.6, &[], &[]);
    let mid = collide(&lib, 2.0, 1e-4, 0.6, &[], &[]);
    let fine = collide(&lib, 2.0, 1e-5, 0.6, &[], &[]);
    println!(
        "peak {:.1} / {:.1} kN, stroke {:.2} / {:.2} mm",
        coarse.peak_force * 1e-3,
        fine.peak_force * 1e-3,
        coarse.q_max * 1e3,
        fine.q_max * 1e3
    );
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

/// Table 9.3's test columns against the model with its default (chapter 6) parameters,
/// next to the monograph's own estimates (its "Estimated" columns, from (9.10)-(9.16)).
/// Measured: q_m −7...+9 %, S_m −18...+1 % (the estimates: q_m −8...0 %, S_m −18...+14 %).
/// Asserted at the measured distance ±2 points, so that a change of the model shows.
#[test]
fn table_9_3_eight_wheel_cars() {
    // v0 [km/h], test q_m [mm], test S_m [MN], measured distances [%] of q_m and S_m.
    let rows = [
        (4.2, 58.0, 0.34, -6.7, -16.2),
        (7.2, 84.0, 0.69, -0.2, -17.7),
        (9.0, 93.0, 0.93, 1.0, -13.5),
        (10.8, 101.0, 1.13, 0.1, -3.8),
        (12.8, 101.0, 1.50, 6.0, -3.2),
        (16.2, 106.0, 2.16, 8.6, 1.1),
    ];
    let lib = common::load(&META);
    for (v_kmh, q_test, s_test, dq, ds) in rows {
        let r = collide(&lib, v_kmh / 3.6, 2e-4, 0.6, &[], &[]);
        let (eq, es) = (100.0 * (r.q_max * 1e3 / q_test - 1.0), 100.0 * (r.peak_force * 1e-6 / s_test - 1.0));
        println!(
            "v0 {v_kmh} km/h: q_m {:.1} mm (test {q_test}, {eq:+.1} %), S_m {:.3} MN (test {s_test}, {es:+.1} %)",
            r.q_max * 1e3,
            r.peak_force * 1e-6
        );
        assert!((eq - dq).abs() < 2.0 && (es - ds).abs() < 2.0, "v0 = {v_kmh}: {eq:.1} %, {es:.1} %");
    }
}

/// Chapter 5: "at the first impact loading stage, not more than 1 per cent of energy
/// acquired by gas during adiabatic compression is lost due to the heat exchange". The
/// energy the gear holds at its largest stroke, with heat exchange against adiabatic.
#[test]
fn first_compression_loses_under_one_percent_to_heat_exchange() {
    let lib = common::load(&META);
    for v in [1.0, 2.0, 3.0] {
        let exchange = collide(&lib, v, 1e-4, 0.3, &[], &[]);
        let adiabatic = collide(&lib, v, 1e-4, 0.3, &[("thermal", 0)], &[]);
        let loss = 1.0 - exchange.stored_at_max / adiabatic.stored_at_max;
        println!(
            "v0 {v} m/s: stored {:.2} kJ adiabatic, {:.2} kJ with exchange: {:.3} % lost",
            adiabatic.stored_at_max * 1e-3,
            exchange.stored_at_max * 1e-3,
            100.0 * loss
        );
        assert!(loss > 0.0 && loss < 0.01, "v0 = {v}: {:.3} %", 100.0 * loss);
    }
}

/// Chapter 6's second weakness: the gear returns with a delay. After a collision of two
/// 85 t cars at 2 m/s (not coupled: `arrangement` 1) the gears part from each other still compressed and come back to
/// within 1 mm of rest only later; with the loading resistance of (6.6) also on the way
/// back they return faster and part less compressed.
#[test]
fn the_gear_returns_with_a_delay() {
    let lib = common::load(&META);
    // Two cars that part after the collision (compression only): coupled, they would go
    // on into draft and compress the gears in their yokes again.
    let one_way = [("arrangement", 1)];
    let r = collide(&lib, 2.0, 1e-3, 60.0, &one_way, &[("h_max", 2e-4)]);
    let symmetric = collide(
        &lib,
        2.0,
        1e-3,
        60.0,
        &one_way,
        &[("h_max", 2e-4), ("beta_2_out_0", 0.64e6), ("beta_2_out_1", 6.65e6), ("beta_2_out_7", 67.5e11)],
    );
    println!(
        "from the largest stroke back to 1 mm: {:.3} s with (6.6), {:.3} s with the loading resistance both ways; stroke when the cars part {:.1} / {:.1} mm",
        r.return_time,
        symmetric.return_time,
        r.stroke_at_parting * 1e3,
        symmetric.stroke_at_parting * 1e3
    );
    // Measured: 0.403 s against 0.372 s; the cars part with 16.4 mm left against 11.5 mm.
    assert!(r.return_time > 1.05 * symmetric.return_time, "{} vs {}", r.return_time, symmetric.return_time);
    assert!(r.stroke_at_parting > 0.01 && r.stroke_at_parting > 1.3 * symmetric.stroke_at_parting);
}

/// Chapter 7: in a long stationary state the gas tends to the isothermal state. A gear
/// compressed fast to 60 mm and held: its gas cools to the wall, and the force falls to
/// the isothermal gear's at the same stroke.
#[test]
fn held_compression_tends_to_the_isothermal_state() {
    let lib = common::load(&META);
    let hold = |thermal: i32| {
        let mut s = Slave::ready(&lib, "hold", &[(vr("h_max"), 1e-3)], &[(vr("thermal"), thermal)]).unwrap();
        let (v, h) = (-0.5, 1e-3);
        let mut t = 0.0;
        // 0.24 s at 0.5 m/s: 120 mm of coupling, 60 mm per gear; then held for 120 s.
        for k in 0..240 {
            s.set_real(&[Q as u32, V as u32], &[v * k as f64 * h, v]).unwrap();
            s.do_step(t, h).unwrap();
            t += h;
        }
        let hot = (get(&mut s, "T_gas_2"), get(&mut s, "S"));
        for _ in 0..1200 {
            s.set_real(&[Q as u32, V as u32], &[-0.12, 0.0]).unwrap();
            s.do_step(t, 0.1).unwrap();
            t += 0.1;
        }
        (hot, (get(&mut s, "T_gas_2"), get(&mut s, "S"), get(&mut s, "T_oil"), get(&mut s, "x_gear")))
    };
    let (hot, cold) = hold(3);
    let (_, iso) = hold(1);
    println!(
        "exchange: T_gas_2 {:.1} K -> {:.2} K (oil {:.2} K), S {:.1} -> {:.1} kN; isothermal S {:.1} kN",
        hot.0,
        cold.0,
        cold.2,
        hot.1 * 1e-3,
        cold.1 * 1e-3,
        iso.1 * 1e-3
    );
    assert!(hot.0 > cold.0 + 10.0, "the compression heated the gas");
    assert!((cold.0 - cold.2).abs() < 0.5, "gas {} K against its wall {} K", cold.0, cold.2);
    assert!((cold.1 / iso.1 - 1.0).abs() < 0.01, "held force {} against isothermal {}", cold.1, iso.1);
}

/// Repeated compressions warm the gas and the gear: 20 strokes of 50 mm per gear at
/// 0.5 m/s, 20 s apart; the oil warms stroke after stroke and the gas at rest with it.
#[test]
fn repeated_strokes_warm_gas_and_gear() {
    let lib = common::load(&META);
    let mut s = Slave::ready(&lib, "strokes", &[(vr("h_max"), 2e-4)], &[]).unwrap();
    let (h, mut t, mut q) = (1e-3, 0.0, 0.0f64);
    let mut at_rest = vec![];
    for _ in 0..20 {
        at_rest.push((get(&mut s, "T_gas_2"), get(&mut s, "T_oil")));
        for v in [-0.5, 0.5] {
            for _ in 0..200 {
                s.set_real(&[Q as u32, V as u32], &[q, v]).unwrap();
                s.do_step(t, h).unwrap();
                q += v * h;
                t += h;
            }
        }
        for _ in 0..20 {
            s.set_real(&[Q as u32, V as u32], &[q, 0.0]).unwrap();
            s.do_step(t, 1.0).unwrap();
            t += 1.0;
        }
    }
    println!("T_gas_2 at rest {:.2} -> {:.2} K, T_oil {:.2} -> {:.2} K", at_rest[0].0, at_rest[19].0, at_rest[0].1, at_rest[19].1);
    assert!(at_rest.windows(2).skip(1).all(|w| w[1].1 > w[0].1), "the oil warms stroke after stroke");
    assert!(at_rest[19].0 > at_rest[1].0 + 0.5 && at_rest[19].1 > at_rest[0].1 + 0.5);
}

/// Bad input: a named fmi2Error, never a NaN: a filling pressure beyond the parameter's
/// range, a start temperature outside Table 5.1's data when that law is chosen (the
/// default (8.40) covers it), a stroke that would close the gas volume.
#[test]
fn bad_parameters_are_named_errors() {
    let lib = common::load(&META);
    let table = [(vr("gas_law"), 1)];
    for (name, value, ints, says) in
        [("p0_2", 150e6, &[][..], "p0"), ("T_start", 380.0, &table[..], "T_start"), ("r_2", 12.0, &[][..], "r_2")]
    {
        let e = match Slave::ready(&lib, "bad", &[(vr(name), value)], ints) {
            Ok(_) => panic!("{name} = {value} accepted"),
            Err(e) => e,
        };
        assert!(e.contains(says), "{name} = {value}: {e}");
    }
    // The default law takes the same start temperature.
    assert!(Slave::ready(&lib, "hot-start", &[(vr("T_start"), 380.0)], &[]).is_ok());
}

/// The first compression of a collision through the gear's own physics (the member of
/// one gear, two 85 t cars, two gears, velocity Verlet at 0.1 ms up to the largest
/// compression): the heat the gases gave to the wall and the work the gases took
/// (∫p dV of each chamber), with `alpha_scale` on both chambers' α_g.
fn first_compression(v0: f64, alpha_scale: f64) -> (f64, f64) {
    let mut values: Vec<f64> = META.variables.iter().map(|v| v.start).collect();
    for name in ["alpha_gas_1", "alpha_gas_2"] {
        values[vr(name) as usize] *= alpha_scale;
    }
    let mut m = railfmu::models::hydro_gas::member(&values).unwrap();
    let (mu, h) = (0.5 * CAR, 1e-4);
    let (mut q, mut v) = (0.0f64, -v0);
    let volumes = |m: &railfmu::models::hydraulic::chambers::Member| -> Vec<(f64, f64)> {
        m.gas.iter().flatten().map(|g| (g.volume, g.pressure)).collect()
    };
    let mut last = volumes(&m);
    let (mut taken, mut s) = (0.0, m.force());
    loop {
        let half = v - 0.5 * h * s / mu;
        q += half * h;
        m.move_to(q / 2.0, h);
        s = m.force();
        let now = volumes(&m);
        taken += last.iter().zip(&now).map(|(a, b)| 0.5 * (a.1 + b.1) * (a.0 - b.0)).sum::<f64>();
        last = now;
        v = half - 0.5 * h * s / mu;
        if v >= 0.0 {
            break;
        }
    }
    let heat: f64 = m.gas.iter().flatten().map(|g| g.heat_to_wall).sum();
    (heat, taken)
}

/// Chapter 5's "not more than 1 per cent of energy acquired by gas during adiabatic
/// compression is lost due to the heat exchange" (line 1480), read literally: the heat the
/// gases give to the wall over the work they take in the first compression. It is the
/// reading that holds the monograph's words ("energy ... lost due to the heat exchange" is
/// the heat that leaves); the drop of the energy the gear can give back (the test above)
/// is smaller, since a heat Q lost at volume V lowers the returnable work by only
/// Q·(1 − (V/V₀)^(k−1)). Measured: with the default α_g (h = 45 W/(m²K)) 0.98 %, 0.65 %,
/// 0.44 % at 1, 2, 3 m/s; with the textbook h = 150 W/(m²K) the defaults once had,
/// 3.21 %, 2.14 %, 1.45 % (the energy-drop reading gave 0.50-0.90 % there, which is why
/// that reading passed).
#[test]
fn first_compression_heat_over_the_gas_work() {
    for v0 in [1.0, 2.0, 3.0] {
        let (heat, taken) = first_compression(v0, 1.0);
        let (heat_hi, taken_hi) = first_compression(v0, 150.0 / 45.0);
        let (share, share_hi) = (heat / taken, heat_hi / taken_hi);
        println!(
            "v0 {v0} m/s: the gases took {:.2} kJ and gave {:.3} kJ to the wall: {:.2} % ({:.2} % with h = 150 W/m2K)",
            taken * 1e-3,
            heat * 1e-3,
            100.0 * share,
            100.0 * share_hi
        );
        assert!(share < 0.01, "v0 {v0}: {share}");
        assert!(share_hi > 0.014, "v0 {v0}: {share_hi}");
    }
}

/// (6.5): the channels by their orifice areas, β = ρF0³/(2μ²f²). With the default areas,
/// (6.6)'s loading curve sampled at six strokes (μ = 0.7, ρ = 850 kg/m³) and chamber 1's
/// β₁, a 2 m/s collision compresses as with (6.6): measured peak 0.5631 against 0.5673 MN
/// (−0.7 %, the areas linear between the samples), largest stroke 84.57 against 84.49 mm;
/// a channel 2 % wider everywhere lowers the resistance by 1/1.02² and the peak (0.5555 MN).
#[test]
fn orifice_areas_6_5_reproduce_the_loading_resistance() {
    let lib = common::load(&META);
    let resistances = collide(&lib, 2.0, 1e-4, 1.0, &[], &[]);
    let areas = collide(&lib, 2.0, 1e-4, 1.0, &[("channel_form", 1)], &[]);
    let names = ["f_2_1", "f_2_2", "f_2_3", "f_2_4", "f_2_5", "f_2_6", "f_1"];
    let wider: Vec<(&str, f64)> = names.iter().map(|&n| (n, 1.02 * META.variables[vr(n) as usize].start)).collect();
    let wide = collide(&lib, 2.0, 1e-4, 1.0, &[("channel_form", 1)], &wider);
    println!(
        "(6.6): peak {:.4} MN, stroke {:.2} mm; (6.5): {:.4} MN, {:.2} mm; 2 % wider: {:.4} MN",
        resistances.peak_force * 1e-6,
        resistances.q_max * 1e3,
        areas.peak_force * 1e-6,
        areas.q_max * 1e3,
        wide.peak_force * 1e-6
    );
    assert!((areas.peak_force / resistances.peak_force - 1.0).abs() < 0.01);
    assert!((areas.q_max / resistances.q_max - 1.0).abs() < 0.01);
    assert!(wide.peak_force < areas.peak_force);
    assert!(areas.balance.abs() < 1e-6 && areas.identity.abs() < 1e-9, "{} {}", areas.balance, areas.identity);
}
