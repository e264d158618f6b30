//! `ApproximatedHydroGasGear_<preset>`: the four-parameter model (9.9) of chapter 9 as
//! FMUs with the coupling interface, presets GA-100 and GA-500 of Table 9.1 (GA-100 with
//! both values of p₂: 6.5, and 7.2 "when the deformability of the structure ... and the
//! liquid compressibility should be taken into consideration").
//!
//! The force follows the inputs without a state: `n_gears` gears in series each at
//! q_g = max(−q, 0)/n_gears and rate v_g = −v/n_gears. Over a sub-step q moves linearly
//! at the constant rate v, so the work is exact: n_gears·(1 + φ)·(Π(q_g') − Π(q_g)), and
//! E_stored = n_gears·Π(q_g). Beyond the stroke Δ the plunger sits on its stop and the
//! structure (k_k) carries the rest. Outputs: the plunger displacement with the
//! liquid's compression q* (9.15)-(9.16) as `x_gear`, and the gas force S_R.

use super::plunger::Series;
use super::{Approx, Liquid, Resistance, TABLE_POINTS};
use crate::coupling;
use crate::fmi::meta::{ModelDocs, ModelMeta, Variable};
use crate::fmi::CouplingModel;

/// A preset of Table 9.1.
pub struct Preset {
    pub id: &'static str,
    pub name: &'static str,
    pub s0: f64,
    pub r: f64,
    pub n: f64,
    pub p2: f64,
    /// Stroke Δ [m] to the plunger's stop.
    pub stroke: f64,
}

/// Table 9.1 (line 2257). Strokes: 0.92/r (the gas force there is 44 (GA-100) and 73
/// (GA-500) times S₀, beyond every force of Tables 9.2-9.3).
pub const PRESETS: [Preset; 3] = [
    Preset { id: "ApproximatedHydroGasGear_GA100", name: "GA-100", s0: 0.1e6, r: 12.5, n: 1.5, p2: 6.5, stroke: 0.0736 },
    Preset {
        id: "ApproximatedHydroGasGear_GA100_Elastic",
        name: "GA-100 (p2 for elastic structures)",
        s0: 0.1e6,
        r: 12.5,
        n: 1.5,
        p2: 7.2,
        stroke: 0.0736,
    },
    Preset { id: "ApproximatedHydroGasGear_GA500", name: "GA-500", s0: 0.1e6, r: 8.0, n: 1.7, p2: 3.7, stroke: 0.115 },
];

const N_VARS: usize = 37;

/// The inputs the force follows at once: q and, through the oil's resistance, v.
const BOTH: &[&str] = &["q", "v"];

