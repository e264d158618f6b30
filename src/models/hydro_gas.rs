//! `HydroGasGear_GA500`: the GA-500 hydro-gas draft gear of chapter 6, (6.1)-(6.6), as
//! a configuration of the general multi-chamber member (4.3)-(4.27) with real-gas
//! chambers whose temperatures are states (chapter 7).
//!
//! The plunger (area F0, seal friction κ₀) presses the liquid (stiffness k_lq, (6.1))
//! into the low-pressure chamber 1 (gas behind a floating piston, stroke Δ₁ = 20 mm
//! reduced, channel β₁) and the high-pressure chamber 2 (stroke 100 mm, channel β₂(q₀)
//! of (6.6), higher on the way out than in). `n_gears` identical gears act in series
//! in the coupling, as the gears of two cars do.
//!
//! Parameter choices where the monograph is ambiguous (each also in the variable's
//! description):
//! * S₂₀: chapter 6's list prints "S₂₀ = 35 kN" next to S₁₀ = 35 kN (line 1651), but the
//!   gears it was compared with (Table 5.4) had 5 MPa in the high-pressure chamber,
//!   "the pretension force should be equal to 142 kN" (line 1557), and (5.8) with
//!   142 kN reproduces Table 5.4 (tests/gas_tables.rs). Here p₀₂ = 5 MPa, so F0 =
//!   142 kN/5 MPa = 0.0284 m², r₂ = 8.57 1/m from the drawings (line 1558; the list's
//!   8.3 went with the polytropic n₂ = 1.5 fitted to tests).
//! * S₁₀ = 35 kN (p₀₁ = 1.23 MPa), r₁ = 37.6 1/m, β₁ = 10 MN·s²/m² (printed "MNs²/m":
//!   β of (4.27) is in N·s²/m²), k_lq = 320 MN/m (printed k_f), κ₀ = 0.1, κ₁ = κ₂ = 0.
//! * (6.6) is read in the chamber's flow direction: the loading coefficients while the
//!   chamber fills, the unloading ones while it empties (the monograph: by sign q̇₀).
//! * Heat exchange (7.11): α_g = h·A with the wall areas of the two chambers (0.13 m² and
//!   0.045 m² for cylinders twice as long as wide) and h = 45 W/(m²K): 6 and 2.1 W/K. The
//!   one datum the monograph gives on it is chapter 5's: "not more than 1 per cent of
//!   energy acquired by gas during adiabatic compression is lost due to the heat
//!   exchange" in the first compression of an impact (line 1480), read as the heat the
//!   gases give off over the work they take. h = 45 W/(m²K) is the largest that keeps it
//!   (0.98 % at 1 m/s, 0.44 % at 3 m/s: tests/hydro_gas.rs); the textbook 150 W/(m²K) for
//!   a gas on a wall gave 1.45-3.2 %.
//!   The wall is the oil and housing node (C = 50 kJ/K: about 100 kg of steel and 3 l of
//!   oil), which loses heat to the car (ambient) through α = 10 W/K.

use crate::coupling;
use crate::fmi::meta::{vr_of, ModelDocs, ModelMeta, Variable};
use crate::fmi::{CouplingModel, Event};
use crate::gas::{GasSpec, Law, RangeWatch, Thermal};
use crate::models::beta_table::{BetaTable, POINTS};
use crate::models::hydraulic::chambers::{BetaProfile, Chamber, Member, MemberParams, Profile, Return};
use crate::thermal::ThermalParams;

const fn par(name: &'static str, start: f64, min: f64, max: f64, unit: &'static str, display: &'static str, d: &'static str) -> Variable {
    Variable::parameter(name, start, min, max, unit, display, d)
}

const fn out(name: &'static str, unit: &'static str, display: &'static str, min: Option<f64>, d: &'static str) -> Variable {
    Variable::output(name, unit, display, min, true, d)
}

const N_VARS: usize = 66;

