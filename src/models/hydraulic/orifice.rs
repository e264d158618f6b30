//! Hydraulic resistance of throttling ports, (4.28)-(4.33).

/// Kind of port: a thin-wall diaphragm (l/d_H ≪ 1) or a nozzle (l/d_H > 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Port {
    Diaphragm,
    Nozzle,
}

/// Resistance coefficient ξ of a thin-wall port against its Reynolds number,
/// (4.31)-(4.33); below Re = 25 the (4.31) form is kept (the monograph gives none).
///
/// (4.33) is printed with the exponent −1; read so it would give ξ = 1.55 at
/// Re = 10⁴ against 2.37 from (4.32), a 35 % jump and a discharge coefficient above
/// the ideal orifice's. With the exponent −2 of (4.32), which we take, the two meet
/// within 1 %: ξ = (0.592 + 5.5·Re^(−1/2))^(−2). At Re = 300, (4.31) and (4.32)
/// differ by 4.5 % as printed; that jump is the monograph's and is kept.
pub fn xi_diaphragm(re: f64) -> f64 {
    if re < 300.0 {
        (1.4 + 1.5 / re).powi(2) // (4.31)
    } else if re < 1e4 {
        (0.592 + 0.27 * re.powf(-1.0 / 6.0)).powi(-2) // (4.32)
    } else {
        (0.592 + 5.5 / re.sqrt()).powi(-2) // (4.33), exponent read as −2
    }
}

/// Resistance coefficient ξ of a nozzle port, (4.30), with the wall friction λ·l/d_H.
pub fn xi_nozzle(re: f64, l_over_d: f64, lambda: f64) -> f64 {
    (1.23 + 58.0 / re * l_over_d).powi(2) + lambda * l_over_d
}

/// (4.28) with one port: β = 0.5·F0³·ρ·(μ·f)⁻², μ = ξ^(−1/2), so β = 0.5·F0³·ρ·ξ/f².
pub fn beta(plunger_area: f64, port_area: f64, rho: f64, xi: f64) -> f64 {
    0.5 * plunger_area.powi(3) * rho * xi / (port_area * port_area)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thin_wall_correlations_at_the_range_limits() {
        let jump = |re: f64| xi_diaphragm(re * (1.0 + 1e-12)) / xi_diaphragm(re * (1.0 - 1e-12)) - 1.0;
        // (4.31) -> (4.32) at Re = 300: 1.974 -> 2.062, the monograph's +4.5 % jump.
        assert!((xi_diaphragm(299.9999) - 1.974).abs() < 1e-3 && (xi_diaphragm(300.0) - 2.062).abs() < 1e-3);
        assert!((jump(300.0) - 0.0448).abs() < 1e-3, "{}", jump(300.0));
        // (4.32) -> (4.33) at Re = 10^4 with the exponent read as -2: within 1 %.
        assert!(jump(1e4).abs() < 0.01, "{}", jump(1e4));
        // At high Re the discharge coefficient ξ^(-1/2) falls to the sharp-edged 0.592.
        assert!(xi_diaphragm(1e6) > xi_diaphragm(1e5) && (xi_diaphragm(1e9).powf(-0.5) - 0.592).abs() < 1e-3);
    }

    #[test]
    fn beta_of_a_port() {
        // F0 = 20 cm², f = 5 mm², ρ = 850, ξ = 2: β = 0.5·(2e-3)³·850·2/(5e-6)² = 272 kN·s²/m².
        assert!((beta(2e-3, 5e-6, 850.0, 2.0) - 272e3).abs() < 1e-6);
    }
}