const fn variables(p: &Preset) -> [Variable; N_VARS] {
    let mut t = coupling::table(&[
        Variable::output(
            "x_gear",
            "m",
            "mm",
            Some(0.0),
            true,
            "Plunger displacement q* = q + q_lq of one gear, with the liquid's compression (9.15)-(9.16)",
        ),
        Variable::output("S_R", "N", "kN", Some(0.0), true, "Gas force S_0 (1 - r q)^-n of one gear (9.9)"),
        Variable::output("q_gear", "m", "mm", Some(0.0), true, "Compression q of one gear (9.9), 0 ... stroke"),
        Variable::integer_parameter(
            "n_gears",
            2,
            1,
            4,
            "Identical gears in series in the coupling (2: the gears of two cars, v_1 = v/2 of (9.9))",
        ),
        Variable::parameter("S_0", p.s0, 1.0, 1e8, "N", "MN", "Pretension S_0 (Table 9.1)"),
        Variable::parameter("r", p.r, 0.01, 1e3, "1/m", "", "r of (9.9) (Table 9.1): the gas volume vanishes at q = 1/r"),
        Variable::parameter("n", p.n, 1.0001, 5.0, "", "", "Polytropic index n of (9.9) (Table 9.1), > 1"),
        Variable::parameter("p_2", p.p2, 0.0, 1e4, "s2/m2", "", "Hydraulic coefficient p_2 of phi = p_2 v_1^2 (9.9) (Table 9.1)"),
        Variable::parameter("xi", 3.0, 0.0, 1e3, "", "", "Factor xi of p_2 on release, sign(q v) = -1 (line 2224; 3 in Figure 9.1)"),
        Variable::parameter(
            "stroke",
            p.stroke,
            1e-4,
            1.0,
            "m",
            "mm",
            "Stroke Delta of one gear to the plunger's stop (0.92/r: 44 S_0 (GA-100), 73 S_0 (GA-500) there)",
        ),
        Variable::parameter(
            "k_liquid",
            320e6,
            1e5,
            1e13,
            "N/m",
            "MN/m",
            "Liquid stiffness k_lq = E_lq F/Delta of (9.15) (the GA-500's 320 MN/m, line 1651)",
        ),
        Variable::parameter("k_k", 1e9, 1e5, 1e13, "N/m", "MN/m", "Structure element k: stiffness beyond the plunger's stop (beta_mode 0, 1); in series with the plunger throughout with beta_mode 2"),
        Variable::integer_parameter(
            "beta_mode",
            0,
            0,
            2,
            "Hydraulic resistance: 0 p_2 S_R v^2 (9.9); 1 beta(q) v|v| from the table beta_q_i, beta_i (9.18); 2 the optimal beta_opt(q) (9.24) for opt_mass, opt_force, opt_stroke",
        ),
        Variable::integer_parameter("n_beta", 2, 2, TABLE_POINTS as i32, "Points of the beta(q) table in use (beta_mode = 1)"),
        Variable::parameter("beta_q_1", 0.0, 0.0, 1.0, "m", "mm", "beta(q) table: compression of point 1 (strictly increasing)"),
        Variable::parameter("beta_q_2", 0.1, 0.0, 1.0, "m", "mm", "beta(q) table: compression of point 2"),
        Variable::parameter("beta_q_3", 0.0, 0.0, 1.0, "m", "mm", "beta(q) table: compression of point 3"),
        Variable::parameter("beta_q_4", 0.0, 0.0, 1.0, "m", "mm", "beta(q) table: compression of point 4"),
        Variable::parameter("beta_q_5", 0.0, 0.0, 1.0, "m", "mm", "beta(q) table: compression of point 5"),
        Variable::parameter("beta_q_6", 0.0, 0.0, 1.0, "m", "mm", "beta(q) table: compression of point 6"),
        Variable::parameter("beta_1", p.p2 * p.s0, 0.0, 1e12, "N.s2/m2", "kN.s2/m2", "beta(q) table: resistance at point 1 (default p_2 S_0)"),
        Variable::parameter("beta_2", p.p2 * p.s0, 0.0, 1e12, "N.s2/m2", "kN.s2/m2", "beta(q) table: resistance at point 2"),
        Variable::parameter("beta_3", 0.0, 0.0, 1e12, "N.s2/m2", "kN.s2/m2", "beta(q) table: resistance at point 3"),
        Variable::parameter("beta_4", 0.0, 0.0, 1e12, "N.s2/m2", "kN.s2/m2", "beta(q) table: resistance at point 4"),
        Variable::parameter("beta_5", 0.0, 0.0, 1e12, "N.s2/m2", "kN.s2/m2", "beta(q) table: resistance at point 5"),
        Variable::parameter("beta_6", 0.0, 0.0, 1e12, "N.s2/m2", "kN.s2/m2", "beta(q) table: resistance at point 6"),
        Variable::parameter("opt_mass", 85e3, 1.0, 1e7, "kg", "", "(9.24): mass m of the collision per gear (the car mass for two equal cars)"),
        Variable::parameter("opt_force", 1e6, 1.0, 1e8, "N", "MN", "(9.24): the constant force S_bar the gear is to hold"),
        Variable::parameter("opt_stroke", 0.7 * p.stroke, 1e-4, 1.0, "m", "mm", "(9.24): the stroke q_bar over which it holds it; with beta_mode 2 the plunger's stop is there (default 0.7 stroke)"),
        crate::models::yoke::ARRANGEMENT,
    ]);
    // S (and the work of an instantaneous displacement, and q*) follow v at once.
    t[coupling::S] = t[coupling::S].depending_on(BOTH);
    t[coupling::W] = t[coupling::W].depending_on(BOTH);
    t[coupling::E_ABS] = t[coupling::E_ABS].depending_on(BOTH);
    t[coupling::FIRST_MODEL_VR] = t[coupling::FIRST_MODEL_VR].depending_on(BOTH);
    t
}

