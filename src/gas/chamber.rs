//! One gas chamber with its temperature as a state: the incremental thermal model of
//! chapter 7, (7.3)-(7.19), under any [`GasLaw`], in one of four thermal modes.
//!
//! Per step from V to V' over Δt (heat-exchange mode):
//! * (7.10) first approximation T_a on the isentrope from (V, T) to V'; for the laws of
//!   (7.2) that is T·(V − νb)^(k−1) = const (7.8), for the z-laws the same condition
//!   dS = 0, dT/dV = −T·(∂p/∂T)_V/(ν·C_v), integrated by RK4 (of which (7.8) is the
//!   exact solution for (7.2)); a state update, spanning one sub-step, takes Heun's
//!   method from the state's known pressure (two law evaluations per step). The
//!   monograph instead picks b of Van der Waals or Dieterici by a rule on V/(νb) for
//!   every law; that makes T jump where the rule switches, which the condition dS = 0 of
//!   the law in use avoids.
//! * (7.11) heat to the wall at T_wall: ΔQ_R = −α_g·(½T_a + ½T − T_wall)·Δt;
//! * (7.12)-(7.13) heat from seal friction and throttling, given by the caller as
//!   `heat_in` [J] (the monograph's 0.24 converts kJ to kcal; here everything is J);
//! * (7.16)-(7.17) T' = T_a + ΔQ/(ν·C_v); (7.18)/(7.19) p' from the law at (ν, V', T').
//!
//! Energy: the chamber stores the work the gas returns when released to its rest volume
//! V₀ along the path of its mode (isentrope for the adiabatic and heat-exchange modes,
//! isotherm, polytrope): `returnable_work`. Work done on the gas beyond the change of
//! that figure is dissipation: for the heat-exchange mode, the heat that left the gas
//! (or, negative, the work the wall's heat adds).

use super::laws::{GasError, GasLaw, Law};
use super::nitrogen::C_V;

/// How the gas of a chamber exchanges heat.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Thermal {
    /// No heat exchange: isentropic (k = 1.4) compression, the shock case of chapter 5.
    Adiabatic,
    /// The gas stays at its start temperature (static loading, (5.2)).
    Isothermal,
    /// (5.6): p = p₀·(V₀/V)^n whatever the law; T follows the law at that pressure.
    Polytropic { n: f64 },
    /// Chapter 7: heat exchange with the wall through the coefficient α_g [W/K] (7.11).
    Exchange { alpha: f64 },
}

/// The fixed data of a chamber.
#[derive(Clone, Debug, PartialEq)]
pub struct GasSpec {
    pub law: Law,
    /// Moles ν of gas in the chamber.
    pub moles: f64,
    /// Rest volume V₀ [m³] (the piston at its stop, q = 0).
    pub v0: f64,
    /// Start temperature T₀ [K] and pressure p₀ at V₀ [Pa].
    pub t0: f64,
    pub p0: f64,
    pub thermal: Thermal,
}

/// The chamber's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GasState {
    pub volume: f64,
    pub temperature: f64,
    pub pressure: f64,
    /// Heat the gas has given to the wall since the start [J] (negative: received).
    pub heat_to_wall: f64,
}

/// Steps of the RK4 isentrope per unit of |ln(V'/V)| for [`isentrope`].
const STEPS_PER_LOG_VOLUME: f64 = 50.0;
/// Steps of Heun's isentrope per unit of |ln(V'/V)| for a state update.
const HEUN_STEPS_PER_LOG_VOLUME: f64 = 100.0;
/// Steps per unit of |ln(V₀/V)| for the returnable work, evaluated at every output:
/// RK4 at Δln V = 0.04 keeps the table law within 1e-4 (its kink at 0 °C, the test below).
const WORK_STEPS_PER_LOG_VOLUME: f64 = 25.0;

impl GasSpec {
    /// A chamber of volume `v0` filled to `p0` at `t0`. Errors name what is wrong.
    pub fn filled(law: Law, v0: f64, p0: f64, t0: f64, thermal: Thermal) -> Result<GasSpec, String> {
        if !(p0 > 0.0 && p0.is_finite()) {
            return Err(format!("filling pressure p0 = {p0} Pa: must be > 0"));
        }
        if !(v0 > 0.0 && t0 > 0.0) {
            return Err(format!("rest volume {v0} m3 and temperature {t0} K must be > 0"));
        }
        covered(&law, p0, t0).map_err(|e| format!("filling state: {e}"))?;
        let moles = law.as_law().moles(p0, v0, t0).map_err(|e| format!("filling: {e}"))?;
        Ok(GasSpec { law, moles, v0, t0, p0, thermal })
    }

