//! The spatial spring set with friction wedges (monograph 3.2, (3.4)-(3.13)), plain Rust:
//! the wedge slides vertically and laterally at once, and its friction force is one
//! vector of magnitude `F = μ·c·Δ` (3.4) opposite to the sliding velocity (3.5)-(3.6).
//!
//! # The model
//! * The set's springs: vertical `c·Δ_s` (compression) and lateral `c₁·δ_s` (bending),
//!   (3.9)-(3.10), where (Δ_s, δ_s) is the wedge's place on its slat: the set's own
//!   deflections.
//! * In series (3.7)-(3.8): the structure and track, `c₀(1 + β_z·d/dt)` vertically and
//!   `c₁₀(1 + β_y·d/dt)` laterally, so that `Δ = Δ_s + Δ_k`, `δ = δ_s + δ_k` and the
//!   reactions are `Z = c₀(Δ_k + β_z·Δ̇_k)`, `Y = c₁₀(δ_k + β_y·δ̇_k)`.
//! * The wedge's friction `f = (Z − c·Δ_s, Y − c₁·δ_s)` stays within the circle of
//!   radius `F = μ·c·Δ_s + F₀` while the wedge holds ((3.11)-(3.12): the min/max of
//!   the stuck and the working reaction); on the circle the wedge slides along `f`. So
//!   both motions stop together when the force vector enters the dead zone, and both
//!   resume together when it leaves it.
//! * Structural limits: Δ_s ∈ [0, Δ_M] (springs solid beyond Δ_M) and |δ_s| ≤ δ_M;
//!   at a limit that direction rests on its stop and only the other one slides, with
//!   the whole friction limit against it.
//! * Δ ≤ 0: the bolster has lifted off, Z = Y = 0, the set springs back.
//! * (3.13) `Z_D = Z − Z_ST`.
//!
//! Variants by parameter, as the chapter lists them: the disc damper (a constant
//! friction force: μ = 0, F₀ > 0) and the axle-box dampers of KVZ-TsNII / KVZ-5 bogies
//! ((3.4), (3.8), (3.10), (3.12) only: `coupled = 0`, friction vertical, the lateral
//! direction elastic). For comparison, `coupled = 2` makes the two directions the
//! independent mechanisms most car-dynamics works use, each with the limit F.
//!
//! # Integration
//! Backward Euler on sub-steps no longer than `h_max`: the series elements'
//! `Z = K_z·(Δ − Δ_s) + e_z` with `K_z = c₀(1 + β_z/dt)`, and a return mapping for the
//! wedge: the stuck trial `f_t`; if |f_t| > F, the slip `Δp = λ·n` with
//! `f_t = (λ·D + F·I)·n`, `D = diag(K_z + c, K_y + c₁)`, whose length solves
//! `Σ f_i²/(λ·d_i + F)² = 1` with the friction limit taken at the sub-step's end (F grows
//! with the slip's vertical part): F eliminated in closed form, one Newton iteration in λ
//! (the fixed-point iteration on F, contracting by μ·c/(K_z + c), where the closed form
//! does not hold). A set pressed against a stop slides in the other direction alone.
//! Stuck is stuck: no regularisation, so no chatter at any host step. Energy: each
//! sub-step adds the
//! change of the stored energy plus the friction heat F·λ and the viscous work
//! β·c·Δ̇_k²·dt to W, so W = E_abs + E_stored holds as an identity.
//!
//! # Readings chosen
//! * (3.5)-(3.6) write the friction with the minus sign of a force on the wedge; as a
//!   reaction on the bolster it adds to Z under compression (c(1 + μ)) and subtracts on
//!   release (c(1 − μ)), as (3.1)'s c_load > c_unload.
//! * (3.11) uses `δ·δ̇ ≥ 0` as the loading test and (3.12) `Δ·Δ̇`: those are the
//!   explicit scheme's stand-ins for the direction of sliding; the friction circle
//!   decides it here, in both directions at once.

use nalgebra::Vector2;

