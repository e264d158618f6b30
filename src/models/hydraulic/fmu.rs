//! `HydraulicDamper` and `InclinedDamper` FMUs: metadata tables and the glue to
//! [`Damper`].

use super::damper::{Damper, DamperParams, Ports};
use super::oil::{Oil, AMG10};
use super::orifice::Port;
use crate::coupling;
use crate::fmi::meta::{ModelDocs, ModelMeta, Variable};
use crate::fmi::CouplingModel;
use crate::thermal::ThermalParams;

/// Parameters every hydraulic damper FMU shares, from value reference `at`: β, the
/// oil and its node, the run.
const fn oil_block<const N: usize>(v: &mut [Variable; N], at: usize) {
    v[at] = Variable::parameter(
        "beta_c",
        1.0e5,
        0.0,
        1e10,
        "N.s2/m2",
        "kN.s2/m2",
        "Resistance coefficient beta in compression at T_ref: S = beta*v*|v| (4.35)",
    );
    v[at + 1] =
        Variable::parameter("beta_e", 1.0e5, 0.0, 1e10, "N.s2/m2", "kN.s2/m2", "Resistance coefficient beta in extension at T_ref (4.35)");
    v[at + 2] = Variable::parameter("T_ref", 293.15, 150.0, 500.0, "K", "degC", "Oil temperature at which beta_c and beta_e are given");
    v[at + 3] = Variable::integer_parameter(
        "beta_follows_T",
        1,
        0,
        1,
        "1: beta follows the oil temperature through rho(T) (and nu(T) with ports); 0: beta held at its T_ref value",
    );
    v[at + 4] = Variable::parameter(
        "k_k",
        5.0e6,
        1.0,
        1e12,
        "N/m",
        "MN/m",
        "Stiffness k_k of the structure element k in series (4.4)-(4.6): fixings, rubber bushes",
    );
    v[at + 5] = Variable::parameter(
        "nu_1_T",
        AMG10.nu_1.0,
        150.0,
        500.0,
        "K",
        "degC",
        "Oil: temperature of the first viscosity point (AMG-10: 50 degC, GOST 6794-75)",
    );
    v[at + 6] =
        Variable::parameter("nu_1", AMG10.nu_1.1, 1e-9, 1.0, "m2/s", "mm2/s", "Oil: kinematic viscosity at nu_1_T (AMG-10: 10 mm2/s)");
    v[at + 7] = Variable::parameter(
        "nu_2_T",
        AMG10.nu_2.0,
        150.0,
        500.0,
        "K",
        "degC",
        "Oil: temperature of the second viscosity point (AMG-10: -50 degC)",
    );
    v[at + 8] =
        Variable::parameter("nu_2", AMG10.nu_2.1, 1e-9, 1.0, "m2/s", "mm2/s", "Oil: kinematic viscosity at nu_2_T (AMG-10: 1250 mm2/s)");
    v[at + 9] = Variable::parameter(
        "rho_ref",
        AMG10.rho_ref,
        100.0,
        3000.0,
        "kg/m3",
        "",
        "Oil: density at rho_T_ref (AMG-10: 850 kg/m3 at 20 degC)",
    );
    v[at + 10] = Variable::parameter("rho_T_ref", AMG10.t_ref, 150.0, 500.0, "K", "degC", "Oil: temperature of rho_ref");
    v[at + 11] = Variable::parameter(
        "expansion",
        AMG10.expansion,
        0.0,
        0.01,
        "1/K",
        "",
        "Oil: volumetric thermal expansion coefficient (8.5e-4 1/K chosen for a mineral oil)",
    );
    v[at + 12] = Variable::parameter(
        "C_oil",
        3.2e3,
        1.0,
        1e8,
        "J/K",
        "kJ/K",
        "Heat capacity of oil and housing (about 0.5 kg of oil and 5 kg of steel)",
    );
    v[at + 13] = Variable::parameter("alpha", 2.0, 0.0, 1e6, "W/K", "", "Heat-transfer coefficient alpha to ambient (4.39)");
    v[at + 14] = Variable::parameter("T_ambient", 293.15, 150.0, 500.0, "K", "degC", "Ambient temperature t_ext (4.41)");
    v[at + 15] = Variable::parameter("T_start", 293.15, 150.0, 1000.0, "K", "degC", "Oil temperature at the start");
    v[at + 16] = Variable::parameter("h_max", 1e-4, 1e-7, 1e-2, "s", "ms", "Largest internal sub-step");
}
const OIL_N: usize = 17;

