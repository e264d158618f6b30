//! General multi-chamber hydraulic member (monograph (4.3)-(4.27)), plain Rust: a
//! plunger presses liquid from chamber O through channels into N chambers, each with a
//! return mechanism, a stroke and seal friction. A reusable network component: the
//! hydro-gas draft gears of chapters 6, 8 and 9 are configurations of it.
//!
//! Reduced values throughout (4.23): chamber displacements and forces referred to the
//! plunger area. The coupling compression u = −q (the member works in compression):
//! * liquid column and element k in series: `u = S/k* + Σ a_i q_i` with
//!   `k* = k_k·k_lq/(k_k + k_lq)`, `k_lq = Ē·F0/l`, `Ē = E_lq + p̄` (4.25)-(4.26), E_lq of
//!   AMG-10 by (4.11) (isothermal) or (4.12) (adiabatic) at the expected mean pressure p̄;
//! * plunger seal friction (4.3): `S_0 = S/(1 + κ_0·sign u̇)`, with the after-plunger
//!   chamber `S_0 = S/(1 + κ_0·sign u̇·sign S) + S_{N+1}`;
//! * each chamber (4.27): `q̇_i = ±√(|S_0 − S_i|/β_i)` beyond the friction band
//!   `S_Ri(1 ± κ_i)`, zero inside it, held at its stops 0 and Δ_i;
//! * return mechanisms `S_Ri(q_i)`: a preloaded linear spring, or a gas volume
//!   compressed polytropically (the form of (5.6)): `S_R0·(l_g/(l_g − q_i))^n`;
//! * the after-plunger chamber N+1 (4.34), optional ([`super::rear`]): area r·F0,
//!   capacity r·x at plunger position x, force `S_{N+1} = r·E_fl·F0·(c/(r·x) − 1)` for a
//!   liquid content c beyond its capacity; fed from chamber O through its channel (the
//!   monograph's reading, its content then part of chamber O's balance) or refilled from
//!   the reservoir through a non-return valve.
//!
//! Reading of (4.3) with the after-plunger chamber: the seal friction is taken on the
//! coupling's share S and opposes the plunger's motion,
//! `S_0 = S/(1 + κ_0·sign u̇·sign S) + S_{N+1}`. For S ≥ 0 that is the printed form wherever S_{N+1} = 0; the printed
//! bracket (S + S_{N+1})/(1 ± κ_0) would make the friction grow with the rear chamber's
//! own pressure and, on the return stroke, feed it back into that chamber's outflow (a
//! rate law without a unique solution), and under tension (S < 0, which only the rear
//! chamber can give) it would lower the pull the friction has to add to.
//!
//! Stepping: the chamber rates are taken at the end of each sub-step (implicit), the
//! return forces linearised there by their stiffness (a gas spring along its mode's
//! path), the after-plunger chamber's outflow in closed form; variable-step BDF2 on the
//! last sub-steps while the plunger keeps its direction, backward Euler where it turns.
//! The plunger position then solves chamber O's volume balance `x = Σ a_i q_i` (the
//! plunger coordinate q_O = Σ q_i the monograph uses once the column's compression is
//! counted in the series element, after (4.26); the after-plunger chamber's capacity and a
//! β(x) table are taken in it),
//! decreasing in x, by Newton's method kept in its bracket. The sub-steps follow an
//! error control ([`Member::move_to`]): at rest one spans a whole call, during an impact
//! they shrink to what the flow needs. Chamber O cannot hold tension: when the chambers'
//! pistons are ahead of the plunger, the plunger lifts off the liquid (S_0 = 0) and the
//! return mechanisms push the pistons back.

use super::compressibility;
use super::rear::{Rear, RearEnd};
use crate::gas::{GasSpec, GasState};
use crate::models::beta_table::BetaTable;
use crate::numeric::{bisect, Substep};
use crate::thermal::{ThermalNode, ThermalParams};

/// A chamber's return mechanism.
#[derive(Clone, Debug, PartialEq)]
pub enum Return {
    /// S_R = s0 + k·q.
    Spring { s0: f64, k: f64 },
    /// S_R = s0·(l/(l − q))^n: a gas column of reduced length l, polytropic index n.
    Gas { s0: f64, l: f64, n: f64 },
    /// A gas chamber with its temperature as a state (chapter 7), any gas law: the
    /// reduced force F0·p (5.1) at the volume V = V₀ − F0·q. Its state lives in the member.
    RealGas(Box<GasSpec>),
}

impl Return {
    /// Force of a stateless return mechanism (a real-gas chamber's comes from its state).
    pub fn force(&self, q: f64) -> f64 {
        match self {
            Return::Spring { s0, k } => s0 + k * q,
            Return::Gas { s0, l, n } => s0 * (l / (l - q)).powf(*n),
            Return::RealGas(_) => f64::NAN,
        }
    }

    /// Energy stored from q = 0 to q (a real-gas chamber's: see `Member::stored`).
    pub fn energy(&self, q: f64) -> f64 {
        match *self {
            Return::Spring { s0, k } => s0 * q + 0.5 * k * q * q,
            Return::Gas { s0, l, n } if (n - 1.0).abs() < 1e-12 => -s0 * l * (1.0 - q / l).ln(),
            Return::Gas { s0, l, n } => s0 * l / (n - 1.0) * ((l / (l - q)).powf(n - 1.0) - 1.0),
            Return::RealGas(_) => 0.0,
        }
    }
}

