//! The `HydraulicMember` FMU: the general multi-chamber member (4.3)-(4.34).

use super::*;
use crate::models::beta_table::BetaTable;
use crate::models::hydraulic::chambers::{Chamber, Member, MemberParams, Profile, Return};
use crate::models::hydraulic::rear::Rear;

/// Offsets of a chamber block's parameters from its first value reference (the order in
/// which `chamber_block` declares them and the reader takes them).
pub mod chamber {
    pub const COUNT: usize = 0;
    pub const BETA: usize = 1;
    pub const STROKE: usize = 2;
    pub const KAPPA: usize = 3;
    pub const RETURN: usize = 4;
    pub const S_R0: usize = 5;
    pub const K_R: usize = 6;
    pub const L_GAS: usize = 7;
    pub const N_GAS: usize = 8;
    pub const AREA: usize = 9;
}

pub const T_OIL: usize = vr_of(&TABLE, "T_oil");
pub const Q_AMBIENT: usize = vr_of(&TABLE, "Q_ambient");
pub const Q_1: usize = vr_of(&TABLE, "q_1");
pub const Q_2: usize = vr_of(&TABLE, "q_2");
pub const Q_1_PISTON: usize = vr_of(&TABLE, "q_1_piston");
pub const Q_2_PISTON: usize = vr_of(&TABLE, "q_2_piston");
pub const K_SERIES: usize = vr_of(&TABLE, "k_series");
pub const K_K: usize = vr_of(&TABLE, "k_k");
pub const PLUNGER_AREA: usize = vr_of(&TABLE, "plunger_area");
pub const LIQUID_LENGTH: usize = vr_of(&TABLE, "liquid_length");
pub const ADIABATIC: usize = vr_of(&TABLE, "adiabatic");
pub const MEAN_PRESSURE: usize = vr_of(&TABLE, "mean_pressure");
pub const KAPPA_0: usize = vr_of(&TABLE, "kappa_0");
/// Chamber blocks: count, beta, stroke, kappa, return kind, S_R0, k_R, l_gas, n_gas, area.
pub const CHAMBER_1: usize = vr_of(&TABLE, "n_1");
pub const CHAMBER: usize = 10;
pub const CHAMBER_2: usize = vr_of(&TABLE, "n_2");
pub const C_OIL: usize = vr_of(&TABLE, "C_oil");
pub const ALPHA: usize = vr_of(&TABLE, "alpha");
pub const T_AMBIENT: usize = vr_of(&TABLE, "T_ambient");
pub const T_START: usize = vr_of(&TABLE, "T_start");
pub const H_MAX: usize = vr_of(&TABLE, "h_max");
pub const TOLERANCE: usize = vr_of(&TABLE, "tolerance");
pub const BETA_REAR: usize = vr_of(&TABLE, "beta_rear");
pub const BETA_FOLLOWS_T: usize = vr_of(&TABLE, "beta_follows_T");
pub const EXPANSION: usize = vr_of(&TABLE, "expansion");
pub const T_REF: usize = vr_of(&TABLE, "T_ref");
pub const S_REAR: usize = vr_of(&TABLE, "S_rear");
pub const BETA_REAR_IN: usize = vr_of(&TABLE, "beta_rear_in");
pub const REAR_AREA: usize = vr_of(&TABLE, "rear_area");
pub const P_REAR: usize = vr_of(&TABLE, "p_rear");
pub const TABLE_N: usize = vr_of(&TABLE, "table_n");
pub const TABLE_X_1: usize = vr_of(&TABLE, "table_x_1");
pub const TABLE_BETA_1: usize = vr_of(&TABLE, "table_beta_1");
pub const COLUMN_FORM: usize = vr_of(&TABLE, "column_form");
pub const N_VARS: usize = 69;

const BETA_POINTS: usize = crate::models::beta_table::POINTS;
const TABLE_X: [&str; BETA_POINTS] = ["table_x_1", "table_x_2", "table_x_3", "table_x_4", "table_x_5", "table_x_6"];
const TABLE_BETA: [&str; BETA_POINTS] = ["table_beta_1", "table_beta_2", "table_beta_3", "table_beta_4", "table_beta_5", "table_beta_6"];