fn read_oil(values: &[f64], at: usize, ports: Option<Ports>) -> Result<(DamperParams, f64, f64), String> {
    for (name, off) in [("beta_c", 0), ("beta_e", 1), ("k_k", 4), ("C_oil", 12), ("nu_1", 6), ("nu_2", 8)] {
        if values[at + off] <= 0.0 && !(ports.is_some() && off <= 1) {
            return Err(format!("{name} = {}: must be > 0", values[at + off]));
        }
    }
    if values[at + 5] == values[at + 7] {
        return Err(format!("nu_1_T = nu_2_T = {} K: the two viscosity points must differ", values[at + 5]));
    }
    let oil = Oil {
        nu_1: (values[at + 5], values[at + 6]),
        nu_2: (values[at + 7], values[at + 8]),
        rho_ref: values[at + 9],
        t_ref: values[at + 10],
        expansion: values[at + 11],
    };
    let p = DamperParams {
        beta_c: values[at],
        beta_e: values[at + 1],
        t_ref: values[at + 2],
        follows_temperature: values[at + 3] != 0.0,
        ports,
        k_k: values[at + 4],
        oil,
        thermal: ThermalParams { capacity: values[at + 12], conductance: values[at + 13], ambient: values[at + 14] },
    };
    Ok((p, values[at + 15], values[at + 16]))
}

// ---- HydraulicDamper: one direction, the common coupling interface ----

pub const T_OIL: usize = 7;
pub const Q_AMBIENT: usize = 8;
pub const Q_D: usize = 9;
pub const Q_K: usize = 10;
pub const BETA: usize = 11;
pub const PLUNGER_AREA: usize = 12;
pub const PORT_C: usize = 13;
pub const PORT_E: usize = 14;
pub const PORT_KIND: usize = 15;
pub const PORT_L_OVER_D: usize = 16;
pub const PORT_D_H: usize = 17;
pub const LAMBDA: usize = 18;
pub const OIL_AT: usize = LAMBDA + 1;
pub const BETA_C: usize = OIL_AT;
pub const BETA_E: usize = OIL_AT + 1;
pub const BETA_FOLLOWS_T: usize = OIL_AT + 3;
pub const K_K: usize = OIL_AT + 4;
pub const EXPANSION: usize = OIL_AT + 11;
pub const C_OIL: usize = OIL_AT + 12;
pub const ALPHA: usize = OIL_AT + 13;
pub const T_AMBIENT: usize = OIL_AT + 14;
pub const T_START: usize = OIL_AT + 15;
pub const H_MAX: usize = OIL_AT + 16;
pub const N_VARS: usize = OIL_AT + OIL_N;

const fn damper_variables() -> [Variable; N_VARS] {
    let mut v = coupling::table::<N_VARS>(&[coupling::INTERFACE[0]; N_VARS - 7]);
    v[T_OIL] = Variable::output("T_oil", "K", "degC", Some(0.0), true, "Oil temperature t_lq = t_ext + dt (4.39)-(4.41)");
    v[Q_AMBIENT] = Variable::output("Q_ambient", "J", "kJ", None, true, "Heat given off to ambient since the start");
    v[Q_D] = Variable::output("q_d", "m", "mm", None, true, "Plunger stroke of the damper, signed like q");
    v[Q_K] = Variable::output("q_k", "m", "mm", None, true, "Deformation of the structure element k in series (4.6)");
    v[BETA] = Variable::output(
        "beta",
        "N.s2/m2",
        "kN.s2/m2",
        Some(0.0),
        true,
        "Current resistance coefficient beta in the direction of the force",
    );
    v[PLUNGER_AREA] = Variable::parameter(
        "plunger_area",
        0.0,
        0.0,
        1.0,
        "m2",
        "cm2",
        "Plunger area F0 for beta from the ports by (4.28); 0: beta_c and beta_e are given",
    );
    v[PORT_C] = Variable::parameter("port_area_c", 5e-6, 0.0, 1.0, "m2", "mm2", "Throttling port area in compression (4.28)");
    v[PORT_E] = Variable::parameter("port_area_e", 5e-6, 0.0, 1.0, "m2", "mm2", "Throttling port area in extension (4.28)");
    v[PORT_KIND] =
        Variable::integer_parameter("port_kind", 0, 0, 1, "0: thin-wall diaphragm, xi by (4.31)-(4.33); 1: nozzle, xi by (4.30)");
    v[PORT_L_OVER_D] = Variable::parameter("port_l_over_d", 2.0, 0.0, 1000.0, "", "", "Nozzle length over hydraulic diameter (4.30)");
    v[PORT_D_H] = Variable::parameter("port_d_h", 2.5e-3, 0.0, 1.0, "m", "mm", "Hydraulic diameter of the port (Reynolds number)");
    v[LAMBDA] = Variable::parameter("lambda", 0.03, 0.0, 1.0, "", "", "Wall friction coefficient lambda of a nozzle (4.30)");
    oil_block(&mut v, OIL_AT);
    v
}

