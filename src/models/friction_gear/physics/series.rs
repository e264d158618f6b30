//! Solving the series condition (2.11) exactly: each gear set's piecewise-linear path,
//! element k's plastic part, and the crossing with the series line.

use super::*;

/// The plastic part of element k as one more element in series: rigid below the
/// current yield force S_s* = S_s + H·δ_s, flowing with dδ_s = dF/H above it, never back;
/// H = k_k·k_ks/(k_k − k_ks) makes the elastic-plastic chain's slope k_ks.
fn plastic_path(yield_force: f64, h: f64, residual: f64) -> GearPath {
    let far = 1e13;
    let x_far = if h > 0.0 { residual + (far - yield_force) / h } else { residual + 1e3 };
    let f_far = if h > 0.0 { far } else { yield_force };
    if yield_force <= 0.0 {
        // The elastic range moved past the origin (Bauschinger): it yields at once.
        return GearPath { v: vec![(residual, 0.0), (x_far, f_far)], pieces: vec![Piece::Loading], end: End::Closure };
    }
    GearPath {
        v: vec![(residual, 0.0), (residual, yield_force), (x_far, f_far)],
        pieces: vec![Piece::Stuck(residual), Piece::Loading],
        end: End::Closure,
    }
}

/// Puts one gear set at `x` on `piece` of its path, its wedges carrying `f` there: the
/// slip position and branch that piece means (at rest: the gap).
fn put_on(g: &mut GearState, piece: Piece, x: f64, f: f64, kb: f64) {
    let (y, branch) = match piece {
        Piece::Stuck(y) => (y, Branch::Stuck),
        Piece::Loading => ((x - f / kb).max(0.0), Branch::Loading),
        Piece::Unloading => ((x - f / kb).max(0.0), Branch::Unloading),
    };
    (g.x, g.y) = (x, y);
    g.branch = if f == 0.0 && x == 0.0 { Branch::Gap } else { branch };
}

/// Puts one gear set at its closure, reached on `last` (stuck: its slip stays; sliding:
/// the slip at the loading line's end).
fn put_closed(g: &mut GearState, law: &GearLaw, last: Piece) {
    let d = law.stroke();
    g.y = match last {
        Piece::Stuck(y) => y,
        _ => d - law.loading.eval(d) / law.k_b,
    };
    g.x = d;
    g.branch = Branch::Closed;
}

/// Rounding leaves the gears' shared levels (the common force of their states, a flat
/// both sit on) a few ulps apart from path to path; snapped to one value, so that a flat
/// of one gear is flat at the level the other gears see.
fn snap_levels(paths: &mut [GearPath]) {
    let mut all: Vec<f64> = paths.iter().flat_map(|p| p.v.iter().map(|v| v.1)).collect();
    all.sort_by(f64::total_cmp);
    let mut reps: Vec<f64> = vec![];
    for f in all {
        if reps.last().is_none_or(|&r| f - r > 1e-9 * r.abs().max(1.0)) {
            reps.push(f);
        }
    }
    for p in paths {
        for v in &mut p.v {
            let i = reps.partition_point(|&r| r <= v.1).saturating_sub(1);
            if (v.1 - reps[i]).abs() <= 1e-9 * reps[i].abs().max(1.0) {
                v.1 = reps[i];
            }
        }
    }
}

/// Rounding leaves pieces of no length where a gear sits on a junction (a stuck line
/// meeting its branch a few ulps on): merged, so that no step walks them.
fn dedup_vertices(verts: &mut Vec<(f64, f64, Vec<f64>)>) {
    verts.dedup_by(|b, a| (b.0 - a.0).abs() <= 1e-14 * a.0.abs().max(1e-3) && (b.1 - a.1).abs() <= 1e-12 * a.1.abs().max(1.0));
}