/// Input jumps in no time below this are rounding, not motion [m] (as for the draft
/// gears' exact stepping).
const JUMP_RESOLUTION: f64 = 1e-12;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialParams {
    /// Set stiffness in compression c and in bending c₁ [N/m].
    pub c: f64,
    pub c_1: f64,
    /// Reduced friction coefficient μ (3.4) and a constant friction force F₀ [N].
    pub mu: f64,
    pub f_0: f64,
    /// How the friction acts in the two directions.
    pub friction: Friction,
    /// Series stiffnesses c₀ (vertical), c₁₀ (lateral) [N/m] and their time constants
    /// β_z, β_y [s] (3.7)-(3.8).
    pub c_0: f64,
    pub c_10: f64,
    pub beta_z: f64,
    pub beta_y: f64,
    /// Structural limits Δ_M, δ_M [m].
    pub delta_m: f64,
    pub lateral_m: f64,
}

impl SpatialParams {
    /// The friction limit F = μ·c·Δ_s + F₀ at the set's compression `x` (3.4), never
    /// below F₀.
    pub fn friction_limit(&self, x: f64) -> f64 {
        (self.mu * self.c * x + self.f_0).max(self.f_0)
    }

    /// Over (vertical, lateral): the series elements' stiffnesses (c₀, c₁₀), their time
    /// constants (β_z, β_y) and the set's springs (c, c₁).
    fn vectors(&self) -> (Vector2<f64>, Vector2<f64>, Vector2<f64>) {
        (Vector2::new(self.c_0, self.c_10), Vector2::new(self.beta_z, self.beta_y), Vector2::new(self.c, self.c_1))
    }
}

/// How the set's friction acts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Friction {
    /// Axle-box dampers (KVZ-TsNII, KVZ-5): vertical only, the lateral direction elastic.
    Vertical = 0,
    /// The wedge: one friction vector against the sliding velocity (3.5)-(3.6).
    Coupled = 1,
    /// Two independent mechanisms of the same magnitude F each, as most car-dynamics
    /// models have it [35; 108-114]: for comparison.
    Independent = 2,
}

/// What the wedge does over the last sub-step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    /// The bolster off the set: no reaction.
    Lifted = 0,
    /// Sliding on its slat.
    Sliding = 1,
    /// Held by friction: only the series elements deform.
    Stuck = 2,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Spatial {
    pub p: SpatialParams,
    /// The set's deflections (Δ_s, δ_s), the inputs (Δ, δ) and the series elements'
    /// rates of the last sub-step.
    set: Vector2<f64>,
    input: Vector2<f64>,
    rate_k: Vector2<f64>,
    /// Reactions (Z, Y) [N].
    force: Vector2<f64>,
    work: f64,
    friction: f64,
    viscous: f64,
    /// Energy the set gave up when the bolster lifted off [J] (absorbed).
    released: f64,
    power: f64,
    motion: Motion,
    /// While lifted off: the series elements' deformation, relaxing through their
    /// dashpots under no force (they meet the set again where Δ reaches it).
    k_free: Vector2<f64>,
    /// The lateral position at which the bolster last met the set (it lands with the
    /// set's springs straight, wherever it is laterally): δ is measured from it inside.
    offset: f64,
    /// The last slide's length λ [m] (0: none yet): the next slide's first guess, which
    /// a steady slide repeats nearly, so its solve takes a step or two.
    lambda_last: f64,
    /// Sub-steps [`Spatial::advance`] has taken (a diagnostic of the exact stepping's
    /// cost; not part of the FMU state).
    pub substeps: u64,
}

