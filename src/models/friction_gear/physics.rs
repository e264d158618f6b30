//! Friction draft gear coupling (monograph chapter 2 and Introduction), plain Rust.
//!
//! # The model
//! The coupling between two cars is `a` identical gears ((I.2)'s `a_i`), the coupler
//! slack δ and the structure element **k** (stiffness `k_k`, viscous `β_k`, (I.5)), in
//! series. One gear is an elasto-friction element whose force `F` and compression
//! `x ∈ [0, Δ]` follow (2.1)-(2.2):
//! * loading branch `S_l(x) = S_0l + k·x` (2.7), reached while the gear slides inwards;
//! * unloading branch `S_u(x) = (1 − η)·S_l(x)` (2.6)-(2.7), while it slides outwards;
//! * the stuck (transition) branch between them, slope `k_b` (the `S_bc` line of (2.2)):
//!   the wedges hold and only the gear's elasticity deforms. Its force stays within
//!   `[S_u(x), S_l(x)]`, the dead zone of (2.1);
//! * closure at `x = Δ`: the gear goes solid and the force rises with element **k**
//!   only (first line of (2.2) with the separate element **k**).
//!
//! The hysteresis is a state, not a velocity-sign switch: the state is the slip
//! position `y` of the wedges and the compression `x`; the gear's force is
//! `F = k_b·(x − y)`, and `y` moves only when `F` would leave the dead zone. This is
//! rate-independent and exact for any motion that is monotone within a sub-step, so
//! there is no spurious "transition stiffness" chatter and no dependence on the step.
//!
//! # Series solution (2.11), exact
//! Within a sub-step the gear, element **k** and the slack carry one force:
//! `F = K·(w − a·x') − c` with `w` the coupling deformation beyond the slack, and
//! `K = k_k + β_k/dt`, `c = β_k·q_k/dt` from the backward-Euler form of (I.5). The gear's
//! admissible path from its current state is piecewise linear and increasing in `x'`
//! (stuck line, then loading or unloading branch, then the vertical closure or rest
//! segments), the series line is decreasing, so their single intersection is found
//! exactly segment by segment: this solves (2.11) exactly, without the step bound
//! (2.15) that the incremental form (2.12)-(2.14) needs.
//!
//! # Energy
//! For the bookkeeping the gear is read as a Prandtl element: the wedge elasticity
//! `k_b` (force `F`, energy `F²/2k_b`) in series with a spring `P(y)` parallel to a
//! friction slider `R(y)`, where `P ± R` are the loading/unloading thresholds in `y`:
//! `F_l(y) = (S_0l + k·y)/(1 − k/k_b)`, `F_u(y) = (1 − η)(S_0l + k·y)/(1 − (1 − η)k/k_b)`.
//! This reproduces the branches exactly in `x = y + F/k_b`, stores `∫P dy + F²/2k_b`
//! and dissipates `R·|dy|` ≥ 0, so work = dissipated + stored holds as an identity.
//!
//! # Readings chosen where the monograph is ambiguous
//! * Slack: (I.2) puts the gap on the extension side only; the project's convention
//!   `S(−q) = −S(q)` needs a symmetric one, so δ is the *total* free play and the
//!   coupling is free for `|q| ≤ δ/2`.
//! * At `x = 0` with `y = 0` the gear rests on its stop; below the initial force it
//!   deforms only elastically (slope `k_b`), so the loading branch is met at
//!   `x = S_0l/(k_b − k)` (0.05 mm for the defaults), not exactly at 0.
//! * `β_k` acts in element **k** in every state ((I.5)), not only at closure as written
//!   in (2.2); inside the free play no force is transmitted at all.

use super::gear::{End, GearLaw, Piece};
use crate::thermal::{ThermalNode, ThermalParams};

/// Branch of the characteristic, as reported in the `branch` output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Branch {
    /// Inside the slack or unloaded at rest: no force.
    Gap = 0,
    /// Sliding inwards on S_l.
    Loading = 1,
    /// Sliding outwards on S_u.
    Unloading = 2,
    /// Wedges stuck: the dead zone between the branches (slope k_b).
    Stuck = 3,
    /// Full closure: stroke used up, force through element k.
    Closed = 4,
}