const NAMES: [[&str; CHAMBER]; 2] = [
    ["n_1", "beta_1", "stroke_1", "kappa_1", "return_1", "S_R0_1", "k_R_1", "l_gas_1", "n_gas_1", "area_1"],
    ["n_2", "beta_2", "stroke_2", "kappa_2", "return_2", "S_R0_2", "k_R_2", "l_gas_2", "n_gas_2", "area_2"],
];

/// The defaults of one chamber type.
struct ChamberDefaults {
    count: i32,
    beta: f64,
    stroke: f64,
    kind: i32,
    s0: f64,
}

const fn chamber_block(v: &mut [Variable; N_VARS], at: usize, n: &[&'static str; CHAMBER], d: ChamberDefaults) {
    let ChamberDefaults { count, beta, stroke, kind, s0 } = d;
    v[at + chamber::COUNT] =
        Variable::integer_parameter(n[chamber::COUNT], count, 0, 16, "Number a_i of identical chambers of this type (0: none) (4.6)");
    v[at + chamber::BETA] = Variable::parameter(
        n[chamber::BETA],
        beta,
        1.0,
        1e12,
        "N.s2/m2",
        "kN.s2/m2",
        "Resistance coefficient beta_i of the channel into the chamber (4.27)-(4.28), reduced to the plunger",
    );
    v[at + chamber::STROKE] = Variable::parameter(
        n[chamber::STROKE],
        stroke,
        0.0,
        1.0,
        "m",
        "mm",
        "Stroke Delta_i of the chamber's piston (4.27): on its own area where area_i > 0, else reduced (4.23)",
    );
    v[at + chamber::KAPPA] = Variable::parameter(n[chamber::KAPPA], 0.02, 0.0, 0.9, "", "", "Seal friction coefficient kappa_i (4.27)");
    v[at + chamber::RETURN] = Variable::integer_parameter(
        n[chamber::RETURN],
        kind,
        0,
        1,
        "Return mechanism: 0 linear spring S_R0 + k_R*q; 1 gas S_R0*(l_gas/(l_gas - q))^n_gas (5.6)",
    );
    v[at + chamber::S_R0] = Variable::parameter(
        n[chamber::S_R0],
        s0,
        0.0,
        1e8,
        "N",
        "kN",
        "Initial return force S_R0: S*_R on the chamber's piston where area_i > 0, else reduced to the plunger (4.7)",
    );
    v[at + chamber::K_R] = Variable::parameter(
        n[chamber::K_R],
        1e6,
        0.0,
        1e12,
        "N/m",
        "MN/m",
        "Spring stiffness k_R (return 0): on the chamber's piston where area_i > 0, else reduced",
    );
    v[at + chamber::L_GAS] = Variable::parameter(
        n[chamber::L_GAS],
        0.2,
        0.0,
        100.0,
        "m",
        "mm",
        "Gas column length (return 1): V_0/F_i where area_i > 0, else reduced V_0/F_0; must exceed the stroke",
    );
    v[at + chamber::N_GAS] =
        Variable::parameter(n[chamber::N_GAS], 1.3, 1.0, 2.0, "", "", "Polytropic index n (return 1): 1 isothermal, 1.4 adiabatic");
    v[at + chamber::AREA] = Variable::parameter(
        n[chamber::AREA],
        0.0,
        0.0,
        1.0,
        "m2",
        "cm2",
        "Area F_i of the chamber's piston (4.7): its stroke, return force, stiffness and gas length are then given on its own piston and reduced to the plunger; 0: they are given reduced",
    );
}

const fn variables() -> [Variable; N_VARS] {
    let mut v = coupling::table::<N_VARS>(&[coupling::INTERFACE[0]; N_VARS - 7]);
    let mut at = coupling::FIRST_MODEL_VR;
    put(&mut v, &mut at, Variable::output("T_oil", "K", "degC", Some(0.0), true, "Oil temperature of the member (4.39)-(4.41)"));
    put(&mut v, &mut at, Variable::output("Q_ambient", "J", "kJ", None, true, "Heat given off to ambient"));
    put(
        &mut v,
        &mut at,
        Variable::output("q_1", "m", "mm", Some(0.0), true, "Reduced piston displacement in the chambers of type 1 (4.23)"),
    );
    put(&mut v, &mut at, Variable::output("q_2", "m", "mm", Some(0.0), true, "Reduced piston displacement in the chambers of type 2"));
    put(
        &mut v,
        &mut at,
        Variable::output(
            "q_1_piston",
            "m",
            "mm",
            Some(0.0),
            true,
            "Travel of the pistons of type 1 on their own area, F0*q_1/F_1 (4.23) (q_1 where area_1 = 0)",
        ),
    );
    put(
        &mut v,
        &mut at,
        Variable::output("q_2_piston", "m", "mm", Some(0.0), true, "Travel of the pistons of type 2 on their own area, F0*q_2/F_2 (4.23)"),
    );
    put(
        &mut v,
        &mut at,
        Variable::output("k_series", "N/m", "MN/m", Some(0.0), true, "Series stiffness k* of element k and the liquid column (4.26)"),
    );
    put(&mut v, &mut at, Variable::parameter("k_k", 1e9, 1.0, 1e13, "N/m", "MN/m", "Stiffness k_k of the structure element k (4.4)-(4.6)"));
    put(&mut v, &mut at, Variable::parameter("plunger_area", 0.01, 0.0, 1.0, "m2", "cm2", "Plunger area F0 (4.3)"));
    put(&mut v, &mut at, Variable::parameter("liquid_length", 0.05, 0.0, 10.0, "m", "mm", "Liquid column length l of chamber O (4.26)"));
    put(
        &mut v,
        &mut at,
        Variable::integer_parameter("adiabatic", 1, 0, 1, "Liquid modulus: 1 adiabatic (4.17), impacts; 0 isothermal (4.15), slow loading"),
    );
    put(
        &mut v,
        &mut at,
        Variable::parameter("mean_pressure", 10e6, 0.0, 1e9, "Pa", "MPa", "Expected mean pressure for the liquid modulus (4.25)"),
    );
    put(&mut v, &mut at, Variable::parameter("kappa_0", 0.02, 0.0, 0.9, "", "", "Plunger seal friction coefficient kappa_0 (4.3)"));
    chamber_block(&mut v, at, &NAMES[0], ChamberDefaults { count: 1, beta: 2e5, stroke: 0.06, kind: 0, s0: 2e4 });
    at += CHAMBER;
    chamber_block(&mut v, at, &NAMES[1], ChamberDefaults { count: 0, beta: 5e5, stroke: 0.04, kind: 1, s0: 5e4 });
    at += CHAMBER;
    put(&mut v, &mut at, Variable::parameter("C_oil", 1e4, 1.0, 1e8, "J/K", "kJ/K", "Heat capacity of oil and housing"));
    put(&mut v, &mut at, Variable::parameter("alpha", 5.0, 0.0, 1e6, "W/K", "", "Heat-transfer coefficient to ambient"));
    put(&mut v, &mut at, Variable::parameter("T_ambient", 293.15, 150.0, 500.0, "K", "degC", "Ambient temperature"));
    put(&mut v, &mut at, Variable::parameter("T_start", 293.15, 150.0, 1000.0, "K", "degC", "Oil temperature at the start"));
    put(&mut v, &mut at, Variable::parameter("h_max", 1e-3, 1e-7, 1e-2, "s", "ms", "Largest internal sub-step"));
    put(
        &mut v,
        &mut at,
        Variable::parameter(
            "tolerance",
            1e-7,
            0.0,
            1e-3,
            "m",
            "mm",
            "Local error bound of one sub-step on the plunger position (error control); 0: fixed sub-steps of h_max",
        ),
    );
    put(
        &mut v,
        &mut at,
        Variable::parameter(
            "beta_rear",
            0.0,
            0.0,
            1e12,
            "N.s2/m2",
            "kN.s2/m2",
            "Resistance coefficient beta_out of the after-plunger chamber's outflow (4.34), reduced; 0: no after-plunger chamber",
        ),
    );
    put(
        &mut v,
        &mut at,
        Variable::output(
            "S_rear",
            "N",
            "kN",
            Some(0.0),
            true,
            "Force S_N+1 of the after-plunger chamber on the plunger's rear face (4.3), (4.34)",
        ),
    );
    put(
        &mut v,
        &mut at,
        Variable::parameter(
            "beta_rear_in",
            1e5,
            0.0,
            1e12,
            "N.s2/m2",
            "kN.s2/m2",
            "Resistance coefficient of the channel from chamber O into the after-plunger chamber, reduced (4.27), (4.34); 0: the chamber is refilled from the reservoir through a non-return valve instead",
        ),
    );
    put(
        &mut v,
        &mut at,
        Variable::parameter(
            "rear_area",
            0.0,
            0.0,
            1.0,
            "m2",
            "cm2",
            "Area F_N+1 of the after-plunger chamber (the plunger less its rod), at most plunger_area; 0: plunger_area (a through rod)",
        ),
    );
    put(&mut v, &mut at, Variable::output("p_rear", "Pa", "MPa", Some(0.0), true, "Pressure in the after-plunger chamber (4.34)"));
    put(
        &mut v,
        &mut at,
        Variable::integer_parameter(
            "table_n",
            0,
            0,
            BETA_POINTS as i32,
            "Points of a beta_1(x) table in use: the channel of chamber type 1 then has the resistance of the table at the plunger position x (2-6 points; 0: beta_1 constant)",
        ),
    );
    let mut i = 0;
    while i < BETA_POINTS {
        put(
            &mut v,
            &mut at,
            Variable::parameter(
                TABLE_X[i],
                0.02 * i as f64,
                0.0,
                10.0,
                "m",
                "mm",
                "beta_1(x) table: plunger position of the point (strictly increasing)",
            ),
        );
        i += 1;
    }
    let mut i = 0;
    while i < BETA_POINTS {
        put(
            &mut v,
            &mut at,
            Variable::parameter(
                TABLE_BETA[i],
                2e5,
                1.0,
                1e12,
                "N.s2/m2",
                "kN.s2/m2",
                "beta_1(x) table: resistance at the point, reduced to the plunger",
            ),
        );
        i += 1;
    }
    put(
        &mut v,
        &mut at,
        Variable::integer_parameter(
            "beta_follows_T",
            1,
            0,
            1,
            "1: every beta_i (and beta_rear) follows the oil temperature through rho(T)/rho(T_ref), (4.28) with xi constant; 0: held",
        ),
    );
    put(
        &mut v,
        &mut at,
        Variable::parameter(
            "expansion",
            8.5e-4,
            0.0,
            1e-2,
            "1/K",
            "",
            "Oil: volumetric thermal expansion coefficient (8.5e-4 1/K chosen for a mineral oil)",
        ),
    );
    put(&mut v, &mut at, Variable::parameter("T_ref", 293.15, 150.0, 500.0, "K", "degC", "Temperature at which the beta_i are given"));
    put(
        &mut v,
        &mut at,
        Variable::integer_parameter(
            "column_form",
            0,
            0,
            1,
            "Liquid column of chamber O: 0 linear (4.25)-(4.26), modulus at mean_pressure; 1 exact compression (4.21)-(4.22), the column l - x at its own pressure (liquid_length must exceed the chambers' full displacement)",
        ),
    );
    put(&mut v, &mut at, crate::models::yoke::ARRANGEMENT_ONE_WAY);
    assert!(at == N_VARS, "the table holds N_VARS variables");
    v
}

/// The table, as a constant so that the value references above resolve in it.
const TABLE: [Variable; N_VARS] = variables();
static VARS: [Variable; N_VARS] = TABLE;

pub static META: ModelMeta = ModelMeta {
    model_identifier: "HydraulicMember",
    model_name: "railfmu.HydraulicMember",
    description: "General multi-chamber hydraulic member (monograph 4.3-4.27): plunger, channels, chambers with return mechanisms, stops and seal friction",
    variables: &VARS,
    units: crate::models::units::RAILWAY,
    default_stop_time: 1.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::Element,
    docs: ModelDocs {
        summary: "A plunger presses liquid from chamber O through throttling channels into up to two types of chambers (a_i each), each with a \
return mechanism (spring or gas), a stroke and seal friction; the liquid column's compressibility and element k are in series. Works in \
compression (q &lt; 0) by default (arrangement 1; arrangement 0 puts it in a yoke, compressed by |q| both ways); it lifts off when the chambers' pistons are ahead of the coupling, and the return mechanisms push them back. With beta_rear &gt; 0 the after-plunger chamber (4.34) of area rear_area takes part: fed from chamber O through its channel (beta_rear_in), it takes the liquid the plunger's rear side makes room for; with a rod (rear_area &lt; plunger_area) a compression also pressurises it, and on the return stroke its liquid goes back to chamber O through beta_rear: the member then also resists extension, about beta_rear*v^2 for a through rod. With beta_rear_in = 0 it is refilled from the reservoir through a non-return valve instead.",
        source: "Manashkin, Myamlin, Prikhodko (2007), chapter 4 (lines 1155-1315); gas return in the form of (5.6).",
        equations: &[
            ("(4.3)", "Plunger seal friction and the after-plunger chamber: S_0 = S/(1 + kappa_0*sign(dq/dt)*sign(S)) + S_N+1 (read: the friction on the coupling's share, opposing the plunger; the printed form where S_N+1 = 0)."),
            ("(4.34)", "After-plunger chamber of area F_N+1 = r*F0, capacity r*x (reduced, x the plunger position): reduced force sigma = E_fl*F0*(c/(r*x) - 1) while its liquid content c exceeds the capacity, S_N+1 = r*sigma on the plunger; rates sqrt((p_O*F0 - sigma)/beta_rear_in) in from chamber O, sqrt((sigma - p_O*F0)/beta_rear) back, c part of chamber O's volume balance."),
            ("(4.7), (4.23)", "A chamber's values given on its own piston (area_i &gt; 0) reduced to the plunger: S_R = S*_R*F0/F_i, q_i = F_i*q*_i/F0 (stroke, gas length), k_R = k*_R*(F0/F_i)^2; beta_i is always the channel's resistance reduced to the plunger (4.28)."),
            ("(4.21)-(4.22)", "column_form = 1: the plunger stands D = x + (l - x)*eps(p)/(1 + eps(p)) + S/k_k ahead, x the liquid displaced \
into the chambers, p = S/F0, eps of AMG-10 by (4.14) or (4.16) (p/E in (4.22) read as the relative volume change, the secant modulus); \
the column stores (l - x)*F0*G(p), G = integral of p*deps/(1 + eps)^2. From mass conservation; (4.24) has the factor rho0/rho_O once more on \
the chambers' displacements."),
            ("(4.11)-(4.12), (4.25)-(4.26)", "Liquid column k_lq = (E_lq + p_mean)*F0/l in series with element k, E_lq of AMG-10 at the mean pressure p_mean."),
            ("(4.27)", "Chamber rates sqrt(|S_0 - S_i|/beta_i) beyond the friction band, stop conditions at 0 and Delta_i."),
            ("beta_1(x)", "table_n &gt; 0: chamber type 1's channel resistance from a table against the plunger position x (the text after (4.33): beta_i may depend on q_O), linear between its points and constant beyond; the table type of chapter 9's (9.18)."),
            ("(5.6)", "Gas return S_R0*(l/(l - q))^n."),
            ("stepping", "Implicit sub-steps (BDF2, backward Euler where the plunger turns), the return forces linearised by their \
stiffness; sub-steps by error control, local error of the plunger position below `tolerance` (1e-7 m: a 1 m/s impact's peak force within \
0.005 % of a 10 us grid)."),
        ],
        defaults: "<ul><li>One chamber of 60 mm stroke, beta 200 kN s2/m2, spring return 20 kN + 1 MN/m; a second (gas) chamber type \
is there with n_2 = 0 (off). All chosen to show the model, not a catalogued absorber.</li><li>The channels' beta_i (and beta_rear) are given at \
T_ref and follow the oil temperature T_oil (which the member computes from its dissipation, (4.39)-(4.41)) through the density, \
beta_i*rho(T)/rho(T_ref) with the expansion 8.5e-4 1/K, as the damper's given beta does; beta_follows_T = 0 holds them. The \
liquid column's modulus is taken at T_start.</li></ul>",
        example: "A car running at 1 m/s into a stop through the member: the force rises with beta*v^2 while the chamber fills, then the \
return spring brings the piston back after the car has stopped.",
        computed: None,
    },
};

/// The member's parameters from the FMU's value table, every one checked.
pub fn read(values: &[f64]) -> Result<MemberParams, String> {
    let mut chambers = vec![];
    for (i, at) in [CHAMBER_1, CHAMBER_2].into_iter().enumerate() {
        let n = &NAMES[i];
        if values[at + chamber::COUNT] == 0.0 {
            continue;
        }
        let g = Reduction::of(values, at)?;
        let ret = if values[at + chamber::RETURN] == 0.0 {
            Return::Spring { s0: g.force * values[at + chamber::S_R0], k: g.stiffness * values[at + chamber::K_R] }
        } else {
            if values[at + chamber::L_GAS] <= values[at + chamber::STROKE] {
                return Err(format!(
                    "{} = {} m: must exceed {} = {} m (the gas column cannot close)",
                    n[chamber::L_GAS],
                    values[at + chamber::L_GAS],
                    n[chamber::STROKE],
                    values[at + chamber::STROKE]
                ));
            }
            Return::Gas {
                s0: g.force * values[at + chamber::S_R0],
                l: g.length * values[at + chamber::L_GAS],
                n: values[at + chamber::N_GAS],
            }
        };
        chambers.push(Chamber {
            count: values[at + chamber::COUNT],
            beta: values[at + chamber::BETA],
            stroke: g.length * values[at + chamber::STROKE],
            kappa: values[at + chamber::KAPPA],
            ret,
            profile: if i == 0 { beta_table(values)?.map(Profile::Table) } else { None },
        });
    }
    if chambers.is_empty() {
        return Err("n_1 = n_2 = 0: the member needs at least one chamber".into());
    }
    for (name, vr) in [("k_k", K_K), ("plunger_area", PLUNGER_AREA), ("liquid_length", LIQUID_LENGTH), ("C_oil", C_OIL)] {
        if values[vr] <= 0.0 {
            return Err(format!("{name} = {}: must be > 0", values[vr]));
        }
    }
    let exact_column = values[COLUMN_FORM] != 0.0;
    if exact_column && values[BETA_REAR] > 0.0 && values[BETA_REAR_IN] > 0.0 {
        return Err(format!(
            "column_form = 1 with beta_rear_in = {}: the exact column with an after-plunger chamber fed from chamber O is not modelled (the chamber's content adds to the plunger's travel without a bound on it); give the linear column or beta_rear_in = 0",
            values[BETA_REAR_IN]
        ));
    }
    if exact_column {
        let full: f64 = chambers.iter().map(|c| c.count * c.stroke).sum();
        if values[LIQUID_LENGTH] <= full {
            return Err(format!(
                "liquid_length = {} m: with column_form = 1 it must exceed the chambers' full displacement sum(n_i*stroke_i) = {full} m (the plunger would reach the partition)",
                values[LIQUID_LENGTH]
            ));
        }
    }
    Ok(MemberParams {
        exact_column,
        chambers,
        k_k: values[K_K],
        plunger_area: values[PLUNGER_AREA],
        liquid_length: values[LIQUID_LENGTH],
        adiabatic: values[ADIABATIC] != 0.0,
        mean_pressure: values[MEAN_PRESSURE],
        kappa_0: values[KAPPA_0],
        rear: rear(values)?,
        k_liquid: None,
        thermal: ThermalParams { capacity: values[C_OIL], conductance: values[ALPHA], ambient: values[T_AMBIENT] },
        tolerance: values[TOLERANCE],
        beta_expansion: if values[BETA_FOLLOWS_T] != 0.0 { values[EXPANSION] } else { 0.0 },
        beta_t_ref: values[T_REF],
    })
}

/// The β_1(x) table of chamber type 1's channel, if one is in use.
fn beta_table(values: &[f64]) -> Result<Option<BetaTable>, String> {
    let n = values[TABLE_N] as usize;
    if n == 0 {
        return Ok(None);
    }
    if values[CHAMBER_1 + chamber::COUNT] == 0.0 {
        return Err(format!("table_n = {n}: the beta_1(x) table is chamber type 1's, which is off (n_1 = 0)"));
    }
    BetaTable::from_values(values, values[TABLE_N], TABLE_X_1, TABLE_BETA_1, 1.0, |i| format!("table_x_{i}"), |i| format!("table_beta_{i}"))
        .map(Some)
}

/// (4.7), (4.23): the factors that reduce a chamber's values given on its own piston
/// (area F_i) to the plunger (area F0): forces by F0/F_i, lengths by F_i/F0, stiffnesses
/// by (F0/F_i)²; all 1 where the values are given reduced (area 0).
struct Reduction {
    force: f64,
    length: f64,
    stiffness: f64,
}

impl Reduction {
    fn of(values: &[f64], at: usize) -> Result<Reduction, String> {
        let (area, f0) = (values[at + chamber::AREA], values[PLUNGER_AREA]);
        if area == 0.0 || f0 <= 0.0 {
            // (f0 ≤ 0 is named below, with the member's other sizes.)
            return Ok(Reduction { force: 1.0, length: 1.0, stiffness: 1.0 });
        }
        let ratio = f0 / area;
        if !(1e-3..=1e3).contains(&ratio) {
            let name = if at == CHAMBER_1 { "area_1" } else { "area_2" };
            return Err(format!("{name} = {area} m2: its ratio to plunger_area = {f0} m2 must lie within 1e-3...1e3"));
        }
        Ok(Reduction { force: ratio, length: 1.0 / ratio, stiffness: ratio * ratio })
    }

    /// The factor from a reduced travel to the piston's own (F0/F_i).
    fn piston(values: &[f64], at: usize) -> f64 {
        let area = values[at + chamber::AREA];
        if area > 0.0 {
            values[PLUNGER_AREA] / area
        } else {
            1.0
        }
    }
}

/// The after-plunger chamber (4.34) from `beta_rear`, `beta_rear_in` and `rear_area`.
fn rear(values: &[f64]) -> Result<Option<Rear>, String> {
    if values[BETA_REAR] <= 0.0 {
        return Ok(None);
    }
    let (area, f0) = (values[REAR_AREA], values[PLUNGER_AREA]);
    if area > f0 {
        return Err(format!("rear_area = {area} m2: must not exceed plunger_area = {f0} m2 (the rear face is the plunger less its rod)"));
    }
    let area_ratio = if area > 0.0 { area / f0 } else { 1.0 };
    let beta_in = if values[BETA_REAR_IN] > 0.0 { Some(values[BETA_REAR_IN]) } else { None };
    Ok(Some(Rear { beta_out: values[BETA_REAR], beta_in, area_ratio }))
}

/// The `HydraulicMember` FMU model.
#[derive(Clone, Debug)]
pub struct HydraulicMember {
    m: Member,
    h_max: f64,
    /// Which chamber types are present (for the q_1, q_2 outputs), and each type's factor
    /// from reduced to its own piston's travel.
    present: [bool; 2],
    to_piston: [f64; 2],
}

impl CouplingModel for HydraulicMember {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&META];
        &VARIANTS
    }
    fn new(values: &[f64]) -> Result<Self, String> {
        let p = read(values)?;
        let present = [values[CHAMBER_1] != 0.0, values[CHAMBER_2] != 0.0];
        let to_piston = [Reduction::piston(values, CHAMBER_1), Reduction::piston(values, CHAMBER_2)];
        let mut m = Member::new(p, values[T_START]);
        m.move_to(values[coupling::Q], 0.0);
        Ok(HydraulicMember { m, h_max: values[H_MAX], present, to_piston })
    }
    fn max_substep(&self) -> f64 {
        self.h_max
    }
    fn substep(&mut self, inputs: &[f64], dt: f64) {
        self.m.move_to(inputs[0], dt);
    }
    fn write_outputs(&self, values: &mut [f64]) {
        let m = &self.m;
        let o = coupling::Outputs { force: m.force(), work: m.work(), absorbed: m.dissipated(), power: m.power(), stored: m.stored() };
        coupling::write_interface(values, &o);
        values[T_OIL] = m.oil.temperature;
        values[Q_AMBIENT] = m.oil.heat_lost;
        let mut qs = m.q.iter();
        values[Q_1] = if self.present[0] { *qs.next().unwrap_or(&0.0) } else { 0.0 };
        values[Q_2] = if self.present[1] { *qs.next().unwrap_or(&0.0) } else { 0.0 };
        values[Q_1_PISTON] = self.to_piston[0] * values[Q_1];
        values[Q_2_PISTON] = self.to_piston[1] * values[Q_2];
        values[K_SERIES] = m.k_series();
        values[S_REAR] = m.rear_force();
        values[P_REAR] = m.rear_pressure();
    }
    fn save_state(&self) -> Vec<f64> {
        self.m.save()
    }
    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        self.m.load(state)
    }
}
