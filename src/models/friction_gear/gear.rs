//! One elasto-friction gear: its characteristic, its admissible paths from a state,
//! and its energy (chapter 2).
//!
//! State: compression `x ∈ [0, Δ]` and wedge slip position `y`; the gear's force is
//! `F = k_b·(x − y)` (the stuck line `S_bc` of (2.2), slope `k_b`). The slip position
//! moves only when `F` would leave the dead zone `[S_u(x), S_l(x)]` of (2.1).

use super::curve::{eval_vertices, Curve};

/// Kind of a piece of a gear's path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Piece {
    /// Wedges stuck at slip position y: F = k_b·(x − y).
    Stuck(f64),
    /// Sliding inwards on S_l.
    Loading,
    /// Sliding outwards on S_u.
    Unloading,
}

/// How a path ends beyond its last vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum End {
    /// Stroke used up: the gear is solid, the force may rise at x = Δ.
    Closure,
    /// (2.9) second condition: the wedges were grasped at the junction x and release:
    /// their friction falls at once to the level f = S_l,j+1 that ends the descending
    /// segment, and the gear slides on at that level (as far as the series allows).
    Jump { x: f64, f: f64 },
    /// Back at rest (x = 0, F = 0): beyond it the force changes sign.
    Rest,
}

/// A monotone path of the gear from its state: vertices (x, F), the kind of each
/// piece between them, and what lies beyond the last vertex.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    pub v: Vec<(f64, f64)>,
    pub pieces: Vec<Piece>,
    pub end: End,
}

/// A gear's characteristic and transition stiffness.
#[derive(Clone, Debug, PartialEq)]
pub struct GearLaw {
    /// Loading branch S_l (2.7) or (2.9).
    pub loading: Curve,
    /// Unloading branch S_u: (1 − η)·S_l (2.6) or its own table (2.10), made
    /// non-decreasing (its lower envelope): on the way back the wedges slide smoothly.
    pub unloading: Curve,
    /// Transition stiffness k_b (k_bc for rubber-metal gears).
    pub k_b: f64,
    /// Energy tables in the slip coordinate: breakpoints y and the integrals of the
    /// spring part P = (F_l + F_u)/2 and the friction part R = (F_l − F_u)/2 from y = 0.
    ys: Vec<f64>,
    /// Per interval [ys_i, ys_i+1]: (∫ from 0 to ys_i, value at ys_i, slope) of P and of R.
    p_lin: Vec<(f64, f64, f64)>,
    r_lin: Vec<(f64, f64, f64)>,
    /// One branch both ways (a spring part: no dead zone, no friction).
    elastic: bool,
}

/// Lower non-decreasing envelope of a curve: min over x' ≥ x of S(x').
fn lower_envelope(c: &Curve) -> Curve {
    let p = c.points();
    let mut out: Vec<(f64, f64)> = vec![*p.last().unwrap_or(&(0.0, 0.0))];
    let mut level = out[0].1;
    for w in p.windows(2).rev() {
        let (a, b) = (w[0], w[1]);
        // Walking leftwards from b to a; `level` is the running minimum.
        if a.1 <= level {
            if b.1 > level {
                // The segment crosses the running minimum: a flat piece until it does.
                let xc = a.0 + (level - a.1) / (b.1 - a.1) * (b.0 - a.0);
                if xc < out.last().unwrap().0 {
                    out.push((xc, level));
                }
            }
            out.push(a);
            level = a.1;
        } else if a.0 == 0.0 {
            out.push((0.0, level));
        }
    }
    if out.last().unwrap().0 != 0.0 {
        out.push((0.0, level));
    }
    out.reverse();
    out.dedup_by(|b, a| b.0 == a.0);
    Curve::new(out).expect("the envelope of a valid curve is valid")
}

