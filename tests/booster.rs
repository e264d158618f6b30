//! The hydraulic booster of the hydro-friction gears (PGF, H-60/H-100, chapter 1): in
//! parallel with the friction unit, β_h·ẋ² up to the differential valve's S_v, free on
//! release.

use railfmu::models::friction_gear::catalogue::{index, params_of, FITTED};
use railfmu::models::friction_gear::physics::{two_car_collision, Booster, Coupling};

/// One run-in PF-4 (the friction gear PGF is built on) without a dashpot in element k,
/// with a booster.
fn pf4_with(booster: Option<Booster>) -> Coupling {
    let mut p = params_of(&FITTED[index("DraftGear_PF4_RunIn")]);
    p.beta_k = 0.0;
    p.gears[0].count = 1.0;
    p.gears[0].booster = booster;
    Coupling::new(p, 0.0, 293.15)
}

/// The friction unit's own force: the gear's wedge elasticity k_b·(x − y).
fn friction_force(c: &Coupling) -> f64 {
    c.p.gears[0].law.k_b * (c.sets[0].x - c.sets[0].y)
}

#[test]
fn the_booster_resists_the_compression_rate_up_to_its_valve_and_not_the_release() {
    // Compressed at a steady input rate v for 40 mm on a 10 us grid: the booster takes
    // the coupling force less the friction unit's, β_h·ẋ² with the gear's own rate ẋ
    // (its valve shut) or S_v (open); on the way back it takes nothing.
    let (beta, valve) = (4e5, 6e5);
    for v in [0.2f64, 0.8, 1.5, 3.0] {
        let mut c = pf4_with(Some(Booster { beta, valve }));
        let dt = 1e-5;
        let (mut q, mut x_last, mut checked) = (0.0, 0.0, 0);
        while c.gear_compression() < 0.04 {
            q -= v * dt;
            c.move_to(q, dt);
            let rate = (c.sets[0].x - x_last) / dt;
            x_last = c.sets[0].x;
            if c.gear_compression() > 0.005 {
                let boost = -c.force() - friction_force(&c);
                let expected = (beta * rate * rate).min(valve);
                assert!((boost - expected).abs() <= 1e-6 * expected.max(1.0), "v {v}: booster {boost} N vs {expected} N");
                checked += 1;
            }
        }
        let boost = -c.force() - friction_force(&c);
        println!(
            "v {v} m/s: booster {:.1} kN ({}), {checked} sub-steps checked",
            boost * 1e-3,
            if boost >= valve { "valve open" } else { "valve shut" }
        );
        assert!(checked > 100);
        // Released: once the gear moves outwards its booster carries nothing (while the
        // booster's rate dies away after the turn it still does).
        let mut outwards = 0;
        for _ in 0..2000 {
            q += v * dt;
            let x_before = c.sets[0].x;
            c.move_to(q, dt);
            if c.force() < 0.0 && c.sets[0].x < x_before {
                assert!((-c.force() - friction_force(&c)).abs() <= 1e-6 * -c.force(), "no booster force on release");
                outwards += 1;
            }
        }
        assert!(outwards > 100, "the gear returned: {outwards}");
    }
}

#[test]
fn quasi_statically_the_booster_gear_is_the_friction_gear() {
    // 1 mm/s to 2 MN: the booster's β_h·v² = 0.4 N is nothing beside the friction unit.
    let run = |booster: Option<Booster>| {
        let mut c = pf4_with(booster);
        let mut q = 0.0;
        while -c.force() < 2e6 {
            q -= 1e-6;
            c.advance(q, 1e-3);
        }
        (q, c.dissipated())
    };
    let (plain, boosted) = (run(None), run(Some(Booster { beta: 4e5, valve: 6e5 })));
    println!(
        "2 MN at q {:.4} mm (plain) / {:.4} mm (booster); absorbed {:.1} / {:.1} J",
        plain.0 * 1e3,
        boosted.0 * 1e3,
        plain.1,
        boosted.1
    );
    assert!((plain.0 - boosted.0).abs() < 2e-6 && (plain.1 - boosted.1).abs() < 1e-3 * plain.1);
}

#[test]
fn a_collision_with_boosters_balances_its_energy_and_absorbs_more() {
    // Two 100 t cars at 2.5 m/s through one coupling of two gears: W = E_abs + E_stored,
    // the booster's heat in the housings (E_abs counts it), a lower speed for the same
    // energy than the plain gear, and 1e-5 s against 2e-6 s sub-steps.
    let with = |booster: Option<Booster>, h: f64| {
        let mut p = params_of(&FITTED[index("DraftGear_PF4_RunIn")]);
        for g in &mut p.gears {
            g.booster = booster;
        }
        let mut c = Coupling::new(p, 0.0, 293.15);
        let impact = two_car_collision(&mut c, 100e3, 2.5, h, 1);
        (impact, c)
    };
    let booster = Some(Booster { beta: 4e5, valve: 6e5 });
    let ((plain, _), (a, ca), (b, _)) = (with(None, 1e-5), with(booster, 1e-5), with(booster, 2e-6));
    println!(
        "peak force {:.3} MN plain, {:.4} / {:.4} MN with boosters; largest gear compression {:.2} / {:.2} mm",
        plain.peak_force * 1e-6,
        a.peak_force * 1e-6,
        b.peak_force * 1e-6,
        plain.max_gear * 1e3,
        a.max_gear * 1e3
    );
    assert!((ca.work() - ca.dissipated() - ca.stored()).abs() < 1e-9 * ca.work().abs());
    // One gear's housing holds its friction and booster heat.
    let one_gear = ca.sets[0].friction / ca.p.gears[0].count;
    let h = ca.housing();
    let housing_heat = ca.p.gears[0].thermal.capacity * (h.temperature - 293.15) + h.heat_lost;
    assert!((housing_heat - one_gear).abs() < 1e-9 * one_gear, "{housing_heat} vs {one_gear}");
    assert!(a.max_gear < plain.max_gear, "the boosters take energy the friction alone would have needed stroke for");
    assert!((a.peak_force / b.peak_force - 1.0).abs() < 5e-3, "{} vs {}", a.peak_force, b.peak_force);
}
