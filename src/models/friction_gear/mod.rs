//! `FrictionDraftGear` FMU: the metadata table and the glue between the value table
//! and [`physics::Coupling`].

pub mod catalogue;
pub mod curve;
pub mod fmu;
pub mod gear;
pub mod physics;
pub mod presets;
pub mod tabulated;

use crate::coupling;
use crate::fmi::meta::{vr_of, ModelDocs, ModelMeta, Variable};
use crate::thermal::ThermalParams;
use curve::Curve;
use fmu::{GearCoupling, Layout};
use gear::GearLaw;
use physics::{Coupling, CouplingParams};

// Model-specific value references, resolved by name in the table.
pub use fmu::{BRANCH, Q_AMBIENT, Q_K, T_HOUSING, X_GEAR};
pub const S_0L: usize = vr_of(&VARIABLES, "S_0l");
pub const K_GEAR: usize = vr_of(&VARIABLES, "k_gear");
pub const ETA: usize = vr_of(&VARIABLES, "eta");
pub const STROKE: usize = vr_of(&VARIABLES, "stroke");
pub const K_B: usize = vr_of(&VARIABLES, "k_b");
pub const K_K: usize = vr_of(&VARIABLES, "k_k");
pub const BETA_K: usize = vr_of(&VARIABLES, "beta_k");
pub const GAP: usize = vr_of(&VARIABLES, "gap");
pub const N_GEARS: usize = vr_of(&VARIABLES, "n_gears");
pub const C_HOUSING: usize = vr_of(&VARIABLES, "C_housing");
pub const G_HOUSING: usize = vr_of(&VARIABLES, "G_housing");
pub const T_AMBIENT: usize = vr_of(&VARIABLES, "T_ambient");
pub const T_START: usize = vr_of(&VARIABLES, "T_start");
pub const H_MAX: usize = vr_of(&VARIABLES, "h_max");
pub const S_S: usize = vr_of(&VARIABLES, "S_s");
pub const K_KS: usize = vr_of(&VARIABLES, "k_ks");
pub const DELTA_S_C: usize = vr_of(&VARIABLES, "delta_s_c");
pub const SLACK: usize = vr_of(&VARIABLES, "slack_one_sided");
pub const BETA_K_Q: usize = vr_of(&VARIABLES, "beta_k_q");
pub const BOOSTER: usize = vr_of(&VARIABLES, "booster_beta");

/// Defaults: the run-in Sh-2-V of the catalogue (derivation in [`DEFAULTS_DOC`]); the
/// straight line (2.7) through its 60 kJ at 2 MN, element k of its car class.
const SH2V: tabulated::GearData = catalogue::FITTED[catalogue::index("DraftGear_Sh2V_RunIn")];
pub const SH2V_STROKE: f64 = SH2V.loading[SH2V.n - 1].0;
pub const SH2V_S0: f64 = SH2V.loading[0].1;
const SH2V_CAPACITY: (f64, f64) = (2.0e6, 60e3);
pub const SH2V_K: f64 = (SH2V_CAPACITY.0 - SH2V_S0) / (2.0 * SH2V_CAPACITY.1 / (SH2V_CAPACITY.0 + SH2V_S0));

// The outputs the one-gear-type layouts share sit where `fmu` writes them.
const _: () = assert!(
    vr_of(&VARIABLES, "T_housing") == fmu::T_HOUSING
        && vr_of(&VARIABLES, "Q_ambient") == fmu::Q_AMBIENT
        && vr_of(&VARIABLES, "x_gear") == fmu::X_GEAR
        && vr_of(&VARIABLES, "q_k") == fmu::Q_K
        && vr_of(&VARIABLES, "branch") == fmu::BRANCH
);

