//! `HydraulicDamper` FMU (this file) and the metadata shared by the hydraulic FMUs;
//! `InclinedDamper` and `HydraulicMember` are in their own files.

use super::damper::{Damper, DamperParams, Ports};
use super::oil::{Oil, AMG10};
use super::orifice::{Port, Section, Shape};
use crate::coupling;
use crate::fmi::meta::{vr_of, ModelDocs, ModelMeta, Variable};
use crate::fmi::CouplingModel;
use crate::thermal::ThermalParams;

/// Offsets of the oil block's parameters from its first value reference (the order in
/// which [`oil_block`] declares them and [`read_oil`] reads them).
pub mod oil {
    pub const BETA_C: usize = 0;
    pub const BETA_E: usize = 1;
    pub const T_REF: usize = 2;
    pub const BETA_FOLLOWS_T: usize = 3;
    pub const K_K: usize = 4;
    pub const NU_1_T: usize = 5;
    pub const NU_1: usize = 6;
    pub const NU_2_T: usize = 7;
    pub const NU_2: usize = 8;
    pub const RHO_REF: usize = 9;
    pub const RHO_T_REF: usize = 10;
    pub const EXPANSION: usize = 11;
    pub const C_OIL: usize = 12;
    pub const ALPHA: usize = 13;
    pub const T_AMBIENT: usize = 14;
    pub const T_START: usize = 15;
    pub const H_MAX: usize = 16;
    pub const TOLERANCE: usize = 17;
    pub const BETA_K: usize = 18;
    pub const RELIEF_C: usize = 19;
    pub const RELIEF_E: usize = 20;
    pub const STROKE_C: usize = 21;
    pub const STROKE_E: usize = 22;
    pub const LIQUID_LENGTH: usize = 23;
    pub const COLUMN_AREA: usize = 24;
    pub const MEAN_PRESSURE: usize = 25;
    pub const ADIABATIC: usize = 26;
}

/// Appends `x` to a table under construction at `*at` (the tables are built in order;
/// every value reference is then resolved by name with [`vr_of`]).
const fn put<const N: usize>(v: &mut [Variable; N], at: &mut usize, x: Variable) {
    v[*at] = x;
    *at += 1;
}