/// (6.6): a channel resistance that depends on the plunger position x and on the flow's
/// direction, β = c₀ + c₁·x + c₇·x⁷ [N·s²/m²] with one set of coefficients for the flow
/// into the chamber (loading) and one for the flow out of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BetaProfile {
    pub loading: [f64; 3],
    pub unloading: [f64; 3],
}

impl BetaProfile {
    pub fn beta(&self, x: f64, filling: bool) -> f64 {
        let [c0, c1, c7] = if filling { self.loading } else { self.unloading };
        let x = x.max(0.0);
        c0 + c1 * x + c7 * x.powi(7)
    }

    /// dβ/dx of [`BetaProfile::beta`].
    pub fn slope(&self, x: f64, filling: bool) -> f64 {
        let [_, c1, c7] = if filling { self.loading } else { self.unloading };
        if x > 0.0 {
            c1 + 7.0 * c7 * x.powi(6)
        } else {
            0.0
        }
    }
}

/// A channel resistance that depends on the plunger position x: (6.6) by direction, or
/// a table β(x) (the text after (4.33): β_i a function of q_O; the table type of (9.18)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Profile {
    Polynomial(BetaProfile),
    Table(BetaTable),
    /// (6.5): the channel by its orifice area f(x) [m²] (a table against the plunger
    /// position), β = `factor`/f², `factor` = ρ·F0³/(2μ²): q̇ = μ·f·√(2|ΔS|/(ρF0³)).
    Orifice {
        area: BetaTable,
        factor: f64,
    },
}

impl Profile {
    pub fn beta(&self, x: f64, filling: bool) -> f64 {
        match self {
            Profile::Polynomial(p) => p.beta(x, filling),
            Profile::Table(t) => t.value(x),
            Profile::Orifice { area, factor } => factor / area.value(x).powi(2),
        }
    }

    /// dβ/dx of [`Profile::beta`].
    pub fn slope(&self, x: f64, filling: bool) -> f64 {
        match self {
            Profile::Polynomial(p) => p.slope(x, filling),
            Profile::Table(t) => t.slope(x),
            Profile::Orifice { area, factor } => -2.0 * factor * area.slope(x) / area.value(x).powi(3),
        }
    }
}

/// One chamber type (a_i identical chambers).
#[derive(Clone, Debug, PartialEq)]
pub struct Chamber {
    pub count: f64,
    /// Resistance coefficient β_i of its channel (4.28) [N·s²/m²].
    pub beta: f64,
    /// Stroke Δ_i [m] (reduced).
    pub stroke: f64,
    /// Seal friction coefficient κ_i.
    pub kappa: f64,
    pub ret: Return,
    /// A position-dependent resistance ((6.6) or a table) in place of `beta`.
    pub profile: Option<Profile>,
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
    /// The after-plunger chamber N+1 (4.34); `None`: no such chamber.
    pub rear: Option<Rear>,
    /// The liquid column's stiffness k_lq given directly (6.1) instead of E_lq·F0/l.
    pub k_liquid: Option<f64>,
    /// The liquid column by its exact compression (4.21)-(4.22) (see [`Member::series`])
    /// instead of the linear (4.25)-(4.26).
    pub exact_column: bool,
    pub thermal: ThermalParams,
    /// Bound [m] on the local error of one sub-step in the plunger position (see
    /// [`Member::move_to`]); 0: one sub-step per call, as the caller splits them.
    pub tolerance: f64,
    /// How the channels' β_i follow the oil temperature: β_i·ρ(T)/ρ(T_ref) with the
    /// oil's volumetric expansion [1/K] and T_ref [K] (the damper's reading of a given β,
    /// (4.28) with ξ constant); expansion 0: β_i held.
    pub beta_expansion: f64,
    pub beta_t_ref: f64,
}

impl MemberParams {
    /// ρ(T)/ρ(T_ref), the factor on every β of the member at oil temperature `t`.
    pub fn beta_factor(&self, t: f64) -> f64 {
        1.0 / (1.0 + self.beta_expansion * (t - self.beta_t_ref))
    }

    /// Series stiffness k* of element k and the liquid column at oil temperature `t`.
    pub fn k_series(&self, t: f64) -> f64 {
        // (4.25)-(4.26): k_lq = Ē·F0/l with Ē = E_lq(p̄, t) + p̄.
        let k_lq = self.k_liquid.unwrap_or_else(|| {
            compressibility::column_stiffness_si(self.adiabatic, self.mean_pressure, t, self.plunger_area, self.liquid_length)
        });
        // In the harmonic form a column too short to compress (k_lq = ∞) leaves k_k.
        1.0 / (1.0 / self.k_k + 1.0 / k_lq)
    }

    /// Liquid modulus E_lq at the mean pressure and temperature `t` (4.11)/(4.12); the
    /// column takes Ē = E_lq + p̄ ([`MemberParams::k_series`], (4.25)), the after-plunger
    /// chamber E_lq itself (its own pressure, not the mean, compresses it).
    pub fn modulus(&self, t: f64) -> f64 {
        compressibility::modulus_si(self.adiabatic, self.mean_pressure, t)
    }
}

/// One chamber's last two travels (the latest first), for BDF2.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Trail {
    dq: [f64; 2],
}

/// What a sub-step's chamber travels depend on besides the plunger: its length, the
/// return forces and stiffnesses at its start, the BDF2 coefficients (c, γ).
struct Frame<'a> {
    dt: f64,
    sr: &'a [f64],
    kr: &'a [f64],
    c: f64,
    gamma: f64,
}

