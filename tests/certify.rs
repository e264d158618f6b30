//! The certification bench (monograph 10.1) on the packaged FMUs.

mod common;

use railfmu::certify;
use railfmu::models::friction_gear::catalogue::{index, params_of, speed_for_force, FITTED};

use common::device;

#[test]
fn static_test_of_a_linear_friction_gear_gives_the_closed_form_figures() {
    let mut d = device("FrictionDraftGear");
    // A known gear: S0 = 150 kN, k = 25 MN/m, eta = 0.7, 80 mm; a rigid stuck branch.
    for (n, v) in [("S_0l", 150e3), ("k_gear", 25e6), ("eta", 0.7), ("stroke", 0.08), ("k_b", 1e12)] {
        d.set(n, v).unwrap();
    }
    let p = certify::static_test::StaticTest { hold_time: 60.0, ..Default::default() };
    let r = certify::static_test::run(&mut d, &p, &()).unwrap();
    let (s0, k, eta, st) = (150e3, 25e6, 0.7, 0.08);
    let w_a = (s0 + 0.5 * k * st) * st;
    for (key, expected) in [("P0", s0), ("P_st_max", s0 + k * st), ("W_st", w_a), ("W_B", (1.0 - eta) * w_a), ("eta", eta)] {
        let got = r.get(key).unwrap();
        println!("{key}: {got:.6e} vs {expected:.6e} ({:+.3e})", got / expected - 1.0);
        assert!((got / expected - 1.0).abs() < 5e-3, "{key}: {got} vs {expected}");
    }
    // A friction gear does not creep under the held force.
    assert!(r.get("stroke_change").unwrap().abs() < 1e-6);
}

#[test]
fn drop_hammer_energy_bookkeeping_closes() {
    let mut d = device("DraftGear_Sh2V_AsDelivered");
    let p = certify::drop_hammer::DropHammer { max_cycles: 3, ..Default::default() };
    let r = certify::drop_hammer::run(&mut d, &p, &()).unwrap();
    for k in
        ["H_close", "E0", "P_close", "balance_close", "balance_worst", "cycles", "run_in_after", "E_cycle", "drops", "duration", "pauses"]
    {
        println!("{k}: {:.6e}", r.get(k).unwrap());
    }
    // E = (H + St)·G against the FMU's absorbed and stored energies.
    assert!(r.get("balance_worst").unwrap() < 5e-3);
    // As delivered, the preset's 25 kJ: the closing drop lies within one 0.02 m step above it.
    let e0 = r.get("E0").unwrap();
    assert!((25e3 * 0.995..=25e3 + 0.02 * 126.2e3 * 1.01).contains(&e0), "E0 = {e0}");
    assert_eq!(r.get("run_in_after"), Some(3.0), "a gear without wear is run in after three cycles");
}

fn collision(id: &str, masses: f64) -> certify::Report {
    let (mut reference, mut test) = (device("DraftGear_Sh2V_RunIn"), device(id));
    let p = certify::collision::CarCollision { hammer_mass: masses, test_mass: masses, ..Default::default() };
    certify::collision::run(&mut reference, &mut test, &p, &()).unwrap()
}

#[test]
fn car_collision_of_two_sh2v_gears() {
    let r = collision("DraftGear_Sh2V_RunIn", 100e3);
    for k in ["E_n", "V_n", "E_m", "V_m", "P_kd", "impacts", "balance_worst"] {
        println!("{k}: {:.6e}", r.get(k).unwrap());
    }
    let t = r.table("impacts").unwrap();
    for row in &t.rows {
        println!("{row:?}");
    }
    // W(P_max) is monotone.
    let (p, w) = (t.column("P_max [N]").unwrap(), t.column("W_a [J]").unwrap());
    assert!(p.windows(2).all(|x| x[1] > x[0]) && w.windows(2).all(|x| x[1] > x[0]));
    // Nominal capacity against the quasi-static 60 kJ at 2 MN of the preset.
    let e_n = r.get("E_n").unwrap();
    assert!((e_n / 60e3 - 1.0).abs() < 0.10, "E_n = {e_n}");
    assert!(r.get("balance_worst").unwrap() < 1e-3);
}

#[test]
fn car_collision_speed_at_2_mn_matches_the_catalogue_calibration() {
    // Issue 13 (3): the calibration runs one FMU with both gears (n_gears = 2, element k
    // two car sides in series); the bench gives each car its own FMU (n_gears = 1, one
    // car side each) in series through the coupler heads. With k_k per car side both
    // see the same structure, and no parameter needs changing.
    let p = params_of(&FITTED[index("DraftGear_Sh2V_RunIn")]);
    let v_coupling = speed_for_force(&p, 85e3, 2e6);
    let r = collision("DraftGear_Sh2V_RunIn", 85e3);
    let v_n = r.get("V_n").unwrap();
    println!("V_n = {v_n:.4} m/s split per car, {v_coupling:.4} m/s as one coupling FMU (85 t cars)");
    // The 500 kg of coupler heads between the two FMUs is all that differs.
    assert!((v_n / v_coupling - 1.0).abs() < 0.005, "V_n = {v_n}, one coupling {v_coupling}");
}

