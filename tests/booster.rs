//! The hydraulic booster of the hydro-friction gears (PGF, H-60/H-100, chapter 1): in
//! parallel with the friction unit, β_h·ẋ² up to the differential valve's S_v, free on
//! release.

mod common;

use common::suite::Rng;
use railfmu::models::friction_gear::catalogue::{index, params_of, FITTED};
use railfmu::models::friction_gear::curve::Curve;
use railfmu::models::friction_gear::gear::GearLaw;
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
        let mut c = pf4_with(Some(Booster { beta, p2: 0.0, valve }));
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
    let (plain, boosted) = (run(None), run(Some(Booster { beta: 4e5, p2: 0.0, valve: 6e5 })));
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
    let booster = Some(Booster { beta: 4e5, p2: 0.0, valve: 6e5 });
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

/// A coupling of a run-in PF-4 with a booster (gear 1) and another catalogue gear
/// (gear 2) in series, one of each, element k without its dashpot: the field test of
/// 10.1 has the test gear against a mass-produced one.
fn booster_against(second: &str, booster: Option<Booster>) -> Coupling {
    let mut p = params_of(&FITTED[index("DraftGear_PF4_RunIn")]);
    let mut other = params_of(&FITTED[index(second)]).gears[0].clone();
    p.gears[0].count = 1.0;
    other.count = 1.0;
    p.gears[0].booster = booster;
    p.gears.push(other);
    p.beta_k = 0.0;
    Coupling::new(p, 0.0, 293.15)
}

#[test]
fn beside_a_second_gear_type_the_booster_shares_the_one_force_of_the_series() {
    // Compressed at a steady input rate: at every 10 us sub-step the second gear's
    // wedges carry the coupling's force, the first gear's friction unit carries it less
    // its booster's β_h·ẋ² (or S_v), and element k carries it too.
    // The part proportional to the friction unit's force ((9.9)'s law) likewise.
    let valve = 6e5;
    for (v, second, beta, p2) in [
        (0.8f64, "DraftGear_Sh2V_RunIn", 4e5, 0.0),
        (2.5, "DraftGear_Sh2V_RunIn", 4e5, 0.0),
        (2.5, "DraftGear_Sh1TM_RunIn", 4e5, 0.0),
        (2.5, "DraftGear_Sh2V_RunIn", 0.0, 0.8),
        (1.5, "DraftGear_Sh2V_RunIn", 1e5, 0.5),
    ] {
        let mut c = booster_against(second, Some(Booster { beta, p2, valve }));
        let dt = 1e-5;
        let (mut q, mut x_last, mut checked) = (0.0, 0.0, 0);
        let (kb0, kb1) = (c.p.gears[0].law.k_b, c.p.gears[1].law.k_b);
        while c.gear_compression() < 0.05 && c.sets[1].x < 0.06 {
            q -= v * dt;
            c.move_to(q, dt);
            let s = -c.force();
            let rate = (c.sets[0].x - x_last) / dt;
            x_last = c.sets[0].x;
            let (g0, g1) = (&c.sets[0], &c.sets[1]);
            let boost = ((beta + p2 * kb0 * (g0.x - g0.y)) * rate * rate).min(valve);
            assert!((kb1 * (g1.x - g1.y) - s).abs() <= 1e-9 * s.max(1.0), "v {v}: gear 2 carries {} N of {s} N", kb1 * (g1.x - g1.y));
            assert!(
                (kb0 * (g0.x - g0.y) + boost - s).abs() <= 1e-6 * s.max(1.0),
                "v {v}: gear 1 {} N + booster {boost} N of {s} N",
                kb0 * (g0.x - g0.y)
            );
            assert!((c.p.k_k * c.structure_deformation().abs() - s).abs() <= 1e-9 * s.max(1.0));
            checked += (boost > 1e3) as usize;
        }
        println!(
            "v {v} m/s against {second}, beta {beta}, p2 {p2}: {checked} sub-steps with the booster at work, gear 1 at {:.1} mm, gear 2 at {:.1} mm",
            c.sets[0].x * 1e3,
            c.sets[1].x * 1e3
        );
        assert!(checked > 100);
    }
}

