//! Hydraulic dampers (chapter 4) against (4.35)-(4.40) and energy balances.

use railfmu::fmi::CouplingModel;
use railfmu::models::hydraulic::damper::{Damper, DamperParams};
use railfmu::models::hydraulic::fmu::{self as hf, inclined, HydraulicDamper};
use railfmu::models::hydraulic::oil::AMG10;
use railfmu::models::hydraulic::orifice;
use railfmu::thermal::ThermalParams;

fn params(beta_c: f64, beta_e: f64, k_k: f64, c: f64, alpha: f64, follows: bool) -> DamperParams {
    DamperParams {
        beta_c,
        beta_e,
        t_ref: 293.15,
        follows_temperature: follows,
        ports: None,
        k_k,
        beta_k: 0.0,
        relief_c: f64::INFINITY,
        relief_e: f64::INFINITY,
        stroke_c: f64::INFINITY,
        stroke_e: f64::INFINITY,
        oil: AMG10,
        thermal: ThermalParams { capacity: c, conductance: alpha, ambient: 293.15 },
    }
}

#[test]
fn force_follows_beta_v_squared_at_the_control_rates_4_35() {
    let (bc, be) = (1.2e5, 0.8e5);
    for v in [0.075, 0.15, 0.3, 0.6] {
        for dir in [1.0, -1.0] {
            let mut d = Damper::new(params(bc, be, 5e6, 3.2e3, 2.0, false), 0.0, 293.15);
            let dt = 1e-4;
            for i in 1..=5000 {
                d.move_to(dir * v * dt * i as f64, dt);
            }
            let beta = if dir > 0.0 { be } else { bc };
            let expected = dir * beta * v * v;
            let err = (d.force() - expected).abs() / expected.abs();
            assert!(err < 5e-3, "v = {dir}*{v}: S = {} vs {expected} ({err:.2e})", d.force());
        }
    }
}

#[test]
fn steady_harmonic_heating_matches_4_40_and_the_heat_balance_closes() {
    // beta held constant; a short thermal time constant so the steady state comes fast.
    let (beta, alpha, c) = (1.0e5, 20.0, 2.0e3);
    let (a, w) = (0.025, 6.0); // 25 mm at 0.15 m/s
    let mut d = Damper::new(params(beta, beta, 1e9, c, alpha, false), 0.0, 293.15);
    let dt = 1e-4;
    let period = 2.0 * std::f64::consts::PI / w;
    let n_total = (600.0 / dt) as usize;
    let (mut t_sum, mut t_n) = (0.0, 0);
    for i in 1..=n_total {
        let t = i as f64 * dt;
        d.move_to(a * (w * t).sin(), dt);
        if t > 600.0 - 20.0 * period {
            t_sum += d.oil.temperature;
            t_n += 1;
        }
    }
    let rise = t_sum / t_n as f64 - 293.15;
    let expected = 4.0 * beta * w.powi(3) * a.powi(3) / (3.0 * std::f64::consts::PI * alpha); // (4.40)
    eprintln!("steady rise {rise:.3} K, (4.40) gives {expected:.3} K");
    assert!((rise - expected).abs() < 0.02 * expected);
    let stored = c * (d.oil.temperature - 293.15);
    assert!((d.dissipated() - stored - d.oil.heat_lost).abs() < 5e-3 * d.dissipated());
    assert!((d.work() - d.dissipated() - d.stored()).abs() < 1e-9 * d.work());
}

#[test]
fn hot_oil_lowers_beta_with_its_density() {
    let mut d = Damper::new(params(1e5, 1e5, 5e6, 3.2e3, 2.0, true), 0.0, 353.15);
    d.move_to(0.001, 1e-3);
    let ratio = d.beta(1.0) / 1e5;
    let t = d.oil.temperature;
    assert!((ratio - AMG10.density(t) / AMG10.density(293.15)).abs() < 1e-12);
    assert!(ratio < 0.96);
}

