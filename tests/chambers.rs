//! The general multi-chamber member (4.3)-(4.27).

mod common;

use railfmu::models::hydraulic::chambers::{Chamber, Member, MemberParams, Return};
use railfmu::models::hydraulic::rear::Rear;
use railfmu::thermal::ThermalParams;

fn member(chambers: Vec<Chamber>, kappa_0: f64) -> Member {
    let p = MemberParams {
        chambers,
        k_k: 1e9,
        plunger_area: 0.01,
        liquid_length: 0.05,
        adiabatic: true,
        mean_pressure: 10e6,
        kappa_0,
        rear: None,
        exact_column: false,
        k_liquid: None,
        thermal: ThermalParams { capacity: 1e4, conductance: 5.0, ambient: 293.15 },
        tolerance: 0.0,
        beta_expansion: 0.0,
        beta_t_ref: 293.15,
    };
    Member::new(p, 293.15)
}

#[test]
fn one_chamber_with_a_spring_and_a_fixed_port_is_the_quadratic_damper() {
    let ret = Return::Spring { s0: 0.0, k: 1e4 };
    let mut m = member(vec![Chamber { count: 1.0, beta: 1e5, stroke: 1.0, kappa: 0.0, ret: ret.clone(), profile: None }], 0.0);
    for v in [0.075, 0.15, 0.3, 0.6] {
        let mut mm = m.clone();
        let dt = 1e-5;
        for i in 1..=20_000 {
            mm.move_to(-v * dt * i as f64, dt); // compression
        }
        let damping = -mm.force() - ret.force(mm.q[0]);
        let err = damping / (1e5 * v * v) - 1.0;
        assert!(err.abs() < 5e-3, "v = {v}: {damping} vs {} ({err:.2e})", 1e5 * v * v);
    }
    m.move_to(-1e-3, 1e-3);
}

#[test]
fn pistons_stay_between_their_stops_4_27() {
    let chambers = vec![
        Chamber { count: 2.0, beta: 2e5, stroke: 0.02, kappa: 0.05, ret: Return::Spring { s0: 2e4, k: 1e6 }, profile: None },
        Chamber { count: 1.0, beta: 5e5, stroke: 0.04, kappa: 0.02, ret: Return::Gas { s0: 5e4, l: 0.2, n: 1.3 }, profile: None },
    ];
    let mut m = member(chambers, 0.03);
    let dt = 1e-5;
    let (mut u, mut at_stops) = (0.0, None);
    let mut last = (0.0, 0.0);
    // Compress past both strokes (2 x 0.02 + 0.04 = 0.08 m), then release.
    for i in 0..10_000 {
        u += 1.0 * dt;
        m.move_to(-u, dt);
        for (q, c) in m.q.iter().zip(&m.p.chambers) {
            assert!(*q >= 0.0 && *q <= c.stroke, "q = {q} outside [0, {}]", c.stroke);
        }
        if at_stops.is_none() && m.q.iter().zip(&m.p.chambers).all(|(q, c)| *q == c.stroke) {
            at_stops = Some(i);
        }
        if i == 9_998 {
            last = (u, -m.force());
        }
    }
    // Beyond the stops only element k and the liquid deform: slope k*.
    assert!(at_stops.is_some_and(|i| i < 9_000), "both chambers reach their stops");
    let slope = (-m.force() - last.1) / (u - last.0);
    let k = m.k_series();
    assert!((slope / k - 1.0).abs() < 1e-6, "slope {slope} vs k* {k}");
    // Release slowly: the return mechanisms push the pistons back, never past 0.
    for _ in 0..200_000 {
        u = (u - 0.5 * dt).max(-0.01);
        m.move_to(-u, dt);
        for q in &m.q {
            assert!(*q >= 0.0);
        }
    }
    assert!(m.q.iter().all(|q| *q == 0.0), "back at 0: {:?}", m.q);
    assert_eq!(m.force(), 0.0);
    // All the work was absorbed (throttling and seal friction) and became heat.
    assert!(m.stored() < 1e-9 * m.work());
    assert!((m.work() - m.dissipated()).abs() < 1e-6 * m.work());
    let heat = m.p.thermal.capacity * (m.oil.temperature - 293.15) + m.oil.heat_lost;
    assert!((heat - m.dissipated()).abs() < 1e-6 * m.dissipated());
}