#[test]
fn endurance_programme_scaled_down() {
    let mut d = device("DraftGear_Sh2V_RunIn");
    let p = certify::endurance::Endurance { scale: 0.02, ..Default::default() };
    let r = certify::endurance::run(&mut d, &p, &()).unwrap();
    for k in ["E_n", "loadings", "total_energy", "duration", "pauses", "P_before", "P_after", "P_change", "T_max", "T_end"] {
        println!("{k}: {:.6e}", r.get(k).unwrap());
    }
    // E_n from the static loading line at 2 MN: the preset's 60 kJ.
    assert!((r.get("E_n").unwrap() / 60e3 - 1.0).abs() < 2e-3);
    // The energy programme: sum of the loadings' targets, each met within one step.
    let expected = 3.0 * (60.0 * 0.25 + 24.0 * 0.5 + 4.0 * 0.85) * r.get("E_n").unwrap();
    assert!((r.get("total_energy").unwrap() / expected - 1.0).abs() < 0.01);
    // Issue 15 (6): no sliding 30-minute window holds more than 600 kJ (line 2727) and no
    // hour more than 800 kJ (line 2779), each loading counted at its end.
    let log = r.traces.iter().find(|t| t.name == "loadings").unwrap();
    let (t, e) = (log.column("time [s]").unwrap(), log.column("energy [J]").unwrap());
    for (limit, window) in [(600e3, 1800.0), (800e3, 3600.0)] {
        let worst = (0..t.len()).map(|i| (i..t.len()).take_while(|&j| t[j] < t[i] + window).map(|j| e[j]).sum::<f64>()).fold(0.0, f64::max);
        println!("worst {} min window: {:.1} kJ (limit {:.0} kJ)", window / 60.0, worst * 1e-3, limit * 1e-3);
        assert!(worst <= limit * (1.0 + 1e-9), "{worst} J in {window} s");
    }
    assert!(r.get("P_change").unwrap().abs() < 1e-6, "a gear without wear keeps its closing force");
    // A scaled programme closes no loading: its verdict stands.
    assert_eq!(r.passed(), Some(true), "{:?}", r.verdicts);
    assert!(r.get("T_max").unwrap() > 293.15, "the gear heats");
}

#[test]
fn fmu_errors_end_the_procedure_with_the_fmus_message() {
    let d = device("FrictionDraftGear");
    let mut rig = certify::Rig::new(&d, "errors").unwrap();
    rig.step(0.0, -0.01, 1e-3).unwrap();
    let e = rig.step(f64::NAN, 0.0, 1e-3).unwrap_err();
    assert!(e.contains("fmi2SetReal returned Error") && e.contains("NaN"), "{e}");
    let e = rig.step(0.0, 0.0, -1.0).unwrap_err();
    assert!(e.contains("fmi2DoStep"), "{e}");
    // An FMU with neither the coupling interface nor an inclined damper's fixing points
    // is refused before anything runs, naming both; an inclined damper is driven at its
    // fixing points.
    let e = certify::Rig::new(&device("WedgeSpringSet3D"), "x").err().unwrap();
    assert!(e.contains("missing Real input `q`") && e.contains("input `v`") && e.contains("Delta, Delta_dot, S_z"), "{e}");
    assert!(certify::Rig::new(&device("InclinedDamper"), "x").is_ok());
}

/// Chapter 6 names the GA-500's slow return as its second weakness: the collision report
/// gives, per impact, the time from the test gear's largest stroke until it is back
/// within 1 mm of rest (its own `x_gear`, which goes on after the cars part). Measured at
/// 1.5 m/s: the GA-500 0.43 s, the run-in Sh-2-V friction gear 0.31 s (its unloading
/// branch, a fifth of the stiffening loading line, pushes the cars apart slowly).
#[test]
fn collision_report_gives_the_return_time() {
    let reference = device("DraftGear_Sh2V_RunIn");
    let p = certify::collision::CarCollision::default();
    let back = |id: &str| certify::collision::impact(&reference, &device(id), &p, None, 1.5, false, None).unwrap().0;
    let (gas, friction) = (back("HydroGasGear_GA500"), back("DraftGear_Sh2V_RunIn"));
    println!(
        "return to 1 mm: GA-500 {:.3} s (stroke {:.1} mm, impact over after {:.3} s), Sh-2-V {:.3} s",
        gas.return_time,
        gas.stroke_test * 1e3,
        gas.duration,
        friction.return_time
    );
    assert!(gas.return_time > 0.2 && gas.return_time < 3.0, "{}", gas.return_time);
    assert!(friction.return_time < 0.8 * gas.return_time, "{}", friction.return_time);
}

fn collision_with(id: &str, p: certify::collision::CarCollision) -> Result<certify::Report, String> {
    let (mut reference, mut test) = (device("DraftGear_Sh2V_RunIn"), device(id));
    certify::collision::run(&mut reference, &mut test, &p, &())
}

