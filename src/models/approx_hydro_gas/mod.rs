//! The approximated model of a hydro-gas draft gear (chapter 9, (9.1)-(9.17)) and its
//! closed-form collision estimates, plain Rust. The FMU is in [`fmu`].
//!
//! One gear at compression q ≥ 0 and rate v (9.9):
//! S = S₀·(1 − r·q)^(−n)·(1 + p₂·v²) while it is compressed, S₀·(1 − r·q)^(−n)·(1 − ξ·p₂·v²)
//! (not below 0) while it releases ("multiply p₂ by ξ if sign(qv) = −1", line 2224).
//! Two equal gears in series (two cars) each move at v₁ = v/2, the (9.9) reading of the
//! coupling rate.
//!
//! A collision of two bodies through `n_gears` gears in series: each gear sees the
//! equation of motion m·q̈ + S(q, q̇) = 0 with m = n_gears·m₁m₂/(m₁ + m₂) (the car mass for
//! two equal cars, which is the m of (9.10)-(9.17): (9.17) with Table 9.1 gives the
//! text's 3.4 s²/m² for GA-500 at m = 85 t) and the initial rate v₁₀ = v₀/n_gears.
//!
//! (9.12) as printed, S_m = S₀·α₂^(−n)·e^γ·(1 + φ₁₀), has the sign of γ wrong: the force
//! along the compression is S_R(q)·(1 + φ₁₀)·exp(−2p₂Π(q)/m) (from (9.2)-(9.4)), which at
//! q_s gives e^(−γ); with e^(+γ) Table 9.3's last row would be 13.9 MN instead of its
//! 2.47 MN. [`estimate`] uses e^(−γ); the test against the direct numerical solution
//! decides.

pub mod fmu;
pub mod general;
pub mod plunger;

/// The four parameters of (9.9) and the unloading factor ξ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Approx {
    /// Pretension S₀ [N], r [1/m], polytropic index n, p₂ [s²/m²], ξ.
    pub s0: f64,
    pub r: f64,
    pub n: f64,
    pub p2: f64,
    pub xi: f64,
}

impl Approx {
    /// (9.9) gas force S_R(q) = S₀·(1 − r·q)^(−n).
    pub fn gas_force(&self, q: f64) -> f64 {
        self.s0 * (1.0 - self.r * q).powf(-self.n)
    }

    /// (9.4) Π(q) = ∫₀^q S_R dq = S₀/(r·(n − 1))·((1 − r·q)^(1−n) − 1).
    pub fn gas_energy(&self, q: f64) -> f64 {
        self.s0 / (self.r * (self.n - 1.0)) * ((1.0 - self.r * q).powf(1.0 - self.n) - 1.0)
    }

    /// The factor (1 + φ) of (9.9) at compression rate `v` of one gear: 1 + p₂v² while
    /// compressing, 1 − ξ·p₂·v² (≥ 0) while releasing.
    pub fn hydraulic_factor(&self, v: f64) -> f64 {
        if v >= 0.0 {
            1.0 + self.p2 * v * v
        } else {
            (1.0 - self.xi * self.p2 * v * v).max(0.0)
        }
    }

    /// (9.9): the force of one gear at compression q and rate v.
    pub fn force(&self, q: f64, v: f64) -> f64 {
        self.gas_force(q) * self.hydraulic_factor(v)
    }
}

/// Largest resistance of a β(q) [N·s²/m²]: where (9.24) grows without bound at the stroke
/// q̄, the plunger is as good as stopped.
pub const BETA_CAP: f64 = 1e12;

/// Points of a tabulated β(q).
pub const TABLE_POINTS: usize = crate::models::beta_table::POINTS;

/// The hydraulic resistance of one gear.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Resistance {
    /// (9.9): p₂·S_R(q)·v², a factor on the gas force.
    Proportional,
    /// (9.18): β(q)·v|v| added to the gas force, β linear between the first `n` points
    /// (q strictly increasing) and constant beyond them.
    Table(crate::models::beta_table::BetaTable),
    /// (9.24): the optimal β_opt(q) = 0.5·m·(1 − S_R(q)/S̄)/(q̄ − q) for a collision of mass
    /// m that the gear is to take at the constant force S̄ over its stroke q̄.
    Optimal { m: f64, force: f64, stroke: f64 },
}

