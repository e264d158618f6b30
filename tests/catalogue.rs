//! The catalogue presets: fitted data and calibration table current, every statement
//! within tolerance, and the tabulated characteristic's grasp releases (2.9).

use railfmu::models::friction_gear::catalogue::{
    calibration_markdown, capacity, claims_json, evaluate, fit_all, fitted_source, impact, index, params_of, whole_loading, Claim, FITTED,
    SPECS,
};
use railfmu::models::friction_gear::curve::Curve;
use railfmu::models::friction_gear::gear::GearLaw;
use railfmu::models::friction_gear::physics::{two_car_collision, Branch, Coupling, CouplingParams};
use railfmu::thermal::ThermalParams;

#[test]
fn catalogue_is_current() {
    let fitted = fit_all().unwrap();
    assert_eq!(fitted.as_slice(), FITTED.as_slice(), "re-run `cargo run --release -p railfmu-calibrate`");
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let read = |p: &str| std::fs::read_to_string(root.join(p)).unwrap();
    assert_eq!(read("src/models/friction_gear/catalogue/fitted.rs"), fitted_source(&fitted));
    assert_eq!(read("fmu/CALIBRATION.md"), calibration_markdown(&fitted));
    assert_eq!(read("fmu/catalogue_claims.json"), claims_json());
}

#[test]
fn every_preset_meets_its_statements() {
    for (s, d) in SPECS.iter().zip(FITTED.iter()) {
        for (row, st) in evaluate(s, d).iter().zip(s.statements) {
            // Speeds: one structure stiffness per car class cannot meet the eight-wheel
            // statements closer than about 5 % together (CALIBRATION.md); the energies a
            // booster gear's collisions leave are measured, not fitted (issue 13's ±5 %);
            // the rest are fitted and exact.
            let tol = match st.claim {
                Claim::Collision { .. } | Claim::ClosesAt { .. } => 0.055,
                Claim::CollisionWork { .. } | Claim::AgainstCut { .. } | Claim::SpeedWork { .. } => 0.05,
                _ => 1e-3,
            };
            if let Some(e) = row.error {
                assert!(e.abs() <= tol, "{}: {} ({}): {} vs {}", s.id, row.statement, row.line, row.preset, row.stated);
            }
        }
    }
}

/// The measure of the booster gear's capacity claims: without a booster (a force that
/// does not depend on the rate) each gear's work up to its largest compression in a
/// collision (10.1's W_e) is the area under the quasi-static loading line up to the peak
/// force; PGF-4's booster, on the
/// same friction unit, takes 1.4 times it to the same 2 MN, and none of it
/// quasi-statically.
#[test]
fn a_collision_s_gear_work_to_its_peak_is_the_loading_area_unless_a_booster_adds_to_it() {
    let pf4 = FITTED[index("DraftGear_PF4_RunIn")];
    for speed in [2.0, 2.8, 3.2] {
        let i = impact(&params_of(&pf4), 94.5e3, 94.5e3, speed);
        let area = capacity(&whole_loading(&pf4), i.peak_force);
        assert!((i.gear_work / area - 1.0).abs() < 2e-3, "{speed} m/s: {} J against {area} J", i.gear_work);
    }
    let pgf = FITTED[index("DraftGear_PGF4")];
    assert_eq!((pgf.loading, pgf.n, pgf.eta), (pf4.loading, pf4.n, pf4.eta));
    assert!(pgf.booster_beta > 0.0 && pf4.booster_beta == 0.0);
    let i = impact(&params_of(&pgf), 105e3, 105e3, 3.36);
    let ratio = i.gear_work / capacity(&whole_loading(&pgf), i.peak_force);
    assert!((i.peak_force / 2e6 - 1.0).abs() < 1e-6 && (1.35..1.45).contains(&ratio), "{} N, ratio {ratio}", i.peak_force);
    // Quasi-statically (0.01 m/s into one gear on a stiff structure) it is PF-4.
    let slow = |d| {
        let mut p = params_of(d);
        p.gears[0].count = 1.0;
        p.k_k = 1e12;
        let mut c = Coupling::new(p, 0.0, 293.15);
        for k in 1..=8000 {
            c.move_to(-1e-5 * k as f64, 1e-3);
        }
        c.force()
    };
    let (a, b) = (slow(&pf4), slow(&pgf));
    assert!((b - a).abs() < 1e-3 * a.abs(), "{a} N against {b} N at 80 mm");
}