#[test]
fn collision_figures_are_found_between_impacts_not_on_the_speed_grid() {
    // Issue 15 (5): V_n and V_m by bisection between the impacts that bracket them.
    let coarse = collision_with("DraftGear_PMK110A_RunIn", certify::collision::CarCollision::default()).unwrap();
    let fine = collision_with(
        "DraftGear_PMK110A_RunIn",
        certify::collision::CarCollision { v_step: Some(0.05), max_impacts: 100, ..Default::default() },
    )
    .unwrap();
    for k in ["V_n", "V_m", "E_n", "E_m"] {
        let (a, b) = (coarse.get(k).unwrap(), fine.get(k).unwrap());
        println!("{k}: {a:.5} on the 0.27 m/s grid, {b:.5} on the 0.05 m/s grid");
        assert!((a / b - 1.0).abs() < 1e-3, "{k}: {a} against {b}");
    }
    // The nominal capacity is the quasi-static 77.5 kJ at 2 MN of the preset.
    assert!((fine.get("E_n").unwrap() / 77.5e3 - 1.0).abs() < 5e-3);
}

#[test]
fn the_collision_test_runs_an_as_delivered_gear_in_first() {
    // Line 2785: spring-friction gears are run in with not less than 0.5 MJ before the
    // collisions. Sh-2-V as delivered (about 25 kJ, closing below 2 MN) is then within a
    // few per cent of the run-in preset; without it, it stays as delivered.
    use certify::collision::CarCollision;
    let run_in = collision_with("DraftGear_Sh2V_RunIn", CarCollision::default()).unwrap();
    assert!(run_in.get("run_in_energy").is_none(), "a gear that does not run in is not run in");
    let delivered = collision_with("DraftGear_Sh2V_AsDelivered", CarCollision::default()).unwrap();
    let introduced = delivered.get("run_in_energy").unwrap();
    assert!((0.5e6..0.6e6).contains(&introduced), "{introduced}");
    for k in ["E_n", "V_n", "E_m", "V_m"] {
        let (a, b) = (delivered.get(k).unwrap(), run_in.get(k).unwrap());
        println!("{k}: {a:.4} after {:.3} MJ of running-in, {b:.4} of the run-in preset", introduced * 1e-6);
        assert!((a / b - 1.0).abs() < 0.05, "{k}: {a} against {b}");
    }
    let fresh = collision_with("DraftGear_Sh2V_AsDelivered", CarCollision { run_in: 0.0, ..Default::default() }).unwrap();
    assert!(fresh.get("E_n").unwrap().is_nan() && (fresh.get("E_m").unwrap() / 25e3 - 1.0).abs() < 0.05);
    let e = collision_with("DraftGear_Sh2V_AsDelivered", CarCollision { run_in: -1.0, ..Default::default() }).unwrap_err();
    assert!(e.contains("--run-in"), "{e}");
}

#[test]
fn a_gear_that_closes_below_2_mn_has_no_nominal_figures() {
    // Issue 15 (1): R-2P (dynamic) closes under 0.96 MN; E_n and V_n are not determined,
    // with the reason, instead of V_n > V_m.
    let r = collision_with("DraftGear_R2P_Dynamic", certify::collision::CarCollision::default()).unwrap();
    assert!(r.get("V_n").unwrap().is_nan() && r.get("E_n").unwrap().is_nan());
    let f = r.figures.iter().find(|f| f.key == "V_n").unwrap();
    assert!(f.reason.contains("closes") && f.reason.contains("before the 2 MN"), "{}", f.reason);
    assert!(r.get("V_m").unwrap() > 0.0 && r.get("P_kd").unwrap() < 2e6);
}

#[test]
fn a_campaign_that_never_reaches_its_force_is_refused() {
    // Issue 15 (8): two impacts from 0.83 m/s in steps of 0.27 m/s stay far below 3 MN.
    let e = collision_with("DraftGear_Sh2V_RunIn", certify::collision::CarCollision { max_impacts: 2, ..Default::default() }).unwrap_err();
    assert!(e.contains("not completed") && e.contains("--max-impacts"), "{e}");
    let e =
        collision_with("DraftGear_Sh2V_RunIn", certify::collision::CarCollision { v_start: f64::NAN, ..Default::default() }).unwrap_err();
    assert!(e.contains("--v-start = NaN"), "{e}");
}

#[test]
fn a_drop_hammer_series_measures_its_capacity_or_refuses() {
    // Issue 15 (4): TsNII-N6 closes under the first drop from 0.7 x 30 kJ; the series
    // starts lower, so E0 is a measurement (not 0.7 x the rated 30 kJ) and lies within
    // one 0.02 m step above the preset's 19.5 kJ at closure.
    let mut d = device("DraftGear_TsNIIN6");
    let r = certify::drop_hammer::run(&mut d, &certify::drop_hammer::DropHammer { max_cycles: 3, ..Default::default() }, &()).unwrap();
    let e0 = r.get("E0").unwrap();
    println!("TsNII-N6: E0 {:.3} kJ, W_a of the closing drop {:.3} kJ", e0 * 1e-3, r.get("W_a_close").unwrap() * 1e-3);
    assert!(r.notes.iter().any(|n| n.contains("closed the gear")));
    assert!((19.5e3..19.5e3 + 0.02 * 126.2e3 + 0.06 * 126.2e3).contains(&e0), "{e0}");
    assert!((e0 / 21e3 - 1.0).abs() > 1e-3, "not the 0.7 x 30 kJ start");
    let mut d = device("DraftGear_Sh2V_AsDelivered");
    for (rated, words) in [(1e9, "5546.7 m"), (-1e5, "must be a finite number > 0")] {
        let p = certify::drop_hammer::DropHammer { rated_energy: rated, ..Default::default() };
        let e = certify::drop_hammer::run(&mut d, &p, &()).unwrap_err();
        assert!(e.contains(words), "{e}");
    }
    let e = certify::drop_hammer::run(&mut d, &certify::drop_hammer::DropHammer { step: 0.01, ..Default::default() }, &()).unwrap_err();
    assert!(e.contains("unstable"), "{e}");
}

