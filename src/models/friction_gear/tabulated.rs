//! `DraftGear` FMUs: the gear coupling with tabulated characteristics (2.9)-(2.10),
//! one binary serving every catalogue preset (chapter 1) as its own FMU.

use super::curve::Curve;
use super::gear::GearLaw;
use super::physics::{self, Coupling, CouplingParams, GearSet, Plastic, RunningIn};
use crate::coupling;
use crate::fmi::meta::{vr_of, ModelDocs, Variable};
use crate::thermal::ThermalParams;

/// Largest number of junction points of a table.
pub const MAX_POINTS: usize = 12;

/// The numbers that make one preset: every parameter's start value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GearData {
    /// Loading junction points (x [m], S [N]); the first `n` are used.
    pub loading: [(f64, f64); MAX_POINTS],
    pub n: usize,
    pub eta: f64,
    /// Own unloading table (2.10); `n_u = 0`: S_u = (1 − η)·S_l (2.6).
    pub unloading: [(f64, f64); MAX_POINTS],
    pub n_u: usize,
    pub k_b: f64,
    pub k_k: f64,
    pub beta_k: f64,
    pub gap: f64,
    pub n_gears: i32,
    pub c_housing: f64,
    pub g_housing: f64,
    /// Elastic spring part in series with each gear (TsNII-N6): junction points of its
    /// force S(x), loading and unloading alike; the first `n_s` are used (0: none).
    pub spring: [(f64, f64); MAX_POINTS],
    pub n_s: usize,
    /// Hydraulic booster in each gear (chapter 1's hydro-friction gears): β_h [N·s²/m²]
    /// (0: none), its differential valve's force [N] (0: no valve), and the part
    /// proportional to the friction unit's force p₂ [s²/m²] (the elastomer gears).
    pub booster_beta: f64,
    pub booster_valve: f64,
    pub booster_p2: f64,
}

