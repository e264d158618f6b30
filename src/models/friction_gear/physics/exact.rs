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

/// Input jumps at a communication point below this are rounding, not motion [m].
const JUMP_RESOLUTION: f64 = 1e-12;

/// Segments one step may take before the rest of it is done on the old grid: a bound
/// against a path that rounding would make chatter, never reached in the tests (which
/// assert [`Coupling::grid_fallbacks`] = 0).
const MAX_SEGMENTS: usize = 10_000;

/// The coupling's path kept from segment to segment while the motion goes on along it,
/// so that a step without events costs one closed-form solution: built at a state (the
/// anchor), valid both ways while no gear has slid since, one way (`dir`) after a slide
/// in that direction. Its anchor and the state's place on it are part of the FMU state,
/// the path itself is rebuilt from them.
#[derive(Clone, Debug, Default)]
pub struct Track {
    /// Each gear set's (x, y) and the loaded side's residual where the path was built;
    /// empty: no track.
    anchor: Vec<f64>,
    /// 0: valid both ways; ±1: only up (down) the path.
    dir: f64,
    /// The vertex the state is at, or the lower vertex of the piece it is inside.
    at: usize,
    inside: bool,
    /// ±1: the last segment ended where X turns (Ẋ = 0), and X goes on this way; the
    /// sign of the forces there is rounding, so the turn decides. 0: no turn.
    turned: f64,
    /// A turn onto the gears' stuck lines after a slide: the state is off the track,
    /// on the stuck piece that starts at its place there.
    excursion: Option<Excursion>,
    path: Option<Combined>,
}

/// The stuck piece a turn leads onto, from the state's place P on the track (`at`,
/// `inside` of the track) to the far end where the first gear (or element k's yield)
/// leaves it. Every gear keeps its slip y there, and an elastic gear (a spring part)
/// moves along one straight piece of its branch, so the piece is straight with slope
/// 1/(Σ a_i/k_b,i + Σ a_j/m_j). Back at P the track holds again (an elastic gear's
/// place is its force's); at the far end it is built anew.
/// The turns a host's small jumps make at every communication point cost no path.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Excursion {
    x_p: f64,
    f_p: f64,
    x_far: f64,
    f_far: f64,
}

impl Excursion {
    /// dF/dX along the piece: Σ a_i/k_b,i of the stuck gears and the elastic gears'
    /// a_i/slope_i, inverted (the piece is straight).
    fn slope(&self) -> f64 {
        (self.f_far - self.f_p) / (self.x_far - self.x_p)
    }
}

impl PartialEq for Track {
    /// The path is derived from the rest.
    fn eq(&self, o: &Track) -> bool {
        self.anchor == o.anchor
            && self.dir == o.dir
            && self.at == o.at
            && self.inside == o.inside
            && self.turned == o.turned
            && self.excursion == o.excursion
    }
}

impl Track {
    /// Numbers saved for `n` gear sets: 2·n + 11.
    pub fn save(&self, n: usize) -> Vec<f64> {
        if self.anchor.is_empty() {
            return vec![0.0; 2 * n + 11];
        }
        let mut v = vec![1.0];
        v.extend(&self.anchor);
        v.extend([self.dir, self.at as f64, self.inside as u8 as f64, self.turned]);
        match self.excursion {
            Some(e) => v.extend([1.0, e.x_p, e.f_p, e.x_far, e.f_far]),
            None => v.extend([0.0; 5]),
        }
        v
    }

    /// Restores [`Track::save`]'s numbers (the path is rebuilt when next needed).
    pub fn load(s: &[f64], n: usize) -> Result<Track, String> {
        if s.len() != 2 * n + 11 {
            return Err("state holds a track of the wrong length".into());
        }
        if s[0] == 0.0 {
            return Ok(Track::default());
        }
        let (dir, at, inside, turned) = (s[2 * n + 2], s[2 * n + 3], s[2 * n + 4], s[2 * n + 5]);
        let sign = |x: f64| [-1.0, 0.0, 1.0].contains(&x);
        if s[0] != 1.0 || !sign(dir) || !sign(turned) || at < 0.0 || at.fract() != 0.0 || at > 1e6 || (inside != 0.0 && inside != 1.0) {
            return Err("state outside the model's domain (path track)".into());
        }
        let e = &s[2 * n + 6..];
        let excursion = match e[0] {
            0.0 => None,
            1.0 => Some(Excursion { x_p: e[1], f_p: e[2], x_far: e[3], f_far: e[4] }),
            _ => return Err("state outside the model's domain (path track)".into()),
        };
        Ok(Track { anchor: s[1..2 * n + 2].to_vec(), dir, at: at as usize, inside: inside == 1.0, turned, excursion, path: None })
    }
}