impl Spatial {
    /// A set at the inputs (Δ, δ), loaded quasi-statically from rest (the start's
    /// preload: its friction is not counted, W starts at what it leaves stored).
    pub fn new(p: SpatialParams, delta: f64, lateral: f64) -> Spatial {
        let mut s = Spatial {
            p,
            set: Vector2::zeros(),
            input: Vector2::zeros(),
            rate_k: Vector2::zeros(),
            force: Vector2::zeros(),
            work: 0.0,
            friction: 0.0,
            viscous: 0.0,
            released: 0.0,
            power: 0.0,
            motion: Motion::Lifted,
            k_free: Vector2::zeros(),
            offset: 0.0,
            lambda_last: 0.0,
            substeps: 0,
        };
        // Vertical first (the car lowered onto the set), then the lateral offset.
        s.move_to(delta, 0.0, 0.0);
        s.move_to(delta, lateral, 0.0);
        (s.friction, s.released, s.viscous) = (0.0, 0.0, 0.0);
        s.work = s.stored();
        s
    }

    pub fn force(&self) -> Vector2<f64> {
        self.force
    }
    pub fn set_deflection(&self) -> Vector2<f64> {
        self.set
    }
    pub fn motion(&self) -> Motion {
        self.motion
    }
    pub fn work(&self) -> f64 {
        self.work
    }
    pub fn dissipated(&self) -> f64 {
        self.friction + self.viscous + self.released
    }
    pub fn friction_heat(&self) -> f64 {
        self.friction
    }
    pub fn power(&self) -> f64 {
        self.power
    }

    /// Springs of the set and the series elements (while lifted off, the elements').
    pub fn stored(&self) -> f64 {
        let p = &self.p;
        let (set, k) = if self.motion == Motion::Lifted { (Vector2::zeros(), self.k_free) } else { (self.set, self.input - self.set) };
        0.5 * (p.c * set.x.powi(2) + p.c_1 * set.y.powi(2) + p.c_0 * k.x.powi(2) + p.c_10 * k.y.powi(2))
    }

    /// The contact opens (Δ ≤ 0, or the elements would pull): the massless set springs
    /// back to rest and gives up its springs' energy; the elements keep their
    /// deformation and relax from there.
    fn open(&mut self) {
        let before = self.stored();
        self.k_free = self.input - self.set;
        self.set = Vector2::zeros();
        self.force = Vector2::zeros();
        self.motion = Motion::Lifted;
        self.released += before - self.stored();
    }

    /// Lifted off, towards inputs `to` over `dt`: the elements relax under no force,
    /// `c·(k + β·k̇) = 0` (backward Euler), until the bolster meets the set again
    /// (Δ reaching the vertical element's deformation). False while still lifted.
    fn drift(&mut self, delta: f64, lateral: f64, dt: f64) -> bool {
        let p = self.p;
        let before = self.stored();
        if dt > 0.0 {
            let relax = |k: f64, beta: f64| if beta > 0.0 { k * beta / (beta + dt) } else { 0.0 };
            let k1 = Vector2::new(relax(self.k_free.x, p.beta_z), relax(self.k_free.y, p.beta_y));
            self.rate_k = (k1 - self.k_free) / dt;
            self.k_free = k1;
        }
        let lost = before - self.stored();
        self.viscous += lost;
        if dt > 0.0 {
            self.power = lost / dt;
        }
        self.input = Vector2::new(delta, lateral - self.offset);
        self.force = Vector2::zeros();
        if delta - self.k_free.x <= 0.0 {
            return false;
        }
        // The bolster meets the set within this step: from the touching point (the set
        // at rest, the elements as they have relaxed) the contact step takes over.
        self.set = Vector2::zeros();
        self.offset = lateral - self.k_free.y;
        self.input = self.k_free;
        self.k_free = Vector2::zeros();
        self.motion = Motion::Stuck;
        true
    }