/// The buffers of one sub-step, per chamber: return forces and their stiffnesses and the
/// rates at its start, the positions at its end, the new gas states.
#[derive(Clone, Debug, Default, PartialEq)]
struct Scratch {
    sr: Vec<f64>,
    kr: Vec<f64>,
    start: Vec<f64>,
    next: Vec<f64>,
    gas: Vec<Option<GasState>>,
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
    /// E_fl·F0 of the after-plunger chamber (4.34), at the start temperature like k*.
    e_f0: f64,
    /// The start temperature, at which the liquid's compressibility is taken.
    t0: f64,
    /// Liquid content c of the after-plunger chamber (reduced) and its reduced force σ
    /// (4.34) (the pressure times F0).
    pub rear: f64,
    rear_sigma: f64,
    /// Compressive force S [N] (negative: the after-plunger chamber resists extension)
    /// and coupling compression u [m].
    s: f64,
    u: f64,
    work: f64,
    dissipated: f64,
    power: f64,
    pub oil: ThermalNode,
    /// State of each real-gas chamber (`None` for the other return mechanisms).
    pub gas: Vec<Option<GasState>>,
    /// The first gas state the laws could not evaluate (a chamber at its co-volume):
    /// the member stops there and says why.
    pub failure: Option<String>,
    /// The sub-step the error control proposes next [s] (0: none yet).
    next_dt: f64,
    /// The last two sub-steps for BDF2: each chamber's travel, their lengths [s], and the
    /// plunger's direction in the last one and the one before.
    trail: Vec<Trail>,
    h_trail: [f64; 2],
    dir_trail: f64,
    dir_trail_2: f64,
    /// A sub-step's buffers, kept to spare an allocation per sub-step: no state.
    scratch: Scratch,
    /// Sub-steps taken since the start (a diagnostic of the error control's cost; not
    /// part of the FMU state).
    pub substeps: u64,
}

impl Member {
    pub fn new(p: MemberParams, t_start: f64) -> Member {
        let n = p.chambers.len();
        let k = p.k_series(t_start);
        let e_f0 = p.modulus(t_start) * p.plunger_area;
        let gas = p.chambers.iter().map(|c| if let Return::RealGas(g) = &c.ret { Some(g.start()) } else { None }).collect();
        Member {
            p,
            q: vec![0.0; n],
            k,
            e_f0,
            t0: t_start,
            rear: 0.0,
            rear_sigma: 0.0,
            s: 0.0,
            u: 0.0,
            work: 0.0,
            dissipated: 0.0,
            power: 0.0,
            oil: ThermalNode::new(t_start),
            gas,
            failure: None,
            next_dt: 0.0,
            trail: vec![Trail::default(); n],
            h_trail: [0.0; 2],
            dir_trail: 0.0,
            dir_trail_2: 0.0,
            scratch: Scratch::default(),
            substeps: 0,
        }
    }

    /// Whether a chamber holds a real gas with its own state.
    pub fn has_real_gas(&self) -> bool {
        self.gas.iter().any(Option::is_some)
    }

    /// Return force S_Ri of chamber `i` at its present state.
    fn return_force(&self, i: usize) -> f64 {
        match (&self.p.chambers[i].ret, &self.gas[i]) {
            (Return::RealGas(_), Some(s)) => self.p.plunger_area * s.pressure.max(0.0),
            (r, _) => r.force(self.q[i]),
        }
    }

    /// Stiffness dS_Ri/dq_i [N/m] of chamber `i`'s return mechanism at its present state
    /// (0 where a gas state cannot be evaluated: the step then reports the failure).
    fn return_stiffness(&self, i: usize) -> f64 {
        let q = self.q[i];
        let k = match (&self.p.chambers[i].ret, &self.gas[i]) {
            (Return::RealGas(g), Some(s)) => self.p.plunger_area * self.p.plunger_area * g.stiffness(s).unwrap_or(0.0),
            (Return::Spring { k, .. }, _) => *k,
            (Return::Gas { s0, l, n }, _) => n * s0 * (l / (l - q)).powf(*n) / (l - q),
            (Return::RealGas(_), None) => 0.0,
        };
        if k.is_finite() {
            k.max(0.0)
        } else {
            0.0
        }
    }

    /// The work the real-gas chambers return on release (their stored energy), and
    /// the error if a state cannot be evaluated.
    fn gas_stored(&self) -> Result<f64, String> {
        let mut sum = 0.0;
        for (c, s) in self.p.chambers.iter().zip(&self.gas) {
            if let (Return::RealGas(g), Some(s)) = (&c.ret, s) {
                sum += c.count * g.returnable_work(s.volume, s.temperature).map_err(|e| e.to_string())?;
            }
        }
        Ok(sum)
    }

    /// Coupling force (the project's sign: compression negative).
    pub fn force(&self) -> f64 {
        -self.s
    }
    /// The series stiffness k* in use (with the exact column its tangent at the present
    /// force).
    pub fn k_series(&self) -> f64 {
        if !self.p.exact_column {
            return self.k;
        }
        let (_, d_s, _) = self.column(self.s, self.plunger());
        1.0 / d_s
    }

