//! Hydraulic resistance of throttling ports, (4.28)-(4.33).

/// Kind of port: a thin-wall diaphragm (l/d_H ≪ 1) or a nozzle (l/d_H > 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Port {
    Diaphragm,
    Nozzle,
}

/// Resistance coefficient ξ of a thin-wall port against its Reynolds number,
/// (4.31)-(4.33) in Re_p; below Re_p = 25 the (4.31) form is kept (the monograph gives
/// none), down to [`RE_FLOOR`].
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

/// Where (4.30) holds: 10² < Re_p < 1.5·10⁵ (line 1330); (4.31) from Re_p = 25 on.
pub const NOZZLE_RE: (f64, f64) = (1e2, 1.5e5);
pub const DIAPHRAGM_RE_MIN: f64 = 25.0;
/// Below this outlet-to-inlet pressure ratio a nozzle takes the thin wall's ξ (line 1349).
pub const THIN_WALL_BELOW: f64 = 0.42;
/// The smallest Re_p used: below it (4.30)/(4.31) are continued no further, so that a port
/// at rest keeps a finite resistance and the plunger can start.
pub const RE_FLOOR: f64 = 1.0;

/// A port's shape: kind, hydraulic diameter d_H [m], l/d_H and the wall friction λ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    pub kind: Port,
    pub d_h: f64,
    pub l_over_d: f64,
    pub lambda: f64,
}

/// ξ of a port and how it was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PortXi {
    pub xi: f64,
    /// Re_p = (d_H/ν)·√(2Δp/ρ) of (4.30)-(4.33).
    pub re_p: f64,
    /// Pressure drop Δp = ρ·ξ·u²/2 [Pa].
    pub dp: f64,
    /// A nozzle with its outlet below 0.42 of its inlet: ξ at least the thin wall's.
    pub thin_wall: bool,
    /// Whether Re_p lies where the correlation in use holds.
    pub in_range: bool,
    /// The port's kind.
    pub kind: Port,
}

/// ξ of a port through which the liquid (kinematic viscosity ν, density ρ) passes at the
/// mean velocity `u` [m/s] into the outlet pressure `p_out` [Pa]. The correlations are in
/// Re_p = (d_H/ν)·√(2Δp/ρ); with Δp = ρ·ξ·u²/2 that is Re_p = Re_u·√ξ(Re_p), Re_u = u·d_H/ν,
/// solved here (Re_p² − Re_u²·ξ(Re_p) rises with Re_p, by bisection in ln Re_p). A nozzle
/// whose outlet falls below 0.42 of its inlet p_out + Δp takes the thin wall's ξ
/// (4.31)-(4.33) where that is the larger (line 1349: ξ "may reach 2...2.8"; read as a
/// rise of the resistance, never a fall below the nozzle's own laminar friction).
pub fn port_xi(shape: &Shape, u: f64, nu: f64, rho: f64, p_out: f64) -> PortXi {
    let re_u = u.abs() * shape.d_h / nu;
    let solve = |xi: &dyn Fn(f64) -> f64| -> f64 {
        if re_u <= 0.0 {
            return RE_FLOOR;
        }
        let g = |x: f64| 2.0 * x - 2.0 * re_u.ln() - xi(x.exp()).ln();
        let (mut lo, mut hi) = ((1e-6f64).ln(), (1e12f64).ln());
        // 64 halvings of the 41.4-wide bracket in ln Re_p: to rounding.
        for _ in 0..64 {
            let mid = 0.5 * (lo + hi);
            if g(mid) < 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        (0.5 * (lo + hi)).exp().max(RE_FLOOR)
    };
    let nozzle = |re: f64| xi_nozzle(re, shape.l_over_d, shape.lambda);
    let flow = |xi_of: &dyn Fn(f64) -> f64, range: (f64, f64), thin_wall: bool| {
        let re_p = solve(xi_of);
        let xi = xi_of(re_p);
        PortXi { xi, re_p, dp: 0.5 * rho * xi * u * u, thin_wall, in_range: re_p > range.0 && re_p < range.1, kind: shape.kind }
    };
    match shape.kind {
        Port::Diaphragm => flow(&xi_diaphragm, (DIAPHRAGM_RE_MIN, f64::INFINITY), false),
        Port::Nozzle => {
            let n = flow(&nozzle, NOZZLE_RE, false);
            if p_out < THIN_WALL_BELOW * (p_out + n.dp) {
                // The rule raises ξ to the thin wall's ("may reach 2...2.8"); where the
                // nozzle's wall friction is the larger (laminar flow) it keeps that.
                flow(&|re: f64| nozzle(re).max(xi_diaphragm(re)), NOZZLE_RE, true)
            } else {
                n
            }
        }
    }
}

/// (4.28) with one port: β = 0.5·F0³·ρ·(μ·f)⁻², μ = ξ^(−1/2), so β = 0.5·F0³·ρ·ξ/f².
pub fn beta(plunger_area: f64, port_area: f64, rho: f64, xi: f64) -> f64 {
    0.5 * plunger_area.powi(3) * rho * xi / (port_area * port_area)
}

/// One section of a throttling channel: its port area in compression and in extension
/// [m²] and its shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Section {
    pub area_c: f64,
    pub area_e: f64,
    pub shape: Shape,
}