/// Parameters every hydraulic damper FMU shares, from value reference `at`: β, the
/// oil and its node, the run.
const fn oil_block<const N: usize>(v: &mut [Variable; N], at: usize) {
    v[at + oil::BETA_C] = Variable::parameter(
        "beta_c",
        1.0e5,
        0.0,
        1e10,
        "N.s2/m2",
        "kN.s2/m2",
        "Resistance coefficient beta in compression at T_ref: S = beta*v*|v| (4.35)",
    );
    v[at + oil::BETA_E] =
        Variable::parameter("beta_e", 1.0e5, 0.0, 1e10, "N.s2/m2", "kN.s2/m2", "Resistance coefficient beta in extension at T_ref (4.35)");
    v[at + oil::T_REF] =
        Variable::parameter("T_ref", 293.15, 150.0, 500.0, "K", "degC", "Oil temperature at which beta_c and beta_e are given");
    v[at + oil::BETA_FOLLOWS_T] = Variable::integer_parameter(
        "beta_follows_T",
        1,
        0,
        1,
        "1: beta follows the oil temperature through rho(T) (and nu(T) with ports); 0: beta held at its T_ref value",
    );
    v[at + oil::K_K] = Variable::parameter(
        "k_k",
        5.0e6,
        1.0,
        1e12,
        "N/m",
        "MN/m",
        "Stiffness k_k of the structure element k in series (4.4)-(4.6): fixings, rubber bushes",
    );
    v[at + oil::NU_1_T] = Variable::parameter(
        "nu_1_T",
        AMG10.nu_1.0,
        150.0,
        500.0,
        "K",
        "degC",
        "Oil: temperature of the first viscosity point (AMG-10: 50 degC, GOST 6794-75)",
    );
    v[at + oil::NU_1] =
        Variable::parameter("nu_1", AMG10.nu_1.1, 1e-9, 1.0, "m2/s", "mm2/s", "Oil: kinematic viscosity at nu_1_T (AMG-10: 10 mm2/s)");
    v[at + oil::NU_2_T] = Variable::parameter(
        "nu_2_T",
        AMG10.nu_2.0,
        150.0,
        500.0,
        "K",
        "degC",
        "Oil: temperature of the second viscosity point (AMG-10: -50 degC)",
    );
    v[at + oil::NU_2] =
        Variable::parameter("nu_2", AMG10.nu_2.1, 1e-9, 1.0, "m2/s", "mm2/s", "Oil: kinematic viscosity at nu_2_T (AMG-10: 1250 mm2/s)");
    v[at + oil::RHO_REF] = Variable::parameter(
        "rho_ref",
        AMG10.rho_ref,
        100.0,
        3000.0,
        "kg/m3",
        "",
        "Oil: density at rho_T_ref (AMG-10: 850 kg/m3 at 20 degC)",
    );
    v[at + oil::RHO_T_REF] = Variable::parameter("rho_T_ref", AMG10.t_ref, 150.0, 500.0, "K", "degC", "Oil: temperature of rho_ref");
    v[at + oil::EXPANSION] = Variable::parameter(
        "expansion",
        AMG10.expansion,
        0.0,
        0.01,
        "1/K",
        "",
        "Oil: volumetric thermal expansion coefficient (8.5e-4 1/K chosen for a mineral oil)",
    );
    v[at + oil::C_OIL] = Variable::parameter(
        "C_oil",
        3.2e3,
        1.0,
        1e8,
        "J/K",
        "kJ/K",
        "Heat capacity of oil and housing (about 0.5 kg of oil and 5 kg of steel)",
    );
    v[at + oil::ALPHA] = Variable::parameter("alpha", 2.0, 0.0, 1e6, "W/K", "", "Heat-transfer coefficient alpha to ambient (4.39)");
    v[at + oil::T_AMBIENT] = Variable::parameter("T_ambient", 293.15, 150.0, 500.0, "K", "degC", "Ambient temperature t_ext (4.41)");
    v[at + oil::T_START] = Variable::parameter("T_start", 293.15, 150.0, 1000.0, "K", "degC", "Oil temperature at the start");
    v[at + oil::H_MAX] = Variable::parameter("h_max", 1e-3, 1e-7, 1e-2, "s", "ms", "Largest internal sub-step");
    v[at + oil::TOLERANCE] = Variable::parameter(
        "tolerance",
        DAMPER_TOLERANCE,
        0.0,
        1e-3,
        "m",
        "mm",
        "Local error bound of one sub-step on the plunger stroke q_d (error control); 0: fixed backward-Euler sub-steps of h_max (h_max = 1e-4: the grid of earlier versions)",
    );
    v[at + oil::BETA_K] = Variable::parameter(
        "beta_k",
        0.0,
        0.0,
        1e10,
        "N.s/m",
        "kN.s/m",
        "Viscous coefficient beta_k of element k (4.5): S = k_k*q_k + beta_k*dq_k/dt; 0: a spring",
    );
    v[at + oil::RELIEF_C] = Variable::parameter(
        "S_relief_c",
        0.0,
        0.0,
        1e10,
        "N",
        "kN",
        "Force at which a relief valve opens in compression: beyond it the plunger gives way at that force; 0: no relief valve",
    );
    v[at + oil::RELIEF_E] = Variable::parameter(
        "S_relief_e",
        0.0,
        0.0,
        1e10,
        "N",
        "kN",
        "Force at which a relief valve opens in extension; 0: no relief valve",
    );
    v[at + oil::STROKE_C] = Variable::parameter(
        "stroke_c",
        0.0,
        0.0,
        10.0,
        "m",
        "mm",
        "Plunger stroke towards compression from q_d = 0 (the plunger where q = 0) to its stop, where it rests and element k takes the motion; 0: no stop",
    );
    v[at + oil::STROKE_E] =
        Variable::parameter("stroke_e", 0.0, 0.0, 10.0, "m", "mm", "Plunger stroke towards extension from q_d = 0 to its stop; 0: no stop");
    v[at + oil::LIQUID_LENGTH] = Variable::parameter(
        "liquid_length",
        0.0,
        0.0,
        10.0,
        "m",
        "mm",
        "Length l of the liquid column under the plunger, compressed in series with element k (4.25)-(4.26): k_lq = (E_lq + p_mean)*F0/l; 0: incompressible",
    );
    v[at + oil::COLUMN_AREA] =
        Variable::parameter("column_area", 2e-3, 0.0, 1.0, "m2", "cm2", "Area F0 of the liquid column (the plunger's) for k_lq (4.26)");
    v[at + oil::MEAN_PRESSURE] = Variable::parameter(
        "mean_pressure",
        10e6,
        0.0,
        1e9,
        "Pa",
        "MPa",
        "Expected mean pressure p_mean of the column for its modulus (4.25); E_lq of AMG-10 at it and at T_start",
    );
    v[at + oil::ADIABATIC] = Variable::integer_parameter(
        "adiabatic",
        1,
        0,
        1,
        "Liquid modulus of the column, and the compression of the ports' outlet liquid for its density (4.9): 1 adiabatic (4.12), (4.16), impacts; 0 isothermal (4.11), (4.14), slow loading",
    );
}
const OIL_N: usize = 27;