/// A member with one spring chamber and the after-plunger chamber (4.34), refilled from
/// the reservoir through a non-return valve. The return
/// spring is weak, so that on the way back the chamber's piston (at most
/// √(S_R/β) = 0.012 m/s) lags behind the plunger and chamber O stays unloaded.
fn double_acting(rear_beta: f64) -> Member {
    let ret = Return::Spring { s0: 10.0, k: 100.0 };
    let mut m = member(vec![Chamber { count: 1.0, beta: 1e5, stroke: 1.0, kappa: 0.0, ret, profile: None }], 0.0);
    m.p.rear = Some(Rear { beta_out: rear_beta, beta_in: None, area_ratio: 1.0 });
    m
}

#[test]
fn the_after_plunger_chamber_4_34_resists_extension_with_beta_v_squared() {
    let beta_r = 4e5;
    let dt = 1e-5;
    for v in [0.075f64, 0.15, 0.3, 0.6] {
        let mut m = double_acting(beta_r);
        // Advance 50 mm: the chamber fills through its valve and adds no force.
        let n = (0.05 / v / dt).round() as usize;
        let mut u = 0.0;
        for _ in 0..n {
            u += v * dt;
            m.move_to(-u, dt);
            assert!(m.rear_force() < 1e-6, "no force while advancing: {}", m.rear_force());
            assert!((m.rear - m.plunger()).abs() < 1e-12);
        }
        let damping = -m.force() - m.p.chambers[0].ret.force(m.q[0]);
        assert!((damping / (1e5 * v * v) - 1.0).abs() < 5e-3, "compression at {v}: {damping}");
        // Return at the same rate for 30 mm: the after-plunger liquid is compressed,
        // and the member pulls with beta_rear*v^2 (the coupling force is positive).
        let mut heat = m.dissipated();
        for _ in 0..((0.03 / v / dt).round() as usize) {
            u -= v * dt;
            m.move_to(-u, dt);
            // Heat only grows, up to the first-order error of the reversal sub-step
            // (measured 2e-5 J of 112 J at 0.15 m/s).
            assert!(
                m.dissipated() >= heat - 1e-6 * heat,
                "heat only grows: {} -> {} at u = {u}, S = {}, S_N+1 = {}",
                heat,
                m.dissipated(),
                m.force(),
                m.rear_force()
            );
            heat = m.dissipated();
        }
        // The compressed liquid (strain ε = S/(E·F0), 0.9 % at 0.6 m/s) leaves faster
        // than the capacity shrinks: outflow v·(1 + ε) as x falls at constant strain.
        let tension = m.force();
        let strain = tension / (m.p.modulus(293.15) * m.p.plunger_area);
        let expected = beta_r * (v * (1.0 + strain)).powi(2);
        let err = tension / expected - 1.0;
        println!("v = {v}: extension {tension:.1} N vs {expected:.1} N ({err:.2e}), strain {strain:.2e}");
        assert!(err.abs() < 5e-3, "extension at {v}: {tension} vs {expected} ({err:.2e})");
        assert!((m.rear_force() - tension).abs() < 1e-6 * tension, "S = -S_N+1 while chamber O is unloaded");
        assert!(m.rear >= m.plunger(), "the chamber holds more liquid than its capacity");
        // Energy identity through the extension.
        assert!((m.work() - m.dissipated() - m.stored()).abs() < 1e-9 * m.work().abs().max(1.0));
    }
}