    /// The exact column (4.21)-(4.22), its displacement D(S, x), ∂D/∂S and the strain ε
    /// it is at: with x the
    /// liquid displaced into the chambers (reduced), chamber O keeps the mass of the
    /// column l − x at its pressure p = S/F0, so the plunger stands at
    /// `D = x + (l − x)·ε(p)/(1 + ε(p))` ahead of it (ε of (4.13)-(4.16), the liquid at rest
    /// at the atmosphere), and element k adds S/k_k. Read from mass conservation
    /// ρ_O·(l − x_p) + Σ ρ_i·q_i = ρ⁰·l with the chambers' liquid uncompressed (ρ_i = ρ⁰): it
    /// gives q_O = Σ(ρ_i/ρ_O)·q_i + l·(1 − ρ⁰/ρ_O), which is (4.24) except the factor
    /// ρ⁰/ρ_O that (4.24) has once more on the q_i (its m_O takes the liquid that left at
    /// the initial density). Beyond x = l the column has no length left.
    fn column(&self, s: f64, x: f64) -> (f64, f64, f64) {
        let p = &self.p;
        let (eps, slope) = compressibility::strain_si(p.adiabatic, s.max(0.0) / p.plunger_area, self.t0);
        let length = (p.liquid_length - x).max(0.0);
        let d = s / p.k_k + x + length * eps / (1.0 + eps);
        // (at S = 0 the slope from above: the column starts at its modulus at 0)
        let d_s = 1.0 / p.k_k + if s >= 0.0 { length * slope / (p.plunger_area * (1.0 + eps) * (1.0 + eps)) } else { 0.0 };
        (d, d_s, eps)
    }

    /// Element k and the liquid column in series at coupling compression `u` with the
    /// liquid displaced `x`: the force S and dS/dx. Linear: S = k*·(u − x). Exact: the
    /// root of D(S, x) = u, which rises and flattens in S (the liquid stiffens), in its
    /// bracket 0 < S ≤ k_k·(u − x): Newton from the linear guess, bisecting where a step
    /// would leave the bracket.
    fn series(&self, u: f64, x: f64) -> (f64, f64) {
        if !self.p.exact_column {
            return (self.k * (u - x), -self.k);
        }
        if u - x <= 0.0 {
            return (self.p.k_k * (u - x), -self.p.k_k);
        }
        let (mut lo, mut hi) = (0.0, self.p.k_k * (u - x));
        let mut s = (self.k * (u - x)).clamp(lo, hi);
        for _ in 0..100 {
            let (d, d_s, _) = self.column(s, x);
            if d > u {
                hi = s;
            } else {
                lo = s;
            }
            let newton = s - (d - u) / d_s;
            let next = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
            if (next - s).abs() <= 1e-15 * s.abs().max(1.0) || hi - lo <= 1e-15 * hi {
                s = next;
                break;
            }
            s = next;
        }
        // ∂D/∂x = 1 − ε/(1 + ε) inside the column, 1 beyond it.
        let (_, d_s, eps) = self.column(s, x);
        let d_x = if x < self.p.liquid_length { 1.0 / (1.0 + eps) } else { 1.0 };
        (s, -d_x / d_s)
    }
    pub fn work(&self) -> f64 {
        self.work
    }
    /// Energy absorbed: with real-gas chambers W − E_stored (throttling, seal friction
    /// and what the gas's heat exchange took from the work it can return), else the sum
    /// of the sub-steps' dissipation.
    pub fn dissipated(&self) -> f64 {
        if self.has_real_gas() {
            self.work - self.stored()
        } else {
            self.dissipated
        }
    }
    pub fn power(&self) -> f64 {
        self.power
    }
    /// Force S_{N+1} of the after-plunger chamber (4.34) on the plunger's rear face
    /// [N]: its pressure times F_{N+1}.
    pub fn rear_force(&self) -> f64 {
        self.p.rear.map_or(0.0, |r| r.area_ratio * self.rear_sigma)
    }
    /// Pressure in the after-plunger chamber [Pa].
    pub fn rear_pressure(&self) -> f64 {
        self.rear_sigma / self.p.plunger_area
    }
    /// Plunger position x (reduced): coupling compression less the series element (with
    /// the exact column: the liquid displaced, D(S, x) = u inverted).
    pub fn plunger(&self) -> f64 {
        if !self.p.exact_column {
            return self.u - self.s / self.k;
        }
        let ahead = self.u - self.s / self.p.k_k;
        let (eps, _) = compressibility::strain_si(self.p.adiabatic, self.s.max(0.0) / self.p.plunger_area, self.t0);
        let x = ahead * (1.0 + eps) - self.p.liquid_length * eps;
        if x <= self.p.liquid_length {
            x
        } else {
            ahead
        }
    }

    /// Elastic energy: element k and liquid, the return mechanisms and the compressed
    /// after-plunger liquid ([`Rear::energy`]).
    pub fn stored(&self) -> f64 {
        self.stored_mechanical() + self.gas_stored().unwrap_or(f64::NAN)
    }

    /// Stored energy except the real-gas chambers': cheap, for every sub-step.
    fn stored_mechanical(&self) -> f64 {
        let chambers: f64 = self.p.chambers.iter().zip(&self.q).map(|(c, &q)| c.count * (c.ret.energy(q) - c.ret.energy(0.0))).sum();
        let x = self.plunger();
        let rear = self.p.rear.map_or(0.0, |r| r.energy(self.rear, x, self.e_f0));
        let series = if self.p.exact_column {
            // Element k, and the column l − x compressed to p (its uncompressed volume
            // F0·(l − x) times G(p)); liquid that leaves takes its share to the throttle.
            let p = &self.p;
            let column = (p.liquid_length - x).max(0.0) * p.plunger_area;
            0.5 * self.s * self.s / p.k_k
                + column * compressibility::compression_work_si(p.adiabatic, self.s.max(0.0) / p.plunger_area, self.t0)
        } else {
            0.5 * self.s * self.s / self.k
        };
        series + chambers + rear
    }

