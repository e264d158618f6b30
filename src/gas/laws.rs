//! Equations of state of the gas in a chamber, each a small type behind [`GasLaw`]:
//! the ideal gas, Table 5.1 of nitrogen (7.1), the approximation (8.40), and the
//! Van der Waals / second Dieterici equations (7.2). [`Law`] holds any of them by value
//! so that a chamber's parameters stay plain data.

use super::nitrogen::{self, Monotone, R};
use std::fmt;

/// Why a gas state cannot be evaluated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum GasError {
    /// The volume is down to the co-volume of the molecules, V ≤ ν·b.
    Covolume { volume: f64, covolume: f64 },
    /// A state that is no gas at all (non-positive moles, volume or temperature).
    Domain { moles: f64, volume: f64, temperature: f64 },
}

impl fmt::Display for GasError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            GasError::Covolume { volume, covolume } => {
                write!(f, "gas volume {volume:.4e} m3 down to the co-volume nu*b = {covolume:.4e} m3 of its molecules")
            }
            GasError::Domain { moles, volume, temperature } => {
                write!(f, "no gas state with nu = {moles} mol, V = {volume} m3, T = {temperature} K")
            }
        }
    }
}

/// Range of pressure [Pa] and temperature [K] over which a law's data hold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub p: (f64, f64),
    pub t: (f64, f64),
}

impl Range {
    pub fn covers(&self, p: f64, t: f64) -> bool {
        (self.p.0..=self.p.1).contains(&p) && (self.t.0..=self.t.1).contains(&t)
    }
}

