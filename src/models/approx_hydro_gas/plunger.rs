//! The gear with the optimal resistance β_opt(q) of (9.24) in series with element k.
//!
//! (9.24)'s β grows without bound at the stroke q̄: it is laid out to stop one collision
//! there at the constant force S̄. A collision with more energy arrives at q̄ with speed
//! left; with the host's rate in β(q)·v² the force then grows without bound too (31 MN
//! at 1.05 times the design energy with a 0.1 ms host step, 113 MN at 10 µs). Here, as in
//! every other gear, the plunger is in series with the structure element k: the plunger's
//! compression x is a state, its rate the one at which the oil's resistance takes what
//! element k transmits beyond the gas,
//!
//! k_k·(u − x) = S_R(x) + β(x)·ẋ|ẋ| (compressing; ξ·β(x) on the way back, (9.18)),
//!
//! so the plunger slows to rest on its stop at q̄ and element k takes what is left of the
//! collision: bounded by the energy, independent of the host's step. The step is the
//! implicit midpoint rule (second order, A-stable), the dissipation β·ẋ²·Δx at the
//! midpoint, which has the sign of Δx·(S − S_R) and so is never negative.

use super::{Approx, Resistance, BETA_CAP};
use crate::numeric::illinois;

/// One gear of (9.24) with element k in series.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Series {
    pub a: Approx,
    pub resistance: Resistance,
    /// Stiffness of element k [N/m] and the plunger's stop q̄ [m].
    pub k_k: f64,
    pub stroke: f64,
}

impl Series {
    /// Element k's force at the gear's compression u with the plunger at x: it pushes the
    /// plunger, and lets go when u falls below x (the gear lies loose).
    pub fn force(&self, u: f64, x: f64) -> f64 {
        (self.k_k * (u - x)).max(0.0)
    }

    /// Energy held: the gas (9.4) and element k.
    pub fn stored(&self, u: f64, x: f64) -> f64 {
        let e = (u - x).max(0.0);
        self.a.gas_energy(x) + 0.5 * self.k_k * e * e
    }

    /// The plunger's rate at x under the gear's compression u: the force beyond the gas
    /// over the resistance, β(x) compressing and ξ·β(x) returning; on its stop at q̄ it
    /// does not go on (β_opt there is the cap, the oil's way shut).
    pub fn rate(&self, u: f64, x: f64) -> f64 {
        let f = self.force(u, x) - self.a.gas_force(x.min(self.stroke));
        let beta = if x >= self.stroke { BETA_CAP } else { self.resistance.beta(&self.a, x) };
        if f > 0.0 {
            if x >= self.stroke {
                0.0
            } else {
                (f / beta).sqrt()
            }
        } else {
            -(-f / (self.a.xi * beta)).sqrt()
        }
    }

    /// Where the plunger rests at the gear's compression u: element k's force equal to
    /// the gas force (on the stop 0 below the pretension, on q̄ beyond it).
    pub fn rest(&self, u: f64) -> f64 {
        let f = |x: f64| self.force(u, x) - self.a.gas_force(x);
        if f(0.0) <= 0.0 {
            return 0.0;
        }
        let hi = self.stroke.min(u);
        if f(hi) >= 0.0 {
            return hi;
        }
        let tol = 1e-14 * self.stroke;
        illinois((0.0, f(0.0)), (hi, f(hi)), None, f, |a, b, _| (b - a).abs() <= tol)
    }

    /// One step of `dt` > 0 with the gear's compression moving from u0 to u1 along a
    /// straight line: the plunger's new compression (between its stops 0 and q̄) and
    /// the energy the oil took.
    pub fn step(&self, x0: f64, u0: f64, u1: f64, dt: f64) -> (f64, f64) {
        let um = 0.5 * (u0 + u1);
        let g = |x1: f64| x1 - x0 - dt * self.rate(um, 0.5 * (x0 + x1));
        let (lo, hi) = (0.0, self.stroke);
        let (g_lo, g_hi) = (g(lo), g(hi));
        let x1 = if g_lo >= 0.0 {
            lo
        } else if g_hi <= 0.0 {
            hi
        } else {
            let tol = 1e-14 * self.stroke;
            illinois((lo, g_lo), (hi, g_hi), None, g, |a, b, _| (b - a).abs() <= tol)
        };
        let xm = 0.5 * (x0 + x1);
        let dissipated = ((self.force(um, xm) - self.a.gas_force(xm)) * (x1 - x0)).max(0.0);
        (x1, dissipated)
    }
}