    /// (4.34) The after-plunger chamber at the end of a sub-step with the plunger at `x`
    /// ([`Rear::end`]): chamber O loaded with the coupling's share `share` of S_0 (slope
    /// `share_x`), or unloaded (`None`).
    fn rear_end(&self, rear: &Rear, x: f64, dt: f64, share: Option<(f64, f64)>) -> RearEnd {
        let factor = self.p.beta_factor(self.oil.temperature);
        let (drive, drive_x, gamma) = match share {
            Some((a, a_x)) if rear.beta_in.is_some() => (a, a_x, 1.0 - rear.area_ratio),
            _ => (0.0, 0.0, 1.0),
        };
        rear.end(self.rear, x, dt, drive, drive_x, gamma, self.e_f0, factor)
    }

    /// (4.27) The rate of chamber `i`'s piston at plunger-side force `s0`, return force
    /// `sr` and plunger at `x`, from its position `q`: zero inside the friction band and
    /// against its stops.
    fn rate(&self, i: usize, s0: f64, x: f64, sr: f64, q: f64) -> f64 {
        let c = &self.p.chambers[i];
        let (excess, filling) = if s0 > sr * (1.0 + c.kappa) && q < c.stroke {
            (s0 - sr * (1.0 + c.kappa), true)
        } else if s0 < sr * (1.0 - c.kappa) && q > 0.0 {
            (sr * (1.0 - c.kappa) - s0, false)
        } else {
            return 0.0;
        };
        let beta = c.profile.map_or(c.beta, |p| p.beta(x, filling)) * self.p.beta_factor(self.oil.temperature);
        let speed = (excess / beta).sqrt();
        if filling {
            speed
        } else {
            -speed
        }
    }

    /// (4.27) over a sub-step, implicit in the return force: the travel Δq of chamber
    /// `i`'s piston over `f.dt` with the return force at its end, linearised as
    /// `sr + kr·Δq` (`kr` its stiffness), so that a gas spring's rise within the step
    /// slows the flow it drives; the end rate r by BDF2, Δq = c·Δq_last + γ·dt·r
    /// (backward Euler: c = 0, γ = 1). Filling, β·r² = s0 − (sr + kr·Δq)(1 + κ): a
    /// quadratic in w = γ·dt·r (emptying alike), the regime that of the end state. With
    /// its slopes ∂Δq/∂s0 and ∂Δq/∂x (through β(x)).
    fn travel(&self, i: usize, s0: f64, x: f64, f: &Frame) -> (f64, f64, f64) {
        let (c, q) = (&self.p.chambers[i], self.q[i]);
        let (sr, kr) = (f.sr[i], f.kr[i]);
        let drift = f.c * self.trail[i].dq[0];
        let g2 = (f.gamma * f.dt) * (f.gamma * f.dt);
        // The end state's regime, judged where the rate vanishes (Δq = drift).
        let (fill, empty) = (1.0 + c.kappa, 1.0 - c.kappa);
        let (excess, seal, filling) = if s0 > (sr + kr * drift) * fill && q < c.stroke {
            (s0 - (sr + kr * drift) * fill, fill, true)
        } else if s0 < (sr + kr * drift) * empty && q > 0.0 {
            ((sr + kr * drift) * empty - s0, empty, false)
        } else {
            return (if q < c.stroke && q > 0.0 { drift } else { 0.0 }, 0.0, 0.0);
        };
        let (beta, beta_x) = c.profile.map_or((c.beta, 0.0), |p| (p.beta(x, filling), p.slope(x, filling)));
        // The oil temperature at the sub-step's start (explicit: it changes slowly).
        let factor = self.p.beta_factor(self.oil.temperature);
        let (beta, beta_x) = (beta * factor, beta_x * factor);
        let b = kr * seal * g2;
        let w = crate::numeric::stable_root(beta, b, excess * g2);
        let den = 2.0 * beta * w + b;
        if w == 0.0 || den <= 0.0 {
            return (drift, 0.0, 0.0);
        }
        let (d_s0, d_x) = (g2 / den, -w * w / den * beta_x);
        if filling {
            (drift + w, d_s0, d_x)
        } else {
            (drift - w, d_s0, -d_x)
        }
    }

    /// Chamber O's volume balance Σ a_i·q_i' − x at the end of a sub-step with the
    /// plunger at `x` and plunger-side force `s0` (of slope `s0_x` in x): its value and
    /// slope in x, the positions q_i' into `out`. Decreasing in x; ≥ −x, so positive for
    /// x < 0.
    fn balance(&self, x: f64, s0: f64, s0_x: f64, f: &Frame, out: &mut [f64]) -> (f64, f64) {
        let (mut sum, mut slope) = (-x, -1.0);
        for (i, o) in out.iter_mut().enumerate() {
            let (q, c) = (self.q[i], &self.p.chambers[i]);
            let (dq, dq_s0, dq_x) = self.travel(i, s0, x, f);
            let free = q + dq;
            // The stop conditions of (4.27): no piston beyond its stroke or back past 0.
            *o = free.clamp(0.0, c.stroke);
            sum += c.count * *o;
            if *o == free {
                slope += c.count * (dq_s0 * s0_x + dq_x);
            }
        }
        (sum, slope)
    }

