//! Chapter 9's approximated hydro-gas gear: the closed forms (9.10)-(9.13) against the
//! direct numerical solution of the same equation of motion, the estimated columns of
//! Tables 9.2 and 9.3 with the car masses they imply, and the same collisions through
//! the packaged FMUs (the project's collision host and the bench's collision master).

mod common;

use railfmu::certify;
use railfmu::import::{collision_observed, Slave};
use railfmu::models::approx_hydro_gas::fmu::{METAS, PRESETS};
use railfmu::models::approx_hydro_gas::{characteristic, estimate, optimal_p2, solve, solve_with, Approx, Branch, Liquid, Resistance};

fn approx(i: usize) -> Approx {
    let p = &PRESETS[i];
    Approx { s0: p.s0, r: p.r, n: p.n, p2: p.p2, xi: 3.0 }
}

const GA100: usize = 0;
const GA500: usize = 2;

/// k_liquid that makes the liquid's pretension zone (S_0/k_liquid, 0.31 mm by default)
/// negligible (1e-8 m), for comparing (9.9) itself with the closed forms of the same
/// equation of motion, which have no liquid. With the default zone a 1.2 m/s collision's
/// peak moves by −6.0e-4 and its stroke by −4.1e-4 (−2.1e-4 and −4e-5 at 2.5 m/s).
const RIGID_LIQUID: f64 = 1e13;

fn liquid(i: usize) -> Option<Liquid> {
    Some(Liquid { k: 320e6, stroke: PRESETS[i].stroke })
}

/// The closed forms are exact solutions of m·q̈ + S = 0 with (9.9) while compressing:
/// q_m and S_m agree with RK4 to 1e-6 over masses 40-130 t and speeds 0.5-5 m/s, on every
/// branch. (9.12) as printed (e^+γ) would be off by the factor e^(2γ).
#[test]
fn closed_forms_solve_the_equation_of_motion() {
    let (mut worst_q, mut worst_s, mut printed) = (0.0f64, 0.0f64, 0.0f64);
    let mut branches = std::collections::BTreeSet::new();
    for i in [GA100, GA500] {
        let a = approx(i);
        for m in [40e3, 85e3, 130e3] {
            for v0 in [0.5, 1.5, 3.0, 5.0] {
                let e = estimate(&a, m, v0 / 2.0, None);
                let (q_m, s_m) = solve(&a, m, v0 / 2.0, 4000);
                worst_q = worst_q.max((e.q_m / q_m - 1.0).abs());
                worst_s = worst_s.max((e.s_m / s_m - 1.0).abs());
                branches.insert(format!("{:?}", e.branch));
                if e.branch == Branch::BeforeMaxCompression {
                    let n = a.n;
                    let alpha2 = (2.0 * a.p2 * a.s0 / (m * n * a.r)).powf(1.0 / (n - 1.0));
                    let gamma = n / (n - 1.0) * (1.0 - alpha2.powf(n - 1.0));
                    printed = printed.max((2.0 * gamma).exp());
                }
            }
        }
    }
    println!("closed forms against RK4: q_m {worst_q:.1e}, S_m {worst_s:.1e}; branches {branches:?}; e^+gamma as printed overstates by up to {printed:.1}x");
    assert!(worst_q < 1e-6 && worst_s < 1e-6, "{worst_q} {worst_s}");
    assert!(branches.len() >= 2, "{branches:?}");
    assert!(printed > 2.0);
}

/// (9.17) with Table 9.1: "for fully loaded eight-wheel gondola cars, optimal p₂ value is
/// 5.4 s²/m² for GA-100 ... and 3.4 s²/m² for GA-500" (line 2300): the car masses these
/// imply, 86.4 t and 85.0 t.
#[test]
fn optimal_p2_of_loaded_gondola_cars() {
    for (i, p2, m) in [(GA100, 5.4, 86.4e3), (GA500, 3.4, 85.0e3)] {
        let a = approx(i);
        assert!((optimal_p2(&a, m) - p2).abs() < 1e-9, "{}", optimal_p2(&a, m));
    }
}