#[test]
fn beta_from_the_port_is_4_28_with_the_pressure_drops_reynolds_number() {
    let mut v: Vec<f64> = hf::DAMPER_META.variables.iter().map(|x| x.start).collect();
    v[hf::PLUNGER_AREA] = 2e-3;
    v[hf::BETA_FOLLOWS_T] = 0.0; // the oil warms during the run: compare at T_ref
    let mut m = HydraulicDamper::new(&v).unwrap();
    for i in 1..=8000 {
        m.substep(&[0.3 * 1e-4 * i as f64, 0.3], 1e-4);
    }
    let mut out = v.clone();
    m.write_outputs(&mut out);
    let (f0, f, dh) = (2e-3, v[hf::PORT_E], v[hf::PORT_D_H]);
    let v_d = 0.3; // steady: the plunger moves with the drive
                   // (4.31)-(4.33) in Re_p = (d/ν)·√(2Δp/ρ) = Re_u·√ξ(Re_p): fixed-point iteration here
                   // (the model bisects), from the port velocity's Re_u = u·d/ν.
    let re_u = f0 * v_d / f * dh / AMG10.viscosity(293.15);
    let mut re = re_u;
    for _ in 0..200 {
        re = re_u * orifice::xi_diaphragm(re).sqrt();
    }
    let expected = orifice::beta(f0, f, AMG10.density(293.15), orifice::xi_diaphragm(re));
    let s = out[railfmu::coupling::S];
    eprintln!("beta {} (4.28) {expected}; S {s} vs beta*v^2 {}", out[hf::BETA], expected * v_d * v_d);
    assert!((out[hf::BETA] - expected).abs() < 1e-3 * expected, "{} vs {expected}", out[hf::BETA]);
    assert!((s - expected * v_d * v_d).abs() < 5e-3 * expected * v_d * v_d);
}

#[test]
fn inclined_damper_projections_recombine_and_carry_the_power_4_36_4_37() {
    let v: Vec<f64> = inclined::META.variables.iter().map(|x| x.start).collect();
    let mut m = inclined::InclinedDamper::new(&v).unwrap();
    let mut out = v.clone();
    let dt = 1e-4;
    let (mut power_work, mut worst) = (0.0, 0.0f64);
    let mut prev: Option<(f64, f64)> = None;
    for i in 1..=20000 {
        let t = i as f64 * dt;
        let (dz, dzd) = (0.02 * (5.0 * t).sin(), 0.1 * (5.0 * t).cos());
        let (dy, dyd) = (0.015 * ((3.0 * t).cos() - 1.0), -0.045 * (3.0 * t).sin());
        m.substep(&[dz, dzd, dy, dyd], dt);
        m.write_outputs(&mut out);
        let (s, sz, sy) = (out[inclined::S], out[inclined::S_Z], out[inclined::S_Y]);
        worst = worst.max((sz.hypot(sy) - s.abs()).abs() / s.abs().max(1.0));
        // Work of the projections on the drive, trapezoid rule like W.
        let pw = sz * dzd + sy * dyd;
        if let Some((p0, _)) = prev {
            power_work += 0.5 * (p0 + pw) * dt;
        }
        prev = Some((pw, 0.0));
    }
    eprintln!("projections recombine to {worst:.1e}; work of S_z, S_y {power_work:.3} J, W {:.3} J", out[inclined::W]);
    assert!(worst < 1e-12);
    assert!((power_work - out[inclined::W]).abs() < 5e-3 * out[inclined::W].abs());
}