const VARIABLES: [Variable; N_VARS] = coupling::with_net_absorbed(coupling::table(&[
    out("x_gear", "m", "mm", Some(0.0), "Stroke q_0 = q_1 + q_2 + S_0/k_lq of one gear from its rest position (6.1)"),
    out("q_1", "m", "mm", Some(0.0), "Reduced piston displacement q_1 of the low-pressure gas chamber (6.2)"),
    out("q_2", "m", "mm", Some(0.0), "Reduced piston displacement q_2 of the high-pressure gas chamber (6.3)"),
    out("p_gas_1", "Pa", "MPa", Some(0.0), "Gas pressure in the low-pressure chamber 1"),
    out("T_gas_1", "K", "degC", Some(0.0), "Gas temperature in the low-pressure chamber 1 (7.17)"),
    out("p_gas_2", "Pa", "MPa", Some(0.0), "Gas pressure in the high-pressure chamber 2"),
    out("T_gas_2", "K", "degC", Some(0.0), "Gas temperature in the high-pressure chamber 2 (7.17)"),
    out("T_oil", "K", "degC", Some(0.0), "Temperature of the oil and housing: the gas chambers' wall"),
    out("Q_ambient", "J", "kJ", None, "Heat given off to the car (ambient) by all gears"),
    Variable::integer_parameter("n_gears", 2, 1, 4, "Identical gears in series in the coupling (2: the gears of two cars)"),
    par("plunger_area", 0.0284, 1e-4, 1.0, "m2", "cm2", "Plunger area F0 (142 kN at 5 MPa, line 1557)"),
    par("k_liquid", 320e6, 1e5, 1e12, "N/m", "MN/m", "Liquid stiffness k_lq (6.1) (k_f = 320 MN/m, line 1651)"),
    par("k_k", 1e12, 1e5, 1e13, "N/m", "MN/m", "Structure element k in series (default stiff: (6.1) has the liquid only)"),
    par("kappa_0", 0.1, 0.0, 0.9, "", "", "Plunger seal friction kappa_0 (6.1) (0.1, line 1651)"),
    par("p0_1", 1.232e6, 1e4, 50e6, "Pa", "MPa", "Filling pressure of chamber 1 at T_fill (S_10 = 35 kN / F0)"),
    par("r_1", 37.6, 0.1, 1e3, "1/m", "", "r_1 = F0/V_10 of chamber 1 (6.4) (37.6 1/m, line 1651)"),
    par("stroke_1", 0.02, 1e-4, 0.5, "m", "mm", "Reduced stroke Delta_1 of piston 1 to its stops (20 mm, line 1573)"),
    par("beta_1", 1e7, 1.0, 1e12, "N.s2/m2", "kN.s2/m2", "Channel resistance beta_1 into chamber 1 (10 MN s2/m2, line 1651)"),
    par("kappa_1", 0.0, 0.0, 0.9, "", "", "Seal friction kappa_1 of piston 1 (0, line 1651)"),
    par("n_1", 1.4, 1.0, 3.0, "", "", "Polytropic index n_1 of chamber 1 (thermal = 2) (1.4, line 1651)"),
    par("alpha_gas_1", 2.1, 0.0, 1e5, "W/K", "", "Heat exchange alpha_g of gas 1 with the wall (7.11) (45 W/m2K x 0.045 m2: chapter 5's 1 % in the first compression)"),
    par("p0_2", 5e6, 1e4, 50e6, "Pa", "MPa", "Filling pressure of chamber 2 at T_fill (5 MPa, line 1556)"),
    par("r_2", 8.57, 0.1, 1e3, "1/m", "", "r_2 = F0/V_20 of chamber 2 (8.57 1/m from the drawings, line 1558)"),
    par("stroke_2", 0.10, 1e-4, 0.5, "m", "mm", "Reduced stroke of piston 2 (100 mm, line 1556)"),
    par("kappa_2", 0.0, 0.0, 0.9, "", "", "Seal friction kappa_2 of piston 2 (0, line 1651)"),
    par("n_2", 1.5, 1.0, 3.0, "", "", "Polytropic index n_2 of chamber 2 (thermal = 2) (1.5, line 1651)"),
    par("alpha_gas_2", 6.0, 0.0, 1e5, "W/K", "", "Heat exchange alpha_g of gas 2 with the wall (7.11) (45 W/m2K x 0.13 m2: chapter 5's 1 % in the first compression)"),
    par("beta_2_in_0", 0.64e6, 0.0, 1e12, "N.s2/m2", "kN.s2/m2", "(6.6) loading: beta_2 = c0 + c1*q_0 + c7*q_0^7, c0"),
    par("beta_2_in_1", 6.65e6, 0.0, 1e12, "N.s2/m3", "", "(6.6) loading: c1"),
    par("beta_2_in_7", 67.5e11, 0.0, 1e20, "N.s2/m9", "", "(6.6) loading: c7 (67.5e5 MN s2/m9)"),
    par("beta_2_out_0", 0.1e6, 0.0, 1e12, "N.s2/m2", "kN.s2/m2", "(6.6) unloading: c0"),
    par("beta_2_out_1", 1.1e6, 0.0, 1e12, "N.s2/m3", "", "(6.6) unloading: c1"),
    par("beta_2_out_7", 760e11, 0.0, 1e20, "N.s2/m9", "", "(6.6) unloading: c7 (760e5 MN s2/m9)"),
    Variable::integer_parameter(
        "gas_law",
        2,
        0,
        5,
        "Gas law of both chambers: 0 ideal, 1 nitrogen Table 5.1 (7.1) (-50...+50 degC), 2 approximation (8.40) (-50...+483 degC as the text states it, to 136 MPa: the default, it covers the states a collision reaches), 3 Van der Waals, 4 Dieterici (7.2), 5 the choice at each moment of chapters 5 and 7 (ideal, Van der Waals, Dieterici by V against nu*b, blended across each switch)",
    ),
    Variable::integer_parameter(
        "thermal",
        3,
        0,
        3,
        "Thermal mode of both chambers: 0 adiabatic, 1 isothermal, 2 polytropic n_i (5.6), 3 heat exchange (7.9)-(7.17)",
    ),
    par("T_fill", 293.15, 223.15, 400.0, "K", "degC", "Temperature at which the chambers were filled to p0_1, p0_2"),
    par("C_oil", 5e4, 1.0, 1e8, "J/K", "kJ/K", "Heat capacity of oil and housing of one gear (about 100 kg of steel, 3 l of oil)"),
    par("alpha", 10.0, 0.0, 1e6, "W/K", "", "Heat transfer of one gear's housing to the car (ambient)"),
    par("T_ambient", 293.15, 150.0, 500.0, "K", "degC", "Ambient (car) temperature"),
    par("T_start", 293.15, 223.15, 400.0, "K", "degC", "Temperature of oil and gas at the start"),
    par("h_max", 1e-3, 1e-7, 1e-2, "s", "ms", "Largest internal sub-step"),
    par(
        "tolerance",
        1e-6,
        0.0,
        1e-3,
        "m",
        "mm",
        "Local error bound of one sub-step on the plunger position (error control); 0: fixed sub-steps of h_max",
    ),
    crate::models::yoke::ARRANGEMENT,
    Variable::integer_parameter(
        "channel_form",
        0,
        0,
        1,
        "Channels: 0 beta_1 and (6.6)'s beta_2(q_0) (the defaults); 1 (6.5) by orifice area, beta = rho*F0^3/(2*mu^2*f^2): f_1 for chamber 1, the table f_2(q_0) for chamber 2, alike both ways",
    ),
    par("mu_channel", 0.7, 0.05, 1.0, "", "", "(6.5): discharge coefficient mu of the channels (channel_form 1)"),
    par("rho_oil", 850.0, 500.0, 1500.0, "kg/m3", "", "(6.5): density rho of the oil (AMG-10, 850 kg/m3 at 20 degC) (channel_form 1)"),
    par("f_1", 4.4573e-5, 1e-10, 1e-2, "m2", "mm2", "(6.5): orifice area f_1 of chamber 1's nozzles (default: beta_1 = 10 MN s2/m2 at mu 0.7)"),
    par("f_2_q_1", 0.0, 0.0, 0.5, "m", "mm", "(6.5): f_2(q_0) table, stroke q_0 of point 1 (strictly increasing; (6.6)'s loading curve sampled by default)"),
    par("f_2_q_2", 0.04, 0.0, 0.5, "m", "mm", "(6.5): f_2(q_0) table, q_0 of point 2"),
    par("f_2_q_3", 0.07, 0.0, 0.5, "m", "mm", "(6.5): f_2(q_0) table, q_0 of point 3"),
    par("f_2_q_4", 0.09, 0.0, 0.5, "m", "mm", "(6.5): f_2(q_0) table, q_0 of point 4"),
    par("f_2_q_5", 0.105, 0.0, 0.5, "m", "mm", "(6.5): f_2(q_0) table, q_0 of point 5"),
    par("f_2_q_6", 0.12, 0.0, 0.5, "m", "mm", "(6.5): f_2(q_0) table, q_0 of point 6 (the area held beyond it)"),
    par("f_2_1", 1.7619e-4, 1e-10, 1e-2, "m2", "mm2", "(6.5): orifice area of chamber 2's grooves at point 1"),
    par("f_2_2", 1.4799e-4, 1e-10, 1e-2, "m2", "mm2", "(6.5): f_2 at point 2"),
    par("f_2_3", 1.3081e-4, 1e-10, 1e-2, "m2", "mm2", "(6.5): f_2 at point 3"),
    par("f_2_4", 1.1280e-4, 1e-10, 1e-2, "m2", "mm2", "(6.5): f_2 at point 4"),
    par("f_2_5", 9.3184e-5, 1e-10, 1e-2, "m2", "mm2", "(6.5): f_2 at point 5"),
    par("f_2_6", 7.1774e-5, 1e-10, 1e-2, "m2", "mm2", "(6.5): f_2 at point 6"),
]));

