//! A hydraulic resistance tabulated against the stroke, β(q): chapter 9's (9.18) and
//! chapter 4's channel resistance that depends on the plunger position (the text after
//! (4.33): β_i may be a function of q_O). One table type and one check for both.

/// Points a table holds.
pub const POINTS: usize = 6;

/// β(q) [N·s²/m²], linear between the first `n` points (q strictly increasing) and
/// constant beyond them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BetaTable {
    n: usize,
    q: [f64; POINTS],
    beta: [f64; POINTS],
}

impl BetaTable {
    /// The table of the first `n` points of `q` and `beta`, checked: 2 ≤ n ≤ [`POINTS`],
    /// q strictly increasing, every β at least `beta_min`. An error names the point by
    /// `q_name(i)` / `beta_name(i)` (i from 1).
    pub fn new(
        n: usize,
        q: &[f64],
        beta: &[f64],
        beta_min: f64,
        q_name: impl Fn(usize) -> String,
        beta_name: impl Fn(usize) -> String,
    ) -> Result<BetaTable, String> {
        if !(2..=POINTS).contains(&n) || q.len() < n || beta.len() < n {
            return Err(format!("a beta(q) table of {n} points: it takes 2 to {POINTS}"));
        }
        let mut t = BetaTable { n, q: [0.0; POINTS], beta: [0.0; POINTS] };
        for i in 0..n {
            (t.q[i], t.beta[i]) = (q[i], beta[i]);
            if i > 0 && (q[i] <= q[i - 1] || q[i].is_nan()) {
                return Err(format!(
                    "{} = {} m must be above {} = {} m (the beta(q) table must increase in q)",
                    q_name(i + 1),
                    q[i],
                    q_name(i),
                    q[i - 1]
                ));
            }
            if beta[i] < beta_min || !beta[i].is_finite() {
                return Err(format!("{} = {} N.s2/m2: must be at least {beta_min}", beta_name(i + 1), beta[i]));
            }
        }
        Ok(t)
    }

    /// The table an FMU's value table holds: `n` points, their q from value reference
    /// `q_at` on and their β from `beta_at` on, checked as [`BetaTable::new`] checks them.
    #[allow(clippy::too_many_arguments)]
    pub fn from_values(
        values: &[f64],
        n: f64,
        q_at: usize,
        beta_at: usize,
        beta_min: f64,
        q_name: impl Fn(usize) -> String,
        beta_name: impl Fn(usize) -> String,
    ) -> Result<BetaTable, String> {
        let n = n as usize;
        let held = n.min(POINTS);
        BetaTable::new(n, &values[q_at..q_at + held], &values[beta_at..beta_at + held], beta_min, q_name, beta_name)
    }

    /// β at `q`.
    pub fn value(&self, q: f64) -> f64 {
        let (qs, bs) = (&self.q[..self.n], &self.beta[..self.n]);
        match self.segment(q) {
            None if q <= qs[0] => bs[0],
            None => bs[self.n - 1],
            Some(i) => bs[i] + (q - qs[i]) / (qs[i + 1] - qs[i]) * (bs[i + 1] - bs[i]),
        }
    }

    /// dβ/dq at `q` (0 beyond the table's ends).
    pub fn slope(&self, q: f64) -> f64 {
        self.segment(q).map_or(0.0, |i| (self.beta[i + 1] - self.beta[i]) / (self.q[i + 1] - self.q[i]))
    }

    /// The segment [q_i, q_{i+1}) that holds `q`, if inside the table.
    fn segment(&self, q: f64) -> Option<usize> {
        let qs = &self.q[..self.n];
        if q <= qs[0] || q >= qs[self.n - 1] || q.is_nan() {
            return None;
        }
        Some(qs.partition_point(|&x| x <= q) - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn name(i: usize) -> String {
        format!("q_{i}")
    }

    #[test]
    fn linear_between_points_constant_beyond() {
        let t = BetaTable::new(3, &[0.0, 0.1, 0.2], &[1e5, 3e5, 2e5], 0.0, name, name).unwrap();
        assert_eq!((t.value(-1.0), t.value(0.05), t.value(0.15), t.value(1.0)), (1e5, 2e5, 2.5e5, 2e5));
        assert_eq!((t.slope(-1.0), t.slope(0.05), t.slope(0.15), t.slope(1.0)), (0.0, 2e6, -1e6, 0.0));
    }

    #[test]
    fn bad_tables_are_named() {
        let e = BetaTable::new(3, &[0.0, 0.1, 0.1], &[1.0; 3], 0.0, name, name).unwrap_err();
        assert!(e.contains("q_3 = 0.1 m must be above q_2"), "{e}");
        let e = BetaTable::new(2, &[0.0, 0.1], &[1.0, 0.0], 1.0, |i| format!("x_{i}"), |i| format!("b_{i}")).unwrap_err();
        assert!(e.contains("b_2 = 0"), "{e}");
        assert!(BetaTable::new(7, &[0.0; 7], &[1.0; 7], 0.0, name, name).is_err());
    }
}