/// The car mass that fits a table's estimated columns best (least squares of the
/// relative errors of q* and S_m, golden section over 40-200 t), and the worst
/// distances at it [mm, MN].
fn fit_mass(i: usize, rows: &[(f64, f64, f64)]) -> (f64, f64, f64) {
    let a = approx(i);
    let cost = |m: f64| -> f64 {
        rows.iter()
            .map(|&(v, q, s)| {
                let e = estimate(&a, m, v / 3.6 / 2.0, liquid(i));
                (e.q_star * 1e3 / q - 1.0).powi(2) + (e.s_m * 1e-6 / s - 1.0).powi(2)
            })
            .sum()
    };
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (40e3, 200e3);
    for _ in 0..80 {
        let (c, d) = (hi - g * (hi - lo), lo + g * (hi - lo));
        if cost(c) < cost(d) {
            hi = d
        } else {
            lo = c
        }
    }
    let m = 0.5 * (lo + hi);
    let (mut dq, mut ds) = (0.0f64, 0.0f64);
    for &(v, q, s) in rows {
        let e = estimate(&a, m, v / 3.6 / 2.0, liquid(i));
        println!("  {v:5.1} km/h: q* {:6.1} mm (table {q}), S_m {:.3} MN (table {s}) {}", e.q_star * 1e3, e.s_m * 1e-6, e.branch.formula());
        dq = dq.max((e.q_star * 1e3 - q).abs());
        ds = ds.max((e.s_m * 1e-6 - s).abs());
    }
    (m, dq, ds)
}

/// Tables 9.2 and 9.3, estimated columns, from (9.10)-(9.13), (9.15)-(9.16) with the
/// liquid stiffness 320 MN/m and the car mass fitted per table. Measured: GA-100 (eight
/// wheels) 82.6 t, GA-500 eight wheels 86.4 t, twelve wheels 128.3 t; within 1.6 mm and
/// 0.010 MN of every printed entry (the table rounds to 1 mm and 0.01 MN).
#[test]
fn tables_9_2_and_9_3_estimated_columns() {
    let t92 = [(4.0, 42.0, 0.32), (6.0, 53.0, 0.58), (8.0, 59.0, 0.95), (10.0, 62.0, 1.42), (12.0, 66.0, 2.00)];
    let t93_8 = [(4.2, 58.0, 0.28), (7.2, 81.0, 0.59), (9.0, 88.0, 0.85), (10.8, 93.0, 1.17), (12.8, 99.0, 1.58), (16.2, 102.0, 2.47)];
    let t93_12 = [(4.0, 70.0, 0.38), (6.0, 87.0, 0.70), (8.0, 97.0, 1.11), (10.0, 105.0, 1.62), (12.0, 110.0, 2.24)];
    for (name, i, rows, mass_range) in [
        ("Table 9.2, GA-100, eight-wheel cars", GA100, &t92[..], (80e3, 95e3)),
        ("Table 9.3, GA-500, eight-wheel cars", GA500, &t93_8[..], (80e3, 95e3)),
        ("Table 9.3, GA-500, twelve-wheel cars", GA500, &t93_12[..], (115e3, 140e3)),
    ] {
        println!("{name}:");
        let (m, dq, ds) = fit_mass(i, rows);
        println!("  fitted car mass {:.1} t; worst distance {dq:.1} mm, {ds:.3} MN", m * 1e-3);
        assert!(m > mass_range.0 && m < mass_range.1, "{name}: {m}");
        assert!(dq < 2.0 && ds < 0.012, "{name}: {dq} mm, {ds} MN");
    }
}

