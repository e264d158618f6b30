//! Exact stepping between events: one communication step is followed from event to
//! event along the coupling's path, with element k's viscous term solved in closed
//! form, so that the cost grows with the number of events, not with the step's length.
//!
//! Within a step the input moves on a straight line, so the contact deformation of the
//! σ side, `w(s) = σ·q(s) − δ/2`, is linear in time. Between events the coupling sits
//! on one straight piece of its path X(F) (a stuck line, a sliding branch, a flat of a
//! grasp release) with slope `m = dF/dX`, and element k's deformation `k = w − X`
//! obeys (I.5), `β_k·k̇ = F − k_k·k` with `F = F₀ + m·(X − X₀)`: a linear first-order
//! equation with a right-hand side linear in time, solved exactly as
//! `k(s) = A + B·s + D·e^(−λs)`, `λ = (k_k + m)/β_k`. The events are the ends of the
//! piece (X reaches the next vertex, found by a safeguarded Newton iteration on the
//! monotone X(s)), the turning point of X (closed form), a grasp release at the path's
//! top, the rest point (F = 0), and, out of contact, the moment the bodies meet the
//! relaxing element again. On a vertical piece (closure) X holds and the force is
//! `k_k·(w − X) + β_k·ẇ`, linear in time. The viscous work is the closed-form
//! integral of `β_k·k̇²`, so W = E_abs + E_stored still holds as an identity, and W is
//! now the exact ∫S dq.

use super::series::Combined;
use super::*;

/// Segments one step may take before the rest of it is done on the old grid: a bound
/// against a path that rounding would make chatter, never reached in the tests.
const MAX_SEGMENTS: usize = 10_000;

/// Element k's motion on one straight piece of the coupling's path, from the piece's
/// point (X₀, F₀) at the segment's start: `k(s) = A + B·s + D·e^(−λs)`.
#[derive(Clone, Copy, Debug)]
struct Motion {
    x0: f64,
    f0: f64,
    m: f64,
    lambda: f64,
    b: f64,
    d: f64,
    wd: f64,
}

impl Motion {
    /// (I.5) with `F = F₀ + m·(X − X₀)` and `X = w − k`, `w = w₀ + ẇ·s`.
    fn on_piece(x0: f64, f0: f64, m: f64, w0: f64, wd: f64, k_k: f64, beta: f64) -> Motion {
        let b = m * wd / (k_k + m);
        let a = (f0 + m * (w0 - x0) - beta * b) / (k_k + m);
        Motion { x0, f0, m, lambda: (k_k + m) / beta, b, d: (w0 - x0) - a, wd }
    }

    /// The coupling's path coordinate X(s).
    fn x(&self, s: f64) -> f64 {
        self.x0 - self.d * (-self.lambda * s).exp_m1() + (self.wd - self.b) * s
    }

    fn x_rate(&self, s: f64) -> f64 {
        self.lambda * self.d * (-self.lambda * s).exp() + self.wd - self.b
    }

    fn force_at(&self, x: f64) -> f64 {
        self.f0 + self.m * (x - self.x0)
    }

    /// ∫₀ˢ k̇² ds with k̇ = B − λ·D·e^(−λs).
    fn rate_squared(&self, s: f64) -> f64 {
        let e1 = -(-self.lambda * s).exp_m1();
        let e2 = -(-2.0 * self.lambda * s).exp_m1();
        (self.b * self.b * s - 2.0 * self.b * self.d * e1 + 0.5 * self.lambda * self.d * self.d * e2).max(0.0)
    }

    fn k_rate(&self, s: f64) -> f64 {
        self.b - self.lambda * self.d * (-self.lambda * s).exp()
    }

    /// The time X turns back (Ẋ = 0), if it does.
    fn turn(&self) -> Option<f64> {
        let r = (self.b - self.wd) / (self.lambda * self.d);
        (r > 0.0 && r < 1.0).then(|| -r.ln() / self.lambda)
    }
}

/// The first time in [0, hi] where `g` reaches 0, for `g(0) < 0 ≤ g(hi)` and `g`
/// monotone there: Newton's method kept inside the shrinking bracket (bisection where a
/// Newton step would leave it). Returns the bracket's upper end, where `g ≥ 0`.
fn crossing(g: impl Fn(f64) -> (f64, f64), hi: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, hi);
    let mut s = hi;
    for _ in 0..100 {
        let (v, dv) = g(s);
        if v >= 0.0 {
            hi = s;
        } else {
            lo = s;
        }
        if v == 0.0 || hi - lo <= 1e-15 * hi.max(1e-300) {
            break;
        }
        let next = s - v / dv;
        s = if dv != 0.0 && next > lo && next < hi { next } else { 0.5 * (lo + hi) };
    }
    hi
}