#[test]
fn compressibility_approximations_4_15_4_17_against_4_13_4_16() {
    use railfmu::models::hydraulic::compressibility::*;
    let err = |approx: f64, exact: f64| approx / exact - 1.0;
    // The monograph: "less than 3 per cent error in determination of eps under p = 100
    // MPa". (4.25) takes the modulus at the expected mean pressure, p/2 for a pressure
    // rising to p: then the claim holds, (4.15) exactly (eps_iso of (4.14) is p/E_iso(p/2)
    // by (4.11)), (4.17) at -2.88 %. With E at p = 0 instead (the approximations' own
    // E(0, t), realistic moduli of 1.32 GPa isothermal, 1.68 GPa adiabatic at 20 degC) the
    // errors at 100 MPa are far larger, and the claim holds only near 100 kgf/cm2 (9.81 MPa).
    let t = 20.0;
    let mean = |p: f64| (p / e_iso(0.5 * p, t), p / e_ad(0.5 * p, t));
    let (iso_mean, ad_mean) = (err(mean(100.0).0, eps_iso(100.0, t)), err(mean(100.0).1, eps_ad(100.0, t)));
    let (iso_100, ad_100) = (err(eps_iso_approx(100.0, t), eps_iso(100.0, t)), err(eps_ad_approx(100.0, t), eps_ad(100.0, t)));
    let (iso_10, ad_10) = (err(eps_iso_approx(9.81, t), eps_iso(9.81, t)), err(eps_ad_approx(9.81, t), eps_ad(9.81, t)));
    eprintln!(
        "at 100 MPa with E at the mean pressure: (4.15) {:+.2} %, (4.17) {:+.2} %; with E(0): {:+.1} %, {:+.1} % (at 9.81 MPa {:+.2} %, {:+.2} %)",
        100.0 * iso_mean,
        100.0 * ad_mean,
        100.0 * iso_100,
        100.0 * ad_100,
        100.0 * iso_10,
        100.0 * ad_10
    );
    assert!((e_iso(0.0, t) - 1319.3).abs() < 0.1 && (e_ad(0.0, t) - 1678.1).abs() < 0.1);
    assert!(iso_mean.abs() < 1e-12, "(4.15) at the mean pressure: {iso_mean:e}");
    assert!((ad_mean + 0.0288).abs() < 5e-4 && ad_mean.abs() < 0.03, "(4.17) at the mean pressure: {ad_mean:e}");
    assert!(iso_10.abs() < 0.03 && ad_10.abs() < 0.04);
    assert!(iso_100 > 0.3 && ad_100 > 0.3, "with E(0) the 3 % claim does not hold at 100 MPa");
}

#[test]
fn the_liquid_column_takes_e_plus_the_mean_pressure_4_25() {
    // Ē = E_lq(p̄, t) + p̄: at p̄ = 10 MPa 0.55 % stiffer than E_lq alone (adiabatic,
    // 20 degC), at 100 MPa 3.3 % (E_ad of (4.12) has risen to 3.05 GPa there).
    use railfmu::models::hydraulic::chambers::MemberParams;
    use railfmu::models::hydraulic::fmu::member as hm;
    for (mean, more) in [(10e6, 0.0055), (100e6, 0.0327)] {
        let mut values = hm::META.start_values();
        values[hm::MEAN_PRESSURE] = mean;
        values[hm::K_K] = 1e15; // the liquid alone
        let p: MemberParams = hm::read(&values).unwrap();
        let t = 293.15;
        let bare = p.modulus(t) * p.plunger_area / p.liquid_length;
        let with = p.k_series(t);
        let expected = (p.modulus(t) + mean) * p.plunger_area / p.liquid_length;
        assert!((with / expected - 1.0).abs() < 1e-3, "p_mean {mean}: k {with} vs {expected}");
        let stiffer = with / bare - 1.0;
        eprintln!("p_mean {:.0} MPa: the column {:.2} % stiffer than with E_lq alone", mean * 1e-6, 100.0 * stiffer);
        assert!((stiffer / more - 1.0).abs() < 0.02, "p_mean {mean}: {:.3} % stiffer", 100.0 * stiffer);
    }
}

#[path = "common/mod.rs"]
mod common;