/// An equation of state p(ν, V, T).
pub trait GasLaw {
    /// Pressure [Pa] of `n` moles in the volume `v` [m³] at the temperature `t` [K].
    fn pressure(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError>;
    /// (∂p/∂T) at constant volume [Pa/K]: with the molar heat capacity C_v it gives the
    /// isentrope dT/dV = −T·(∂p/∂T)_V/(ν·C_v), of which (7.8) is the case of (7.2).
    fn dp_dt(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError>;
    /// The pressure and (∂p/∂T)_V together (the z-laws get both from one solve).
    fn pressure_and_dp_dt(&self, n: f64, v: f64, t: f64) -> Result<(f64, f64), GasError> {
        Ok((self.pressure(n, v, t)?, self.dp_dt(n, v, t)?))
    }
    /// [`GasLaw::pressure_and_dp_dt`] near a known pressure `guess` (NaN: none), for the
    /// laws whose pressure is implicit: the steps of an isentrope start from the last.
    fn pressure_and_dp_dt_near(&self, n: f64, v: f64, t: f64, _guess: f64) -> Result<(f64, f64), GasError> {
        self.pressure_and_dp_dt(n, v, t)
    }
    /// The pressure near a known pressure `guess` (NaN: none): [`GasLaw::pressure`] for the
    /// explicit laws, fewer iterations for the implicit ones.
    fn pressure_near(&self, n: f64, v: f64, t: f64, _guess: f64) -> Result<f64, GasError> {
        self.pressure(n, v, t)
    }
    /// (∂p/∂T)_V at a state whose pressure `p` is known (the implicit laws need no solve).
    fn dp_dt_at_pressure(&self, n: f64, v: f64, t: f64, _p: f64) -> Result<f64, GasError> {
        self.dp_dt(n, v, t)
    }
    /// (∂p/∂V)_T at a state whose pressure `p` is known; by default a central difference
    /// of [`GasLaw::pressure`] (to about 1e-10 for the explicit laws' smooth p).
    fn dp_dv_at_pressure(&self, n: f64, v: f64, t: f64, _p: f64) -> Result<f64, GasError> {
        let h = 1e-6 * v;
        Ok((self.pressure(n, v + h, t)? - self.pressure(n, v - h, t)?) / (2.0 * h))
    }
    /// (∂p/∂T)_V and (∂p/∂V)_T together at a state whose pressure `p` is known.
    fn derivatives_at_pressure(&self, n: f64, v: f64, t: f64, p: f64) -> Result<(f64, f64), GasError> {
        Ok((self.dp_dt_at_pressure(n, v, t, p)?, self.dp_dv_at_pressure(n, v, t, p)?))
    }
    /// Moles that fill the volume `v` at pressure `p` and temperature `t` (the filling of
    /// the chamber, line 1710: ν = ρ₀(p₀, T₀)·V₀/μ).
    fn moles(&self, p: f64, v: f64, t: f64) -> Result<f64, GasError>;
    /// Internal energy of `n` moles in `v` at `t` beyond the ideal gas's n·C_v·T [J]:
    /// U_res = −∫_V^V∞ (T·(∂p/∂T)_V − p) dV', consistent with the law's (∂U/∂V)_T. The
    /// default integrates numerically (Simpson) up to V∞ = n·1 m³/mol (a few kPa, where every
    /// law here is ideal to 1e-4); (7.2) and the ideal gas have closed forms.
    fn residual_energy(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
        // Simpson on a grid fixed in ln(V/ν), up to the molar volume RESIDUAL_MOLAR_VOLUME.
        let x_top = RESIDUAL_MOLAR_VOLUME.ln();
        let x = (v / n).ln();
        if x >= x_top {
            return Ok(0.0);
        }
        let mut failed = None;
        let integral = fixed_grid_simpson(x, x_top, |x| {
            let vv = n * x.exp();
            match self.pressure_and_dp_dt(n, vv, t) {
                Ok((p, dp_dt)) => (t * dp_dt - p) * vv,
                Err(e) => {
                    failed = Some(e);
                    0.0
                }
            }
        });
        failed.map_or(Ok(-integral), Err)
    }
    /// Co-volume b per mole [m³/mol] (0 for the z-laws and the ideal gas).
    fn covolume(&self) -> f64 {
        0.0
    }
    /// Where the law's data hold; `None`: everywhere above the co-volume.
    fn range(&self) -> Option<Range> {
        None
    }
    /// Whether the law's data cover the state (p, T): by default its [`GasLaw::range`].
    fn covers(&self, p: f64, t: f64) -> bool {
        self.range().is_none_or(|r| r.covers(p, t))
    }
    fn name(&self) -> &'static str;
}

/// Molar volume [m³/mol] up to which [`GasLaw::residual_energy`] integrates by default.
pub const RESIDUAL_MOLAR_VOLUME: f64 = 1.0;

fn check(n: f64, v: f64, t: f64) -> Result<(), GasError> {
    if n > 0.0 && v > 0.0 && t > 0.0 && n.is_finite() && v.is_finite() && t.is_finite() {
        Ok(())
    } else {
        Err(GasError::Domain { moles: n, volume: v, temperature: t })
    }
}

/// The ideal gas pV = νRT.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ideal;

impl GasLaw for Ideal {
    fn pressure(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
        check(n, v, t)?;
        Ok(n * R * t / v)
    }
    fn dp_dt(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
        check(n, v, t)?;
        Ok(n * R / v)
    }
    fn moles(&self, p: f64, v: f64, t: f64) -> Result<f64, GasError> {
        Ok(p * v / (R * t))
    }
    fn residual_energy(&self, _n: f64, _v: f64, _t: f64) -> Result<f64, GasError> {
        Ok(0.0)
    }
    fn name(&self) -> &'static str {
        "ideal gas"
    }
}

/// (7.2): [p + a(ν/V)^d]·(V − νb) = νRT, Van der Waals for d = 2, the second Dieterici
/// equation for d = 5/3.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cubic {
    pub a: f64,
    pub b: f64,
    pub d: f64,
}

/// Van der Waals with the monograph's nitrogen constants.
pub const VAN_DER_WAALS_N2: Cubic = Cubic { a: nitrogen::A_2, b: nitrogen::B_2, d: 2.0 };
/// The second Dieterici equation with the monograph's nitrogen constants.
pub const DIETERICI_N2: Cubic = Cubic { a: nitrogen::A_53, b: nitrogen::B_53, d: 5.0 / 3.0 };

impl Cubic {
    /// The attraction term a·(ν/V)^d [Pa].
    pub fn attraction(&self, n: f64, v: f64) -> f64 {
        self.a * (n / v).powf(self.d)
    }
}