impl Coupling {
    /// Moves the coupling to input `q` over `dt` seconds along a straight line, exactly:
    /// event by event, with element k's viscous term in closed form (see the module). For
    /// β_k = 0 or dt = 0 the model is rate-independent over the step and
    /// [`Coupling::move_to`]'s one series solution is already exact.
    pub fn advance(&mut self, q: f64, dt: f64) {
        if dt == 0.0 || self.p.beta_k <= 0.0 {
            return self.move_to(q, dt);
        }
        let (q0, qd) = (self.q, (q - self.q) / dt);
        for g in &mut self.sets {
            g.before = (g.x, g.y, g.jumps);
            g.slip = 0.0;
        }
        let (mut viscous, mut plastic) = (0.0, 0.0);
        let mut s = 0.0;
        let mut segments = 0;
        while s < dt {
            segments += 1;
            if segments > MAX_SEGMENTS {
                // Never seen; finish the step with the grid's solution rather than loop.
                self.q = q0 + qd * s;
                self.finish_step(viscous, plastic, s);
                self.move_to(q, dt - s);
                return;
            }
            let here = q0 + qd * s;
            let rest = dt - s;
            s +=
                if self.free { self.drift(here, qd, rest, &mut viscous) } else { self.segment(here, qd, rest, &mut viscous, &mut plastic) };
        }
        self.q = q;
        self.finish_step(viscous, plastic, dt);
    }

    /// Σ a_i·x_i plus the plastic residual of the loaded side: the path coordinate X.
    fn x_total(&self) -> f64 {
        let x: f64 = self.p.gears.iter().zip(&self.sets).map(|(s, g)| s.count * g.x).sum();
        x + if self.p.plastic.is_some() { self.residual[self.side()] } else { 0.0 }
    }

    /// The residual on side `sigma` (the rest X there).
    fn rest_x(&self, sigma: f64) -> f64 {
        if self.p.plastic.is_some() {
            self.residual[(sigma < 0.0) as usize]
        } else {
            0.0
        }
    }

