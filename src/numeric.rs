//! Small numerical helpers shared by the models and the tests.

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
    fn simpson_is_exact_for_cubics() {
        let v = super::simpson(-1.0, 2.0, 2, |x| x * x * x - 2.0 * x + 1.0);
        assert!((v - (4.0 - 0.25 - (4.0 - 1.0) + 3.0)).abs() < 1e-12, "{v}");
    }
}
