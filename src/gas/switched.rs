//! Chapters 5 and 7's choice of the equation of state at each moment (lines 1490-1492,
//! 1740-1745): the ideal gas at low pressure, Van der Waals while the chamber is at
//! least 3 times the occupied volume ν·b₂ of its molecules, the second Dieterici
//! equation while it is at least 3 times ν·b₅/₃; beyond that no law of the monograph
//! covers the state ("other equations of state such as Van Laar's").
//!
//! The text switches outright; a switch at a given state would make the pressure jump
//! (the laws differ by some per cent there), and with it the force and the energy. Here
//! the laws are blended over a band around each switch by a smooth step, so that
//! p(ν, V, T) is one smooth equation of state: the temperature stays a continuous state,
//! the pressure a continuous function of it, and (∂p/∂T)_V, the isentrope and the
//! internal energy all follow from the one p.
//!
//! The bands (a choice; the text gives a sharp boundary "assuming approximately 10 per
//! cent error"): the ideal gas below 18 MPa of ideal-gas pressure νRT/V, Van der Waals
//! from 22 MPa; Van der Waals above V = 3.3·ν·b₂, Dieterici below 2.7·ν·b₂ (the text's
//! 3·ν·b₂ in the middle of each band). The text's "temperature about 0 °C" for the
//! ideal gas is left out: at the temperatures a gear's gas reaches the ideal gas is no
//! worse there.

use super::laws::{GasError, GasLaw, Range, DIETERICI_N2, VAN_DER_WAALS_N2};
use super::nitrogen::R;

/// The ideal gas's band of ideal-gas pressure [Pa].
const IDEAL_BAND: (f64, f64) = (18e6, 22e6);
/// Van der Waals' band of V/(ν·b₂).
const VDW_BAND: (f64, f64) = (2.7, 3.3);
/// Dieterici holds while V ≥ 3·ν·b₅/₃.
const DIETERICI_LIMIT: f64 = 3.0;

/// The smooth step 3s² − 2s³ of x over the band (0 below, 1 above) and its derivative.
fn smooth(x: f64, band: (f64, f64)) -> (f64, f64) {
    let w = band.1 - band.0;
    let s = ((x - band.0) / w).clamp(0.0, 1.0);
    (s * s * (3.0 - 2.0 * s), 6.0 * s * (1.0 - s) / w)
}

/// The switched law of nitrogen.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Switched;

impl Switched {
    /// Pressure and (∂p/∂T)_V of the blend.
    fn blend(&self, n: f64, v: f64, t: f64) -> Result<(f64, f64), GasError> {
        if !(n > 0.0 && v > 0.0 && t > 0.0 && n.is_finite() && v.is_finite() && t.is_finite()) {
            return Err(GasError::Domain { moles: n, volume: v, temperature: t });
        }
        let ideal = n * R * t / v;
        // Weight of the ideal gas: 1 below the band, falling to 0 above it.
        let (up, d_up) = smooth(ideal, IDEAL_BAND);
        let w_ideal = 1.0 - up;
        let dw_ideal_dt = -d_up * n * R / v;
        // Weight of Van der Waals against Dieterici, by V/(ν·b₂).
        let (w_vdw, _) = smooth(v / (n * VAN_DER_WAALS_N2.b), VDW_BAND);
        let real = |law: &dyn GasLaw| law.pressure_and_dp_dt(n, v, t);
        let (rest, d_rest) = if w_ideal == 1.0 {
            (0.0, 0.0)
        } else if w_vdw == 1.0 {
            real(&VAN_DER_WAALS_N2)?
        } else if w_vdw == 0.0 {
            real(&DIETERICI_N2)?
        } else {
            let (a, da) = real(&VAN_DER_WAALS_N2)?;
            let (b, db) = real(&DIETERICI_N2)?;
            (w_vdw * a + (1.0 - w_vdw) * b, w_vdw * da + (1.0 - w_vdw) * db)
        };
        let p = w_ideal * ideal + (1.0 - w_ideal) * rest;
        let dp_dt = w_ideal * n * R / v + (1.0 - w_ideal) * d_rest + dw_ideal_dt * (ideal - rest);
        Ok((p, dp_dt))
    }

    /// Whether one of the three laws covers `n` moles in `v`: V ≥ 3·ν·b₅/₃.
    pub fn covers_volume(&self, n: f64, v: f64) -> bool {
        v >= DIETERICI_LIMIT * n * DIETERICI_N2.b
    }

    /// The largest pressure at `t` where a law covers the gas: Dieterici's at
    /// V = 3·ν·b₅/₃ (per mole a function of T alone; the pressure falls with V there).
    pub fn covered_pressure(&self, t: f64) -> f64 {
        let b = DIETERICI_N2.b;
        R * t / ((DIETERICI_LIMIT - 1.0) * b) - DIETERICI_N2.a * (DIETERICI_LIMIT * b).powf(-DIETERICI_N2.d)
    }
}