/// A gear whose loading table grasps at 30 mm and releases to 40 mm (descending
/// segment 30 → 40 mm from 1.0 MN to 0.7 MN).
fn grasping(k_k: f64, beta_k: f64) -> CouplingParams {
    let loading = Curve::new(vec![(0.0, 1e5), (0.03, 1.0e6), (0.04, 0.7e6), (0.09, 1.8e6)]).unwrap();
    let unloading = loading.scaled(0.2);
    CouplingParams::single(
        GearLaw::new(loading, unloading, 2e9).unwrap(),
        1.0,
        k_k,
        beta_k,
        0.0,
        ThermalParams { capacity: 6e4, conductance: 8.0, ambient: 293.15 },
    )
}

#[test]
fn grasp_release_drops_the_force_by_the_table_step_2_9() {
    let p = grasping(1e8, 0.0);
    let mut c = Coupling::new(p.clone(), 0.0, 293.15);
    let (mut q, mut samples) = (0.0, vec![]);
    while c.gear_compression() < 0.08 {
        q -= 1e-5;
        let before = (c.force(), c.gear_compression(), c.work(), c.dissipated(), c.stored());
        c.move_to(q, 1e-3);
        samples.push((before, (-c.force(), c.gear_compression(), c.branch(), c.jumps())));
    }
    assert_eq!(c.jumps(), 1, "one release per pass, no chatter");
    let i = samples.iter().position(|s| s.1 .3 == 1).unwrap();
    let ((f_before, x_before, w0, d0, e0), (f_after, x_after, _, _)) = samples[i];
    eprintln!("release: {:.1} kN at {:.3} mm -> {:.1} kN at {:.3} mm", -f_before * 1e-3, x_before * 1e3, f_after * 1e-3, x_after * 1e3);
    // Just before: on the loading table at its 1.0 MN grasp junction (30 mm).
    assert!((-f_before - 1.0e6).abs() < 2e3 && (x_before - 0.03).abs() < 1e-4);
    // The force drops by the table's step, 1.0 -> 0.7 MN, and the gear slides on at
    // that level into the descending segment (element k is stiff enough to stop it there).
    assert!((f_after - 0.7e6).abs() < 1e-6 * 0.7e6, "force after the release {f_after}");
    assert!(x_after > 0.03 && x_after < 0.04, "{x_after}");
    // It slides at 0.7 MN to the next junction, then follows the next segment of S_l.
    for s in samples.iter().filter(|s| s.1 .3 == 1 && s.1 .1 > x_after && s.1 .1 < 0.0399) {
        assert!((s.1 .0 - 0.7e6).abs() < 1e-6 * 0.7e6 && s.1 .2 == Branch::Loading);
    }
    let later = samples.iter().find(|s| s.1 .2 == Branch::Loading && s.1 .1 > 0.05).unwrap().1;
    let expected = 0.7e6 + (1.8e6 - 0.7e6) / 0.05 * (later.1 - 0.04);
    assert!((later.0 - expected).abs() < 1e-6 * expected);
    // The release dissipates the elastic energy it frees: the balance holds through it.
    let (w1, d1, e1) = (c.work(), c.dissipated(), c.stored());
    assert!(d1 - d0 > 0.0);
    assert!(((w1 - w0) - (d1 - d0) - (e1 - e0)).abs() < 1e-6 * (w1 - w0), "energy balance over the release");
    // A full cycle back to rest: all the work is absorbed.
    let mut q2 = q;
    while q2 < 0.0 {
        q2 = (q2 + 1e-5).min(0.0);
        c.move_to(q2, 1e-3);
    }
    assert!(c.stored() < 1e-9 * c.work());
    assert!((c.work() - c.dissipated()).abs() < 1e-6 * c.work(), "{} vs {}", c.work(), c.dissipated());
}