    /// Moves to inputs (Δ, δ) along a straight line over `dt` seconds, event by event:
    /// while the set holds its place (the wedge stuck, or pressed against its structural
    /// stops with the other direction stuck or at a stop too, [`Spatial::holds`]) the
    /// response is linear in the inputs (the elements follow: `Z = c₀·(k + β·k̇)` with k̇
    /// the input's rate), so such a stretch is one exact step to the moment the friction
    /// demand, linear in time, leaves that region (the circle, the limits or the lines
    /// where the push on a stop turns), the reaction reaches 0 or Δ reaches 0; a sliding
    /// or lifted stretch takes backward-Euler sub-steps no longer than `h_max` from
    /// there. A step without events where the set holds costs one evaluation, whatever
    /// its length.
    pub fn advance(&mut self, delta: f64, lateral: f64, dt: f64, h_max: f64) {
        if dt <= 0.0 {
            return self.move_to(delta, lateral, dt);
        }
        let from = Vector2::new(self.input.x, self.input.y + self.offset);
        let to = Vector2::new(delta, lateral);
        let rate = (to - from) / dt;
        let at = |s: f64| if s >= dt { to } else { from + rate * s };
        // Whether the last stretch ended where the wedge leaves the dead zone.
        let (mut s, mut exited) = (0.0, false);
        while s < dt {
            let rest = dt - s;
            let stuck = if exited { None } else { self.held_for(rate, rest) };
            let (span, exit) = match stuck {
                Some(t) if t > 0.0 => (t, t < rest),
                // Sliding, lifted, or leaving right now: a grid sub-step.
                _ => (rest.min(h_max), false),
            };
            let next = if span >= rest { dt } else { s + span };
            self.move_to(at(next).x, at(next).y, next - s);
            self.substeps += 1;
            exited = exit;
            s = next;
        }
    }

    /// In contact with the set holding its place ([`Spatial::holds`]): how long it stays
    /// so along inputs moving at `rate`, up to `rest` (`rest` itself: no event before
    /// it); None if it slides or is lifted, or (axle-box variant) a direction is elastic.
    fn held_for(&self, rate: Vector2<f64>, rest: f64) -> Option<f64> {
        let p = &self.p;
        if self.motion != Motion::Stuck || p.friction == Friction::Vertical {
            return None;
        }
        let (stiff, beta, springs) = p.vectors();
        // The friction demand f(τ) = a + b·τ with the set held.
        let k0 = self.input - self.set;
        let a = stiff.component_mul(&(k0 + beta.component_mul(&rate))) - springs.component_mul(&self.set);
        let b = stiff.component_mul(&rate);
        let g = p.friction_limit(self.set.x);
        // Where the demand crosses a border of the region where the set holds (the friction
        // circle or the two limits, and with a stop the lines f_i = 0): the region is the
        // same between two crossings, so the first span whose middle leaves it ends the
        // stretch.
        let mut borders = [f64::INFINITY; 10];
        let (bb, ab, aa) = (b.norm_squared(), a.dot(&b), a.norm_squared() - g * g);
        if bb > 0.0 && ab * ab - bb * aa >= 0.0 {
            let root = (ab * ab - bb * aa).sqrt();
            borders[0] = (-ab - root) / bb;
            borders[1] = (-ab + root) / bb;
        }
        for i in 0..2 {
            if b[i] != 0.0 {
                borders[2 + 3 * i] = -a[i] / b[i];
                borders[3 + 3 * i] = (g - a[i]) / b[i];
                borders[4 + 3 * i] = (-g - a[i]) / b[i];
            }
        }
        borders.sort_unstable_by(f64::total_cmp);
        let mut end = rest;
        let mut from = 0.0;
        for t in borders.into_iter().filter(|&t| t > 0.0 && t < rest).chain([rest]) {
            if !self.holds(a + b * (0.5 * (from + t)), g) {
                end = from;
                break;
            }
            from = t;
        }
        let mut first = |t: f64| {
            if t >= 0.0 && t < end {
                end = t;
            }
        };
        // The reaction reaching 0 (the contact opens; at once where the new rate leaves
        // it at or below 0) and Δ reaching 0 (lift-off).
        let z0 = stiff.x * (k0.x + beta.x * rate.x);
        if z0 <= 0.0 {
            first(0.0);
        }
        if rate.x < 0.0 {
            first(-z0 / (stiff.x * rate.x));
            first(-self.input.x / rate.x);
        }
        Some(end)
    }