/// The same collisions through the packaged GA-500 FMU: two 85 t cars through the
/// coupling of two gears (the project's host, h = 1 ms and 10 µs), and the bench's
/// collision master with one gear in each car (its 500 kg coupler heads between them).
/// The FMU's largest force and compression match the closed forms: within 0.02 % at
/// 10 µs; at 1 ms the host's Verlet moves them by up to 1.5 %. The host's energy balance
/// (KE₀ − KE − W)/KE₀ closes to 3e-3 at 1 ms and 3e-5 at 10 µs, also run on for 1 s after
/// the cars part (the parted gear carries no force).
#[test]
fn fmu_collisions_match_the_closed_forms() {
    let meta = &METAS[GA500];
    let lib = common::load(meta);
    let vr = |n: &str| meta.vr(n).unwrap();
    let a = approx(GA500);
    for v0 in [1.2, 2.5, 4.5] {
        let e = estimate(&a, 85e3, v0 / 2.0, None);
        let mut peaks = vec![];
        for h in [1e-3, 1e-5] {
            let mut s = Slave::ready(&lib, "collision", &[(vr("k_liquid"), RIGID_LIQUID)], &[]).unwrap();
            let (mut peak, mut q_max) = (0.0f64, 0.0f64);
            let c = collision_observed(&mut s, 85e3, 85e3, v0, h, 1.0, false, |s, _, f| {
                peak = peak.max(-f);
                q_max = q_max.max(s.get_real(&[vr("q_gear")])?.1[0]);
                Ok(())
            })
            .unwrap();
            let ke0 = c.kinetic_before;
            let w = s.get_real(&[railfmu::coupling::W as u32]).unwrap().1[0];
            println!(
                "{v0} m/s, h = {h}: S_m {:.4} MN (estimate {:.4}), q_m {:.2} mm (estimate {:.2}), balance {:.1e}",
                peak * 1e-6,
                e.s_m * 1e-6,
                q_max * 1e3,
                e.q_m * 1e3,
                (ke0 - c.kinetic_after - w) / ke0
            );
            peaks.push(peak);
            let tol = if h < 1e-4 { 5e-4 } else { 2e-2 };
            assert!((peak / e.s_m - 1.0).abs() < tol && (q_max / e.q_m - 1.0).abs() < tol, "{v0} m/s, h {h}");
            let balance = (ke0 - c.kinetic_after - w) / ke0;
            assert!(balance.abs() < if h < 1e-4 { 5e-5 } else { 5e-3 }, "{v0} m/s, h {h}: balance {balance}");
        }
        // The force follows v without a state (direct feedthrough), so the host's own
        // integration error shows: 0.03 % at 1.2 m/s, 0.7 % at 2.5 m/s, 1.5 % at 4.5 m/s
        // with Verlet at 1 ms (its energy balance errs by 6.6e-4 and 2.8e-3 there); the
        // FMU is exact for its inputs.
        assert!((peaks[0] / peaks[1] - 1.0).abs() < 2e-2, "host step: {peaks:?}");
    }
    // The bench's collision master, one gear per car.
    let mut gear = common::device(meta.model_identifier);
    gear.set("n_gears", 1.0).unwrap();
    gear.set("k_liquid", RIGID_LIQUID).unwrap();
    let p = certify::collision::CarCollision { hammer_mass: 85e3, test_mass: 85e3, ..Default::default() };
    let (im, _) = certify::collision::impact(&gear, &gear, &p, None, 2.5, false, None).unwrap();
    let e = estimate(&a, 85e3, 1.25, None);
    println!("bench master at 2.5 m/s: P_max {:.4} MN (estimate {:.4}), balance {:.1e}", im.p_max * 1e-6, e.s_m * 1e-6, im.balance);
    assert!((im.p_max / e.s_m - 1.0).abs() < 0.01);
}