static DAMPER_VARS: [Variable; N_VARS] = damper_variables();

pub static DAMPER_META: ModelMeta = ModelMeta {
    model_identifier: "HydraulicDamper",
    model_name: "railfmu.HydraulicDamper",
    description: "Quadratic hydraulic damper (monograph 4.35) in series with the structure element k, with oil temperature (4.38)-(4.41)",
    variables: &DAMPER_VARS,
    units: crate::units::RAILWAY,
    default_stop_time: 10.0,
    default_step_size: 1e-3,
    docs: ModelDocs {
        summary: "Hydraulic oscillation damper with the quadratic law S = beta*v*|v| (separate beta in compression and extension), in series \
with the structure element k so the force cannot jump, and the oil temperature of a lumped oil-and-housing node that is heated by the \
dissipated power and cools to ambient; beta follows the oil through its density, or comes from the port geometry by (4.28)-(4.33).",
        source: "Manashkin, Myamlin, Prikhodko (2007), chapter 4 (lines 1135-1412); AMG-10 properties from GOST 6794-75.",
        equations: &[
            ("(4.4)-(4.6)", "Element k in series: S = k_k*q_k, q_k = q - q_d."),
            ("(4.28)", "beta = 0.5*F0^3*rho*xi/f^2 from the port when plunger_area > 0."),
            ("(4.30)-(4.33)", "xi of nozzles and thin-wall ports against the Reynolds number of the port flow; (4.33) read with the exponent -2."),
            ("(4.35)", "S = beta*q_d'*|q_d'|, backward Euler per sub-step in closed form."),
            ("(4.38)-(4.41)", "Dissipated power heats the oil node (capacity C_oil), which loses alpha*(T - T_ambient)."),
        ],
        defaults: "<ul><li><b>beta_c = beta_e</b> = 100 kN s2/m2: 9 kN at 0.3 m/s, the order of a bogie vertical damper (chosen).</li>\
<li><b>k_k</b> = 5 MN/m: fixings with rubber bushes (chosen).</li><li><b>C_oil</b> = 3.2 kJ/K, <b>alpha</b> = 2 W/K (chosen): the oil \
reaches about 80 degC under the 0.15 m/s bench drive.</li><li>Oil: AMG-10 by GOST 6794-75.</li></ul>",
        example: "Drive q = a*sin(w*t) with v = a*w*cos(w*t); after the transient of element k the force follows beta*v*|v|, and the oil warms by \
4*beta*w^3*a^3/(3*pi*alpha) (4.40) at steady state.",
        computed: None,
    },
};

fn damper_params(values: &[f64]) -> Result<(DamperParams, f64, f64), String> {
    let ports = if values[PLUNGER_AREA] > 0.0 {
        for (name, vr) in [("port_area_c", PORT_C), ("port_area_e", PORT_E), ("port_d_h", PORT_D_H)] {
            if values[vr] <= 0.0 {
                return Err(format!("{name} = {}: must be > 0 when plunger_area > 0", values[vr]));
            }
        }
        Some(Ports {
            plunger_area: values[PLUNGER_AREA],
            area_c: values[PORT_C],
            area_e: values[PORT_E],
            kind: if values[PORT_KIND] == 0.0 { Port::Diaphragm } else { Port::Nozzle },
            l_over_d: values[PORT_L_OVER_D],
            d_h: values[PORT_D_H],
            lambda: values[LAMBDA],
        })
    } else {
        None
    };
    read_oil(values, OIL_AT, ports)
}

/// The `HydraulicDamper` FMU model.
#[derive(Clone, Debug)]
pub struct HydraulicDamper {
    d: Damper,
    h_max: f64,
}