#[test]
fn the_series_solution_with_a_booster_is_the_one_gear_solution_when_the_rest_is_rigid() {
    // One gear set with its booster: the direct solution of one set, and the series
    // solution (taken when element k can yield) with a yield force never reached agree.
    let run = |plastic: bool| {
        let mut p = params_of(&FITTED[index("DraftGear_PF4_RunIn")]);
        p.gears[0].booster = Some(Booster { beta: 4e5, p2: 0.0, valve: 6e5 });
        if plastic {
            p.plastic = Some(railfmu::models::friction_gear::physics::Plastic { s_s: 1e12, k_ks: 0.1 * p.k_k });
        }
        let mut c = Coupling::new(p, 0.0, 293.15);
        let i = two_car_collision(&mut c, 100e3, 3.0, 1e-4, 10);
        // Then pressed in a few jumps in no time (the booster rigid up to its valve) and
        // steps between them.
        let mut forces = vec![];
        for k in 1..=6 {
            c.move_to(-0.02 * k as f64, if k % 2 == 0 { 0.0 } else { 1e-4 });
            forces.push(c.force());
        }
        (i, c.work(), c.dissipated(), forces)
    };
    let (a, b) = (run(false), run(true));
    for (fa, fb) in a.3.iter().zip(&b.3) {
        assert!((fa - fb).abs() <= 1e-9 * fa.abs().max(1.0), "{fa} N against {fb} N after a jump");
    }
    println!(
        "peak {:.6} / {:.6} MN, gear {:.6} / {:.6} mm",
        a.0.peak_force * 1e-6,
        b.0.peak_force * 1e-6,
        a.0.max_gear * 1e3,
        b.0.max_gear * 1e3
    );
    assert!((a.0.peak_force / b.0.peak_force - 1.0).abs() < 1e-9);
    assert!((a.0.max_gear / b.0.max_gear - 1.0).abs() < 1e-9);
    assert!((a.2 / b.2 - 1.0).abs() < 1e-9 && (a.1 / b.1 - 1.0).abs() < 1e-9);
}

#[test]
fn a_booster_gear_against_a_plain_one_does_the_work_of_its_force_on_random_paths() {
    // Random ramps in and out (steps of 2...50 us, rates up to 4 m/s, a jump in no time
    // now and then, reversals inside the stroke and at closure). Cases 4...7: element k
    // yields at 1.2 MN (6 and 7 without hardening: a flat of the series at the yield
    // force); 8...11: a part proportional to the friction unit's force, with jumps of a
    // rounding's size between the steps (as a host's inputs make at each communication
    // point), 10 and 11 yielding too; 12 and 13: the second gear grasps and lets go (a
    // descending table, (2.9)). W, which the model books as E_abs + E_stored, is checked
    // against the trapezoid of the force over the input path, and the booster's heat is in
    // gear 1's housing.
    let mut rng = Rng(0x5eed_b005);
    for case in 0..14 {
        let valve = if case % 2 == 0 { 6e5 } else { f64::INFINITY };
        let (beta, p2) = if case >= 8 { (rng.range(0.0, 2e5), rng.range(0.2, 2.0)) } else { (rng.range(1e5, 1e6), 0.0) };
        let mut c = booster_against("DraftGear_Sh2V_RunIn", Some(Booster { beta, p2, valve }));
        if (4..8).contains(&case) || (10..12).contains(&case) {
            let k_k = c.p.k_k;
            let k_ks = if (6..8).contains(&case) { 0.0 } else { 0.1 * k_k };
            c.p.plastic = Some(railfmu::models::friction_gear::physics::Plastic { s_s: 1.2e6, k_ks });
        }
        if case >= 12 {
            let loading = Curve::new(vec![(0.0, 1e5), (0.03, 1.0e6), (0.04, 0.7e6), (0.09, 1.8e6)]).unwrap();
            let unloading = loading.scaled(0.2);
            c.p.gears[1].law = GearLaw::new(loading, unloading, 2e9).unwrap();
            c = Coupling::new(c.p.clone(), 0.0, 293.15);
        }
        let (mut q, mut turned, mut trapezoid, mut worst) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        let mut at = 0.0f64;
        let mut step = |c: &mut Coupling, to: f64, dt: f64, turned: &mut f64, trapezoid: &mut f64| {
            let (s0, w0) = (c.force(), c.work());
            c.move_to(to, dt);
            *trapezoid += 0.5 * (s0 + c.force()) * (to - at);
            *turned += (c.work() - w0).abs();
            at = to;
        };
        for _ in 0..40 {
            let target = -rng.range(0.0, 0.24);
            let rate = rng.range(0.05, 4.0);
            while (q - target).abs() > 1e-12 {
                let dt = rng.range(2e-6, 5e-5);
                q = if q > target { (q - rate * dt).max(target) } else { (q + rate * dt).min(target) };
                step(&mut c, q, if rng.next() < 0.05 { 0.0 } else { dt }, &mut turned, &mut trapezoid);
                if case >= 8 && rng.next() < 0.3 {
                    step(&mut c, q * (1.0 + 1e-15 * rng.range(-1.0, 1.0)), 0.0, &mut turned, &mut trapezoid);
                }
                assert!(c.work().is_finite() && c.stored().is_finite(), "case {case}: W = {}", c.work());
            }
            worst = worst.max((c.work() - trapezoid).abs() / turned.max(1.0));
        }
        let one_gear = c.sets[0].friction / c.p.gears[0].count;
        let h = c.housing();
        let housing_heat = c.p.gears[0].thermal.capacity * (h.temperature - 293.15) + h.heat_lost;
        assert!((housing_heat - one_gear).abs() < 1e-9 * one_gear, "{housing_heat} vs {one_gear}");
        println!(
            "case {case}: {:.1} kJ turned over, W against the trapezoid {worst:.2e} of it, gear 1 heat {:.1} kJ, gear 2 {:.1} kJ, residual {:?}, {} grasp releases",
            turned * 1e-3,
            one_gear * 1e-3,
            c.sets[1].friction * 1e-3,
            c.residual(),
            c.jumps()
        );
        assert!(worst < WORK_TOLERANCE, "case {case}: W is {worst:.2e} of the work turned over off the trapezoid of the force");
        assert!(case < 12 || c.jumps() > 0, "case {case}: the second gear never let go");
    }
}

