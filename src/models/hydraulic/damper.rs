//! Quadratic hydraulic damper (4.35) in series with the structure element k (4.4)-(4.6),
//! with the oil temperature of (4.38)-(4.41), plain Rust.
//!
//! The plunger stroke q_d and element k share the force: `S = k_k·q_k + β_k·q̇_k`,
//! `q_k = q − q_d` (4.5; β_k = 0: a spring) and `S = β·q̇_d·|q̇_d|` (β_e in extension, β_c
//! in compression). Over a sub-step the damper's rate v is taken at its end (backward
//! Euler, or BDF2 with `q_d' = q_d + carry + γ·dt·v`), so that through element k
//! `S = A − K·v` with `A = k_k·(q' − q_d − carry) + β_k·q̇` (the force if the plunger
//! stood still, q̇ the input's rate) and `K = γ·k_k·dt + β_k`; with the damper's law that
//! has a closed form, `|S'| = ((√(b² + 4|A|) − b)/2)²`, `b = K/√β`, `sign S' = sign A`.
//! A relief valve caps |S| (the plunger gives way at that force), stops hold the plunger
//! at q_d = −stroke_c and +stroke_e (element k takes the motion beyond). An
//! instantaneous move (dt = 0) finds the plunger rigid, element k's dashpot keeping its
//! force. The sub-steps are error
//! controlled ([`Damper::advance`]): cost grows with what the damper does, not with
//! the simulated time.
//!
//! β follows the oil: given directly (β at the reference temperature, scaled with the
//! density ρ(T)/ρ(T_ref), the resistance coefficient being taken constant), or from the
//! port geometry by (4.28) with ξ of (4.30)-(4.33) in their own Reynolds number
//! Re_p = (d/ν)·√(2Δp/ρ), solved together with Δp, and the back-pressure rule after
//! (4.33) ([`super::orifice::port_xi`]), ν(T) and ρ(T) of [`super::oil`]. The dissipated power heats one lumped node (oil and
//! housing, capacity C) that loses heat to ambient through the conductance α: (4.39)
//! with the heat capacity kept, so that it is the differential equation the monograph
//! says must be integrated for a series of impacts; for C → 0 it is (4.39) itself.

use super::oil::Oil;
use super::orifice::{self, Port, Section};
use crate::numeric::{self, Substep};
use crate::thermal::{ThermalNode, ThermalParams};

/// Ports that set β by (4.28) instead of a given β.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ports {
    /// Plunger area F0 [m²].
    pub plunger_area: f64,
    /// The channel's port, and a second section in series after it (4.29).
    pub port: Section,
    pub second: Option<Section>,
    /// Pressure on the ports' outlet side [Pa] (absolute: the back-pressure rule after
    /// (4.33)); its excess over the atmosphere sets the density ρ_i (4.9).
    pub p_out: f64,
    /// Whether the outlet liquid's compression is adiabatic ((4.16)) or isothermal
    /// ((4.14)) for ρ_i.
    pub adiabatic: bool,
}

/// The atmospheric pressure [Pa] over which (4.9) counts the excess p_i.
const ATMOSPHERE: f64 = 101_325.0;