impl GasLaw for Cubic {
    fn pressure(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
        check(n, v, t)?;
        let free = v - n * self.b;
        if free <= 0.0 {
            return Err(GasError::Covolume { volume: v, covolume: n * self.b });
        }
        Ok(n * R * t / free - self.attraction(n, v))
    }
    fn dp_dt(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
        check(n, v, t)?;
        let free = v - n * self.b;
        if free <= 0.0 {
            return Err(GasError::Covolume { volume: v, covolume: n * self.b });
        }
        Ok(n * R / free)
    }
    fn moles(&self, p: f64, v: f64, t: f64) -> Result<f64, GasError> {
        // p(ν) rises from 0 to ∞ on (0, V/b) above the critical temperature; Newton from
        // the ideal-gas value, kept inside the bracket by bisection.
        let (mut lo, mut hi) = (0.0, v / self.b);
        let mut n = (p * v / (R * t)).min(0.5 * hi);
        for _ in 0..200 {
            let f = self.pressure(n, v, t).map(|x| x - p).unwrap_or(f64::INFINITY);
            if f > 0.0 {
                hi = n
            } else {
                lo = n
            }
            let free = v - n * self.b;
            let df = R * t * v / (free * free) - self.d * self.a * n.powf(self.d - 1.0) / v.powf(self.d);
            let next = n - f / df;
            let next = if next > lo && next < hi && df > 0.0 { next } else { 0.5 * (lo + hi) };
            if (next - n).abs() <= 1e-15 * n {
                return Ok(next);
            }
            n = next;
        }
        Ok(n)
    }
    fn residual_energy(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
        // T·(∂p/∂T)_V − p = a·(ν/V)^d: U_res = −a·ν^d/((d − 1)·V^(d−1)).
        check(n, v, t)?;
        Ok(-self.a * n.powf(self.d) / ((self.d - 1.0) * v.powf(self.d - 1.0)))
    }
    fn covolume(&self) -> f64 {
        self.b
    }
    fn name(&self) -> &'static str {
        if self.d == 2.0 {
            "Van der Waals"
        } else {
            "second Dieterici"
        }
    }
}

/// A compressibility factor z(p, T) with its partial derivatives: every such law is a
/// [`GasLaw`] through (7.1) (the one implementation below).
pub trait Compressibility {
    /// (z, ∂z/∂p, ∂z/∂T) at pressure `p` [Pa] and temperature `t` [K].
    fn z(&self, p: f64, t: f64) -> (f64, f64, f64);
    /// Where the data of z hold.
    fn z_range(&self) -> Range;
    fn z_name(&self) -> &'static str;
    /// ∫ (∂z/∂T)_p d(ln p) along the isotherm `t` from `p_lo` to `p_hi`, where the law
    /// has it in closed form (by default none: the integral is taken numerically).
    fn isotherm_integral(&self, _p_lo: f64, _p_hi: f64, _t: f64) -> Option<f64> {
        None
    }
}

impl<L: Compressibility> GasLaw for L {
    fn pressure(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
        z_pressure(self, n, v, t)
    }
    fn dp_dt(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
        Ok(self.pressure_and_dp_dt(n, v, t)?.1)
    }
    fn pressure_and_dp_dt(&self, n: f64, v: f64, t: f64) -> Result<(f64, f64), GasError> {
        self.pressure_and_dp_dt_near(n, v, t, f64::NAN)
    }
    fn pressure_and_dp_dt_near(&self, n: f64, v: f64, t: f64, guess: f64) -> Result<(f64, f64), GasError> {
        // (∂p/∂T)_V from differentiating p = z(p, T)·νRT/V.
        let p = z_pressure_from(self, n, v, t, Some(guess))?;
        Ok((p, self.dp_dt_at_pressure(n, v, t, p)?))
    }
    fn pressure_near(&self, n: f64, v: f64, t: f64, guess: f64) -> Result<f64, GasError> {
        z_pressure_from(self, n, v, t, Some(guess))
    }
    fn dp_dt_at_pressure(&self, n: f64, v: f64, t: f64, p: f64) -> Result<f64, GasError> {
        let c = n * R * t / v;
        let (z, z_p, z_t) = self.z(p, t);
        Ok((z_t * c + z * c / t) / (1.0 - z_p * c))
    }
    fn dp_dv_at_pressure(&self, n: f64, v: f64, t: f64, p: f64) -> Result<f64, GasError> {
        Ok(self.derivatives_at_pressure(n, v, t, p)?.1)
    }
    fn derivatives_at_pressure(&self, n: f64, v: f64, t: f64, p: f64) -> Result<(f64, f64), GasError> {
        // Differentiating p = z(p, T)·c, c = νRT/V, at constant V and at constant T.
        let c = n * R * t / v;
        let (z, z_p, z_t) = self.z(p, t);
        let d = 1.0 - z_p * c;
        Ok(((z_t * c + z * c / t) / d, -z * c / (v * d)))
    }
    fn moles(&self, p: f64, v: f64, t: f64) -> Result<f64, GasError> {
        Ok(p * v / (self.z(p, t).0 * R * t))
    }
    fn residual_energy(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
        // In (p, T): h_res = −R·T²·∫ (∂z/∂T)_p dp/p along the isotherm, u_res = h_res −
        // (z − 1)·R·T; explicit in z, no pressure solve per node. The isotherm starts at
        // the fixed p∞ = R·T/(1 m³/mol) ≈ 2.5 kPa (z(0, T) of the data is not exactly 1,
        // so the integral from 0 would diverge): a function of T alone apart from the
        // default's, which keeps (∂U/∂V)_T.
        let p = z_pressure(self, n, v, t)?;
        let p_low = R * t / RESIDUAL_MOLAR_VOLUME;
        let f = |x: f64| self.z(x.exp(), t).2;
        let integral = self.isotherm_integral(p_low, p, t).unwrap_or_else(|| fixed_grid_simpson(p_low.ln(), p.ln(), f));
        let z = self.z(p, t).0;
        Ok(n * (-R * t * t * integral - (z - 1.0) * R * t))
    }
    fn range(&self) -> Option<Range> {
        Some(self.z_range())
    }
    fn name(&self) -> &'static str {
        self.z_name()
    }
}