    /// Whether the set keeps its place under the friction demand `f` with the limit `g`:
    /// inside the friction circle (two independent mechanisms: each within g), or pushed
    /// against a structural stop where it rests, the other direction within the limit or
    /// at a stop of its own (what [`Spatial::move_to`]'s return mapping and stops leave
    /// unmoved).
    fn holds(&self, f: Vector2<f64>, g: f64) -> bool {
        let p = &self.p;
        let pinned = |i: usize| self.pressed(f, i);
        let within = |i: usize| f[i].abs() <= g;
        match p.friction {
            Friction::Coupled => f.norm() <= g || (pinned(0) && (within(1) || pinned(1))) || (pinned(1) && within(0)),
            Friction::Independent => (within(0) || pinned(0)) && (within(1) || pinned(1)),
            // The lateral direction elastic: it never holds by friction.
            Friction::Vertical => false,
        }
    }

    /// Whether the demand `f` presses the set against a structural stop in direction `i`:
    /// the springs solid at Δ_M, the lateral limits ±δ_M. (At Δ_s = 0 a demand below 0 is
    /// a reaction below 0: the contact opens, nothing holds.)
    fn pressed(&self, f: Vector2<f64>, i: usize) -> bool {
        let p = &self.p;
        if i == 0 {
            self.set.x >= p.delta_m && f.x > 0.0
        } else {
            (self.set.y >= p.lateral_m && f.y > 0.0) || (self.set.y <= -p.lateral_m && f.y < 0.0)
        }
    }