impl Resistance {
    /// β(q) of the additive forms (NaN for the proportional one).
    pub fn beta(&self, a: &Approx, q: f64) -> f64 {
        match *self {
            Resistance::Proportional => f64::NAN,
            Resistance::Table(ref t) => t.value(q),
            Resistance::Optimal { m, force, stroke } => {
                let gap = stroke - q;
                let beta = 0.5 * m * (1.0 - a.gas_force(q) / force) / gap;
                if gap <= 0.0 || beta.is_nan() || beta >= BETA_CAP {
                    BETA_CAP
                } else {
                    beta.max(0.0)
                }
            }
        }
    }

    /// The force of one gear at compression q and rate v: (9.9), or (9.18) with ξ on
    /// release, not below 0.
    pub fn force(&self, a: &Approx, q: f64, v: f64) -> f64 {
        match self {
            Resistance::Proportional => a.force(q, v),
            _ => {
                let beta = self.beta(a, q);
                let h = if v >= 0.0 { beta * v * v } else { -a.xi * beta * v * v };
                (a.gas_force(q) + h).max(0.0)
            }
        }
    }
}

/// Which of (9.11)-(9.13) gives the largest force.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Branch {
    /// q_s ≥ q_m: the force is largest at the largest compression (9.11).
    AtMaxCompression,
    /// 0 < q_s < q_m: the force peaks at q_s before the largest compression (9.12).
    BeforeMaxCompression,
    /// q_s ≤ 0: the force is largest at the first contact (9.13), "greatly overstated".
    AtContact,
}

impl Branch {
    pub fn formula(&self) -> &'static str {
        match self {
            Branch::AtMaxCompression => "(9.11)",
            Branch::BeforeMaxCompression => "(9.12)",
            Branch::AtContact => "(9.13)",
        }
    }
}

/// The closed-form estimates of one collision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Largest compression of one gear q_m [m] (9.10), the compression q_s at which the
    /// force peaks [m] (9.10), the largest force S_m [N] (9.11)-(9.13).
    pub q_m: f64,
    pub q_s: f64,
    pub s_m: f64,
    pub branch: Branch,
    /// The plunger displacement with the liquid's compression, q* = q_m + q_lq (9.15)-(9.16)
    /// [m] (q_m when no liquid stiffness is given).
    pub q_star: f64,
}

/// The liquid of (9.15): stiffness k_lq = E_lq·F/Δ [N/m] and the full plunger stroke Δ [m].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Liquid {
    pub k: f64,
    pub stroke: f64,
}

/// (9.10)-(9.13), (9.15)-(9.16): one gear of mass `m` (see the module documentation)
/// hit at the rate `v10`.
pub fn estimate(a: &Approx, m: f64, v10: f64, liquid: Option<Liquid>) -> Estimate {
    let (s0, r, n, p2) = (a.s0, a.r, a.n, a.p2);
    let phi = p2 * v10 * v10;
    let alpha1 = m * r * (n - 1.0) / (2.0 * p2 * s0);
    let alpha2 = (2.0 * p2 * s0 / (m * n * r)).powf(1.0 / (n - 1.0));
    let lift = 1.0 + alpha1 * (1.0 + phi).ln();
    let q_m = (1.0 - lift.powf(1.0 / (1.0 - n))) / r;
    let q_s = (1.0 - alpha2) / r;
    let (s_m, branch) = if q_s >= q_m {
        (s0 * lift.powf(n / (n - 1.0)), Branch::AtMaxCompression)
    } else if q_s > 0.0 {
        let gamma = n / (n - 1.0) * (1.0 - alpha2.powf(n - 1.0));
        (s0 * alpha2.powf(-n) * (-gamma).exp() * (1.0 + phi), Branch::BeforeMaxCompression)
    } else {
        (s0 * (1.0 + phi), Branch::AtContact)
    };
    // (9.15) with S = S_m: q_lq = (S − |q|/Δ·(S − S_R(q)))/k_lq at q = q_m.
    let q_star = liquid.map_or(q_m, |l| q_m + (s_m - q_m / l.stroke * (s_m - a.gas_force(q_m))) / l.k);
    Estimate { q_m, q_s, s_m, branch, q_star }
}

/// (9.17): the p₂ that minimises (9.12)'s largest force for a collision of mass `m`.
pub fn optimal_p2(a: &Approx, m: f64) -> f64 {
    0.5 * m * a.r / a.s0
}

/// The direct numerical solution of the same equation of motion m·q̈ + S(q, q̇) = 0 from
/// q = 0, q̇ = v10 to the largest compression, for the force of (9.9): the largest
/// compression and the largest force (see [`solve_with`]).
pub fn solve(a: &Approx, m: f64, v10: f64, steps: usize) -> (f64, f64) {
    let s = solve_with(&|q, v| a.force(q, v), m, v10, (1.0 - 1e-12) / a.r, steps);
    (s.q_m, s.s_max)
}