impl GearLaw {
    /// Builds and checks a gear: slopes below k_b, S_u ≤ S_l, one stroke.
    pub fn new(loading: Curve, unloading: Curve, k_b: f64) -> Result<GearLaw, String> {
        if unloading.stroke() != loading.stroke() {
            return Err(format!(
                "the unloading branch ends at {} m but the loading branch at {} m (the stroke)",
                unloading.stroke(),
                loading.stroke()
            ));
        }
        let unloading = lower_envelope(&unloading);
        for (name, c) in [("loading", &loading), ("unloading", &unloading)] {
            for w in c.points().windows(2) {
                let slope = (w[1].1 - w[0].1) / (w[1].0 - w[0].0);
                if slope >= k_b {
                    return Err(format!(
                        "k_b = {k_b} N/m: must exceed the {name} branch's slope {slope:.6e} N/m between x = {} and {} m",
                        w[0].0, w[1].0
                    ));
                }
            }
        }
        for &(x, f) in unloading.points() {
            if f > loading.eval(x) * (1.0 + 1e-12) {
                return Err(format!("the unloading branch ({f} N) lies above the loading branch ({} N) at x = {x} m", loading.eval(x)));
            }
        }
        // Loading threshold in y as the paths use it: a descending segment is its
        // release (a drop at x_j) followed by the level S_l,j+1.
        let mut fl_y = vec![];
        for (i, &(x, f)) in loading.points().iter().enumerate() {
            if let Some(&(_, f_next)) = loading.points().get(i + 1) {
                if f_next < f {
                    fl_y.push((x - f / k_b, f));
                    fl_y.push((x - f_next / k_b, f_next));
                    continue;
                }
            }
            fl_y.push((x - f / k_b, f));
        }
        let fu_y = unloading.in_slip_coordinate(k_b);
        let top = loading.stroke() * 2.0;
        let mut ys: Vec<f64> = fl_y.iter().chain(fu_y.iter()).map(|p| p.0).filter(|&y| y > 0.0 && y < top).collect();
        ys.push(0.0);
        ys.push(top);
        ys.sort_by(|a, b| a.partial_cmp(b).unwrap());
        ys.dedup();
        let (mut p_lin, mut r_lin) = (Vec::new(), Vec::new());
        let (mut cum_p, mut cum_r) = (0.0, 0.0);
        for w in ys.windows(2) {
            let (l0, l1) = (eval_vertices(&fl_y, w[0]), eval_vertices(&fl_y, w[1]));
            let (u0, u1) = (eval_vertices(&fu_y, w[0]), eval_vertices(&fu_y, w[1]));
            if l0 < u0 * (1.0 - 1e-12) {
                return Err(format!("the unloading threshold exceeds the loading threshold at slip y = {} m", w[0]));
            }
            let dy = w[1] - w[0];
            let (p0, p1, r0, r1) = (0.5 * (l0 + u0), 0.5 * (l1 + u1), 0.5 * (l0 - u0), 0.5 * (l1 - u1));
            p_lin.push((cum_p, p0, (p1 - p0) / dy));
            r_lin.push((cum_r, r0, (r1 - r0) / dy));
            cum_p += 0.5 * (p0 + p1) * dy;
            cum_r += 0.5 * (r0 + r1) * dy;
        }
        let elastic = loading == unloading;
        Ok(GearLaw { loading, unloading, k_b, ys, p_lin, r_lin, elastic })
    }

    /// One branch both ways: the gear moves on it, never sticks (a spring part).
    pub fn is_elastic(&self) -> bool {
        self.elastic
    }

    /// For an elastic gear: the force where its rest line F = k_b·x meets the branch;
    /// below it the gear sits on the rest line (y = 0), at and above it on the branch.
    pub fn elastic_entry(&self) -> f64 {
        let p = self.loading.points();
        for w in p.windows(2) {
            let ((xa, fa), (xb, fb)) = (w[0], w[1]);
            let m = (fb - fa) / (xb - xa);
            let x = (fa - m * xa) / (self.k_b - m);
            if x <= xb {
                return self.k_b * x.max(xa);
            }
        }
        let (xs, fs) = p[p.len() - 1];
        fs.min(self.k_b * xs)
    }

    /// For an elastic gear at force `f` moving the way `dir` (+1: up): the piece of its
    /// branch it moves on, as (slope, force at the far end of the piece, the entry
    /// force for the first piece going down); None where that piece is flat or the gear
    /// is not on its branch (on its rest line it sticks like any gear).
    pub fn elastic_piece(&self, f: f64, dir: f64) -> Option<(f64, f64)> {
        let entry = self.elastic_entry();
        if f < entry || (f == entry && dir < 0.0) {
            return None;
        }
        let p = self.loading.points();
        let j = p.windows(2).position(|w| if dir > 0.0 { f >= w[0].1 && f < w[1].1 } else { f > w[0].1 && f <= w[1].1 })?;
        let ((xa, fa), (xb, fb)) = (p[j], p[j + 1]);
        let m = (fb - fa) / (xb - xa);
        let far = if dir > 0.0 {
            fb
        } else if j == 0 {
            entry
        } else {
            fa
        };
        (m > 0.0).then_some((m, far))
    }