impl CouplingModel for HydraulicDamper {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&DAMPER_META];
        &VARIANTS
    }
    fn new(values: &[f64]) -> Result<Self, String> {
        let (p, t_start, h_max) = damper_params(values)?;
        Ok(HydraulicDamper { d: Damper::new(p, values[coupling::Q], t_start), h_max })
    }
    fn max_substep(&self) -> f64 {
        self.h_max
    }
    fn substep(&mut self, inputs: &[f64], dt: f64) {
        self.d.move_to(inputs[0], dt);
    }
    fn write_outputs(&self, values: &mut [f64]) {
        let d = &self.d;
        coupling::write_interface(values, d.force(), d.work(), d.dissipated(), d.power(), d.stored());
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

pub mod inclined {
    use super::*;

    pub const Q_Z: usize = 0;
    pub const V_Z: usize = 1;
    pub const Q_Y: usize = 2;
    pub const V_Y: usize = 3;
    pub const S: usize = 4;
    pub const S_Z: usize = 5;
    pub const S_Y: usize = 6;
    pub const W: usize = 7;
    pub const E_ABS: usize = 8;
    pub const P_DISS: usize = 9;
    pub const E_STORED: usize = 10;
    pub const T_OIL: usize = 11;
    pub const Q_AMBIENT: usize = 12;
    pub const LENGTH: usize = 13;
    pub const H0: usize = 14;
    pub const D0: usize = 15;
    pub const OIL_AT: usize = 16;
    pub const N_VARS: usize = OIL_AT + OIL_N;

    use crate::coupling::input;

    const fn variables() -> [Variable; N_VARS] {
        let mut v = [coupling::INTERFACE[0]; N_VARS];
        v[Q_Z] = input(
            "Delta",
            "m",
            "mm",
            Some("Delta_dot"),
            "Relative displacement Delta of the fixing points along Z (vertical) from the initial position (4.36)",
        );
        v[V_Z] = input("Delta_dot", "m/s", "", None, "Its rate; within a step Delta moves as Delta + Delta_dot*tau");
        v[Q_Y] = input("delta", "m", "mm", Some("delta_dot"), "Relative displacement delta along Y (lateral) (4.36)");
        v[V_Y] = input("delta_dot", "m/s", "", None, "Its rate");
        v[S] = Variable::output("S", "N", "kN", None, true, "Axial damper force, positive in tension (extension); -S_g of (4.36)");
        v[S_Z] = Variable::output(
            "S_z",
            "N",
            "kN",
            None,
            true,
            "Its projection on Z (4.37): power into the damper is S_z*Delta_dot + S_y*delta_dot",
        );
        v[S_Y] = Variable::output("S_y", "N", "kN", None, true, "Its projection on Y (4.37)");
        v[W] = Variable::output("W", "J", "kJ", None, true, "Work done on the damper");
        v[E_ABS] = Variable::output("E_abs", "J", "kJ", Some(0.0), true, "Energy dissipated");
        v[P_DISS] = Variable::output("P_diss", "W", "kW", Some(0.0), true, "Dissipated power");
        v[E_STORED] = Variable::output("E_stored", "J", "kJ", Some(0.0), true, "Elastic energy in element k");
        v[T_OIL] = Variable::output("T_oil", "K", "degC", Some(0.0), true, "Oil temperature (4.39)-(4.41)");
        v[Q_AMBIENT] = Variable::output("Q_ambient", "J", "kJ", None, true, "Heat given off to ambient");
        v[LENGTH] = Variable::output("L", "m", "mm", Some(0.0), true, "Distance between the fixing points");
        v[H0] = Variable::parameter("h0", 0.4, 0.0, 10.0, "m", "mm", "Initial distance of the fixing points along Z (4.36)");
        v[D0] = Variable::parameter("d0", 0.3, 0.0, 10.0, "m", "mm", "Initial distance of the fixing points along Y (4.36)");
        oil_block(&mut v, OIL_AT);
        v
    }

    static VARS: [Variable; N_VARS] = variables();

    pub static META: ModelMeta = ModelMeta {
        model_identifier: "InclinedDamper",
        model_name: "railfmu.InclinedDamper",
        description: "Inclined hydraulic damper acting in two directions (monograph 4.36)-(4.37), with element k and oil temperature",
        variables: &VARS,
        units: crate::units::RAILWAY,
        default_stop_time: 1.0,
        default_step_size: 1e-3,
        docs: ModelDocs {
            summary:
                "Hydraulic damper mounted at an angle between bogie and car body: the vertical and lateral relative motions (Delta, delta) \
change its length L = sqrt((h0+Delta)^2 + (d0+delta)^2); the quadratic damper with element k acts along its axis and its force is \
projected back on Z and Y, coupling the two oscillations.",
            source: "Manashkin, Myamlin, Prikhodko (2007), chapter 4 (lines 1370-1390).",
            equations: &[
                ("(4.36)", "Axial rate L' = ((h0+Delta)*Delta' + (d0+delta)*delta')/L; axial force beta*L'*|L'| through element k."),
                ("(4.37)", "S_z = S*(h0+Delta)/L, S_y = S*(d0+delta)/L."),
                ("(4.38)-(4.41)", "Oil temperature as in HydraulicDamper."),
            ],
            defaults: "<ul><li><b>h0</b> = 0.4 m, <b>d0</b> = 0.3 m: a damper inclined at 37 degrees from the vertical (chosen).</li>\
<li>Damper and oil as HydraulicDamper.</li></ul>",
            example:
                "Vertical motion alone (delta = 0) drives the damper by the cosine of its inclination and produces a lateral force S_y.",
            computed: None,
        },
    };

    /// The `InclinedDamper` FMU model: the damper on its axial coordinate L − L0.
    #[derive(Clone, Debug)]
    pub struct InclinedDamper {
        d: Damper,
        h0: f64,
        d0: f64,
        h_max: f64,
        /// Last (h0 + Delta, d0 + delta).
        arm: (f64, f64),
    }

    impl InclinedDamper {
        fn length(&self, dz: f64, dy: f64) -> f64 {
            (self.h0 + dz).hypot(self.d0 + dy)
        }
    }

    impl CouplingModel for InclinedDamper {
        fn variants() -> &'static [&'static ModelMeta] {
            static VARIANTS: [&ModelMeta; 1] = [&META];
            &VARIANTS
        }
        fn new(values: &[f64]) -> Result<Self, String> {
            let (p, t_start, h_max) = read_oil(values, OIL_AT, None)?;
            let (h0, d0) = (values[H0], values[D0]);
            if h0.hypot(d0) <= 0.0 {
                return Err(format!("h0 = {h0} m, d0 = {d0} m: the fixing points must not coincide"));
            }
            let mut m = InclinedDamper { d: Damper::new(p, 0.0, t_start), h0, d0, h_max, arm: (h0, d0) };
            let l0 = m.length(0.0, 0.0);
            let q0 = m.length(values[Q_Z], values[Q_Y]) - l0;
            m.d = Damper::new(m.d.p, q0, t_start);
            m.arm = (h0 + values[Q_Z], d0 + values[Q_Y]);
            Ok(m)
        }
        fn max_substep(&self) -> f64 {
            self.h_max
        }
        fn substep(&mut self, inputs: &[f64], dt: f64) {
            let (dz, dy) = (inputs[0], inputs[2]);
            let q = self.length(dz, dy) - self.h0.hypot(self.d0);
            self.arm = (self.h0 + dz, self.d0 + dy);
            self.d.move_to(q, dt);
        }
        fn write_outputs(&self, values: &mut [f64]) {
            let d = &self.d;
            let l = self.arm.0.hypot(self.arm.1);
            values[S] = d.force();
            values[S_Z] = d.force() * self.arm.0 / l;
            values[S_Y] = d.force() * self.arm.1 / l;
            values[W] = d.work();
            values[E_ABS] = d.dissipated();
            values[P_DISS] = d.power();
            values[E_STORED] = d.stored();
            values[T_OIL] = d.oil.temperature;
            values[Q_AMBIENT] = d.oil.heat_lost;
            values[LENGTH] = l;
        }
        fn save_state(&self) -> Vec<f64> {
            let mut s = self.d.save();
            s.extend([self.arm.0, self.arm.1]);
            s
        }
        fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
            let (damper, arm) = state.split_at(state.len().saturating_sub(2));
            if arm.len() != 2 {
                return Err("state too short".into());
            }
            self.d.load(damper)?;
            self.arm = (arm[0], arm[1]);
            Ok(())
        }
    }
}