    /// The same gas in the same volume at temperature `t` (5.2): the chamber's start state
    /// when it was filled at another temperature. Errors when the law does not cover it.
    pub fn at_temperature(self, t: f64) -> Result<GasSpec, String> {
        let p = self.law.as_law().pressure(self.moles, self.v0, t).map_err(|e| e.to_string())?;
        covered(&self.law, p, t)?;
        Ok(GasSpec { t0: t, p0: p, ..self })
    }

    /// Filled to `p0` at `t_fill`, at the start at `t_start`: the same moles in the same
    /// volume (5.2). Errors name the state the law does not cover.
    pub fn filled_at(law: Law, v0: f64, p0: f64, t_fill: f64, t_start: f64, thermal: Thermal) -> Result<GasSpec, String> {
        GasSpec::filled(law, v0, p0, t_fill, thermal)?.at_temperature(t_start).map_err(|e| format!("at T_start = {t_start} K: {e}"))
    }

    pub fn start(&self) -> GasState {
        GasState { volume: self.v0, temperature: self.t0, pressure: self.p0, heat_to_wall: 0.0 }
    }

    fn gas(&self) -> &dyn GasLaw {
        self.law.as_law()
    }

    /// Pressure at volume `v` and temperature `t` under the chamber's mode.
    pub fn pressure(&self, v: f64, t: f64) -> Result<f64, GasError> {
        match self.thermal {
            Thermal::Polytropic { n } => {
                self.check_volume(v)?;
                Ok(self.p0 * (self.v0 / v).powf(n))
            }
            _ => self.gas().pressure(self.moles, v, t),
        }
    }

    /// Whether the volume `v` stays above the co-volume ν·b of the gas.
    pub fn check_volume(&self, v: f64) -> Result<(), GasError> {
        let covolume = self.moles * self.gas().covolume();
        if v <= covolume || v <= 0.0 {
            Err(GasError::Covolume { volume: v, covolume })
        } else {
            Ok(())
        }
    }

    /// The gas's stiffness −dp/dV [Pa/m³] at the state `s` along its mode's path: the
    /// isentrope (adiabatic and heat-exchange modes: −(∂p/∂V)_T + T·(∂p/∂T)_V²/(ν·C_v)),
    /// the isotherm, or the polytrope n·p/V. For the implicit treatment of the return
    /// force in a sub-step.
    pub fn stiffness(&self, s: &GasState) -> Result<f64, GasError> {
        stiffness_of(&self.law, self.thermal, self.moles, s.volume, s.temperature, s.pressure)
    }

    /// (7.8)-(7.10) for a state update: the temperature after an isentropic change from
    /// the state `s` to `v1`, and an estimate of the pressure there (a start for the
    /// implicit laws' solve). The laws of (7.2) in closed form; the z-laws by Heun's
    /// method from the state's known pressure, two law evaluations per step instead of
    /// RK4's four: a state update spans a sub-step, |ln(V'/V)| of some 1e-3, where Heun's
    /// local error of order |ln(V'/V)|³ is far below the table's own.
    fn isentrope_of_state(&self, s: &GasState, v1: f64) -> Result<(f64, f64), GasError> {
        self.check_volume(v1)?;
        isentrope_from_pressure(&self.law, self.moles, s.volume, s.temperature, s.pressure, v1)
    }

    /// (7.8)-(7.10): the temperature after an isentropic change from (v, t) to `v1`.
    pub fn isentrope(&self, v: f64, t: f64, v1: f64) -> Result<f64, GasError> {
        self.check_volume(v1)?;
        isentrope(&self.law, self.moles, v, t, v1)
    }