    /// For an elastic gear: its compression at force `f` on the branch, within the
    /// branch's force range: the leftmost place with that force moving up (`dir` > 0),
    /// the rightmost moving down (they differ only across a flat).
    pub fn elastic_compression(&self, f: f64, dir: f64) -> f64 {
        let p = self.loading.points();
        let j = if dir > 0.0 {
            p.windows(2).position(|w| f <= w[1].1).unwrap_or(p.len() - 2)
        } else {
            p.windows(2).rposition(|w| f >= w[0].1).unwrap_or(0)
        };
        let ((xa, fa), (xb, fb)) = (p[j], p[j + 1]);
        if fb > fa {
            (xa + (f - fa) / (fb - fa) * (xb - xa)).clamp(xa, xb)
        } else if dir > 0.0 {
            xa
        } else {
            xb
        }
    }

    /// The stroke Δ.
    pub fn stroke(&self) -> f64 {
        self.loading.stroke()
    }

    /// Integral from 0 to y of a function that is linear on each interval of `ys`.
    fn integral(&self, lin: &[(f64, f64, f64)], y: f64) -> f64 {
        let y = y.clamp(0.0, *self.ys.last().unwrap());
        let i = self.ys.partition_point(|&v| v <= y).saturating_sub(1).min(lin.len() - 1);
        let (cum, f0, m) = lin[i];
        let d = y - self.ys[i];
        cum + f0 * d + 0.5 * m * d * d
    }

    /// Energy stored in the gear at slip y with force F: ∫₀^y P dy + F²/2k_b.
    pub fn stored_energy(&self, y: f64, f: f64) -> f64 {
        self.integral(&self.p_lin, y) + f * f / (2.0 * self.k_b)
    }

    /// Friction work when the slip position moves from y0 to y1: |∫R dy| (R ≥ 0).
    pub fn friction_work(&self, y0: f64, y1: f64) -> f64 {
        if y0 == y1 {
            return 0.0;
        }
        // Within one interval (nearly every step): the trapezoid of the linear R, with
        // one search.
        let top = *self.ys.last().unwrap();
        let (a, b) = (y0.clamp(0.0, top), y1.clamp(0.0, top));
        let i = self.ys.partition_point(|&v| v <= a).saturating_sub(1).min(self.r_lin.len() - 1);
        if b >= self.ys[i] && b <= self.ys[i + 1] {
            let (_, r0, m) = self.r_lin[i];
            let (ra, rb) = (r0 + m * (a - self.ys[i]), r0 + m * (b - self.ys[i]));
            return (0.5 * (ra + rb) * (b - a)).abs();
        }
        (self.integral(&self.r_lin, y1) - self.integral(&self.r_lin, y0)).abs()
    }