    /// Moves to coupling input `q` over `dt` seconds, the input moving on a straight line.
    ///
    /// With a `tolerance` the member takes as many sub-steps as its error control asks
    /// ([`crate::numeric::error_controlled`]), on the local error in the plunger position
    /// x = Σ a_i q_i: for a backward-Euler sub-step ½·|Δx − ẋ(start)·h| (the chambers'
    /// rates at the start, with the sub-step's own friction direction, against the travel
    /// the step took), for a BDF2 sub-step (1 + ω)²/(6ω(1 + 2ω))·h³·|x‴| (ω the ratio of
    /// the step to the last one). The first sub-step of a call is at most twice the last
    /// one (BDF2 goes on across calls); a displacement within the tolerance between calls
    /// (a host's rounding of q + v·h) keeps the trail.
    pub fn move_to(&mut self, q: f64, dt: f64) {
        let u = -q;
        if (dt == 0.0 && u == self.u) || self.failure.is_some() {
            return;
        }
        let tol = self.p.tolerance;
        if dt == 0.0 || tol == 0.0 {
            let _ = self.step(u, dt, f64::INFINITY); // no bound: never refused
            return;
        }
        let u0 = self.u;
        // At most 2-fold growth, also from the last sub-step of the previous call: BDF2's
        // zero-stability.
        let proposed = if self.h_trail[0] > 0.0 { self.next_dt.min(2.0 * self.h_trail[0]) } else { self.next_dt };
        self.next_dt = crate::numeric::error_controlled(dt, tol, proposed, 2.0, |fraction, h, bound| {
            let target = if fraction == 1.0 { u } else { u0 + (u - u0) * fraction };
            match self.step(target, h, bound) {
                Ok(_) if self.failure.is_some() => Substep::Failed,
                Ok((err, order)) => Substep::Taken(err, order),
                Err(err) => Substep::Refused(err),
            }
        });
    }