/// The dampers' default error bound [m]: peak forces and absorbed energies within
/// 8.4e-5 of 1 µs sub-steps on the bench's paths (`tests/error_control.rs`, bound 1.5e-4).
pub const DAMPER_TOLERANCE: f64 = 1e-8;

/// The dampers' run settings: start temperature, largest sub-step, error bound.
pub struct Run {
    pub t_start: f64,
    pub h_max: f64,
    pub tolerance: f64,
}

/// A limit given as 0 for "none": infinite.
fn none_if_zero(x: f64) -> f64 {
    if x == 0.0 {
        f64::INFINITY
    } else {
        x
    }
}

fn read_oil(values: &[f64], at: usize, ports: Option<Ports>) -> Result<(DamperParams, Run), String> {
    for (name, off) in [
        ("beta_c", oil::BETA_C),
        ("beta_e", oil::BETA_E),
        ("k_k", oil::K_K),
        ("C_oil", oil::C_OIL),
        ("nu_1", oil::NU_1),
        ("nu_2", oil::NU_2),
    ] {
        if values[at + off] <= 0.0 && !(ports.is_some() && (off == oil::BETA_C || off == oil::BETA_E)) {
            return Err(format!("{name} = {}: must be > 0", values[at + off]));
        }
    }
    if values[at + oil::NU_1_T] == values[at + oil::NU_2_T] {
        return Err(format!("nu_1_T = nu_2_T = {} K: the two viscosity points must differ", values[at + oil::NU_1_T]));
    }
    let oil = Oil {
        nu_1: (values[at + oil::NU_1_T], values[at + oil::NU_1]),
        nu_2: (values[at + oil::NU_2_T], values[at + oil::NU_2]),
        rho_ref: values[at + oil::RHO_REF],
        t_ref: values[at + oil::RHO_T_REF],
        expansion: values[at + oil::EXPANSION],
    };
    // (4.25)-(4.26): the liquid column in series with element k, k_lq = Ē·F0/l with
    // Ē = E_lq(p̄) + p̄ of AMG-10 at the start temperature; the two springs in series are
    // one, k* = k_k·k_lq/(k_k + k_lq). Element k's dashpot and the column in series would
    // need a state of their own: not modelled, refused.
    let (l, f0, p_mean) = (values[at + oil::LIQUID_LENGTH], values[at + oil::COLUMN_AREA], values[at + oil::MEAN_PRESSURE]);
    let mut k_k = values[at + oil::K_K];
    if l > 0.0 {
        if f0 <= 0.0 {
            return Err(format!("column_area = {f0} m2: a liquid column (liquid_length = {l} m) needs its area > 0"));
        }
        if values[at + oil::BETA_K] > 0.0 {
            return Err(format!(
                "beta_k = {} N.s/m with liquid_length = {l} m: element k's dashpot in series with the liquid column is not modelled; give one of them",
                values[at + oil::BETA_K]
            ));
        }
        let adiabatic = values[at + oil::ADIABATIC] != 0.0;
        let k_lq = crate::models::hydraulic::compressibility::column_stiffness_si(adiabatic, p_mean, values[at + oil::T_START], f0, l);
        k_k = 1.0 / (1.0 / k_k + 1.0 / k_lq);
    }
    let p = DamperParams {
        beta_c: values[at + oil::BETA_C],
        beta_e: values[at + oil::BETA_E],
        t_ref: values[at + oil::T_REF],
        follows_temperature: values[at + oil::BETA_FOLLOWS_T] != 0.0,
        ports,
        k_k,
        beta_k: values[at + oil::BETA_K],
        relief_c: none_if_zero(values[at + oil::RELIEF_C]),
        relief_e: none_if_zero(values[at + oil::RELIEF_E]),
        stroke_c: none_if_zero(values[at + oil::STROKE_C]),
        stroke_e: none_if_zero(values[at + oil::STROKE_E]),
        oil,
        thermal: ThermalParams {
            capacity: values[at + oil::C_OIL],
            conductance: values[at + oil::ALPHA],
            ambient: values[at + oil::T_AMBIENT],
        },
    };
    let tolerance = values[at + oil::TOLERANCE];
    if !(tolerance >= 0.0 && tolerance.is_finite()) {
        return Err(format!("tolerance = {tolerance} m: must be a finite length >= 0 (0: fixed sub-steps of h_max)"));
    }
    Ok((p, Run { t_start: values[at + oil::T_START], h_max: values[at + oil::H_MAX], tolerance }))
}