#[test]
fn bench_10_1_1_through_the_packaged_fmu() {
    use railfmu::certify::damper_rig::{Bench, CONTROL_RATES};
    let meta = &hf::DAMPER_META;
    let mut dut = common::device(meta.model_identifier);
    // Stiff fixings and beta held constant: the bench must then see beta*V^2 and the
    // cycle energy (8/3)*beta*a^3*w^2 of the quadratic law.
    for (n, v) in [("k_k", 1e9), ("beta_c", 1.2e5), ("beta_e", 0.8e5), ("beta_follows_T", 0.0)] {
        dut.set(n, v).unwrap();
    }
    let bench = Bench { bleed: 2.0, ..Bench::default() };
    let s_bench: Vec<_> = CONTROL_RATES.iter().map(|&v| bench.run_rate(&dut, v).unwrap()).collect();
    for r in &s_bench {
        let (pe, pc) = (0.8e5 * r.rate * r.rate, -1.2e5 * r.rate * r.rate);
        let w = r.rate / bench.amplitude;
        let area = 4.0 / 3.0 * (0.8e5 + 1.2e5) * bench.amplitude.powi(3) * w * w;
        eprintln!(
            "V {}: P {:.1} / {:.1} N (beta V^2: {pe:.1} / {pc:.1}), area {:.2} J ({area:.2})",
            r.rate, r.p_extension, r.p_compression, r.area
        );
        assert!((r.p_extension - pe).abs() < 0.01 * pe && (r.p_compression - pc).abs() < 0.01 * pc.abs());
        assert!((r.area - area).abs() < 0.01 * area);
        // First method: the mean force rises with the rate in both strokes.
        assert!(r.pv.windows(2).all(|w| w[1].1 > w[0].1 && w[1].2 < w[0].2));
    }
}

/// The port formulas (4.30)-(4.33) in their own Reynolds number Re_p = (d/ν)·√(2Δp/ρ),
/// through the HydraulicDamper model at steady rates: a nozzle (l/d = 2) of 5 mm² on a
/// 20 cm² plunger. The review of issue 14 computed by hand with Re_p: at −60 °C 1.6 kN at
/// 0.02 m/s and 18.8 kN at 0.15 m/s (the old u·d/ν gave 27.7 and 52.0 kN); at 20 °C and
/// 0.6 m/s 77.5 kN with the nozzle's ξ = 1.58, 124.9 kN with the thin wall's. Measured:
/// 1.575, 18.75, 77.44 and 127.86 kN (the thin wall's ξ here is (4.32) at the solved Re_p,
/// 2.6 % above the review's), with the density at the atmosphere. The first three hold
/// the outlet at 100 MPa (to keep the nozzle's ξ), where the outlet liquid is denser by
/// ε_ad(p_i) of (4.16) (4.9): 3.1 % at −60 °C, 4.4 % at 20 °C; Re_p does not depend on ρ
/// (Re_p = u·d·√ξ/ν), so the force rises by exactly that factor.
#[test]
fn port_resistance_in_the_pressure_drops_reynolds_number() {
    use railfmu::fmi::CouplingModel;
    use railfmu::models::hydraulic::fmu::HydraulicDamper;
    let force = |t: f64, p_out: f64, v: f64| {
        let sets = [("plunger_area", 2e-3), ("port_kind", 1.0), ("T_start", t), ("p_out", p_out), ("C_oil", 1e8)];
        out_of(&drive_damper(&sets, 1e-4, 2.0, |time| v * time, |_, _| {}), "S")
    };
    for (t, p_out, v, want) in
        [(213.15, 1e8, 0.02, 1.575e3), (213.15, 1e8, 0.15, 18.75e3), (293.15, 1e8, 0.6, 77.44e3), (293.15, 0.1e6, 0.6, 127.86e3)]
    {
        let denser = 1.0 + railfmu::models::hydraulic::compressibility::eps_ad((p_out - 101_325.0f64).max(0.0) * 1e-6, t - 273.15);
        let want = want * denser;
        let s = force(t, p_out, v);
        println!("T {t} K, p_out {p_out:e} Pa, {v} m/s: {:.2} kN", s * 1e-3);
        assert!((s / want - 1.0).abs() < 2e-3, "{s} against {want}");
    }
    // The back-pressure rule does not lower a laminar nozzle's resistance: only the outlet
    // liquid's density differs.
    let denser = 1.0 + railfmu::models::hydraulic::compressibility::eps_ad((1e8 - 101_325.0) * 1e-6, -60.0);
    let ratio = force(213.15, 0.1e6, 0.02) * denser / force(213.15, 1e8, 0.02);
    assert!((ratio - 1.0).abs() < 1e-8, "{ratio}");
    // A fast, hot flow beyond (4.30)'s range (10 m/s at 80 degC with the outlet held up):
    // one warning that says so; the slow cold flow below it (laminar) gets none.
    let warnings_of = |t: f64, v: f64| {
        let vals = damper_values(&[("plunger_area", 2e-3), ("port_kind", 1.0), ("T_start", t), ("p_out", 1e8)]);
        let mut m = HydraulicDamper::new(&vals).unwrap();
        let mut warnings = vec![];
        for i in 1..=2000 {
            m.substep(&[v * 1e-5 * i as f64, v], 1e-5);
            warnings.extend(m.take_events().into_iter().filter(|e| e.warning).map(|e| e.text));
        }
        warnings
    };
    // Outside the formula's range, one warning that says so and names the continuation:
    // the slow cold flow below (4.30)'s 10^2 (laminar, 1.6 kN), the fast hot one beyond its
    // 1.5e5 (10 m/s at 80 degC, the outlet held up).
    for (t, v) in [(213.15, 0.02), (353.15, 10.0)] {
        let warnings = warnings_of(t, v);
        println!("{warnings:?}");
        assert!(warnings.len() == 1 && warnings[0].contains("(4.30)") && warnings[0].contains("continuation"), "{warnings:?}");
    }
}