    /// One implicit sub-step (BDF2 on the trail, else backward Euler) to compression `u`
    /// over `dt`. A step whose error estimate (m, see [`Member::move_to`]) exceeds `bound`
    /// is not taken (`Err`, with the estimate); a taken one returns its estimate and the
    /// power of h it grows with.
    fn step(&mut self, u: f64, dt: f64, bound: f64) -> Result<(f64, i32), f64> {
        // The buffers are the member's, taken for the step and given back at every exit.
        let mut w = std::mem::take(&mut self.scratch);
        let n = self.q.len();
        w.sr.clear();
        w.sr.extend((0..n).map(|i| self.return_force(i)));
        w.kr.clear();
        w.kr.extend((0..n).map(|i| if dt > 0.0 { self.return_stiffness(i) } else { 0.0 }));
        w.next.clear();
        w.next.resize(n, 0.0);
        let direction = crate::coupling::direction(self.u, u);
        // (4.3): the seal friction on the coupling's share S, opposing the plunger.
        let kappa_0 = self.p.kappa_0;
        let share = |(s, s_x): (f64, f64)| {
            let friction = 1.0 + kappa_0 * direction * if s < 0.0 { -1.0 } else { 1.0 };
            (s / friction, s_x / friction)
        };
        // BDF2 on the trail of the last sub-steps while the plunger keeps its direction
        // and the sub-step grows at most 2-fold (BDF2's zero-stability); else backward
        // Euler, which also starts the trail.
        let omega = dt / self.h_trail[0];
        let bdf = dt > 0.0 && self.h_trail[0] > 0.0 && omega <= 2.0 && direction == self.dir_trail && direction != 0.0;
        let (c, gamma) = if bdf { crate::numeric::bdf2_coefficients(omega) } else { (0.0, 1.0) };
        let frame = Frame { dt, sr: &w.sr, kr: &w.kr, c, gamma };
        // (4.3) with the plunger at x and chamber O loaded: S = k*·(u − x), S_0 = its share
        // plus S_{N+1}, with the slope in x and the after-plunger chamber's end state.
        let rear = self.p.rear;
        let fed = rear.is_some_and(|r| r.beta_in.is_some());
        let loaded = |x: f64| {
            let series = self.series(u, x);
            let (a, a_x) = share(series);
            match &rear {
                None => (a, a_x, RearEnd::default(), series.0),
                Some(r) => {
                    let e = self.rear_end(r, x, dt, Some((a, a_x)));
                    (a + r.area_ratio * e.sigma, a_x + r.area_ratio * e.sigma_x, e, series.0)
                }
            }
        };
        // The rear chamber's content in chamber O's balance (fed from O only).
        let in_balance = |e: &RearEnd| if fed { (e.content, e.content_x) } else { (0.0, 0.0) };
        // The chambers' rates at the start of the sub-step (its own friction direction):
        // the first guess of the plunger's travel, and the error estimate below.
        let r_start = rear.map_or(0.0, |r| r.area_ratio);
        let (x0, s0_start) = (self.plunger(), share((self.s, 0.0)).0 + r_start * self.rear_sigma);
        w.start.clear();
        w.start.extend((0..n).map(|i| self.rate(i, s0_start, x0, w.sr[i], self.q[i])));
        let guess: f64 =
            (0..n).map(|i| self.p.chambers[i].count * (self.q[i] + w.start[i] * dt).clamp(0.0, self.p.chambers[i].stroke)).sum();
        // Where chamber O's pressure vanishes (S_0 = 0): u without an after-plunger
        // chamber, else between u and where its content no longer fills it.
        let full_at = rear.map_or(u, |r| self.rear / r.area_ratio);
        let x_free = if rear.is_some() && full_at > u { bisect(u, full_at, |x| loaded(x).0 > 0.0) } else { u };
        let unloaded = rear.map(|r| self.rear_end(&r, x_free, dt, None)).unwrap_or_default();
        let (rear_end, s_new) = if self.balance(x_free, 0.0, 0.0, &frame, &mut w.next).0 + in_balance(&unloaded).0 >= 0.0 {
            (unloaded, self.series(u, x_free).0) // lifted off: the chambers' pistons are ahead of the plunger
        } else {
            let x = root_decreasing(-1e-12, x_free, guess, |x| {
                let (s0, s0_x, e, _) = loaded(x);
                let (c, c_x) = in_balance(&e);
                let (b, b_x) = self.balance(x, s0.max(0.0), if s0 > 0.0 { s0_x } else { 0.0 }, &frame, &mut w.next);
                (b + c, b_x + c_x)
            });
            let (s0, _, e, s) = loaded(x);
            self.balance(x, s0.max(0.0), 0.0, &frame, &mut w.next);
            (e, s)
        };
        // The local error: for backward Euler the start rates against the travel the
        // sub-step took, ½·|Δq − ṙ₀·h|; for BDF2 with three sub-steps behind it its local
        // error (1 + ω)²/(6ω(1 + 2ω))·h³·|q‴| (ω = h/h_last; (2/9)·h³·|q‴| for equal
        // steps), q‴ = 6·Δ³q from the third divided difference over the four points.
        let (h1, h2) = (self.h_trail[0], self.h_trail[1]);
        let full_trail = bdf && h2 > 0.0 && self.dir_trail_2 == direction;
        let order = if full_trail { 3 } else { 2 };
        let mut err = 0.0;
        let mut order = order;
        if dt > 0.0 {
            for (i, (&q_end, ch)) in w.next.iter().zip(&self.p.chambers).enumerate() {
                let dq = q_end - self.q[i];
                let e = if full_trail {
                    crate::numeric::bdf2_error(dt, dq, [h1, h2], self.trail[i].dq)
                } else {
                    0.5 * (dq - w.start[i] * dt).abs()
                };
                err += ch.count * e;
            }
            // The after-plunger chamber's content, backward Euler: ½·|Δc − ċ(start)·h|
            // where it flows through a channel; refilled freely from the reservoir it
            // follows the capacity r·x, whose error the chambers' estimate holds.
            let filling_freely = |r: &Rear| r.beta_in.is_none() && self.rear_sigma == 0.0 && rear_end.sigma == 0.0;
            if let Some(r) = rear.as_ref().filter(|r| !filling_freely(r)) {
                let factor = self.p.beta_factor(self.oil.temperature);
                let e = 0.5 * (rear_end.content - self.rear - r.rate(s0_start, self.rear_sigma, factor) * dt).abs();
                if e > err {
                    order = 2;
                }
                err += e;
            }
            // (a NaN estimate is no evidence of a small error: refused where it can be)
            if err > bound || (err.is_nan() && bound.is_finite()) {
                self.scratch = w;
                return Err(err);
            }
        }
        let work = 0.5 * (self.s + s_new) * (u - self.u);
        let stored_old = self.stored_mechanical();
        // The real-gas chambers: work done on the gas (trapezoid of F0·p over the piston's
        // travel), and their new states (chapter 7) with the oil as their wall, before
        // anything is committed: a state the gas law cannot evaluate refuses a trial
        // sub-step (the error control tries a shorter one), and ends the run only where
        // no shorter one is left.
        let mut gas_new = std::mem::take(&mut w.gas);
        gas_new.clone_from(&self.gas);
        let (mut on_gas, mut gas_heat) = (0.0, 0.0);
        let t_wall = self.oil.temperature;
        for i in 0..self.q.len() {
            let (Return::RealGas(g), Some(state)) = (&self.p.chambers[i].ret, gas_new[i].as_mut()) else { continue };
            let c = &self.p.chambers[i];
            let dq = w.next[i] - self.q[i];
            // (7.12): the seal friction of the chamber's piston heats its gas.
            let friction = c.kappa * w.sr[i] * dq.abs();
            let lost_before = state.heat_to_wall;
            if let Err(e) = g.step(state, g.v0 - self.p.plunger_area * w.next[i], dt, t_wall, friction) {
                let refusable = bound.is_finite() && dt > crate::numeric::MIN_SUBSTEP;
                w.gas = gas_new;
                self.scratch = w;
                if refusable {
                    return Err(f64::INFINITY);
                }
                self.failure = Some(format!("gas chamber {}: {e}", i + 1));
                return Ok((err, order));
            }
            on_gas += c.count * (0.5 * (w.sr[i] + self.p.plunger_area * state.pressure) * dq - friction);
            gas_heat += c.count * (state.heat_to_wall - lost_before);
        }
        w.gas = std::mem::replace(&mut self.gas, gas_new);
        let q_old = std::mem::replace(&mut self.q, std::mem::take(&mut w.next));
        if dt > 0.0 {
            for (t, (&q1, &q0)) in self.trail.iter_mut().zip(self.q.iter().zip(&q_old)) {
                t.dq = [q1 - q0, t.dq[0]];
            }
            // A new direction starts a new trail.
            let continues = direction == self.dir_trail;
            self.h_trail = [dt, if continues { self.h_trail[0] } else { 0.0 }];
            self.dir_trail_2 = if continues { self.dir_trail } else { 0.0 };
            self.dir_trail = direction;
        } else if (u - self.u).abs() > self.p.tolerance {
            // An instantaneous displacement: the trail no longer describes the motion
            // (one within the tolerance, a host's rounding, leaves it).
            (self.h_trail, self.dir_trail, self.dir_trail_2) = ([0.0; 2], 0.0, 0.0);
        }
        (self.rear, self.rear_sigma) = (rear_end.content, rear_end.sigma);
        self.s = s_new;
        self.u = u;
        // Throttling and seal friction: what the work did not store or give to the gas;
        // the oil also takes the heat the gas gives its wall.
        let heat = work - (self.stored_mechanical() - stored_old) - on_gas;
        self.work += work;
        self.dissipated += heat;
        if dt > 0.0 {
            self.power = (heat + gas_heat) / dt;
        }
        self.oil.step(&self.p.thermal, heat + gas_heat, dt);
        self.substeps += 1;
        w.next = q_old;
        self.scratch = w;
        Ok((err, order))
    }