/// Element k's motion on one straight piece of the coupling's path, from the piece's
/// point (X₀, F₀) at the segment's start: `k(s) = A + B·s + D·e^(−λs)`.
#[derive(Clone, Debug)]
struct Motion {
    x0: f64,
    f0: f64,
    m: f64,
    lambda: f64,
    b: f64,
    d: f64,
    wd: f64,
    /// The last (s, e^(−λs) − 1) evaluated: a segment's walk and its end meet at the
    /// same time, where the exponential is then computed once.
    last: std::cell::Cell<(f64, f64)>,
}

/// e^(−z) − 1 for z ≥ 0, without the call where e^(−z) is below the precision of 1
/// (most evaluations: element k relaxes within microseconds on a stiff piece), and with
/// the cheaper e^(−z) where the difference to 1 loses no digit that matters (z ≥ 1/2:
/// the result is at least 0.39 in magnitude, so its relative error stays at rounding).
fn decay_m1(z: f64) -> f64 {
    if z > 40.0 {
        -1.0
    } else if z >= 0.5 {
        (-z).exp() - 1.0
    } else {
        (-z).exp_m1()
    }
}

impl Motion {
    /// (I.5) with `F = F₀ + m·(X − X₀)` and `X = w − k`, `w = w₀ + ẇ·s`.
    fn on_piece(x0: f64, f0: f64, m: f64, w0: f64, wd: f64, k_k: f64, beta: f64) -> Motion {
        let b = m * wd / (k_k + m);
        let a = (f0 + m * (w0 - x0) - beta * b) / (k_k + m);
        Motion { x0, f0, m, lambda: (k_k + m) / beta, b, d: (w0 - x0) - a, wd, last: std::cell::Cell::new((f64::NAN, 0.0)) }
    }

    /// e^(−λs) − 1, remembered for the last s.
    fn em1(&self, s: f64) -> f64 {
        let (at, value) = self.last.get();
        if at == s {
            return value;
        }
        let value = decay_m1(self.lambda * s);
        self.last.set((s, value));
        value
    }

    /// The coupling's path coordinate X(s).
    fn x(&self, s: f64) -> f64 {
        self.x0 - self.d * self.em1(s) + (self.wd - self.b) * s
    }

    /// X(s) − target, Ẋ(s) and Ẍ(s), times `dir`, with one exponential.
    fn gap_and_rate(&self, s: f64, target: f64, dir: f64) -> (f64, f64, f64) {
        let em1 = self.em1(s);
        let c = self.wd - self.b;
        let transient = self.lambda * self.d * (1.0 + em1);
        ((self.x0 - self.d * em1 + c * s - target) * dir, (transient + c) * dir, -self.lambda * transient * dir)
    }

    fn force_at(&self, x: f64) -> f64 {
        self.f0 + self.m * (x - self.x0)
    }

    /// At the end `s` of a segment: element k's rate k̇ = B − λ·D·e^(−λs) and
    /// ∫₀ˢ k̇² ds, with one exponential.
    fn end(&self, s: f64) -> (f64, f64) {
        let e1 = -self.em1(s);
        let e2 = e1 * (2.0 - e1);
        let rate = self.b - self.lambda * self.d * (1.0 - e1);
        let squared = self.b * self.b * s - 2.0 * self.b * self.d * e1 + 0.5 * self.lambda * self.d * self.d * e2;
        (rate, squared.max(0.0))
    }

    /// The time X turns back (Ẋ = 0), if it does.
    fn turn(&self) -> Option<f64> {
        let r = (self.b - self.wd) / (self.lambda * self.d);
        (r > 0.0 && r < 1.0).then(|| -r.ln() / self.lambda)
    }

    /// Where the motion towards X = `target` (direction `dir`) ends within `rest`: at
    /// the target, where X turns, or at the end of the step; as (time, X, the direction
    /// after a turn or 0). `forced`: the segment starts at a turn (then the motion may
    /// report that very turn again, a hair on). None: X would go the other way, the
    /// direction having come from rounding at a turn.
    fn walk(&self, target: f64, dir: f64, rest: f64, forced: f64) -> Option<(f64, f64, f64)> {
        let turn = self.turn().filter(|&t| t < rest && (forced == 0.0 || t > 1e-9 * rest));
        let reach = turn.unwrap_or(rest);
        let x_reach = self.x(reach);
        let (mut span, mut x_end) = if (x_reach - target) * dir >= 0.0 {
            // Started where the tangent at s = 0 meets the target (no exponential: X(0)
            // and Ẋ(0) are known): close when the event comes early in the step, as
            // where a host's small jump is walked back.
            let rate0 = (self.lambda * self.d + self.wd - self.b) * dir;
            let guess = if rate0 > 0.0 { (target - self.x0) * dir / rate0 } else { reach };
            (crossing(|t| self.gap_and_rate(t, target, dir), reach, guess), target)
        } else {
            (reach, x_reach)
        };
        if (x_end - self.x0) * dir < 0.0 {
            if forced == 0.0 {
                return None;
            }
            // Both ways back: X holds (a state balanced at a turn to rounding).
            (span, x_end) = (rest, self.x0);
        }
        let turned = if turn.is_some() && span == reach && x_end != target { -dir } else { 0.0 };
        Some((span, x_end, turned))
    }
}