#[test]
fn an_endurance_programme_the_gear_cannot_take_gets_no_verdict() {
    // Issue 15 (7): E_n far above the gear's capacity closes every loading.
    let mut d = device("DraftGear_Sh2V_RunIn");
    let p = certify::endurance::Endurance { scale: 0.01, nominal_energy: Some(1e9), ..Default::default() };
    let r = certify::endurance::run(&mut d, &p, &()).unwrap();
    assert!(r.get("closed_loadings").unwrap() > 0.0);
    assert!(r.no_verdict.iter().any(|n| n.contains("closed the gear")), "{:?}", r.no_verdict);
    assert_eq!(r.passed(), None);
    assert!(r.markdown().contains("## Verdict: none") && r.markdown().contains("No verdict: "));
    for (p, words) in [
        (certify::endurance::Endurance { nominal_energy: Some(-1.0), ..Default::default() }, "--nominal-energy = -1"),
        (certify::endurance::Endurance { rate: 5.0, ..Default::default() }, "--rate = 5"),
    ] {
        let e = certify::endurance::run(&mut d, &p, &()).unwrap_err();
        assert!(e.contains(words), "{e}");
    }
}

#[test]
fn the_static_test_refuses_a_held_time_that_is_not_a_time() {
    // Issue 15 (10): --hold -5 or nan.
    let mut d = device("DraftGear_Sh2V_RunIn");
    for t in [-5.0, f64::NAN] {
        let p = certify::static_test::StaticTest { hold_time: t, ..Default::default() };
        let e = certify::static_test::run(&mut d, &p, &()).unwrap_err();
        assert!(e.starts_with("--hold = "), "{e}");
    }
}

#[test]
fn each_procedure_refuses_a_device_of_another_kind() {
    // Issue 15 (9): from the device kind each FMU declares in its model description.
    use certify::{damper, damper_rig, drop_hammer, endurance, static_test};
    let damper_fmu = || device("HydraulicDamper");
    let e = static_test::run(&mut damper_fmu(), &static_test::StaticTest { stroke: Some(0.1), ..Default::default() }, &()).unwrap_err();
    assert!(e.contains("declares itself a damper") && e.contains("static test") && e.contains("needs a draft gear"), "{e}");
    let e = drop_hammer::run(&mut damper_fmu(), &Default::default(), &()).unwrap_err();
    assert!(e.contains("declares itself a damper") && e.contains("drop-hammer"), "{e}");
    let e = endurance::run(&mut damper_fmu(), &Default::default(), &()).unwrap_err();
    assert!(e.contains("declares itself a damper") && e.contains("endurance"), "{e}");
    let e = damper::run(&mut device("DraftGear_Sh2V_RunIn"), &damper_rig::Bench::default(), &()).unwrap_err();
    assert!(e.contains("declares itself a draft gear") && e.contains("needs a damper"), "{e}");
    let e = collision_with("HydraulicDamper", Default::default()).unwrap_err();
    assert!(e.contains("declares itself a damper") && e.contains("collision test"), "{e}");
    let e = certify::collision::run(&mut damper_fmu(), &mut device("DraftGear_Sh2V_RunIn"), &Default::default(), &()).unwrap_err();
    assert!(e.contains("declares itself a damper") && e.contains("hammer car"), "{e}");
    let e = static_test::run(&mut device("WedgeSpringSet"), &Default::default(), &()).unwrap_err();
    assert!(e.contains("declares itself a suspension spring set"), "{e}");
}

#[test]
fn the_reference_gear_is_a_40_to_60_kj_gear() {
    // 10.1.2 (line 2800): the hammer car carries a mass-produced gear of 40...60 kJ nominal
    // energy capacity, Sh-2-V (line 2804), whose run-in capacity at 2 MN is 60 kJ (line 351).
    let run = |reference: &str, p: certify::collision::CarCollision| {
        certify::collision::run(&mut device(reference), &mut device("DraftGear_Sh1TM_RunIn"), &p, &())
    };
    let r = run("DraftGear_Sh2V_RunIn", Default::default()).unwrap();
    let said = r.settings.iter().find(|(k, _)| k.contains("reference gear's nominal energy capacity")).map(|(_, v)| v.clone()).unwrap();
    assert_eq!(said, "60.00 kJ");
    // Sh-1-TM run in: 37.1 kJ at 2 MN; as delivered Sh-2-V closes below 2 MN; PMK-110A 77.5 kJ.
    for (gear, says) in
        [("DraftGear_Sh1TM_RunIn", "37.1 kJ"), ("DraftGear_Sh2V_AsDelivered", "closes below 2 MN"), ("DraftGear_PMK110A_RunIn", "77.5 kJ")]
    {
        let e = run(gear, Default::default()).unwrap_err();
        assert!(e.contains(says) && e.contains("40...60 kJ") && e.contains("--unchecked-reference"), "{gear}: {e}");
    }
    // Unchecked, the campaign runs with the 37 kJ gear.
    let p = certify::collision::CarCollision { reference_capacity: None, ..Default::default() };
    assert!(run("DraftGear_Sh1TM_RunIn", p).is_ok());
}