/// The coupling's path from its state: each gear set's path (and element k's plastic
/// part), and their sum X(F) = Σ a_i x_i(F) over increasing force, each vertex with
/// every path's compression.
#[derive(Clone, Debug)]
pub(super) struct Combined {
    pub paths: Vec<GearPath>,
    /// (X, F, each path's compression), F non-decreasing; a flat has two vertices at one
    /// force, a vertical piece (closure, a rigid plastic part) two at one X.
    pub verts: Vec<(f64, f64, Vec<f64>)>,
    /// The path ends in a grasp release at the last vertex's force (otherwise in
    /// closure: X stays, the force may rise).
    pub jump_at_top: bool,
}

impl Coupling {
    /// The coupling's [`Combined`] path from its state.
    pub(super) fn combined(&self) -> Combined {
        let mut paths = self.paths();
        if let Some(pl) = &self.p.plastic {
            let (yield_force, h) = self.yield_force(pl);
            paths.push(plastic_path(yield_force, h, self.residual[self.side()]));
        }
        if paths.len() == 1 {
            // One gear set: its own path, scaled by its count (already snapped in itself).
            let a = self.p.gears[0].count;
            let mut verts: Vec<(f64, f64, Vec<f64>)> = paths[0].v.iter().map(|&(x, f)| (a * x, f, vec![x])).collect();
            dedup_vertices(&mut verts);
            let jump_at_top = matches!(paths[0].end, End::Jump { .. });
            return Combined { paths, verts, jump_at_top };
        }
        snap_levels(&mut paths);
        let count = |i: usize| self.p.gears.get(i).map_or(1.0, |g| g.count);
        // The lowest force at which a gear lets go of a grasp (2.9).
        let cap = paths.iter().filter(|p| matches!(p.end, End::Jump { .. })).map(|p| p.v.last().unwrap().1).fold(f64::INFINITY, f64::min);
        // Force levels where some gear's path turns.
        let mut levels: Vec<f64> = paths.iter().flat_map(|p| p.v.iter().map(|v| v.1)).filter(|&f| f > 0.0 && f <= cap).collect();
        levels.push(0.0);
        levels.sort_by(f64::total_cmp);
        levels.dedup();
        let mut verts: Vec<(f64, f64, Vec<f64>)> = vec![];
        for &f in &levels {
            let spots: Option<Vec<(f64, f64)>> = paths.iter().map(|p| p.at(f).map(|(l, h, _)| (l, h))).collect();
            let Some(spots) = spots else { break };
            let sum = |pick: fn(&(f64, f64)) -> f64| -> f64 { spots.iter().enumerate().map(|(i, s)| count(i) * pick(s)).sum() };
            let (lo, hi) = (sum(|s| s.0), sum(|s| s.1));
            verts.push((lo, f, spots.iter().map(|s| s.0).collect()));
            if hi != lo {
                verts.push((hi, f, spots.iter().map(|s| s.1).collect()));
            }
        }
        dedup_vertices(&mut verts);
        let jump_at_top = cap.is_finite() && verts.last().is_some_and(|v| v.1 >= cap);
        Combined { paths, verts, jump_at_top }
    }

    /// (2.9): the weakest grasps give at force `cap`: those gears jump to their next
    /// junction's level.
    pub(super) fn release_grasps(&mut self, paths: &[GearPath], cap: f64) {
        for ((p, set), g) in paths.iter().zip(&self.p.gears).zip(self.sets.iter_mut()) {
            if let End::Jump { x, f } = p.end {
                if p.v.last().unwrap().1 <= cap {
                    g.x = x;
                    g.y = x - f / set.law.k_b;
                    g.jumps += 1;
                }
            }
        }
    }

    /// Each gear set's response over all forces from its state.
    pub(super) fn paths(&self) -> Vec<GearPath> {
        self.paths_from(0)
    }