/// The vertical stretch of the path through vertex `j` (closure, a rigid plastic part):
/// its lowest and highest vertex and the force range [f_lo, f_hi] over which X holds
/// there (f_hi infinite at a closure that ends the path).
fn vertical_stretch(path: &Combined, j: usize) -> (usize, usize, f64, f64) {
    let v = &path.verts;
    let last = v.len() - 1;
    let (mut jb, mut jt) = (j, j);
    while jt < last && v[jt + 1].0 == v[jt].0 {
        jt += 1;
    }
    while jb > 0 && v[jb - 1].0 == v[jb].0 {
        jb -= 1;
    }
    let f_hi = if jt == last && !path.jump_at_top { f64::INFINITY } else { v[jt].1 };
    (jb, jt, v[jb].1, f_hi)
}

/// The first time in [0, hi] where `g` reaches 0, for `g(0) < 0 ≤ g(hi)` and `g`
/// monotone there, `g` giving its value and first two derivatives: Halley's method
/// (third order; `g` is one exponential and a line, convex or concave, so it closes in
/// from one side in two or three evaluations) from `start` if that lies inside (0, hi),
/// else from `hi`, kept inside the shrinking bracket (bisection where a step would
/// leave it). Returns a time where `g ≥ 0`.
fn crossing(g: impl Fn(f64) -> (f64, f64, f64), hi: f64, start: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, hi);
    let mut s = if start > 0.0 && start < hi { start } else { hi };
    for _ in 0..60 {
        let (v, dv, d2v) = g(s);
        if v >= 0.0 {
            hi = s;
        } else {
            lo = s;
        }
        if v == 0.0 {
            return s;
        }
        let newton = v / dv;
        // Halley's correction of the Newton step; a denominator far from 1 (a point far
        // from the root, near a turn) keeps the plain Newton step.
        let shrink = 1.0 - 0.5 * newton * d2v / dv;
        let step = if (0.5..=2.0).contains(&shrink) { newton / shrink } else { newton };
        if dv > 0.0 && step.abs() <= 1e-14 * s {
            // Converged: the root lies within this step; take the side where g ≥ 0.
            if v > 0.0 {
                return s;
            }
            let t = (s - 2.0 * step).min(hi);
            if g(t).0 >= 0.0 {
                return t;
            }
        }
        if hi - lo <= 1e-15 * hi {
            break;
        }
        let next = s - step;
        s = if dv > 0.0 && next > lo && next < hi { next } else { 0.5 * (lo + hi) };
    }
    hi
}

