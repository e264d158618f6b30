//! Lumped thermal node: one heat capacity that receives the dissipated energy and
//! loses heat to ambient through a conductance. Every railfmu model with a thermal
//! state (gear housing, damper oil) uses this node.
//!
//! `C·dT/dt = P − G·(T − T_amb)`, integrated exactly for constant `P` over a sub-step:
//! `T' = T + (P·dt/C − (T − T_amb)·r)·(1 − e^(−r))/r` with `r = G·dt/C`
//! (the factor tends to 1 as r → 0, which also covers `G = 0` and `dt = 0`).

/// Parameters of the node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalParams {
    /// Heat capacity C [J/K].
    pub capacity: f64,
    /// Heat-transfer conductance to ambient G [W/K].
    pub conductance: f64,
    /// Ambient temperature [K].
    pub ambient: f64,
}

/// State of the node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ThermalNode {
    /// Temperature T [K].
    pub temperature: f64,
    /// Heat given off to ambient since the start [J].
    pub heat_lost: f64,
    /// The factor (1 − e^(−r))/r for the last r: sub-steps of one step share it.
    cached: (f64, f64),
}

impl ThermalNode {
    pub fn new(temperature: f64) -> Self {
        ThermalNode { temperature, heat_lost: 0.0, cached: (0.0, 1.0) }
    }

    /// A node restored from saved numbers.
    pub fn restored(temperature: f64, heat_lost: f64) -> Self {
        ThermalNode { heat_lost, ..ThermalNode::new(temperature) }
    }

    /// Adds `heat` [J] spread evenly over `dt` [s] (dt = 0: added at once).
    pub fn step(&mut self, p: &ThermalParams, heat: f64, dt: f64) {
        let r = p.conductance * dt / p.capacity;
        if r != self.cached.0 {
            // (1 - e^-r)/r; below r = 1e-3 its series to r⁵ (the next term, r⁶/5040, is
            // below 1e-21): a step's r changes with every sub-step length, and over
            // steps far shorter than the housing's time constant no exponential is needed.
            let f = if r < 1e-3 {
                1.0 - r * (1.0 / 2.0 - r * (1.0 / 6.0 - r * (1.0 / 24.0 - r * (1.0 / 120.0 - r / 720.0))))
            } else {
                -(-r).exp_m1() / r
            };
            self.cached = (r, f);
        }
        let f = self.cached.1;
        let t0 = self.temperature;
        let t1 = t0 + (heat / p.capacity - (t0 - p.ambient) * r) * f;
        // Energy balance of the step closes exactly: heat in = stored + lost.
        self.heat_lost += heat - p.capacity * (t1 - t0);
        self.temperature = t1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const P: ThermalParams = ThermalParams { capacity: 6.0e4, conductance: 8.0, ambient: 293.15 };

    #[test]
    fn constant_power_matches_the_closed_form_for_any_substep() {
        // T(t) = T_amb + P/G (1 - e^{-G t / C}) from T_amb.
        let (power, t_end) = (500.0, 3600.0);
        let exact = P.ambient + power / P.conductance * (1.0 - (-P.conductance * t_end / P.capacity).exp());
        for n in [1, 7, 3600] {
            let mut node = ThermalNode::new(P.ambient);
            let dt = t_end / n as f64;
            for _ in 0..n {
                node.step(&P, power * dt, dt);
            }
            assert!((node.temperature - exact).abs() < 1e-9 * exact, "n = {n}: {} vs {exact}", node.temperature);
            let stored = P.capacity * (node.temperature - P.ambient);
            assert!((stored + node.heat_lost - power * t_end).abs() < 1e-6);
        }
    }

    #[test]
    fn one_step_cools_by_the_exponential_on_both_sides_of_the_series_switch() {
        // No heat: T1 − T_amb = (T0 − T_amb)·e^(−r) exactly, r = G·dt/C.
        for r in [1e-12, 1e-7, 1e-4, 0.99e-3, 1e-3, 1.01e-3, 0.3, 5.0] {
            let mut node = ThermalNode::new(P.ambient + 100.0);
            node.step(&P, 0.0, r * P.capacity / P.conductance);
            let exact = 100.0 * (-r).exp();
            assert!((node.temperature - P.ambient - exact).abs() < 1e-12 * 100.0, "r = {r}: {}", node.temperature - P.ambient);
        }
    }

    #[test]
    fn no_conductance_is_adiabatic() {
        let p = ThermalParams { conductance: 0.0, ..P };
        let mut node = ThermalNode::new(300.0);
        node.step(&p, 6.0e4, 0.0);
        node.step(&p, 6.0e4, 10.0);
        assert_eq!(node.temperature, 302.0);
        assert_eq!(node.heat_lost, 0.0);
    }
}