/// (4.31)-(4.33) for a thin-wall port, each in its own Re_p range, through the damper at
/// steady rates against a hand computation written here apart from the model: Re_p by
/// fixed-point iteration of Re_p = Re_u·√ξ(Re_p) (the model bisects), then
/// S = ½·ρ·ξ·u²·F0 with u = F0·v/f.
#[test]
fn thin_wall_ports_in_each_regime_against_hand_values() {
    use railfmu::models::hydraulic::oil::AMG10;
    let (f0, f, d, t) = (2e-3, 5e-6, 2.5e-3, 293.15);
    let (nu, rho) = (AMG10.viscosity(t), AMG10.density(t));
    let xi_by_hand = |re: f64| {
        if re < 300.0 {
            (1.4 + 1.5 / re).powi(2)
        } else if re < 1e4 {
            (0.592 + 0.27 * re.powf(-1.0 / 6.0)).powi(-2)
        } else {
            (0.592 + 5.5 / re.sqrt()).powi(-2)
        }
    };
    for (v, regime) in [(0.002, "(4.31)"), (0.05, "(4.32)"), (0.5, "(4.33)")] {
        let u = f0 * v / f;
        let re_u = u * d / nu;
        let mut re = re_u;
        for _ in 0..200 {
            re = re_u * xi_by_hand(re).sqrt();
        }
        let xi = xi_by_hand(re);
        let hand = 0.5 * rho * xi * u * u * f0;
        let sets = [
            ("plunger_area", f0),
            ("port_area_c", f),
            ("port_area_e", f),
            ("port_kind", 0.0),
            ("port_d_h", d),
            ("T_start", t),
            ("C_oil", 1e12),
        ];
        let s = out_of(&drive_damper(&sets, 1e-3, 3.0, |time| v * time, |_, _| {}), "S");
        println!("{regime}: v {v} m/s, Re_p {re:.1}, xi {xi:.4}: damper {s:.4} N, by hand {hand:.4} N");
        let range_ok = match regime {
            "(4.31)" => (25.0..300.0).contains(&re),
            "(4.32)" => (300.0..1e4).contains(&re),
            _ => re > 1e4,
        };
        assert!(range_ok, "{regime}: Re_p {re} is not in its range");
        assert!((s / hand - 1.0).abs() < 1e-6, "{regime}: {s} N against {hand} N");
    }
}