    /// The chamber's temperature at the end of a step to volume `v1` over `dt`, with the
    /// wall at `t_wall` and `heat_in` [J] from seal friction and throttling: (7.9)-(7.17).
    pub fn step(&self, s: &mut GasState, v1: f64, dt: f64, t_wall: f64, heat_in: f64) -> Result<(), GasError> {
        let (t1, guess) = match self.thermal {
            Thermal::Adiabatic => self.isentrope_of_state(s, v1)?,
            Thermal::Isothermal => (s.temperature, s.pressure * s.volume / v1),
            Thermal::Polytropic { n } => {
                // T by the law at the polytrope's pressure: for the ideal gas T₀(V₀/V)^(n−1).
                self.check_volume(v1)?;
                let p = self.p0 * (self.v0 / v1).powf(n);
                (self.temperature_at(p, v1, s.temperature)?, p)
            }
            Thermal::Exchange { alpha } => {
                let (ta, guess) = self.isentrope_of_state(s, v1)?;
                let lost = alpha * (0.5 * ta + 0.5 * s.temperature - t_wall) * dt;
                s.heat_to_wall += lost;
                let t1 = ta + (heat_in - lost) / (self.moles * C_V);
                (t1, guess * t1 / ta)
            }
        };
        s.pressure = match self.thermal {
            Thermal::Polytropic { .. } => self.pressure(v1, t1)?,
            _ => self.gas().pressure_near(self.moles, v1, t1, guess)?,
        };
        s.volume = v1;
        s.temperature = t1;
        Ok(())
    }

    /// The temperature at which the law gives pressure `p` in `v` (bisection from `guess`).
    fn temperature_at(&self, p: f64, v: f64, guess: f64) -> Result<f64, GasError> {
        let (mut lo, mut hi) = (guess * 0.25, guess * 4.0);
        while self.gas().pressure(self.moles, v, hi)? < p {
            hi *= 2.0;
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if self.gas().pressure(self.moles, v, mid)? < p {
                lo = mid
            } else {
                hi = mid
            }
            if hi - lo <= 1e-12 * hi {
                break;
            }
        }
        Ok(0.5 * (lo + hi))
    }

    /// Work [J] the gas returns expanding from (v, t) to the rest volume V₀ along its
    /// mode's path: the chamber's stored energy.
    pub fn returnable_work(&self, v: f64, t: f64) -> Result<f64, GasError> {
        self.returnable_work_of(self.moles, v, t)
    }

    /// [`GasSpec::returnable_work`] for `moles` in place of the chamber's filling: the
    /// work a chamber whose gas mass changes (chapter 8) returns with its valves shut.
    pub fn returnable_work_of(&self, moles: f64, v: f64, t: f64) -> Result<f64, GasError> {
        let v0 = self.v0;
        match (self.thermal, &self.law) {
            (Thermal::Polytropic { n }, _) => {
                let c = self.p0 * v0.powf(n);
                Ok(if (n - 1.0).abs() < 1e-12 { c * (v0 / v).ln() } else { c / (n - 1.0) * (v.powf(1.0 - n) - v0.powf(1.0 - n)) })
            }
            (Thermal::Isothermal, Law::Ideal(_) | Law::Cubic(_)) => {
                let (b, a, d) = self.cubic_constants();
                let n = moles;
                Ok(n * super::nitrogen::R * t * ((v0 - n * b) / (v - n * b)).ln() - attraction_energy(a, d, n, v, v0))
            }
            (Thermal::Isothermal, _) => self.quadrature(v, |vv| self.gas().pressure(moles, vv, t)),
            (_, Law::Ideal(_) | Law::Cubic(_)) => {
                // Internal energy ν·C_v·T − a·ν^d/((d − 1)·V^(d−1)) of (7.2): its drop
                // along the isentrope is the work returned.
                let (_, a, d) = self.cubic_constants();
                let t0 = isentrope(&self.law, moles, v, t, v0)?;
                Ok(moles * C_V * (t - t0) - attraction_energy(a, d, moles, v, v0))
            }
            _ => {
                // z-laws: the isentrope and ∫p dV together.
                let m = ((v0 / v).ln().abs() * WORK_STEPS_PER_LOG_VOLUME).ceil().max(2.0) as usize;
                Ok(isentropic_path(self.gas(), moles, v, t, v0, m)?.1)
            }
        }
    }

    fn cubic_constants(&self) -> (f64, f64, f64) {
        match &self.law {
            Law::Cubic(c) => (c.b, c.a, c.d),
            _ => (0.0, 0.0, 2.0),
        }
    }