#[test]
fn collision_speeds_spread_five_over_each_interval_of_10_1_2() {
    // Line 2818: at least five collisions in 0.83-1.66, 1.66-2.5, 2.5-3.33 and over 3.33 m/s.
    use certify::collision::{speed_of, CarCollision};
    let p = CarCollision::default();
    let speeds: Vec<f64> = (0..20).map(|i| speed_of(&p, i)).collect();
    for (i, w) in [(0.83, 1.66), (1.66, 2.5), (2.5, 3.33)].iter().enumerate() {
        let inside: Vec<f64> = speeds[5 * i..5 * i + 5].to_vec();
        assert!(inside.iter().all(|v| *v >= w.0 - 1e-12 && *v < w.1), "{inside:?}");
        assert!((inside[0] - w.0).abs() < 1e-12 && (inside[4] - (w.0 + 0.8 * (w.1 - w.0))).abs() < 1e-12);
    }
    assert!((speeds[15] - 3.33).abs() < 1e-12 && (speeds[16] - speeds[15] - 0.166).abs() < 1e-12);
    // From a start inside the schedule or off it; a uniform step when one is given.
    let from = |v| CarCollision { v_start: v, ..Default::default() };
    assert_eq!((speed_of(&from(1.66), 0), speed_of(&from(1.66), 1)), (1.66, 1.66 + 0.168));
    assert_eq!((speed_of(&from(1.7), 0), speed_of(&from(1.7), 1)), (1.7, 1.66 + 0.168));
    let uniform = CarCollision { v_step: Some(0.27), ..Default::default() };
    assert!((speed_of(&uniform, 3) - (0.83 + 3.0 * 0.27)).abs() < 1e-12);
    // The campaign's report: the intervals, eta and J per impact.
    let r = collision("DraftGear_Sh1TM_RunIn", 100e3);
    let t = r.table("speed_intervals").unwrap();
    assert_eq!((t.rows[0][2], t.rows[1][2]), (5.0, 5.0));
    let im = r.table("impacts").unwrap();
    let col = |n: &str| im.columns.iter().position(|c| c == n).unwrap();
    for row in &im.rows {
        let eta = row[col("eta [%]")];
        assert!(eta > 50.0 && eta < 100.0, "eta {eta}");
        assert!((row[col("J test car [m/s2]")] - row[col("P_max [N]")] / 100e3).abs() < 1e-9);
        let (filtered, raw) = (row[col("P_max [N]")], row[col("P_max unfiltered [N]")]);
        assert!(filtered <= raw * (1.0 + 1e-9) && filtered > 0.99 * raw, "{filtered} of {raw}");
    }
}

#[test]
fn the_force_record_keeps_0_to_125_hz() {
    // Line 2816: the registered frequencies 0...125 Hz. Zero phase: a peak stays in place.
    use certify::collision::record_band;
    let h = 1e-4;
    let gain = |f: f64| {
        let x: Vec<f64> = (0..40_000).map(|k| (2.0 * std::f64::consts::PI * f * k as f64 * h).sin()).collect();
        let y = record_band(&x, h);
        y[10_000..30_000].iter().fold(0.0f64, |m, v| m.max(v.abs()))
    };
    let (g20, g125, g500) = (gain(20.0), gain(125.0), gain(500.0));
    println!("gain at 20 Hz {g20:.4}, 125 Hz {g125:.4}, 500 Hz {g500:.5}");
    assert!((g20 - 1.0).abs() < 1e-3 && (g125 - 0.5f64.sqrt()).abs() < 0.01 && g500 < 0.01);
    let pulse: Vec<f64> = (0..2000).map(|k| (-((k as f64 - 1000.0) * h / 5e-3).powi(2)).exp()).collect();
    let y = record_band(&pulse, h);
    let top = y.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
    assert_eq!(top, 1000, "the peak of a 5 ms pulse stays at its time");
    // A record too coarse to hold the band is left as it is.
    assert_eq!(record_band(&pulse, 5e-3), pulse);
}