/// The damper FMU with `sets` over its defaults, driven along `path(t)` at step `h` for
/// `t_end`; calls `each(t, outputs)` after every step.
fn drive_damper(sets: &[(&str, f64)], h: f64, t_end: f64, path: impl Fn(f64) -> f64, mut each: impl FnMut(f64, &[f64])) -> Vec<f64> {
    use railfmu::fmi::CouplingModel;
    use railfmu::models::hydraulic::fmu::{HydraulicDamper, DAMPER_META};
    let mut m = HydraulicDamper::new(&damper_values(sets)).unwrap();
    let mut out = vec![0.0; DAMPER_META.variables.len()];
    let n = (t_end / h).round() as usize;
    for k in 1..=n {
        let (t0, t1) = ((k - 1) as f64 * h, k as f64 * h);
        let v = (path(t1) - path(t0)) / h;
        m.substep(&[path(t0), v], 0.0);
        m.substep(&[path(t1), v], h);
        m.write_outputs(&mut out);
        each(t1, &out);
    }
    out
}

/// The damper FMU's start values with `sets` over them.
fn damper_values(sets: &[(&str, f64)]) -> Vec<f64> {
    use railfmu::models::hydraulic::fmu::DAMPER_META;
    let mut vals = DAMPER_META.start_values();
    for (n, x) in sets {
        vals[DAMPER_META.vr(n).unwrap() as usize] = *x;
    }
    vals
}

fn out_of(out: &[f64], name: &str) -> f64 {
    out[railfmu::models::hydraulic::fmu::DAMPER_META.vr(name).unwrap() as usize]
}

/// (4.5) element k with its viscous term: a plunger held by an enormous β is element k
/// alone, S = k_k·q + β_k·q̇ to the step's rounding; with a working plunger W = E_abs +
/// E_stored holds on a random path and the oil takes only the plunger's heat (element
/// k's dashpot heats the car, not the oil); results do not depend on the host's step.
#[test]
fn element_k_with_its_viscous_term() {
    let w = 2.0 * std::f64::consts::PI * 1.5;
    let sine = |t: f64| -0.01 * (w * t).sin();
    let (kk, bk) = (2e7, 3e4);
    let mut worst: f64 = 0.0;
    drive_damper(&[("beta_c", 1e16), ("beta_e", 1e16), ("k_k", kk), ("beta_k", bk)], 1e-4, 1.0, sine, |t, o| {
        let kelvin = kk * sine(t) + bk * (-0.01 * w * (w * t).cos());
        worst = worst.max((out_of(o, "S") - kelvin).abs() / 2e5);
    });
    println!("locked plunger: S against k_k q + beta_k v within {worst:.1e} of 200 kN");
    assert!(worst < 1e-3, "{worst:e}");
    // A random path with a working plunger.
    let knots: Vec<f64> = (0..40).map(|i| 0.02 * (((i * 7919) % 97) as f64 / 97.0 - 0.5)).collect();
    let path = |t: f64| {
        let x = t / 0.05;
        let i = (x.floor() as usize).min(knots.len() - 2);
        knots[i] + (knots[i + 1] - knots[i]) * (x - i as f64)
    };
    let run = |h: f64| drive_damper(&[("beta_k", bk), ("k_k", kk), ("C_oil", 1e4), ("alpha", 0.0)], h, 1.9, path, |_, _| {});
    let (coarse, fine) = (run(1e-3), run(1e-5));
    let (wk, abs, st) = (out_of(&coarse, "W"), out_of(&coarse, "E_abs"), out_of(&coarse, "E_stored"));
    println!("W {wk:.3} J, E_abs {abs:.3} J, E_stored {st:.3} J");
    assert!((wk - abs - st).abs() <= 1e-9 * wk.abs().max(1.0));
    let oil_heat = 1e4 * (out_of(&coarse, "T_oil") - 293.15);
    println!("oil heat {oil_heat:.3} J of E_abs {abs:.3} J");
    assert!(oil_heat > 0.0 && oil_heat < abs * (1.0 - 1e-3), "element k's dashpot heats the car, not the oil");
    for name in ["E_abs", "S"] {
        let (a, b) = (out_of(&coarse, name), out_of(&fine, name));
        println!("{name}: 1 ms {a:.6e}, 10 us {b:.6e}");
        assert!((a - b).abs() <= 2e-3 * b.abs().max(1e3), "{name}: {a} against {b}");
    }
}