const STROKE: usize = vr_of(&VARIABLES, "x_gear");
const Q_1: usize = vr_of(&VARIABLES, "q_1");
const Q_2: usize = vr_of(&VARIABLES, "q_2");
const P_GAS_1: usize = vr_of(&VARIABLES, "p_gas_1");
const T_GAS_1: usize = vr_of(&VARIABLES, "T_gas_1");
const P_GAS_2: usize = vr_of(&VARIABLES, "p_gas_2");
const T_GAS_2: usize = vr_of(&VARIABLES, "T_gas_2");
const T_OIL: usize = vr_of(&VARIABLES, "T_oil");
const Q_AMBIENT: usize = vr_of(&VARIABLES, "Q_ambient");
const N_GEARS: usize = vr_of(&VARIABLES, "n_gears");
const AREA: usize = vr_of(&VARIABLES, "plunger_area");
const K_LIQUID: usize = vr_of(&VARIABLES, "k_liquid");
const K_K: usize = vr_of(&VARIABLES, "k_k");
const KAPPA_0: usize = vr_of(&VARIABLES, "kappa_0");
const GAS_LAW: usize = vr_of(&VARIABLES, "gas_law");
const THERMAL: usize = vr_of(&VARIABLES, "thermal");
const T_FILL: usize = vr_of(&VARIABLES, "T_fill");
const C_OIL: usize = vr_of(&VARIABLES, "C_oil");
const ALPHA: usize = vr_of(&VARIABLES, "alpha");
const T_AMBIENT: usize = vr_of(&VARIABLES, "T_ambient");
const T_START: usize = vr_of(&VARIABLES, "T_start");
const H_MAX: usize = vr_of(&VARIABLES, "h_max");
const TOLERANCE: usize = vr_of(&VARIABLES, "tolerance");