/// ∫_a^b f(x) dx by Simpson on cells of a grid fixed in x (1/8 wide), the end cells cut:
/// the integral then moves with its ends by the integrand there alone.
fn fixed_grid_simpson(a: f64, b: f64, mut f: impl FnMut(f64) -> f64) -> f64 {
    const CELLS_PER_UNIT: f64 = 8.0;
    let (lo, hi, sign) = if a <= b { (a, b, 1.0) } else { (b, a, -1.0) };
    let mut sum = 0.0;
    let (mut x0, mut f0) = (lo, f(lo));
    while x0 < hi {
        let x1 = (((x0 * CELLS_PER_UNIT).floor() + 1.0) / CELLS_PER_UNIT).min(hi);
        let f1 = f(x1);
        sum += (x1 - x0) / 6.0 * (f0 + 4.0 * f(0.5 * (x0 + x1)) + f1);
        (x0, f0) = (x1, f1);
    }
    sign * sum
}

/// (7.1) pV = z(p, T)·νRT for any compressibility: the pressure is implicit, found by
/// a safeguarded Newton iteration on g(p) = p − z(p, T)·νRT/V, which rises with p.
fn z_pressure(law: &impl Compressibility, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
    z_pressure_from(law, n, v, t, None)
}

/// [`z_pressure`] from a starting value `guess` (a nearby state's pressure: two or three
/// Newton steps instead of five or six from the ideal gas's).
fn z_pressure_from(law: &impl Compressibility, n: f64, v: f64, t: f64, guess: Option<f64>) -> Result<f64, GasError> {
    check(n, v, t)?;
    let c = n * R * t / v;
    let (mut lo, mut hi) = (0.0, f64::INFINITY);
    let mut p = guess.filter(|g| *g > 0.0 && g.is_finite()).unwrap_or_else(|| c * law.z(c, t).0);
    for _ in 0..100 {
        let (z, z_p, _) = law.z(p, t);
        let g = p - z * c;
        if g == 0.0 {
            return Ok(p);
        }
        if g > 0.0 {
            hi = p
        } else {
            lo = p
        }
        let dg = 1.0 - z_p * c;
        let mut next = if dg > 0.0 { p - g / dg } else { f64::NAN };
        // (Inclusive: a correction below rounding lands on the bracket's end.)
        let newton = next >= lo && next <= hi;
        if !newton {
            next = if hi.is_finite() { 0.5 * (lo + hi) } else { 2.0 * p.max(c) };
        }
        // Newton converges quadratically where z is smooth (the table: a piecewise cubic
        // in p, C¹): after a correction below 1e-8 the next iterate is within about 1e-16
        // of the root; at the jump of (8.40) at p_r = 5 it stops within 1e-8 of p.
        let step = (next - p).abs();
        if step <= 1e-13 * p.max(1.0) || (newton && step <= 1e-8 * p.max(1.0)) {
            return Ok(next);
        }
        p = next;
    }
    Ok(p)
}