    /// ∫_v^V₀ p dV by composite Simpson in ln V.
    fn quadrature(&self, v: f64, p: impl Fn(f64) -> Result<f64, GasError>) -> Result<f64, GasError> {
        let m = 2 * ((self.v0 / v).ln().abs() * WORK_STEPS_PER_LOG_VOLUME * 0.5).ceil().max(2.0) as usize;
        crate::numeric::try_simpson(v.ln(), self.v0.ln(), m, |x| Ok(p(x.exp())? * x.exp()))
    }
}

/// [`GasSpec::isentrope_of_state`] for `n` moles from (v, t) at their known pressure `p`.
pub fn isentrope_from_pressure(law: &Law, n: f64, v: f64, t: f64, p: f64, v1: f64) -> Result<(f64, f64), GasError> {
    let g = law.as_law();
    if v1 == v {
        return Ok((t, p));
    }
    if let Law::Ideal(_) | Law::Cubic(_) = law {
        return Ok((isentrope(law, n, v, t, v1)?, f64::NAN));
    }
    let m = ((v1 / v).ln().abs() * HEUN_STEPS_PER_LOG_VOLUME).ceil().max(1.0) as usize;
    let h = (v1 - v) / m as f64;
    let slope = |t: f64, dp_dt: f64| -t * dp_dt / (n * C_V);
    let (mut v, mut t, mut p) = (v, t, p);
    for _ in 0..m {
        let k1 = slope(t, g.dp_dt_at_pressure(n, v, t, p)?);
        let t_pred = t + h * k1;
        let (p_pred, dp_dt_pred) = g.pressure_and_dp_dt_near(n, v + h, t_pred, p * v / (v + h))?;
        t += 0.5 * h * (k1 + slope(t_pred, dp_dt_pred));
        // p at (v + h, t) to first order from the predictor's: within O(h⁴) of it.
        p = p_pred + dp_dt_pred * (t - t_pred);
        v += h;
    }
    Ok((t, p))
}

/// −dp/dV [Pa/m³] of `n` moles at (v, t, p) along the path of the mode `thermal` (see
/// [`GasSpec::stiffness`]).
pub fn stiffness_of(law: &Law, thermal: Thermal, n: f64, v: f64, t: f64, p: f64) -> Result<f64, GasError> {
    let g = law.as_law();
    Ok(match thermal {
        Thermal::Polytropic { n: index } => index * p / v,
        Thermal::Isothermal => -g.dp_dv_at_pressure(n, v, t, p)?,
        Thermal::Adiabatic | Thermal::Exchange { .. } => {
            let (dp_dt, dp_dv) = g.derivatives_at_pressure(n, v, t, p)?;
            -dp_dv + t * dp_dt * dp_dt / (n * C_V)
        }
    })
}

/// (7.8)-(7.10): the temperature of `n` moles after an isentropic change from (v, t) to
/// `v1` (closed form for the laws of (7.2), RK4 for the z-laws).
pub fn isentrope(law: &Law, n: f64, v: f64, t: f64, v1: f64) -> Result<f64, GasError> {
    let g = law.as_law();
    if v1 == v && v > n * g.covolume() {
        return Ok(t);
    }
    if let Law::Ideal(_) | Law::Cubic(_) = law {
        let b = n * g.covolume();
        if v1 <= b {
            return Err(GasError::Covolume { volume: v1, covolume: b });
        }
        return Ok(t * ((v - b) / (v1 - b)).powf(super::nitrogen::K_ADIABATIC - 1.0));
    }
    let m = ((v1 / v).ln().abs() * STEPS_PER_LOG_VOLUME).ceil().max(1.0) as usize;
    Ok(isentropic_path(g, n, v, t, v1, m)?.0)
}