/// The value references of one gas chamber's parameters.
struct ChamberVrs {
    p0: usize,
    r: usize,
    stroke: usize,
    kappa: usize,
    n: usize,
    alpha: usize,
}

const CHAMBERS: [ChamberVrs; 2] = [
    ChamberVrs {
        p0: vr_of(&VARIABLES, "p0_1"),
        r: vr_of(&VARIABLES, "r_1"),
        stroke: vr_of(&VARIABLES, "stroke_1"),
        kappa: vr_of(&VARIABLES, "kappa_1"),
        n: vr_of(&VARIABLES, "n_1"),
        alpha: vr_of(&VARIABLES, "alpha_gas_1"),
    },
    ChamberVrs {
        p0: vr_of(&VARIABLES, "p0_2"),
        r: vr_of(&VARIABLES, "r_2"),
        stroke: vr_of(&VARIABLES, "stroke_2"),
        kappa: vr_of(&VARIABLES, "kappa_2"),
        n: vr_of(&VARIABLES, "n_2"),
        alpha: vr_of(&VARIABLES, "alpha_gas_2"),
    },
];
const BETA_1: usize = vr_of(&VARIABLES, "beta_1");
const CHANNEL_FORM: usize = vr_of(&VARIABLES, "channel_form");
const MU_CHANNEL: usize = vr_of(&VARIABLES, "mu_channel");
const RHO_OIL: usize = vr_of(&VARIABLES, "rho_oil");
const F_1: usize = vr_of(&VARIABLES, "f_1");
const F_2_Q: usize = vr_of(&VARIABLES, "f_2_q_1");
const F_2: usize = vr_of(&VARIABLES, "f_2_1");
const BETA_2_IN: usize = vr_of(&VARIABLES, "beta_2_in_0");
const BETA_2_OUT: usize = vr_of(&VARIABLES, "beta_2_out_0");