#[test]
fn drop_hammer_measures_e_kn_and_e_km_after_running_in() {
    // Lines 2703-2705; chapter 1's figures: Sh-2-V run in 60 kJ at 2 MN (line 351), as
    // delivered about 25 kJ; PMK-110A run in 70...85 kJ at 2 MN (line 404).
    let run = |id: &str| certify::drop_hammer::run(&mut device(id), &Default::default(), &()).unwrap();
    let sh2v = run("DraftGear_Sh2V_RunIn");
    let (kn, km) = (sh2v.get("E_kn").unwrap(), sh2v.get("E_km").unwrap());
    println!("Sh-2-V run in: E_kn {:.2} kJ, E_km {:.2} kJ", kn * 1e-3, km * 1e-3);
    assert!((kn / 60e3 - 1.0).abs() < 0.01 && km > kn);
    let pmk = run("DraftGear_PMK110A_RunIn").get("E_kn").unwrap();
    assert!((70e3..=85e3).contains(&pmk), "PMK-110A E_kn {pmk}");
    // The gear as delivered: one specimen through the programme. Its few first drops
    // measure about 25 kJ; the running-in cycles run it in to the run-in gear's 60 kJ.
    let delivered = run("DraftGear_Sh2V_AsDelivered");
    let (e0, kn_d) = (delivered.get("E0").unwrap(), delivered.get("E_kn").unwrap());
    println!("Sh-2-V as delivered: E0 {:.2} kJ, E_kn after running-in {:.2} kJ", e0 * 1e-3, kn_d * 1e-3);
    assert!((e0 / 25e3 - 1.0).abs() < 0.1, "as delivered E0 {e0}");
    assert!((kn_d / kn - 1.0).abs() < 0.01, "run in by the programme: E_kn {kn_d} against the run-in preset's {kn}");
    // The first cycle changes the gear: its early drops compress it further than the
    // same drops of the next cycle.
    let drops = delivered.traces.iter().find(|t| t.name == "drops").unwrap();
    let stroke_at = |phase: f64| drops.rows.iter().find(|r| r[0] == phase).unwrap()[2];
    assert!(stroke_at(1.0) > 1.1 * stroke_at(2.0), "cycle 1 {} m, cycle 2 {} m", stroke_at(1.0), stroke_at(2.0));
    // Wear and ultimate load: the model has no wear law beyond running-in, so a run-in
    // gear keeps its capacities to the bisection's resolution.
    for key in ["dE_kn_wear", "dE_km_wear", "dE_kn_ultimate", "dE_km_ultimate"] {
        assert!(sh2v.get(key).unwrap().abs() < 2e-3, "{key} = {}", sh2v.get(key).unwrap());
    }
    assert!(sh2v.get("E_wear").unwrap() >= 50e6 && sh2v.get("P_ultimate").unwrap() >= 3.3e6);
}

#[test]
fn each_procedure_ends_with_a_verdict_on_the_monographs_criteria() {
    // Issue 15: the drop test's E0 against the rated 30 kJ (line 2712): Sh-2-V as delivered
    // (about 25 kJ, line 351) fails, run in passes; the static test has no criterion.
    use certify::{drop_hammer, static_test, Criterion};
    let mut r = drop_hammer::run(&mut device("DraftGear_Sh2V_AsDelivered"), &Default::default(), &()).unwrap();
    assert_eq!(r.passed(), Some(false));
    let v = &r.verdicts[0];
    assert!(v.criterion.key == "E0" && v.passed == Some(false) && v.value < 30e3);
    assert!(r.markdown().contains("## Verdict: FAIL"));
    let ok = drop_hammer::run(&mut device("DraftGear_Sh2V_RunIn"), &Default::default(), &()).unwrap();
    assert_eq!(ok.passed(), Some(true));
    // A standard's criteria replace them; an undetermined figure gives no overall verdict.
    let c = |key: &str, min: Option<f64>, max: Option<f64>| Criterion { key: key.into(), min, max, source: "test".into() };
    r.judge(&[c("E0", Some(20e3), None), c("E_km", None, Some(100e3))]);
    assert_eq!(r.passed(), Some(true));
    r.judge(&[c("no_such", Some(1.0), None)]);
    assert!(r.verdicts[0].why.contains("no such figure"));
    // A gear that closes under 2 MN has no E_kn: no overall verdict on it.
    let no_wear = drop_hammer::DropHammer { wear_energy: 0.0, ultimate_drops: 0, ..Default::default() };
    let mut rubber = drop_hammer::run(&mut device("DraftGear_R2P_Dynamic"), &no_wear, &()).unwrap();
    rubber.judge(&[c("E_kn", Some(1.0), None)]);
    assert_eq!((rubber.passed(), rubber.verdicts[0].passed), (None, None));
    assert!(rubber.verdicts[0].why.contains("closes under"), "{}", rubber.verdicts[0].why);
    let s = static_test::run(&mut device("DraftGear_Sh2V_RunIn"), &static_test::StaticTest { hold_time: 10.0, ..Default::default() }, &())
        .unwrap();
    assert!(s.passed().is_none() && s.markdown().contains("## Verdict: none"));
}

