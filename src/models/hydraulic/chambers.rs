//! General multi-chamber hydraulic member (monograph (4.3)-(4.27)), plain Rust: a
//! plunger presses liquid from chamber O through channels into N chambers, each with a
//! return mechanism, a stroke and seal friction. A reusable network component: the
//! hydro-gas draft gears of chapters 6, 8 and 9 are configurations of it.
//!
//! Reduced values throughout (4.23): chamber displacements and forces referred to the
//! plunger area. The coupling compression u = −q (the member works in compression):
//! * liquid column and element k in series: `u = S/k* + Σ a_i q_i` with
//!   `k* = k_k·k_lq/(k_k + k_lq)`, `k_lq = E_lq·F0/l` (4.25)-(4.26), E_lq of AMG-10 by
//!   (4.15) (isothermal) or (4.17) (adiabatic) at the expected mean pressure;
//! * plunger seal friction (4.3): `S_0 = S/(1 + κ_0·sign u̇)`;
//! * each chamber (4.27): `q̇_i = ±√(|S_0 − S_i|/β_i)` beyond the friction band
//!   `S_Ri(1 ± κ_i)`, zero inside it, held at its stops 0 and Δ_i;
//! * return mechanisms `S_Ri(q_i)`: a preloaded linear spring, or a gas volume
//!   compressed polytropically (the form of (5.6)): `S_R0·(l_g/(l_g − q_i))^n`.
//!
//! Per sub-step the chamber rates are taken at the end of the step with S_Ri at its
//! start (semi-implicit); the force then solves the series condition, increasing in S,
//! by bisection. The member transmits no tension: when the chambers' pistons are ahead
//! of the coupling, the plunger lifts off and the return mechanisms push them back.

use super::compressibility;
use crate::thermal::{ThermalNode, ThermalParams};

/// A chamber's return mechanism.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Return {
    /// S_R = s0 + k·q.
    Spring { s0: f64, k: f64 },
    /// S_R = s0·(l/(l − q))^n: a gas column of reduced length l, polytropic index n.
    Gas { s0: f64, l: f64, n: f64 },
}

impl Return {
    pub fn force(&self, q: f64) -> f64 {
        match *self {
            Return::Spring { s0, k } => s0 + k * q,
            Return::Gas { s0, l, n } => s0 * (l / (l - q)).powf(n),
        }
    }

    /// Energy stored from q = 0 to q.
    pub fn energy(&self, q: f64) -> f64 {
        match *self {
            Return::Spring { s0, k } => s0 * q + 0.5 * k * q * q,
            Return::Gas { s0, l, n } if (n - 1.0).abs() < 1e-12 => -s0 * l * (1.0 - q / l).ln(),
            Return::Gas { s0, l, n } => s0 * l / (n - 1.0) * ((l / (l - q)).powf(n - 1.0) - 1.0),
        }
    }
}

/// One chamber type (a_i identical chambers).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chamber {
    pub count: f64,
    /// Resistance coefficient β_i of its channel (4.28) [N·s²/m²].
    pub beta: f64,
    /// Stroke Δ_i [m] (reduced).
    pub stroke: f64,
    /// Seal friction coefficient κ_i.
    pub kappa: f64,
    pub ret: Return,
}

#[derive(Clone, Debug, PartialEq)]
pub struct MemberParams {
    pub chambers: Vec<Chamber>,
    pub k_k: f64,
    /// Plunger area F0 [m²] and liquid column length l [m] of chamber O.
    pub plunger_area: f64,
    pub liquid_length: f64,
    /// Adiabatic (impacts) or isothermal (slow loading) liquid modulus.
    pub adiabatic: bool,
    /// Expected mean pressure for the modulus [Pa].
    pub mean_pressure: f64,
    /// Plunger seal friction κ_0.
    pub kappa_0: f64,
    pub thermal: ThermalParams,
}

impl MemberParams {
    /// Series stiffness k* of element k and the liquid column at oil temperature `t`.
    pub fn k_series(&self, t: f64) -> f64 {
        // (4.11)-(4.12) are fits for the working range; outside -60...150 degC they are
        // held at its ends (the adiabatic fit would turn negative near 227 degC).
        let e = compressibility::modulus_si(self.adiabatic, self.mean_pressure, t.clamp(213.15, 423.15));
        let k_lq = e * self.plunger_area / self.liquid_length;
        self.k_k * k_lq / (self.k_k + k_lq)
    }
}

/// State of the member.
#[derive(Clone, Debug, PartialEq)]
pub struct Member {
    pub p: MemberParams,
    /// Reduced piston displacements q_i.
    pub q: Vec<f64>,
    /// Series stiffness k* of element k and the liquid, at the start temperature (its
    /// drift with the oil temperature during a run is left out: it would make the
    /// stored energy change without work).
    k: f64,
    /// Compressive force S ≥ 0 [N] and coupling compression u [m].
    s: f64,
    u: f64,
    work: f64,
    dissipated: f64,
    power: f64,
    pub oil: ThermalNode,
}

