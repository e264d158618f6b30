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
    fn simpson_is_exact_for_cubics() {
        let v = super::simpson(-1.0, 2.0, 2, |x| x * x * x - 2.0 * x + 1.0);
        assert!((v - (4.0 - 0.25 - (4.0 - 1.0) + 3.0)).abs() < 1e-12, "{v}");
    }
}