// ---- HydraulicDamper: one direction, the common coupling interface ----

pub const T_OIL: usize = vr_of(&DAMPER_TABLE, "T_oil");
pub const Q_AMBIENT: usize = vr_of(&DAMPER_TABLE, "Q_ambient");
pub const Q_D: usize = vr_of(&DAMPER_TABLE, "q_d");
pub const Q_K: usize = vr_of(&DAMPER_TABLE, "q_k");
pub const BETA: usize = vr_of(&DAMPER_TABLE, "beta");
pub const PLUNGER_AREA: usize = vr_of(&DAMPER_TABLE, "plunger_area");
pub const PORT_C: usize = vr_of(&DAMPER_TABLE, "port_area_c");
pub const PORT_E: usize = vr_of(&DAMPER_TABLE, "port_area_e");
pub const PORT_KIND: usize = vr_of(&DAMPER_TABLE, "port_kind");
pub const PORT_L_OVER_D: usize = vr_of(&DAMPER_TABLE, "port_l_over_d");
pub const PORT_D_H: usize = vr_of(&DAMPER_TABLE, "port_d_h");
pub const LAMBDA: usize = vr_of(&DAMPER_TABLE, "lambda");
pub const P_OUT: usize = vr_of(&DAMPER_TABLE, "p_out");
pub const PORT2_C: usize = vr_of(&DAMPER_TABLE, "port2_area_c");
pub const PORT2_E: usize = vr_of(&DAMPER_TABLE, "port2_area_e");
pub const PORT2_KIND: usize = vr_of(&DAMPER_TABLE, "port2_kind");
pub const PORT2_L_OVER_D: usize = vr_of(&DAMPER_TABLE, "port2_l_over_d");
pub const PORT2_D_H: usize = vr_of(&DAMPER_TABLE, "port2_d_h");
pub const OIL_AT: usize = vr_of(&DAMPER_TABLE, "beta_c");
pub const BETA_C: usize = OIL_AT;
pub const BETA_E: usize = OIL_AT + oil::BETA_E;
pub const BETA_FOLLOWS_T: usize = OIL_AT + oil::BETA_FOLLOWS_T;
pub const K_K: usize = OIL_AT + oil::K_K;
pub const EXPANSION: usize = OIL_AT + oil::EXPANSION;
pub const C_OIL: usize = OIL_AT + oil::C_OIL;
pub const ALPHA: usize = OIL_AT + oil::ALPHA;
pub const T_AMBIENT: usize = OIL_AT + oil::T_AMBIENT;
pub const T_START: usize = OIL_AT + oil::T_START;
pub const H_MAX: usize = OIL_AT + oil::H_MAX;
pub const N_VARS: usize = 52;

