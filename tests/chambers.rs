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
        thermal: ThermalParams { capacity: 1e4, conductance: 5.0, ambient: 293.15 },
    };
    Member::new(p, 293.15)
}

#[test]
fn one_chamber_with_a_spring_and_a_fixed_port_is_the_quadratic_damper() {
    let ret = Return::Spring { s0: 0.0, k: 1e4 };
    let mut m = member(vec![Chamber { count: 1.0, beta: 1e5, stroke: 1.0, kappa: 0.0, ret }], 0.0);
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
        Chamber { count: 2.0, beta: 2e5, stroke: 0.02, kappa: 0.05, ret: Return::Spring { s0: 2e4, k: 1e6 } },
        Chamber { count: 1.0, beta: 5e5, stroke: 0.04, kappa: 0.02, ret: Return::Gas { s0: 5e4, l: 0.2, n: 1.3 } },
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