    /// Moves to inputs (Δ, δ) over `dt` seconds. In no time (dt = 0: a host's jump,
    /// or the layer's look at the inputs it was given) the dashpots keep their forces.
    pub fn move_to(&mut self, delta: f64, lateral: f64, dt: f64) {
        // In no time, a change below a picometre is a host's rounding (its q computed
        // anew, not as the last q + v·h), not a displacement: the state goes on.
        if dt == 0.0 && (Vector2::new(delta, lateral - self.offset) - self.input).amax() <= JUMP_RESOLUTION {
            return;
        }
        if self.motion != Motion::Lifted && delta <= 0.0 {
            self.open();
        }
        if self.motion == Motion::Lifted && !self.drift(delta, lateral, dt) {
            return;
        }
        let to = Vector2::new(delta, lateral - self.offset);
        let stored_before = self.stored();
        let p = self.p;
        let (stiff, beta, springs) = p.vectors();
        // The series elements (undeformed after a lift-off), backward Euler:
        // force = K·(input − set) + e; in no time K = c and the dashpots' forces held.
        let k_old = self.input - self.set;
        let held = stiff.component_mul(&beta).component_mul(&self.rate_k);
        let (kk, e) = if dt > 0.0 {
            (stiff.component_mul(&(Vector2::repeat(1.0) + beta / dt)), -stiff.component_mul(&beta).component_mul(&k_old) / dt)
        } else {
            (stiff, held)
        };
        let d = kk + springs;
        let demand = |set: &Vector2<f64>| kk.component_mul(&(to - set)) + e - springs.component_mul(set);
        let start = self.set;
        let f_t = demand(&start);
        // The friction limit at the sub-step's end, F = F₀ + μ·c·Δ_s(end) (implicit):
        // the vertical slip ΔΔ_s adds μ·c·ΔΔ_s to it.
        let g0 = p.friction_limit(start.x);
        let mu_c = p.mu * p.c;
        let bounds = [(0.0, p.delta_m), (-p.lateral_m, p.lateral_m)];
        let lateral_limit = |x: f64| if p.friction == Friction::Vertical { 0.0 } else { p.friction_limit(x) };
        // A set resting at its stop in direction i (`rest`): direction j = 1 − i slides
        // alone against the friction limit (taken at the stopped Δ_s), up to its own stops.
        let slide_alone = |mut rest: Vector2<f64>, j: usize| {
            let f = demand(&rest)[j];
            let lim = if j == 1 { lateral_limit(rest.x) } else { g0 };
            if f.abs() > lim {
                // Vertically the limit grows with the slip, as above.
                let grow = if j == 0 { mu_c * f.signum() } else { 0.0 };
                rest[j] += (f - lim * f.signum()) / (d[j] + grow);
            }
            rest[j] = rest[j].clamp(bounds[j].0, bounds[j].1);
            rest
        };
        let mut set = start;
        match p.friction {
            Friction::Coupled => {
                let pressed = |i: usize| self.pressed(f_t, i);
                if self.holds(f_t, g0) {
                    // The set keeps its place.
                } else if pressed(0) || pressed(1) {
                    // The demand presses the set against a stop: the other direction
                    // slides alone, with all the friction against it.
                    set = slide_alone(start, if pressed(0) { 1 } else { 0 });
                } else {
                    let guess = (self.lambda_last > 0.0).then_some(self.lambda_last);
                    let (slip_now, lambda) = slip_on_limit(f_t, d, &p, start.x, guess);
                    self.lambda_last = lambda;
                    set = start + slip_now;
                }
            }
            Friction::Vertical | Friction::Independent => {
                // Vertical: f − d·x = ±(g₀ + μ·c·x), linear in the slip x (d > μ·c as μ < 1).
                if f_t.x > g0 {
                    set.x += (f_t.x - g0) / (d.x + mu_c);
                } else if f_t.x < -g0 {
                    set.x += (f_t.x + g0) / (d.x - mu_c);
                }
                let g = if p.friction == Friction::Vertical { 0.0 } else { p.friction_limit(set.x) };
                if f_t.y.abs() > g {
                    set.y += (f_t.y - g * f_t.y.signum()) / d.y;
                }
            }
        }
        // The structural limits: a direction at its stop rests there, the other one
        // slides alone.
        for i in 0..2 {
            let (lo, hi) = bounds[i];
            if set[i] < lo || set[i] > hi {
                let mut rest = start;
                rest[i] = set[i].clamp(lo, hi);
                set = slide_alone(rest, 1 - i);
            }
        }
        let force = kk.component_mul(&(to - set)) + e;
        if force.x < 0.0 {
            // The set cannot pull: the elements would (a bolster leaving faster than they
            // relax), so the contact opens and they relax from here.
            self.open();
            self.input = to;
            return;
        }
        // The friction heat: the limit at the end times the slide, along the directions
        // that slide against friction (a stop's reaction does no work; a frictionless
        // lateral direction has none).
        let moved = set - start;
        let limit = p.friction_limit(set.x);
        let heat = match p.friction {
            Friction::Coupled => limit * moved.norm(),
            Friction::Independent => limit * (moved.x.abs() + moved.y.abs()),
            Friction::Vertical => limit * moved.x.abs(),
        };
        let k_new = to - set;
        let viscous = if dt > 0.0 {
            self.rate_k = (k_new - k_old) / dt;
            let v = stiff.component_mul(&beta).dot(&self.rate_k.component_mul(&self.rate_k)) * dt;
            self.power = (heat + v) / dt;
            v
        } else {
            // The held dashpot forces over the jump of the elements.
            held.dot(&(k_new - k_old))
        };
        if dt > 0.0 || moved != Vector2::zeros() {
            self.motion = if moved != Vector2::zeros() { Motion::Sliding } else { Motion::Stuck };
        }
        self.set = set;
        self.input = to;
        self.force = force;
        self.friction += heat;
        self.viscous += viscous;
        // W is the stored energy's change plus what was absorbed (backward Euler's own
        // loss, ½·K·Δk² per element and sub-step, is left in W's difference from ∫Z dΔ).
        self.work += self.stored() - stored_before + heat + viscous;
    }

    pub fn save(&self) -> Vec<f64> {
        let mut v = vec![];
        v.extend(self.set.iter());
        v.extend(self.input.iter());
        v.extend(self.rate_k.iter());
        v.extend(self.force.iter());
        v.extend([self.work, self.friction, self.viscous, self.released, self.power, self.motion as u8 as f64]);
        v.extend(self.k_free.iter());
        v.extend([self.offset, self.lambda_last]);
        v
    }

