//! The gas flow between chambers of chapter 8, (8.30)-(8.39), against direct numerical
//! solutions of the same equations and the physics they state: the jet velocity from
//! Bernoulli's equation with the pressure function, choking at the speed of sound, the
//! effective co-volume (8.31) of a known equation of state.

use railfmu::gas::flow::{critical_ratio, effective_covolume, molar_flow, Channel, Jet, Source};
use railfmu::gas::laws::VAN_DER_WAALS_N2;
use railfmu::gas::nitrogen::{K_ADIABATIC as K, MOLAR_MASS, R};
use railfmu::gas::Law;

/// A jet of nitrogen at 20 MPa, 300 K with the co-volume fraction `beta`.
fn jet(beta: f64) -> Jet {
    let rho = 200.0;
    Jet { p: 20e6, rho, b: beta * MOLAR_MASS / rho, molar_mass: MOLAR_MASS }
}

/// ∫ dp/ρ(p) from σ·p to p along the adiabat (8.34)-(8.35), composite Simpson in p.
fn pressure_function(j: &Jet, sigma: f64) -> f64 {
    railfmu::numeric::simpson(sigma * j.p, j.p, 20_000, |p| 1.0 / j.density(p / j.p))
}

/// (8.36): v²/2 = ∫dp/ρ. The solution in the code matches the direct integral; (8.37)
/// as printed (a minus sign and no factor 2 on the co-volume term) does not.
#[test]
fn jet_velocity_solves_bernoullis_equation() {
    let mut worst_printed = 0.0f64;
    for beta in [-0.1, 0.0, 0.1, 0.3] {
        let j = jet(beta);
        for sigma in [0.3, 0.5, 0.7, 0.9] {
            let direct = (2.0 * pressure_function(&j, sigma)).sqrt();
            let v = j.velocity(sigma);
            assert!((v / direct - 1.0).abs() < 1e-9, "beta {beta}, sigma {sigma}: {v} vs {direct}");
            worst_printed = worst_printed.max((j.velocity_as_printed(sigma) / direct - 1.0).abs());
        }
    }
    println!("(8.37) as printed: up to {:.1} % off the direct integral", 100.0 * worst_printed);
    assert!(worst_printed > 0.05, "the printed (8.37) differs from (8.36) by {worst_printed}");
}

/// Saint-Venant–Wantzel (b = 0): the flow chokes at (2/(k+1))^(k/(k−1)) = 0.5283; the
/// monograph's 0.538 (line 2066) is the critical ratio of k = 1.343.
#[test]
fn ideal_gas_chokes_at_0_528_not_0_538() {
    let exact = (2.0 / (K + 1.0)).powf(K / (K - 1.0));
    let s = critical_ratio(0.0);
    assert!((s - exact).abs() < 1e-8, "{s} vs {exact}");
    assert!((s - 0.5283).abs() < 5e-5, "{s}");
    // Which k gives the printed value.
    let ratio = |k: f64| (2.0 / (k + 1.0)).powf(k / (k - 1.0));
    let (mut lo, mut hi) = (1.2, 1.4);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid) > 0.538 {
            lo = mid
        } else {
            hi = mid
        }
    }
    println!("sigma_cr = {s:.4} at k = 1.4; 0.538 needs k = {lo:.3}");
    assert!((lo - 1.343).abs() < 0.002, "{lo}");
}

/// At the critical ratio the jet moves at the speed of sound of the gas of (8.30) at the
/// jet's state, c² = (∂p/∂ρ)_s = k·p·w²/(μ·(w − b)), w = μ/ρ: choking is the sonic throat,
/// for the real gas as for the ideal one.
#[test]
fn choked_jet_is_sonic() {
    for beta in [-0.2, 0.0, 0.15, 0.4] {
        let j = jet(beta);
        let s = critical_ratio(beta);
        let rho = j.density(s);
        let w = MOLAR_MASS / rho;
        let c2 = K * s * j.p * w * w / (MOLAR_MASS * (w - j.b));
        let v = j.velocity(s);
        println!("beta {beta:+.2}: sigma_cr {s:.4}, v {v:.1} m/s, c {:.1} m/s", c2.sqrt());
        assert!((v * v / c2 - 1.0).abs() < 1e-6, "beta {beta}: v² {} vs c² {c2}", v * v);
    }
    // The co-volume lowers the critical ratio (the monograph: σ_cr depends on the state).
    assert!(critical_ratio(0.3) < critical_ratio(0.0) && critical_ratio(-0.2) > critical_ratio(0.0));
}

/// Figure 8.3: G rises as σ falls to σ_cr and stays at its maximum below, for the ideal
/// gas, Van der Waals and (8.40).
#[test]
fn flow_rises_to_its_critical_value_and_stays() {
    for code in [0, 3, 2] {
        let law = Law::from_code(code).unwrap();
        let (p, t) = (20e6, 320.0);
        let n = law.as_law().moles(p, 1.0, t).unwrap();
        let from = Source { p, t, rho: n * MOLAR_MASS, molar_mass: MOLAR_MASS };
        let ch = Channel { area: 1e-5, xi: 2.0 };
        let flows: Vec<_> = (1..200).map(|i| molar_flow(law.as_law(), from, p * (1.0 - i as f64 / 200.0), ch).unwrap()).collect();
        let top = flows.iter().map(|f| f.moles_per_s).fold(0.0, f64::max);
        let mut dip = 0.0f64;
        for w in flows.windows(2) {
            dip = dip.max((w[0].moles_per_s - w[1].moles_per_s) / top);
            if w[0].choked() {
                assert_eq!(w[1].moles_per_s, w[0].moles_per_s, "law {code}: choked flow is constant");
            }
        }
        println!("law {code}: largest fall of G as sigma drops {dip:.2e} of G_max");
        let choked = flows.iter().find(|f| f.choked()).unwrap();
        println!(
            "{}: nitrogen at 20 MPa, 320 K chokes below sigma = {:.4}, G_max = {:.3} mol/s through 10 mm2",
            law.as_law().name(),
            choked.sigma_critical,
            top
        );
        assert!(flows.iter().any(|f| !f.choked()));
        // Ideal 0.5283; the real gas of (8.30) a little lower where b > 0, higher where the
        // attraction makes b < 0 (Van der Waals at 320 K).
        assert!((choked.sigma_critical - 0.5283).abs() < 0.01, "{}", choked.sigma_critical);
        // With b from the mean pressure, which moves with σ, G has its largest value a
        // little above σ_cr of the final b: dips of 1.7e-5 (Van der Waals) and 1.2e-4
        // ((8.40), whose z jumps where the mean pressure crosses p_r = 5).
        assert!(dip < 2e-4, "law {code}: G falls by {dip} of its maximum as sigma drops");
    }
}

/// (8.31) for Van der Waals: b_eff = (z − 1)·R·T/p tends at low pressure to the second
/// virial coefficient b − a/(R·T), and equals b at the Boyle-like limit of high T.
#[test]
fn effective_covolume_of_van_der_waals() {
    let c = VAN_DER_WAALS_N2;
    for t in [250.0, 300.0, 400.0] {
        let b = effective_covolume(&c, 1e4, t).unwrap();
        let virial = c.b - c.a / (R * t);
        assert!((b - virial).abs() < 1e-3 * c.b, "T {t}: {b} vs {virial}");
    }
}