/// Names of one gear's parameter block (with a prefix in the two-gear layout).
pub struct BlockNames {
    pub n_points: &'static str,
    pub x: [&'static str; MAX_POINTS],
    pub s: [&'static str; MAX_POINTS],
    pub eta: &'static str,
    pub n_points_u: &'static str,
    pub xu: [&'static str; MAX_POINTS],
    pub su: [&'static str; MAX_POINTS],
    pub k_b: &'static str,
    pub c_housing: &'static str,
    pub g_housing: &'static str,
}

macro_rules! numbered {
    ($p:literal, $q:literal) => {
        [
            concat!($p, $q, "1"),
            concat!($p, $q, "2"),
            concat!($p, $q, "3"),
            concat!($p, $q, "4"),
            concat!($p, $q, "5"),
            concat!($p, $q, "6"),
            concat!($p, $q, "7"),
            concat!($p, $q, "8"),
            concat!($p, $q, "9"),
            concat!($p, $q, "10"),
            concat!($p, $q, "11"),
            concat!($p, $q, "12"),
        ]
    };
}

macro_rules! block_names {
    ($p:literal) => {
        BlockNames {
            n_points: concat!($p, "n_points"),
            x: numbered!($p, "x_"),
            s: numbered!($p, "S_"),
            eta: concat!($p, "eta"),
            n_points_u: concat!($p, "n_points_u"),
            xu: numbered!($p, "xu_"),
            su: numbered!($p, "Su_"),
            k_b: concat!($p, "k_b"),
            c_housing: concat!($p, "C_housing"),
            g_housing: concat!($p, "G_housing"),
        }
    };
}

pub const SINGLE: BlockNames = block_names!("");
pub const GEAR_1: BlockNames = block_names!("g1_");
pub const GEAR_2: BlockNames = block_names!("g2_");

/// Offsets of a gear's parameter block.
pub const B_N_POINTS: usize = 0;
pub const B_X_1: usize = 1;
pub const B_S_1: usize = B_X_1 + MAX_POINTS;
pub const B_ETA: usize = B_S_1 + MAX_POINTS;
pub const B_N_POINTS_U: usize = B_ETA + 1;
pub const B_XU_1: usize = B_N_POINTS_U + 1;
pub const B_SU_1: usize = B_XU_1 + MAX_POINTS;
pub const B_K_B: usize = B_SU_1 + MAX_POINTS;
pub const B_C_HOUSING: usize = B_K_B + 1;
pub const B_G_HOUSING: usize = B_K_B + 2;
pub const BLOCK: usize = B_G_HOUSING + 1;

/// A junction point of a tabulated line as its two parameters: the compression x [m],
/// shown in mm, and the force S [N], shown in kN.
const fn junction(names: (&'static str, &'static str), point: (f64, f64), about: (&'static str, &'static str)) -> [Variable; 2] {
    [
        Variable::parameter(names.0, point.0, 0.0, 1.0, "m", "mm", about.0),
        Variable::parameter(names.1, point.1, 0.0, 1e8, "N", "kN", about.1),
    ]
}

/// Writes a gear's parameter block at value reference `at` of `vars`.
const fn write_block<const N: usize>(vars: &mut [Variable; N], at: usize, n: &BlockNames, d: &GearData) {
    vars[at + B_N_POINTS] = Variable::integer_parameter(
        n.n_points,
        d.n as i32,
        2,
        MAX_POINTS as i32,
        "Number of junction points (x_j, S_j) of the loading branch used (2.9); x_1 = 0, the last x is the stroke",
    );
    let mut j = 0;
    while j < MAX_POINTS {
        [vars[at + B_X_1 + j], vars[at + B_S_1 + j]] = junction(
            (n.x[j], n.s[j]),
            d.loading[j],
            (
                "Loading branch junction point: gear compression x_j (2.9)",
                "Loading branch junction point: force S_lj (2.9); a lower S_l,j+1 is a grasp release",
            ),
        );
        [vars[at + B_XU_1 + j], vars[at + B_SU_1 + j]] = junction(
            (n.xu[j], n.su[j]),
            d.unloading[j],
            ("Own unloading branch junction point: gear compression (2.10)", "Own unloading branch junction point: force (2.10)"),
        );
        j += 1;
    }
    vars[at + B_ETA] = Variable::parameter(
        n.eta,
        d.eta,
        0.0,
        0.999,
        "",
        "",
        "Irreversible energy absorption coefficient eta: S_u = (1-eta)*S_l (2.6) when n_points_u = 0",
    );
    vars[at + B_N_POINTS_U] = Variable::integer_parameter(
        n.n_points_u,
        d.n_u as i32,
        0,
        MAX_POINTS as i32,
        "Junction points of an own unloading branch (2.10); 0: S_u = (1-eta)*S_l",
    );
    vars[at + B_K_B] = Variable::parameter(
        n.k_b,
        d.k_b,
        0.0,
        1e13,
        "N/m",
        "MN/m",
        "Transition stiffness k_b (k_bc for rubber-metal gears) of the stuck branch (2.2)",
    );
    vars[at + B_C_HOUSING] = Variable::parameter(n.c_housing, d.c_housing, 1.0, 1e9, "J/K", "kJ/K", "Heat capacity of one gear housing");
    vars[at + B_G_HOUSING] =
        Variable::parameter(n.g_housing, d.g_housing, 0.0, 1e7, "W/K", "", "Heat-transfer conductance from one gear housing to ambient");
}

/// A table of `count` junction points with its x column at `x0` and its S column at `s0`.
fn table(values: &[f64], count: f64, x0: usize, s0: usize, what: &str) -> Result<Curve, String> {
    let pts = (0..count as usize).map(|j| (values[x0 + j], values[s0 + j])).collect();
    Curve::new(pts).map_err(|e| format!("{what}: {e}"))
}

/// The loading and unloading lines of the gear's parameter block at `at`.
fn read_lines(values: &[f64], at: usize, n: &BlockNames) -> Result<(Curve, Curve), String> {
    let loading = table(values, values[at + B_N_POINTS], at + B_X_1, at + B_S_1, &format!("loading table {}.., {}..", n.x[0], n.s[0]))?;
    let unloading = if values[at + B_N_POINTS_U] == 0.0 {
        loading.scaled(1.0 - values[at + B_ETA])
    } else {
        let what = format!("unloading table {}.., {}..", n.xu[0], n.su[0]);
        table(values, values[at + B_N_POINTS_U], at + B_XU_1, at + B_SU_1, &what)?
    };
    Ok((loading, unloading))
}

/// Reads a gear's parameter block at value reference `at`.
fn read_block(values: &[f64], at: usize, n: &BlockNames, ambient: f64) -> Result<GearSet, String> {
    let (loading, unloading) = read_lines(values, at, n)?;
    if values[at + B_C_HOUSING] <= 0.0 {
        return Err(format!("{} = {}: must be > 0", n.c_housing, values[at + B_C_HOUSING]));
    }
    let law = GearLaw::new(loading, unloading, values[at + B_K_B]).map_err(|e| e.replace("k_b =", &format!("{} =", n.k_b)))?;
    let thermal = ThermalParams { capacity: values[at + B_C_HOUSING], conductance: values[at + B_G_HOUSING], ambient };
    Ok(GearSet { law, count: 1.0, thermal, running_in: None, booster: None })
}

// The one-gear-type layout: value references after the common interface (0..=6), each
// checked by name against the table at compile time (below).
pub use super::fmu::{BRANCH, Q_AMBIENT, Q_K, T_HOUSING, X_GEAR};
pub const JUMPS: usize = 12;
pub const DELTA_S_C: usize = 13;
pub const DELTA_S_T: usize = 14;
pub const GEAR: usize = 15;
pub const N_POINTS: usize = GEAR + B_N_POINTS;
pub const X_1: usize = GEAR + B_X_1;
pub const S_1: usize = GEAR + B_S_1;
pub const ETA: usize = GEAR + B_ETA;
pub const K_B: usize = GEAR + B_K_B;
pub const C_HOUSING: usize = GEAR + B_C_HOUSING;
pub const K_K: usize = GEAR + BLOCK;
pub const BETA_K: usize = K_K + 1;
pub const GAP: usize = K_K + 2;
pub const S_S: usize = K_K + 3;
pub const K_KS: usize = K_K + 4;
pub const N_GEARS: usize = K_K + 5;
pub const T_AMBIENT: usize = K_K + 6;
pub const T_START: usize = K_K + 7;
pub const H_MAX: usize = K_K + 8;
/// The spring part's block (after the rest, so that the value references before it are
/// those of the layout without one).
pub const N_POINTS_S: usize = H_MAX + 1;
pub const XS_1: usize = N_POINTS_S + 1;
pub const SS_1: usize = XS_1 + MAX_POINTS;
pub const SLACK: usize = N_POINTS_S + SPRING_BLOCK;
pub const BETA_K_Q: usize = SLACK + 1;
/// The running-in block: E_r, then the run-in loading table and its η.
pub const RUN_IN_ENERGY: usize = BETA_K_Q + 1;
pub const R_N_POINTS: usize = RUN_IN_ENERGY + 1;
pub const R_X_1: usize = R_N_POINTS + 1;
pub const R_S_1: usize = R_X_1 + MAX_POINTS;
pub const R_ETA: usize = R_S_1 + MAX_POINTS;
pub const RUN_IN_EXPONENT: usize = R_ETA + 1;
/// The booster's three parameters.
pub const BOOSTER: usize = RUN_IN_EXPONENT + 1;
pub const N_VARS: usize = BOOSTER + 3;

/// Names of the run-in table's parameters.
const R_X: [&str; MAX_POINTS] = numbered!("r_", "x_");
const R_S: [&str; MAX_POINTS] = numbered!("r_", "S_");

/// The default exponent n of the running-in curve α = 1 − e^(−(W_f/E_r)ⁿ).
pub const RUN_IN_EXPONENT_DEFAULT: f64 = 3.0;

/// The default running-in energy E_r of a gear with absorption coefficient η: 95 % of
/// the way (α = 0.95, (W_f/E_r)ⁿ = ln 20) after the friction work η·0.5 MJ of the
/// 0.5 MJ of impacts that 10.1.2 introduces before the collision test (line 2785), the
/// energy after which the method takes a spring-friction gear as run in. With n = 3 the
/// few drops of the as-delivered series (η·0.1 MJ) move it 2.4 % of the way.
pub const fn running_in_energy(eta: f64) -> f64 {
    eta * 0.5e6 / 1.441_779_164_749_446 // (ln 20)^(1/3)
}

/// The running-in block at `at`: the energy E_r of `d` (0: the gear does not run in)
/// and the run-in tables of `r`.
const fn running_in_parameters<const N: usize>(v: &mut [Variable; N], at: usize, d: &GearData, r: &GearData, runs_in: bool) {
    v[at] = Variable::parameter(
        "run_in_energy",
        if runs_in { running_in_energy(d.eta) } else { 0.0 },
        0.0,
        1e12,
        "J",
        "kJ",
        "Running-in energy E_r of one gear: friction work over which the characteristic covers 1 - 1/e of the way from the \
tables above (as delivered) to the run-in table r_* (alpha = 1 - exp(-(W_f/E_r)^n), renewed each time the gear is back at rest); 0: no running-in. \
Default: 95 % of the way after the friction work eta*0.5 MJ with n = 3 (the 0.5 MJ of impacts of 10.1.2 before the collision test)",
    );
    table_block(
        v,
        at + 1,
        ("r_n_points", R_X, R_S),
        (r.n, 2, &r.loading),
        (
            "Junction points of the run-in loading table (used when run_in_energy > 0); its last x is the stroke",
            "Run-in loading table junction point: gear compression",
            "Run-in loading table junction point: force",
        ),
    );
    v[at + 2 + 2 * MAX_POINTS] = Variable::parameter(
        "r_eta",
        r.eta,
        0.0,
        0.999,
        "",
        "",
        "Irreversible energy absorption coefficient of the run-in gear: its unloading line is (1-r_eta) times its loading table",
    );
    v[at + 3 + 2 * MAX_POINTS] = Variable::parameter(
        "run_in_exponent",
        RUN_IN_EXPONENT_DEFAULT,
        0.1,
        10.0,
        "",
        "",
        "Exponent n of the running-in curve alpha = 1 - exp(-(W_f/E_r)^n); 3 (the default): the few drops of the as-delivered series \
(0.1 MJ) move the gear 2.4 % of the way, 0.5 MJ of impacts 95 %",
    );
}

/// Names of a spring part's block (with a prefix in the two-gear layout).
pub struct SpringNames {
    pub n_points: &'static str,
    pub x: [&'static str; MAX_POINTS],
    pub s: [&'static str; MAX_POINTS],
}

pub const SPRING: SpringNames = SpringNames { n_points: "n_points_s", x: numbered!("", "xs_"), s: numbered!("", "Ss_") };
pub const SPRING_1: SpringNames = SpringNames { n_points: "g1_n_points_s", x: numbered!("g1_", "xs_"), s: numbered!("g1_", "Ss_") };

/// The size of a spring part's block: n_points_s, then the x and the S column.
pub const SPRING_BLOCK: usize = 1 + 2 * MAX_POINTS;

/// Writes a spring part's block at value reference `at`.
const fn spring_parameters<const N: usize>(v: &mut [Variable; N], at: usize, n: &SpringNames, d: &GearData) {
    table_block(
        v,
        at,
        (n.n_points, n.x, n.s),
        (d.n_s, 0, &d.spring),
        (
            "Junction points of an elastic spring part in series with each gear (TsNII-N6's spring part); 0: none",
            "Spring part junction point: its compression (the first at 0, the last where it is solid)",
            "Spring part junction point: its force, the same loading and unloading",
        ),
    );
}

/// A table's block at `at`: the number of its junction points used (`count`, at least
/// `min`), then its x and its S column (`points`), with their names and descriptions.
#[allow(clippy::type_complexity)]
const fn table_block<const N: usize>(
    v: &mut [Variable; N],
    at: usize,
    names: (&'static str, [&'static str; MAX_POINTS], [&'static str; MAX_POINTS]),
    table: (usize, i32, &[(f64, f64); MAX_POINTS]),
    about: (&'static str, &'static str, &'static str),
) {
    v[at] = Variable::integer_parameter(names.0, table.0 as i32, table.1, MAX_POINTS as i32, about.0);
    let mut j = 0;
    while j < MAX_POINTS {
        [v[at + 1 + j], v[at + 1 + MAX_POINTS + j]] = junction((names.1[j], names.2[j]), table.2[j], (about.1, about.2));
        j += 1;
    }
}

/// The spring part of each gear from the block at `at`, elastic (one branch both ways,
/// no heat), or None; errors name the variables.
fn read_spring(values: &[f64], at: usize, names: &SpringNames, gear: &GearSet, k_b: &str) -> Result<Option<GearSet>, String> {
    let n = values[at] as usize;
    if n == 0 {
        return Ok(None);
    }
    if n < 2 {
        return Err(format!("{} = {n}: a spring part needs at least 2 junction points (0: none)", names.n_points));
    }
    let (x, s) = (|j: usize| values[at + 1 + j], |j: usize| values[at + 1 + MAX_POINTS + j]);
    if x(0) != 0.0 {
        return Err(format!("{} = {}: the spring part's first junction is at 0", names.x[0], x(0)));
    }
    for j in 1..n {
        if x(j).partial_cmp(&x(j - 1)) != Some(std::cmp::Ordering::Greater) {
            return Err(format!("{} = {} after {} = {}: the junctions must rise", names.x[j], x(j), names.x[j - 1], x(j - 1)));
        }
        if s(j).is_nan() || s(j) < s(j - 1) {
            return Err(format!(
                "{} = {} after {} = {}: the forces must not fall (an elastic part cannot grasp)",
                names.s[j],
                s(j),
                names.s[j - 1],
                s(j - 1)
            ));
        }
    }
    if s(0).is_nan() || s(0) < 0.0 || !s(n - 1).is_finite() {
        return Err(format!("{} = {}: the forces must be finite and >= 0", names.s[0], s(0)));
    }
    let line = Curve::new((0..n).map(|j| (x(j), s(j))).collect()).map_err(|e| format!("spring part {}..: {e}", names.x[0]))?;
    let law = GearLaw::new(line.clone(), line, gear.law.k_b)
        .map_err(|e| format!("spring part: {}", e.replace("k_b =", &format!("{k_b} =")).replace("loading branch", "spring part")))?;
    Ok(Some(GearSet { law, count: gear.count, thermal: gear.thermal, running_in: None, booster: None }))
}

/// S_s at or above this switches plasticity of element k off.
pub const NO_YIELD: f64 = 1e10;

/// Outputs shared by both layouts, written at their value references.
const fn coupling_outputs<const N: usize>(v: &mut [Variable; N], q_k: usize, jumps: usize, delta_s: usize) {
    v[q_k] = Variable::output(
        "q_k",
        "m",
        "mm",
        None,
        true,
        "Elastic deformation of the structure element k (car structure and fixtures), signed like q",
    );
    v[jumps] = Variable::integer_output(
        "n_jumps",
        0,
        i32::MAX,
        "Grasp releases so far: jumps over descending segments of the loading tables (2.9)",
    );
    v[delta_s] = RESIDUAL_OUTPUTS[0];
    v[delta_s + 1] = RESIDUAL_OUTPUTS[1];
}

/// The residual deformations of element k, compression and tension side.
pub const RESIDUAL_OUTPUTS: [Variable; 2] = [
    Variable::output(
        "delta_s_c",
        "m",
        "mm",
        Some(0.0),
        true,
        "Residual (plastic) deformation of element k on the compression side (I.6)-(I.8): widens the free play",
    ),
    Variable::output(
        "delta_s_t",
        "m",
        "mm",
        Some(0.0),
        true,
        "Residual (plastic) deformation of element k on the tension side (I.6)-(I.8): widens the free play",
    ),
];

/// Writes the residual deformations.
pub fn write_residual(c: &Coupling, values: &mut [f64], at: usize) {
    let [t, comp] = c.residual();
    values[at] = comp;
    values[at + 1] = t;
}

/// Element k's elastic limit, the same in every friction coupling.
pub const S_S_VARIABLE: Variable = Variable::parameter(
    "S_s",
    NO_YIELD,
    0.0,
    NO_YIELD,
    "N",
    "MN",
    "Elastic limit S_s of element k (I.6)-(I.8); 1e10 N (the default) means it never yields",
);
pub const K_KS_TEXT: &str = "Stiffness k_ks of one car side of element k beyond its elastic limit (I.6)-(I.8), below k_k";

/// Plasticity of element k from S_s and k_ks (off for S_s >= [`NO_YIELD`]).
fn read_plastic(values: &[f64], s_s: usize, k_ks: usize, k_k: f64) -> Result<Option<Plastic>, String> {
    if values[s_s] >= NO_YIELD {
        return Ok(None);
    }
    if !(values[k_ks] >= 0.0 && values[k_ks] < k_k) {
        return Err(format!("k_ks = {} N/m: must be in [0, k_k = {k_k} N/m) (hardening softer than the elastic structure)", values[k_ks]));
    }
    Ok(Some(Plastic { s_s: values[s_s], k_ks: values[k_ks] }))
}

/// What `k_k` and `beta_k` mean in every friction coupling (see
/// [`CouplingParams::element_k_of_sides`]).
pub const K_K_TEXT: &str = "Stiffness k_k of one car side of element k (I.4)-(I.5): the car's structure, fixture and cargo; the coupling's element k is its car sides in series (k_k/n_gears)";
pub const BETA_K_TEXT: &str = "Viscous coefficient beta_k of one car side of element k (I.5); the coupling's is beta_k/n_gears";

/// Parameters of element k, the slack and the run, written from value reference `at`.
const fn coupling_parameters<const N: usize>(v: &mut [Variable; N], at: usize, d: &GearData) {
    v[at] = Variable::parameter("k_k", d.k_k, 1.0, 1e13, "N/m", "MN/m", K_K_TEXT);
    v[at + 1] = Variable::parameter("beta_k", d.beta_k, 0.0, 1e9, "N.s/m", "kN.s/m", BETA_K_TEXT);
    v[at + 2] = Variable::parameter(
        "gap",
        d.gap,
        0.0,
        0.5,
        "m",
        "mm",
        "Total coupler slack delta: no force while |q| <= delta/2 (I.2)-(I.3), symmetric",
    );
    v[at + 3] = S_S_VARIABLE;
    v[at + 4] = Variable::parameter("k_ks", 0.1 * d.k_k, 0.0, 1e13, "N/m", "MN/m", K_KS_TEXT);
}

const fn run_parameters<const N: usize>(v: &mut [Variable; N], at: usize) {
    v[at] = Variable::parameter("T_ambient", 293.15, 150.0, 500.0, "K", "degC", "Ambient temperature");
    v[at + 1] = Variable::parameter("T_start", 293.15, 150.0, 1000.0, "K", "degC", "Housing temperature at the start");
    v[at + 2] = super::fmu::H_MAX_VARIABLE;
}

/// The variable table of a preset (all presets share the layout, not the start values).
/// A layout filled with zeros: the tables of every preset have its names in its order,
/// so the value references above are checked against it at compile time.
const SAMPLE: GearData = GearData {
    loading: [(0.0, 0.0); MAX_POINTS],
    n: 0,
    eta: 0.0,
    unloading: [(0.0, 0.0); MAX_POINTS],
    n_u: 0,
    k_b: 0.0,
    k_k: 0.0,
    beta_k: 0.0,
    gap: 0.0,
    n_gears: 1,
    c_housing: 0.0,
    g_housing: 0.0,
    spring: [(0.0, 0.0); MAX_POINTS],
    n_s: 0,
    booster_beta: 0.0,
    booster_valve: 0.0,
    booster_p2: 0.0,
};
// A const, not a static: the compile-time checks below read it.
#[allow(clippy::large_const_arrays)]
const SINGLE_LAYOUT: [Variable; N_VARS] = variables(&SAMPLE, &SAMPLE, false);
const _: () = assert!(
    vr_of(&SINGLE_LAYOUT, "T_housing") == T_HOUSING
        && vr_of(&SINGLE_LAYOUT, "Q_ambient") == Q_AMBIENT
        && vr_of(&SINGLE_LAYOUT, "x_gear") == X_GEAR
        && vr_of(&SINGLE_LAYOUT, "q_k") == Q_K
        && vr_of(&SINGLE_LAYOUT, "branch") == BRANCH
        && vr_of(&SINGLE_LAYOUT, "n_jumps") == JUMPS
        && vr_of(&SINGLE_LAYOUT, "delta_s_c") == DELTA_S_C
        && vr_of(&SINGLE_LAYOUT, "delta_s_t") == DELTA_S_T
        && vr_of(&SINGLE_LAYOUT, "n_points") == GEAR
        && vr_of(&SINGLE_LAYOUT, "n_points") == N_POINTS
        && vr_of(&SINGLE_LAYOUT, "eta") == ETA
        && vr_of(&SINGLE_LAYOUT, "k_b") == K_B
        && vr_of(&SINGLE_LAYOUT, "C_housing") == C_HOUSING
        && vr_of(&SINGLE_LAYOUT, "k_k") == K_K
        && vr_of(&SINGLE_LAYOUT, "beta_k") == BETA_K
        && vr_of(&SINGLE_LAYOUT, "gap") == GAP
        && vr_of(&SINGLE_LAYOUT, "S_s") == S_S
        && vr_of(&SINGLE_LAYOUT, "k_ks") == K_KS
        && vr_of(&SINGLE_LAYOUT, "n_gears") == N_GEARS
        && vr_of(&SINGLE_LAYOUT, "T_ambient") == T_AMBIENT
        && vr_of(&SINGLE_LAYOUT, "T_start") == T_START
        && vr_of(&SINGLE_LAYOUT, "h_max") == H_MAX
        && vr_of(&SINGLE_LAYOUT, "run_in_energy") == RUN_IN_ENERGY
        && vr_of(&SINGLE_LAYOUT, "r_x_1") == R_X_1
        && vr_of(&SINGLE_LAYOUT, "r_S_1") == R_S_1
        && vr_of(&SINGLE_LAYOUT, "r_eta") == R_ETA
        && vr_of(&SINGLE_LAYOUT, "run_in_exponent") == RUN_IN_EXPONENT
);

/// The variable table of a preset `d`; `r`: the run-in tables it runs in to (`d` itself:
/// no running-in, `run_in_energy` = 0).
pub const fn variables(d: &GearData, r: &GearData, runs_in: bool) -> [Variable; N_VARS] {
    let mut v = coupling::table::<N_VARS>(&[coupling::INTERFACE[0]; N_VARS - 7]);
    v[T_HOUSING] =
        Variable::output("T_housing", "K", "degC", Some(0.0), true, "Lumped housing temperature of each gear, heated by its friction work");
    v[Q_AMBIENT] = Variable::output("Q_ambient", "J", "kJ", None, true, "Heat given off by all gear housings to ambient since the start");
    v[X_GEAR] =
        Variable::output("x_gear", "m", "mm", Some(0.0), true, "Compression of each gear (0 ... stroke), same in tension and compression");
    v[BRANCH] = Variable::enumeration_output(
        "branch",
        &physics::BRANCH_TYPE,
        "Branch of the characteristic: 0 gap/unloaded, 1 loading, 2 unloading, 3 stuck (dead zone, slope k_b), 4 closed",
    );
    coupling_outputs(&mut v, Q_K, JUMPS, DELTA_S_C);
    write_block(&mut v, GEAR, &SINGLE, d);
    coupling_parameters(&mut v, K_K, d);
    v[N_GEARS] = Variable::integer_parameter(
        "n_gears",
        d.n_gears,
        1,
        8,
        "Number a of identical gears in series: 1 car against a rigid stop, 2 two cars each with its gear (I.2)",
    );
    run_parameters(&mut v, T_AMBIENT);
    spring_parameters(&mut v, N_POINTS_S, &SPRING, d);
    v[SLACK] = super::fmu::SLACK_VARIABLE;
    v[BETA_K_Q] = super::fmu::BETA_K_Q_VARIABLE;
    running_in_parameters(&mut v, RUN_IN_ENERGY, d, r, runs_in);
    booster_parameters(&mut v, BOOSTER, d, None);
    v
}

/// The booster's three parameters at `at` with the start values of `d`, under the
/// one-gear layout's names or (`renamed`) other names and descriptions.
const fn booster_parameters<const N: usize>(
    v: &mut [Variable; N],
    at: usize,
    d: &GearData,
    renamed: Option<(&[&'static str; 3], &[&'static str; 3])>,
) {
    let starts = [d.booster_beta, d.booster_valve, d.booster_p2];
    let mut i = 0;
    while i < 3 {
        v[at + i] = super::fmu::BOOSTER_VARIABLES[i];
        v[at + i].start = starts[i];
        if let Some((names, texts)) = renamed {
            v[at + i].name = names[i];
            v[at + i].description = texts[i];
        }
        i += 1;
    }
}

/// Coupling parameters from a value table of the one-gear-type layout.
pub fn params(values: &[f64]) -> Result<CouplingParams, String> {
    if values[K_K] <= 0.0 {
        return Err(format!("k_k = {}: must be > 0", values[K_K]));
    }
    let mut set = GearSet { count: values[N_GEARS], ..read_block(values, GEAR, &SINGLE, values[T_AMBIENT])? };
    set.running_in = read_running_in(values, &set)?;
    let spring = read_spring(values, N_POINTS_S, &SPRING, &set, "k_b")?;
    let mut p = coupling_of(std::iter::once(set).chain(spring).collect(), values, K_K, BETA_K_Q, values[N_GEARS])?;
    super::fmu::read_booster(values, BOOSTER, ["booster_beta", "booster_valve", "booster_p2"], &mut p)?;
    Ok(p)
}

/// The running-in of the single layout's gear, None for run_in_energy = 0; both ends
/// checked as laws, errors naming the variables.
fn read_running_in(values: &[f64], set: &GearSet) -> Result<Option<RunningIn>, String> {
    let energy = values[RUN_IN_ENERGY];
    if !(energy >= 0.0 && energy.is_finite()) {
        return Err(format!("run_in_energy = {energy}: must be a finite energy >= 0 J (0: no running-in)"));
    }
    if energy == 0.0 {
        return Ok(None);
    }
    if !(values[R_ETA] >= 0.0 && values[R_ETA] < 1.0) {
        return Err(format!("r_eta = {}: must be in [0, 1)", values[R_ETA]));
    }
    let r_loading = table(values, values[R_N_POINTS], R_X_1, R_S_1, "run-in table r_x_.., r_S_..")?;
    if r_loading.stroke() != set.law.stroke() {
        let last = values[R_N_POINTS] as usize - 1;
        return Err(format!(
            "{} = {} m: the run-in table must end at the stroke of the tables as delivered, {} m",
            R_X[last],
            r_loading.stroke(),
            set.law.stroke()
        ));
    }
    let delivered = read_lines(values, GEAR, &SINGLE)?;
    let exponent = values[RUN_IN_EXPONENT];
    if !(0.1..=10.0).contains(&exponent) {
        return Err(format!("run_in_exponent = {exponent}: must be in [0.1, 10]"));
    }
    let ri = RunningIn { delivered, run_in: (r_loading.clone(), r_loading.scaled(1.0 - values[R_ETA])), energy, exponent };
    let k_b = set.law.k_b;
    ri.law(1.0, k_b).map_err(|e| format!("run-in table r_x_.., r_S_..: {}", e.replace("k_b =", "k_b (shared) =")))?;
    Ok(Some(ri))
}

/// Element k's plasticity of `sides` car sides in series: each yields at S_s and
/// hardens with k_ks (per side, like k_k), so the coupling's hardening is k_ks/sides.
pub fn plastic_of_sides(values: &[f64], s_s: usize, k_ks: usize, k_k: usize, sides: f64) -> Result<Option<Plastic>, String> {
    let mut plastic = read_plastic(values, s_s, k_ks, values[k_k])?;
    if let Some(p) = &mut plastic {
        p.k_ks /= sides;
    }
    Ok(plastic)
}

/// The coupling of gear sets and `sides` car sides of element k (each gear comes with
/// its car): element k, its plasticity (each side yields at S_s, hardening with k_ks)
/// and the slack, from the block [`coupling_parameters`] wrote at `at`.
fn coupling_of(gears: Vec<GearSet>, values: &[f64], at: usize, beta_q: usize, sides: f64) -> Result<CouplingParams, String> {
    let plastic = plastic_of_sides(values, at + 3, at + 4, at, sides)?;
    let (k_k, beta_k) = CouplingParams::element_k_of_sides(values[at], values[at + 1], sides);
    let beta_k_q = CouplingParams::beta_k_q_of_sides(values[beta_q], sides);
    Ok(CouplingParams { gears, k_k, beta_k, beta_k_q, gap: values[at + 2], plastic, compression_only: false })
}

// The two-gear layout (`DraftGearPair`).
pub mod pair {
    use super::*;

    pub const T_HOUSING_1: usize = 7;
    pub const T_HOUSING_2: usize = 8;
    pub const Q_AMBIENT: usize = 9;
    pub const X_GEAR_1: usize = 10;
    pub const X_GEAR_2: usize = 11;
    pub const Q_K: usize = 12;
    pub const BRANCH_1: usize = 13;
    pub const BRANCH_2: usize = 14;
    pub const JUMPS: usize = 15;
    pub const DELTA_S_C: usize = 16;
    pub const DELTA_S_T: usize = 17;
    pub const GEAR_1_AT: usize = 18;
    pub const GEAR_2_AT: usize = GEAR_1_AT + BLOCK;
    pub const K_K: usize = GEAR_2_AT + BLOCK;
    pub const BETA_K: usize = K_K + 1;
    pub const GAP: usize = K_K + 2;
    pub const S_S: usize = K_K + 3;
    pub const K_KS: usize = K_K + 4;
    pub const T_AMBIENT: usize = K_K + 5;
    pub const T_START: usize = K_K + 6;
    pub const H_MAX: usize = K_K + 7;
    pub const SLACK: usize = H_MAX + 1;
    pub const BETA_K_Q: usize = SLACK + 1;
    /// Gear 1's spring part (a TsNII-N6 under test); gear 2 (the reference) has none.
    pub const G1_N_POINTS_S: usize = BETA_K_Q + 1;
    /// Gear 1's booster (after the rest: the value references before it are those of
    /// the layout without one).
    pub const G1_BOOSTER: usize = G1_N_POINTS_S + SPRING_BLOCK;
    pub const N_VARS: usize = G1_BOOSTER + 3;
    const BOOSTER_NAMES: [&str; 3] = ["g1_booster_beta", "g1_booster_valve", "g1_booster_p2"];
    const BOOSTER_TEXT: [&str; 3] = [
        "Hydraulic booster of gear 1, in parallel with its friction unit (hydro-friction gears PGF): its force beta_h*(dx/dt)^2 while gear 1 compresses, none on release; a booster (this or g1_booster_p2 > 0) steps on the grid (h_max, or 10 us when h_max = 0); both 0: no booster",
        "Force at which gear 1's booster valve opens and holds it; 0: no valve, the quadratic law throughout",
        "Part of gear 1's booster proportional to its friction unit's force S_f: p_2*S_f*(dx/dt)^2 while it compresses ((9.9), elastomer gears); 0: none",
    ];

    /// Variables of a coupling of gear `g1` (on body 1's side, say the test car) and
    /// gear `g2` (body 2's side, the hammer car), each one gear.
    // Evaluated at compile time only, for the check below: never materialised.
    #[allow(clippy::large_const_arrays)]
    const PAIR_LAYOUT: [Variable; N_VARS] = variables(&super::SAMPLE, &super::SAMPLE);
    const _: () = assert!(
        vr_of(&PAIR_LAYOUT, "T_housing_1") == T_HOUSING_1
            && vr_of(&PAIR_LAYOUT, "T_housing_2") == T_HOUSING_2
            && vr_of(&PAIR_LAYOUT, "Q_ambient") == Q_AMBIENT
            && vr_of(&PAIR_LAYOUT, "x_gear_1") == X_GEAR_1
            && vr_of(&PAIR_LAYOUT, "x_gear_2") == X_GEAR_2
            && vr_of(&PAIR_LAYOUT, "q_k") == Q_K
            && vr_of(&PAIR_LAYOUT, "branch_1") == BRANCH_1
            && vr_of(&PAIR_LAYOUT, "branch_2") == BRANCH_2
            && vr_of(&PAIR_LAYOUT, "n_jumps") == JUMPS
            && vr_of(&PAIR_LAYOUT, "delta_s_c") == DELTA_S_C
            && vr_of(&PAIR_LAYOUT, "delta_s_t") == DELTA_S_T
            && vr_of(&PAIR_LAYOUT, "g1_n_points") == GEAR_1_AT
            && vr_of(&PAIR_LAYOUT, "g2_n_points") == GEAR_2_AT
            && vr_of(&PAIR_LAYOUT, "k_k") == K_K
            && vr_of(&PAIR_LAYOUT, "beta_k") == BETA_K
            && vr_of(&PAIR_LAYOUT, "gap") == GAP
            && vr_of(&PAIR_LAYOUT, "S_s") == S_S
            && vr_of(&PAIR_LAYOUT, "k_ks") == K_KS
            && vr_of(&PAIR_LAYOUT, "T_ambient") == T_AMBIENT
            && vr_of(&PAIR_LAYOUT, "T_start") == T_START
            && vr_of(&PAIR_LAYOUT, "h_max") == H_MAX
    );

    pub const fn variables(g1: &GearData, g2: &GearData) -> [Variable; N_VARS] {
        let mut v = coupling::table::<N_VARS>(&[coupling::INTERFACE[0]; N_VARS - 7]);
        v[T_HOUSING_1] = Variable::output("T_housing_1", "K", "degC", Some(0.0), true, "Housing temperature of gear 1");
        v[T_HOUSING_2] = Variable::output("T_housing_2", "K", "degC", Some(0.0), true, "Housing temperature of gear 2");
        v[Q_AMBIENT] =
            Variable::output("Q_ambient", "J", "kJ", None, true, "Heat given off by both gear housings to ambient since the start");
        v[X_GEAR_1] = Variable::output("x_gear_1", "m", "mm", Some(0.0), true, "Compression of gear 1 (0 ... its stroke)");
        v[X_GEAR_2] = Variable::output("x_gear_2", "m", "mm", Some(0.0), true, "Compression of gear 2 (0 ... its stroke)");
        v[BRANCH_1] = Variable::enumeration_output(
            "branch_1",
            &physics::BRANCH_TYPE,
            "Branch of gear 1: 0 gap/unloaded, 1 loading, 2 unloading, 3 stuck, 4 closed",
        );
        v[BRANCH_2] = Variable::enumeration_output(
            "branch_2",
            &physics::BRANCH_TYPE,
            "Branch of gear 2: 0 gap/unloaded, 1 loading, 2 unloading, 3 stuck, 4 closed",
        );
        coupling_outputs(&mut v, Q_K, JUMPS, DELTA_S_C);
        write_block(&mut v, GEAR_1_AT, &GEAR_1, g1);
        write_block(&mut v, GEAR_2_AT, &GEAR_2, g2);
        coupling_parameters(&mut v, K_K, g1);
        run_parameters(&mut v, T_AMBIENT);
        v[SLACK] = super::super::fmu::SLACK_VARIABLE;
        v[BETA_K_Q] = super::super::fmu::BETA_K_Q_VARIABLE;
        spring_parameters(&mut v, G1_N_POINTS_S, &SPRING_1, g1);
        booster_parameters(&mut v, G1_BOOSTER, g1, Some((&BOOSTER_NAMES, &BOOSTER_TEXT)));
        v
    }

    pub fn params(values: &[f64]) -> Result<CouplingParams, String> {
        if values[K_K] <= 0.0 {
            return Err(format!("k_k = {}: must be > 0", values[K_K]));
        }
        let g1 = read_block(values, GEAR_1_AT, &GEAR_1, values[T_AMBIENT])?;
        let g2 = read_block(values, GEAR_2_AT, &GEAR_2, values[T_AMBIENT])?;
        // Two cars, each with its gear and its side of element k; gear 1's spring part
        // (if any) is the third set.
        let spring = read_spring(values, G1_N_POINTS_S, &SPRING_1, &g1, "g1_k_b")?;
        let mut p = coupling_of([g1, g2].into_iter().chain(spring).collect(), values, K_K, BETA_K_Q, 2.0)?;
        super::super::fmu::read_booster(values, G1_BOOSTER, BOOSTER_NAMES, &mut p)?;
        Ok(p)
    }
}

/// The one-gear-type layout's start temperature and sub-step bound.
pub fn run_single(values: &[f64]) -> (f64, f64) {
    (values[T_START], values[H_MAX])
}

/// Writes the one-gear-type layout's outputs.
pub fn write_single(c: &Coupling, values: &mut [f64]) {
    super::fmu::write_one_type(c, values);
    // One gear's compression: its friction part and its spring part, if any.
    values[X_GEAR] = c.sets.iter().map(|g| g.x).sum();
    values[JUMPS] = c.jumps().min(i32::MAX as u64) as f64;
    write_residual(c, values, DELTA_S_C);
}

/// The two-gear layout's start temperature and sub-step bound.
pub fn run_pair(values: &[f64]) -> (f64, f64) {
    (values[pair::T_START], values[pair::H_MAX])
}

/// Writes the two-gear layout's outputs.
pub fn write_pair(c: &Coupling, values: &mut [f64]) {
    use pair::*;
    let (g1, g2) = (&c.sets[0], &c.sets[1]);
    values[T_HOUSING_1] = g1.housing.temperature;
    values[T_HOUSING_2] = g2.housing.temperature;
    values[Q_AMBIENT] = g1.housing.heat_lost + g2.housing.heat_lost;
    // Gear 1's compression: its friction part and its spring part (the third set), if any.
    values[X_GEAR_1] = g1.x + c.sets.get(2).map_or(0.0, |g| g.x);
    values[X_GEAR_2] = g2.x;
    values[Q_K] = c.structure_deformation();
    values[BRANCH_1] = g1.branch as i32 as f64;
    values[BRANCH_2] = g2.branch as i32 as f64;
    values[JUMPS] = c.jumps().min(i32::MAX as u64) as f64;
    write_residual(c, values, DELTA_S_C);
}

/// Documentation common to every preset; the preset adds its own summary and table.
pub const fn docs(summary: &'static str, defaults: &'static str) -> ModelDocs {
    ModelDocs {
        summary,
        source: "Manashkin, Myamlin, Prikhodko (2007): chapter 2 (lines 903-1039), Introduction (lines 55-120); gear data from chapter 1 (lines 330-720).",
        equations: &[
            ("(I.1)-(I.3)", "a identical gears, the slack delta and element k in series; free play |q| &lt;= delta/2, or 0 &lt;= q &lt;= delta as (I.2) writes it (slack_one_sided = 1)."),
            ("(I.5)", "Element k: S = k_k*q_k + beta_k*dq_k/dt, solved in closed form on each straight piece of the path, from event to event."),
            ("(I.4)", "Optional (beta_k_q > 0): S = k_k*q_k + beta_k_q*|q_k|*dq_k/dt, no viscous jump at first contact; on the backward-Euler grid with |q_k| at each sub-step's start (10 us unless h_max says otherwise)."),
        ("booster", "Optional (booster_beta or booster_p2 &gt; 0, g1_booster_* for gear 1 of the two-gear layout; chapter 1's hydro-friction gears PGF, H-60/H-100, and the elastomer gears; the PGF-4, EPA-120 and 73ZW presets have one): in each gear a hydraulic booster in parallel with the friction unit, (beta_h + p_2*S_f)*(dx/dt)^2 while the gear compresses (S_f the friction unit's force: the p_2 part is (9.9)'s law for a throttled elastomer), held at booster_valve once the differential valve opens, nothing on release; implicit on the backward-Euler grid (10 us unless h_max says otherwise), also beside a spring part, a second gear or element k's plasticity (the series solution then takes the boosted gear's compression as its unknown). Its heat goes to the gear's housing and E_friction."),
            ("(I.6)-(I.8)", "Residual deformation of element k beyond S_s (off by default): Prandtl hardening with k_ks, the residual widening the free play on its side; the Bauschinger term moves the elastic range with the residual, so the other side yields at S_s - H*delta_s."),
            ("(2.1)-(2.2)", "Hysteresis state: loading, unloading, stuck (slope k_b) and closure branches."),
            ("(2.6), (2.10)", "Unloading branch (1-eta)*S_l or its own table; its lower non-decreasing envelope is used."),
            ("(2.9)", "Tabulated loading branch; a descending segment is a grasp release: the gear jumps to the next junction."),
            ("(2.11)", "Series condition solved exactly along the whole path."),
        ],
        defaults,
        example: "Two cars of the preset's collision statement (or 2 x 100 t) collide; see the calibration table for the preset's figures against the monograph.",
        computed: None,
    }
}