    pub fn load(&mut self, s: &[f64]) -> Result<(), String> {
        if s.len() != 18 {
            return Err(format!("expected 18 state values, got {}", s.len()));
        }
        if s.iter().any(|x| !x.is_finite()) {
            return Err("state holds a non-finite value".into());
        }
        let motion = match s[13] {
            0.0 => Motion::Lifted,
            1.0 => Motion::Sliding,
            2.0 => Motion::Stuck,
            _ => return Err("state outside the model's domain (motion)".into()),
        };
        if !(0.0..=self.p.delta_m).contains(&s[0]) || s[1].abs() > self.p.lateral_m || s[9] < 0.0 || s[10] < 0.0 || s[11] < 0.0 {
            return Err("state outside the model's domain".into());
        }
        // A lifted set is at rest with the bolster off it (Δ − k ≤ 0); one in contact
        // is at Δ > 0 with the elements following from the inputs.
        let lifted = motion == Motion::Lifted;
        if (lifted && (s[0] != 0.0 || s[1] != 0.0 || s[2] - s[14] > 0.0)) || (!lifted && (s[2] <= 0.0 || s[14] != 0.0 || s[15] != 0.0)) {
            return Err("state outside the model's domain (contact)".into());
        }
        if s[17] < 0.0 {
            return Err("state outside the model's domain (slide length)".into());
        }
        self.set = Vector2::new(s[0], s[1]);
        self.input = Vector2::new(s[2], s[3]);
        self.rate_k = Vector2::new(s[4], s[5]);
        self.force = Vector2::new(s[6], s[7]);
        (self.work, self.friction, self.viscous, self.released, self.power) = (s[8], s[9], s[10], s[11], s[12]);
        self.motion = motion;
        self.k_free = Vector2::new(s[14], s[15]);
        self.offset = s[16];
        self.lambda_last = s[17];
        Ok(())
    }
}

/// [`slip_on_limit`] with the limit eliminated: for a slide length λ the limit at the
/// end, g = G₀ + μ·c·λ·f_z/(λ·d_z + g) (G₀ = F₀ + μ·c·Δ_s at the start), is the positive
/// root of g² + (λ·d_z − G₀)·g − λ·(G₀·d_z + μ·c·f_z) = 0, so φ(λ) = Σ f_i²/(λ·d_i +
/// g(λ))² − 1 is one function of λ, decreasing wherever d_i + g′ > 0 (always while the
/// slip loads the set, g′ ≥ 0) from φ(0) > 0 to φ(|f|/d_min) ≤ 0: Newton in that
/// bracket, bisecting where a step would leave it, a few steps from the last slide's λ.
/// None where the limit would fall to F₀ (Δ_s reaching 0), falls faster than the set's
/// stiffness, or has no start (G₀ ≤ 0): the iteration of [`slip_on_limit`] takes those.
fn slip_with_limit_in_closed_form(
    f_t: Vector2<f64>,
    d: Vector2<f64>,
    p: &SpatialParams,
    start_z: f64,
    guess: Option<f64>,
) -> Option<(Vector2<f64>, f64)> {
    let (g0, mu_c) = (p.friction_limit(start_z), p.mu * p.c);
    if g0 <= 0.0 || (g0 <= p.f_0 && f_t.x < 0.0) {
        return None;
    }
    // g(λ) and g′(λ).
    let limit = |lambda: f64| {
        let (b, c) = (lambda * d.x - g0, lambda * (g0 * d.x + mu_c * f_t.x));
        let disc = b * b + 4.0 * c;
        if disc < 0.0 {
            return None;
        }
        let root = disc.sqrt();
        let g = if b > 0.0 { 2.0 * c / (b + root) } else { 0.5 * (root - b) };
        let slope = (g0 * d.x + mu_c * f_t.x - g * d.x) / (2.0 * g + b);
        (g > p.f_0 || (g >= p.f_0 && f_t.x >= 0.0)).then_some((g, slope))
    };
    let (mut lo, mut hi) = (0.0, f_t.norm() / d.min());
    let mut lambda = guess.unwrap_or(0.5 * hi).clamp(lo, hi);
    for _ in 0..100 {
        let (g, g_x) = limit(lambda)?;
        let den = d * lambda + Vector2::repeat(g);
        let r = f_t.component_div(&den);
        let phi = r.norm_squared() - 1.0;
        if phi == 0.0 {
            break;
        }
        if phi > 0.0 {
            lo = lambda;
        } else {
            hi = lambda;
        }
        if d.min() + g_x <= 0.0 {
            // A limit falling faster than the set's stiffness (an unloading slip near
            // Δ_s = 0): φ need not fall, the iteration takes it.
            return None;
        }
        let dphi = -2.0 * r.component_mul(&r).component_mul(&(d + Vector2::repeat(g_x))).component_div(&den).sum();
        let newton = lambda - phi / dphi;
        let next = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        let done = (next - lambda).abs() <= 1e-13 * next || hi - lo <= 1e-13 * hi;
        lambda = next;
        if done {
            break;
        }
    }
    let (g, _) = limit(lambda)?;
    let slip = f_t.component_div(&(d * lambda + Vector2::repeat(g))) * lambda;
    Some((slip, lambda))
}