/// A relief valve: beyond its force the plunger gives way at that force, in both
/// directions, and the energy balance holds through it.
#[test]
fn a_relief_valve_caps_the_force() {
    // ±50 mm at 5 Hz: 1.57 m/s at the middle, 247 kN with the default beta.
    let w = 2.0 * std::f64::consts::PI * 5.0;
    let fast = |t: f64| 0.05 * (w * t).sin();
    let (mut most_c, mut most_e) = (0.0f64, 0.0f64);
    let out = drive_damper(&[("S_relief_c", 60e3), ("S_relief_e", 40e3)], 1e-3, 1.0, fast, |_, o| {
        let s = out_of(o, "S");
        most_c = most_c.max(-s);
        most_e = most_e.max(s);
    });
    println!("largest forces with the relief valve: {:.3} kN compression, {:.3} kN extension", most_c * 1e-3, most_e * 1e-3);
    assert!(most_c <= 60e3 * (1.0 + 1e-12) && most_c > 0.999 * 60e3, "{most_c}");
    assert!(most_e <= 40e3 * (1.0 + 1e-12) && most_e > 0.999 * 40e3, "{most_e}");
    let (wk, abs, st) = (out_of(&out, "W"), out_of(&out, "E_abs"), out_of(&out, "E_stored"));
    assert!((wk - abs - st).abs() <= 1e-9 * wk.abs());
}

/// Stops: the plunger rests at q_d = −stroke_c and +stroke_e, element k takes the motion
/// beyond (S = k_k·(q − stop)); a start beyond a stop is refused by name.
#[test]
fn the_plunger_rests_at_its_stops() {
    use railfmu::fmi::CouplingModel;
    use railfmu::models::hydraulic::fmu::HydraulicDamper;
    let kk = 2e7;
    let ramp = |t: f64| if t < 1.0 { -0.08 * t } else { -0.08 + 0.16 * (t - 1.0) };
    let (mut deepest, mut highest, mut beyond) = (0.0f64, 0.0f64, 0.0f64);
    let out = drive_damper(&[("stroke_c", 0.05), ("stroke_e", 0.03), ("k_k", kk)], 1e-3, 1.7, ramp, |t, o| {
        let (q_d, s) = (out_of(o, "q_d"), out_of(o, "S"));
        deepest = deepest.min(q_d);
        highest = highest.max(q_d);
        if (0.9..0.95).contains(&t) {
            // Held at the compression stop: the force is element k's over the rest.
            beyond = beyond.max((s - kk * (ramp(t) + 0.05)).abs());
        }
    });
    println!("plunger between {deepest:.6} and {highest:.6} m; at the stop S - k_k (q - stop) within {beyond:.3e} N");
    assert!((-0.05..-0.05 + 1e-9).contains(&deepest) && highest <= 0.03 && highest > 0.03 - 1e-9);
    assert!(beyond < 1e-6 * kk * 0.03, "{beyond}");
    let (wk, abs, st) = (out_of(&out, "W"), out_of(&out, "E_abs"), out_of(&out, "E_stored"));
    assert!((wk - abs - st).abs() <= 1e-9 * wk.abs());
    let e = HydraulicDamper::new(&damper_values(&[("stroke_c", 0.01), ("q", -0.02)]))
        .map(|_| ())
        .expect_err("a start beyond the stop is refused");
    assert!(e.starts_with("stroke_c = 0.01"), "{e}");
}