/// Table 5.1 of nitrogen, −50...+50 °C, 0...100 MPa: monotone cubic in p through each
/// column (exact at the nodes), linear in T between the columns. Outside the table it
/// continues linearly along the end slopes (the FMUs warn once when a chamber leaves it).
#[derive(Clone, Debug, PartialEq)]
pub struct TabulatedNitrogen {
    columns: [Monotone<13>; 3],
}

impl Default for TabulatedNitrogen {
    fn default() -> Self {
        let p = nitrogen::TABLE_5_1_P.map(|x| x * 1e6);
        TabulatedNitrogen { columns: nitrogen::TABLE_5_1_Z.map(|col| Monotone::new(p, col)) }
    }
}

impl TabulatedNitrogen {
    /// The printed value (pV in Amagat units) at `p` [Pa], `t` [K], with ∂/∂p and ∂/∂T.
    pub fn amagat(&self, p: f64, t: f64) -> (f64, f64, f64) {
        let ts = nitrogen::TABLE_5_1_T;
        let i = if t <= ts[1] { 0 } else { 1 };
        let w = (t - ts[i]) / (ts[i + 1] - ts[i]);
        let (a, da) = self.columns[i].eval(p);
        let (b, db) = self.columns[i + 1].eval(p);
        ((1.0 - w) * a + w * b, (1.0 - w) * da + w * db, (b - a) / (ts[i + 1] - ts[i]))
    }
}

impl Compressibility for TabulatedNitrogen {
    fn z(&self, p: f64, t: f64) -> (f64, f64, f64) {
        // z = Z·T_A/(Z_0·T) (the reading in `nitrogen`).
        let s = nitrogen::AMAGAT_T / nitrogen::AMAGAT_Z0;
        let (zz, zz_p, zz_t) = self.amagat(p, t);
        (zz * s / t, zz_p * s / t, (zz_t - zz / t) * s / t)
    }
    fn z_range(&self) -> Range {
        Range { p: (0.0, 100e6), t: (nitrogen::TABLE_5_1_T[0], nitrogen::TABLE_5_1_T[2]) }
    }
    fn z_name(&self) -> &'static str {
        "nitrogen table 5.1"
    }
}

/// (8.40): z(p_r, T_r) of the generalized compressibility chart, with the reduced
/// pressure and temperature of nitrogen. As printed, the Heaviside factor σ₀(5 − p_r)
/// drops the last term at p_r = 5, so z jumps there by 0.327·e^(−0.7·T_r) (8 % at
/// T_r = 2); the pressure of a chamber then stays at 5·p_c over the volumes the jump
/// spans (the root of (7.1) sits on the jump).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ApproximatedZ {
    pub t_c: f64,
    pub p_c: f64,
}

/// (8.40) for nitrogen.
pub const APPROXIMATED_N2: ApproximatedZ = ApproximatedZ { t_c: nitrogen::T_C, p_c: nitrogen::P_C };

impl ApproximatedZ {
    /// (8.40) in reduced variables.
    pub fn reduced(&self, pr: f64, tr: f64) -> f64 {
        let e = (-0.7 * tr).exp();
        let step = if pr <= 5.0 { 1.0 } else { 0.0 };
        1.0 - 1.16 * e + (0.012 + 0.16 * e) * pr + (0.27 + 0.057 * (pr - 4.0).powi(2)) * e * step
    }
}

