//! The `InclinedDamper` FMU: the quadratic damper mounted at an angle, driven by the
//! vertical and lateral motions (4.36)-(4.37).

use super::*;

pub const Q_Z: usize = vr_of(&TABLE, "Delta");
pub const V_Z: usize = vr_of(&TABLE, "Delta_dot");
pub const Q_Y: usize = vr_of(&TABLE, "delta");
pub const V_Y: usize = vr_of(&TABLE, "delta_dot");
pub const S: usize = vr_of(&TABLE, "S");
pub const S_Z: usize = vr_of(&TABLE, "S_z");
pub const S_Y: usize = vr_of(&TABLE, "S_y");
pub const W: usize = vr_of(&TABLE, "W");
pub const E_ABS: usize = vr_of(&TABLE, "E_abs");
pub const P_DISS: usize = vr_of(&TABLE, "P_diss");
pub const E_STORED: usize = vr_of(&TABLE, "E_stored");
pub const T_OIL: usize = vr_of(&TABLE, "T_oil");
pub const Q_AMBIENT: usize = vr_of(&TABLE, "Q_ambient");
pub const LENGTH: usize = vr_of(&TABLE, "L");
pub const H0: usize = vr_of(&TABLE, "h0");
pub const D0: usize = vr_of(&TABLE, "d0");
pub const OIL_AT: usize = vr_of(&TABLE, "beta_c");
pub const N_VARS: usize = 43;

use crate::coupling::input;

const fn variables() -> [Variable; N_VARS] {
    let mut v = [coupling::INTERFACE[0]; N_VARS];
    let mut at = 0;
    put(
        &mut v,
        &mut at,
        input(
            "Delta",
            "m",
            "mm",
            Some("Delta_dot"),
            "Relative displacement Delta of the fixing points along Z (vertical) from the initial position (4.36)",
        ),
    );
    put(&mut v, &mut at, input("Delta_dot", "m/s", "", None, "Its rate; within a step Delta moves as Delta + Delta_dot*tau"));
    put(&mut v, &mut at, input("delta", "m", "mm", Some("delta_dot"), "Relative displacement delta along Y (lateral) (4.36)"));
    put(&mut v, &mut at, input("delta_dot", "m/s", "", None, "Its rate"));
    put(
        &mut v,
        &mut at,
        Variable::output("S", "N", "kN", None, true, "Axial damper force, positive in tension (extension); -S_g of (4.36)"),
    );
    put(
        &mut v,
        &mut at,
        Variable::output(
            "S_z",
            "N",
            "kN",
            None,
            true,
            "Its projection on Z (4.37): power into the damper is S_z*Delta_dot + S_y*delta_dot",
        ),
    );
    put(&mut v, &mut at, Variable::output("S_y", "N", "kN", None, true, "Its projection on Y (4.37)"));
    put(&mut v, &mut at, Variable::output("W", "J", "kJ", None, true, "Work done on the damper"));
    put(&mut v, &mut at, Variable::output("E_abs", "J", "kJ", Some(0.0), true, "Energy dissipated"));
    put(&mut v, &mut at, Variable::output("P_diss", "W", "kW", Some(0.0), true, "Dissipated power"));
    put(&mut v, &mut at, Variable::output("E_stored", "J", "kJ", Some(0.0), true, "Elastic energy in element k"));
    put(&mut v, &mut at, Variable::output("T_oil", "K", "degC", Some(0.0), true, "Oil temperature (4.39)-(4.41)"));
    put(&mut v, &mut at, Variable::output("Q_ambient", "J", "kJ", None, true, "Heat given off to ambient"));
    put(&mut v, &mut at, Variable::output("L", "m", "mm", Some(0.0), true, "Distance between the fixing points"));
    put(&mut v, &mut at, Variable::parameter("h0", 0.4, 0.0, 10.0, "m", "mm", "Initial distance of the fixing points along Z (4.36)"));
    put(&mut v, &mut at, Variable::parameter("d0", 0.3, 0.0, 10.0, "m", "mm", "Initial distance of the fixing points along Y (4.36)"));
    oil_block(&mut v, at);
    at += OIL_N;
    assert!(at == N_VARS, "the table holds N_VARS variables");
    v
}

/// The table, as a constant so that the value references above resolve in it.
const TABLE: [Variable; N_VARS] = variables();
static VARS: [Variable; N_VARS] = TABLE;

pub static META: ModelMeta = ModelMeta {
    model_identifier: "InclinedDamper",
    model_name: "railfmu.InclinedDamper",
    description: "Inclined hydraulic damper acting in two directions (monograph 4.36)-(4.37), with element k and oil temperature",
    variables: &VARS,
    units: crate::models::units::RAILWAY,
    default_stop_time: 1.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::Damper,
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
            ("(4.5), (4.25)-(4.26), relief, stops", "Element k's beta_k, the liquid column (liquid_length, column_area, mean_pressure, adiabatic), the relief valve S_relief_c/e and the plunger's stops stroke_c/e on the axial motion, as in HydraulicDamper."),
        ],
        defaults: "<ul><li><b>h0</b> = 0.4 m, <b>d0</b> = 0.3 m: a damper inclined at 37 degrees from the vertical (chosen).</li>\
<li>Damper and oil as HydraulicDamper.</li></ul>",
        example: "Vertical motion alone (delta = 0) drives the damper by the cosine of its inclination and produces a lateral force S_y.",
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
    tolerance: f64,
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
        let (p, run) = read_oil(values, OIL_AT, None)?;
        let (t_start, h_max, tolerance) = (run.t_start, run.h_max, run.tolerance);
        let (h0, d0) = (values[H0], values[D0]);
        if h0.hypot(d0) <= 0.0 {
            return Err(format!("h0 = {h0} m, d0 = {d0} m: the fixing points must not coincide"));
        }
        let mut m = InclinedDamper { d: Damper::new(p, 0.0, t_start), h0, d0, h_max, tolerance, arm: (h0, d0) };
        let l0 = m.length(0.0, 0.0);
        let q0 = m.length(values[Q_Z], values[Q_Y]) - l0;
        m.d = Damper::starting_at(m.d.p, q0, t_start)?;
        m.arm = (h0 + values[Q_Z], d0 + values[Q_Y]);
        Ok(m)
    }
    fn max_substep(&self) -> f64 {
        self.h_max
    }
    fn substep(&mut self, inputs: &[f64], dt: f64) {
        let (dz, dy) = (inputs[0], inputs[2]);
        let l0 = self.h0.hypot(self.d0);
        let q = self.length(dz, dy) - l0;
        // The axial coordinate along the straight path of the fixing points over the call
        // (L is not linear in time where Delta and delta are).
        let (a0, a1) = (self.arm, (self.h0 + dz, self.d0 + dy));
        self.arm = a1;
        let q_at = |f: f64| if f == 1.0 { q } else { (a0.0 + (a1.0 - a0.0) * f).hypot(a0.1 + (a1.1 - a0.1) * f) - l0 };
        self.d.advance(q_at, dt, self.tolerance);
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