#[test]
fn the_static_test_repeats_at_the_extreme_temperatures() {
    // Line 2684/2690: −60 and +50 degC, the closing force as a percentage of the normal
    // one and eta, the temperatures set on every FMU that has them.
    use certify::static_test::{run, StaticTest};
    let p = StaticTest { hold_time: 1.0, cycles: 1, ..Default::default() };
    // The friction model does not depend on temperature: 100 % at both.
    let sh2v = run(&mut device("DraftGear_Sh2V_RunIn"), &p, &()).unwrap();
    assert!((sh2v.get("P_st_max_0").unwrap() - 1.0).abs() < 1e-9 && (sh2v.get("P_st_max_1").unwrap() - 1.0).abs() < 1e-9);
    // GA-500: its nitrogen table ends at −50 degC (no run at −60, said so); at +50 degC the
    // gas's pressure, and with it the closing force, rise.
    let ga = run(&mut device("HydroGasGear_GA500"), &StaticTest { stroke: Some(0.12), ..p }, &()).unwrap();
    assert!(ga.get("P_st_max_0").unwrap().is_nan() && ga.notes.iter().any(|n| n.starts_with("No run at -60 degC")));
    let hot = ga.get("P_st_max_1").unwrap();
    println!("GA-500 at +50 degC: closing force {:.1} % of the normal one", 100.0 * hot);
    assert!(hot > 1.03 && hot < 1.15, "{hot}");
}

#[test]
fn drop_hammer_keeps_600_kj_per_30_min_and_800_kj_per_hour_in_every_window() {
    // The drops' times on the test's time line: no sliding window holds more than its
    // limit (drop energies are far below the limits, so one drop alone never does).
    let p = certify::drop_hammer::DropHammer { interval: 5.0, ..Default::default() };
    let r = certify::drop_hammer::run(&mut device("DraftGear_PMK110A_RunIn"), &p, &()).unwrap();
    let t = r.traces.iter().find(|t| t.name == "drops").unwrap();
    let (ti, ei) = (t.columns.iter().position(|c| c == "time [s]").unwrap(), t.columns.iter().position(|c| c == "E [J]").unwrap());
    let drops: Vec<(f64, f64)> = t.rows.iter().map(|r| (r[ti], r[ei])).collect();
    for (limit, window) in [(600e3, 1800.0), (800e3, 3600.0)] {
        let worst = drops
            .iter()
            .map(|&(t0, _)| drops.iter().filter(|(t, _)| *t >= t0 && *t < t0 + window).map(|d| d.1).sum::<f64>())
            .fold(0.0, f64::max);
        println!("largest energy in a {window} s window: {:.1} kJ (limit {:.0} kJ)", worst * 1e-3, limit * 1e-3);
        assert!(worst <= limit * (1.0 + 1e-12), "{worst} in {window} s");
    }
    assert!(r.get("pauses").unwrap() > 0.0, "5 s between drops of up to 170 kJ needs pauses");
}

#[test]
fn the_damper_bench_cools_reports_an_unreached_hot_test_and_checks_the_rates() {
    // Issue 14 (6), 10.1.1: the oil at most 80 degC (the drive stops to cool it), the
    // hot test reported as not reached where the oil never gets to 80 degC, the cold
    // test at the climatic version's lowest temperature, both forces and the area, and
    // the sampled drive rates against the ±5 % of 10.1.1.
    use certify::damper_rig::{climate_minimum, Bench};
    let r = certify::damper::run(&mut device("HydraulicDamper"), &Bench::default(), &()).unwrap();
    for k in ["V1", "V2", "V3", "V4"] {
        let t = r.get(&format!("T_max_{k}")).unwrap();
        assert!(t <= 353.15 + 1e-9, "{k}: {t} K");
        assert!(r.get(&format!("rate_dev_{k}")).unwrap().abs() < 1e-3);
    }
    assert!(r.notes.iter().any(|n| n.contains("0.6 m/s: the drive stopped")), "{:?}", r.notes);
    // The simulated drive meets the control rates; no verdict rests on them.
    assert_eq!(r.passed(), None);
    for k in ["hot_change", "hot_change_comp", "hot_change_area", "cold_change", "cold_change_comp", "cold_change_area"] {
        assert!(r.get(k).unwrap().is_finite(), "{k}");
    }
    assert!(r.get("hot_change").unwrap() < 0.0 && r.get("cold_change_comp").unwrap() > 0.0);
    // A damper that loses its heat too fast never reaches 80 degC: not determined.
    let mut cool = device("HydraulicDamper");
    cool.set("alpha", 50.0).unwrap();
    let r = certify::damper::run(&mut cool, &Bench::default(), &()).unwrap();
    assert!(r.get("hot_change").unwrap().is_nan());
    let f = r.figures.iter().find(|f| f.key == "hot_change").unwrap();
    assert!(f.reason.contains("not reached"), "{}", f.reason);
    // The temperate version's -45 degC changes the force less than -60 degC.
    let u = Bench { cold: climate_minimum("U").unwrap(), ..Bench::default() };
    let r45 = certify::damper::run(&mut device("HydraulicDamper"), &u, &()).unwrap();
    let r60 = certify::damper::run(&mut device("HydraulicDamper"), &Bench::default(), &()).unwrap();
    assert!(r45.get("cold_change").unwrap() < r60.get("cold_change").unwrap());
    assert_eq!(climate_minimum("uhl"), Some(213.15));
    assert!(climate_minimum("T").is_none());
}