#[test]
fn the_after_plunger_chamber_does_not_depend_on_the_sub_step() {
    let run = |dt: f64| {
        let mut m = double_acting(4e5);
        let t_end = 1.0;
        let n = (t_end / dt).round() as usize;
        let (mut peak_tension, mut peak_compression) = (0.0f64, 0.0f64);
        for i in 1..=n {
            let t = i as f64 * dt;
            m.move_to(-0.025 * (1.0 - (2.0 * std::f64::consts::PI * 2.0 * t).cos()), dt);
            peak_tension = peak_tension.max(m.force());
            peak_compression = peak_compression.max(-m.force());
        }
        (peak_tension, peak_compression, m.dissipated())
    };
    let (a, b) = (run(1e-5), run(1e-6));
    for (x, y) in [(a.0, b.0), (a.1, b.1), (a.2, b.2)] {
        assert!((x / y - 1.0).abs() < 1e-3, "{x} vs {y}");
    }
    assert!(a.0 > 0.0 && a.1 > 0.0, "the member works both ways: {a:?}");
}

#[test]
fn the_channels_beta_follows_the_oil_temperature_through_the_density() {
    // Issue 14: beta_i(T) = beta_i*rho(T)/rho(T_ref), (4.28) with xi constant. A member
    // (no return force, no seal friction) started 50 K above T_ref at a steady rate: its
    // force beta*v^2 is the factor 1/(1 + e*50 K) below the member held at T_ref (the oil
    // barely warms in the short run).
    use railfmu::models::hydraulic::fmu::member as hm;
    let force = |follows: f64| {
        let mut values = hm::META.start_values();
        values[hm::BETA_FOLLOWS_T] = follows;
        // No return force and no seal friction: the force is the channel's beta*v^2.
        for name in ["S_R0_1", "k_R_1", "kappa_1", "kappa_0"] {
            values[hm::META.vr(name).unwrap() as usize] = 0.0;
        }
        let t_hot = values[hm::T_REF] + 50.0;
        let mut m = Member::new(hm::read(&values).unwrap(), t_hot);
        let (v, h) = (0.2, 1e-4);
        for k in 1..=2000 {
            m.move_to(-v * k as f64 * h, h);
        }
        (m.force(), m.oil.temperature - t_hot)
    };
    let ((held, _), (warm, rise)) = (force(0.0), force(1.0));
    let expected = 1.0 / (1.0 + 8.5e-4 * 50.0);
    println!("force ratio {:.5} (expected {expected:.5}), oil rise {rise:.3} K", warm / held);
    assert!(rise < 1.0);
    assert!((warm / held / expected - 1.0).abs() < 2e-3, "{} against {expected}", warm / held);
}

/// A member with one weak spring chamber (resistance `beta_1`) and the after-plunger
/// chamber fed from chamber O (the monograph's (4.34)) through `beta_in`, of area ratio `r`.
fn fed_from_o(r: f64, kappa_0: f64, beta_1: f64, beta_in: f64) -> Member {
    let ret = Return::Spring { s0: 10.0, k: 100.0 };
    let mut m = member(vec![Chamber { count: 1.0, beta: beta_1, stroke: 1.0, kappa: 0.0, ret, profile: None }], kappa_0);
    m.p.rear = Some(Rear { beta_out: 4e5, beta_in: Some(beta_in), area_ratio: r });
    m
}