/// RK4 in V along the isentrope dT/dV = −T·(∂p/∂T)_V/(ν·C_v) of `n` moles from (v, t) to
/// `v1` in `m` steps: the end temperature and ∫p dV along the way (the work returned).
fn isentropic_path(g: &dyn GasLaw, n: f64, v: f64, t: f64, v1: f64, m: usize) -> Result<(f64, f64), GasError> {
    let last = std::cell::Cell::new(f64::NAN);
    let f = |vv: f64, tt: f64| -> Result<(f64, f64), GasError> {
        let (p, dp_dt) = g.pressure_and_dp_dt_near(n, vv, tt, last.get())?;
        last.set(p);
        Ok((-tt * dp_dt / (n * C_V), p))
    };
    let h = (v1 - v) / m as f64;
    let (mut vv, mut tt, mut w) = (v, t, 0.0);
    for _ in 0..m {
        let k1 = f(vv, tt)?;
        let k2 = f(vv + 0.5 * h, tt + 0.5 * h * k1.0)?;
        let k3 = f(vv + 0.5 * h, tt + 0.5 * h * k2.0)?;
        let k4 = f(vv + h, tt + h * k3.0)?;
        tt += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        w += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        vv += h;
    }
    Ok((tt, w))
}

/// Whether the law's data cover (p, T); the error names the state and the range.
fn covered(law: &Law, p: f64, t: f64) -> Result<(), String> {
    let l = law.as_law();
    match l.range() {
        _ if l.covers(p, t) => Ok(()),
        None => Err(format!("p = {p:.4e} Pa, T = {t} K lies outside what the {} covers", l.name())),
        Some(r) => Err(format!(
            "p = {p:.4e} Pa, T = {t} K lies outside the {}: {:.3e}...{:.3e} Pa, {}...{} K",
            l.name(),
            r.p.0,
            r.p.1,
            r.t.0,
            r.t.1
        )),
    }
}

/// a·ν^d/(d − 1)·(V^(1−d) − V₀^(1−d)): the attraction's share of the internal energy
/// change from V₀ to V (zero for the ideal gas, a = 0).
fn attraction_energy(a: f64, d: f64, n: f64, v: f64, v0: f64) -> f64 {
    if a == 0.0 {
        return 0.0;
    }
    a * n.powf(d) / (d - 1.0) * (v.powf(1.0 - d) - v0.powf(1.0 - d))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(code: i64, thermal: Thermal) -> GasSpec {
        GasSpec::filled(Law::from_code(code).unwrap(), 3.3e-3, 5e6, 293.15, thermal).unwrap()
    }

    /// Work done on the gas compressing it from V₀ to `v` in `m` steps (trapezoid).
    fn compress(g: &GasSpec, v: f64, m: usize) -> (GasState, f64) {
        let mut s = g.start();
        let mut w = 0.0;
        for i in 1..=m {
            let (v_prev, p_prev) = (s.volume, s.pressure);
            let v1 = g.v0 + (v - g.v0) * i as f64 / m as f64;
            g.step(&mut s, v1, 1e-4, 293.15, 0.0).unwrap();
            w += 0.5 * (p_prev + s.pressure) * (v_prev - v1);
        }
        (s, w)
    }

    #[test]
    fn reversible_modes_store_all_the_work() {
        // Adiabatic, isothermal and polytropic compression return what they took.
        for code in 0..5 {
            for thermal in [Thermal::Adiabatic, Thermal::Isothermal, Thermal::Polytropic { n: 1.5 }] {
                let g = spec(code, thermal);
                let (s, w) = compress(&g, 0.3 * g.v0, 4000);
                let stored = g.returnable_work(s.volume, s.temperature).unwrap();
                // The z-laws are C¹ only (the table's columns, the kink of the linear
                // interpolation in T at 0 °C, the jump of (8.40) at p_r = 5).
                let tol = if code == 1 || code == 2 { 1e-4 } else { 1e-6 };
                assert!((stored / w - 1.0).abs() < tol, "law {code}, {thermal:?}: stored {stored} of work {w}");
            }
        }
    }

    #[test]
    fn isentrope_of_the_z_laws_is_reversible() {
        for code in [1, 2] {
            let g = spec(code, Thermal::Adiabatic);
            let t1 = g.isentrope(g.v0, 293.15, 0.2 * g.v0).unwrap();
            let back = g.isentrope(0.2 * g.v0, t1, g.v0).unwrap();
            // (8.40) jumps at p_r = 5, where the pressure stalls on the jump: the RK4 steps
            // across it lose 0.013 K over the round trip; the table law 1e-4 K.
            let tol = if code == 2 { 0.05 } else { 1e-3 };
            assert!((back - 293.15).abs() < tol, "law {code}: {back}");
            assert!(t1 > 500.0, "law {code}: adiabatic compression to a fifth heats the gas, T = {t1}");
        }
    }
}