impl Coupling {
    /// Moves the coupling to input `q` over `dt` seconds along a straight line, exactly:
    /// event by event, with element k's viscous term in closed form (see the module). For
    /// β_k = 0 or dt = 0 the model is rate-independent over the step and
    /// [`Coupling::move_to`]'s one series solution is already exact.
    pub fn advance(&mut self, q: f64, dt: f64) {
        if self.p.needs_grid() {
            // (I.4) and a booster have no closed form along a piece: the grid.
            let (q0, n) = (self.q, (dt / super::I4_GRID).ceil().max(1.0));
            for k in 1..=n as usize {
                self.move_to(q0 + (q - q0) * k as f64 / n, dt / n);
            }
            return;
        }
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
                // Not seen in the tests (they assert it); finish the step with the grid's
                // solution rather than loop.
                self.grid_fallbacks += 1;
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
        self.run_in(false);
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

    /// The track's path, built now if only its anchor is known (after a restored
    /// state): from the anchor, not from the state, so that a restored instance walks
    /// the very same vertices as the one it was saved from.
    fn ensure_track(&mut self) {
        if self.track.path.is_some() {
            return;
        }
        if self.track.anchor.is_empty() {
            self.track = Track::default();
            self.track.path = Some(self.combined());
            self.track.anchor = self.sets.iter().flat_map(|g| [g.x, g.y]).chain([self.residual[self.side()]]).collect();
            self.track.at = self.locate();
            return;
        }
        let now: Vec<(f64, f64)> = self.sets.iter().map(|g| (g.x, g.y)).collect();
        let side = self.side();
        let residual = self.residual[side];
        for (g, a) in self.sets.iter_mut().zip(self.track.anchor.chunks(2)) {
            (g.x, g.y) = (a[0], a[1]);
        }
        self.residual[side] = *self.track.anchor.last().unwrap();
        let path = self.combined();
        for (g, n) in self.sets.iter_mut().zip(now) {
            (g.x, g.y) = n;
        }
        self.residual[side] = residual;
        if self.track.at + usize::from(self.track.inside) >= path.verts.len() {
            // Not a track of this path (a state from elsewhere): start one here.
            self.track = Track::default();
            return self.ensure_track();
        }
        self.track.path = Some(path);
    }

    /// The vertex of the track's path where the state is (it is a vertex of the path
    /// built at it): the one at the gears' force nearest X.
    fn locate(&self) -> usize {
        let v = &self.track.path.as_ref().unwrap().verts;
        let x_now = self.x_total();
        // The gears' common force: a closed gear's own k_b·(x − y) stays at its closure
        // point below it, every other gear carries it.
        let f_gear = self.p.gears.iter().zip(&self.sets).map(|(set, g)| set.law.k_b * (g.x - g.y)).fold(0.0, f64::max);
        let tol = 1e-9 * f_gear.abs().max(1.0);
        let near_x = |a: &usize, b: &usize| (v[*a].0 - x_now).abs().total_cmp(&(v[*b].0 - x_now).abs());
        let near_f = |a: &usize, b: &usize| (v[*a].1 - f_gear).abs().total_cmp(&(v[*b].1 - f_gear).abs());
        (0..v.len()).filter(|&i| (v[i].1 - f_gear).abs() <= tol).min_by(near_x).unwrap_or_else(|| (0..v.len()).min_by(near_f).unwrap())
    }

    /// One segment in contact on the σ side from input `q` moving at `qd`, at most
    /// `rest` seconds long; returns its length (0 for an event that changes the state
    /// at once: a grasp release, the rest point, a turn on a path that must be rebuilt).
    fn segment(&mut self, q: f64, qd: f64, rest: f64, viscous: &mut f64, plastic: &mut f64) -> f64 {
        let (kk, beta, sig) = (self.p.k_k, self.p.beta_k, self.sigma);
        let (w0, wd) = (sig * q - 0.5 * self.p.gap, sig * qd);
        self.ensure_track();
        if let Some(ex) = self.track.excursion {
            return self.segment_off_track(ex, w0, wd, rest, viscous);
        }
        let track = std::mem::take(&mut self.track);
        let path = track.path.as_ref().unwrap();
        let v = &path.verts;
        let last = v.len() - 1;
        let forced = track.turned;
        // The force if X held; X moves up (down) when that exceeds (falls short of) the
        // path's force at X, since Ẋ = (F_hold − F)/β_k.
        let (ia, start) = if track.inside {
            let (lo, hi) = (track.at, track.at + 1);
            let x_now = self.x_total();
            let f_now = v[lo].1 + (v[hi].1 - v[lo].1) / (v[hi].0 - v[lo].0) * (x_now - v[lo].0);
            let f_hold = kk * (w0 - x_now) + beta * wd;
            if f_hold == f_now && wd == 0.0 {
                // At rest on the piece: nothing moves.
                self.track = track;
                return rest;
            }
            let up = if forced != 0.0 { forced > 0.0 } else { f_hold > f_now || (f_hold == f_now && wd > 0.0) };
            (if up { (lo, hi) } else { (hi, lo) }, (x_now, f_now))
        } else {
            let j = track.at;
            let x_now = v[j].0;
            let f_hold = kk * (w0 - x_now) + beta * wd;
            let (jb, jt, f_lo, f_hi) = vertical_stretch(path, j);
            let (up, down) = if forced != 0.0 {
                (forced > 0.0, forced < 0.0)
            } else {
                (f_hold > f_hi || (f_hold == f_hi && wd > 0.0), f_hold < f_lo || (f_hold == f_lo && wd < 0.0))
            };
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
                if until <= 1e-12 * rest {
                    // The range ends here (rounding put the force a hair inside it): leave
                    // it the way the force goes, rather than hold for no time again.
                    self.track = Track { turned: rate.signum(), ..track };
                    return 0.0;
                }
                let span = until.clamp(0.0, rest);
                let f = (f_hold + rate * span).clamp(f_lo, f_hi);
                *viscous += beta * wd * wd * span;
                let top = (x_now, f, v[jt].2.clone());
                self.place(&path.paths, &v[jt], &top, 1.0);
                self.set_contact(w0 + wd * span - x_now, f, wd);
                self.track = track;
                return span;
            }
            if up && jt == last {
                // The top of the path: a grasp gives (2.9).
                self.grasp_release(path, x_now);
                return 0.0;
            }
            if down && jb == 0 {
                self.leave_rest(q, qd);
                return 0.0;
            }
            let ia = if up { jt } else { jb };
            ((ia, if up { jt + 1 } else { jb - 1 }), (v[ia].0, v[ia].1))
        };
        let (ia, ib) = ia;
        let dir = if ib > ia { 1.0 } else { -1.0 };
        if track.dir != 0.0 && dir != track.dir {
            // A turn after some gear slid: the path behind the state is not the one built
            // before the slide. The gears stick first: along their stuck lines, off the
            // track; without those (a gear closed), the path is built anew here.
            let (x_p, f_p) = start;
            self.track = track;
            if let Some(ex) = self.excursion_from(x_p, f_p, dir) {
                self.track.excursion = Some(ex);
                self.track.turned = dir;
            } else {
                self.track = Track::default();
            }
            return 0.0;
        }
        let ((xa, fa), (xb, fb)) = ((v[ia].0, v[ia].1), (v[ib].0, v[ib].1));
        let m = (fb - fa) / (xb - xa);
        let (x0, f0) = start;
        let mo = Motion::on_piece(x0, f0, m, w0, wd, kk, beta);
        let Some((span, x_end, turned)) = mo.walk(xb, dir, rest, forced) else {
            // X would go the other way: the next segment takes that way.
            self.track = Track { turned: -dir, ..track };
            return 0.0;
        };
        let t = ((x_end - xa) / (xb - xa)).clamp(0.0, 1.0);
        for g in &mut self.sets {
            g.seg_y = g.y;
        }
        let res_before = self.residual;
        self.place(&path.paths, &v[ia], &v[ib], t);
        let mut slid = self.residual != res_before;
        for (g, set) in self.sets.iter_mut().zip(&self.p.gears) {
            slid |= g.y != g.seg_y;
            g.slip += set.law.friction_work(g.seg_y, g.y);
        }
        let f_end = mo.force_at(x_end);
        *plastic += (0..2).map(|i| 0.5 * (f0 + f_end) * (self.residual[i] - res_before[i])).sum::<f64>();
        let (k_rate, rate_squared) = mo.end(span);
        *viscous += beta * rate_squared;
        let k_end = w0 + wd * span - x_end;
        self.set_contact(k_end, f_end, k_rate);
        if dir > 0.0 && ib == last && x_end == xb && path.jump_at_top {
            // Arrived at a grasp (2.9): it gives now, on the path that led here (a path
            // built from the junction itself would start inside the descending segment).
            self.grasp_release(path, x_end);
            return span;
        }
        let reached = x_end == xb;
        self.track = Track {
            dir: if slid { dir } else { track.dir },
            at: if reached { ib } else { ia.min(ib) },
            inside: !reached && x_end != xa,
            turned,
            ..track
        };
        if !reached && x_end == xa {
            self.track.at = ia;
        }
        span
    }