const fn damper_variables() -> [Variable; N_VARS] {
    let mut v = coupling::table::<N_VARS>(&[coupling::INTERFACE[0]; N_VARS - 7]);
    let mut at = coupling::FIRST_MODEL_VR;
    put(&mut v, &mut at, Variable::output("T_oil", "K", "degC", Some(0.0), true, "Oil temperature t_lq = t_ext + dt (4.39)-(4.41)"));
    put(&mut v, &mut at, Variable::output("Q_ambient", "J", "kJ", None, true, "Heat given off to ambient since the start"));
    put(&mut v, &mut at, Variable::output("q_d", "m", "mm", None, true, "Plunger stroke of the damper, signed like q"));
    put(&mut v, &mut at, Variable::output("q_k", "m", "mm", None, true, "Deformation of the structure element k in series (4.6)"));
    put(
        &mut v,
        &mut at,
        Variable::output(
            "beta",
            "N.s2/m2",
            "kN.s2/m2",
            Some(0.0),
            true,
            "Current resistance coefficient beta in the direction of the force",
        ),
    );
    put(
        &mut v,
        &mut at,
        Variable::parameter(
            "plunger_area",
            0.0,
            0.0,
            1.0,
            "m2",
            "cm2",
            "Plunger area F0 for beta from the ports by (4.28); 0: beta_c and beta_e are given",
        ),
    );
    put(&mut v, &mut at, Variable::parameter("port_area_c", 5e-6, 0.0, 1.0, "m2", "mm2", "Throttling port area in compression (4.28)"));
    put(&mut v, &mut at, Variable::parameter("port_area_e", 5e-6, 0.0, 1.0, "m2", "mm2", "Throttling port area in extension (4.28)"));
    put(
        &mut v,
        &mut at,
        Variable::integer_parameter("port_kind", 0, 0, 1, "0: thin-wall diaphragm, xi by (4.31)-(4.33); 1: nozzle, xi by (4.30)"),
    );
    put(&mut v, &mut at, Variable::parameter("port_l_over_d", 2.0, 0.0, 1000.0, "", "", "Nozzle length over hydraulic diameter (4.30)"));
    put(&mut v, &mut at, Variable::parameter("port_d_h", 2.5e-3, 0.0, 1.0, "m", "mm", "Hydraulic diameter of the port (Reynolds number)"));
    put(&mut v, &mut at, Variable::parameter("lambda", 0.03, 0.0, 1.0, "", "", "Wall friction coefficient lambda of a nozzle (4.30)"));
    put(
        &mut v,
        &mut at,
        Variable::parameter(
            "p_out",
            0.1e6,
            0.0,
            1e8,
            "Pa",
            "MPa",
            "Pressure on the ports' outlet side (absolute): below 0.42 of the inlet a nozzle takes the thin wall's xi (after (4.33)); its excess over the atmosphere sets the outlet liquid's density rho_i (4.9)",
        ),
    );
    put(
        &mut v,
        &mut at,
        Variable::parameter(
            "port2_area_c",
            0.0,
            0.0,
            1.0,
            "m2",
            "mm2",
            "Area of a second section in series after the port, in compression (4.29); 0 (with port2_area_e): none",
        ),
    );
    put(&mut v, &mut at, Variable::parameter("port2_area_e", 0.0, 0.0, 1.0, "m2", "mm2", "Area of the second section in extension (4.29)"));
    put(
        &mut v,
        &mut at,
        Variable::integer_parameter("port2_kind", 0, 0, 1, "Second section: 0 thin-wall diaphragm (4.31)-(4.33); 1 nozzle (4.30)"),
    );
    put(
        &mut v,
        &mut at,
        Variable::parameter(
            "port2_l_over_d",
            2.0,
            0.0,
            1000.0,
            "",
            "",
            "Second section: length over hydraulic diameter (4.30); its wall friction is lambda's, shared with the port",
        ),
    );
    put(&mut v, &mut at, Variable::parameter("port2_d_h", 2.5e-3, 0.0, 1.0, "m", "mm", "Second section: hydraulic diameter"));
    oil_block(&mut v, at);
    at += OIL_N;
    assert!(at == N_VARS, "the table holds N_VARS variables");
    v
}

/// The table, as a constant so that the value references above resolve in it.
const DAMPER_TABLE: [Variable; N_VARS] = damper_variables();
static DAMPER_VARS: [Variable; N_VARS] = DAMPER_TABLE;