pub static META: ModelMeta = ModelMeta {
    model_identifier: "HydroGasGear_GA500",
    model_name: "railfmu.HydroGasGear_GA500",
    description: "GA-500 hydro-gas draft gear (monograph chapter 6) with real-gas chambers and their temperatures (chapters 5, 7)",
    variables: &VARIABLES,
    units: crate::models::units::RAILWAY,
    default_stop_time: 2.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::DraftGear,
    docs: ModelDocs {
        summary: "The plunger presses AMG-10 oil through jet nozzles into a low-pressure gas chamber (floating piston, 20 mm to its \
stops) and, through the profiled grooves of the rod, into the high-pressure chamber, whose resistance beta_2(q_0) rises with the \
stroke and is far higher on the way back (6.6): the gear returns slowly, the second weakness chapter 6 names. Each gas chamber has \
its own temperature and pressure: nitrogen by the approximation (8.40) by default (Table 5.1 stops at +50 degC, which a collision's \
gas passes within 15-70 ms from 4 km/h on), heated by compression and exchanging heat with the oil and housing, \
which exchange heat with the car. In a yoke (arrangement 0, the default) the gear is compressed by |q| in draft and buff alike; \
n_gears gears in series.",
        source: "Manashkin, Myamlin, Prikhodko (2007), chapter 6 (lines 1589-1671), gas laws and heat exchange of chapters 5 and 7; \
built on the multi-chamber member of chapter 4.",
        equations: &[
            ("(6.1)", "S_0 = |S|/(1 + kappa_0*sign(dq_0/dt)); q_0 = q_1 + q_2 + S_0/k_lq (k_lq in series with element k)."),
            ("(6.2)-(6.3), (4.27)", "dq_i/dt = sqrt(|S_0 - S_i|/beta_i)*sign(S_0 - S_i) beyond the band S_Ri*(1 -/+ kappa_i), pistons held at 0 and Delta_i."),
            ("(5.1), (6.4)", "S_Ri = F0*p_i, the gas volume V_i = V_i0*(1 - r_i*q_i), r_i = F0/V_i0."),
            ("(6.6)", "beta_2(q_0) = 0.64 + 6.65*q_0 + 67.5e5*q_0^7 MN s2/m2 filling, 0.1 + 1.1*q_0 + 760e5*q_0^7 emptying."),
            (
                "(6.5)",
                "channel_form 1: dq_j/dt = mu f_j(q_0) sqrt(2 |S_0 - S_j|/(rho F0^3)) sign(S_0 - S_j), i.e. beta_j = rho F0^3/(2 mu^2 f_j^2): \
f_1 constant, f_2(q_0) linear between six points (by default (6.6)'s loading curve sampled at mu = 0.7, rho = 850 kg/m3), alike both ways.",
            ),
            ("(7.1), (7.2), Table 5.1", "p_i from the chosen law at (nu_i, V_i, T_i); nu_i from the filling p0_i at T_fill."),
            ("(7.8)-(7.10)", "First approximation on the isentrope: dT/dV = -T*(dp/dT)_V/(nu*C_v), C_v = 5R/2 (k = 1.4)."),
            ("(7.11)-(7.17)", "Heat to the wall -alpha_g*(T_a/2 + T/2 - T_oil)*dt, seal friction kappa_i*S_Ri*|dq_i|; T = T_a + dQ/(nu*C_v)."),
            ("stepping", "Implicit sub-steps (BDF2, backward Euler where the plunger turns), the gas forces linearised by their stiffness \
along the isentrope; sub-steps by error control, local error of the plunger position below `tolerance` (1e-6 m: a 2 m/s collision's \
peak force within 0.03 % of a 10 us grid, about one sub-step per 1 ms host step in slow motion, one per call at rest)."),
            ("energy", "E_stored = elastic energy of liquid and element k + the work each gas returns expanding isentropically to its rest \
volume (isothermally in mode 1, along the polytrope in mode 2); E_abs = W - E_stored: throttling, seal friction, and what the gas's \
heat exchange took from the work it can return. The heat the gas gives off goes to the oil, and with the throttling heat from there to the car (Q_ambient)."),
        ],
        defaults: "<ul><li>F0 = 0.0284 m2, p0_2 = 5 MPa, r_2 = 8.57 1/m: the tested gears of Table 5.4 (lines 1556-1558; chapter 6's \
list prints S_20 = 35 kN, which contradicts them, see the module documentation).</li><li>S_10 = 35 kN, r_1 = 37.6 1/m, beta_1 = 10 \
MN s2/m2, k_lq = 320 MN/m, kappa_0 = 0.1, (6.6): chapter 6's parameter list (line 1651).</li><li>alpha_gas = 45 W/(m2 K) (the largest that keeps chapter 5's 1 % of the gas work lost as heat in the first compression) times the \
chamber wall areas; C_oil and alpha: estimates for the housing, documented with each variable.</li></ul>",
        example: "Two 100 t cars at 1.5 m/s through the coupling of two gears: the gas of chamber 2 heats by some tens of kelvin during the \
compression, the gear holds most of the energy in the gas, then returns slowly through the high unloading resistance.",
        computed: None,
    },
};