/// (4.29) with (4.28): β of a channel of sections in series, the liquid passing them in
/// their order into the outlet pressure `p_out`, at plunger rate `v` [m/s] (`extension`:
/// the extension areas). Each section k passes the same volume flow F0·v at its own
/// velocity u_k = F0·v/f_k, so its ξ_k is found in its own Re_p, with its own outlet
/// pressure (p_out plus the drops of the sections after it: the back-pressure rule of a
/// nozzle judged where it discharges), and the drops add:
/// Δp = Σ ρ·ξ_k·u_k²/2, i.e. ξ = Σ (f_m/f_k)²·ξ_k over the smallest area f_m (4.29) and
/// β = 0.5·F0³·ρ·Σ ξ_k/f_k². Returns β and the section the range note should name: the
/// one nearest the outlet outside its correlation's range, else the one with the largest
/// drop.
pub fn series_beta(plunger_area: f64, sections: &[Section], extension: bool, v: f64, nu: f64, rho: f64, p_out: f64) -> (f64, PortXi) {
    let (mut beta_sum, mut p_down) = (0.0, p_out);
    let mut named: Option<PortXi> = None;
    for section in sections.iter().rev() {
        let area = if extension { section.area_e } else { section.area_c };
        let port = port_xi(&section.shape, plunger_area * v.abs() / area, nu, rho, p_down);
        beta_sum += beta(plunger_area, area, rho, port.xi);
        p_down += port.dp;
        named = match named {
            Some(n) if !n.in_range || (port.in_range && n.dp >= port.dp) => Some(n),
            _ => Some(port),
        };
    }
    (beta_sum, named.expect("a channel has at least one section"))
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

    const NOZZLE: Shape = Shape { kind: Port::Nozzle, d_h: 2.5e-3, l_over_d: 2.0, lambda: 0.03 };

    #[test]
    fn reynolds_number_is_the_pressure_drops() {
        // Re_p = (d/ν)·√(2Δp/ρ) at the solution, for both kinds and flows from creeping to fast.
        for shape in [NOZZLE, Shape { kind: Port::Diaphragm, ..NOZZLE }] {
            for u in [0.01, 0.3, 3.0, 30.0, 300.0] {
                let (nu, rho) = (2e-5, 850.0);
                let f = port_xi(&shape, u, nu, rho, f64::INFINITY);
                let from_dp = shape.d_h / nu * (2.0 * f.dp / rho).sqrt();
                assert!((f.re_p / from_dp - 1.0).abs() < 1e-9 || f.re_p == RE_FLOOR, "{shape:?} u {u}: {} vs {from_dp}", f.re_p);
            }
        }
    }

    #[test]
    fn slow_nozzle_flow_is_nearly_poiseuille() {
        // Low Re_p: ξ ≈ (58·l/d/Re_p)², so Δp → 29·ρ·ν·l·u/d² (the 1.23 of (4.30) adds a little).
        let (nu, rho, u) = (2e-4, 850.0, 0.2);
        let f = port_xi(&NOZZLE, u, nu, rho, f64::INFINITY);
        let l = NOZZLE.l_over_d * NOZZLE.d_h;
        let poiseuille = 29.0 * rho * nu * l * u / (NOZZLE.d_h * NOZZLE.d_h);
        assert!(f.dp > poiseuille && f.dp < 1.3 * poiseuille, "{} against {poiseuille}", f.dp);
        assert!(!f.in_range, "Re_p {} lies below (4.30)'s 10^2", f.re_p);
    }

    #[test]
    fn back_pressure_raises_a_nozzles_resistance_to_the_thin_walls() {
        // Fast flow: the nozzle's ξ tends to 1.23² + λ·l/d = 1.57; with the outlet below 0.42 of the
        // inlet the thin wall's 2...2.8.
        let (nu, rho, u) = (2e-5, 850.0, 30.0);
        let open = port_xi(&NOZZLE, u, nu, rho, 1e9);
        let low = port_xi(&NOZZLE, u, nu, rho, 0.1e6);
        assert!(!open.thin_wall && open.xi > 1.57 && open.xi < 1.7, "{open:?}");
        assert!(low.thin_wall && low.xi > 2.0 && low.xi < 2.8, "{low:?}");
    }

    #[test]
    fn sections_in_series_add_their_drops_4_29() {
        // Two equal thin-wall sections pass the same flow at the same Re_p: exactly twice
        // the one's β (thin-wall ξ has no back-pressure rule).
        let (nu, rho, f0) = (2e-5, 850.0, 2e-3);
        let thin = Section { area_c: 5e-6, area_e: 4e-6, shape: Shape { kind: Port::Diaphragm, ..NOZZLE } };
        for v in [0.01, 0.15, 0.6] {
            let (one, _) = series_beta(f0, &[thin], false, v, nu, rho, 0.1e6);
            let (two, _) = series_beta(f0, &[thin, thin], false, v, nu, rho, 0.1e6);
            assert!((two / one - 2.0).abs() < 1e-12, "v {v}: {two} vs 2 x {one}");
            // A wide second section adds its (f_m/f_k)² share of (4.29) and nothing more.
            let wide = Section { area_c: 50e-6, area_e: 50e-6, ..thin };
            let (with_wide, _) = series_beta(f0, &[thin, wide], false, v, nu, rho, 0.1e6);
            let wide_alone = series_beta(f0, &[wide], false, v, nu, rho, 0.1e6).0;
            assert!((with_wide - one - wide_alone).abs() < 1e-9 * with_wide && wide_alone < 0.02 * one);
        }
        // A nozzle discharging into the outlet at 0.1 MPa falls under the 0.42 rule at 0.6
        // m/s; followed by an equal thin-wall section its outlet is that section's inlet,
        // above 0.42 of its own: it keeps the nozzle's ξ.
        let nozzle = Section { area_c: 5e-6, area_e: 5e-6, shape: NOZZLE };
        let (_, alone) = series_beta(f0, &[nozzle], false, 0.6, nu, rho, 0.1e6);
        let behind = port_xi(&NOZZLE, f0 * 0.6 / 5e-6, nu, rho, 0.1e6 + port_xi(&thin.shape, f0 * 0.6 / 5e-6, nu, rho, 0.1e6).dp);
        let (b, _) = series_beta(f0, &[nozzle, thin], false, 0.6, nu, rho, 0.1e6);
        let thin_b = series_beta(f0, &[thin], false, 0.6, nu, rho, 0.1e6).0;
        assert!(alone.thin_wall && !behind.thin_wall, "{alone:?} {behind:?}");
        assert!((b - thin_b - beta(f0, 5e-6, rho, behind.xi)).abs() < 1e-9 * b);
    }

    #[test]
    fn beta_of_a_port() {
        // F0 = 20 cm², f = 5 mm², ρ = 850, ξ = 2: β = 0.5·(2e-3)³·850·2/(5e-6)² = 272 kN·s²/m².
        assert!((beta(2e-3, 5e-6, 850.0, 2.0) - 272e3).abs() < 1e-6);
    }
}