// ---- HydraulicMember: the multi-chamber member (4.3)-(4.27), two chamber types ----

pub mod member {
    use super::*;
    use crate::models::hydraulic::chambers::{Chamber, Member, MemberParams, Return};

    pub const T_OIL: usize = 7;
    pub const Q_AMBIENT: usize = 8;
    pub const Q_1: usize = 9;
    pub const Q_2: usize = 10;
    pub const K_SERIES: usize = 11;
    pub const K_K: usize = 12;
    pub const PLUNGER_AREA: usize = 13;
    pub const LIQUID_LENGTH: usize = 14;
    pub const ADIABATIC: usize = 15;
    pub const MEAN_PRESSURE: usize = 16;
    pub const KAPPA_0: usize = 17;
    /// Chamber blocks: count, beta, stroke, kappa, return kind, S_R0, k_R, l_gas, n_gas.
    pub const CHAMBER_1: usize = 18;
    pub const CHAMBER: usize = 9;
    pub const CHAMBER_2: usize = CHAMBER_1 + CHAMBER;
    pub const C_OIL: usize = CHAMBER_2 + CHAMBER;
    pub const ALPHA: usize = C_OIL + 1;
    pub const T_AMBIENT: usize = C_OIL + 2;
    pub const T_START: usize = C_OIL + 3;
    pub const H_MAX: usize = C_OIL + 4;
    pub const BETA_REAR: usize = H_MAX + 1;
    pub const S_REAR: usize = H_MAX + 2;
    pub const N_VARS: usize = H_MAX + 3;