fn thermal(values: &[f64], c: &ChamberVrs) -> Thermal {
    match values[THERMAL] as i64 {
        0 => Thermal::Adiabatic,
        1 => Thermal::Isothermal,
        2 => Thermal::Polytropic { n: values[c.n] },
        _ => Thermal::Exchange { alpha: values[c.alpha] },
    }
}

/// (6.5)'s channels (channel_form 1): the factor ρ·F0³/(2μ²) of β = factor/f² and chamber
/// 2's area table f₂(q₀); `None` for (6.6)'s resistances.
fn orifices(values: &[f64]) -> Result<Option<(f64, BetaTable)>, String> {
    if values[CHANNEL_FORM] == 0.0 {
        return Ok(None);
    }
    let factor = values[RHO_OIL] * values[AREA].powi(3) / (2.0 * values[MU_CHANNEL].powi(2));
    let area = BetaTable::from_values(values, POINTS as f64, F_2_Q, F_2, 1e-10, |i| format!("f_2_q_{i}"), |i| format!("f_2_{i}"))?;
    Ok(Some((factor, area)))
}

/// The member of one gear, from the FMU's value table.
pub fn member(values: &[f64]) -> Result<Member, String> {
    let f0 = values[AREA];
    let (t_fill, t_start) = (values[T_FILL], values[T_START]);
    let orifices = orifices(values)?;
    let mut chambers = Vec::new();
    for (i, c) in CHAMBERS.iter().enumerate() {
        let (r, stroke) = (values[c.r], values[c.stroke]);
        if r * stroke >= 1.0 {
            return Err(format!(
                "r_{n} = {r} 1/m with stroke_{n} = {stroke} m: r*stroke must be < 1 (the piston would close the gas volume)",
                n = i + 1
            ));
        }
        let v0 = f0 / r;
        // Filled at T_fill, the gas has the moles of p0 there; its state at T_start is the
        // same moles in the same volume (5.2).
        let g = GasSpec::filled_at(Law::from_parameter(values[GAS_LAW])?, v0, values[c.p0], t_fill, t_start, thermal(values, c))
            .map_err(|e| format!("chamber {}: {e}", i + 1))?;
        // The full stroke must stay clear of the co-volume.
        g.check_volume(v0 * (1.0 - r * stroke)).map_err(|e| format!("chamber {}: at full stroke the {e}", i + 1))?;
        let profile = (i == 1).then(|| BetaProfile {
            loading: [values[BETA_2_IN], values[BETA_2_IN + 1], values[BETA_2_IN + 2]],
            unloading: [values[BETA_2_OUT], values[BETA_2_OUT + 1], values[BETA_2_OUT + 2]],
        });
        if let Some(p) = profile {
            if p.loading[0] <= 0.0 || p.unloading[0] <= 0.0 {
                return Err(format!(
                    "beta_2_in_0 = {}, beta_2_out_0 = {}: both must be > 0 (a channel without resistance)",
                    p.loading[0], p.unloading[0]
                ));
            }
        }
        let (beta, profile) = match orifices {
            // (6.5): the channels by their orifice areas.
            Some((factor, _)) if i == 0 => (factor / values[F_1].powi(2), None),
            Some((factor, area)) => (factor / area.value(0.0).powi(2), Some(Profile::Orifice { area, factor })),
            None => (if i == 0 { values[BETA_1] } else { values[BETA_2_IN] }, profile.map(Profile::Polynomial)),
        };
        chambers.push(Chamber { count: 1.0, beta, stroke, kappa: values[c.kappa], ret: Return::RealGas(Box::new(g)), profile });
    }
    let p = MemberParams {
        chambers,
        k_k: values[K_K],
        plunger_area: f0,
        liquid_length: 1.0,
        adiabatic: true,
        mean_pressure: 0.0,
        kappa_0: values[KAPPA_0],
        rear: None,
        exact_column: false,
        k_liquid: Some(values[K_LIQUID]),
        thermal: ThermalParams { capacity: values[C_OIL], conductance: values[ALPHA], ambient: values[T_AMBIENT] },
        tolerance: values[TOLERANCE],
        // Chapter 5's resistances are given at the gear's state; their temperature
        // dependence is the gas's (chapter 7), not a β(T) of the oil.
        beta_expansion: 0.0,
        beta_t_ref: t_start,
    };
    Ok(Member::new(p, t_start))
}