/// Root of a function rising on [lo, hi], by bisection.
fn rising_root(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn the_after_plunger_chamber_fed_from_chamber_o_shares_the_flow_and_with_a_rod_is_pressurised() {
    // Steady compression at v for 50 mm. The liquid the plunger displaces splits between
    // chamber 1 (β_1 = 1e5) and the after-plunger chamber (β_in = 2e5), whose capacity grows
    // by r·v: its inflow ċ = r·v·(1 + ε) at constant strain ε = σ/(E·F0), chamber 1 takes
    // v − ċ. Then p_O·F0 = S_0 = S_R1 + β_1·(v − ċ)², the rear σ = S_0 − β_in·ċ² (where
    // positive, else the chamber is not full and ċ = √(S_0/β_in)), and
    // S = (1 + κ_0)·(S_0 − r·σ) (4.3). A resistive chamber 1 (the reservoir's valve) and
    // a free channel into the rear: with a rod the rear must be pressurised.
    let (beta_1, beta_in, kappa_0) = (2e6, 5e4, 0.02);
    for r in [1.0, 0.8, 0.5] {
        for v in [0.15f64, 0.6] {
            let mut m = fed_from_o(r, kappa_0, beta_1, beta_in);
            let dt = 1e-5;
            let n = (0.05 / v / dt).round() as usize;
            for i in 1..=n {
                m.move_to(-v * dt * i as f64, dt);
            }
            let s_r1 = m.p.chambers[0].ret.force(m.q[0]);
            let e_f0 = m.p.modulus(293.15) * m.p.plunger_area;
            // The rear chamber compressed: solve for σ, ċ = r·v·(1 + σ/EF0).
            let compressed = |sigma: f64| {
                let c_dot = r * v * (1.0 + sigma / e_f0);
                let s0 = s_r1 + beta_1 * (v - c_dot).powi(2);
                (s0 - beta_in * c_dot * c_dot) - sigma
            };
            let sigma = rising_root(-1e9, 1e9, |s| -compressed(s));
            let (s0, sigma) = if sigma > 0.0 {
                let c_dot = r * v * (1.0 + sigma / e_f0);
                (s_r1 + beta_1 * (v - c_dot).powi(2), sigma)
            } else {
                // Not full: √(S_0/β_in) + √((S_0 − S_R1)/β_1) = v.
                let s0 = rising_root(s_r1, 1e9, |s0| (s0 / beta_in).sqrt() + ((s0 - s_r1) / beta_1).sqrt() - v);
                (s0, 0.0)
            };
            let expected = (1.0 + kappa_0) * (s0 - r * sigma);
            let err = -m.force() / expected - 1.0;
            println!(
                "r {r}, v {v}: S {:.1} N vs {expected:.1} N ({err:.1e}); rear pressure {:.3} MPa vs {:.3} MPa",
                -m.force(),
                m.rear_pressure() / 1e6,
                sigma / m.p.plunger_area / 1e6
            );
            assert!(err.abs() < 2e-3, "r {r}, v {v}: {} vs {expected}", -m.force());
            assert!((m.rear_force() - r * sigma).abs() <= 2e-3 * s0, "rear force {} vs {}", m.rear_force(), r * sigma);
            if r == 1.0 {
                assert_eq!(m.rear_force(), 0.0, "a through rod's chamber takes its liquid without compression");
            } else {
                assert!(m.rear_force() > 0.5 * (1.0 + kappa_0) * s0 * r, "a rod's chamber is pressurised in compression");
            }
            assert!((m.work() - m.dissipated() - m.stored()).abs() < 1e-9 * m.work());
        }
    }
}

#[test]
fn the_after_plunger_chamber_fed_from_chamber_o_resists_the_return_stroke() {
    // Back at v after 50 mm: the chamber's liquid returns to chamber O through β_out and
    // the return spring of chamber 1 (at most √(S_R/β_1) = 0.012 m/s) cannot fill chamber
    // O: it is unloaded, and the member pulls with (1 + κ_0)·r·σ, σ = β_out·(ċ)², the
    // outflow ċ = r·v·(1 + ε) as the capacity shrinks at constant strain.
    let kappa_0 = 0.02;
    for r in [1.0, 0.7] {
        for v in [0.15f64, 0.6] {
            let mut m = fed_from_o(r, kappa_0, 1e5, 2e5);
            let dt = 1e-5;
            let mut u = 0.0;
            for _ in 0..((0.05 / v / dt).round() as usize) {
                u += v * dt;
                m.move_to(-u, dt);
            }
            // The chamber holds about 0.4 of the 50 mm (chamber 1 took the rest): it is
            // compressed once the plunger is back within that, and then pulls.
            for _ in 0..((0.045 / v / dt).round() as usize) {
                u -= v * dt;
                m.move_to(-u, dt);
            }
            let e_f0 = m.p.modulus(293.15) * m.p.plunger_area;
            let sigma = m.rear_pressure() * m.p.plunger_area;
            let expected = (1.0 + kappa_0) * r * 4e5 * (r * v * (1.0 + sigma / e_f0)).powi(2);
            let err = m.force() / expected - 1.0;
            println!("r {r}, v {v}: pull {:.1} N vs {expected:.1} N ({err:.1e})", m.force());
            assert!(err.abs() < 5e-3, "r {r}, v {v}: {} vs {expected}", m.force());
            assert!((m.work() - m.dissipated() - m.stored()).abs() < 1e-9 * m.work().abs());
        }
    }
}

#[test]
fn the_after_plunger_chamber_keeps_the_energy_balance_and_its_results_on_random_paths() {
    // W = E_abs + E_stored to 1e-9 of the work turned over, in both readings and with a
    // rod, on random piecewise-linear paths; the heat falls only by the first-order error
    // of a sub-step where a piston starts or turns (the member without the rear chamber
    // does the same where chamber 1 leaves its friction band; measured up to 1.5e-7 at
    // 1e-5 s, 7.1e-8 at 1e-6 s), bounded here at 1e-6 of
    // the work turned over; 1e-5 s against 1e-6 s sub-steps agree.
    let mut rng = common::suite::Rng(7);
    let mut next = move || rng.next();
    for case in 0..6 {
        let beta_in = if case % 2 == 0 { Some(2e5) } else { None };
        let r = [1.0, 0.6, 0.85][case % 3];
        let knots: Vec<(f64, f64)> = (0..8).map(|_| (0.05 + 0.1 * next(), 0.06 * next())).collect();
        let run = |dt: f64| {
            let ret = Return::Gas { s0: 2e3, l: 0.3, n: 1.3 };
            let mut m = member(vec![Chamber { count: 1.0, beta: 1e5, stroke: 0.07, kappa: 0.03, ret, profile: None }], 0.02);
            m.p.rear = Some(Rear { beta_out: 4e5, beta_in, area_ratio: r });
            let (mut u0, mut turned, mut heat, mut fall) = (0.0, 0.0, 0.0f64, 0.0f64);
            for &(span, u1) in &knots {
                let n = (span / dt).round() as usize;
                for i in 1..=n {
                    let s_before = m.force();
                    let u = u0 + (u1 - u0) * i as f64 / n as f64;
                    m.move_to(-u, dt);
                    turned += 0.5 * (s_before.abs() + m.force().abs()) * ((u1 - u0) / n as f64).abs();
                    fall = fall.max(heat - m.dissipated());
                    heat = m.dissipated();
                }
                u0 = u1;
            }
            let balance = (m.work() - m.dissipated() - m.stored()).abs() / turned;
            (balance, m.dissipated(), fall / turned)
        };
        let (a, b) = (run(1e-5), run(1e-6));
        println!(
            "case {case} ({beta_in:?}, r {r}): balance {:.1e}, E_abs {:.2} / {:.2} J, largest fall of the heat {:.1e} / {:.1e} of the work turned over",
            a.0, a.1, b.1, a.2, b.2
        );
        assert!(a.0 < 1e-9 && b.0 < 1e-9, "case {case}: {} {}", a.0, b.0);
        assert!(a.2 < 1e-6 && b.2 < 1e-6, "case {case}: the heat fell by {:.1e} / {:.1e}", a.2, b.2);
        assert!((a.1 / b.1 - 1.0).abs() < 2e-3, "case {case}: E_abs {} vs {}", a.1, b.1);
    }
}

#[test]
fn a_tabulated_channel_resistance_follows_the_plunger_position() {
    // β_1(x) from a table (the table type of (9.18)): 1e5 at x = 0, 4e5 at 30 mm, 2e5 at
    // 60 mm, held beyond. Driven at a steady rate v the damping force is β(x)·ẋ² wherever
    // the plunger is (ẋ its own rate: it lags v by the series element's share while β
    // changes, ẋ = q̇_1).
    use railfmu::models::beta_table::BetaTable;
    use railfmu::models::hydraulic::chambers::Profile;
    let name = |i: usize| format!("x_{i}");
    let table = BetaTable::new(3, &[0.0, 0.03, 0.06], &[1e5, 4e5, 2e5], 1.0, name, name).unwrap();
    let ret = Return::Spring { s0: 10.0, k: 100.0 };
    let chamber = Chamber { count: 1.0, beta: 1.0, stroke: 1.0, kappa: 0.0, ret, profile: Some(Profile::Table(table)) };
    for v in [0.15f64, 0.6] {
        let mut m = member(vec![chamber.clone()], 0.0);
        let dt = 1e-5;
        let (mut checked, mut q_last) = (0, 0.0);
        for i in 1..=((0.08 / v / dt).round() as usize) {
            m.move_to(-v * dt * i as f64, dt);
            let (x, rate) = (m.plunger(), (m.q[0] - q_last) / dt);
            q_last = m.q[0];
            if i % 500 == 0 && x > 0.002 {
                let damping = -m.force() - m.p.chambers[0].ret.force(m.q[0]);
                let expected = table.value(x) * rate * rate;
                // (the sub-steps' BDF2 end rate differs from Δq/h at second order)
                assert!((damping / expected - 1.0).abs() < 1e-4, "v {v}, x {x}: {damping} vs {expected}");
                assert!((rate / v - 1.0).abs() < 0.02, "the plunger follows the drive within its lag");
                checked += 1;
            }
        }
        assert!(checked >= 5);
    }
}

/// A member with the exact column (4.21)-(4.22) of length 0.3 m and one chamber.
fn exact(chamber: Chamber) -> Member {
    let mut m = member(vec![chamber], 0.0);
    m.p.exact_column = true;
    m.p.liquid_length = 0.3;
    m
}

#[test]
fn the_exact_column_4_22_against_a_hand_computation() {
    // The chamber held (stroke 0): only element k (1e9 N/m) and the column of 0.3 m
    // compress. Chamber O at excess pressure p holds its liquid at V0/(1 + ε(p)), ε of
    // (4.16) written here by hand: ε = ln(1 + 8.2e-3·p)/(8.2e-3·E_ad(0, t)) [p in MPa],
    // E_ad(0, 20 °C) = 1840·(1 − 0.088). The coupling compression for a force S = p·F0 is
    // S/k_k + l·ε/(1 + ε); the member must give back S there. Compared with the linear
    // column (4.25) at the mean pressure p/2 (Ē = E_ad(p/2) + p/2).
    let held = Chamber { count: 1.0, beta: 1e5, stroke: 0.0, kappa: 0.0, ret: Return::Spring { s0: 1e3, k: 1e6 }, profile: None };
    let (f0, l, k_k) = (0.01, 0.3, 1e9);
    let e0 = 1840.0 * (1.0 - 4.4e-3 * 20.0);
    for p_mpa in [10.0f64, 50.0, 100.0, 200.0] {
        let eps = (1.0 + 8.2e-3 * p_mpa).ln() / (8.2e-3 * e0);
        let s = p_mpa * 1e6 * f0;
        let u = s / k_k + l * eps / (1.0 + eps);
        let mut m = exact(held.clone());
        let n = 2000;
        for i in 1..=n {
            m.move_to(-u * i as f64 / n as f64, 1e-4);
        }
        let err = -m.force() / s - 1.0;
        // The linear column at the mean pressure, for comparison.
        let mut lin = member(vec![held.clone()], 0.0);
        lin.p.liquid_length = l;
        lin.p.mean_pressure = 0.5 * p_mpa * 1e6;
        let lin = Member::new(lin.p.clone(), 293.15);
        let s_linear = lin.k_series() * u;
        println!(
            "p {p_mpa} MPa: exact {:.6e} N vs hand {s:.6e} N ({err:.1e}); linear (4.25) at p/2 {:+.2} %",
            -m.force(),
            100.0 * (s_linear / s - 1.0)
        );
        assert!(err.abs() < 1e-9, "p {p_mpa} MPa: {} vs {s}", -m.force());
        // The stored energy: element k's and the column's l·F0·G(p), G = ∫p dε/(1 + ε)²
        // (a fine sum here).
        let steps = 100_000;
        let mut g = 0.0;
        for k in 0..steps {
            let (a, b) = (p_mpa * k as f64 / steps as f64, p_mpa * (k + 1) as f64 / steps as f64);
            let eps_of = |p: f64| (1.0 + 8.2e-3 * p).ln() / (8.2e-3 * e0);
            g += 0.5 * (a + b) * 1e6 * (1.0 / (1.0 + eps_of(a)) - 1.0 / (1.0 + eps_of(b)));
        }
        let stored = 0.5 * s * s / k_k + l * f0 * g;
        assert!((m.stored() / stored - 1.0).abs() < 1e-7, "stored {} vs {stored}", m.stored());
    }
}

#[test]
fn the_exact_column_returns_its_work_and_keeps_the_balance_on_random_paths() {
    // Held chamber: loading to 180 MPa stores the work (the column's G(p) is the integral
    // of its force law: what the trapezoid sum of the work leaves as "absorbed" at the
    // peak is the rule's error), and back returns it. A working chamber on
    // random paths: W = E_abs + E_stored, the heat never falls by more than 1e-6 of the
    // work turned over, 1e-5 s against 1e-6 s sub-steps.
    let held = Chamber { count: 1.0, beta: 1e5, stroke: 0.0, kappa: 0.0, ret: Return::Spring { s0: 1e3, k: 1e6 }, profile: None };
    let mut m = exact(held);
    let u_max = 0.0205;
    let n = 20_000;
    let (mut peak, mut at_peak, mut p_peak) = (0.0f64, 0.0, 0.0);
    for i in (0..=n).chain((0..n).rev()) {
        m.move_to(-u_max * i as f64 / n as f64, 1e-4);
        if m.stored() > peak {
            (peak, at_peak, p_peak) = (m.stored(), m.dissipated(), -m.force() / m.p.plunger_area);
        }
    }
    println!(
        "elastic cycle: peak stored {peak:.3} J at {:.1} MPa, absorbed {at_peak:.3e} J there, {:.3e} J after the return",
        p_peak * 1e-6,
        m.dissipated()
    );
    assert!(peak > 1e3 && at_peak.abs() < 1e-6 * peak && m.dissipated().abs() < 1e-6 * peak, "{at_peak}, {} of {peak}", m.dissipated());
    assert!(m.force().abs() < 1e-6);

    let mut rng = common::suite::Rng(11);
    let mut next = move || rng.next();
    for case in 0..4 {
        let knots: Vec<(f64, f64)> = (0..8).map(|_| (0.02 + 0.08 * next(), 0.08 * next())).collect();
        let run = |dt: f64| {
            let ret = Return::Gas { s0: 2e4, l: 0.3, n: 1.3 };
            let mut m = exact(Chamber { count: 1.0, beta: 3e6, stroke: 0.07, kappa: 0.03, ret, profile: None });
            let (mut u0, mut turned, mut heat, mut fall, mut p_max) = (0.0, 0.0, 0.0f64, 0.0f64, 0.0f64);
            for &(span, u1) in &knots {
                let n = (span / dt).round() as usize;
                for i in 1..=n {
                    let s_before = m.force();
                    m.move_to(-(u0 + (u1 - u0) * i as f64 / n as f64), dt);
                    turned += 0.5 * (s_before.abs() + m.force().abs()) * ((u1 - u0) / n as f64).abs();
                    fall = fall.max(heat - m.dissipated());
                    heat = m.dissipated();
                    p_max = p_max.max(-m.force() / m.p.plunger_area);
                }
                u0 = u1;
            }
            ((m.work() - m.dissipated() - m.stored()).abs() / turned, m.dissipated(), fall / turned, p_max)
        };
        let (a, b) = (run(1e-5), run(1e-6));
        println!(
            "case {case}: balance {:.1e}, E_abs {:.3} / {:.3} J, heat fall {:.1e}, peak pressure {:.1} MPa",
            a.0,
            a.1,
            b.1,
            a.2,
            a.3 * 1e-6
        );
        assert!(a.0 < 1e-9 && b.0 < 1e-9 && a.2 < 1e-6 && b.2 < 1e-6, "case {case}: {a:?} {b:?}");
        assert!((a.1 / b.1 - 1.0).abs() < 2e-3, "case {case}: E_abs {} vs {}", a.1, b.1);
    }
}

#[test]
fn under_error_control_the_after_plunger_chamber_costs_what_its_flow_needs() {
    // The FMU's error control (tolerance 1e-7 m) with the after-plunger chamber in either
    // reading, 1 ms calls through a 1 m/s stroke and back: the sub-steps stay few (a chamber
    // filling freely with the plunger is no error of the step), and the forces are those
    // of 1 us fixed sub-steps.
    for beta_in in [None, Some(2e5)] {
        let run = |tolerance: f64, dt: f64| {
            let mut m = double_acting(4e5);
            m.p.rear = Some(Rear { beta_out: 4e5, beta_in, area_ratio: 0.8 });
            m.p.tolerance = tolerance;
            let n = (0.1 / dt).round() as usize;
            let mut peak: f64 = 0.0;
            for i in 1..=n {
                let t = i as f64 * dt;
                m.move_to(-(0.05 - 0.05 * (std::f64::consts::PI * t / 0.05).cos()) * 0.5, dt);
                peak = peak.max(m.force().abs());
            }
            (peak, m.substeps, m.dissipated())
        };
        let (controlled, fine) = (run(1e-7, 1e-3), run(0.0, 1e-6));
        println!(
            "{beta_in:?}: peak {:.2} N in {} sub-steps (1 us grid {:.2} N), E_abs {:.4} / {:.4} J",
            controlled.0, controlled.1, fine.0, controlled.2, fine.2
        );
        assert!(controlled.1 < 20_000, "{beta_in:?}: {} sub-steps for 100 calls", controlled.1);
        assert!((controlled.0 / fine.0 - 1.0).abs() < 2e-3 && (controlled.2 / fine.2 - 1.0).abs() < 2e-3, "{controlled:?} vs {fine:?}");
    }
}

/// (6.5)'s channel by orifice area: the flow q̇ = μ·f·√(2·|ΔS|/(ρ·F0³)) is the β form
/// ΔS = β·q̇² with β = ρF0³/(2μ²f²), f linear between the table's points; dβ/dx is the
/// derivative of that β (central difference within 1e-6 inside a segment).
#[test]
fn orifice_profile_6_5_is_the_flow_law() {
    use railfmu::models::beta_table::BetaTable;
    use railfmu::models::hydraulic::chambers::Profile;
    let (rho, f0, mu) = (850.0f64, 0.0284f64, 0.7f64);
    let factor = rho * f0.powi(3) / (2.0 * mu * mu);
    let area = BetaTable::new(3, &[0.0, 0.05, 0.1], &[2e-4, 1e-4, 5e-5], 1e-10, |i| format!("q{i}"), |i| format!("f{i}")).unwrap();
    let p = Profile::Orifice { area, factor };
    for x in [0.0, 0.02, 0.05, 0.07, 0.1, 0.2] {
        let f = area.value(x);
        let beta = p.beta(x, true);
        let ds = 0.3e6;
        let rate = mu * f * (2.0 * ds / (rho * f0.powi(3))).sqrt();
        assert!((beta * rate * rate / ds - 1.0).abs() < 1e-12, "x {x}: {beta}");
        assert_eq!(beta, p.beta(x, false), "alike both ways");
        if x > 0.0 && x < 0.1 && x != 0.05 {
            let h = 1e-7;
            let fd = (p.beta(x + h, true) - p.beta(x - h, true)) / (2.0 * h);
            assert!((p.slope(x, true) / fd - 1.0).abs() < 1e-6, "x {x}: {} vs {fd}", p.slope(x, true));
        }
    }
}