    const NAMES: [[&str; CHAMBER]; 2] = [
        ["n_1", "beta_1", "stroke_1", "kappa_1", "return_1", "S_R0_1", "k_R_1", "l_gas_1", "n_gas_1"],
        ["n_2", "beta_2", "stroke_2", "kappa_2", "return_2", "S_R0_2", "k_R_2", "l_gas_2", "n_gas_2"],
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
        v[at] = Variable::integer_parameter(n[0], count, 0, 16, "Number a_i of identical chambers of this type (0: none) (4.6)");
        v[at + 1] = Variable::parameter(
            n[1],
            beta,
            1.0,
            1e12,
            "N.s2/m2",
            "kN.s2/m2",
            "Resistance coefficient beta_i of the channel into the chamber (4.27)-(4.28), reduced to the plunger",
        );
        v[at + 2] =
            Variable::parameter(n[2], stroke, 0.0, 1.0, "m", "mm", "Stroke Delta_i of the chamber's piston, reduced (4.23), (4.27)");
        v[at + 3] = Variable::parameter(n[3], 0.02, 0.0, 0.9, "", "", "Seal friction coefficient kappa_i (4.27)");
        v[at + 4] = Variable::integer_parameter(
            n[4],
            kind,
            0,
            1,
            "Return mechanism: 0 linear spring S_R0 + k_R*q; 1 gas S_R0*(l_gas/(l_gas - q))^n_gas (5.6)",
        );
        v[at + 5] = Variable::parameter(n[5], s0, 0.0, 1e8, "N", "kN", "Initial (reduced) return force S_R0");
        v[at + 6] = Variable::parameter(n[6], 1e6, 0.0, 1e12, "N/m", "MN/m", "Spring stiffness k_R (return 0)");
        v[at + 7] =
            Variable::parameter(n[7], 0.2, 0.0, 100.0, "m", "mm", "Reduced gas column length V_0/F_0 (return 1); must exceed the stroke");
        v[at + 8] = Variable::parameter(n[8], 1.3, 1.0, 2.0, "", "", "Polytropic index n (return 1): 1 isothermal, 1.4 adiabatic");
    }

