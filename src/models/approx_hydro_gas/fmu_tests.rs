//! Unit tests of the approximated gear FMU model.

mod tests {
    use super::super::*;

    /// The GA-500's defaults with the liquid rigid (its pretension zone S_0/k_liquid 1e-25 m,
    /// beyond what the FMU's range lets a host set): the checks below are of (9.9) and
    /// (9.18) themselves, to 1e-9.
    fn defaults() -> Vec<f64> {
        let mut v: Vec<f64> = VARS[2].iter().map(|v| v.start).collect();
        v[K_LIQUID] = 1e30;
        v
    }

    #[test]
    fn a_tabulated_beta_adds_its_resistance() {
        // (9.18) with β(q) linear from 0.2 to 0.6 MN·s²/m² over 0...0.1 m: at 1 m/s of the
        // coupling (0.5 m/s per gear) S = S_R(q) + β(q)·0.25, E_abs = 2·0.25·∫β dq.
        let mut v = defaults();
        v[BETA_MODE] = 1.0;
        (v[BETA_Q_1], v[BETA_Q_1 + 1], v[BETA_1], v[BETA_1 + 1]) = (0.0, 0.1, 0.2e6, 0.6e6);
        let mut m = ApproximatedHydroGasGear::new(&v).unwrap();
        let a = m.a;
        let (dt, mut q) = (1e-4, 0.0);
        for _ in 0..1000 {
            q -= dt;
            m.substep(&[q, -1.0], dt);
        }
        let mut out = vec![0.0; N_VARS];
        m.write_outputs(&mut out);
        let qg = 0.05;
        let beta = 0.2e6 + 0.4e6 * qg / 0.1;
        let s = -out[coupling::S];
        assert!((s / (a.gas_force(qg) + beta * 0.25) - 1.0).abs() < 1e-9, "{s}");
        let absorbed = 2.0 * 0.25 * (0.2e6 * qg + 0.5 * 4e6 * qg * qg);
        assert!((out[coupling::E_ABS] / absorbed - 1.0).abs() < 1e-6, "{} vs {absorbed}", out[coupling::E_ABS]);
    }

    #[test]
    fn a_gear_not_compressed_carries_nothing() {
        // (9.9)'s sign q: at q = 0 and in tension no force, whatever v.
        let mut m = ApproximatedHydroGasGear::new(&defaults()).unwrap();
        let mut out = vec![0.0; N_VARS];
        for (q, v) in [(0.0, 0.0), (0.01, 1.0), (0.02, -1.0), (-1e-3, -1.0), (0.0, 2.0)] {
            m.substep(&[q, v], 1e-3);
            m.write_outputs(&mut out);
            let expect_zero = q >= 0.0;
            assert_eq!(out[coupling::S] == 0.0, expect_zero, "q {q}, v {v}: S {}", out[coupling::S]);
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        for (vr, value, name) in [(S_0, 0.0, "S_0"), (N, 1.0, "n"), (P_2, -1.0, "p_2"), (STROKE, 0.13, "r*stroke")] {
            let mut v = defaults();
            v[vr] = value;
            let e = ApproximatedHydroGasGear::new(&v).unwrap_err();
            assert!(e.contains(name), "{e}");
        }
    }

    #[test]
    fn work_is_stored_and_dissipated_exactly() {
        // A compression at 1 m/s to 50 mm of one gear: E_abs from the hydraulic factor
        // alone, p₂·v₁²·Π per gear.
        let mut m = ApproximatedHydroGasGear::new(&defaults()).unwrap();
        let a = m.a;
        let (dt, mut q) = (1e-3, 0.0);
        for _ in 0..100 {
            q -= 1.0 * dt;
            m.substep(&[q, -1.0], dt);
        }
        let mut out = vec![0.0; N_VARS];
        m.write_outputs(&mut out);
        let qg = 0.05;
        let expected = 2.0 * a.p2 * 0.25 * a.gas_energy(qg);
        assert!((out[coupling::E_ABS] / expected - 1.0).abs() < 1e-9, "{} vs {expected}", out[coupling::E_ABS]);
        assert!((out[coupling::E_STORED] / (2.0 * a.gas_energy(qg)) - 1.0).abs() < 1e-9);
    }
}

mod table_tests {
    use super::super::*;

    #[test]
    fn a_table_that_does_not_increase_is_refused() {
        let mut v: Vec<f64> = VARS[2].iter().map(|v| v.start).collect();
        v[BETA_MODE] = 1.0;
        v[N_BETA] = 3.0;
        (v[BETA_Q_1], v[BETA_Q_1 + 1], v[BETA_Q_1 + 2]) = (0.0, 0.05, 0.05);
        let e = ApproximatedHydroGasGear::new(&v).unwrap_err();
        assert!(e.contains("beta_q_3") && e.contains("increase"), "{e}");
        v[BETA_MODE] = 2.0;
        v[OPT_FORCE] = 0.5e6;
        let e = ApproximatedHydroGasGear::new(&v).unwrap_err();
        assert!(e.contains("opt_force"), "{e}");
    }
}