impl Branch {
    pub fn from_code(c: f64) -> Option<Branch> {
        [Branch::Gap, Branch::Loading, Branch::Unloading, Branch::Stuck, Branch::Closed]
            .into_iter()
            .find(|b| *b as i32 as f64 == c)
    }
}


/// The coupling: gears, slack, structure element, thermal node.
#[derive(Clone, Debug, PartialEq)]
pub struct CouplingParams {
    pub gear: GearLaw,
    /// Structure stiffness k_k [N/m].
    pub k_k: f64,
    /// Structure viscous coefficient β_k [N·s/m], (I.5).
    pub beta_k: f64,
    /// Total coupler slack δ [m].
    pub gap: f64,
    /// Number of identical gears in series a (1: car against a rigid stop; 2: two cars).
    pub n_gears: f64,
    /// Lumped housing of one gear.
    pub thermal: ThermalParams,
}

impl CouplingParams {
    /// (2.8) stiffness of the integrated element (gears + element k) under loading,
    /// for a gear of loading stiffness `k`.
    pub fn k_l_integrated(&self, k: f64) -> f64 {
        1.0 / (self.n_gears / k + 1.0 / self.k_k)
    }
}

/// The series solution in the frame of the force direction σ.
struct Solution {
    x: f64,
    y: f64,
    f: f64,
    branch: Branch,
}

/// State of the coupling.
#[derive(Clone, Debug, PartialEq)]
pub struct Coupling {
    pub p: CouplingParams,
    /// Direction of the force: +1 tension side, −1 compression side.
    sigma: f64,
    /// Wedge slip position of each gear [m].
    y: f64,
    /// Compression of each gear [m].
    x: f64,
    /// Deformation of element k [m] (signed like q).
    q_k: f64,
    /// Its rate over the last sub-step [m/s].
    rate_k: f64,
    /// Coupling force S [N] (positive in tension).
    s: f64,
    /// Last input q [m].
    q: f64,
    branch: Branch,
    /// Work done on the coupling ∫S dq [J].
    work: f64,
    /// Friction work of all gears (including grasp releases) [J].
    friction: f64,
    /// Viscous dissipation in element k [J].
    viscous: f64,
    /// Dissipated power over the last sub-step of positive length [W].
    power: f64,
    /// Grasp releases (2.9) since the start.
    jumps: u64,
    /// Housing of one gear.
    pub housing: ThermalNode,
}

/// Series line F(x') = K·(w − a·x') − c and its intersection with a gear path.
struct Series {
    kk: f64,
    w: f64,
    c: f64,
    a: f64,
}

impl Series {
    fn force(&self, x: f64) -> f64 {
        self.kk * (self.w - self.a * x) - self.c
    }

    /// Where the series line meets the piece from `a` to `b`, if it does: the gear's
    /// path is increasing (up) or decreasing (down), the series line decreasing in x.
    fn meet(&self, a: (f64, f64), b: (f64, f64), up: bool) -> Option<(f64, f64)> {
        let ((xa, fa), (xb, fb)) = (a, b);
        let beyond = if up { self.force(xb) > fb } else { self.force(xb) < fb };
        if beyond {
            return None;
        }
        if xb == xa {
            return Some((xa, fb));
        }
        let m = (fb - fa) / (xb - xa);
        let x = (self.kk * self.w - self.c - fa + m * xa) / (m + self.a * self.kk);
        let x = if up { x.clamp(xa, xb) } else { x.clamp(xb, xa) };
        Some((x, fa + m * (x - xa)))
    }
}

impl Coupling {
    pub fn new(p: CouplingParams, q0: f64, t_start: f64) -> Self {
        let mut c = Coupling {
            p,
            sigma: 1.0,
            y: 0.0,
            x: 0.0,
            q_k: 0.0,
            rate_k: 0.0,
            s: 0.0,
            q: 0.0,
            branch: Branch::Gap,
            work: 0.0,
            friction: 0.0,
            viscous: 0.0,
            power: 0.0,
            jumps: 0,
            housing: ThermalNode::new(t_start),
        };
        // Start from the unloaded gear at q0: the initial displacement is applied as a
        // quasi-static preload, and its work is not counted as if done by the host.
        c.move_to(q0, 0.0);
        c.work = 0.0;
        c.friction = 0.0;
        c.viscous = 0.0;
        c.jumps = 0;
        c.housing = ThermalNode::new(t_start);
        c
    }