    const fn variables() -> [Variable; N_VARS] {
        let mut v = coupling::table::<N_VARS>(&[coupling::INTERFACE[0]; N_VARS - 7]);
        v[T_OIL] = Variable::output("T_oil", "K", "degC", Some(0.0), true, "Oil temperature of the member (4.39)-(4.41)");
        v[Q_AMBIENT] = Variable::output("Q_ambient", "J", "kJ", None, true, "Heat given off to ambient");
        v[Q_1] = Variable::output("q_1", "m", "mm", Some(0.0), true, "Reduced piston displacement in the chambers of type 1 (4.23)");
        v[Q_2] = Variable::output("q_2", "m", "mm", Some(0.0), true, "Reduced piston displacement in the chambers of type 2");
        v[K_SERIES] =
            Variable::output("k_series", "N/m", "MN/m", Some(0.0), true, "Series stiffness k* of element k and the liquid column (4.26)");
        v[K_K] = Variable::parameter("k_k", 1e9, 1.0, 1e13, "N/m", "MN/m", "Stiffness k_k of the structure element k (4.4)-(4.6)");
        v[PLUNGER_AREA] = Variable::parameter("plunger_area", 0.01, 0.0, 1.0, "m2", "cm2", "Plunger area F0 (4.3)");
        v[LIQUID_LENGTH] = Variable::parameter("liquid_length", 0.05, 0.0, 10.0, "m", "mm", "Liquid column length l of chamber O (4.26)");
        v[ADIABATIC] = Variable::integer_parameter(
            "adiabatic",
            1,
            0,
            1,
            "Liquid modulus: 1 adiabatic (4.17), impacts; 0 isothermal (4.15), slow loading",
        );
        v[MEAN_PRESSURE] =
            Variable::parameter("mean_pressure", 10e6, 0.0, 1e9, "Pa", "MPa", "Expected mean pressure for the liquid modulus (4.25)");
        v[KAPPA_0] = Variable::parameter("kappa_0", 0.02, 0.0, 0.9, "", "", "Plunger seal friction coefficient kappa_0 (4.3)");
        chamber_block(&mut v, CHAMBER_1, &NAMES[0], ChamberDefaults { count: 1, beta: 2e5, stroke: 0.06, kind: 0, s0: 2e4 });
        chamber_block(&mut v, CHAMBER_2, &NAMES[1], ChamberDefaults { count: 0, beta: 5e5, stroke: 0.04, kind: 1, s0: 5e4 });
        v[C_OIL] = Variable::parameter("C_oil", 1e4, 1.0, 1e8, "J/K", "kJ/K", "Heat capacity of oil and housing");
        v[ALPHA] = Variable::parameter("alpha", 5.0, 0.0, 1e6, "W/K", "", "Heat-transfer coefficient to ambient");
        v[T_AMBIENT] = Variable::parameter("T_ambient", 293.15, 150.0, 500.0, "K", "degC", "Ambient temperature");
        v[T_START] = Variable::parameter("T_start", 293.15, 150.0, 1000.0, "K", "degC", "Oil temperature at the start");
        v[H_MAX] = Variable::parameter("h_max", 1e-5, 1e-7, 1e-2, "s", "ms", "Largest internal sub-step");
        v[BETA_REAR] = Variable::parameter(
            "beta_rear",
            0.0,
            0.0,
            1e12,
            "N.s2/m2",
            "kN.s2/m2",
            "Resistance coefficient of the after-plunger chamber's outflow (4.34), reduced; 0: no after-plunger chamber",
        );
        v[S_REAR] = Variable::output("S_rear", "N", "kN", Some(0.0), true, "Force S_N+1 of the compressed after-plunger chamber (4.34)");
        v
    }

    static VARS: [Variable; N_VARS] = variables();

    pub static META: ModelMeta = ModelMeta {
        model_identifier: "HydraulicMember",
        model_name: "railfmu.HydraulicMember",
        description: "General multi-chamber hydraulic member (monograph 4.3-4.27): plunger, channels, chambers with return mechanisms, stops and seal friction",
        variables: &VARS,
        units: crate::units::RAILWAY,
        default_stop_time: 1.0,
        default_step_size: 1e-3,
        docs: ModelDocs {
            summary: "A plunger presses liquid from chamber O through throttling channels into up to two types of chambers (a_i each), each with a \
return mechanism (spring or gas), a stroke and seal friction; the liquid column's compressibility and element k are in series. Works in \
compression (q &lt; 0); it lifts off when the chambers' pistons are ahead of the coupling, and the return mechanisms push them back. With beta_rear &gt; 0 the after-plunger chamber (4.34) fills through a non-return valve as the plunger advances and is compressed when the plunger returns faster than its liquid can leave: the member then also resists extension, about beta_rear*v^2.",
            source: "Manashkin, Myamlin, Prikhodko (2007), chapter 4 (lines 1155-1315); gas return in the form of (5.6).",
            equations: &[
                ("(4.3)", "Plunger seal friction and the after-plunger chamber: S_0 = (S + S_N+1)/(1 + kappa_0*sign(dq/dt))."),
                ("(4.34)", "After-plunger chamber: S_N+1 = E_fl*F0*(q*/x - 1) while its liquid q* exceeds the plunger position x; outflow sqrt(S_N+1/beta_rear)."),
                ("(4.15), (4.17), (4.25)-(4.26)", "Liquid column k_lq = E_lq*F0/l in series with element k, E_lq of AMG-10 at the mean pressure."),
                ("(4.27)", "Chamber rates sqrt(|S_0 - S_i|/beta_i) beyond the friction band, stop conditions at 0 and Delta_i."),
                ("(5.6)", "Gas return S_R0*(l/(l - q))^n."),
            ],
            defaults: "<ul><li>One chamber of 60 mm stroke, beta 200 kN s2/m2, spring return 20 kN + 1 MN/m; a second (gas) chamber type \
is there with n_2 = 0 (off). All chosen to show the model, not a catalogued absorber.</li></ul>",
            example: "A car running at 1 m/s into a stop through the member: the force rises with beta*v^2 while the chamber fills, then the \
return spring brings the piston back after the car has stopped.",
            computed: None,
        },
    };