    /// One segment in contact on the σ side from input `q` moving at `qd`, at most
    /// `rest` seconds long; returns its length (0 for an event that changes the state
    /// at once: a grasp release, the rest point).
    fn segment(&mut self, q: f64, qd: f64, rest: f64, viscous: &mut f64, plastic: &mut f64) -> f64 {
        let (kk, beta, sig) = (self.p.k_k, self.p.beta_k, self.sigma);
        let (w0, wd) = (sig * q - 0.5 * self.p.gap, sig * qd);
        let path = self.combined();
        let v = &path.verts;
        let last = v.len() - 1;
        let x_now = self.x_total();
        // The gears' common force: a closed gear's own k_b·(x − y) stays at its closure
        // point below it, every other gear carries it.
        let f_gear = self.p.gears.iter().zip(&self.sets).map(|(set, g)| set.law.k_b * (g.x - g.y)).fold(0.0, f64::max);
        // The state is a vertex of its own path: the one at the gears' force nearest X.
        let tol = 1e-9 * f_gear.abs().max(1.0);
        let j = (0..=last)
            .filter(|&i| (v[i].1 - f_gear).abs() <= tol)
            .min_by(|&a, &b| (v[a].0 - x_now).abs().total_cmp(&(v[b].0 - x_now).abs()))
            .unwrap_or_else(|| (0..=last).min_by(|&a, &b| (v[a].1 - f_gear).abs().total_cmp(&(v[b].1 - f_gear).abs())).unwrap());
        let x_now = v[j].0;
        let k0 = w0 - x_now;
        // The vertical stretch through the state (closure, a rigid plastic part): X holds
        // there for any force in [f_lo, f_hi].
        let (mut jb, mut jt) = (j, j);
        while jt < last && v[jt + 1].0 == v[jt].0 {
            jt += 1;
        }
        while jb > 0 && v[jb - 1].0 == v[jb].0 {
            jb -= 1;
        }
        let f_lo = v[jb].1;
        let f_hi = if jt == last && !path.jump_at_top { f64::INFINITY } else { v[jt].1 };
        // The force if X held; X moves up (down) when that exceeds (falls short of) the
        // path's force range at X, since Ẋ = (F_hold − F)/β_k.
        let f_hold = kk * k0 + beta * wd;
        let up = f_hold > f_hi || (f_hold == f_hi && wd > 0.0);
        let down = f_hold < f_lo || (f_hold == f_lo && wd < 0.0);
        if !up && !down {
            // X holds, F = k_k·(w − X) + β_k·ẇ rises or falls linearly until it leaves the range.
            let rate = kk * wd;
            let until = if rate > 0.0 {
                (f_hi - f_hold) / rate
            } else if rate < 0.0 {
                (f_lo - f_hold) / rate
            } else {
                f64::INFINITY
            };
            let span = until.clamp(0.0, rest);
            let f = (f_hold + rate * span).clamp(f_lo, f_hi);
            *viscous += beta * wd * wd * span;
            let top = (x_now, f, v[jt].2.clone());
            self.place(&path.paths, &v[jt], &top, 1.0);
            self.set_contact(w0 + wd * span - x_now, f, wd);
            return span;
        }
        if up && jt == last {
            // The top of the path: a grasp gives (2.9).
            self.grasp_release(&path, w0 - k0);
            return 0.0;
        }
        if down && jb == 0 {
            self.leave_rest(q, qd);
            return 0.0;
        }
        let (ia, ib) = if up { (jt, jt + 1) } else { (jb, jb - 1) };
        let ((xa, fa), (xb, fb)) = ((v[ia].0, v[ia].1), (v[ib].0, v[ib].1));
        let m = (fb - fa) / (xb - xa);
        let mo = Motion::on_piece(xa, fa, m, w0, wd, kk, beta);
        let dir = if up { 1.0 } else { -1.0 };
        let turn = mo.turn().filter(|&t| t < rest);
        let reach = turn.unwrap_or(rest);
        let (span, x_end) = if (mo.x(reach) - xb) * dir >= 0.0 {
            (crossing(|t| ((mo.x(t) - xb) * dir, mo.x_rate(t) * dir), reach), xb)
        } else {
            (reach, mo.x(reach))
        };
        let t = ((x_end - xa) / (xb - xa)).clamp(0.0, 1.0);
        let ys: Vec<f64> = self.sets.iter().map(|g| g.y).collect();
        let res_before = self.residual;
        self.place(&path.paths, &v[ia], &v[ib], t);
        for ((g, set), y0) in self.sets.iter_mut().zip(&self.p.gears).zip(ys) {
            g.slip += set.law.friction_work(y0, g.y);
        }
        let f_end = mo.force_at(x_end);
        *plastic += (0..2).map(|i| 0.5 * (fa + f_end) * (self.residual[i] - res_before[i])).sum::<f64>();
        *viscous += beta * mo.rate_squared(span);
        let k_end = w0 + wd * span - x_end;
        self.set_contact(k_end, f_end, mo.k_rate(span));
        if up && ib == last && x_end == xb && path.jump_at_top {
            // Arrived at a grasp (2.9): it gives now, on the path that led here (a path
            // built from the junction itself would start inside the descending segment).
            self.grasp_release(&path, x_end);
        }
        span
    }

    /// Writes element k's deformation, the force and element k's rate (σ frame).
    fn set_contact(&mut self, k: f64, f: f64, k_rate: f64) {
        self.q_k = self.sigma * k;
        self.s = self.sigma * f;
        self.rate_k = self.sigma * k_rate;
    }