    /// An instantaneous displacement to `q` (dt = 0), as [`Coupling::move_to`] makes it
    /// (element k's dashpot keeps its force, its spring takes the jump), walked on the
    /// track so that the small jumps a host makes at every communication point (a `q`
    /// a little off the last step's `q + v·h`) keep it. Anything more than a walk along
    /// the track (a grasp, the rest point, a turn after a slide, the free play) is left
    /// to [`Coupling::move_to`].
    pub fn jump(&mut self, q: f64) {
        // A host whose q is the last q + v·h computed anew (from positions, from times
        // summed step by step) differs from it by rounding, 1e-14 m and less: not a
        // displacement. Below a picometre the step goes on from the model's own q, and
        // ends where the host says (else every such step would turn the gears onto
        // their stuck lines and back).
        if (q - self.q).abs() <= JUMP_RESOLUTION {
            return;
        }
        if self.free || self.p.beta_k <= 0.0 || !self.jump_on_track(q) {
            self.move_to(q, 0.0);
        }
    }

    /// [`Coupling::jump`] along the track; false (nothing changed) where it cannot.
    fn jump_on_track(&mut self, q: f64) -> bool {
        let (kk, sig) = (self.p.k_k, self.sigma);
        let w = sig * q - 0.5 * self.p.gap;
        let r = sig * self.rate_k;
        let held = self.p.beta_k * r;
        // The series line in no time: F = k_k·(w − X) + β_k·k̇ with k̇ frozen.
        let line = |x: f64| kk * (w - x) + held;
        self.ensure_track();
        if let Some(ex) = self.track.excursion {
            if !self.jump_off_track(ex, w, held) {
                return false;
            }
            self.q = q;
            return true;
        }
        let track = std::mem::take(&mut self.track);
        let Some(path) = track.path.as_ref() else { return false };
        let v = &path.verts;
        let last = v.len() - 1;
        let x_now = if track.inside { self.x_total() } else { v[track.at].0 };
        let f_now = if track.inside {
            let (lo, hi) = (track.at, track.at + 1);
            v[lo].1 + (v[hi].1 - v[lo].1) / (v[hi].0 - v[lo].0) * (x_now - v[lo].0)
        } else {
            sig * self.s
        };
        let up = line(x_now) > f_now;
        let dir = if up { 1.0 } else { -1.0 };
        // On a vertical stretch (closure) the state may move along it, X holding: no turn.
        let holds = !track.inside && {
            let (jb, jt, f_lo, f_hi) = vertical_stretch(path, track.at);
            (f_lo..=f_hi).contains(&line(x_now)) && (jt > jb || f_hi.is_infinite())
        };
        if track.dir != 0.0 && track.dir != dir && !holds {
            self.track = track;
            let Some(ex) = self.excursion_from(x_now, f_now, dir) else { return false };
            self.track.excursion = Some(ex);
            if !self.jump_off_track(ex, w, held) {
                self.track.excursion = None;
                return false;
            }
            self.q = q;
            return true;
        }
        // Walk the pieces in the direction of the jump to the crossing with the line.
        let (mut ia, mut ib) = if track.inside {
            if up {
                (track.at, track.at + 1)
            } else {
                (track.at + 1, track.at)
            }
        } else if up {
            if track.at == last {
                // At the top: only closure holds more force.
                if path.jump_at_top {
                    self.track = track;
                    return false;
                }
                (last, last)
            } else {
                (track.at, track.at + 1)
            }
        } else {
            if track.at == 0 {
                self.track = track;
                return false;
            }
            (track.at, track.at - 1)
        };
        let (x_end, f_end, at, inside) = loop {
            if ia == ib {
                // Beyond the top vertex at closure: X holds.
                break (v[ia].0, line(v[ia].0), ia, false);
            }
            let ((xa, fa), (xb, fb)) = ((v[ia].0, v[ia].1), (v[ib].0, v[ib].1));
            if xa == xb {
                // A vertical piece: X holds while the line's force is in its range.
                if (line(xa) - fb) * dir <= 0.0 {
                    break (xa, line(xa), ia, false);
                }
            } else {
                let m = (fb - fa) / (xb - xa);
                let x = (kk * w + held - fa + m * xa) / (m + kk);
                if (x - xa) * dir < 0.0 {
                    // The line meets the vertical stretch the state is on (closure).
                    break (xa, line(xa), ia, false);
                }
                if (x - xb) * dir < 0.0 {
                    break (x, fa + m * (x - xa), if x != xa { ia.min(ib) } else { ia }, x != xa);
                }
            }
            // Past vertex ib: on to the next piece, unless the path ends there.
            let next = if up { ib + 1 } else { ib.wrapping_sub(1) };
            if up && ib == last {
                if path.jump_at_top {
                    self.track = track;
                    return false;
                }
                (ia, ib) = (ib, ib);
            } else if !up && ib == 0 {
                self.track = track;
                return false;
            } else {
                (ia, ib) = (ib, next);
            }
        };
        for g in &mut self.sets {
            g.before = (g.x, g.y, g.jumps);
            g.slip = 0.0;
        }
        for g in &mut self.sets {
            g.seg_y = g.y;
        }
        let res_before = self.residual;
        let (a, b) = if inside { (&v[at], &v[at + 1]) } else { (&v[at], &v[at]) };
        let t = if inside { (x_end - a.0) / (b.0 - a.0) } else { 0.0 };
        if inside || f_end <= v[at].1 {
            self.place(&path.paths, a, b, t);
        } else {
            let top = (x_end, f_end, v[at].2.clone());
            self.place(&path.paths, &v[at], &top, 1.0);
        }
        let mut slid = self.residual != res_before;
        for (g, set) in self.sets.iter_mut().zip(&self.p.gears) {
            slid |= g.y != g.seg_y;
            g.slip += set.law.friction_work(g.seg_y, g.y);
        }
        let plastic = (0..2).map(|i| 0.5 * (f_now + f_end) * (self.residual[i] - res_before[i])).sum::<f64>();
        let k_old = sig * self.q_k;
        let k_new = w - x_end;
        let viscous = held * (k_new - k_old);
        self.set_contact(k_new, f_end, r);
        self.track = Track { dir: if slid { dir } else { track.dir }, at, inside, ..track };
        self.q = q;
        self.finish_step(viscous, plastic, 0.0);
        true
    }