#[test]
fn own_unloading_table_2_10_is_followed() {
    let loading = Curve::linear(1e5, 2e7, 0.08);
    let unloading = Curve::new(vec![(0.0, 0.0), (0.04, 2e5), (0.08, 6e5)]).unwrap();
    let p = CouplingParams::single(
        GearLaw::new(loading, unloading.clone(), 2e9).unwrap(),
        1.0,
        1e8,
        0.0,
        0.0,
        ThermalParams { capacity: 6e4, conductance: 8.0, ambient: 293.15 },
    );
    let mut c = Coupling::new(p, 0.0, 293.15);
    let mut q = 0.0;
    while c.gear_compression() < 0.07 {
        q -= 1e-5;
        c.move_to(q, 1e-3);
    }
    let mut checked = 0;
    while q < 0.0 {
        q = (q + 1e-5).min(0.0);
        c.move_to(q, 1e-3);
        if c.branch() == Branch::Unloading {
            let x = c.gear_compression();
            assert!((-c.force() - unloading.eval(x)).abs() < 1e-6 * unloading.eval(x).max(1.0));
            checked += 1;
        }
    }
    assert!(checked > 1000);
}

#[test]
fn grasp_release_in_a_collision_does_not_depend_on_the_step() {
    // Two 80 t cars at 2 m/s through a grasping gear, host steps 1 ms and 10 us.
    let run = |h: f64| {
        let mut c = Coupling::new(grasping(1e8, 5e4), 0.0, 293.15);
        let i = two_car_collision(&mut c, 80e3, 2.0, h, ((h / 1e-5).round() as usize).max(1));
        (i.peak_force, i.max_gear, c.jumps())
    };
    let (a, b) = (run(1e-3), run(1e-5));
    eprintln!(
        "1 ms: peak {:.1} kN, x_max {:.2} mm, {} releases; 10 us: {:.1} kN, {:.2} mm, {}",
        a.0 * 1e-3,
        a.1 * 1e3,
        a.2,
        b.0 * 1e-3,
        b.1 * 1e3,
        b.2
    );
    assert!(a.2 == 1 && b.2 == 1, "one release per junction, no chatter: {a:?} {b:?}");
    assert!((a.0 - b.0).abs() < 0.01 * b.0 && (a.1 - b.1).abs() < 0.01 * b.1);
}

/// The table of issue 13's case: a grasp at 30 mm / 1.5 MN released to 1.0 MN at 32 mm.
fn release_case(k_k: f64, pts: Vec<(f64, f64)>) -> CouplingParams {
    let loading = Curve::new(pts).unwrap();
    let unloading = loading.scaled(0.2);
    CouplingParams::single(
        GearLaw::new(loading, unloading, 5e9).unwrap(),
        1.0,
        k_k,
        0.0,
        0.0,
        ThermalParams { capacity: 6e4, conductance: 8.0, ambient: 293.15 },
    )
}

/// Ramps q from 0 to `depth` (negative) in `steps` host steps of 1 ms, each in `sub`
/// equal sub-steps (`sub` = 0: exact stepping); returns the coupling, the trapezoid
/// integral of S dq and its error bound (the force change times the stroke of every
/// sub-step in which a grasp let go: the snap happens at one q inside it).
fn ramp(p: &CouplingParams, depth: f64, steps: usize, sub: usize) -> (Coupling, f64, f64) {
    let mut c = Coupling::new(p.clone(), 0.0, 293.15);
    let (mut integral, mut bound, mut q_old, mut q_at) = (0.0, 0.0, 0.0, 0.0);
    for i in 1..=steps {
        let q = depth * i as f64 / steps as f64;
        let cuts = sub.max(1);
        for j in 1..=cuts {
            let q_to = q_old + (q - q_old) * j as f64 / cuts as f64;
            let (s0, q0, jumps0) = (c.force(), q_at, c.jumps());
            q_at = q_to;
            if sub == 0 {
                c.advance(q_to, 1e-3);
            } else {
                c.move_to(q_to, 1e-3 / cuts as f64);
            }
            integral += 0.5 * (s0 + c.force()) * (q_to - q0);
            if c.jumps() != jumps0 {
                bound += (c.force() - s0).abs() * (q_to - q0).abs();
            }
        }
        q_old = q;
    }
    (c, integral, bound)
}