/// Table 9.3's test columns against the FMU (two 85 t cars, the host at 1 ms), beside the
/// monograph's estimates: the distance of the model from the tests.
#[test]
fn fmu_against_the_tests_of_table_9_3() {
    let meta = &METAS[GA500];
    let lib = common::load(meta);
    let vr = |n: &str| meta.vr(n).unwrap();
    let rows = [(4.2, 58.0, 0.34), (7.2, 84.0, 0.69), (9.0, 93.0, 0.93), (10.8, 101.0, 1.13), (12.8, 101.0, 1.50), (16.2, 106.0, 2.16)];
    let mut worst = (0.0f64, 0.0f64);
    for (v_kmh, q_test, s_test) in rows {
        let mut s = Slave::ready(&lib, "table", &[], &[]).unwrap();
        let (mut peak, mut x_max) = (0.0f64, 0.0f64);
        collision_observed(&mut s, 85e3, 85e3, v_kmh / 3.6, 1e-4, 1.0, true, |s, _, f| {
            peak = peak.max(-f);
            x_max = x_max.max(s.get_real(&[vr("x_gear")])?.1[0]);
            Ok(())
        })
        .unwrap();
        let (dq, ds) = (100.0 * (x_max * 1e3 / q_test - 1.0), 100.0 * (peak * 1e-6 / s_test - 1.0));
        println!(
            "{v_kmh} km/h: q* {:.1} mm (test {q_test}, {dq:+.1} %), S_m {:.3} MN (test {s_test}, {ds:+.1} %)",
            x_max * 1e3,
            peak * 1e-6
        );
        worst = (worst.0.max(dq.abs()), worst.1.max(ds.abs()));
    }
    println!("worst distance from the tests: q {:.1} %, S {:.1} %", worst.0, worst.1);
    assert!(worst.0 < 10.0 && worst.1 < 20.0, "{worst:?}");
}

/// (9.21)-(9.24): with β_opt(q) the gear takes the collision it was laid out for at the
/// constant force S̄ over its whole stroke q̄ (the rectangular diagram), and no other
/// resistance that uses the same stroke at the same speed has a lower peak. GA-500 gas
/// force, one gear per 85 t car, S̄ = 1 MN over q̄ = 80 mm (S_R(q̄) = 0.57 MN ≤ S̄).
/// Measured: the force stays within 1e-5 of S̄; a constant β reaches 2.15 S̄, (9.9)'s
/// p₂ form 1.15 S̄ for the same stroke.
#[test]
fn optimal_resistance_gives_a_flat_diagram_and_the_lowest_peak() {
    let a = approx(GA500);
    let (m, s_bar, q_bar) = (85e3, 1.0e6, 0.08);
    let opt = Resistance::Optimal { m, force: s_bar, stroke: q_bar };
    // (9.23): 0.5·m·V̄ = S̄·q̄.
    let v10 = (2.0 * s_bar * q_bar / m).sqrt();
    let c = solve_with(&|q, v| opt.force(&a, q, v), m, v10, 0.1, 20_000);
    println!("optimal: q_m {:.3} mm, force {:.5}...{:.5} MN", c.q_m * 1e3, c.s_min * 1e-6, c.s_max * 1e-6);
    assert!((c.q_m / q_bar - 1.0).abs() < 1e-3, "{}", c.q_m);
    assert!((c.s_max / s_bar - 1.0).abs() < 1e-4 && (c.s_min / s_bar - 1.0).abs() < 1e-4);
    // The same stroke at the same speed with a constant β and with (9.9)'s p₂ form.
    let fit = |force: &dyn Fn(f64, f64, f64) -> f64| -> f64 {
        let (mut lo, mut hi) = (1e-3f64, 1e3f64);
        for _ in 0..80 {
            let mid = (lo * hi).sqrt();
            if solve_with(&|q, v| force(mid, q, v), m, v10, 0.12, 4000).q_m > q_bar {
                lo = mid
            } else {
                hi = mid
            }
        }
        solve_with(&|q, v| force(lo, q, v), m, v10, 0.12, 4000).s_max
    };
    let constant = fit(&|k, q, v| a.gas_force(q) + k * 1e5 * v * v);
    let proportional = fit(&|k, q, v| Approx { p2: k, ..a }.force(q, v));
    println!(
        "same stroke at {v10:.3} m/s: constant beta {:.3} MN, p_2 form {:.3} MN, optimal {:.3} MN",
        constant * 1e-6,
        proportional * 1e-6,
        c.s_max * 1e-6
    );
    assert!(constant > 2.0 * s_bar && proportional > 1.1 * s_bar);
}