    /// Walks the path with increasing force from state (x, y), handing each piece
    /// `(start, end, kind)` to `visit` until it returns true (then `None`), or to the
    /// end of the path (then what lies beyond it).
    pub fn walk_up(&self, x: f64, y: f64, mut visit: impl FnMut((f64, f64), (f64, f64), Piece) -> bool) -> Option<End> {
        let kb = self.k_b;
        let p = self.loading.points();
        let last = p.len() - 2;
        let mut at = (x, kb * (x - y));
        let mut step = |to: (f64, f64), piece: Piece, at: &mut (f64, f64)| {
            let stop = visit(*at, to, piece);
            *at = to;
            stop
        };
        // Stuck line until it meets S_l. Inside a descending segment the threshold is
        // the level after the release, S_l,j+1: the gear only grasps again when it
        // arrives at the junction x_j sliding on S_l, never by sticking in between.
        let mut j = self.loading.segment(x);
        // A gear that ended a step exactly on a grasp junction, still carrying the
        // junction's force, arrived there sliding: it lets go now, as it would have had
        // the step gone on (otherwise the drop would pass as sliding, and its energy
        // would escape the release's balance).
        let (xj, fj) = p[j];
        if p[j + 1].1 < fj && (x - xj).abs() <= 1e-12 * xj && kb * (x - y) >= fj * (1.0 - 1e-12) {
            return Some(End::Jump { x: xj, f: p[j + 1].1 });
        }
        loop {
            let ((xa, fa), (xb, fb)) = (p[j], p[j + 1]);
            if kb * (xb - y) >= fb {
                let (xc, flat) = if fb < fa {
                    (y + fb / kb, true)
                } else {
                    let m = (fb - fa) / (xb - xa);
                    ((kb * y + fa - m * xa) / (kb - m), false)
                };
                let xc = xc.clamp(xa.max(x), xb);
                if step((xc, kb * (xc - y)), Piece::Stuck(y), &mut at) {
                    return None;
                }
                if flat {
                    if at.0 < xb && step((xb, fb), Piece::Loading, &mut at) {
                        return None;
                    }
                    if j == last {
                        return Some(End::Closure);
                    }
                    j += 1;
                }
                break;
            }
            if j == last {
                return if step((xb, kb * (xb - y)), Piece::Stuck(y), &mut at) { None } else { Some(End::Closure) };
            }
            j += 1;
        }
        // Along S_l to the stroke, or to the start of a descending segment.
        loop {
            let (xb, fb) = p[j + 1];
            if at.0 < xb && step((xb, fb), Piece::Loading, &mut at) {
                return None;
            }
            if j == last {
                return Some(End::Closure);
            }
            j += 1;
            if p[j + 1].1 < p[j].1 {
                return Some(End::Jump { x: p[j].0, f: p[j + 1].1 });
            }
        }
    }

    /// Walks the path with decreasing force from state (x, y): the stuck line down to
    /// S_u, along S_u until the wedges are back on their stop (y = 0), then the elastic
    /// rest line to the origin. As [`GearLaw::walk_up`].
    pub fn walk_down(&self, x: f64, y: f64, mut visit: impl FnMut((f64, f64), (f64, f64), Piece) -> bool) -> Option<End> {
        let kb = self.k_b;
        let p = self.unloading.points();
        let mut at = (x, kb * (x - y));
        let mut step = |to: (f64, f64), piece: Piece, at: &mut (f64, f64)| {
            let stop = visit(*at, to, piece);
            *at = to;
            stop
        };
        if y > 0.0 {
            let mut j = self.unloading.segment(x);
            // Stuck line down-left until it meets S_u (it does before F = 0, at x = y).
            loop {
                let ((xa, fa), (xb, fb)) = (p[j], p[j + 1]);
                if kb * (xa - y) <= fa || j == 0 {
                    let m = (fb - fa) / (xb - xa);
                    let xc = ((kb * y + fa - m * xa) / (kb - m)).clamp(xa, x.min(xb));
                    if step((xc, kb * (xc - y)), Piece::Stuck(y), &mut at) {
                        return None;
                    }
                    break;
                }
                j -= 1;
            }
            // Along S_u leftwards until y = x − S_u(x)/k_b reaches 0.
            loop {
                let ((xa, fa), (xb, fb)) = (p[j], p[j + 1]);
                let m = (fb - fa) / (xb - xa);
                let xr = (fa - m * xa) / (kb - m);
                if xr >= xa {
                    if xr < at.0 && step((xr, fa + m * (xr - xa)), Piece::Unloading, &mut at) {
                        return None;
                    }
                    break;
                }
                if xa < at.0 && step((xa, fa), Piece::Unloading, &mut at) {
                    return None;
                }
                if j == 0 {
                    break;
                }
                j -= 1;
            }
        }
        if at.0 > 0.0 && step((0.0, 0.0), Piece::Stuck(0.0), &mut at) {
            return None;
        }
        Some(End::Rest)
    }

    /// The whole path from (x, y), up or down, as vertices (for tests and plots).
    pub fn path(&self, x: f64, y: f64, up: bool) -> Path {
        let mut v = vec![(x, self.k_b * (x - y))];
        let mut pieces = vec![];
        let collect = |_: (f64, f64), b: (f64, f64), piece: Piece| {
            v.push(b);
            pieces.push(piece);
            false
        };
        let end = if up { self.walk_up(x, y, collect) } else { self.walk_down(x, y, collect) };
        Path { v, pieces, end: end.unwrap_or(End::Rest) }
    }
}