    /// The stuck piece from the state's place (X, F) = (x_p, f_p) in direction `dir`,
    /// if every gear can stick there (none closed), an elastic gear (a spring part) on
    /// its branch moving along one piece of it.
    fn excursion_from(&self, x_p: f64, f_p: f64, dir: f64) -> Option<Excursion> {
        // Where the first gear leaves its stuck line (or an elastic one its piece): the
        // end of its path's first piece. A closed gear stays solid while the force is
        // above its own closure force.
        let mut f_far = if dir > 0.0 { f64::INFINITY } else { 0.0 };
        let mut compliance = 0.0;
        for (set, g) in self.p.gears.iter().zip(&self.sets) {
            let f_set = set.law.k_b * (g.x - g.y);
            if g.branch == Branch::Closed {
                if dir < 0.0 {
                    f_far = f_far.max(f_set);
                }
                continue;
            }
            if set.law.is_elastic() {
                if let Some((m, f_end)) = set.law.elastic_piece(f_set, dir) {
                    compliance += set.count / m;
                    f_far = if dir > 0.0 { f_far.min(f_end) } else { f_far.max(f_end) };
                    continue;
                }
            }
            let mut end = None;
            let first = |_: (f64, f64), b: (f64, f64), piece: Piece| {
                end = Some((b, matches!(piece, Piece::Stuck(_))));
                true
            };
            if dir > 0.0 {
                set.law.walk_up(g.x, g.y, first);
            } else {
                set.law.walk_down(g.x, g.y, first);
            }
            let ((_, f), stuck) = end?;
            if !stuck {
                return None;
            }
            compliance += set.count / set.law.k_b;
            f_far = if dir > 0.0 { f_far.min(f) } else { f_far.max(f) };
        }
        if compliance == 0.0 {
            // Every gear closed: the state is on a vertical stretch, not a stuck line.
            return None;
        }
        if let (Some(pl), true) = (&self.p.plastic, dir > 0.0) {
            f_far = f_far.min(self.yield_force(pl).0);
        }
        if !f_far.is_finite() || (f_far - f_p) * dir <= 0.0 {
            return None;
        }
        let x_far = x_p + (f_far - f_p) * compliance;
        Some(Excursion { x_p, f_p, x_far, f_far })
    }