    pub fn save(&self) -> Vec<f64> {
        let mut v = vec![
            self.s,
            self.u,
            self.work,
            self.dissipated,
            self.power,
            self.oil.temperature,
            self.oil.heat_lost,
            self.rear,
            self.rear_sigma,
            self.next_dt,
            self.h_trail[0],
            self.h_trail[1],
            self.dir_trail,
            self.dir_trail_2,
        ];
        v.extend(&self.q);
        v.extend(self.trail.iter().flat_map(|t| t.dq));
        for s in self.gas.iter().flatten() {
            v.extend([s.volume, s.temperature, s.pressure, s.heat_to_wall]);
        }
        v
    }

    pub fn load(&mut self, s: &[f64]) -> Result<(), String> {
        const FIXED: usize = 14;
        let n_gas = self.gas.iter().flatten().count();
        let n = self.q.len();
        let expected = FIXED + 3 * n + 4 * n_gas;
        if s.len() != expected {
            return Err(format!("expected {expected} state values, got {}", s.len()));
        }
        let gas_values = &s[FIXED + 3 * n..];
        if gas_values.chunks(4).any(|g| !(g[0] > 0.0 && g[1] > 0.0 && g[2] >= 0.0) || g.iter().any(|x| !x.is_finite())) {
            return Err("state outside the model's domain (gas volume, temperature or pressure)".into());
        }
        let trail = &s[FIXED + n..FIXED + 3 * n];
        let s = &s[..FIXED + 3 * n];
        let direction = |d: f64| d == -1.0 || d == 0.0 || d == 1.0;
        if s.iter().any(|x| !x.is_finite())
            || s[5] <= 0.0
            || s[7] < 0.0
            || s[8] < 0.0
            || s[9] < 0.0
            || s[10] < 0.0
            || s[11] < 0.0
            || !direction(s[12])
            || !direction(s[13])
        {
            return Err("state outside the model's domain".into());
        }
        for ((q, &x), c) in self.q.iter_mut().zip(&s[FIXED..]).zip(&self.p.chambers) {
            if !(0.0..=c.stroke).contains(&x) {
                return Err("state outside the model's domain (piston beyond its stops)".into());
            }
            *q = x;
        }
        (self.s, self.u, self.work, self.dissipated, self.power) = (s[0], s[1], s[2], s[3], s[4]);
        (self.rear, self.rear_sigma, self.next_dt) = (s[7], s[8], s[9]);
        (self.h_trail, self.dir_trail, self.dir_trail_2) = ([s[10], s[11]], s[12], s[13]);
        for (t, d) in self.trail.iter_mut().zip(trail.chunks(2)) {
            t.dq = [d[0], d[1]];
        }
        self.oil = ThermalNode::restored(s[5], s[6]);
        for (state, g) in self.gas.iter_mut().flatten().zip(gas_values.chunks(4)) {
            *state = GasState { volume: g[0], temperature: g[1], pressure: g[2], heat_to_wall: g[3] };
        }
        self.failure = None;
        Ok(())
    }
}

/// The root of `f` (value and slope), decreasing on [lo, hi] with f(lo) > 0 ≥ f(hi), by
/// Newton's method from `guess`, kept inside the bracket (a step leaving it bisects):
/// quadratic where f is smooth, never lost at its kinks (the chambers' friction bands
/// and stops), to 1e-15 of the bracket.
fn root_decreasing(mut lo: f64, mut hi: f64, guess: f64, mut f: impl FnMut(f64) -> (f64, f64)) -> f64 {
    let tol = 1e-15 * (hi - lo).abs().max(hi.abs());
    let mut x = if guess > lo && guess < hi { guess } else { 0.5 * (lo + hi) };
    for _ in 0..200 {
        let (fx, slope) = f(x);
        if fx == 0.0 {
            return x;
        }
        if fx > 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - fx / slope;
        let next = if slope < 0.0 && newton >= lo && newton <= hi { newton } else { 0.5 * (lo + hi) };
        if (next - x).abs() <= tol || hi - lo <= tol {
            return next;
        }
        x = next;
    }
    x
}