#[test]
fn the_damper_endurance_test_checks_its_specimen_and_holds_80_degc() {
    // 10.1.1's endurance programme, shortened: single frequency (25 mm at 1.6 Hz) and
    // double frequency (1.6 + 4.8 Hz at 0.15 + 0.15 m/s), checks at a quarter of it, the
    // oil at most 80 degC by the bench's cooling stops.
    use certify::damper_endurance::{run, DamperEndurance};
    for (base, cycles) in [(DamperEndurance::single(), 4000), (DamperEndurance::double(), 2000)] {
        let p = DamperEndurance { cycles, check_every: cycles / 4, ..base };
        let r = run(&mut device("HydraulicDamper"), &p, &()).unwrap();
        assert_eq!(r.table("checks").unwrap().rows.len(), 5, "{:?}", p.mode);
        assert!(r.get("T_max").unwrap() <= 353.15 + 1e-9 && r.get("pauses").unwrap() >= 1.0, "{:?}", p.mode);
        // The damper has no wear: its V2 force changes only with the oil temperature
        // at the checks (hotter, thinner: lower), a few per cent.
        let d = r.get("dP_ext_V2").unwrap();
        assert!(d < 0.0 && d > -0.1, "{d}");
    }
    // A programme that is not a whole number of check intervals ends with a check.
    let odd = DamperEndurance { cycles: 1000, check_every: 300, ..DamperEndurance::single() };
    let r = run(&mut device("HydraulicDamper"), &odd, &()).unwrap();
    let cycles: Vec<f64> = r.table("checks").unwrap().rows.iter().map(|row| row[0]).collect();
    assert_eq!(cycles, [0.0, 300.0, 600.0, 900.0, 1000.0]);
    let bad = DamperEndurance { check_every: 10, cycles: 5, ..DamperEndurance::single() };
    assert!(run(&mut device("HydraulicDamper"), &bad, &()).unwrap_err().contains("checks"));
    let e = run(&mut device("DraftGear_Sh2V_RunIn"), &DamperEndurance::single(), &()).unwrap_err();
    assert!(e.contains("needs a damper"), "{e}");
}

#[test]
fn procedures_on_one_specimen_refuse_an_fmu_without_fmu_states() {
    // The drop-hammer programme and the collision campaign carry one instance and probe
    // it from saved states: an FMU that declares no canGetAndSetFMUstate is refused with
    // the reason (a preliminary running-in also needs canSerializeFMUstate).
    let mut d = device("DraftGear_Sh2V_RunIn");
    d.states = certify::States::default();
    let e = certify::drop_hammer::run(&mut d, &Default::default(), &()).unwrap_err();
    assert!(e.contains("canGetAndSetFMUstate") && e.contains("drop-hammer"), "{e}");
    let e = collision_with_device(d, certify::collision::CarCollision::default()).unwrap_err();
    assert!(e.contains("canGetAndSetFMUstate") && e.contains("collision"), "{e}");
    let mut d = device("DraftGear_Sh2V_AsDelivered");
    d.states.serialize = false;
    let e = collision_with_device(d, certify::collision::CarCollision::default()).unwrap_err();
    assert!(e.contains("canSerializeFMUstate"), "{e}");
}

fn collision_with_device(mut test: certify::Device, p: certify::collision::CarCollision) -> Result<certify::Report, String> {
    certify::collision::run(&mut device("DraftGear_Sh2V_RunIn"), &mut test, &p, &())
}

#[test]
fn an_inclined_damper_is_benched_at_its_fixing_points() {
    // 10.1.1: the damper fixed on the bench "in the position of its installation", the
    // endurance test "imitating the permissible oblique setting of the fixing heads".
    // InclinedDamper is driven at its fixing points along Z and measured along the
    // drive (S_z): upright (d0 = 0) it is HydraulicDamper to rounding; set
    // obliquely (h0 = 0.4 m, d0 = 0.3 m, 36.9 deg) its axis moves at cos θ of the drive
    // and its force acts at cos θ on it, β·(V·cos θ)²·cos θ = 0.512 of the upright force
    // at small amplitude (25 mm on a 500 mm arm).
    use certify::damper_rig::Bench;
    let bench = Bench { bleed: 0.0, ..Bench::default() };
    let upright = {
        let mut d = device("InclinedDamper");
        d.set("d0", 0.0).unwrap();
        bench.run_rate(&d, 0.15).unwrap()
    };
    let reference = bench.run_rate(&device("HydraulicDamper"), 0.15).unwrap();
    for (a, b) in [(upright.p_extension, reference.p_extension), (upright.p_compression, reference.p_compression)] {
        assert!((a / b - 1.0).abs() < 1e-12, "{a} against {b}");
    }
    let oblique = bench.run_rate(&device("InclinedDamper"), 0.15).unwrap();
    let ratio = oblique.p_extension / reference.p_extension;
    println!("oblique (36.9 deg) against upright at 0.15 m/s: {ratio:.5} (cos^3 = 0.512)");
    assert!((ratio / 0.512 - 1.0).abs() < 0.01, "{ratio}");
    // A device without either interface is refused, naming what is missing.
    let e = certify::damper::run(&mut device("WedgeSpringSet3D"), &bench, &()).unwrap_err();
    assert!(e.contains("Delta, Delta_dot, S_z") || e.contains("declares itself"), "{e}");
}