/// The wedge's slip from the stuck trial `f_t` on the friction limit taken at the
/// sub-step's end, F = F₀ + μ·c·(Δ_s + slip_z) (implicit: the vertical slip raises the
/// limit). The slip is Δp = λ·n with f_t = (λ·D + F·I)·n, |n| = 1, so the slide length
/// λ solves φ(λ) = Σ f_i²/(λ·d_i + F)² − 1 = 0: convex and decreasing, ≥ 0 at
/// (|f| − F)/d_max and ≤ 0 at |f|/d_min, where Newton (kept in that bracket) converges
/// from either side. The limit is updated from each iterate (its dependence contracts by
/// μ·c/(K_z + c) < μ, so both settle together), from `guess` (the last slide's λ) if
/// given. Returns the slip and λ.
fn slip_on_limit(f_t: Vector2<f64>, d: Vector2<f64>, p: &SpatialParams, start_z: f64, guess: Option<f64>) -> (Vector2<f64>, f64) {
    if let Some(found) = slip_with_limit_in_closed_form(f_t, d, p, start_z, guess) {
        return found;
    }
    let norm = f_t.norm();
    let mut g = p.friction_limit(start_z);
    let mut lambda = guess.unwrap_or((norm - g).max(0.0) / d.max());
    if g <= 0.0 {
        // No friction at the start (Δ_s = 0, F₀ = 0): the frictionless slip first, then
        // the limit it leads to.
        let free = f_t.component_div(&d);
        let l = free.norm();
        g = p.friction_limit(start_z + free.x);
        if g <= 0.0 {
            return (free, l);
        }
        lambda = l;
    }
    // The limit's part converges linearly, by μ·c/(K_z + c) per pass (10⁻³ at the
    // defaults; up to 0.9 at the parameters' bounds, which takes a few hundred).
    for _ in 0..1000 {
        let (lo, hi) = ((norm - g).max(0.0) / d.max(), norm / d.min());
        lambda = lambda.clamp(lo, hi);
        let den = d * lambda + Vector2::repeat(g);
        let r = f_t.component_div(&den);
        let phi = r.norm_squared() - 1.0;
        let dphi = -2.0 * r.component_mul(&r).component_mul(&d).component_div(&den).sum();
        let next = (lambda - phi / dphi).clamp(lo, hi);
        if !next.is_finite() {
            break;
        }
        let g_next = p.friction_limit(start_z + next * f_t.x / (d.x * next + g));
        let done = (next - lambda).abs() <= 1e-10 * next && (g_next - g).abs() <= 1e-14 * g;
        (lambda, g) = (next, g_next);
        if done {
            break;
        }
    }
    (f_t.component_div(&(d * lambda + Vector2::repeat(g))) * lambda, lambda)
}