static VARS: [[Variable; N_VARS]; 3] = [variables(&PRESETS[0]), variables(&PRESETS[1]), variables(&PRESETS[2])];
/// The value references, the same in every preset.
const V0: [Variable; N_VARS] = variables(&PRESETS[0]);

crate::value_refs!(
    &V0;
    X_GEAR = "x_gear",
    S_R = "S_R",
    Q_GEAR = "q_gear",
    N_GEARS = "n_gears",
    S_0 = "S_0",
    R = "r",
    N = "n",
    P_2 = "p_2",
    XI = "xi",
    STROKE = "stroke",
    K_LIQUID = "k_liquid",
    K_K = "k_k",
    BETA_MODE = "beta_mode",
    N_BETA = "n_beta",
    BETA_Q_1 = "beta_q_1",
    BETA_1 = "beta_1",
    OPT_MASS = "opt_mass",
    OPT_FORCE = "opt_force",
    OPT_STROKE = "opt_stroke"
);

const fn meta(i: usize, variables: &'static [Variable]) -> ModelMeta {
    let p = &PRESETS[i];
    ModelMeta {
        model_identifier: p.id,
        model_name: p.id,
        description: "Approximated hydro-gas draft gear (monograph chapter 9, (9.9)) with the parameters of Table 9.1",
        variables,
        units: crate::models::units::RAILWAY,
        default_stop_time: 2.0,
        default_step_size: 1e-3,
        kind: crate::fmi::meta::DeviceKind::DraftGear,
        docs: ModelDocs {
            summary: "The four-parameter model chapter 9 fits to the tests of the GA-100 and GA-500 hydro-gas gears: a polytropic gas \
force S_0 (1 - r q)^-n raised by the oil's resistance p_2 v^2 while the gear is compressed and lowered by xi p_2 v^2 while it releases. \
No internal state (beta_mode 0 and 1): the force follows q and v. With the optimal beta_opt(q) (beta_mode 2) the plunger is in series with element k and its compression is a state: beyond the energy it was laid out for, the gear closes at q_bar and element k takes the rest, bounded and independent of the host step. In a yoke (arrangement 0, the default) the gear is compressed by |q| in draft and buff alike. The closed forms (9.10)-(9.13) for the largest force and compression in a collision of \
two cars are in `railfmu estimate collision`.",
            source: "Manashkin, Myamlin, Prikhodko (2007), chapter 9 (lines 2165-2300), Table 9.1.",
            equations: &[
                (
                    "(9.9)",
                    "S = S_0 (1 - r q)^-n (1 + p_2 v_1^2) compressing, (1 - xi p_2 v_1^2) releasing (not below 0); q, v_1 of one gear.",
                ),
                ("(9.4)", "E_stored = n_gears Pi(q), Pi(q) = S_0/(r (n - 1)) ((1 - r q)^(1-n) - 1); E_abs = W - E_stored."),
                (
                    "(9.10)",
                    "q_m = (1 - [1 + alpha_1 ln(1 + phi_10)]^(1/(1-n)))/r, q_s = (1 - alpha_2)/r, alpha_1 = m r (n-1)/(2 p_2 S_0), \
alpha_2 = (2 p_2 S_0/(m n r))^(1/(n-1)), phi_10 = p_2 v_10^2.",
                ),
                (
                    "(9.11)-(9.13)",
                    "S_m = S_0 [1 + alpha_1 ln(1 + phi_10)]^(n/(n-1)) if q_s >= q_m; S_0 alpha_2^-n e^-gamma (1 + phi_10) if \
0 < q_s < q_m (printed e^+gamma, a sign misprint); S_0 (1 + phi_10) if q_s <= 0.",
                ),
                ("(9.14)", "Along a collision: S = S_R (1 + phi_10)^xi_1 exp(xi_1 (1 - (1 - r q)^(1-n))/alpha_1), xi_1 = 1 compressing, -xi released."),
                ("(9.15)-(9.16)", "q* = q + (S - |q|/Delta (S - S_0 (1 - r q)^-n))/k_lq."),
                (
                    "pretension",
                    "The liquid takes the pretension before the plunger moves: S = k_lq u for u < S_0/k_lq (0.31 mm for the GA-500), (9.9) at \
q = u - S_0/k_lq beyond, so the force passes through 0 continuously and a coupling at rest holds any force between -S_0 and S_0.",
                ),
                ("(9.17)", "Optimal p_2 = 0.5 m r / S_0."),
                ("(9.18)", "beta_mode 1: S = S_R(q) + beta(q) v_1|v_1| (xi beta on release), beta(q) linear in a table of up to 6 points."),
                ("(9.24)", "beta_mode 2: beta_opt(q) = 0.5 m (1 - S_R(q)/S_bar)/(q_bar - q): the collision (9.23) 0.5 m V_bar = S_bar q_bar taken at the constant force S_bar over the stroke q_bar (needs S_R(q_bar) <= S_bar); in series with element k: k_k (u - x) = S_R(x) + beta_opt(x) dx/dt |dx/dt| (xi beta_opt returning), the plunger x at rest on its stop at q_bar, implicit midpoint sub-steps of 20 us."),
            ],
            defaults: "<ul><li>S_0, r, n, p_2: Table 9.1 (line 2257); the GA100_Elastic preset takes the bracketed p_2 = 7.2.</li>\
<li>xi = 3: Figure 9.1's dashed lines.</li><li>stroke 0.92/r, k_liquid 320 MN/m (chapter 6's GA-500), k_k: documented choices.</li></ul>",
            example: "Two loaded eight-wheel gondola cars (85 t) at 16.2 km/h through two GA-500 gears: about 2.4 MN at about 100 mm, \
as the estimate and Table 9.3 give.",
            computed: None,
        },
    }
}