impl GasLaw for Switched {
    fn pressure(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
        Ok(self.blend(n, v, t)?.0)
    }
    fn dp_dt(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
        Ok(self.blend(n, v, t)?.1)
    }
    fn pressure_and_dp_dt(&self, n: f64, v: f64, t: f64) -> Result<(f64, f64), GasError> {
        self.blend(n, v, t)
    }
    fn moles(&self, p: f64, v: f64, t: f64) -> Result<f64, GasError> {
        // p rises with ν at fixed V and T (above the critical temperature): bisection
        // below the co-volume's ν = V/b₅/₃.
        let hi = v / DIETERICI_N2.b * (1.0 - 1e-12);
        // The state's domain (V, T) once; inside the bracket every ν is a gas.
        self.pressure(0.5 * hi, v, t)?;
        Ok(crate::numeric::bisect(0.0, hi, |n| self.pressure(n, v, t).is_ok_and(|x| x <= p)))
    }
    fn covolume(&self) -> f64 {
        DIETERICI_N2.b
    }
    fn range(&self) -> Option<Range> {
        // No rectangle in (p, T): see `covers`.
        None
    }
    fn covers(&self, p: f64, t: f64) -> bool {
        p <= self.covered_pressure(t)
    }
    fn name(&self) -> &'static str {
        "switched ideal / Van der Waals / Dieterici law (chapters 5, 7)"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gas::laws::Ideal;

    #[test]
    fn outside_its_bands_it_is_the_chosen_law() {
        let s = Switched;
        let (n, t) = (10.0, 300.0);
        // Ideal: νRT/V below 18 MPa.
        let v = n * R * t / 10e6;
        assert_eq!(s.pressure(n, v, t).unwrap(), Ideal.pressure(n, v, t).unwrap());
        // Van der Waals: above 22 MPa and V ≥ 3.3·ν·b₂ (νRT/V = 31.7 MPa at 3.4·ν·b₂, 500 K).
        let (v, hot) = (3.4 * n * VAN_DER_WAALS_N2.b, 500.0);
        assert!(n * R * hot / v > 22e6);
        assert_eq!(s.pressure(n, v, hot).unwrap(), VAN_DER_WAALS_N2.pressure(n, v, hot).unwrap());
        // Dieterici below 2.7·ν·b₂.
        let v = 2.6 * n * VAN_DER_WAALS_N2.b;
        assert_eq!(s.pressure(n, v, t).unwrap(), DIETERICI_N2.pressure(n, v, t).unwrap());
    }

    #[test]
    fn the_pressure_and_its_temperature_slope_have_no_jump_at_a_switch() {
        // Along V at several temperatures, through both bands: neighbouring samples 1e-5
        // apart in ln V differ by no more than the smooth law's slope allows (a switch
        // outright jumps by some per cent: measured below), and (∂p/∂T)_V is the
        // derivative of p.
        let s = Switched;
        let n = 10.0;
        for t in [230.0, 300.0, 450.0, 700.0] {
            let (v_hi, v_lo) = (n * R * t / 10e6, 3.0 * n * DIETERICI_N2.b);
            let steps = 200_000;
            let ratio = (v_lo / v_hi).powf(1.0 / steps as f64);
            let (mut v, mut p) = (v_hi, s.pressure(n, v_hi, t).unwrap());
            let mut worst = 0.0f64;
            for _ in 0..steps {
                let v1 = v * ratio;
                let p1 = s.pressure(n, v1, t).unwrap();
                // For p ∝ V^-k with k up to ~6 here, a step of 1e-5 in ln V moves p by < 1e-4.
                worst = worst.max((p1 / p - 1.0).abs());
                (v, p) = (v1, p1);
            }
            assert!(worst < 1e-4, "T {t}: a step of {worst:e}");
            for v in [n * R * t / 20e6, 3.0 * n * VAN_DER_WAALS_N2.b] {
                let h = 1e-3;
                let fd = (s.pressure(n, v, t + h).unwrap() - s.pressure(n, v, t - h).unwrap()) / (2.0 * h);
                let d = s.dp_dt(n, v, t).unwrap();
                assert!((d / fd - 1.0).abs() < 1e-6, "T {t}, V {v}: {d} vs {fd}");
            }
        }
        // What an outright switch would do at 3·ν·b₂: Van der Waals against Dieterici.
        let v = 3.0 * n * VAN_DER_WAALS_N2.b;
        let jump = VAN_DER_WAALS_N2.pressure(n, v, 300.0).unwrap() / DIETERICI_N2.pressure(n, v, 300.0).unwrap() - 1.0;
        assert!(jump.abs() > 0.02, "{jump}");
    }

    #[test]
    fn it_covers_the_gas_down_to_three_times_the_dieterici_volume() {
        let s = Switched;
        let (n, t) = (10.0, 300.0);
        let edge = 3.0 * n * DIETERICI_N2.b;
        assert!(s.covers(s.pressure(n, edge * 1.001, t).unwrap(), t));
        assert!(!s.covers(s.pressure(n, edge * 0.999, t).unwrap(), t));
        assert!((s.moles(s.pressure(n, 2e-3, t).unwrap(), 2e-3, t).unwrap() / n - 1.0).abs() < 1e-12);
    }
}