    /// [`Coupling::paths`] of the sets from `first` on.
    fn paths_from(&self, first: usize) -> Vec<GearPath> {
        self.p
            .gears
            .iter()
            .zip(&self.sets)
            .skip(first)
            .map(|(set, g)| {
                let mut v = vec![(g.x, set.law.k_b * (g.x - g.y))];
                let mut pieces = vec![];
                set.law.walk_down(g.x, g.y, |_, b, piece| {
                    v.push(b);
                    pieces.push(piece);
                    false
                });
                v.reverse();
                pieces.reverse();
                let end = set.law.walk_up(g.x, g.y, |_, b, piece| {
                    v.push(b);
                    pieces.push(piece);
                    false
                });
                // Rounding puts vertices a hair off the levels they share (a gear sitting on
                // a flat branch): snap them, and keep the path monotone.
                for k in 1..v.len() {
                    let (x0, f0) = v[k - 1];
                    let (x1, f1) = &mut v[k];
                    if (*f1 - f0).abs() <= 1e-9 * f0.abs().max(1.0) || *f1 < f0 {
                        *f1 = f0;
                    }
                    *x1 = x1.max(x0);
                }
                // A piece of no length left by that rounding (a stuck line meeting a flat
                // branch an ulp on) would pass for the flat's kind: dropped.
                let mut k = 1;
                while k < v.len() && v.len() > 2 {
                    let (a, b) = (v[k - 1], v[k]);
                    if b.1 == a.1 && b.0 - a.0 <= 1e-14 * a.0.abs().max(1e-3) {
                        v.remove(k);
                        pieces.remove(k - 1);
                    } else {
                        k += 1;
                    }
                }
                GearPath { v, pieces, end: end.unwrap_or(End::Closure) }
            })
            .collect()
    }

    /// Exact series solution (2.11) in the σ frame; false when the force would change
    /// sign (all gears are back at rest and must load from the other side). Each gear's
    /// compression is a non-decreasing function of the common force, so is their sum
    /// X(F), while the series line gives a decreasing F(X): one crossing, found piece by
    /// piece. Grasp releases move a gear on the way.
    pub(super) fn solve(&mut self, line: &Series) -> bool {
        if self.sets.len() == 1 && self.p.plastic.is_none() && line.boost.is_none_or(|b| b.additive()) {
            return self.solve_one(line);
        }
        if let Some(b) = line.boost {
            if let Some(done) = self.solve_boosted(line, b) {
                return done;
            }
        }
        loop {
            let Combined { paths, verts, jump_at_top } = self.combined();
            if line.force(verts[0].0) < 0.0 {
                return false;
            }
            let crossing = verts.windows(2).find_map(|w| {
                let ((xa, fa, _), (xb, fb, _)) = (&w[0], &w[1]);
                let (xa, fa, xb, fb) = (*xa, *fa, *xb, *fb);
                if line.force(xb) > fb {
                    return None;
                }
                // Position along the piece: by compression where it moves, by force where
                // it is vertical (a gear at closure or at its stop).
                let t = if xb != xa {
                    let m = (fb - fa) / (xb - xa);
                    let x = ((line.kk * line.w - line.c - fa + m * xa) / (m + line.kk)).clamp(xa, xb);
                    (x - xa) / (xb - xa)
                } else {
                    ((line.force(xa) - fa) / (fb - fa)).clamp(0.0, 1.0)
                };
                Some((w[0].clone(), w[1].clone(), t))
            });
            if let Some((a, b, t)) = crossing {
                self.place(&paths, &a, &b, t);
                return true;
            }
            let (x_end, f_end, xs_end) = verts.last().unwrap().clone();
            if jump_at_top {
                self.release_grasps(&paths, f_end);
                continue;
            }
            // Every gear closed: only element k deforms further.
            let f = line.force(x_end).max(f_end);
            let end = (x_end, f_end, xs_end);
            self.place(&paths, &end, &(x_end, f, end.2.clone()), 1.0);
            return true;
        }
    }