/// What [`solve_with`] finds along a compression.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Compression {
    pub q_m: f64,
    pub s_max: f64,
    /// Smallest force over the first 99 % of the compression.
    pub s_min: f64,
}

/// m·q̈ + force(q, q̇) = 0 from q = 0, q̇ = v10, solved with the kinetic variable V = q̇²
/// of (9.20), dV/dq = −2·force(q, √V)/m, by RK4 in q (`steps` steps), the largest
/// compression found by bisection on V(q) = 0 below `q_limit`.
pub fn solve_with(force: &dyn Fn(f64, f64) -> f64, m: f64, v10: f64, q_limit: f64, steps: usize) -> Compression {
    let path = |q_end: f64, visit: &mut dyn FnMut(f64, f64)| -> f64 {
        let h = q_end / steps as f64;
        let f = |q: f64, v2: f64| -2.0 * force(q, v2.max(0.0).sqrt()) / m;
        let (mut q, mut v2) = (0.0, v10 * v10);
        for _ in 0..steps {
            let k1 = f(q, v2);
            let k2 = f(q + 0.5 * h, v2 + 0.5 * h * k1);
            let k3 = f(q + 0.5 * h, v2 + 0.5 * h * k2);
            let k4 = f(q + h, v2 + h * k3);
            v2 += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            q += h;
            visit(q, v2);
        }
        v2
    };
    let (mut lo, mut hi) = (0.0, q_limit);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if path(mid, &mut |_, _| {}) > 0.0 {
            lo = mid
        } else {
            hi = mid
        }
    }
    let q_m = 0.5 * (lo + hi);
    let (mut s_max, mut s_min) = (force(0.0, v10), force(0.0, v10));
    path(q_m, &mut |q, v2| {
        let s = force(q, v2.max(0.0).sqrt());
        s_max = s_max.max(s);
        if q < 0.99 * q_m {
            s_min = s_min.min(s);
        }
    });
    Compression { q_m, s_max, s_min }
}

/// (9.42)-(9.43): the width of the compression wave's front along a train of cars of mass
/// `m` coupled by two such gears, in cars: n_f = Δ/l = π·√(S₀·p₂/(2·m·r)) (the rod's
/// p₂ε = p₂l²/4, r_ε = r·l/2, ρ = m/l; derived for n = 1). The shunting optimum (9.17)
/// gives π/2 ≈ 1.6 (line 2488).
pub fn front_width_cars(a: &Approx, m: f64) -> f64 {
    std::f64::consts::PI * (a.s0 * a.p2 / (2.0 * m * a.r)).sqrt()
}

/// (9.43): the p₂ that gives a front n_f cars wide, p₂ = 2·m·r·n_f²/(π²·S₀).
pub fn p2_for_front_width(a: &Approx, m: f64, n_f: f64) -> f64 {
    2.0 * m * a.r * n_f * n_f / (std::f64::consts::PI.powi(2) * a.s0)
}

/// (9.14): the force along a collision at the rate `v10` of one gear of mass `m`
/// (module documentation): compressing (ξ₁ = 1)
/// S = S_R(q)·(1 + φ₁₀)·exp((1 − (1 − rq)^(1−n))/α₁), and released from the largest
/// compression (ξ₁ = −ξ) S = S_R(q)·(1 + φ₁₀)^(−ξ)·exp(−ξ·(1 − (1 − rq)^(1−n))/α₁).
pub fn characteristic(a: &Approx, m: f64, v10: f64, q: f64, compressing: bool) -> f64 {
    let phi = a.p2 * v10 * v10;
    let alpha1 = m * a.r * (a.n - 1.0) / (2.0 * a.p2 * a.s0);
    let x = 1.0 - (1.0 - a.r * q).powf(1.0 - a.n);
    let xi1 = if compressing { 1.0 } else { -a.xi };
    a.gas_force(q) * (1.0 + phi).powf(xi1) * (xi1 * x / alpha1).exp()
}

/// (9.33) for small strains: the speed of the compression wave from the state (S₁, c₁) to
/// (S₂, c₂) along a train of cars of mass `m`, in cars per second, c being the coupling's
/// compression [m]: D/l = √((S₂ − S₁)/(m·(c₂ − c₁))).
pub fn wave_speed_cars(s1: f64, s2: f64, c1: f64, c2: f64, m: f64) -> f64 {
    ((s2 - s1) / (m * (c2 - c1))).sqrt()
}
