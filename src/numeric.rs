//! Small numerical helpers shared by the models and the tests.

/// The root y ≥ 0 of a·y² + b·y = d for d ≥ 0 (a, b ≥ 0, not both 0), in the form that
/// loses no digits when a·d ≪ b²: y = 2d/(b + √(b² + 4ad)); 0 for d ≤ 0. The implicit
/// sub-step of a quadratic resistance β·r|r| in series with a spring takes this form.
pub fn stable_root(a: f64, b: f64, d: f64) -> f64 {
    if d <= 0.0 {
        return 0.0;
    }
    2.0 * d / (b + (b * b + 4.0 * a * d).sqrt())
}

/// A root of `f` in the bracket [a.0, b.0], where f(a.0) = a.1 and f(b.0) = b.1 have
/// opposite signs, by the Illinois variant of regula falsi: from `first` (a point of the
/// bracket; None: the secant of its ends), each point's f replaces the end of its sign,
/// and an end kept twice in a row has its f halved, which keeps the convergence
/// superlinear where plain regula falsi stalls on one side. Stops at an exact zero, when
/// `done(a, b, f)` says so for the bracket's ends and the point's f, or after 200
/// points; returns the last point.
pub fn illinois(
    mut a: (f64, f64),
    mut b: (f64, f64),
    first: Option<f64>,
    mut f: impl FnMut(f64) -> f64,
    done: impl Fn(f64, f64, f64) -> bool,
) -> f64 {
    let secant = |a: (f64, f64), b: (f64, f64)| {
        let x = a.0 - a.1 * (b.0 - a.0) / (b.1 - a.1);
        if (x > a.0 && x < b.0) || (x < a.0 && x > b.0) {
            x
        } else {
            0.5 * (a.0 + b.0)
        }
    };
    let mut x = first.unwrap_or_else(|| secant(a, b));
    let mut side = 0;
    for _ in 0..200 {
        let fx = f(x);
        if fx == 0.0 || done(a.0, b.0, fx) {
            return x;
        }
        if (fx > 0.0) == (a.1 > 0.0) {
            a = (x, fx);
            if side == -1 {
                b.1 *= 0.5;
            }
            side = -1;
        } else {
            b = (x, fx);
            if side == 1 {
                a.1 *= 0.5;
            }
            side = 1;
        }
        x = secant(a, b);
    }
    x
}