const VARIABLES: [Variable; 35] = coupling::table(&[
    Variable::output("T_housing", "K", "degC", Some(0.0), true, "Lumped housing temperature of each gear, heated by its friction work"),
    Variable::output("Q_ambient", "J", "kJ", None, true, "Heat given off by all gear housings to ambient since the start"),
    Variable::output("x_gear", "m", "mm", Some(0.0), true, "Compression of each gear (0 ... stroke), same in tension and compression"),
    Variable::output("q_k", "m", "mm", None, true, "Deformation of the structure element k (car structure and fixtures), signed like q"),
    Variable::enumeration_output(
        "branch",
        &physics::BRANCH_TYPE,
        "Branch of the characteristic: 0 gap/unloaded, 1 loading, 2 unloading, 3 stuck (dead zone, slope k_b), 4 closed",
    ),
    Variable::parameter("S_0l", SH2V_S0, 0.0, 1e8, "N", "kN", "Initial force S_0l of the loading branch S_l = S_0l + k_gear*x (2.7)"),
    Variable::parameter(
        "k_gear",
        SH2V_K,
        1.0,
        1e12,
        "N/m",
        "MN/m",
        "Loading stiffness k of one gear alone; with element k in series the loading slope is (2.8)",
    ),
    Variable::parameter(
        "eta",
        0.8,
        0.0,
        0.999,
        "",
        "",
        "Irreversible energy absorption coefficient eta (2.5): unloading branch S_u = (1-eta)*S_l (2.6)",
    ),
    Variable::parameter("stroke", SH2V_STROKE, 1e-4, 1.0, "m", "mm", "Stroke Delta of one gear: full closure beyond it"),
    Variable::parameter(
        "k_b",
        SH2V.k_b,
        0.0,
        1e13,
        "N/m",
        "MN/m",
        "Transition stiffness k_b of the stuck branch between loading and unloading (2.2); must exceed k_gear",
    ),
    Variable::parameter("k_k", SH2V.k_k, 1.0, 1e13, "N/m", "MN/m", tabulated::K_K_TEXT),
    Variable::parameter("beta_k", SH2V.beta_k, 0.0, 1e9, "N.s/m", "kN.s/m", tabulated::BETA_K_TEXT),
    Variable::parameter("gap", 0.0, 0.0, 0.5, "m", "mm", "Total coupler slack delta: no force while |q| <= delta/2 (I.2)-(I.3), symmetric"),
    Variable::integer_parameter(
        "n_gears",
        2,
        1,
        8,
        "Number a of identical gears in series: 1 car against a rigid stop, 2 two cars each with its gear (I.2)",
    ),
    Variable::parameter("C_housing", 6.0e4, 1.0, 1e9, "J/K", "kJ/K", "Heat capacity of one gear housing (about 130 kg of steel)"),
    Variable::parameter("G_housing", 8.0, 0.0, 1e7, "W/K", "", "Heat-transfer conductance from one gear housing to ambient"),
    Variable::parameter("T_ambient", 293.15, 150.0, 500.0, "K", "degC", "Ambient temperature"),
    Variable::parameter("T_start", 293.15, 150.0, 1000.0, "K", "degC", "Housing temperature at the start"),
    fmu::H_MAX_VARIABLE,
    tabulated::S_S_VARIABLE,
    Variable::parameter("k_ks", 0.1 * SH2V.k_k, 0.0, 1e13, "N/m", "MN/m", tabulated::K_KS_TEXT),
    tabulated::RESIDUAL_OUTPUTS[0],
    tabulated::RESIDUAL_OUTPUTS[1],
    fmu::SLACK_VARIABLE,
    fmu::BETA_K_Q_VARIABLE,
    fmu::BOOSTER_VARIABLES[0],
    fmu::BOOSTER_VARIABLES[1],
    fmu::BOOSTER_VARIABLES[2],
]);