/// (4.25)-(4.26) in the damper: a liquid column of l = 0.1 m under a 20 cm² plunger at a
/// mean pressure of 10 MPa, adiabatic, at 20 °C: by hand E_lq = 18.4·10²·(1 − 4.4·10⁻³·20)
/// ·(1 + 8.2·10⁻³·10) = 1815.6 MPa (4.12), Ē = 1825.6 MPa, k_lq = Ē·F0/l = 36.51 MN/m, in
/// series with k_k = 50 MN/m: 21.10 MN/m. A plunger held by an enormous β shows exactly
/// that stiffness; element k's dashpot with a column is refused by name.
#[test]
fn the_liquid_column_in_series_with_element_k() {
    use railfmu::fmi::CouplingModel;
    use railfmu::models::hydraulic::fmu::HydraulicDamper;
    let e_ad = 18.4e2 * (1.0 - 4.4e-3 * 20.0) * (1.0 + 8.2e-3 * 10.0) * 1e6;
    let k_lq = (e_ad + 10e6) * 2e-3 / 0.1;
    let k_star = 1.0 / (1.0 / 5e7 + 1.0 / k_lq);
    println!("by hand: E_lq {:.1} MPa, k_lq {:.3} MN/m, k* {:.3} MN/m", e_ad * 1e-6, k_lq * 1e-6, k_star * 1e-6);
    let sets = [
        ("beta_c", 1e22),
        ("beta_e", 1e22),
        ("k_k", 5e7),
        ("liquid_length", 0.1),
        ("column_area", 2e-3),
        ("mean_pressure", 10e6),
        ("adiabatic", 1.0),
    ];
    let out = drive_damper(&sets, 1e-3, 0.1, |t| -0.01 * t / 0.1, |_, _| {});
    let (s, q) = (out_of(&out, "S"), -0.01);
    println!("locked plunger at q = {q} m: S {:.3} kN, k* x q {:.3} kN", s * 1e-3, k_star * q * 1e-3);
    assert!((s / (k_star * q) - 1.0).abs() < 1e-6, "{s} against {}", k_star * q);
    let stored = out_of(&out, "E_stored");
    assert!((stored / (0.5 * k_star * q * q) - 1.0).abs() < 1e-6, "both springs' energy: {stored}");
    let e = HydraulicDamper::new(&damper_values(&[("liquid_length", 0.1), ("beta_k", 1e4)]))
        .map(|_| ())
        .expect_err("a dashpot with a column is refused");
    assert!(e.starts_with("beta_k = 10000"), "{e}");
}

/// (4.29) through the damper: a second thin-wall section equal to the port passes the same
/// flow at the same Re_p, so at a steady rate the force is exactly twice the port's alone;
/// a second section given by one area only is refused by name.
#[test]
fn a_second_section_in_series_adds_its_drop_4_29() {
    let base = [("plunger_area", 2e-3), ("port_kind", 0.0), ("C_oil", 1e12)];
    for v in [0.01, 0.15, 0.6] {
        let one = out_of(&drive_damper(&base, 1e-3, 3.0, |time| v * time, |_, _| {}), "S");
        let mut sets = base.to_vec();
        sets.extend([("port2_area_c", 5e-6), ("port2_area_e", 5e-6), ("port2_kind", 0.0), ("port2_d_h", 2.5e-3)]);
        let two = out_of(&drive_damper(&sets, 1e-3, 3.0, |time| v * time, |_, _| {}), "S");
        println!("v {v}: {:.4} N with one section, {:.4} N with two", one, two);
        assert!((two / one - 2.0).abs() < 1e-6, "v {v}: {two} vs 2 x {one}");
    }
    use railfmu::fmi::CouplingModel;
    use railfmu::models::hydraulic::fmu::HydraulicDamper;
    let err = HydraulicDamper::new(&damper_values(&[("plunger_area", 2e-3), ("port2_area_c", 5e-6)])).unwrap_err();
    assert!(err.contains("port2_area_e = 0"), "{err}");
}