/// How far W may lie from the trapezoid of the force over random paths of sub-steps up
/// to 50 us, relative to the work turned over: the trapezoid's own error and the
/// booster's first-order heat (backward Euler).
/// (At most 1.6e-4 measured.)
const WORK_TOLERANCE: f64 = 1e-3;

#[test]
fn a_preload_compresses_a_booster_gear_quasi_statically() {
    // The start offset is a preload applied before the start: quasi-static, so the
    // booster (rigid in no time) does not hold the gear; PGF-4 starts as PF-4 does.
    let start = |booster: Option<Booster>| {
        let mut p = params_of(&FITTED[index("DraftGear_PF4_RunIn")]);
        p.gears[0].booster = booster;
        let c = Coupling::new(p, -0.06, 293.15);
        (c.force(), c.gear_compression())
    };
    let (plain, boosted) = (start(None), start(Some(Booster { beta: 4e5, p2: 0.5, valve: f64::INFINITY })));
    println!(
        "preload of 60 mm: {:.1} kN at {:.2} mm / {:.1} kN at {:.2} mm",
        plain.0 * 1e-3,
        plain.1 * 1e3,
        boosted.0 * 1e-3,
        boosted.1 * 1e3
    );
    assert!(plain.1 > 0.01 && plain == boosted);
}

#[test]
fn a_booster_does_the_work_of_its_force_where_the_force_changes_sign_inside_a_sub_step() {
    // Driven from 50 mm of compression to 50 mm of tension and back at 3 m/s in 50 us
    // sub-steps, no slack: the force passes zero inside sub-steps, and the side that
    // loads from rest has its booster from rest there. W (booked as E_abs + E_stored)
    // against the trapezoid of the force, within 1e-3 of the work turned over.
    for p2 in [0.0, 0.8] {
        let mut c = booster_against("DraftGear_Sh2V_RunIn", Some(Booster { beta: 6e5, p2, valve: f64::INFINITY }));
        let dt = 5e-5;
        let (mut q, mut turned, mut trapezoid, mut flips) = (0.0f64, 0.0f64, 0.0f64, 0);
        for k in 0..4000 {
            let sign = if (k / 700) % 2 == 0 { -1.0 } else { 1.0 };
            let to = (q + sign * 3.0 * dt).clamp(-0.05, 0.05);
            let (s0, w0) = (c.force(), c.work());
            c.move_to(to, dt);
            trapezoid += 0.5 * (s0 + c.force()) * (to - q);
            turned += (c.work() - w0).abs();
            flips += (s0 * c.force() < 0.0) as usize;
            q = to;
        }
        let off = (c.work() - trapezoid).abs() / turned;
        println!("p2 {p2}: {flips} sign changes inside a sub-step, W off the trapezoid by {off:.2e} of {:.1} kJ", turned * 1e-3);
        assert!(flips >= 4 && off < WORK_TOLERANCE, "p2 {p2}: {flips} flips, {off:.2e}");
    }
}