    /// [`Coupling::solve`] for one gear set (the common case), walking only the path
    /// in the direction of motion and stopping at the crossing: the same result
    /// without building the whole response (a test checks both agree).
    pub(super) fn solve_one(&mut self, line: &Series) -> bool {
        let set = &self.p.gears[0];
        let (law, a, kb) = (&set.law, set.count, set.law.k_b);
        let g = &mut self.sets[0];
        loop {
            let up = line.force(a * g.x) >= kb * (g.x - g.y);
            let mut found = None;
            let mut last_piece = Piece::Stuck(g.y);
            // While the gear loads, its booster takes part of the common force: the
            // friction unit carries the line's force less the booster's.
            let boost = line.boost.filter(|_| up);
            let carried = |x: f64| line.force(a * x) - boost.map_or(0.0, |b| b.force(x, 0.0));
            let visit = |(xa, fa): (f64, f64), (xb, fb): (f64, f64), piece| {
                last_piece = piece;
                let beyond = if up { carried(xb) > fb } else { line.force(a * xb) < fb };
                if !beyond {
                    let x = if xb == xa {
                        xa
                    } else {
                        let m = (fb - fa) / (xb - xa);
                        let free = line.kk * line.w - line.c - fa + m * xa;
                        let x = match boost {
                            // A + Mx + β'(x − x₀)² = free on the piece (the booster's
                            // quadratic while its valve is shut, a constant once open).
                            Some(b) if b.beta_dt2.is_finite() => {
                                let slope = m + a * line.kk;
                                let z = crate::numeric::stable_root(b.beta_dt2, slope, free - slope * b.from);
                                if b.beta_dt2 * z * z <= b.valve {
                                    b.from + z
                                } else {
                                    (free - b.valve) / slope
                                }
                            }
                            // In no time: held up to the valve, then the valve's force.
                            Some(b) if b.valve.is_finite() => (free - b.valve) / (m + a * line.kk),
                            Some(b) => b.from,
                            None => free / (m + a * line.kk),
                        };
                        if up {
                            x.clamp(xa, xb)
                        } else {
                            x.clamp(xb, xa)
                        }
                    };
                    let f = if xb == xa { fb } else { fa + (fb - fa) / (xb - xa) * (x - xa) };
                    found = Some((x, f, piece));
                }
                found.is_some()
            };
            let end = if up { law.walk_up(g.x, g.y, visit) } else { law.walk_down(g.x, g.y, visit) };
            if let Some((x, f, piece)) = found {
                put_on(g, piece, x, f, kb);
                return true;
            }
            match end.unwrap_or(End::Rest) {
                End::Closure => {
                    put_closed(g, law, last_piece);
                    return true;
                }
                End::Jump { x, f } => {
                    // The wedges let go (2.9): at the grasp junction their threshold is
                    // now the post-release level; the next pass slides the gear on at
                    // it. The energy this releases is counted by the caller's balance.
                    g.x = x;
                    g.y = x - f / kb;
                    g.jumps += 1;
                }
                End::Rest => return false,
            }
        }
    }

