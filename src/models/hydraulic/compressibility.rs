//! AMG-10 compressibility, (4.10)-(4.17): the moduli E [MPa] against the excess pressure
//! p [MPa] and the temperature t [°C], in the monograph's units; [`modulus_si`] converts.

/// (4.11) isothermal modulus E_lq.iso = 10⁵/(67 + 0.44·t − 0.4·p) [MPa].
pub fn e_iso(p: f64, t: f64) -> f64 {
    1e5 / (67.0 + 0.44 * t - 0.4 * p)
}

/// (4.12) adiabatic modulus E_lq.ad = 18.4·10²·(1 − 4.4·10⁻³·t)(1 + 8.2·10⁻³·p) [MPa].
pub fn e_ad(p: f64, t: f64) -> f64 {
    18.4e2 * (1.0 - 4.4e-3 * t) * (1.0 + 8.2e-3 * p)
}

/// (4.13)-(4.14) relative volume change, isothermal: ∫₀^p dp/E_iso = (67 + 0.44t − 0.2p)·p·10⁻⁵.
pub fn eps_iso(p: f64, t: f64) -> f64 {
    (67.0 + 0.44 * t - 0.2 * p) * p * 1e-5
}

/// (4.16) relative volume change, adiabatic: ln(1 + 8.2·10⁻³p) / (8.2·10⁻³·E_ad(0, t)).
pub fn eps_ad(p: f64, t: f64) -> f64 {
    (1.0 + 8.2e-3 * p).ln() / (8.2e-3 * e_ad(0.0, t))
}

/// (4.15) and (4.17): the approximations ε ≈ p/E(0, t).
pub fn eps_iso_approx(p: f64, t: f64) -> f64 {
    p / e_iso(0.0, t)
}
pub fn eps_ad_approx(p: f64, t: f64) -> f64 {
    p / e_ad(0.0, t)
}

/// A modulus in Pa at pressure `p` [Pa] and temperature `t` [K].
pub fn modulus_si(adiabatic: bool, p: f64, t: f64) -> f64 {
    let (p_mpa, t_c) = (p * 1e-6, t - 273.15);
    1e6 * if adiabatic { e_ad(p_mpa, t_c) } else { e_iso(p_mpa, t_c) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn volume_changes_integrate_the_moduli() {
        // (4.13): dε/dp = 1/E for both processes.
        for (eps, e) in [(eps_iso as fn(f64, f64) -> f64, e_iso as fn(f64, f64) -> f64), (eps_ad, e_ad)] {
            for p in [0.0, 10.0, 50.0, 100.0] {
                let d = (eps(p + 1e-4, 20.0) - eps(p - 1e-4, 20.0)) / 2e-4;
                assert!((d * e(p, 20.0) - 1.0).abs() < 1e-6, "p = {p}");
            }
        }
    }
}