pub static METAS: [ModelMeta; 3] = [meta(0, &VARS[0]), meta(1, &VARS[1]), meta(2, &VARS[2])];
static VARIANTS: [&ModelMeta; 3] = [&METAS[0], &METAS[1], &METAS[2]];

/// The plunger grid of beta_mode 2 [s]: the series' time constant 2·√(β·S)/k_k is about
/// 1 ms at the start of a GA-500 collision, so the midpoint rule's error is ~1e-4.
const SERIES_SUBSTEP: f64 = 2e-5;

/// The FMU model.
#[derive(Clone, Debug)]
pub struct ApproximatedHydroGasGear {
    a: Approx,
    resistance: Resistance,
    n_gears: f64,
    stroke: f64,
    liquid: Liquid,
    k_k: f64,
    /// With β_opt (beta_mode 2): the plunger in series with element k, and its
    /// compression `x`, a state (see [`plunger`](super::plunger)).
    series: Option<Series>,
    x: f64,
    /// Compression of one gear, its rate, the energy dissipated (W = E_abs + E_stored
    /// exactly), the last sub-step's power.
    q: f64,
    v: f64,
    absorbed: f64,
    power: f64,
}

impl ApproximatedHydroGasGear {
    /// The parameters of (9.9) of an FMU's parameter values (the estimate command reads
    /// them from any FMU of this family), every one checked.
    pub fn approx(values: &[f64]) -> Result<Approx, String> {
        let a = Approx { s0: values[S_0], r: values[R], n: values[N], p2: values[P_2], xi: values[XI] };
        if a.s0.is_nan() || a.s0 <= 0.0 {
            return Err(format!("S_0 = {}: must be > 0", a.s0));
        }
        if a.n.is_nan() || a.n <= 1.0 {
            return Err(format!("n = {}: must be > 1", a.n));
        }
        if a.p2.is_nan() || a.p2 < 0.0 {
            return Err(format!("p_2 = {}: must be >= 0", a.p2));
        }
        Ok(a)
    }