/// The FMU model: `n_gears` identical members in series.
#[derive(Clone, Debug)]
pub struct HydroGasGear {
    m: Member,
    n: f64,
    h_max: f64,
    /// Each chamber warns once when it leaves its law's data.
    watch: RangeWatch<2>,
    events: Vec<Event>,
}

impl CouplingModel for HydroGasGear {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&META];
        &VARIANTS
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let mut m = member(values)?;
        let n = values[N_GEARS];
        m.move_to(values[coupling::Q] / n, 0.0);
        if let Some(why) = &m.failure {
            return Err(format!("at the start displacement q = {} m: {why}", values[coupling::Q]));
        }
        Ok(HydroGasGear { m, n, h_max: values[H_MAX], watch: RangeWatch::default(), events: Vec::new() })
    }

    fn max_substep(&self) -> f64 {
        self.h_max
    }

    fn substep(&mut self, inputs: &[f64], dt: f64) {
        self.m.move_to(inputs[0] / self.n, dt);
        for (i, state) in self.m.gas.iter().enumerate() {
            let (Some(s), Return::RealGas(g)) = (state, &self.m.p.chambers[i].ret) else { continue };
            if let Some(text) = self.watch.check(i, g.law.as_law(), s.pressure, s.temperature) {
                self.events.push(Event::warning(text));
            }
        }
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let (m, n) = (&self.m, self.n);
        values[coupling::S] = m.force();
        values[coupling::W] = n * m.work();
        values[coupling::P_DISS] = n * m.power();
        // (6.1): the pistons' displacements and the liquid's compression; when the coupling
        // has come apart the plunger rides on the returning liquid.
        values[STROKE] = m.q[0] + m.q[1] + m.force().min(0.0).abs() / m.k_series();
        values[Q_1] = m.q[0];
        values[Q_2] = m.q[1];
        let gas = |i: usize| m.gas[i].map_or((0.0, 0.0), |s| (s.pressure, s.temperature));
        (values[P_GAS_1], values[T_GAS_1]) = gas(0);
        (values[P_GAS_2], values[T_GAS_2]) = gas(1);
        values[T_OIL] = m.oil.temperature;
        values[Q_AMBIENT] = n * m.oil.heat_lost;
    }

    /// The gases' returnable work is an integral along each isentrope.
    const DEFERRED_OUTPUTS: &'static [usize] = &[coupling::E_ABS, coupling::E_STORED];

    fn write_deferred_outputs(&self, values: &mut [f64]) {
        let stored = self.m.stored();
        values[coupling::E_STORED] = self.n * stored;
        values[coupling::E_ABS] = self.n * (self.m.work() - stored);
    }

    fn save_state(&self) -> Vec<f64> {
        let mut s = self.m.save();
        s.extend(self.watch.warned.map(|w| if w { 1.0 } else { 0.0 }));
        s
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        let Some((member, warned)) = state.split_last_chunk::<2>() else { return Err("state too short".into()) };
        self.m.load(member)?;
        self.watch.warned = warned.map(|w| w != 0.0);
        Ok(())
    }

    fn take_events(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }

    fn failure(&self) -> Option<String> {
        self.m.failure.clone()
    }
}
