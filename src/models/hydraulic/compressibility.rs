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

/// The temperature [°C] the fits are taken at for `t` [K]: (4.11)-(4.12) are fits for
/// the working range, and outside −60...150 °C they are held at its ends (the adiabatic
/// fit would turn negative near 227 °C).
fn fit_temperature(t: f64) -> f64 {
    t.clamp(213.15, 423.15) - 273.15
}

/// A modulus in Pa at pressure `p` [Pa] and temperature `t` [K] (held within the fits'
/// −60...150 °C).
pub fn modulus_si(adiabatic: bool, p: f64, t: f64) -> f64 {
    let (p_mpa, t_c) = (p * 1e-6, fit_temperature(t));
    1e6 * if adiabatic { e_ad(p_mpa, t_c) } else { e_iso(p_mpa, t_c) }
}

/// (4.25)-(4.26) the stiffness k_lq = Ē·F0/l of a liquid column of `area` F0 and
/// `length` l, Ē = E_lq(p̄, t) + p̄ at its expected mean pressure `p_mean` [Pa].
pub fn column_stiffness_si(adiabatic: bool, p_mean: f64, t: f64, area: f64, length: f64) -> f64 {
    (modulus_si(adiabatic, p_mean, t) + p_mean) * area / length
}

/// The excess pressure [Pa] up to which (4.14) is used at the temperature `t` [K]: the
/// monograph judges its fits at 100 MPa, and (4.11)'s modulus runs to infinity where
/// 67 + 0.44·t° − 0.4·p vanishes (190 MPa at 20 °C, 101.5 MPa at −60 °C); the range
/// ends at 100 MPa or where the modulus has doubled from its value at 0, the lower
/// (94.75 MPa at 20 °C, 50.75 MPa at −60 °C). Past it the isothermal strain goes on at
/// its tangent modulus there.
pub fn iso_range(t: f64) -> f64 {
    (1e6 * (67.0 + 0.44 * fit_temperature(t)) / 0.8).min(100e6)
}

/// The relative volume change ε(p) of (4.13)-(4.16) and dε/dp [1/Pa], in SI: excess
/// pressure `p` [Pa] (none at p ≤ 0), temperature `t` [K], held within −60...150 °C
/// like the moduli.
pub fn strain_si(adiabatic: bool, p: f64, t: f64) -> (f64, f64) {
    let t_c = fit_temperature(t);
    if p <= 0.0 {
        return (0.0, 1e-6 / if adiabatic { e_ad(0.0, t_c) } else { e_iso(0.0, t_c) });
    }
    if adiabatic {
        return (eps_ad(p * 1e-6, t_c), 1e-6 / e_ad(p * 1e-6, t_c));
    }
    let range = iso_range(t);
    let p_mpa = p.min(range) * 1e-6;
    let (eps, slope) = (eps_iso(p_mpa, t_c), 1e-6 / e_iso(p_mpa, t_c));
    (eps + slope * (p - range).max(0.0), slope)
}

/// G(p) = ∫₀^p p'·ε'(p')/(1 + ε(p'))² dp' [Pa]: the work of compressing the liquid from
/// the atmosphere to the excess pressure `p`, per unit of its uncompressed volume
/// (−∫p dV/V₀ with V = V₀/(1 + ε)). Eight-point Gauss-Legendre in s = ln(1 + p/P_s),
/// P_s = 1/8.2·10⁻³ MPa, which takes out the curvature of (4.12)'s 1 + 8.2·10⁻³p (the
/// plain rule in p loses 4e-7 at 500 MPa): within 1e-13 of G for −60...150 °C and
/// 0.1...500 MPa against a 40 000-interval Simpson sum; the isothermal integral split
/// where its strain changes form.
pub fn compression_work_si(adiabatic: bool, p: f64, t: f64) -> f64 {
    if p <= 0.0 {
        return 0.0;
    }
    let f = |x: f64| {
        let (eps, slope) = strain_si(adiabatic, x, t);
        x * slope / ((1.0 + eps) * (1.0 + eps))
    };
    let range = iso_range(t);
    if !adiabatic && p > range {
        stretched_gauss(0.0, range, f) + stretched_gauss(range, p, f)
    } else {
        stretched_gauss(0.0, p, f)
    }
}

/// ∫_a^b f dp by eight-point Gauss-Legendre in s = ln(1 + p/P_s) (dp = (P_s + p) ds).
fn stretched_gauss(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
    const P_S: f64 = 1e6 / 8.2e-3;
    const NODES: [(f64, f64); 4] = [
        (0.183_434_642_495_649_8, 0.362_683_783_378_362),
        (0.525_532_409_916_329, 0.313_706_645_877_886_9),
        (0.796_666_477_413_626_7, 0.222_381_034_453_374_43),
        (0.960_289_856_497_536_2, 0.101_228_536_290_377_06),
    ];
    let (s_a, s_b) = ((a / P_S).ln_1p(), (b / P_S).ln_1p());
    let (mid, half) = (0.5 * (s_a + s_b), 0.5 * (s_b - s_a));
    let at = |s: f64| {
        let p = P_S * s.exp_m1();
        f(p) * (P_S + p)
    };
    half * NODES.iter().map(|&(x, w)| w * (at(mid - half * x) + at(mid + half * x))).sum::<f64>()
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

    #[test]
    fn compression_work_is_the_integral_of_p_dv() {
        // −∫p dV/V₀ with V/V₀ = 1/(1 + ε): a fine trapezoid sum of p·Δ(1 − 1/(1 + ε)).
        for adiabatic in [true, false] {
            for p_end in [10e6, 100e6, 300e6] {
                let n = 200_000;
                let (mut sum, mut last) = (0.0, 0.0);
                for k in 1..=n {
                    let p = p_end * k as f64 / n as f64;
                    let shrink = 1.0 - 1.0 / (1.0 + strain_si(adiabatic, p, 293.15).0);
                    sum += (p - 0.5 * p_end / n as f64) * (shrink - last);
                    last = shrink;
                }
                let g = compression_work_si(adiabatic, p_end, 293.15);
                assert!((g / sum - 1.0).abs() < 1e-8, "{adiabatic} {p_end}: {g} vs {sum}");
            }
        }
        // Continuous where the isothermal strain changes form.
        let r = iso_range(293.15);
        assert!((r - 94.75e6).abs() < 1.0 && (iso_range(213.15) - 50.75e6).abs() < 1.0 && iso_range(423.15) == 100e6);
        let (a, b) = (strain_si(false, r * (1.0 - 1e-12), 293.15), strain_si(false, r * (1.0 + 1e-12), 293.15));
        assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-15);
    }
}