pub static DAMPER_META: ModelMeta = ModelMeta {
    model_identifier: "HydraulicDamper",
    model_name: "railfmu.HydraulicDamper",
    description: "Quadratic hydraulic damper (monograph 4.35) in series with the structure element k, with oil temperature (4.38)-(4.41)",
    variables: &DAMPER_VARS,
    units: crate::models::units::RAILWAY,
    default_stop_time: 10.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::Damper,
    docs: ModelDocs {
        summary: "Hydraulic oscillation damper with the quadratic law S = beta*v*|v| (separate beta in compression and extension), in series \
with the structure element k so the force cannot jump, and the oil temperature of a lumped oil-and-housing node that is heated by the \
dissipated power and cools to ambient; beta follows the oil through its density, or comes from the port geometry by (4.28)-(4.33).",
        source: "Manashkin, Myamlin, Prikhodko (2007), chapter 4 (lines 1135-1412); AMG-10 properties from GOST 6794-75.",
        equations: &[
            ("(4.4)-(4.6)", "Element k in series: S = k_k*q_k + beta_k*q_k', q_k = q - q_d (beta_k = 0 by default: a spring); its dashpot's heat goes to the car, not to the oil; in no time it keeps its force."),
            ("(4.25)-(4.26)", "liquid_length > 0: the liquid column k_lq = (E_lq + p_mean)*F0/l (E_lq of AMG-10 by (4.11) or (4.12) at p_mean and T_start) in series with element k, k* = k_k*k_lq/(k_k + k_lq): q_k and E_stored are then both springs'."),
            ("relief, stops", "S_relief_c/e: beyond that force the plunger gives way at it (a relief valve); stroke_c/e: the plunger rests at q_d = -stroke_c, +stroke_e and element k takes the motion beyond (0: none)."),
            ("(4.28)", "beta = 0.5*F0^3*rho_i*xi/f^2 from the port when plunger_area > 0, rho_i = rho*(1 + eps(p_i)) (4.9) the outlet liquid's density at the excess p_i of p_out over the atmosphere, eps of AMG-10 by (4.14) or (4.16) as `adiabatic` says."),
            ("(4.29)", "A second section in series (port2_*): each section's xi in its own Re_p at its own velocity F0*v/f_k and with its own outlet pressure (the back-pressure rule where it discharges), the drops added: beta = 0.5*F0^3*rho_i*sum(xi_k/f_k^2)."),
            ("(4.30)-(4.33)", "xi of nozzles and thin-wall ports in Re_p = (d/nu) sqrt(2 dp/rho), solved with dp and with the plunger rate at the sub-step's end (regula falsi on the rate); a nozzle whose outlet p_out falls below 0.42 of its inlet takes at least the thin wall's xi; (4.33) read with the exponent -2. Outside a formula's range (nozzle 1e2 < Re_p < 1.5e5, thin wall Re_p >= 25) the formula is continued (below: into the laminar flow) and one fmi2Warning says so, once the force exceeds 1 kN (a start from rest passes there at no force)."),
            ("(4.35)", "S = beta*q_d'*|q_d'|, backward Euler per sub-step in closed form."),
            ("(4.38)-(4.41)", "The plunger's dissipated power heats the oil node (capacity C_oil), which loses alpha*(T - T_ambient); element k's dashpot (beta_k) heats the car, so it is in E_abs and P_diss but not in the oil."),
        ],
        defaults: "<ul><li><b>beta_c = beta_e</b> = 100 kN s2/m2: 9 kN at 0.3 m/s, the order of a bogie vertical damper (chosen).</li>\
<li><b>k_k</b> = 5 MN/m: fixings with rubber bushes (chosen).</li><li><b>C_oil</b> = 3.2 kJ/K, <b>alpha</b> = 2 W/K (chosen): the oil \
reaches about 80 degC under the 0.15 m/s bench drive.</li><li>Oil: AMG-10 by GOST 6794-75.</li></ul>",
        example: "Drive q = a*sin(w*t) with v = a*w*cos(w*t); after the transient of element k the force follows beta*v*|v|, and the oil warms by \
4*beta*w^3*a^3/(3*pi*alpha) (4.40) at steady state.",
        computed: None,
    },
};