/// The optimal resistance through the packaged FMU: two 85 t cars at 2·v̄₁₀, the coupling
/// of two gears with beta_mode = 2, the host at 0.1 ms: the force holds S̄ from 10 % to
/// 95 % of the stroke (at the turning point it falls to S_R(q̄), the gas alone). Over the
/// first 8 mm element k in series takes up the load while the plunger gathers speed: the
/// force overshoots S̄ by 2.6 % (measured) and settles within about 1 ms.
#[test]
fn fmu_with_the_optimal_resistance_holds_its_force() {
    let meta = &METAS[GA500];
    let lib = common::load(meta);
    let vr = |n: &str| meta.vr(n).unwrap();
    let (m, s_bar, q_bar) = (85e3f64, 1.0e6, 0.08);
    let v10 = (2.0 * s_bar * q_bar / m).sqrt();
    let reals = [(vr("opt_mass"), m), (vr("opt_force"), s_bar), (vr("opt_stroke"), q_bar)];
    let mut s = Slave::ready(&lib, "optimal", &reals, &[(vr("beta_mode"), 2)]).unwrap();
    let (mut peak, mut q_max, mut plateau) = (0.0f64, 0.0f64, f64::INFINITY);
    collision_observed(&mut s, m, m, 2.0 * v10, 1e-4, 1.0, true, |s, _, f| {
        let q = s.get_real(&[vr("q_gear")])?.1[0];
        peak = peak.max(-f);
        if q > 0.1 * q_bar && q < 0.95 * q_bar && q > q_max {
            plateau = plateau.min(-f);
        }
        q_max = q_max.max(q);
        Ok(())
    })
    .unwrap();
    println!(
        "FMU, optimal beta: peak {:.4} MN, lowest force while compressing {:.4} MN, q_m {:.2} mm",
        peak * 1e-6,
        plateau * 1e-6,
        q_max * 1e3
    );
    assert!((peak / s_bar - 1.0).abs() < 0.03 && plateau > 0.999 * s_bar, "{peak} {plateau}");
    assert!((q_max / q_bar - 1.0).abs() < 0.01, "{q_max}");
}

/// (9.14): the power characteristic of a collision, compressing and released from the
/// largest compression (ξ = 3, Figure 9.1), against the packaged FMU's force along the same
/// collision (two 85 t cars, 2.5 m/s, the host at 10 µs): within 0.1 % on both branches
/// until the cars part.
#[test]
fn power_characteristic_9_14() {
    let meta = &METAS[GA500];
    let lib = common::load(meta);
    let a = approx(GA500);
    let vr = |n: &str| meta.vr(n).unwrap();
    let mut s = Slave::ready(&lib, "characteristic", &[(vr("k_liquid"), RIGID_LIQUID)], &[]).unwrap();
    let (mut q_top, mut worst, mut samples) = (0.0f64, [0.0f64; 2], [0usize; 2]);
    collision_observed(&mut s, 85e3, 85e3, 2.5, 1e-5, 1.0, true, |s, _, f| {
        let q = s.get_real(&[vr("q_gear")])?.1[0];
        let compressing = q >= q_top;
        q_top = q_top.max(q);
        let force = -f;
        if force > 0.05 * a.s0 && q > 1e-3 {
            let i = usize::from(!compressing);
            let want = characteristic(&a, 85e3, 1.25, q, compressing);
            // Near the turning point the host's step decides the branch: skip 0.2 mm there.
            if (q_top - q).abs() > 2e-4 || compressing {
                worst[i] = worst[i].max((force / want - 1.0).abs());
                samples[i] += 1;
            }
        }
        Ok(())
    })
    .unwrap();
    println!(
        "(9.14) against the FMU: compressing {:.1e} ({} samples), released {:.1e} ({} samples)",
        worst[0], samples[0], worst[1], samples[1]
    );
    assert!(samples[0] > 100 && samples[1] > 100);
    assert!(worst[0] < 1e-3 && worst[1] < 1e-3, "{worst:?}");
}