#[test]
fn a_grasp_reached_exactly_at_a_sub_step_end_lets_go_and_books_its_energy() {
    // Issue 13, item 5: with k_k = 100 MN/m the gear reaches the 30 mm junction at
    // q = -45 mm, the end of step 4500 of a 6000-step ramp to -60 mm.
    let p = release_case(1e8, vec![(0.0, 1e5), (0.03, 1.5e6), (0.032, 1.0e6), (0.09, 3.0e6)]);
    for sub in [0, 10] {
        let (landing, integral, bound) = ramp(&p, -0.06, 6000, sub);
        let (off_grid, ..) = ramp(&p, -0.06, 6007, sub);
        assert_eq!(landing.jumps(), 1, "sub-steps {sub}: the release is counted");
        let w = landing.work();
        assert!((w - landing.dissipated() - landing.stored()).abs() <= 1e-6 * w);
        assert!((w - integral).abs() <= bound + 1e-6 * w, "sub-steps {sub}: W {w} against the integral of S dq {integral} (+- {bound})");
        // Landing on the junction or passing it inside a step: the same work to within
        // one snap's trapezoid (the bug booked 1135 J less).
        assert!((w - off_grid.work()).abs() < 5.0, "sub-steps {sub}: W {w} against {}", off_grid.work());
    }
}

#[test]
fn work_equals_the_integral_of_force_over_random_tables_and_ramps() {
    let mut rng = Rng(0x5eed_1313);

    for case in 0..60 {
        // A rising table with one or two grasps (descending segments).
        let mut pts = vec![(0.0, rng.range(2e4, 3e5))];
        let grasps = 1 + (case % 2);
        for g in 0..grasps {
            let (x, f) = *pts.last().unwrap();
            let top = f + rng.range(3e5, 1.2e6);
            pts.push((x + rng.range(0.01, 0.03), top));
            pts.push((pts.last().unwrap().0 + rng.range(5e-4, 4e-3), top * rng.range(0.5, 0.9)));
            if g + 1 == grasps {
                let (x, f) = *pts.last().unwrap();
                pts.push((x + rng.range(0.02, 0.04), f + rng.range(5e5, 2e6)));
            }
        }
        let stroke = pts.last().unwrap().0;
        let k_k = rng.range(5e7, 1e9);
        let p = release_case(k_k, pts.clone());
        let depth = -(stroke * rng.range(0.6, 0.95) + 2e6 / k_k);
        // Every other case lands exactly on the first junction at the end of a step.
        if case % 2 == 0 {
            let q_j = pts[1].0 + pts[1].1 / k_k;
            let n = (q_j / depth.abs() * 3000.0).round();
            ramp_checks(&p, -q_j * 3000.0 / n, 3000, case);
        } else {
            ramp_checks(&p, depth, 1000 + (rng.next() * 4000.0) as usize, case);
        }
    }
}

fn ramp_checks(p: &CouplingParams, depth: f64, steps: usize, case: usize) {
    for sub in [0, 4] {
        let (c, integral, bound) = ramp(p, depth, steps, sub);
        let w = c.work();
        assert!((w - c.dissipated() - c.stored()).abs() <= 1e-6 * w, "case {case}, sub {sub}: balance");
        assert!((w - integral).abs() <= bound + 1e-6 * w, "case {case}, sub {sub}: W {w} against {integral} (+- {bound})");
    }
}

/// Reproducible numbers in [0, 1) (SplitMix64).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// TsNII-N6 as its preset's FMU parameters give it (two gears, two car sides).
fn tsnii_n6(n_gears: f64, k_k: Option<f64>) -> Coupling {
    use railfmu::models::friction_gear::catalogue::{index, VARIANTS};
    use railfmu::models::friction_gear::tabulated::{params, K_K, N_GEARS};
    let mut values: Vec<f64> = VARIANTS[index("DraftGear_TsNIIN6")].start_values();
    values[railfmu::coupling::Q] = 0.0;
    values[N_GEARS] = n_gears;
    if let Some(k) = k_k {
        values[K_K] = k;
    }
    Coupling::new(params(&values).unwrap(), 0.0, 293.15)
}