    pub fn force(&self) -> f64 {
        self.s
    }
    pub fn gear_compression(&self) -> f64 {
        self.x
    }
    pub fn structure_deformation(&self) -> f64 {
        self.q_k
    }
    pub fn branch(&self) -> Branch {
        self.branch
    }
    pub fn work(&self) -> f64 {
        self.work
    }
    /// Energy dissipated by friction in the gears and by β_k in element k [J].
    pub fn dissipated(&self) -> f64 {
        self.friction + self.viscous
    }
    pub fn friction_work(&self) -> f64 {
        self.friction
    }
    pub fn power(&self) -> f64 {
        self.power
    }
    /// Number of grasp releases (jumps of (2.9)) so far.
    pub fn jumps(&self) -> u64 {
        self.jumps
    }

    /// Elastic energy still stored in the gears and element k [J].
    pub fn stored(&self) -> f64 {
        let fg = self.p.gear.k_b * (self.x - self.y);
        self.p.n_gears * self.p.gear.stored_energy(self.y, fg) + 0.5 * self.p.k_k * self.q_k * self.q_k
    }

    /// Exact series solution (2.11) in the σ frame from the current (x, y); `None` when
    /// the force would change sign. Grasp releases move (x, y) on the way.
    fn solve(&mut self, line: &Series) -> Option<Solution> {
        let g = &self.p.gear;
        let kb = g.k_b;
        loop {
            let up = line.force(self.x) >= kb * (self.x - self.y);
            let mut found = None;
            let mut last_piece = Piece::Stuck(self.y);
            let visit = |a, b, piece| {
                last_piece = piece;
                found = line.meet(a, b, up).map(|(x, f)| (x, f, piece));
                found.is_some()
            };
            let end = if up { g.walk_up(self.x, self.y, visit) } else { g.walk_down(self.x, self.y, visit) };
            if let Some((x, f, piece)) = found {
                let (y, branch) = match piece {
                    Piece::Stuck(y) => (y, Branch::Stuck),
                    Piece::Loading => ((x - f / kb).max(0.0), Branch::Loading),
                    Piece::Unloading => ((x - f / kb).max(0.0), Branch::Unloading),
                };
                return Some(Solution { x, y, f, branch });
            }
            match end.unwrap_or(End::Rest) {
                End::Closure => {
                    let d = g.stroke();
                    let y = match last_piece {
                        Piece::Stuck(y) => y,
                        _ => d - g.loading.eval(d) / kb,
                    };
                    return Some(Solution { x: d, y, f: line.force(d), branch: Branch::Closed });
                }
                End::Jump { x, f } => {
                    // The wedges let go and slide to the next junction (2.9); the
                    // energy this releases is counted by the caller's balance.
                    self.x = x;
                    self.y = x - f / kb;
                    self.jumps += 1;
                }
                End::Rest => return None,
            }
        }
    }