impl Compressibility for ApproximatedZ {
    fn z(&self, p: f64, t: f64) -> (f64, f64, f64) {
        let (pr, tr) = (p / self.p_c, t / self.t_c);
        let e = (-0.7 * tr).exp();
        let step = if pr <= 5.0 { 1.0 } else { 0.0 };
        let bracket = 0.27 + 0.057 * (pr - 4.0).powi(2);
        let z = self.reduced(pr, tr);
        let z_pr = 0.012 + 0.16 * e + 0.114 * (pr - 4.0) * e * step;
        let z_tr = -0.7 * e * (-1.16 + 0.16 * pr + bracket * step);
        (z, z_pr / self.p_c, z_tr / self.t_c)
    }
    fn z_range(&self) -> Range {
        // "within 0 ≤ p_r ≤ 40 and 1.8 ≤ T_r ≤ 6.0 (for nitrogen −50 °C to +483 °C)"
        // (line 2100): 6·T_c is the +483 °C; 1.8·T_c = 226.8 K is −46 °C, which the text
        // and Table 8.1's block label round to −50 °C: the text's −50 °C is taken.
        Range { p: (0.0, 40.0 * self.p_c), t: ((1.8 * self.t_c).min(223.15), 6.0 * self.t_c) }
    }
    fn z_name(&self) -> &'static str {
        "approximation (8.40)"
    }
    fn isotherm_integral(&self, p_lo: f64, p_hi: f64, t: f64) -> Option<f64> {
        // (∂z/∂T)_p = −0.7·e/T_c·(−1.16 + 0.16·p_r + [p_r ≤ 5]·(0.27 + 0.057·(p_r − 4)²)),
        // e = exp(−0.7·T_r): over d(ln p) = dp_r/p_r its antiderivative in p_r is
        // −1.16·ln p_r + 0.16·p_r + H(min(p_r, 5)), H(x) = 1.182·ln x + 0.0285·x² − 0.456·x.
        let e = (-0.7 * t / self.t_c).exp();
        let h = |x: f64| 1.182 * x.ln() + 0.0285 * x * x - 0.456 * x;
        let g = |pr: f64| -1.16 * pr.ln() + 0.16 * pr + h(pr.min(5.0));
        let (a, b) = (p_lo / self.p_c, p_hi / self.p_c);
        (a > 0.0 && b > 0.0).then(|| -0.7 * e / self.t_c * (g(b) - g(a)))
    }
}

/// Any of the laws, by value: the choice a chamber's parameters make.
#[derive(Clone, Debug, PartialEq)]
pub enum Law {
    Ideal(Ideal),
    Table(Box<TabulatedNitrogen>),
    Approximated(ApproximatedZ),
    Cubic(Cubic),
    Switched(super::switched::Switched),
}

impl Law {
    /// The law of the FMU parameter `gas_law`: 0 ideal, 1 Table 5.1, 2 (8.40),
    /// 3 Van der Waals, 4 second Dieterici, 5 the choice at each moment of chapters 5, 7.
    pub fn from_code(code: i64) -> Option<Law> {
        Some(match code {
            0 => Law::Ideal(Ideal),
            1 => Law::Table(Box::default()),
            2 => Law::Approximated(APPROXIMATED_N2),
            3 => Law::Cubic(VAN_DER_WAALS_N2),
            4 => Law::Cubic(DIETERICI_N2),
            5 => Law::Switched(super::switched::Switched),
            _ => return None,
        })
    }

    /// The law of an FMU's `gas_law` parameter value, or the error naming it.
    pub fn from_parameter(value: f64) -> Result<Law, String> {
        Law::from_code(value as i64).ok_or_else(|| format!("gas_law = {value}: must be 0...5"))
    }

    pub fn as_law(&self) -> &dyn GasLaw {
        match self {
            Law::Ideal(l) => l,
            Law::Table(l) => l.as_ref(),
            Law::Approximated(l) => l,
            Law::Cubic(l) => l,
            Law::Switched(l) => l,
        }
    }
}

#[cfg(test)]
mod isotherm_tests {
    use super::*;