#[test]
fn tsnii_n6_springs_act_elastically_and_straighten_first_on_release() {
    // Issue 13 (4), lines 375-386. A +-0.2 mm oscillation at 74 kN, in the spring stage:
    // the secant stiffness is the springs' in series with element k, and no heat.
    let mut c = tsnii_n6(1.0, None);
    let k_spring = 100e3 / 0.034;
    let k_k = c.p.k_k;
    let q74 = -((74e3 - 20e3) / k_spring + 74e3 / k_k);
    for i in 1..=1000 {
        c.move_to(q74 * i as f64 / 1000.0, 1e-3);
    }
    let heat0 = c.friction_work();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..4000 {
        let q = q74 + 2e-4 * (i as f64 * 2.0 * std::f64::consts::PI / 1000.0).sin();
        c.move_to(q, 1e-3);
        if i % 1000 == 250 {
            hi = hi.max(-c.force());
        }
        if i % 1000 == 750 {
            lo = lo.min(-c.force());
        }
    }
    let secant = (hi - lo).abs() / 4e-4;
    let expected = 1.0 / (1.0 / k_spring + 1.0 / k_k);
    println!(
        "secant stiffness {:.3} MN/m, springs with element k {:.3} MN/m; heat {:.2e} J",
        secant * 1e-6,
        expected * 1e-6,
        c.friction_work() - heat0
    );
    assert!((secant / expected - 1.0).abs() < 1e-3, "{secant}");
    assert!(c.friction_work() - heat0 < 1e-6);

    // Full compression and release: the spring part (set 1) straightens before the
    // friction part (set 0) moves back; on a rigid fixture, so that the cycle's work is
    // the gear's.
    let mut c = tsnii_n6(1.0, Some(1e13));
    let whole = railfmu::models::friction_gear::catalogue::whole_loading(
        &FITTED[railfmu::models::friction_gear::catalogue::index("DraftGear_TsNIIN6")],
    );
    let q_full = -(whole.stroke() + 1.4999e6 / c.p.k_k);
    let n = 6000;
    for i in 1..=n {
        c.move_to(q_full * i as f64 / n as f64, 1e-3);
    }
    let (x_f0, x_s0, y_f0, w_peak) = (c.sets[0].x, c.sets[1].x, c.sets[0].y, c.work());
    assert!((x_f0 + x_s0 - whole.stroke()).abs() < 1e-6 && (x_s0 - 0.037).abs() < 1e-6, "at closure: {x_f0} + {x_s0}");
    let (mut spring_first, mut friction_first) = (None, None);
    for i in (0..n).rev() {
        c.move_to(q_full * i as f64 / n as f64, 1e-3);
        if spring_first.is_none() && c.sets[1].x < x_s0 - 1e-6 {
            spring_first = Some(-c.force());
        }
        // The friction part slides back when its wedges' slip y does (its x also
        // follows the stuck line's elastic k_b).
        if friction_first.is_none() && c.sets[0].y < y_f0 - 1e-6 {
            friction_first = Some(-c.force());
        }
    }
    let (fs, ff) = (spring_first.unwrap(), friction_first.unwrap());
    println!("release: the spring part extends below {:.0} kN, the friction part below {:.0} kN", fs * 1e-3, ff * 1e-3);
    assert!(fs > ff, "the spring part straightens first");
    // The whole gear's loop: eta within the stated 70...75 % (line 392); the fitted 0.725
    // less the stuck reversal at the top (k_b: the force falls by S(1 - (1 - eta_f)) at
    // x - y fixed, a triangle the (2.3)-(2.5) loop does not have).
    let eta = c.dissipated() / w_peak;
    let eta_f = FITTED[railfmu::models::friction_gear::catalogue::index("DraftGear_TsNIIN6")].eta;
    let triangle = 0.5 * (1.5e6 * eta_f) * (1.5e6 * eta_f) / 5e9;
    let expected = 0.725 - triangle / w_peak;
    println!("eta of the cycle {eta:.4} (fitted 0.725 less the stuck triangle: {expected:.4}): {:.1} J of {w_peak:.1} J", c.dissipated());
    assert!((0.70..=0.75).contains(&eta) && (eta - expected).abs() < 1e-3, "{eta}");
}
