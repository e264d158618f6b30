//! The hydro-gas draft gear with a variable gas quantity in its working chamber
//! (chapter 8, Figure 8.1, (8.1)-(8.40)), plain Rust. The FMU is in [`fmu`].
//!
//! Per gear, reduced to the power piston (area F0), compression positive:
//! * the sleeve presses the liquid of chamber 16 through the control port 7 behind the
//!   floating piston; the liquid column and element k in series (stiffness k*) carry the
//!   force S = k*·(u − x) from the gear's compression u to the piston travel x;
//! * (4.3), (4.27) as in chapters 4 and 6: the plunger seal S_0 = S/(1 + κ_0·sign u̇);
//!   beyond the friction band S_R·(1 ± κ) of the floating piston's seals the liquid flows
//!   with S_0 − S_R(1 ± κ) = β·ẋ|ẋ| (β_in forward, β_out back); the safety valve 4 opens
//!   in parallel when that force exceeds S_g and passes √((·) − S_g)/β_v more;
//! * (8.1), (8.3): S_R = F0·p₁, V₁ = V₁₀ − F0·x; the receiver 14 has the fixed V₂;
//! * the double-acting valve 11: the maximum pressure valve passes gas 1 → 2 while
//!   p₁ > p_max, the minimum pressure valve 2 → 1 while p₁ < p_min, each opening in
//!   proportion to the pressure beyond its setting over a band (a valve spring; the
//!   monograph gives no valve characteristic), through the flow of (8.30)-(8.39) with
//!   choking ([`crate::gas::flow`]);
//! * the gas masses ν₁, ν₂ as states (8.10), (8.13)-(8.14); the temperatures by
//!   (8.11)-(8.27): the first approximation is the isentrope of the gas that stays
//!   (for the chamber that loses gas) or of the resident gas compressed by the inflow,
//!   per mole, plus for the receiving chamber the enthalpy the inflow brings beyond its
//!   own, (8.15)-(8.16) (C_p·(T_a1 − T_a2) for the ideal gas; the real gas's enthalpy
//!   h = C_v·T + u_res + p·V/ν here); then heat exchange between the chambers (8.17),
//!   with the wall (8.18)-(8.19), seal friction (8.20) and throttling (8.21) into gas 1;
//!   T = T_a + ΔQ/(ν·C_v) (8.24)-(8.27) and p from the law (8.28)-(8.29).
//!
//! (8.21) puts the heat of the throttled liquid into gas 1 at once. Taken literally at an
//! impact it sends the port's ~1.5 MN × 0.1 m into some 20 g of gas within 50 ms and
//! heats it by thousands of kelvin; the heat is the liquid's, and reaches the gas through
//! the wall. Here it heats the liquid and housing node, whose temperature is the wall
//! temperature of (8.18); the seal friction (8.20) heats gas 1 as printed.
//!
//! The wall of (8.18)-(8.19) is the housing and oil node, which starts at T_ext and
//! gives heat to the car (ambient); with a small heat capacity it is T_ext, as printed.
//!
//! Energy: E_stored = ½·S²/k* + the work gas 1 returns expanding with its valves shut to
//! V₁₀ (isentropically; isothermally in that mode). E_abs = W − E_stored holds the
//! throttling of liquid and gas, the seal friction, the heat given off, and the energy
//! the gas moved into the receiver still holds (the minimum pressure valve returns part
//! of it on the back stroke, and a gas colder than its wall turns some of the wall's heat
//! back into work: E_abs is net and can fall, `coupling::NET_ABSORBED`).

pub mod fmu;

use crate::gas::flow;
use crate::gas::nitrogen::{C_V, MOLAR_MASS};
use crate::gas::{GasError, GasLaw, GasSpec, Law, Thermal};
use crate::numeric::Substep;
use crate::thermal::{ThermalNode, ThermalParams};

/// How the gas exchanges heat.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mode {
    Adiabatic,
    Isothermal,
    Exchange,
}

/// A pressure-controlled valve: closed at `set`, fully open (area `area`) at
/// `set·(1 ± band)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Valve {
    pub set: f64,
    pub band: f64,
    pub area: f64,
}

impl Valve {
    /// Open area at pressure `p` beyond the setting by `excess` [Pa] (≤ 0: closed).
    fn area(&self, excess: f64) -> f64 {
        self.area * (excess / (self.band * self.set)).clamp(0.0, 1.0)
    }
}