/// Beyond its design energy the gear with β_opt(q) closes at its stroke q̄ and element k
/// in series takes the rest (it was unbounded: 31 MN at 1.05 times the design energy with
/// a 0.1 ms host step, 113 MN at 10 µs). Two 85 t cars, two gears, S̄ = 1 MN over q̄ =
/// 80 mm, at 1.05, 1.5 and 2 times the design energy: the peak lies between S̄ and the
/// bound of the whole collision energy in element k, √(2·k_k·E), and the peaks at a 1 ms
/// and a 10 µs host step agree within 0.5 %.
#[test]
fn the_optimal_resistance_beyond_its_design_closes_on_element_k() {
    let meta = &METAS[GA500];
    let lib = common::load(meta);
    let vr = |n: &str| meta.vr(n).unwrap();
    let (m, s_bar, q_bar) = (85e3f64, 1.0e6, 0.08);
    let k_k = meta.variables[vr("k_k") as usize].start;
    let v10 = (2.0 * s_bar * q_bar / m).sqrt();
    let reals = [(vr("opt_mass"), m), (vr("opt_force"), s_bar), (vr("opt_stroke"), q_bar)];
    for factor in [1.05f64, 1.5, 2.0] {
        let v0 = 2.0 * v10 * factor.sqrt();
        let energy_per_gear = 0.5 * m * (v0 / 2.0).powi(2);
        let bound = (2.0 * k_k * energy_per_gear).sqrt();
        let mut peaks = vec![];
        for h in [1e-3, 1e-5] {
            let mut s = Slave::ready(&lib, "optimal-beyond", &reals, &[(vr("beta_mode"), 2)]).unwrap();
            let mut plunger = 0.0f64;
            let c = collision_observed(&mut s, m, m, v0, h, 0.6, true, |s, _, _| {
                plunger = plunger.max(s.get_real(&[vr("q_gear")])?.1[0]);
                Ok(())
            })
            .unwrap();
            println!(
                "{factor} x design energy, h = {h:e}: peak {:.4} MN (bound {:.2} MN), plunger {:.3} mm, coupling {:.2} mm",
                c.peak_force * 1e-6,
                bound * 1e-6,
                plunger * 1e3,
                c.max_compression * 1e3
            );
            assert!(c.peak_force > s_bar && c.peak_force < bound, "{factor}: peak {} N", c.peak_force);
            assert!((plunger / q_bar - 1.0).abs() < 1e-6, "{factor}: the plunger stopped at {plunger} m");
            peaks.push(c.peak_force);
        }
        assert!((peaks[0] / peaks[1] - 1.0).abs() < 5e-3, "{factor}: peaks {peaks:?} at 1 ms and 10 us");
    }
}

/// (9.3)-(9.7) solved for a general φ(v) reproduce the closed forms (9.10)-(9.13) for
/// φ = p₂v² on every branch, and (9.5)'s rebound speed the closed form of the release
/// branch −ξ·p₂·v²: within 1e-6 (q_s, which (9.10) gives in closed form, within 1e-6 of
/// the stroke).
#[test]
fn the_general_dissipation_reproduces_the_closed_forms() {
    use railfmu::models::approx_hydro_gas::general::{collision, rebound_speed, Dissipation};
    let (mut worst, mut cases) = (0.0f64, [0usize; 3]);
    for i in [GA100, GA500] {
        let a = approx(i);
        let up = |v: f64| a.p2 * v * v;
        let down = |v: f64| -a.xi * a.p2 * v * v;
        let d = Dissipation { compressing: &up, releasing: &down };
        for m in [40e3, 85e3, 130e3] {
            for v10 in [0.3, 1.0, 2.0] {
                let e = estimate(&a, m, v10, None);
                let g = collision(&a, &d, m, v10);
                let v1 = rebound_speed(&a, m, e.q_m);
                cases[e.branch as usize] += 1;
                let q_s = if e.branch == Branch::BeforeMaxCompression { e.q_s } else { g.q_s };
                for (x, y, what) in [(g.q_m, e.q_m, "q_m"), (g.s_m, e.s_m, "S_m"), (g.v1, v1, "v1")] {
                    let err = (x / y - 1.0).abs();
                    worst = worst.max(err);
                    assert!(err < 1e-6, "{i} m {m} v {v10}: {what} {x} vs {y} ({:?})", e.branch);
                }
                assert!((g.q_s - q_s).abs() < 1e-6 * a.r.recip(), "q_s {} vs {}", g.q_s, q_s);
                assert!((g.eta - (1.0 - (v1 / v10).powi(2))).abs() < 1e-6);
            }
        }
    }
    println!("general phi against the closed forms: worst {worst:.1e}; cases per branch {cases:?}");
}