    /// The hydraulic resistance of the parameters, checked.
    fn resistance(values: &[f64], a: &Approx, stroke: f64) -> Result<Resistance, String> {
        match values[BETA_MODE] as i64 {
            0 => Ok(Resistance::Proportional),
            1 => {
                let table = crate::models::beta_table::BetaTable::from_values(
                    values,
                    values[N_BETA],
                    BETA_Q_1,
                    BETA_1,
                    0.0,
                    |i| format!("beta_q_{i}"),
                    |i| format!("beta_{i}"),
                )?;
                Ok(Resistance::Table(table))
            }
            _ => {
                let (m, force, q_bar) = (values[OPT_MASS], values[OPT_FORCE], values[OPT_STROKE]);
                if q_bar > stroke {
                    return Err(format!("opt_stroke = {q_bar} m must not exceed stroke = {stroke} m"));
                }
                if values[XI] <= 0.0 {
                    return Err(format!(
                        "xi = {}: beta_mode 2 needs xi > 0 (the plunger would return from its stop without resistance)",
                        values[XI]
                    ));
                }
                let s_end = a.gas_force(q_bar);
                if s_end > force {
                    return Err(format!(
                        "opt_force = {force} N is below the gas force S_R(opt_stroke) = {s_end:.6e} N: (9.24) needs S_R(q_bar) <= S_bar"
                    ));
                }
                Ok(Resistance::Optimal { m, force, stroke: q_bar })
            }
        }
    }

    /// The compression the liquid takes before the plunger moves: (9.15)'s liquid, loaded
    /// up to the pretension S₀ while the pretension holds the plunger on its stop.
    fn pretension_zone(&self) -> f64 {
        self.a.s0 / self.liquid.k
    }

    /// The plunger's compression q of (9.9) at the gear's compression u (beta_mode 0, 1):
    /// u less the liquid's pretension zone, up to the stroke.
    fn plunger_at(&self, u: f64) -> f64 {
        (u - self.pretension_zone()).clamp(0.0, self.stroke)
    }

    /// Gear force [N] (compression positive) and stored energy of one gear at its
    /// compression u. The liquid carries the pretension first (S = k_lq·u for u below
    /// S₀/k_lq, 0.3 mm for the GA-500), so that the force passes through 0 continuously:
    /// a coupling at rest holds any force between −S₀ and S₀ (a jump of 2·S₀ at q = 0
    /// made it chatter across it, ±S₀ at every step). Beyond it (9.9) at the plunger's q.
    fn gear(&self, u: f64, v: f64) -> (f64, f64) {
        if let Some(series) = &self.series {
            return (series.force(u, self.x), series.stored(u, self.x));
        }
        let zone = self.pretension_zone();
        let liquid = 0.5 * self.a.s0 * zone;
        if u <= 0.0 {
            (0.0, 0.0)
        } else if u <= zone {
            (self.liquid.k * u, 0.5 * self.liquid.k * u * u)
        } else if u - zone <= self.stroke {
            let q = u - zone;
            (self.resistance.force(&self.a, q, v), liquid + self.a.gas_energy(q))
        } else {
            let d = u - zone - self.stroke;
            (
                self.a.gas_force(self.stroke) + self.k_k * d,
                liquid + self.a.gas_energy(self.stroke) + self.a.gas_force(self.stroke) * d + 0.5 * self.k_k * d * d,
            )
        }
    }
}