/// The fixed data of one gear (SI).
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    pub law: Law,
    pub mode: Mode,
    pub plunger_area: f64,
    pub stroke: f64,
    /// Series stiffness k* of the liquid column and element k [N/m].
    pub k_series: f64,
    pub kappa_0: f64,
    pub kappa: f64,
    /// Rest volumes [m³] and start states of chamber 1 (working) and 2 (receiver).
    pub volume: [f64; 2],
    pub moles: [f64; 2],
    pub t_start: f64,
    pub max_valve: Valve,
    pub min_valve: Valve,
    /// Resistance coefficient ξ of the valve channel (8.38).
    pub xi: f64,
    /// Control port 7, forward and back [N·s²/m²], the safety valve 4's opening force S_g
    /// [N] and resistance β_v.
    pub beta_in: f64,
    pub beta_out: f64,
    pub safety_force: f64,
    pub beta_safety: f64,
    /// Heat exchange [W/K]: gas i with the wall (8.18)-(8.19), between the gases (8.17).
    pub alpha_gas: [f64; 2],
    pub alpha_exchange: f64,
    pub housing: ThermalParams,
    /// Bound [m] on a sub-step's local error, as travel of the piston (the valve's gas
    /// flow counted as the piston travel that changes gas 1's volume alike); 0: one
    /// sub-step per call.
    pub tolerance: f64,
}

/// One gas chamber's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gas {
    pub moles: f64,
    pub volume: f64,
    pub temperature: f64,
    pub pressure: f64,
}

/// The gear's state.
#[derive(Clone, Debug, PartialEq)]
pub struct Gear {
    pub p: Params,
    /// Compression u [m], piston travel x [m], compressive force S [N].
    pub u: f64,
    pub x: f64,
    pub s: f64,
    pub gas: [Gas; 2],
    /// Chamber 1 as a closed chamber of its rest volume: its returnable work.
    closed: GasSpec,
    pub housing: ThermalNode,
    pub work: f64,
    pub power: f64,
    /// Molar flow through valve 11 in the last sub-step [mol/s] (1 → 2 positive) and
    /// whether it was critical.
    pub flow: f64,
    pub choked: bool,
    /// The first state the gas laws could not evaluate.
    pub failure: Option<String>,
    /// The sub-step length the error control proposes next, and the last one taken [s].
    pub next_dt: f64,
    pub last_dt: f64,
    /// The valve's molar flow at the start of the last sub-step, before the limit [mol/s].
    pub last_rate: f64,
    /// Sub-steps taken since the start (a diagnostic of the error control's cost; not
    /// part of the FMU state).
    pub substeps: u64,
}

impl Gear {
    /// The gear at rest (x = 0) at the start temperature.
    pub fn new(p: Params) -> Result<Gear, String> {
        let mut gas = [Gas { moles: 0.0, volume: 0.0, temperature: p.t_start, pressure: 0.0 }; 2];
        for (i, g) in gas.iter_mut().enumerate() {
            g.moles = p.moles[i];
            g.volume = p.volume[i];
            g.pressure = p.law.as_law().pressure(g.moles, g.volume, g.temperature).map_err(|e| format!("chamber {}: {e}", i + 1))?;
        }
        let housing = ThermalNode::new(p.t_start);
        let thermal = if p.mode == Mode::Isothermal { Thermal::Isothermal } else { Thermal::Adiabatic };
        let closed = GasSpec { law: p.law.clone(), moles: p.moles[0], v0: p.volume[0], t0: p.t_start, p0: gas[0].pressure, thermal };
        Ok(Gear {
            p,
            u: 0.0,
            x: 0.0,
            s: 0.0,
            gas,
            closed,
            housing,
            work: 0.0,
            power: 0.0,
            flow: 0.0,
            choked: false,
            failure: None,
            next_dt: 0.0,
            last_dt: 0.0,
            last_rate: 0.0,
            substeps: 0,
        })
    }

    fn law(&self) -> &dyn GasLaw {
        self.p.law.as_law()
    }

    /// Gas force S_R = F0·p₁ (8.1).
    pub fn gas_force(&self) -> f64 {
        self.p.plunger_area * self.gas[0].pressure
    }

    /// Elastic energy of the liquid and element k.
    fn elastic(&self) -> f64 {
        0.5 * self.s * self.s / self.p.k_series
    }

    /// E_stored (module documentation).
    pub fn stored(&self) -> f64 {
        let g = &self.gas[0];
        self.elastic() + self.closed.returnable_work_of(g.moles, g.volume, g.temperature).unwrap_or(f64::NAN)
    }