fn damper_params(values: &[f64]) -> Result<(DamperParams, Run), String> {
    let ports = if values[PLUNGER_AREA] > 0.0 {
        for (name, vr) in [("port_area_c", PORT_C), ("port_area_e", PORT_E), ("port_d_h", PORT_D_H)] {
            if values[vr] <= 0.0 {
                return Err(format!("{name} = {}: must be > 0 when plunger_area > 0", values[vr]));
            }
        }
        let section = |[c, e, kind, l_over_d, d_h]: [usize; 5]| Section {
            area_c: values[c],
            area_e: values[e],
            shape: Shape {
                kind: if values[kind] == 0.0 { Port::Diaphragm } else { Port::Nozzle },
                d_h: values[d_h],
                l_over_d: values[l_over_d],
                lambda: values[LAMBDA],
            },
        };
        let second = match (values[PORT2_C] > 0.0, values[PORT2_E] > 0.0) {
            (false, false) => None,
            (true, true) if values[PORT2_D_H] > 0.0 => Some(section([PORT2_C, PORT2_E, PORT2_KIND, PORT2_L_OVER_D, PORT2_D_H])),
            (true, true) => return Err(format!("port2_d_h = {}: must be > 0 with a second section", values[PORT2_D_H])),
            _ => {
                return Err(format!(
                    "port2_area_c = {}, port2_area_e = {}: a second section needs both areas > 0 (both 0: none)",
                    values[PORT2_C], values[PORT2_E]
                ))
            }
        };
        Some(Ports {
            plunger_area: values[PLUNGER_AREA],
            port: section([PORT_C, PORT_E, PORT_KIND, PORT_L_OVER_D, PORT_D_H]),
            second,
            p_out: values[P_OUT],
            adiabatic: values[OIL_AT + oil::ADIABATIC] != 0.0,
        })
    } else {
        None
    };
    read_oil(values, OIL_AT, ports)
}

impl HydraulicDamper {
    /// The damper model inside.
    pub fn damper(&self) -> &Damper {
        &self.d
    }
}

/// The `HydraulicDamper` FMU model.
#[derive(Clone, Debug)]
pub struct HydraulicDamper {
    d: Damper,
    h_max: f64,
    tolerance: f64,
    /// The port flow's departure from its correlation's range, once warned.
    warned: bool,
    events: Vec<crate::fmi::Event>,
}

impl CouplingModel for HydraulicDamper {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&DAMPER_META];
        &VARIANTS
    }
    fn new(values: &[f64]) -> Result<Self, String> {
        let (p, run) = damper_params(values)?;
        let d = Damper::starting_at(p, values[coupling::Q], run.t_start)?;
        Ok(HydraulicDamper { d, h_max: run.h_max, tolerance: run.tolerance, warned: false, events: Vec::new() })
    }
    fn max_substep(&self) -> f64 {
        self.h_max
    }
    fn substep(&mut self, inputs: &[f64], dt: f64) {
        let (q0, q1) = (self.d.input(), inputs[0]);
        self.d.advance(|f| if f == 1.0 { q1 } else { q0 + (q1 - q0) * f }, dt, self.tolerance);
        if let (false, Some(note)) = (self.warned, &self.d.range_note) {
            self.warned = true;
            self.events.push(crate::fmi::Event::warning(format!("{note} (warned once)")));
        }
    }
    fn take_events(&mut self) -> Vec<crate::fmi::Event> {
        std::mem::take(&mut self.events)
    }
    fn write_outputs(&self, values: &mut [f64]) {
        let d = &self.d;
        let o = coupling::Outputs { force: d.force(), work: d.work(), absorbed: d.dissipated(), power: d.power(), stored: d.stored() };
        coupling::write_interface(values, &o);
        values[T_OIL] = d.oil.temperature;
        values[Q_AMBIENT] = d.oil.heat_lost;
        values[Q_D] = d.stroke();
        values[Q_K] = d.structure_deformation();
        values[BETA] = d.beta(if d.force() >= 0.0 { 1.0 } else { -1.0 });
    }
    fn save_state(&self) -> Vec<f64> {
        self.d.save()
    }
    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        self.d.load(state)
    }
}

// ---- InclinedDamper: two directions (4.36)-(4.37) ----

// ---- HydraulicMember: the multi-chamber member (4.3)-(4.27), two chamber types ----

pub mod inclined;
pub mod member;