    /// Every gear at force `f` on its stuck line (a closed one stays so, an elastic one
    /// on its branch moves along it, loading for `dir` > 0).
    fn place_stuck(&mut self, f: f64, dir: f64) {
        for (set, g) in self.p.gears.iter().zip(self.sets.iter_mut()) {
            if g.branch == Branch::Closed {
                continue;
            }
            if set.law.is_elastic() && f >= set.law.elastic_entry() {
                g.x = set.law.elastic_compression(f, dir);
                g.y = (g.x - f / set.law.k_b).max(0.0);
                g.branch = if f == 0.0 && g.x == 0.0 {
                    Branch::Gap
                } else if dir > 0.0 {
                    Branch::Loading
                } else {
                    Branch::Unloading
                };
                continue;
            }
            g.x = (g.y + f / set.law.k_b).clamp(0.0, set.law.stroke());
            g.branch = if f == 0.0 && g.x == 0.0 { Branch::Gap } else { Branch::Stuck };
        }
    }

    /// [`Coupling::segment`] on an excursion: one straight piece from P to the far end.
    fn segment_off_track(&mut self, ex: Excursion, w0: f64, wd: f64, rest: f64, viscous: &mut f64) -> f64 {
        let (kk, beta) = (self.p.k_k, self.p.beta_k);
        let m = ex.slope();
        let x_now = self.x_total();
        let f_now = ex.f_p + m * (x_now - ex.x_p);
        let f_hold = kk * (w0 - x_now) + beta * wd;
        if f_hold == f_now && wd == 0.0 {
            return rest;
        }
        let forced = self.track.turned;
        let up = if forced != 0.0 { forced > 0.0 } else { f_hold > f_now || (f_hold == f_now && wd > 0.0) };
        let dir = if up { 1.0 } else { -1.0 };
        let to_p = (ex.f_p - ex.f_far) * dir > 0.0;
        let x_b = if to_p { ex.x_p } else { ex.x_far };
        let mo = Motion::on_piece(x_now, f_now, m, w0, wd, kk, beta);
        let Some((span, x_end, turned)) = mo.walk(x_b, dir, rest, forced) else {
            self.track.turned = -dir;
            return 0.0;
        };
        self.track.turned = turned;
        let f_end = if x_end == x_b {
            if to_p {
                ex.f_p
            } else {
                ex.f_far
            }
        } else {
            mo.force_at(x_end)
        };
        self.place_stuck(f_end, dir);
        let (k_rate, rate_squared) = mo.end(span);
        *viscous += beta * rate_squared;
        self.set_contact(w0 + wd * span - x_end, f_end, k_rate);
        if x_end == x_b {
            if to_p {
                // Back at P: on the track again.
                self.track.excursion = None;
            } else {
                // At the far end a gear slides (or the coupling is at rest): a new path.
                self.track = Track::default();
            }
        }
        span
    }