    /// Moves the coupling to input `q` over `dt` seconds (0: instantaneously).
    pub fn move_to(&mut self, q: f64, dt: f64) {
        if dt == 0.0 && q == self.q {
            return; // nothing moves in no time
        }
        let half_gap = 0.5 * self.p.gap;
        let s_old = self.s;
        let q_old = self.q;
        let before = (self.x, self.y, self.q_k);
        let jumps_old = self.jumps;
        let q_k_old = self.q_k;
        let rate_old = self.rate_k;
        let mut friction = 0.0;
        let mut balance = self.jumps != jumps_old;
        if q.abs() <= half_gap {
            // Free play: nothing is in contact, the massless gears spring back to rest.
            balance |= self.s != 0.0;
            self.x = 0.0;
            self.y = 0.0;
            self.q_k = 0.0;
            self.rate_k = 0.0;
            self.s = 0.0;
            self.branch = Branch::Gap;
        } else {
            let u = q - half_gap * q.signum();
            // (I.5) by backward Euler: F = k_k·q_k' + β_k·(q_k' − q_k)/dt. In no time
            // (dt = 0) the structure keeps its rate, and its viscous force with it.
            let (kk, c) = if dt > 0.0 {
                (self.p.k_k + self.p.beta_k / dt, self.p.beta_k / dt * q_k_old)
            } else {
                (self.p.k_k, -self.p.beta_k * rate_old)
            };
            let a = self.p.n_gears;
            let line = |sigma: f64| Series { kk, w: sigma * u, c: sigma * c, a };
            let mut sol = self.solve(&line(self.sigma));
            if sol.is_none() {
                // The force passes through zero: the old side unloads to rest, the other
                // side loads from rest.
                friction += self.p.gear.friction_work(self.y, 0.0);
                self.sigma = -self.sigma;
                self.y = 0.0;
                self.x = 0.0;
                sol = self.solve(&line(self.sigma));
            }
            let Solution { x, y, f, branch } = sol.unwrap_or(Solution { x: 0.0, y: 0.0, f: 0.0, branch: Branch::Gap });
            friction += self.p.gear.friction_work(self.y, y);
            self.x = x;
            self.y = y;
            self.q_k = self.sigma * (self.sigma * u - a * x);
            self.rate_k = if dt > 0.0 { (self.q_k - q_k_old) / dt } else { rate_old };
            self.s = self.sigma * f;
            self.branch = if f == 0.0 && x == 0.0 { Branch::Gap } else { branch };
        }
        balance |= self.jumps != jumps_old;
        // Viscous work of element k by the trapezoid rule, like the work W itself, so
        // that W = E_abs + E_stored holds to rounding along any piece of a path.
        let viscous = self.p.beta_k * 0.5 * (rate_old + self.rate_k) * (self.q_k - q_k_old);
        let work = 0.5 * (s_old + self.s) * (q - q_old);
        let mut friction_all = self.p.n_gears * friction;
        if balance {
            // A grasp release or a contact that opens under load: the dissipation follows
            // from the energy balance of the sub-step (no slip formula holds through a snap).
            let now = (self.x, self.y, self.q_k);
            (self.x, self.y, self.q_k) = before;
            let stored_old = self.stored();
            (self.x, self.y, self.q_k) = now;
            friction_all = (work - (self.stored() - stored_old) - viscous).max(0.0);
            friction = friction_all / self.p.n_gears;
        }
        self.work += work;
        self.friction += friction_all;
        self.viscous += viscous;
        self.q = q;
        if dt > 0.0 {
            self.power = (friction_all + viscous) / dt;
        }
        // All friction heat of a gear goes into its housing; the viscous part of
        // element k is dissipated in the car structure, not in the gear.
        self.housing.step(&self.p.thermal, friction, dt);
    }

    /// The dynamic state as plain numbers (for FMU states).
    pub fn save(&self) -> Vec<f64> {
        vec![
            self.sigma,
            self.y,
            self.x,
            self.q_k,
            self.rate_k,
            self.s,
            self.q,
            self.branch as i32 as f64,
            self.work,
            self.friction,
            self.viscous,
            self.power,
            self.housing.temperature,
            self.housing.heat_lost,
            self.jumps as f64,
        ]
    }

    /// Restores [`Coupling::save`]'s numbers; rejects impossible states.
    pub fn load(&mut self, s: &[f64]) -> Result<(), String> {
        let &[sigma, y, x, q_k, rate_k, force, q, branch, work, friction, viscous, power, t, lost, jumps] = s else {
            return Err(format!("expected 15 state values, got {}", s.len()));
        };
        if s.iter().any(|v| !v.is_finite()) {
            return Err("state holds a non-finite value".into());
        }
        let branch = Branch::from_code(branch).ok_or("state holds an unknown branch code")?;
        if sigma.abs() != 1.0 || !(0.0..=self.p.gear.stroke()).contains(&x) || jumps < 0.0 || y < 0.0 || y > x + 1e-12 || t <= 0.0 {
            return Err("state outside the model's domain".into());
        }
        self.sigma = sigma;
        self.y = y;
        self.x = x;
        self.q_k = q_k;
        self.rate_k = rate_k;
        self.s = force;
        self.q = q;
        self.branch = branch;
        self.work = work;
        self.friction = friction;
        self.viscous = viscous;
        self.power = power;
        self.housing = ThermalNode::restored(t, lost);
        self.jumps = jumps as u64;
        Ok(())
    }
}