    /// Internal energy of the gases and the housing beyond their start [J] (for the
    /// first-law check: W = Δ(this) + E_el + heat to the car).
    pub fn internal_energy(&self) -> Result<f64, GasError> {
        let mut u = self.p.housing.capacity * self.housing.temperature;
        for g in &self.gas {
            u += g.moles * C_V * g.temperature + self.law().residual_energy(g.moles, g.volume, g.temperature)?;
        }
        Ok(u + self.elastic())
    }

    /// Molar enthalpy h = C_v·T + u_res/ν + p·V/ν of a chamber's gas [J/mol].
    fn enthalpy(&self, g: &Gas) -> Result<f64, GasError> {
        Ok(C_V * g.temperature + self.law().residual_energy(g.moles, g.volume, g.temperature)? / g.moles + g.pressure * g.volume / g.moles)
    }

    /// Hydraulic rate of the piston forward [m/s] for the excess force `e(r) = e0 − c·r`
    /// over the gas force: the control port's β_in·r² plus the safety valve beyond S_g.
    fn forward_rate(&self, e0: f64, c: f64) -> f64 {
        let beta = self.p.beta_in;
        let r = crate::numeric::stable_root(beta, c, e0);
        let f = beta * r * r;
        if f <= self.p.safety_force || self.p.beta_safety.is_infinite() {
            return r;
        }
        // Both open: the hydraulic force y solves y + c·r(y) = e0, r(y) rising in y.
        let rate = |y: f64| (y / beta).sqrt() + ((y - self.p.safety_force).max(0.0) / self.p.beta_safety).sqrt();
        let (mut lo, mut hi) = (self.p.safety_force, f);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if mid + c * rate(mid) < e0 {
                lo = mid
            } else {
                hi = mid
            }
            if hi - lo <= 1e-12 * hi {
                break;
            }
        }
        rate(0.5 * (lo + hi))
    }

    /// The piston travel at the end of a sub-step to compression `u1` over `dt`, the
    /// gas force `sr` at its start and its stiffness `kr`: (4.3), (4.27) with S at the
    /// end of the step, and the gas force there linearised as `sr + kr·Δx` (a gas spring
    /// whose rise within the step slows the flow it drives).
    fn piston_after(&self, u1: f64, dt: f64, sr: f64, kr: f64) -> f64 {
        let (k, p) = (self.p.k_series, &self.p);
        let fr = 1.0 + p.kappa_0 * crate::coupling::direction(self.u, u1);
        let a = k * (u1 - self.x) / fr; // S_0 with the piston held
        let c = k * dt / fr;
        let rate = if a > sr * (1.0 + p.kappa) {
            self.forward_rate(a - sr * (1.0 + p.kappa), c + kr * (1.0 + p.kappa) * dt)
        } else if a < sr * (1.0 - p.kappa) {
            let y = crate::numeric::stable_root(p.beta_out, c + kr * (1.0 - p.kappa) * dt, sr * (1.0 - p.kappa) - a);
            // Lifted off: the liquid returns under the gas force alone.
            -if a + c * y < 0.0 { (sr * (1.0 - p.kappa) / p.beta_out).sqrt() } else { y }
        } else {
            0.0
        };
        (self.x + rate * dt).clamp(0.0, p.stroke)
    }

    /// The piston's rate at the present state for a sub-step in the direction of `u1`
    /// (the explicit rate the error estimate compares with).
    fn rate_now(&self, u1: f64, sr: f64) -> f64 {
        let p = &self.p;
        let s0 = self.s / (1.0 + p.kappa_0 * crate::coupling::direction(self.u, u1));
        if s0 > sr * (1.0 + p.kappa) && self.x < p.stroke {
            self.forward_rate(s0 - sr * (1.0 + p.kappa), 0.0)
        } else if s0 < sr * (1.0 - p.kappa) && self.x > 0.0 {
            -((sr * (1.0 - p.kappa) - s0) / p.beta_out).sqrt()
        } else {
            0.0
        }
    }

    /// The molar flow through valve 11 at the present state [mol/s] (1 → 2 positive),
    /// and whether it is choked.
    fn valve_flow(&self) -> Result<(f64, bool), GasError> {
        let [g1, g2] = self.gas;
        let (from, to, area, sign) = if g1.pressure > g2.pressure {
            (g1, g2, self.p.max_valve.area(g1.pressure - self.p.max_valve.set), 1.0)
        } else {
            (g2, g1, self.p.min_valve.area(self.p.min_valve.set - g1.pressure), -1.0)
        };
        if area <= 0.0 {
            return Ok((0.0, false));
        }
        let rho = MOLAR_MASS * from.moles / from.volume; // (8.39)
        let source = flow::Source { p: from.pressure, t: from.temperature, rho, molar_mass: MOLAR_MASS };
        let f = flow::molar_flow(self.law(), source, to.pressure, flow::Channel { area, xi: self.p.xi })?;
        Ok((sign * f.moles_per_s, f.choked()))
    }

    /// Moves to compression `u1` over `dt` seconds, the input moving on a straight line,
    /// in as many sub-steps as the error control asks ([`crate::numeric::error_controlled`]).
    /// The local error estimate: ½·|Δx − ẋ(start)·h| of the piston (backward Euler
    /// against its explicit rate), plus the valve's explicit gas flow, ½·|ṅ − ṅ_last|·h²/h_last
    /// (the change of the flow since the last sub-step), as the piston travel that
    /// changes gas 1's volume by as much (V₁/(F0·ν₁) per mole).
    pub fn move_to(&mut self, u1: f64, dt: f64) {
        if self.failure.is_some() || (dt == 0.0 && u1 == self.u) {
            return;
        }
        let tol = self.p.tolerance;
        if dt == 0.0 || tol == 0.0 {
            if let Err(e) = self.try_move(u1, dt, f64::INFINITY) {
                self.failure = Some(e);
            }
            return;
        }
        let u0 = self.u;
        self.next_dt = crate::numeric::error_controlled(dt, tol, self.next_dt, 4.0, |fraction, h, bound| {
            let target = if fraction == 1.0 { u1 } else { u0 + (u1 - u0) * fraction };
            match self.try_move(target, h, bound) {
                Ok(Ok(err)) => Substep::Taken(err, 2),
                Ok(Err(err)) => Substep::Refused(err),
                // A state the gas laws cannot evaluate (nothing is committed before them)
                // refuses a trial sub-step; only where no shorter one is left it ends the run.
                Err(_) if bound.is_finite() && h > crate::numeric::MIN_SUBSTEP => Substep::Refused(f64::INFINITY),
                Err(e) => {
                    self.failure = Some(e);
                    Substep::Failed
                }
            }
        });
    }

    /// One sub-step; `Ok(Err(estimate))` when its error estimate exceeds `bound` (nothing
    /// changed), `Ok(Ok(estimate))` when taken.
    fn try_move(&mut self, u1: f64, dt: f64, bound: f64) -> Result<Result<f64, f64>, String> {
        let p = &self.p;
        let sr = self.gas_force();
        let g1 = self.gas[0];
        let thermal = if p.mode == Mode::Isothermal { Thermal::Isothermal } else { Thermal::Adiabatic };
        let kr = if dt > 0.0 {
            let k = crate::gas::chamber::stiffness_of(&p.law, thermal, g1.moles, g1.volume, g1.temperature, g1.pressure);
            (p.plunger_area * p.plunger_area * k.unwrap_or(0.0)).max(0.0)
        } else {
            0.0
        };
        let x1 = self.piston_after(u1, dt, sr, kr);
        let s1 = (p.k_series * (u1 - x1)).max(0.0);
        let work = 0.5 * (self.s + s1) * (u1 - self.u);
        let elastic_before = self.elastic();
        let dx = x1 - self.x;
        // Gas moved through valve 11 (explicit), at most half of what would end the
        // pressure difference that drives it (a valve cannot overshoot its closing).
        let (rate, choked) = if dt > 0.0 { self.valve_flow().map_err(|e| format!("valve 11: {e}"))? } else { (0.0, false) };
        let [g1, g2] = self.gas;
        let sensitivity = g1.pressure / g1.moles + g2.pressure / g2.moles;
        let limit = if rate > 0.0 {
            0.5 * (g1.pressure - g2.pressure.max(p.max_valve.set)).max(0.0) / sensitivity
        } else {
            0.5 * (g2.pressure.min(p.min_valve.set) - g1.pressure).max(0.0) / sensitivity
        };
        let dn = (rate * dt).clamp(-limit, limit); // 1 → 2 positive
        let mut err = 0.0;
        if dt > 0.0 {
            err = 0.5 * (x1 - self.x - self.rate_now(u1, sr) * dt).abs();
            if self.last_dt > 0.0 {
                err += 0.5 * (rate - self.last_rate).abs() * dt * dt / self.last_dt * g1.volume / (p.plunger_area * g1.moles);
            }
            // (a NaN estimate is no evidence of a small error: refused where it can be)
            if err > bound || (err.is_nan() && bound.is_finite()) {
                return Ok(Err(err));
            }
        }
        let h_from = if dn > 0.0 {
            self.enthalpy(&g1)
        } else if dn < 0.0 {
            self.enthalpy(&g2)
        } else {
            Ok(0.0)
        };
        let h_from = h_from.map_err(|e| format!("gas chamber {}: {e}", if dn > 0.0 { 1 } else { 2 }))?;

        // Heat into gas 1 from the floating piston's seals (8.20). The throttled liquid's
        // heat (8.21) goes to the liquid and housing (module documentation).
        let seal = p.kappa * sr * dx.abs();

        let volumes = [p.volume[0] - p.plunger_area * x1, p.volume[1]];
        let dns = [-dn, dn];
        let t_wall = self.housing.temperature;
        let mut next = self.gas;
        let mut heat_to_wall = 0.0;
        for i in 0..2 {
            let g = self.gas[i];
            let n1 = g.moles + dns[i];
            if n1 <= 0.0 {
                return Err(format!("gas chamber {}: emptied by valve 11", i + 1));
            }
            // The first approximation: the gas that stays, or the resident gas compressed
            // by the inflow, along its isentrope per mole.
            // (The gas that stays has the chamber's molar volume, so its pressure.)
            let (ta, guess) =
                crate::gas::chamber::isentrope_from_pressure(&p.law, n1, g.volume * n1 / g.moles, g.temperature, g.pressure, volumes[i])
                    .map_err(|e| format!("gas chamber {}: {e}", i + 1))?;
            let inflow = if dns[i] > 0.0 {
                let own = self.enthalpy(&g).map_err(|e| format!("gas chamber {}: {e}", i + 1))?;
                dns[i] * (h_from - own) // (8.15)-(8.16) with the real gas's enthalpy
            } else {
                0.0
            };
            let other = self.gas[1 - i].temperature;
            let q = match p.mode {
                Mode::Adiabatic => inflow,
                Mode::Isothermal => n1 * C_V * (p.t_start - ta),
                Mode::Exchange => {
                    let to_wall = p.alpha_gas[i] * (0.5 * ta + 0.5 * g.temperature - t_wall) * dt; // (8.18)-(8.19)
                    heat_to_wall += to_wall;
                    let exchange = -p.alpha_exchange * (g.temperature - other) * dt; // (8.17)
                    let friction = if i == 0 { seal } else { 0.0 };
                    inflow + exchange - to_wall + friction
                }
            };
            let t1 = match p.mode {
                Mode::Isothermal => p.t_start,
                _ => ta + q / (n1 * C_V), // (8.24)-(8.27)
            };
            if p.mode == Mode::Isothermal {
                heat_to_wall += -(q - inflow);
            }
            let pressure =
                self.law().pressure_near(n1, volumes[i], t1, guess * t1 / ta).map_err(|e| format!("gas chamber {}: {e}", i + 1))?;
            next[i] = Gas { moles: n1, volume: volumes[i], temperature: t1, pressure };
        }
        let on_gas = 0.5 * (sr + p.plunger_area * next[0].pressure) * dx;
        self.gas = next;
        self.x = x1;
        self.s = s1;
        self.u = u1;
        self.work += work;
        // What the work did not store elastically or give to the gas is heat of the
        // piston's friction and throttling; the part not sent into gas 1 (8.20)-(8.21)
        // heats the housing, as does the gas's heat to the wall.
        let dissipated = work - (self.elastic() - elastic_before) - on_gas;
        let into_gas = if p.mode == Mode::Exchange { seal.min(dissipated.max(0.0)) } else { 0.0 };
        let to_housing = dissipated - into_gas + heat_to_wall;
        self.flow = if dt > 0.0 { dn / dt } else { 0.0 };
        self.choked = choked && dn != 0.0;
        if dt > 0.0 {
            self.power = dissipated / dt;
        }
        self.housing.step(&p.housing, to_housing, dt);
        if dt > 0.0 {
            (self.last_dt, self.last_rate) = (dt, rate);
        }
        self.substeps += 1;
        Ok(Ok(err))
    }
}