    fn read(values: &[f64]) -> Result<MemberParams, String> {
        let mut chambers = vec![];
        for (i, at) in [CHAMBER_1, CHAMBER_2].into_iter().enumerate() {
            let n = &NAMES[i];
            if values[at] == 0.0 {
                continue;
            }
            let ret = if values[at + 4] == 0.0 {
                Return::Spring { s0: values[at + 5], k: values[at + 6] }
            } else {
                if values[at + 7] <= values[at + 2] {
                    return Err(format!(
                        "{} = {} m: must exceed {} = {} m (the gas column cannot close)",
                        n[7],
                        values[at + 7],
                        n[2],
                        values[at + 2]
                    ));
                }
                Return::Gas { s0: values[at + 5], l: values[at + 7], n: values[at + 8] }
            };
            chambers.push(Chamber { count: values[at], beta: values[at + 1], stroke: values[at + 2], kappa: values[at + 3], ret });
        }
        if chambers.is_empty() {
            return Err("n_1 = n_2 = 0: the member needs at least one chamber".into());
        }
        for (name, vr) in [("k_k", K_K), ("plunger_area", PLUNGER_AREA), ("liquid_length", LIQUID_LENGTH), ("C_oil", C_OIL)] {
            if values[vr] <= 0.0 {
                return Err(format!("{name} = {}: must be > 0", values[vr]));
            }
        }
        Ok(MemberParams {
            chambers,
            k_k: values[K_K],
            plunger_area: values[PLUNGER_AREA],
            liquid_length: values[LIQUID_LENGTH],
            adiabatic: values[ADIABATIC] != 0.0,
            mean_pressure: values[MEAN_PRESSURE],
            kappa_0: values[KAPPA_0],
            rear_beta: if values[BETA_REAR] > 0.0 { Some(values[BETA_REAR]) } else { None },
            thermal: ThermalParams { capacity: values[C_OIL], conductance: values[ALPHA], ambient: values[T_AMBIENT] },
        })
    }

    /// The `HydraulicMember` FMU model.
    #[derive(Clone, Debug)]
    pub struct HydraulicMember {
        m: Member,
        h_max: f64,
        /// Which chamber types are present (for the q_1, q_2 outputs).
        present: [bool; 2],
    }

    impl CouplingModel for HydraulicMember {
        fn variants() -> &'static [&'static ModelMeta] {
            static VARIANTS: [&ModelMeta; 1] = [&META];
            &VARIANTS
        }
        fn new(values: &[f64]) -> Result<Self, String> {
            let p = read(values)?;
            let present = [values[CHAMBER_1] != 0.0, values[CHAMBER_2] != 0.0];
            let mut m = Member::new(p, values[T_START]);
            m.move_to(values[coupling::Q], 0.0);
            Ok(HydraulicMember { m, h_max: values[H_MAX], present })
        }
        fn max_substep(&self) -> f64 {
            self.h_max
        }
        fn substep(&mut self, inputs: &[f64], dt: f64) {
            self.m.move_to(inputs[0], dt);
        }
        fn write_outputs(&self, values: &mut [f64]) {
            let m = &self.m;
            coupling::write_interface(values, m.force(), m.work(), m.dissipated(), m.power(), m.stored());
            values[T_OIL] = m.oil.temperature;
            values[Q_AMBIENT] = m.oil.heat_lost;
            let mut qs = m.q.iter();
            values[Q_1] = if self.present[0] { *qs.next().unwrap_or(&0.0) } else { 0.0 };
            values[Q_2] = if self.present[1] { *qs.next().unwrap_or(&0.0) } else { 0.0 };
            values[K_SERIES] = m.k_series();
            values[S_REAR] = m.rear_force();
        }
        fn save_state(&self) -> Vec<f64> {
            self.m.save()
        }
        fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
            self.m.load(state)
        }
    }
}
