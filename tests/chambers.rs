//! The general multi-chamber member (4.3)-(4.27).

use railfmu::models::hydraulic::chambers::{Chamber, Member, MemberParams, Return};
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
        rear_beta: None,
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

/// A member with one spring chamber and the after-plunger chamber (4.34). The return
/// spring is weak, so that on the way back the chamber's piston (at most
/// √(S_R/β) = 0.012 m/s) lags behind the plunger and chamber O stays unloaded.
fn double_acting(rear_beta: f64) -> Member {
    let ret = Return::Spring { s0: 10.0, k: 100.0 };
    let mut m = member(vec![Chamber { count: 1.0, beta: 1e5, stroke: 1.0, kappa: 0.0, ret, profile: None }], 0.0);
    m.p.rear_beta = Some(rear_beta);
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