pub const DEFAULTS_DOC: &str = "<p>The defaults are the run-in Sh-2-V preset of the catalogue \
(<code>DraftGear_Sh2V_RunIn</code>, fitted by <code>cargo run -p railfmu-calibrate</code>, table in \
<code>fmu/CALIBRATION.md</code>):</p><ul>\
<li><b>stroke</b> = 90 mm: Sh-2-V maximum working stroke (monograph line 351).</li>\
<li><b>S_0l</b> = 100 kN: not given for Sh-2-V; chosen next to the 115-120 kN initial forces stated for the friction part of TsNII-N6 (line 377) and for R-2P (line 552).</li>\
<li><b>k_gear</b> = 33.3 MN/m: the straight line (2.7) through the run-in energy capacity 60 kJ under 2 MN (line 351), read as the area under the quasi-static loading line up to 2 MN (10.1, line 2688): the line reaches 2 MN at 57.1 mm, so (0.1 + 2.0) MN / 2 x 57.1 mm = 60 kJ; beyond, the same slope to 3.09 MN at the stroke. The catalogue preset <code>DraftGear_Sh2V_RunIn</code> has the stiffening line that also closes at 3.06 m/s (line 351); a straight line cannot do both.</li>\
<li><b>k_k</b> = 140.5 MN/m per car side (70.3 MN/m for the two cars of n_gears = 2): the eight-wheel freight-car class of the catalogue, the one structure stiffness that meets the class's collision statements best (fmu/CALIBRATION.md).</li>\
<li><b>eta</b> = 0.8: 75-90 % of the impact energy becomes heat in hexagon friction gears (line 345).</li>\
<li><b>k_b</b> = 5 GN/m: not given; stiff enough that the stuck reversal at full stroke changes the loop area by about 0.5 %.</li>\
<li><b>beta_k</b> = 100 kN s/m per car side (50 kN s/m for two): about 1 % of critical damping of 50 t on 100 MN/m; not given.</li>\
<li><b>gap</b> = 0, <b>n_gears</b> = 2: two cars in contact, each with its gear (collision test set-up).</li>\
<li><b>C_housing</b> = 60 kJ/K: about 130 kg of steel (c = 460 J/(kg K)) for a gear of 230x318x568 mm; <b>G_housing</b> = 8 W/K: natural convection of about 10 W/(m2 K) over the housing's 0.77 m2.</li>\
<li><b>h_max</b> = 0: exact stepping from event to event, whatever the host's step; a positive value runs the fixed sub-step grid of earlier versions (10 us was their default).</li>\
</ul>";

const DOCS: ModelDocs = ModelDocs {
    summary: "Friction draft gear coupling between two railway vehicles: the elasto-friction hysteresis of chapter 2 \
(loading, unloading and stuck branches, full closure), a number of identical gears in series with the \
coupler slack and the structure element k (Introduction), absorbed energy and a lumped housing temperature. \
Default parameters describe a run-in Sh-2-V gear.",
    source: "Manashkin, Myamlin, Prikhodko, Oscillation Dampers and Shock Absorbers in Railway Vehicles (2007): \
chapter 2 (lines 903-1039) and the Introduction (lines 55-120); Sh-2-V data from chapter 1 (line 351).",
    equations: &[
        ("(I.1)-(I.3)", "Coupling of <i>a</i> identical gears, the slack delta and element k in series: q_f = a*x + q_k beyond the free play |q| &lt;= delta/2, or 0 &lt;= q &lt;= delta as (I.2) writes it (slack_one_sided = 1)."),
        ("(I.5)", "Element k: S = k_k*q_k + beta_k*dq_k/dt, solved in closed form on each straight piece of the path (exponential solution), from event to event."),
        ("(I.4)", "Optional (beta_k_q > 0): S = k_k*q_k + beta_k_q*|q_k|*dq_k/dt, no viscous jump at first contact; on the backward-Euler grid with |q_k| at each sub-step's start (10 us unless h_max says otherwise)."),
        ("booster", "Optional (booster_beta or booster_p2 &gt; 0, chapter 1's hydro-friction gears PGF, H-60/H-100, and elastomer gears): in each gear a hydraulic booster in parallel with the friction unit, (beta_h + p_2*S_f)*(dx/dt)^2 while the gear compresses (S_f the friction unit's force), held at booster_valve once the differential valve opens, nothing on release; implicit on the backward-Euler grid (10 us unless h_max says otherwise), also beside element k's plasticity. Its heat goes to the gear's housing and E_friction."),
        ("(I.6)-(I.8)", "Residual deformation of element k beyond S_s (off by default): Prandtl hardening with k_ks, the residual widening the free play on its side; the Bauschinger term moves the elastic range with the residual, so the other side yields at S_s - H*delta_s."),
        ("(2.1)-(2.2)", "Hysteresis with loading, unloading, stuck (slope k_b) and closure branches, held as a state (wedge slip position) rather than a velocity-sign switch."),
        ("(2.3)-(2.5)", "Energy capacity A, absorbed work A_abs and eta; the outputs W, E_abs and E_stored satisfy W = E_abs + E_stored."),
        ("(2.6)-(2.7)", "Linear loading branch S_l = S_0l + k_gear*x and unloading branch S_u = (1-eta)*S_l."),
        ("(2.8)", "Loading slope of the integrated element 1/(a/k_gear + 1/k_k): a consequence of the exact series solution, checked by the tests."),
        ("(2.11)", "Series condition S_l(q_f - q_k) = k_k*q_k solved exactly at every sub-step (piecewise-linear intersection), so the step bound (2.15) of the incremental form (2.12)-(2.14) does not apply."),
    ],
    defaults: DEFAULTS_DOC,
    example: "Two 100 t cars, each with a Sh-2-V gear (n_gears = 2), the hammer car at 1.5 m/s: the host sets q = x1 - x2 \
and v = v1 - v2 at every step, reads S, and applies -S to car 1 and +S to car 2. With the defaults the force peaks \
and the table below, computed by the packer through this model with its default parameters, gives the peak force, \
the maximum gear compression, the absorbed energy and the separation speed.",
    computed: None,
};