    /// (2.9) at the top of the path: the weakest grasps give. Element k cannot move in
    /// no time, so X holds and the gears share the lower force on the path built anew;
    /// the stored energy they lose is the released grasps' friction heat.
    fn grasp_release(&mut self, path: &Combined, x_hold: f64) {
        let stored_gears = |c: &Coupling| -> f64 {
            c.p.gears.iter().zip(&c.sets).map(|(set, g)| set.count * set.law.stored_energy(g.y, set.law.k_b * (g.x - g.y))).sum()
        };
        let before = stored_gears(self);
        let jumps: Vec<u64> = self.sets.iter().map(|g| g.jumps).collect();
        self.release_grasps(&path.paths, path.verts.last().unwrap().1);
        let after_path = self.combined();
        let v = &after_path.verts;
        let k = v.windows(2).position(|w| w[1].0 >= x_hold).unwrap_or(v.len().saturating_sub(2));
        let (a, b) = (&v[k], &v[(k + 1).min(v.len() - 1)]);
        let t = if b.0 > a.0 { ((x_hold - a.0) / (b.0 - a.0)).clamp(0.0, 1.0) } else { 1.0 };
        self.place(&after_path.paths, a, b, t);
        let released = (before - stored_gears(self)).max(0.0);
        let weights: Vec<f64> = self.sets.iter().zip(&jumps).map(|(g, j)| (g.jumps != *j) as u8 as f64).collect();
        let sum: f64 = weights.iter().sum::<f64>().max(1.0);
        for ((g, set), wgt) in self.sets.iter_mut().zip(&self.p.gears).zip(weights) {
            g.slip += released * wgt / sum / set.count;
        }
        let f = a.1 + t * (b.1 - a.1);
        let k_now = self.sigma * self.q_k;
        self.s = self.sigma * f;
        self.rate_k = self.sigma * (f - self.p.k_k * k_now) / self.p.beta_k;
    }

    /// At rest on the σ side with the force falling below 0: the other side takes over
    /// if its contact is closed (no slack, no residual), else the coupling parts.
    fn leave_rest(&mut self, q: f64, qd: f64) {
        for g in &mut self.sets {
            (g.x, g.y, g.branch) = (0.0, 0.0, Branch::Gap);
        }
        let other = -self.sigma;
        let w = other * q - 0.5 * self.p.gap;
        let k = other * self.q_k;
        let touching = w - k - self.rest_x(other) >= -1e-12 * w.abs().max(1e-9);
        if touching && self.p.k_k * k + self.p.beta_k * other * qd > 0.0 {
            self.sigma = other;
        } else {
            self.free = true;
        }
        self.s = 0.0;
        self.rate_k = -self.p.k_k * self.q_k / self.p.beta_k;
    }

    /// Out of contact from input `q` moving at `qd` for at most `rest` seconds: element
    /// k relaxes under no force, `q_k(s) = q_k·e^(−s·k_k/β_k)`, until one side's bodies
    /// meet it (`σ·(q − q_k) − δ/2` reaching that side's rest X). Returns the time spent.
    fn drift(&mut self, q: f64, qd: f64, rest: f64, viscous: &mut f64) -> f64 {
        let (kk, beta, half_gap, qk0) = (self.p.k_k, self.p.beta_k, 0.5 * self.p.gap, self.q_k);
        let mu = kk / beta;
        let mut hit: Option<(f64, f64)> = None;
        for sigma in [1.0, -1.0] {
            let rest_x = self.rest_x(sigma);
            let g = |s: f64| sigma * (q + qd * s - qk0 * (-mu * s).exp()) - half_gap - rest_x;
            let dg = |s: f64| sigma * (qd + mu * qk0 * (-mu * s).exp());
            // g is linear plus one exponential: at most one turning point, so the first
            // contact lies before it or, if g still rises there, at the end.
            let turn = {
                let r = -qd / (mu * qk0);
                (r > 0.0 && r < 1.0).then(|| -r.ln() / mu).filter(|&t| t < rest)
            };
            let end = match turn {
                Some(t) if g(t) >= 0.0 => t,
                _ => rest,
            };
            if g(0.0) >= 0.0 && dg(0.0) > 0.0 {
                hit = Some((0.0, sigma));
                break;
            }
            if g(0.0) < 0.0 && g(end) >= 0.0 {
                let s = crossing(|s| (g(s), dg(s)), end);
                if hit.is_none_or(|(h, _)| s < h) {
                    hit = Some((s, sigma));
                }
            }
        }
        let span = hit.map_or(rest, |h| h.0);
        let qk1 = qk0 * (-mu * span).exp();
        *viscous += 0.5 * kk * (qk0 * qk0 - qk1 * qk1);
        self.q_k = qk1;
        self.rate_k = -mu * qk1;
        self.s = 0.0;
        if let Some((_, sigma)) = hit {
            self.sigma = sigma;
            self.free = false;
        }
        if span == 0.0 && hit.is_some() {
            // Contact now: the next segment loads from rest.
            return 0.0;
        }
        span
    }
}