/// A φ outside chapter 9's forms, a linear and a quadratic part (φ = c₁v + p₂v²): (9.3)-(9.7)
/// against the direct numerical solution of the equation of motion (RK4 in q): q_m and
/// S_m within 1e-5, and the rebound speed of (9.5) against RK4 of the release from q_m
/// (with its release branch −ξ·φ).
#[test]
fn the_general_dissipation_matches_the_equation_of_motion() {
    use railfmu::models::approx_hydro_gas::general::{collision, Dissipation};
    let a = approx(GA500);
    let c1 = 1.5;
    let up = |v: f64| c1 * v + a.p2 * v * v;
    let down = |v: f64| -a.xi * (c1 * v + a.p2 * v * v);
    let d = Dissipation { compressing: &up, releasing: &down };
    for (m, v10) in [(85e3, 0.5), (85e3, 1.5), (60e3, 2.5)] {
        let g = collision(&a, &d, m, v10);
        let direct = solve_with(&|q, v| a.gas_force(q) * (1.0 + up(v)), m, v10, 0.12, 20_000);
        // Release from q_m at rest: with V = v², dV/dq = −2·S_R(q)·(1 − ξφ(v))/m going out.
        let steps = 20_000;
        let h = -g.q_m / steps as f64;
        let f = |q: f64, w: f64| -2.0 * a.gas_force(q) * (1.0 + down(w.max(0.0).sqrt())) / m;
        let (mut q, mut w) = (g.q_m, 0.0f64);
        for _ in 0..steps {
            let k1 = f(q, w);
            let k2 = f(q + 0.5 * h, w + 0.5 * h * k1);
            let k3 = f(q + 0.5 * h, w + 0.5 * h * k2);
            let k4 = f(q + h, w + h * k3);
            w += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            q += h;
        }
        let v1 = w.sqrt();
        println!(
            "m {m} v10 {v10}: q_m {:.3}/{:.3} mm, S_m {:.4}/{:.4} MN, q_s {:.2} mm, v1 {v1:.4}/{:.4} m/s, eta {:.3}",
            g.q_m * 1e3,
            direct.q_m * 1e3,
            g.s_m * 1e-6,
            direct.s_max * 1e-6,
            g.q_s * 1e3,
            g.v1,
            g.eta
        );
        assert!((g.q_m / direct.q_m - 1.0).abs() < 1e-5 && (g.s_m / direct.s_max - 1.0).abs() < 1e-5);
        assert!((g.v1 / v1 - 1.0).abs() < 1e-5, "v1 {} vs {v1}", g.v1);
    }
}

/// (9.5) through the packaged FMU: two 85 t cars that part after the collision
/// (`arrangement` 1), the project's collision host at 10 µs: the cars separate at
/// n_gears·v₁ within 0.2 %.
#[test]
fn the_fmu_rebounds_at_the_speed_of_9_5() {
    use railfmu::models::approx_hydro_gas::general::rebound_speed;
    let meta = &METAS[GA500];
    let lib = common::load(meta);
    let a = approx(GA500);
    for v0 in [1.0, 2.0, 3.0] {
        let rigid = [(meta.vr("k_liquid").unwrap(), RIGID_LIQUID)];
        let mut s = Slave::ready(&lib, &format!("rebound-{v0}"), &rigid, &[(meta.vr("arrangement").unwrap(), 1)]).unwrap();
        let c = railfmu::import::collision(&mut s, 85e3, 85e3, v0, 1e-5, 2.0).unwrap();
        let e = estimate(&a, 85e3, v0 / 2.0, None);
        let v1 = 2.0 * rebound_speed(&a, 85e3, e.q_m);
        println!("{v0} m/s: the cars part at {:.4} m/s, (9.5) gives {v1:.4} m/s (eta {:.3})", c.separation_speed, 1.0 - (v1 / v0).powi(2));
        assert!(c.separated && (c.separation_speed.abs() / v1 - 1.0).abs() < 2e-3, "{}", c.separation_speed);
    }
}