pub static META: ModelMeta = ModelMeta {
    model_identifier: "FrictionDraftGear",
    model_name: "railfmu.FrictionDraftGear",
    description: "Friction draft gear coupling (monograph ch. 2): elasto-friction hysteresis, closure, gears in series, slack, structure element k, housing temperature",
    variables: &VARIABLES,
    units: crate::models::units::RAILWAY,
    default_stop_time: 1.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::DraftGear,
    docs: DOCS,
};

fn positive(name: &str, value: f64, unit: &str) -> Result<(), String> {
    if value > 0.0 {
        Ok(())
    } else {
        Err(format!("{name} = {value} {unit}: must be > 0"))
    }
}

/// The linear layout of (2.7): S_0l, k_gear, eta, stroke.
#[derive(Clone, Copy, Debug)]
pub struct Linear;

/// The `FrictionDraftGear` FMU.
pub type FrictionDraftGear = GearCoupling<Linear>;

impl Linear {
    /// Reads and validates the parameters from a value table.
    pub fn params(values: &[f64]) -> Result<CouplingParams, String> {
        positive("stroke", values[STROKE], "m")?;
        positive("k_gear", values[K_GEAR], "N/m")?;
        positive("k_k", values[K_K], "N/m")?;
        positive("C_housing", values[C_HOUSING], "J/K")?;
        if !(values[ETA] >= 0.0 && values[ETA] < 1.0) {
            return Err(format!("eta = {}: must be in [0, 1)", values[ETA]));
        }
        if values[K_B] <= values[K_GEAR] {
            return Err(format!(
                "k_b = {} N/m: must exceed k_gear = {} N/m (the stuck branch is steeper than the loading branch)",
                values[K_B], values[K_GEAR]
            ));
        }
        let loading = Curve::linear(values[S_0L], values[K_GEAR], values[STROKE]);
        let unloading = loading.scaled(1.0 - values[ETA]);
        let (k_k, beta_k) = CouplingParams::element_k_of_sides(values[K_K], values[BETA_K], values[N_GEARS]);
        let mut p = CouplingParams::single(
            GearLaw::new(loading, unloading, values[K_B])?,
            values[N_GEARS],
            k_k,
            beta_k,
            values[GAP],
            ThermalParams { capacity: values[C_HOUSING], conductance: values[G_HOUSING], ambient: values[T_AMBIENT] },
        );
        p.plastic = tabulated::plastic_of_sides(values, S_S, K_KS, K_K, values[N_GEARS])?;
        p.beta_k_q = CouplingParams::beta_k_q_of_sides(values[BETA_K_Q], values[N_GEARS]);
        fmu::read_booster(values, BOOSTER, ["booster_beta", "booster_valve", "booster_p2"], &mut p)?;
        Ok(p)
    }
}

impl Layout for Linear {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&META];
        &VARIANTS
    }
    fn params(values: &[f64]) -> Result<CouplingParams, String> {
        Linear::params(values)
    }
    fn run(values: &[f64]) -> (f64, f64) {
        (values[T_START], values[H_MAX])
    }
    fn write(c: &Coupling, values: &mut [f64]) {
        fmu::write_one_type(c, values);
        tabulated::write_residual(c, values, DELTA_S_C);
    }
    fn slack_centre(values: &[f64]) -> f64 {
        fmu::slack_centre_of(values, SLACK, GAP)
    }
}