impl CouplingModel for ApproximatedHydroGasGear {
    fn variants() -> &'static [&'static ModelMeta] {
        &VARIANTS
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let a = Self::approx(values)?;
        let stroke = values[STROKE];
        if a.r * stroke >= 1.0 {
            return Err(format!("r*stroke = {} * {stroke}: must be < 1 (the gas volume would vanish)", a.r));
        }
        let n_gears = values[N_GEARS];
        if a.s0 / values[K_LIQUID] >= 0.5 * stroke {
            return Err(format!(
                "k_liquid = {} N/m: the liquid would take the pretension S_0 = {} N over {:.4} m, more than half the stroke {stroke} m",
                values[K_LIQUID],
                a.s0,
                a.s0 / values[K_LIQUID]
            ));
        }
        let resistance = Self::resistance(values, &a, stroke)?;
        // (9.24)'s β grows without bound at q̄: there the plunger stands on its stop.
        let stroke = if let Resistance::Optimal { stroke: q_bar, .. } = resistance { q_bar } else { stroke };
        let mut m = ApproximatedHydroGasGear {
            a,
            resistance,
            n_gears,
            stroke,
            liquid: Liquid { k: values[K_LIQUID], stroke },
            k_k: values[K_K],
            series: None,
            x: 0.0,
            q: 0.0,
            v: 0.0,
            absorbed: 0.0,
            power: 0.0,
        };
        m.q = (-values[coupling::Q]).max(0.0) / n_gears;
        if let Resistance::Optimal { .. } = resistance {
            let series = Series { a, resistance, k_k: m.k_k, stroke };
            // A start displacement finds the plunger at rest where element k balances the gas.
            m.x = series.rest(m.q);
            m.series = Some(series);
        }
        // W starts at the stored energy of the start displacement (W = E_abs + E_stored).
        Ok(m)
    }

    fn max_substep(&self) -> f64 {
        // Stateless: any sub-step is exact for the linear path of q; the plunger of
        // (9.24) in series with element k is a state, stepped on a grid of its own.
        if self.series.is_some() {
            SERIES_SUBSTEP
        } else {
            f64::INFINITY
        }
    }

    fn substep(&mut self, inputs: &[f64], dt: f64) {
        let q1 = (-inputs[coupling::Q]).max(0.0) / self.n_gears;
        let v = -inputs[coupling::V] / self.n_gears;
        let (q0, n) = (self.q, self.n_gears);
        // The work is the stored energy's change (gas and stop) plus the hydraulic part.
        let (a0, a1) = (self.plunger_at(q0), self.plunger_at(q1));
        let gas_part = self.a.gas_energy(a1) - self.a.gas_energy(a0);
        // The hydraulic part ∫(S − S_R) dq: exact for (9.9) along the linear path at the
        // constant rate v, Simpson for (9.18); its terms share one sign, so it is ≥ 0.
        // An instantaneous displacement (dt = 0: the host's q departing from where the
        // last step took it) moves the gas without the oil's resistance.
        let hydraulic = match self.resistance {
            _ if dt == 0.0 => 0.0,
            // The plunger's step; in no time it holds and element k takes the jump.
            Resistance::Optimal { .. } => {
                let series = self.series.expect("beta_mode 2 has its series");
                let (x1, d) = series.step(self.x, q0, q1, dt);
                self.x = x1;
                d
            }
            Resistance::Proportional => (self.a.hydraulic_factor(v) - 1.0) * gas_part,
            r => crate::numeric::simpson(a0, a1, 8, |q| r.force(&self.a, q, v) - self.a.gas_force(q)),
        };
        let dissipated = n * hydraulic.max(0.0);
        self.absorbed += dissipated;
        if dt > 0.0 {
            self.power = dissipated / dt;
        }
        self.q = q1;
        self.v = v;
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let (s, stored) = self.gear(self.q, self.v);
        let stored = self.n_gears * stored;
        coupling::write_interface(
            values,
            &coupling::Outputs { force: -s, work: self.absorbed + stored, absorbed: self.absorbed, power: self.power, stored },
        );
        let q_gear = if self.series.is_some() { self.x } else { self.plunger_at(self.q) };
        let q = q_gear.min(self.stroke);
        let s_r = self.a.gas_force(q);
        values[S_R] = s_r;
        values[Q_GEAR] = q_gear;
        // (9.15)-(9.16).
        values[X_GEAR] = q_gear + (s - q / self.liquid.stroke * (s - s_r)) / self.liquid.k;
    }

    fn save_state(&self) -> Vec<f64> {
        vec![self.q, self.v, self.absorbed, self.power, self.x]
    }

    fn load_state(&mut self, s: &[f64]) -> Result<(), String> {
        let [q, v, absorbed, power, x] = s else { return Err(format!("expected 5 state values, got {}", s.len())) };
        let plunger_ok = (0.0..=self.stroke).contains(x) && (self.series.is_some() || *x == 0.0);
        if !(q.is_finite() && *q >= 0.0 && v.is_finite() && absorbed.is_finite() && *absorbed >= 0.0 && power.is_finite() && plunger_ok) {
            return Err("state outside the model's domain".into());
        }
        (self.q, self.v, self.absorbed, self.power, self.x) = (*q, *v, *absorbed, *power, *x);
        Ok(())
    }
}

#[cfg(test)]
#[path = "fmu_tests.rs"]
mod fmu_tests;