impl Ports {
    /// (4.9) with ε of (4.14)/(4.16): the density ρ_i = ρ·(1 + ε(p_i, t)) of the liquid in
    /// the outlet chamber, p_i the excess of p_out over the atmosphere ((4.18) is its
    /// first-order form ρ·(1 + p_i/E)).
    pub fn density(&self, rho: f64, t: f64) -> f64 {
        rho * (1.0 + super::compressibility::strain_si(self.adiabatic, self.p_out - ATMOSPHERE, t).0)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DamperParams {
    /// β in compression and extension at `t_ref` [N·s²/m²] (used without ports).
    pub beta_c: f64,
    pub beta_e: f64,
    pub t_ref: f64,
    /// Whether β follows the oil temperature (off: β held at its reference value).
    pub follows_temperature: bool,
    pub ports: Option<Ports>,
    pub k_k: f64,
    /// Element k's viscous coefficient β_k [N·s/m] (4.5): `S = k_k·q_k + β_k·q̇_k`.
    pub beta_k: f64,
    /// The force at which the relief valve opens, in compression and extension [N]
    /// (infinite: none): beyond it the plunger gives way at that force.
    pub relief_c: f64,
    pub relief_e: f64,
    /// The plunger's stroke from q_d = 0 (the plunger where q = 0) towards compression
    /// and extension [m] (infinite: none): at a stop it rests and element k takes the
    /// motion.
    pub stroke_c: f64,
    pub stroke_e: f64,
    pub oil: Oil,
    pub thermal: ThermalParams,
}

/// State of the damper.
#[derive(Clone, Debug, PartialEq)]
pub struct Damper {
    pub p: DamperParams,
    /// Plunger stroke q_d [m] (signed like q).
    q_d: f64,
    /// Its rate over the last sub-step [m/s].
    v_d: f64,
    q: f64,
    /// The input's rate over the last sub-step [m/s] (element k's dashpot keeps its force
    /// β_k·(q̇ − q̇_d) through a move in no time).
    v_in: f64,
    s: f64,
    work: f64,
    dissipated: f64,
    power: f64,
    /// Oil and housing.
    pub oil: ThermalNode,
    /// The first departure of the port flow from its correlation's range, for one warning.
    pub range_note: Option<String>,
    /// The sub-step the error control proposes for the next call [s] (0: none yet).
    next_h: f64,
    /// BDF2's trail: the plunger's last two travels [m], their sub-steps [s] (0: none)
    /// and the sign of the force at the end of each, the latest first.
    trail: [f64; 2],
    h_trail: [f64; 2],
    sign_trail: [f64; 2],
    /// Sub-steps taken so far (a diagnostic of the error control's cost).
    pub substeps: u64,
}

impl Damper {
    /// A damper whose plunger starts at `q0`, within its stops: an error naming the stop
    /// otherwise.
    pub fn starting_at(p: DamperParams, q0: f64, t_start: f64) -> Result<Damper, String> {
        if q0 < -p.stroke_c || q0 > p.stroke_e {
            let (name, stroke) = if q0 < 0.0 { ("stroke_c", p.stroke_c) } else { ("stroke_e", p.stroke_e) };
            return Err(format!(
                "{name} = {stroke} m: the plunger starts at q_d = q = {q0} m, beyond its stop (the stops lie at q_d = -stroke_c and +stroke_e)"
            ));
        }
        Ok(Damper::new(p, q0, t_start))
    }

    pub fn new(p: DamperParams, q0: f64, t_start: f64) -> Damper {
        Damper {
            p,
            q_d: q0,
            v_d: 0.0,
            q: q0,
            v_in: 0.0,
            s: 0.0,
            work: 0.0,
            dissipated: 0.0,
            power: 0.0,
            oil: ThermalNode::new(t_start),
            range_note: None,
            next_h: 0.0,
            trail: [0.0; 2],
            h_trail: [0.0; 2],
            sign_trail: [0.0; 2],
            substeps: 0,
        }
    }

    pub fn force(&self) -> f64 {
        self.s
    }
    pub fn stroke(&self) -> f64 {
        self.q_d
    }
    /// The input q the damper was last moved to.
    pub fn input(&self) -> f64 {
        self.q
    }
    pub fn structure_deformation(&self) -> f64 {
        self.q - self.q_d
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
    pub fn stored(&self) -> f64 {
        let q_k = self.q - self.q_d;
        0.5 * self.p.k_k * q_k * q_k
    }

    /// The plunger's stops [m]: q_d within [−stroke_c, +stroke_e].
    fn stops(&self) -> (f64, f64) {
        (-self.p.stroke_c, self.p.stroke_e)
    }

    /// β for a force of sign `dir` (> 0 extension) at the current oil temperature and
    /// plunger rate.
    pub fn beta(&self, dir: f64) -> f64 {
        self.beta_and_port(dir).0
    }

    /// β and, with ports, how their ξ was found, at the last sub-step's plunger rate.
    fn beta_and_port(&self, dir: f64) -> (f64, Option<orifice::PortXi>) {
        self.beta_at(dir, self.v_d)
    }

    /// β and how the ports' ξ was found, for a force of sign `dir` and plunger rate `v_d`.
    fn beta_at(&self, dir: f64, v_d: f64) -> (f64, Option<orifice::PortXi>) {
        let p = &self.p;
        let t = if p.follows_temperature { self.oil.temperature } else { p.t_ref };
        match &p.ports {
            None => {
                let b = if dir > 0.0 { p.beta_e } else { p.beta_c };
                (b * p.oil.density(t) / p.oil.density(p.t_ref), None)
            }
            Some(ports) => {
                // Port velocities from continuity; ξ in Re_p (4.30)-(4.33), the sections
                // in series (4.29), the outlet liquid's density (4.9).
                let list = [ports.port, ports.second.unwrap_or(ports.port)];
                let sections = if ports.second.is_some() { &list[..] } else { &list[..1] };
                let rho = ports.density(p.oil.density(t), t);
                let (beta, port) = orifice::series_beta(ports.plunger_area, sections, dir > 0.0, v_d, p.oil.viscosity(t), rho, ports.p_out);
                (beta, Some(port))
            }
        }
    }

    /// Moves over `dt` seconds along the input path `q_at(fraction of dt)` (`q_at(1.0)`
    /// its end): in error-controlled implicit sub-steps for `tol` > 0 [m of plunger
    /// stroke], else in one backward-Euler step. The sub-steps are variable-step BDF2 on
    /// the trail of the last two (the member's scheme, [`crate::numeric::bdf2_error`]),
    /// backward Euler where the force changes sign; smooth motion takes about one per
    /// millisecond, a start or a reversal is stepped finely.
    pub fn advance(&mut self, q_at: impl Fn(f64) -> f64, dt: f64, tol: f64) {
        if dt == 0.0 || tol <= 0.0 {
            return self.move_to(q_at(1.0), dt);
        }
        // At most 2-fold growth, also from the last sub-step of the previous call: BDF2's
        // zero-stability.
        let proposed = if self.h_trail[0] > 0.0 { self.next_h.min(2.0 * self.h_trail[0]) } else { self.next_h };
        self.next_h = numeric::error_controlled(dt, tol, proposed, 2.0, |fraction, h, bound| {
            let q = q_at(fraction);
            // BDF2 on the trail while the force keeps its sign (the square-root law kinks
            // where it changes) and the sub-step grows at most 2-fold; else backward Euler,
            // which also starts the trail.
            let omega = h / self.h_trail[0];
            let mut bdf = self.h_trail[0] > 0.0 && omega <= 2.0 && self.sign_trail[0] != 0.0;
            let (mut c, mut gamma) = if bdf { numeric::bdf2_coefficients(omega) } else { (0.0, 1.0) };
            let (mut s, mut q_d) = self.solve_with(q, h, c * self.trail[0], gamma);
            if bdf && s.signum() != self.sign_trail[0] {
                // The force changes sign within the step: backward Euler across the kink.
                (bdf, c, gamma) = (false, 0.0, 1.0);
                (s, q_d) = self.solve_with(q, h, c, gamma);
            }
            let dir = s.signum();
            let dq = q_d - self.q_d;
            // The local error: BDF2's from the third divided difference over the trail
            // (order 3), else half the departure from the explicit Euler step (order 2).
            let full = bdf && self.h_trail[1] > 0.0 && self.sign_trail[1] == dir;
            let (err, order) =
                if full { (numeric::bdf2_error(h, dq, self.h_trail, self.trail), 3) } else { (0.5 * (dq - self.v_d * h).abs(), 2) };
            // (a NaN estimate is no evidence of a small error: refused where it can be)
            if err > bound || (err.is_nan() && bound.is_finite()) {
                return Substep::Refused(err);
            }
            self.commit(q, h, s, q_d);
            self.substeps += 1;
            self.trail = [dq, self.trail[0]];
            self.h_trail = [h, self.h_trail[0]];
            self.sign_trail = [dir, self.sign_trail[0]];
            Substep::Taken(err, order)
        });
    }

    /// Moves to input `q` over `dt` seconds (0: instantaneously, the plunger rigid).
    pub fn move_to(&mut self, q: f64, dt: f64) {
        if dt == 0.0 && q == self.q {
            return;
        }
        let (s, q_d) = self.solve(q, dt);
        self.commit(q, dt, s, q_d);
    }

    /// The force and plunger stroke at input `q` after `dt` (backward Euler, closed form).
    fn solve(&mut self, q: f64, dt: f64) -> (f64, f64) {
        self.solve_with(q, dt, 0.0, 1.0)
    }

    /// [`Damper::solve`] for the implicit step `q_d' = q_d + carry + γ·dt·q̇_d'` (BDF2's
    /// form; carry 0 and γ = 1: backward Euler), in the module's closed form with
    /// `A = k_k·(q' − q_d − carry) + β_k·q̇` and `K = γ·k_k·dt + β_k`; then the relief
    /// valve and the stops.
    fn solve_with(&mut self, q: f64, dt: f64, carry: f64, gamma: f64) -> (f64, f64) {
        let p = self.p;
        if dt == 0.0 {
            // In no time the plunger is rigid; element k's spring takes the move and its
            // dashpot keeps its force.
            return (p.k_k * (q - self.q_d) + p.beta_k * (self.v_in - self.v_d), self.q_d);
        }
        // Through element k: S = A − K·v for the plunger rate v at the step's end, with
        // q_d' = q_d + carry + γ·dt·v and the input's own rate over the step.
        let v_in = (q - self.q) / dt;
        let a = p.k_k * (q - self.q_d - carry) + p.beta_k * v_in;
        let k = gamma * p.k_k * dt + p.beta_k;
        let mut v = if a != 0.0 {
            let closed = |beta: f64| {
                let b = k / beta.sqrt();
                let z = 0.5 * ((b * b + 4.0 * a.abs()).sqrt() - b);
                z * z
            };
            let (s, port) = if p.ports.is_none() {
                (closed(self.beta_and_port(a).0), None)
            } else {
                // With ports β depends on v through ξ(Re_p): r(v) = β(v)·v² − (|A| − K·v)
                // rises with v (the port's pressure drop grows with its flow), from −|A| at
                // v = 0 to ≥ 0 at v = |A|/K: [`numeric::illinois`] on that bracket, from
                // the closed form at the last sub-step's β.
                let r = |v: f64| {
                    let (beta, _) = self.beta_at(a, v);
                    beta * v * v - (a.abs() - k * v)
                };
                let (lo, hi) = ((0.0, -a.abs()), (a.abs() / k, r(a.abs() / k)));
                let first = ((a.abs() - closed(self.beta_and_port(a).0)) / k).clamp(lo.0, hi.0);
                let v = numeric::illinois(lo, hi, Some(first), r, |lo, hi, _| hi - lo <= 1e-13 * hi);
                let (_, port) = self.beta_at(a, v);
                (a.abs() - k * v, port)
            };
            if let Some(f) = port {
                self.note_range(&f, s);
            }
            // The relief valve: beyond its force the plunger gives way at that force.
            let relief = if a > 0.0 { p.relief_e } else { p.relief_c };
            let s = s.max(0.0).min(relief);
            a.signum() * (a.abs() - s) / k
        } else {
            0.0
        };
        // The stops: the plunger rests at one, element k takes the rest of the motion.
        let (lo, hi) = self.stops();
        let free = self.q_d + carry + gamma * dt * v;
        let q_d = free.clamp(lo, hi);
        if q_d != free {
            v = (q_d - self.q_d - carry) / (gamma * dt);
        }
        (a - k * v, q_d)
    }

    /// A port flow outside the range of its correlation, noted once (the FMU logs it as
    /// one fmi2Warning): (4.30) holds for 10² < Re_p < 1.5·10⁵, (4.31)-(4.33) from 25 on;
    /// outside, the formula in use is continued (into the laminar flow below, which is
    /// physical). A start from rest passes below the range at a negligible force: the
    /// note waits for a force of 1 kN.
    fn note_range(&mut self, f: &orifice::PortXi, force: f64) {
        if self.p.ports.is_none() || self.range_note.is_some() || f.in_range || force < 1e3 {
            return;
        }
        let (what, range) = match (f.kind, f.thin_wall) {
            (Port::Nozzle, false) => ("nozzle flow", "(4.30)'s 1e2 < Re_p < 1.5e5"),
            (Port::Nozzle, true) => ("nozzle flow below 0.42 of its inlet pressure (thin-wall xi)", "1e2 < Re_p < 1.5e5"),
            (Port::Diaphragm, _) => ("thin-wall port flow", "(4.31)'s Re_p >= 25"),
        };
        self.range_note = Some(format!(
            "{what} at Re_p = {:.3e} (force {:.3} kN) lies outside {range}; xi = {:.3} by the formula's continuation",
            f.re_p,
            force * 1e-3,
            f.xi
        ));
    }

    /// Takes the sub-step [`Damper::solve`] found.
    fn commit(&mut self, q: f64, dt: f64, s: f64, q_d: f64) {
        // Work by the trapezoid rule, and what of it is not stored is dissipated: W =
        // E_abs + E_stored exactly. The plunger's part, the trapezoid of the force over
        // its stroke, heats the oil; the rest is element k's dashpot (4.5), in the car.
        let work = 0.5 * (self.s + s) * (q - self.q);
        let heat = 0.5 * (self.s + s) * (q_d - self.q_d);
        let stored_before = self.stored();
        if dt > 0.0 {
            self.v_d = (q_d - self.q_d) / dt;
            self.v_in = (q - self.q) / dt;
        }
        self.q_d = q_d;
        self.q = q;
        self.s = s;
        let absorbed = work - (self.stored() - stored_before);
        if dt > 0.0 {
            self.power = absorbed / dt;
        }
        self.work += work;
        self.dissipated += absorbed;
        self.oil.step(&self.p.thermal, heat, dt);
    }

    pub fn save(&self) -> Vec<f64> {
        let (t, lost) = (self.oil.temperature, self.oil.heat_lost);
        let mut v = vec![self.q_d, self.v_d, self.q, self.s, self.work, self.dissipated, self.power, t, lost, self.next_h];
        v.extend(self.trail.iter().chain(&self.h_trail).chain(&self.sign_trail));
        v.push(self.v_in);
        v
    }

    pub fn load(&mut self, s: &[f64]) -> Result<(), String> {
        let &[q_d, v_d, q, f, work, dissipated, power, t, lost, next_h, d1, d2, h1, h2, s1, s2, v_in] = s else {
            return Err(format!("expected 17 state values, got {}", s.len()));
        };
        let sign = |x: f64| [-1.0, 0.0, 1.0].contains(&x);
        if s.iter().any(|x| !x.is_finite()) || t <= 0.0 || next_h < 0.0 || h1 < 0.0 || h2 < 0.0 || !sign(s1) || !sign(s2) {
            return Err("state outside the model's domain".into());
        }
        let (lo, hi) = self.stops();
        if !(lo..=hi).contains(&q_d) {
            return Err(format!("state outside the model's domain: plunger at {q_d} m, beyond its stops [{lo}, {hi}] m"));
        }
        (self.q_d, self.v_d, self.q, self.s, self.work, self.dissipated, self.power) = (q_d, v_d, q, f, work, dissipated, power);
        self.v_in = v_in;
        (self.next_h, self.trail, self.h_trail, self.sign_trail) = (next_h, [d1, d2], [h1, h2], [s1, s2]);
        self.oil = ThermalNode::restored(t, lost);
        Ok(())
    }
}