    #[test]
    fn the_closed_form_isotherm_integral_of_8_40_is_the_numerical_one() {
        let law = APPROXIMATED_N2;
        for t in [240.0, 293.15, 400.0] {
            for (lo, hi) in [(2.5e3, 5e6), (2.5e3, 20e6), (1e6, 30e6), (30e6, 2e6)] {
                let exact = law.isotherm_integral(lo, hi, t).unwrap();
                // Fine Simpson in ln p, the jump at p_r = 5 on a node of its own.
                let jump = 5.0 * law.p_c;
                let f = |x: f64| law.z(x.exp(), t).2;
                let (a, b) = (f64::min(lo, hi), f64::max(lo, hi));
                let parts = if a < jump && jump < b { vec![(a, jump), (jump, b)] } else { vec![(a, b)] };
                let sign = if hi >= lo { 1.0 } else { -1.0 };
                // The step of z at p_r = 5: the integrand's value just below it on the lower piece.
                let numeric: f64 = parts
                    .iter()
                    .map(|&(x, y)| {
                        let below = y <= jump;
                        let g = |l: f64| if below { law.z(l.exp().min(jump * (1.0 - 1e-15)), t).2 } else { f(l) };
                        crate::numeric::simpson(x.ln(), y.ln(), 4000, g)
                    })
                    .sum::<f64>()
                    * sign;
                assert!((exact - numeric).abs() <= 1e-9 * numeric.abs().max(1e-12), "T {t}, {lo}..{hi}: {exact} vs {numeric}");
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn laws() -> Vec<Law> {
        (0..6).map(|c| Law::from_code(c).unwrap()).collect()
    }

    #[test]
    fn moles_and_pressure_are_inverse() {
        for law in laws() {
            let l = law.as_law();
            for (p, t) in [(1e6, 250.0), (5e6, 273.15), (40e6, 300.0), (90e6, 320.0)] {
                let n = l.moles(p, 3e-3, t).unwrap();
                let back = l.pressure(n, 3e-3, t).unwrap();
                assert!((back / p - 1.0).abs() < 1e-10, "{}: {p} -> {back}", l.name());
            }
        }
    }

    #[test]
    fn dp_dt_is_the_derivative_of_the_pressure() {
        for law in laws() {
            let l = law.as_law();
            for (n, t) in [(5.0, 250.0), (8.0, 300.0), (20.0, 310.0)] {
                let v = 2e-3;
                let h = 1e-3;
                let fd = (l.pressure(n, v, t + h).unwrap() - l.pressure(n, v, t - h).unwrap()) / (2.0 * h);
                let d = l.dp_dt(n, v, t).unwrap();
                assert!((d / fd - 1.0).abs() < 1e-5, "{}: {d} vs {fd}", l.name());
            }
        }
    }

    #[test]
    fn residual_energy_has_the_laws_volume_derivative() {
        // (∂U_res/∂V)_T = T·(∂p/∂T)_V − p for every law, the numerical default included;
        // and the default reproduces the closed form of (7.2).
        for law in laws() {
            let l = law.as_law();
            for (n, v, t) in [(5.0, 2e-3, 250.0), (10.0, 1e-3, 300.0), (15.0, 1e-3, 320.0)] {
                let h = 1e-4 * v;
                let fd = (l.residual_energy(n, v + h, t).unwrap() - l.residual_energy(n, v - h, t).unwrap()) / (2.0 * h);
                let (p, dp_dt) = l.pressure_and_dp_dt(n, v, t).unwrap();
                let want = t * dp_dt - p;
                // The table is C¹ only: 8e-4·p at 57 MPa, 1e-5·p or less elsewhere.
                assert!((fd - want).abs() <= 2e-3 * p, "{}: {fd} vs {want} at p = {p}", l.name());
            }
        }
        struct Numeric(Cubic);
        impl GasLaw for Numeric {
            fn pressure(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
                self.0.pressure(n, v, t)
            }
            fn dp_dt(&self, n: f64, v: f64, t: f64) -> Result<f64, GasError> {
                self.0.dp_dt(n, v, t)
            }
            fn moles(&self, p: f64, v: f64, t: f64) -> Result<f64, GasError> {
                self.0.moles(p, v, t)
            }
            fn name(&self) -> &'static str {
                "numeric"
            }
        }
        for c in [VAN_DER_WAALS_N2, DIETERICI_N2] {
            let (exact, numeric) = (c.residual_energy(20.0, 1e-3, 300.0).unwrap(), Numeric(c).residual_energy(20.0, 1e-3, 300.0).unwrap());
            // The closed form integrates to infinity, the default to 1 m³/mol.
            let tail = c.residual_energy(20.0, 20.0, 300.0).unwrap();
            assert!((numeric - (exact - tail)).abs() < 1e-4 * exact.abs(), "{numeric} vs {exact}");
        }
    }

    #[test]
    fn covolume_is_an_error_naming_both_volumes() {
        let e = VAN_DER_WAALS_N2.pressure(10.0, 10.0 * nitrogen::B_2, 300.0).unwrap_err();
        assert!(matches!(e, GasError::Covolume { .. }));
        assert!(e.to_string().contains("co-volume"));
    }
}
