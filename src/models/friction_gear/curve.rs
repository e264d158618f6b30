//! Piecewise-linear characteristics (2.9): junction points (x_j, S_j) with x_0 = 0.

/// A piecewise-linear force characteristic F(x) on [0, stroke].
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pts: Vec<(f64, f64)>,
}

impl Curve {
    /// Junction points with strictly increasing x from 0 and non-negative forces.
    pub fn new(pts: Vec<(f64, f64)>) -> Result<Curve, String> {
        if pts.len() < 2 {
            return Err(format!("a characteristic needs at least 2 junction points, got {}", pts.len()));
        }
        if pts[0].0 != 0.0 {
            return Err(format!("the first junction point must be at x = 0, got {}", pts[0].0));
        }
        for (i, w) in pts.windows(2).enumerate() {
            // (also refuses NaN)
            if w[1].0.partial_cmp(&w[0].0) != Some(std::cmp::Ordering::Greater) {
                return Err(format!("junction x values must increase: x_{} = {} after x_{} = {}", i + 1, w[1].0, i, w[0].0));
            }
        }
        if let Some((i, p)) = pts.iter().enumerate().find(|(_, p)| !(p.1 >= 0.0 && p.1.is_finite() && p.0.is_finite())) {
            return Err(format!("junction point {i} = ({}, {}) must have a finite force >= 0", p.0, p.1));
        }
        Ok(Curve { pts })
    }

    /// (2.7): the straight line S_0 + k·x up to the stroke.
    pub fn linear(s0: f64, k: f64, stroke: f64) -> Curve {
        Curve { pts: vec![(0.0, s0), (stroke, s0 + k * stroke)] }
    }

    /// The same curve with every force multiplied by `f` ((2.6): S_u = (1 − η)·S_l).
    pub fn scaled(&self, f: f64) -> Curve {
        Curve { pts: self.pts.iter().map(|&(x, s)| (x, f * s)).collect() }
    }

    /// (1 − α)·self + α·other on the union of both curves' junction points: the
    /// characteristic part of the way from one to the other (both over the same stroke).
    pub fn blend(&self, other: &Curve, alpha: f64) -> Result<Curve, String> {
        if self.stroke() != other.stroke() {
            return Err(format!("the characteristics end at {} m and {} m: they must share the stroke", self.stroke(), other.stroke()));
        }
        let mut xs: Vec<f64> = self.pts.iter().chain(&other.pts).map(|p| p.0).collect();
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        Curve::new(xs.into_iter().map(|x| (x, (1.0 - alpha) * self.eval(x) + alpha * other.eval(x))).collect())
    }

    pub fn points(&self) -> &[(f64, f64)] {
        &self.pts
    }

    /// Last junction: the stroke.
    pub fn stroke(&self) -> f64 {
        self.pts[self.pts.len() - 1].0
    }

    /// Index j of the segment [x_j, x_j+1] holding x (the last segment beyond the stroke).
    pub fn segment(&self, x: f64) -> usize {
        let n = self.pts.len() - 1;
        self.pts[1..n].partition_point(|p| p.0 <= x)
    }

    /// F(x), linear within each segment and extended linearly beyond the ends.
    pub fn eval(&self, x: f64) -> f64 {
        let j = self.segment(x);
        let (a, b) = (self.pts[j], self.pts[j + 1]);
        a.1 + (b.1 - a.1) / (b.0 - a.0) * (x - a.0)
    }

    /// Area under the curve from 0 to x (for x within the stroke) [J], (2.3).
    pub fn area(&self, x: f64) -> f64 {
        let mut sum = 0.0;
        for w in self.pts.windows(2) {
            if x <= w[0].0 {
                break;
            }
            let xe = x.min(w[1].0);
            let fe = w[0].1 + (w[1].1 - w[0].1) / (w[1].0 - w[0].0) * (xe - w[0].0);
            sum += 0.5 * (w[0].1 + fe) * (xe - w[0].0);
        }
        sum
    }

    /// The points in the slip coordinate y = x − F/k_b of an element of stiffness k_b.
    pub fn in_slip_coordinate(&self, k_b: f64) -> Vec<(f64, f64)> {
        self.pts.iter().map(|&(x, f)| (x - f / k_b, f)).collect()
    }
}

/// A piecewise-linear function of y given by vertices with increasing y (extended
/// linearly beyond the ends); used for the loading and unloading thresholds in y.
pub fn eval_vertices(v: &[(f64, f64)], y: f64) -> f64 {
    let n = v.len() - 1;
    let j = v[1..n].partition_point(|p| p.0 <= y);
    let (a, b) = (v[j], v[j + 1]);
    if b.0 == a.0 {
        return b.1;
    }
    a.1 + (b.1 - a.1) / (b.0 - a.0) * (y - a.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn evaluation_area_and_validation() {
        let c = Curve::new(vec![(0.0, 1.0), (1.0, 3.0), (2.0, 2.0), (3.0, 4.0)]).unwrap();
        assert_eq!(c.eval(0.5), 2.0);
        assert_eq!(c.eval(1.5), 2.5);
        assert_eq!(c.eval(3.5), 5.0);
        assert_eq!(c.segment(0.0), 0);
        assert_eq!(c.segment(1.0), 1);
        assert_eq!(c.segment(9.0), 2);
        assert_eq!(c.area(3.0), 2.0 + 2.5 + 3.0);
        assert_eq!(c.area(0.5), 0.75);
        assert!(Curve::new(vec![(0.0, 1.0)]).is_err());
        assert!(Curve::new(vec![(0.1, 1.0), (1.0, 2.0)]).is_err());
        assert!(Curve::new(vec![(0.0, 1.0), (0.0, 2.0)]).is_err());
        assert!(Curve::new(vec![(0.0, -1.0), (1.0, 2.0)]).is_err());
    }

    #[test]
    fn blend_runs_pointwise_between_two_curves() {
        let a = Curve::new(vec![(0.0, 1.0), (2.0, 5.0)]).unwrap();
        let b = Curve::new(vec![(0.0, 1.0), (1.0, 1.5), (2.0, 3.0)]).unwrap();
        let h = a.blend(&b, 0.25).unwrap();
        assert_eq!(h.points().len(), 3);
        for x in [0.0, 0.3, 1.0, 1.7, 2.0] {
            assert!((h.eval(x) - (0.75 * a.eval(x) + 0.25 * b.eval(x))).abs() < 1e-12, "x = {x}");
        }
        assert_eq!(a.blend(&b, 0.0).unwrap().eval(1.0), a.eval(1.0));
        assert_eq!(a.blend(&b, 1.0).unwrap().eval(1.0), b.eval(1.0));
        assert!(a.blend(&Curve::new(vec![(0.0, 1.0), (3.0, 2.0)]).unwrap(), 0.5).is_err());
    }
}