/// Composite Simpson's rule for ∫ₐᵇ f over `m` intervals (`m` even, at least 2), with
/// the first error `f` returns.
pub fn try_simpson<E>(a: f64, b: f64, m: usize, mut f: impl FnMut(f64) -> Result<f64, E>) -> Result<f64, E> {
    let m = m.max(2).next_multiple_of(2);
    let h = (b - a) / m as f64;
    let mut sum = 0.0;
    for i in 0..=m {
        let w = if i == 0 || i == m {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        sum += w * f(a + h * i as f64)?;
    }
    Ok(sum * h / 3.0)
}

/// Composite Simpson's rule for ∫ₐᵇ f over `m` intervals (`m` even, at least 2).
pub fn simpson(a: f64, b: f64, m: usize, mut f: impl FnMut(f64) -> f64) -> f64 {
    match try_simpson::<std::convert::Infallible>(a, b, m, |x| Ok(f(x))) {
        Ok(v) => v,
        Err(never) => match never {},
    }
}

/// The point where `left` turns false on [lo, hi] (`left(lo)` assumed true), to the
/// resolution of f64.
pub fn bisect(mut lo: f64, mut hi: f64, mut left: impl FnMut(f64) -> bool) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if left(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// ∫ₐᵇ f by adaptive Simpson to the absolute tolerance `tol` (at most `depth` halvings):
/// for an integrand that grows without bound near an end, where a fixed grid is poor.
pub fn adaptive_simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64, depth: u32) -> f64 {
    simpson_panel(f, a, b, [f(a), f(0.5 * (a + b)), f(b)], tol, depth)
}

/// One panel of [`adaptive_simpson`] with the values at a, the middle and b.
fn simpson_panel(f: &dyn Fn(f64) -> f64, a: f64, b: f64, [fa, fm, fb]: [f64; 3], tol: f64, depth: u32) -> f64 {
    let m = 0.5 * (a + b);
    let (flm, frm) = (f(0.5 * (a + m)), f(0.5 * (m + b)));
    let whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
    let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
    let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
    let diff = left + right - whole;
    if depth == 0 || diff.abs() <= 15.0 * tol {
        left + right + diff / 15.0
    } else {
        simpson_panel(f, a, m, [fa, flm, fm], 0.5 * tol, depth - 1) + simpson_panel(f, m, b, [fm, frm, fb], 0.5 * tol, depth - 1)
    }
}

/// Variable-step BDF2 for y' = f(y): `y₁ − y₀ = c·(y₀ − y₋₁) + γ·h·f(y₁)`, with
/// ω = h/h_last the ratio to the step before: (c, γ) = (ω²/(1 + 2ω), (1 + ω)/(1 + 2ω)).
pub fn bdf2_coefficients(omega: f64) -> (f64, f64) {
    (omega * omega / (1.0 + 2.0 * omega), (1.0 + omega) / (1.0 + 2.0 * omega))
}

/// The local error of a variable-step BDF2 step of length `h` that moved y by `dy`, from
/// the two steps before it (lengths `h_trail`, travels `dy_trail`, the latest first):
/// (1 + ω)²/(6ω(1 + 2ω))·h³·|y‴| ((2/9)·h³·|y‴| for equal steps), y‴ = 6·Δ³y from the
/// third divided difference over the four points.
pub fn bdf2_error(h: f64, dy: f64, h_trail: [f64; 2], dy_trail: [f64; 2]) -> f64 {
    let ([h1, h2], [d1, d2]) = (h_trail, dy_trail);
    let omega = h / h1;
    let ts = [-(h1 + h2), -h1, 0.0, h];
    let ys = [-(d1 + d2), -d1, 0.0, dy];
    (1.0 + omega).powi(2) / (omega * (1.0 + 2.0 * omega)) * h.powi(3) * third_divided_difference(ts, ys).abs()
}

/// The third divided difference of four points.
fn third_divided_difference(t: [f64; 4], y: [f64; 4]) -> f64 {
    let d1: [f64; 3] = std::array::from_fn(|i| (y[i + 1] - y[i]) / (t[i + 1] - t[i]));
    let d2: [f64; 2] = std::array::from_fn(|i| (d1[i + 1] - d1[i]) / (t[i + 2] - t[i]));
    (d2[1] - d2[0]) / (t[3] - t[0])
}

/// What one attempted sub-step of [`error_controlled`] did.
pub enum Substep {
    /// Taken, with its local error estimate and the power of h the error grows with (2
    /// for a first-order method, 3 for a second-order one).
    Taken(f64, i32),
    /// Refused: its estimate exceeded the bound it was given; nothing changed.
    Refused(f64),
    /// The model cannot go on (it keeps the reason): the call ends here.
    Failed,
}

/// Shortest sub-step [`error_controlled`] refines to [s]: below it a sub-step is taken
/// whatever its estimate (a kink of a flow law, a piston reaching its stop).
pub const MIN_SUBSTEP: f64 = 1e-8;

/// Error-controlled sub-steps over one call of length `dt`: `step(fraction, h, bound)`
/// takes a sub-step of length `h` that ends at `fraction` of the call (exactly 1.0 for the
/// last), refusing it if its error estimate exceeds `bound`. A refused sub-step is tried
/// again at h·√(tol/estimate) (0.1...0.5 of it); an accepted one of error order p proposes
/// the next length h·(0.9·tol/estimate)^(1/p), at most `max_growth` times longer. Starts
/// from the length `proposed` by the previous call (0: none) and returns the proposal for
/// the next. At rest the estimates are 0 and the sub-steps grow to span the call: cost
/// grows with what happens, not with simulated time.
pub fn error_controlled(dt: f64, tol: f64, proposed: f64, max_growth: f64, mut step: impl FnMut(f64, f64, f64) -> Substep) -> f64 {
    let (mut t, mut h) = (0.0, if proposed > 0.0 { proposed.min(dt) } else { dt });
    for _ in 0..MAX_CONTROLLED_SUBSTEPS {
        // The rest of the call in equal sub-steps no longer than h: no sliver at its end
        // (which would shrink the next call's first step and restart a multistep method).
        let rest = dt - t;
        let pieces = (rest / h * (1.0 - 1e-12)).ceil().max(1.0);
        let last = pieces == 1.0;
        let h_try = if last { rest } else { rest / pieces };
        let fraction = if last { 1.0 } else { (t + h_try) / dt };
        let min = MIN_SUBSTEP.min(rest);
        let bound = if h_try <= min { f64::INFINITY } else { tol };
        match step(fraction, h_try, bound) {
            // A non-finite estimate is no evidence of a small error.
            Substep::Taken(err, _) if !err.is_finite() && bound.is_finite() => {
                h = (0.5 * h_try).max(min);
            }
            Substep::Taken(err, order) => {
                let grow = if err > 0.0 { (0.9 * tol / err).powf(1.0 / f64::from(order)) } else { max_growth };
                let proposed = h_try * grow.min(max_growth);
                // The last sub-step of a call, shortened to land on its end, says nothing against h.
                h = if last { proposed.max(h) } else { proposed };
                t += h_try;
                if last {
                    return h;
                }
            }
            Substep::Refused(err) => {
                let shrink = if err.is_finite() { (0.9 * (tol / err).sqrt()).clamp(0.1, 0.5) } else { 0.25 };
                h = (h_try * shrink).max(min);
            }
            Substep::Failed => return h,
        }
    }
    // The budget of one call is spent (every call returns in bounded time): the rest of
    // it in one sub-step, whatever its error.
    step(1.0, dt - t, f64::INFINITY);
    h
}

/// Most sub-steps [`error_controlled`] takes in one call (the FMUs' h_max splits a long
/// communication step into calls first): every call returns in bounded time.
pub const MAX_CONTROLLED_SUBSTEPS: usize = 1000;

#[cfg(test)]
mod tests {
    #[test]
    fn stable_root_solves_the_quadratic() {
        for (a, b, d) in [(1.0, 0.0, 4.0), (2e6, 5e4, 3e5), (1e-3, 1e9, 1.0), (5.0, 2.0, 0.0)] {
            let y = super::stable_root(a, b, d);
            assert!(y >= 0.0 && (a * y * y + b * y - d).abs() <= 1e-12 * d.max(1e-300), "{a} {b} {d}: {y}");
        }
        assert_eq!(super::stable_root(1.0, 0.0, 0.0), 0.0);
    }

    #[test]
    fn illinois_finds_roots_of_either_slope() {
        // x³ = 2 rising on [0, 2], and falling (2 − x³) from a given first point.
        let rising = super::illinois((0.0, -2.0), (2.0, 6.0), None, |x| x * x * x - 2.0, |a, b, _| (b - a).abs() <= 1e-15);
        let falling = super::illinois((0.0, 2.0), (2.0, -6.0), Some(1.0), |x| 2.0 - x * x * x, |a, b, _| (b - a).abs() <= 1e-15);
        for x in [rising, falling] {
            assert!((x - 2f64.cbrt()).abs() < 1e-14, "{x}");
        }
    }

    #[test]
    fn simpson_is_exact_for_cubics() {
        let v = super::simpson(-1.0, 2.0, 2, |x| x * x * x - 2.0 * x + 1.0);
        assert!((v - (4.0 - 0.25 - (4.0 - 1.0) + 3.0)).abs() < 1e-12, "{v}");
    }
}