    /// [`Coupling::solve`] while the first set's booster acts (the force rises, so that
    /// set compresses): its compression x₀ is the unknown. Its force, its path's at x₀
    /// plus the booster's, rises with x₀; the other paths (and element k's plastic part)
    /// answer that force with their compressions, and the series line's force at the sum
    /// falls as x₀ grows: one crossing, found by bisection on x₀ (the booster's quadratic
    /// makes the first set's path curved in F, so the pieces of [`Combined`] do not
    /// hold). Grasp releases on the way, as in `solve`. None when the force does not
    /// rise: the booster is idle and `solve`'s paths hold.
    fn solve_boosted(&mut self, line: &Series, boost: Boost) -> Option<bool> {
        loop {
            // The first set's own path is walked below; in its place a stand-in, so that
            // the others keep their indices (its placement is overwritten).
            let stand_in = GearPath { v: vec![(self.sets[0].x, 0.0)], pieces: vec![], end: End::Closure };
            let mut paths = vec![stand_in];
            paths.extend(self.paths_from(1));
            if let Some(pl) = &self.p.plastic {
                let (yield_force, h) = self.yield_force(pl);
                paths.push(plastic_path(yield_force, h, self.residual[self.side()]));
            }
            // The others' shared levels as one (their flats at one level each).
            snap_levels(&mut paths[1..]);
            let counts: Vec<f64> = self.p.gears.iter().map(|g| g.count).collect();
            let count = |i: usize| counts.get(i).copied().unwrap_or(1.0);
            let law = &self.p.gears[0].law;
            let kb = law.k_b;
            let (x_start, y_start) = (self.sets[0].x, self.sets[0].y);
            // The first set's path up from its state.
            let mut up = vec![(x_start, kb * (x_start - y_start))];
            let mut kinds = vec![];
            let end = law.walk_up(x_start, y_start, |_, b, piece| {
                up.push(b);
                kinds.push(piece);
                false
            });
            if kinds.is_empty() {
                // No piece up (at a grasp junction that lets go at once): a piece of no
                // length, so that its end is reached at once.
                kinds.push(Piece::Stuck(y_start));
                up.push(up[0]);
            }
            // Its friction unit's force at x on that path, and the piece it is on.
            let friction_at = |x: f64| -> (f64, Option<Piece>) {
                for (w, &piece) in up.windows(2).zip(&kinds) {
                    if x <= w[1].0 {
                        let f = if w[1].0 > w[0].0 { w[0].1 + (w[1].1 - w[0].1) * (x - w[0].0) / (w[1].0 - w[0].0) } else { w[0].1 };
                        return (f, Some(piece));
                    }
                }
                (up.last().unwrap().1, None)
            };
            let force_at = |x: f64| {
                let f = friction_at(x).0;
                f + boost.force(x, f)
            };
            // The others' compressions at a force (the least where one sits on a flat);
            // None beyond a grasp release.
            let others = |f: f64| -> Option<f64> { paths[1..].iter().enumerate().map(|(j, p)| p.at(f).map(|s| count(j + 1) * s.0)).sum() };
            let cap = paths[1..]
                .iter()
                .filter(|p| matches!(p.end, End::Jump { .. }))
                .map(|p| p.v.last().unwrap().1)
                .fold(f64::INFINITY, f64::min);
            // The levels of the others' flats (a post-release slide, a plastic part without
            // hardening): the residuals jump there, and a crossing in the jump sits on the
            // flat at its level exactly, the flat taking what the line asks for.
            let flats: Vec<f64> =
                paths[1..].iter().flat_map(|p| p.v.windows(2).filter(|w| w[0].1 == w[1].1 && w[1].0 > w[0].0).map(|w| w[0].1)).collect();
            let on_flat = |f: f64| flats.iter().copied().find(|&l| (f - l).abs() <= 1e-9 * l.abs().max(1.0));
            let a0 = count(0);
            // The series line's force over `f` with the first set at x and the others at f.
            let line_excess = |x: f64, f: f64| others(f).map_or(f64::NEG_INFINITY, |o| line.force(a0 * x + o) - f);
            // The same with the first set's own force at x.
            let excess = |x: f64| line_excess(x, force_at(x));
            // The common force with the first set held at x, from `f_low` up to `f_max`
            // (None: beyond another set's grasp, which lets go first).
            let held_at = |x: f64, f_low: f64, f_max: f64| -> Option<f64> {
                let f_high = others(f_low).map_or(f_low, |o| line.force(a0 * x + o)).min(f_max);
                if line_excess(x, f_high) > 0.0 {
                    return None;
                }
                let f = bisect_falling(|f| line_excess(x, f), f_low, f_high);
                Some(on_flat(f).unwrap_or(f))
            };
            if excess(x_start) < 0.0 {
                return None;
            }
            if boost.rigid {
                // In no time the booster holds the gear up to its valve: the force first
                // rises with the gear where it is.
                let f_start = up[0].1;
                let f_held = (f_start + boost.valve).min(cap);
                if line_excess(x_start, f_held) <= 0.0 || !boost.valve.is_finite() {
                    let Some(f) = held_at(x_start, f_start, f_held) else {
                        self.release_grasps(&paths, cap);
                        continue;
                    };
                    let piece = kinds.first().copied();
                    self.place_boosted(&paths, line, (x_start, f, f_start), false, piece);
                    return Some(true);
                }
            }
            let x_top = up.last().unwrap().0;
            // How far the first set may go before another set's grasp lets go.
            let mut x_cap = x_top;
            if cap.is_finite() && force_at(x_top) > cap {
                let (mut lo, mut hi) = (x_start, x_top);
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if mid <= lo || mid >= hi {
                        break;
                    }
                    if force_at(mid) > cap {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                x_cap = lo;
            }
            if excess(x_cap) > 0.0 {
                if x_cap < x_top {
                    self.release_grasps(&paths, cap);
                    continue;
                }
                match end {
                    Some(End::Jump { x, f }) => {
                        // The first set's wedges let go (2.9), as in `solve_one`.
                        let g = &mut self.sets[0];
                        g.x = x;
                        g.y = x - f / kb;
                        g.jumps += 1;
                        continue;
                    }
                    _ => {
                        // The first set closes; the force rises on through the others.
                        let Some(f) = held_at(x_top, force_at(x_top), cap) else {
                            self.release_grasps(&paths, cap);
                            continue;
                        };
                        let last = kinds.last().copied();
                        self.place_boosted(&paths, line, (x_top, f, up.last().unwrap().1), true, last);
                        return Some(true);
                    }
                }
            }
            let mut x0 = bisect_falling(excess, x_start, x_cap);
            let mut f = force_at(x0);
            if let Some(level) = on_flat(f) {
                x0 = bisect_falling(|x| level - force_at(x), x_start, x_cap);
                f = level;
            }
            let (friction, piece) = friction_at(x0);
            self.place_boosted(&paths, line, (x0, f, friction), false, piece);
            return Some(true);
        }
    }

    /// Puts the first set at `x0` under the common force `f`, its friction unit carrying
    /// `friction` of it (`closed`: at closure, `piece` the last it closed on; else on
    /// `piece` of its path), and the other sets where the series line puts them at that
    /// force: their least compressions, and as much of the flats they sit on as the line
    /// asks for.
    fn place_boosted(&mut self, paths: &[GearPath], line: &Series, (x0, f, friction): (f64, f64, f64), closed: bool, piece: Option<Piece>) {
        let count = |i: usize| self.p.gears.get(i).map_or(1.0, |g| g.count);
        let mut extra = line.w - (f + line.c) / line.kk - count(0) * x0;
        let mut xs = vec![x0];
        for (j, p) in paths.iter().enumerate().skip(1) {
            let lo = p.at(f).map_or(p.v.last().unwrap().0, |s| s.0);
            extra -= count(j) * lo;
            xs.push(lo);
        }
        for (j, p) in paths.iter().enumerate().skip(1) {
            if extra <= 0.0 {
                break;
            }
            let (lo, hi, _) = p.at(f).unwrap_or((xs[j], xs[j], None));
            let t = (extra / count(j)).min(hi - lo).max(0.0);
            xs[j] += t;
            extra -= count(j) * t;
        }
        let total: f64 = xs.iter().enumerate().map(|(j, x)| count(j) * x).sum();
        let v = (total, f, xs);
        self.place(paths, &v, &v, 0.0);
        // The first set by its own path: its friction unit carries f less the booster's.
        let law = &self.p.gears[0].law;
        let piece = piece.unwrap_or(Piece::Loading);
        if closed {
            put_closed(&mut self.sets[0], law, piece);
        } else {
            // Its slip follows its friction unit's share of the force (at x₀ = 0 the
            // booster carries nothing, so that share is 0 exactly when f is).
            put_on(&mut self.sets[0], piece, x0, friction, law.k_b);
        }
    }

    /// Puts every gear at fraction `t` of the coupling's path piece from `a` to `b`
    /// (total compression, force, each gear's compression).
    pub(super) fn place(&mut self, paths: &[GearPath], a: &(f64, f64, Vec<f64>), b: &(f64, f64, Vec<f64>), t: f64) {
        let f = a.1 + t * (b.1 - a.1);
        if self.p.plastic.is_some() {
            // The plastic element is the last path: its compression is the residual.
            let i = paths.len() - 1;
            let side = self.side();
            self.residual[side] = self.residual[side].max(a.2[i] + t * (b.2[i] - a.2[i]));
        }
        let f_mid = 0.5 * (a.1 + b.1);
        for (i, ((p, set), g)) in paths.iter().zip(&self.p.gears).zip(self.sets.iter_mut()).enumerate() {
            let kb = set.law.k_b;
            let x = a.2[i] + t * (b.2[i] - a.2[i]);
            // The kind of the gear's piece on this stretch of the coupling's path.
            let piece = p.at(f_mid).and_then(|s| s.2);
            let y = match piece {
                Some(Piece::Stuck(y)) => y,
                Some(_) => (x - f / kb).max(0.0),
                None => {
                    // Beyond the end of a closure: the slip where the path reached the stroke.
                    let l = *p.v.last().unwrap();
                    (l.0 - l.1 / kb).max(0.0)
                }
            };
            let closed = x >= set.law.stroke() && f > kb * (x - y) * (1.0 + 1e-12) + 1e-9;
            g.x = x;
            g.y = y;
            g.branch = match piece {
                _ if closed => Branch::Closed,
                _ if f == 0.0 && x == 0.0 => Branch::Gap,
                Some(Piece::Loading) => Branch::Loading,
                Some(Piece::Unloading) => Branch::Unloading,
                _ => Branch::Stuck,
            };
        }
    }
}

/// Where a falling `g` (g(lo) ≥ 0 ≥ g(hi)) crosses zero, to 1e-6 of a newton or the
/// last bits of the argument: the Illinois step (`g` is a force residual, smooth on each
/// piece of the paths), and a halving of the bracket whenever two steps have not halved
/// it (a residual jumps where another set sits on a flat, and there regula falsi crawls).
fn bisect_falling(g: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let (mut g_lo, mut g_hi) = (g(lo), g(hi));
    if g_lo <= 0.0 {
        return lo;
    }
    if g_hi >= 0.0 {
        return hi;
    }
    let (mut side, mut width) = (0, hi - lo);
    for k in 0..400 {
        let mut x = lo - g_lo * (hi - lo) / (g_hi - g_lo);
        if k % 2 == 1 {
            if hi - lo > 0.5 * width {
                x = 0.5 * (lo + hi);
            }
            width = hi - lo;
        }
        if !(x > lo && x < hi) {
            x = 0.5 * (lo + hi);
            if !(x > lo && x < hi) {
                break;
            }
        }
        let gx = g(x);
        if gx.abs() <= 1e-6 {
            return x;
        }
        if gx > 0.0 {
            (lo, g_lo) = (x, gx);
            if side == 1 {
                g_hi *= 0.5;
            }
            side = 1;
        } else {
            (hi, g_hi) = (x, gx);
            if side == -1 {
                g_lo *= 0.5;
            }
            side = -1;
        }
        if hi - lo <= 4.0 * f64::EPSILON * lo.abs().max(hi.abs()) {
            break;
        }
    }
    0.5 * (lo + hi)
}