    /// [`Coupling::jump`] on an excursion; false (nothing changed) if it leaves it.
    fn jump_off_track(&mut self, ex: Excursion, w: f64, held: f64) -> bool {
        let kk = self.p.k_k;
        let m = ex.slope();
        let x_now = self.x_total();
        let f_now = ex.f_p + m * (x_now - ex.x_p);
        let x = (kk * w + held - f_now + m * x_now) / (m + kk);
        let (lo, hi) = if ex.x_p < ex.x_far { (ex.x_p, ex.x_far) } else { (ex.x_far, ex.x_p) };
        if !(x > lo && x < hi) {
            return false;
        }
        for g in &mut self.sets {
            g.before = (g.x, g.y, g.jumps);
            g.slip = 0.0;
        }
        let f = f_now + m * (x - x_now);
        self.place_stuck(f, if x > x_now { 1.0 } else { -1.0 });
        let sig = self.sigma;
        let k_old = sig * self.q_k;
        let k_new = w - x;
        let r = sig * self.rate_k;
        self.set_contact(k_new, f, r);
        self.finish_step(held * (k_new - k_old), 0.0, 0.0);
        true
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
        // Element k does not move: the change of the stored energy is the gears'.
        let before = self.stored();
        let jumps: Vec<u64> = self.sets.iter().map(|g| g.jumps).collect();
        self.release_grasps(&path.paths, path.verts.last().unwrap().1);
        let after_path = self.combined();
        let v = &after_path.verts;
        let k = v.windows(2).position(|w| w[1].0 >= x_hold).unwrap_or(v.len().saturating_sub(2));
        let (a, b) = (&v[k], &v[(k + 1).min(v.len() - 1)]);
        let t = if b.0 > a.0 { ((x_hold - a.0) / (b.0 - a.0)).clamp(0.0, 1.0) } else { 1.0 };
        self.place(&after_path.paths, a, b, t);
        let released = (before - self.stored()).max(0.0);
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
        if touching && self.acts_on(other) && self.p.k_k * k + self.p.beta_k * other * qd > 0.0 {
            self.sigma = other;
        } else {
            self.free = true;
        }
        self.s = 0.0;
        self.rate_k = -self.p.k_k * self.q_k / self.p.beta_k;
        // Back at rest: the law runs in here, at the event (its stored energy is zero).
        self.run_in(true);
    }

    /// Out of contact from input `q` moving at `qd` for at most `rest` seconds: element
    /// k relaxes under no force, `q_k(s) = q_k·e^(−s·k_k/β_k)`, until one side's bodies
    /// meet it (`σ·(q − q_k) − δ/2` reaching that side's rest X). Returns the time spent.
    fn drift(&mut self, q: f64, qd: f64, rest: f64, viscous: &mut f64) -> f64 {
        let (kk, beta, half_gap, qk0) = (self.p.k_k, self.p.beta_k, 0.5 * self.p.gap, self.q_k);
        let mu = kk / beta;
        let mut hit: Option<(f64, f64)> = None;
        for sigma in [1.0, -1.0] {
            if !self.acts_on(sigma) {
                continue;
            }
            let rest_x = self.rest_x(sigma);
            let g = |s: f64| sigma * (q + qd * s - qk0 * (-mu * s).exp()) - half_gap - rest_x;
            let dg = |s: f64| sigma * (qd + mu * qk0 * (-mu * s).exp());
            let g3 = |s: f64| {
                let e = qk0 * (-mu * s).exp();
                (sigma * (q + qd * s - e) - half_gap - rest_x, sigma * (qd + mu * e), -sigma * mu * mu * e)
            };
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
                let s = crossing(g3, end, end);
                if hit.is_none_or(|(h, _)| s < h) {
                    hit = Some((s, sigma));
                }
            } else if let Some(t) = turn.filter(|&t| g(0.0) >= 0.0 && g(t) < 0.0 && g(rest) >= 0.0) {
                // Touching as the bodies part (g(0) is rounding at the rest point): g dips
                // below 0 and comes back within the step; the contact is where it does.
                let s = t + crossing(|s| g3(t + s), rest - t, rest - t);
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