impl Member {
    pub fn new(p: MemberParams, t_start: f64) -> Member {
        let n = p.chambers.len();
        let k = p.k_series(t_start);
        Member { p, q: vec![0.0; n], k, s: 0.0, u: 0.0, work: 0.0, dissipated: 0.0, power: 0.0, oil: ThermalNode::new(t_start) }
    }

    /// Coupling force (the project's sign: compression negative).
    pub fn force(&self) -> f64 {
        -self.s
    }
    /// The series stiffness k* in use.
    pub fn k_series(&self) -> f64 {
        self.k
    }
    pub fn work(&self) -> f64 {
        self.work
    }
    pub fn dissipated(&self) -> f64 {
        self.dissipated
    }
    pub fn power(&self) -> f64 {
        self.power
    }

    /// Elastic energy: element k and liquid, and the return mechanisms.
    pub fn stored(&self) -> f64 {
        let k = self.k;
        let chambers: f64 = self.p.chambers.iter().zip(&self.q).map(|(c, &q)| c.count * (c.ret.energy(q) - c.ret.energy(0.0))).sum();
        0.5 * self.s * self.s / k + chambers
    }

    /// Chamber displacements at the end of a sub-step for plunger-side force `s0`.
    fn chambers_after(&self, s0: f64, dt: f64, out: &mut [f64]) {
        for ((c, &q), o) in self.p.chambers.iter().zip(&self.q).zip(out.iter_mut()) {
            let sr = c.ret.force(q);
            let rate = if s0 > sr * (1.0 + c.kappa) {
                ((s0 - sr * (1.0 + c.kappa)) / c.beta).sqrt()
            } else if s0 < sr * (1.0 - c.kappa) {
                -((sr * (1.0 - c.kappa) - s0) / c.beta).sqrt()
            } else {
                0.0
            };
            // The stop conditions of (4.27): no piston beyond its stroke or back past 0.
            *o = (q + rate * dt).clamp(0.0, c.stroke);
        }
    }

    /// Moves to coupling input `q` over `dt` seconds.
    pub fn move_to(&mut self, q: f64, dt: f64) {
        let u = -q;
        if dt == 0.0 && u == self.u {
            return;
        }
        let k = self.k;
        let sgn = if u > self.u { 1.0 } else if u < self.u { -1.0 } else { 0.0 };
        let s0_of = |s: f64| s / (1.0 + self.p.kappa_0 * sgn);
        let mut next = vec![0.0; self.q.len()];
        let counts: Vec<f64> = self.p.chambers.iter().map(|c| c.count).collect();
        let gap = |s: f64, next: &mut [f64]| -> f64 {
            self.chambers_after(s0_of(s), dt, next);
            s / k + next.iter().zip(&counts).map(|(q, a)| a * q).sum::<f64>() - u
        };
        let stored_old = self.stored();
        let s_new = if gap(0.0, &mut next) >= 0.0 {
            0.0 // lifted off: the chambers' pistons are ahead of the coupling
        } else {
            let (mut lo, mut hi) = (0.0, (k * u.max(0.0)).max(1.0));
            for _ in 0..200 {
                if gap(hi, &mut next) >= 0.0 {
                    break;
                }
                hi *= 2.0;
            }
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if gap(mid, &mut next) < 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let s = 0.5 * (lo + hi);
            gap(s, &mut next);
            s
        };
        let work = 0.5 * (self.s + s_new) * (u - self.u);
        self.q = next;
        self.s = s_new;
        self.u = u;
        // Throttling and seal friction: what the work did not store.
        let heat = work - (self.stored() - stored_old);
        self.work += work;
        self.dissipated += heat;
        if dt > 0.0 {
            self.power = heat / dt;
        }
        self.oil.step(&self.p.thermal, heat, dt);
    }

    pub fn save(&self) -> Vec<f64> {
        let mut v = vec![self.s, self.u, self.work, self.dissipated, self.power, self.oil.temperature, self.oil.heat_lost];
        v.extend(&self.q);
        v
    }

    pub fn load(&mut self, s: &[f64]) -> Result<(), String> {
        if s.len() != 7 + self.q.len() {
            return Err(format!("expected {} state values, got {}", 7 + self.q.len(), s.len()));
        }
        if s.iter().any(|x| !x.is_finite()) || s[0] < 0.0 || s[5] <= 0.0 {
            return Err("state outside the model's domain".into());
        }
        for ((q, &x), c) in self.q.iter_mut().zip(&s[7..]).zip(&self.p.chambers) {
            if !(0.0..=c.stroke).contains(&x) {
                return Err("state outside the model's domain (piston beyond its stops)".into());
            }
            *q = x;
        }
        (self.s, self.u, self.work, self.dissipated, self.power) = (s[0], s[1], s[2], s[3], s[4]);
        self.oil = ThermalNode::restored(s[5], s[6]);
        Ok(())
    }
}
