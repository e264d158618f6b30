//! The restoring force of a gas chamber against the plunger stroke, chapter 5:
//! the real-gas isotherm (5.1)-(5.2), the closed form (5.5) for the Van der Waals and
//! Dieterici gases, the polytropic approximation (5.6) and its index (5.7)-(5.9).
//!
//! A chamber of initial volume V₀ under a plunger of area F₀ has the volume
//! V = V₀·(1 − r·q) at the stroke q, r = F₀/V₀.

use super::laws::{Cubic, GasError, GasLaw};
use super::nitrogen::R;

/// (5.2) with T₀ ≠ T: the pressure p₀T at temperature `t` of the gas filled to `p0` at
/// `t0` in the same volume (the same moles), p₀T/(z(p₀T,T)·T) = p₀/(z(p₀,T₀)·T₀).
pub fn pressure_at<L: GasLaw>(law: &L, p0: f64, t0: f64, t: f64) -> Result<f64, GasError> {
    let n_per_v = law.moles(p0, 1.0, t0)?;
    law.pressure(n_per_v, 1.0, t)
}

/// (5.1)-(5.2): isothermal force F₀·p at the stroke `q` of the real gas that is at
/// pressure `p0t` at q = 0 and the temperature `t` of the compression.
pub fn isothermal_force<L: GasLaw>(law: &L, p0t: f64, t: f64, area: f64, r: f64, q: f64) -> Result<f64, GasError> {
    let n_per_v0 = law.moles(p0t, 1.0, t)?;
    Ok(area * law.pressure(n_per_v0, 1.0 - r * q, t)?)
}

/// (5.5): S_R(q) of a Van der Waals (d = 2) or Dieterici (d = 5/3) gas of `n` moles in
/// V₀, isothermal for k = 1, adiabatic for k = 1.4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClosedForm {
    /// S₀T = p₀T·F₀ [N].
    pub s0: f64,
    /// r₁d = F₀/(V₀ − b_d·ν) and r₂ = r = F₀/V₀ [1/m].
    pub r1: f64,
    pub r2: f64,
    /// A_d = a_d·p₀T⁻¹·(ν/V₀)^d.
    pub a: f64,
    pub d: f64,
    pub k: f64,
}

impl ClosedForm {
    pub fn new(gas: &Cubic, n: f64, v0: f64, p0t: f64, area: f64, k: f64) -> ClosedForm {
        ClosedForm { s0: p0t * area, r1: area / (v0 - gas.b * n), r2: area / v0, a: gas.a / p0t * (n / v0).powf(gas.d), d: gas.d, k }
    }

    /// (5.5) S_R = S₀T/(1 − r₁q)^k·[1 + A·(1 − (1 − r₁q)^k/(1 − r₂q)^d)]; `None` once
    /// the stroke reaches the co-volume (1 − r₁q ≤ 0).
    pub fn force(&self, q: f64) -> Option<f64> {
        let y = 1.0 - self.r1 * q;
        if y <= 0.0 {
            return None;
        }
        let yk = y.powf(self.k);
        Some(self.s0 / yk * (1.0 + self.a * (1.0 - yk / (1.0 - self.r2 * q).powf(self.d))))
    }
}

/// (5.6) S_R = S₀m·(1 − r·q)^(−n).
pub fn polytropic_force(s0: f64, r: f64, n: f64, q: f64) -> f64 {
    s0 * (1.0 - r * q).powf(-n)
}

/// (5.7) the index n through the point (q*, S*): n = ln(S*/S₀m)/(−ln(1 − r·q*)).
pub fn polytropic_index(s0: f64, r: f64, q_star: f64, s_star: f64) -> f64 {
    (s_star / s0).ln() / -(1.0 - r * q_star).ln()
}

/// A collision test of a GA-500 as Table 5.4 reports it, and the constants of (5.8)-(5.9).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IndexFromTest {
    /// Friction coefficient κ of the seals (0.1).
    pub kappa: f64,
    /// Reduced stroke Δ₁ of the low-pressure piston to its stops (0.02 m).
    pub delta_1: f64,
    /// S_R2(0) [N] and r₂ [1/m] of the high-pressure chamber (142 kN, 8.57 1/m).
    pub s20: f64,
    pub r2: f64,
}

impl IndexFromTest {
    /// (5.8)-(5.9) for the largest force `s_max` [N] at the largest compression `q_max`
    /// [m]: S_R2 = S/(1 + κ), q_m2 = q_m − Δ₁ − S_R2/k_lq,a with the adiabatic liquid
    /// stiffness k_lq,a = 2.5·10²·(1 + S_R2[MN]) MN/m.
    pub fn index(&self, q_max: f64, s_max: f64) -> f64 {
        let s_r2 = s_max / (1.0 + self.kappa);
        let k_lq = 2.5e8 * (1.0 + s_r2 * 1e-6);
        let q_m2 = q_max - self.delta_1 - s_r2 / k_lq;
        (s_r2 / self.s20).ln() / -(1.0 - self.r2 * q_m2).ln()
    }
}

/// Moles of an ideal gas at `p`, `v`, `t` (for comparisons).
pub fn ideal_moles(p: f64, v: f64, t: f64) -> f64 {
    p * v / (R * t)
}

#[cfg(test)]
mod tests {
    use super::super::laws::{Ideal, VAN_DER_WAALS_N2};
    use super::*;

    #[test]
    fn closed_form_is_the_cubic_law_on_its_isotherm_and_isentrope() {
        // (5.5) with k = 1 is (7.2) at constant T; with k = 1.4, (7.2) along (7.8).
        let (v0, area, t, p0) = (3.3e-3, 0.0284, 273.15, 5e6);
        let gas = VAN_DER_WAALS_N2;
        let n = gas.moles(p0, v0, t).unwrap();
        for k in [1.0, 1.4] {
            let c = ClosedForm::new(&gas, n, v0, p0, area, k);
            for q in [0.02, 0.05, 0.08] {
                let v = v0 * (1.0 - c.r2 * q);
                let tq = t * ((v0 - gas.b * n) / (v - gas.b * n)).powf(k - 1.0);
                let direct = area * gas.pressure(n, v, tq).unwrap();
                assert!((c.force(q).unwrap() / direct - 1.0).abs() < 1e-12, "k = {k}, q = {q}");
            }
        }
    }

    #[test]
    fn ideal_isotherm_is_boyle() {
        let s = isothermal_force(&Ideal, 5e6, 273.15, 0.0284, 8.57, 0.05).unwrap();
        assert!((s / (0.0284 * 5e6 / (1.0 - 8.57 * 0.05)) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn index_reproduces_its_point() {
        let n = polytropic_index(1e5, 8.0, 0.1, polytropic_force(1e5, 8.0, 1.7, 0.1));
        assert!((n - 1.7).abs() < 1e-12);
    }
}
