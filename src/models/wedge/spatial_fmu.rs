//! The `WedgeSpringSet3D` FMU: the spatial spring set of [`super::spatial`] between
//! bolster and side frame, driven by the vertical and lateral motions.

use super::spatial::{Friction, Motion, Spatial, SpatialParams};
use super::{damping_from_decrement, GRAVITY};
use crate::coupling::input;
use crate::fmi::meta::{vr_of, Enumeration, ModelDocs, ModelMeta, Variable};
use crate::fmi::CouplingModel;

pub const MOTION_TYPE: Enumeration = Enumeration {
    name: "railfmu.WedgeMotion",
    items: &[
        ("lifted", "The bolster off the set: no reaction"),
        ("sliding", "The wedge sliding on its slat (vertically, laterally or both)"),
        ("stuck", "The wedge held by friction: only the structure in series deforms"),
    ],
};

const VARIABLES: [Variable; 28] = [
    input("Delta", "m", "mm", Some("Delta_dot"), "Vertical deformation Delta of the suspension, positive in compression, static part included (3.4)"),
    input("Delta_dot", "m/s", "", None, "Its rate; within a step Delta moves as Delta + Delta_dot*tau"),
    input("delta", "m", "mm", Some("delta_dot"), "Lateral deformation delta of the suspension (3.5)"),
    input("delta_dot", "m/s", "", None, "Its rate"),
    Variable::output(
        "S",
        "N",
        "kN",
        None,
        true,
        "-Z: the vertical reaction in the coupling interface's sign (compression negative), so that a one-directional host driving Delta = -q reads it",
    ),
    Variable::output("W", "J", "kJ", None, true, "Work done on the suspension, both directions"),
    Variable::output("E_abs", "J", "kJ", Some(0.0), true, "Energy absorbed: wedge friction, the structure's viscous work, what a lift-off gives up"),
    Variable::output("P_diss", "W", "kW", Some(0.0), true, "Dissipated power over the last sub-step").depending_on(&[]),
    Variable::output("E_stored", "J", "kJ", Some(0.0), true, "Elastic energy in the springs and the structure (W = E_abs + E_stored)"),
    Variable::output("Z", "N", "kN", Some(0.0), true, "Vertical reaction Z (3.12), resisting compression; power Z*Delta_dot + Y*delta_dot"),
    Variable::output("Y", "N", "kN", None, true, "Lateral reaction Y (3.11), resisting delta"),
    Variable::output("Z_D", "N", "kN", None, true, "Dynamic component Z_D = Z - Z_ST (3.13)"),
    Variable::output("E_friction", "J", "kJ", Some(0.0), true, "Heat of the wedge's friction since the start"),
    Variable::output("Delta_set", "m", "mm", Some(0.0), true, "Compression of the spring set itself (0 ... Delta_M)"),
    Variable::output("delta_set", "m", "mm", None, true, "Bending of the spring set itself (|.| <= delta_M)"),
    Variable::enumeration_output("motion", &MOTION_TYPE, "0 lifted off, 1 sliding, 2 stuck"),
    Variable::parameter("c", 4.0e6, 1.0, 1e10, "N/m", "MN/m", "Stiffness c of the spring set in compression (3.4), (3.10)"),
    Variable::parameter("c_1", 2.0e6, 0.0, 1e10, "N/m", "MN/m", "Stiffness c_1 of the spring set in bending (3.9)"),
    Variable::parameter("mu", 0.1, 0.0, 0.9, "", "", "Reduced friction coefficient mu: friction force F = mu*c*Delta_set (3.4); below 1, so that c(1 - mu) > 0"),
    Variable::parameter("F_0", 0.0, 0.0, 1e7, "N", "kN", "Constant friction force added to F (disc dampers: mu = 0, F_0 > 0)"),
    Variable::integer_parameter(
        "coupled",
        1,
        0,
        2,
        "1: the wedge's friction acts against the sliding velocity in both directions at once (3.5)-(3.6); 0: vertical friction only, laterally elastic (axle-box dampers KVZ-TsNII, KVZ-5); 2: two independent mechanisms of limit F each (for comparison)",
    ),
    Variable::parameter("c_0", 6.0e7, 1.0, 1e12, "N/m", "MN/m", "Stiffness c_0 of the structure and track in series, vertical (3.8)"),
    Variable::parameter("c_10", 3.0e7, 1.0, 1e12, "N/m", "MN/m", "Stiffness c_10 of the structure and track in series, lateral (3.7)"),
    Variable::parameter("d", 0.35, 0.0, 6.0, "", "", "Damping decrement d of the structure's free oscillations, which sets beta_z and beta_y (3.2: 0.35 [115])"),
    Variable::parameter("Z_ST", 2.06e5, 0.0, 1e8, "N", "kN", "Static component Z_ST of the vertical reaction (3.13); its mass Z_ST/g sets beta_z, beta_y"),
    Variable::parameter("Delta_M", 0.08, 1e-4, 1.0, "m", "mm", "Structural limit Delta_M of the set's compression (3.12)"),
    Variable::parameter("delta_M", 0.03, 1e-5, 1.0, "m", "mm", "Structural limit delta_M of the set's bending (3.11)"),
    Variable::parameter(
        "h_max",
        5e-4,
        1e-7,
        1e-2,
        "s",
        "ms",
        "Largest internal sub-step while the wedge slides (backward Euler with its return mapping; stretches where the set holds, stuck or pressed against its stops, are stepped exactly from event to event); 0.5 ms keeps peaks and the absorbed energy within 5e-4 of the converged solution on +-8 mm and +-40 mm paths (within 1.6e-3 on a +-150 mm drive through the limits); 0.25 ms within 2e-4 (7e-4) at twice the cost of a slide, 1 ms within 7e-4 (3.6e-3) at half of it",
    ),
];

const S: usize = vr_of(&VARIABLES, "S");
const W: usize = vr_of(&VARIABLES, "W");
const E_ABS: usize = vr_of(&VARIABLES, "E_abs");
const P_DISS: usize = vr_of(&VARIABLES, "P_diss");
const E_STORED: usize = vr_of(&VARIABLES, "E_stored");
const Z: usize = vr_of(&VARIABLES, "Z");
const Y: usize = vr_of(&VARIABLES, "Y");
const Z_D: usize = vr_of(&VARIABLES, "Z_D");
const E_FRICTION: usize = vr_of(&VARIABLES, "E_friction");
const DELTA_SET: usize = vr_of(&VARIABLES, "Delta_set");
const LATERAL_SET: usize = vr_of(&VARIABLES, "delta_set");
const MOTION: usize = vr_of(&VARIABLES, "motion");
const DELTA: usize = vr_of(&VARIABLES, "Delta");
const LATERAL: usize = vr_of(&VARIABLES, "delta");
const C: usize = vr_of(&VARIABLES, "c");
const C_1: usize = vr_of(&VARIABLES, "c_1");
const MU: usize = vr_of(&VARIABLES, "mu");
const F_0: usize = vr_of(&VARIABLES, "F_0");
const COUPLED: usize = vr_of(&VARIABLES, "coupled");
const C_0: usize = vr_of(&VARIABLES, "c_0");
const C_10: usize = vr_of(&VARIABLES, "c_10");
const D: usize = vr_of(&VARIABLES, "d");
const Z_ST: usize = vr_of(&VARIABLES, "Z_ST");
const DELTA_M: usize = vr_of(&VARIABLES, "Delta_M");
const LATERAL_M: usize = vr_of(&VARIABLES, "delta_M");
const H_MAX: usize = vr_of(&VARIABLES, "h_max");

const DOCS: ModelDocs = ModelDocs {
    summary: "The spring set of a three-piece freight bogie (18-100, TsNII-Kh3) with its friction wedges in space: the wedge slides \
vertically and laterally at once, its friction one vector of magnitude mu*c*Delta against the sliding velocity, so that both motions \
stop together when the force vector enters the dead zone. The structure and track in series in both directions, structural limits, \
lift-off. Variants by parameter: the axle-box dampers of KVZ-TsNII / KVZ-5 passenger bogies (coupled = 0) and disc dampers with a \
constant friction force (mu = 0, F_0 > 0). Inputs Delta (compression positive) and delta with their rates; S = -Z gives a \
one-directional host the plane behaviour.",
    source: "Manashkin, Myamlin, Prikhodko (2007), section 3.2 (lines 1075-1134).",
    equations: &[
        ("(3.4)", "Friction force F = mu*c*Delta_set (+ F_0)."),
        ("(3.5)-(3.6)", "Friction along the sliding velocity of the wedge in the (Delta, delta) plane: found by a return mapping onto the friction circle."),
        ("(3.7)-(3.8)", "Structure and track in series: c_10*(1 + beta_y*d/dt), c_0*(1 + beta_z*d/dt); beta from the decrement d of the static mass's free oscillation."),
        ("(3.9)-(3.10)", "Springs: c_1*delta_set, c*Delta_set."),
        ("(3.11)-(3.12)", "Stuck while the friction demand lies inside the circle, sliding on it; limits delta_M, Delta_M; Z = 0 for Delta &lt;= 0."),
        ("(3.13)", "Z_D = Z - Z_ST."),
    ],
    defaults: "<ul><li><b>c</b> = 4 MN/m, <b>mu</b> = 0.1: as WedgeSpringSet's c(1 +- mu) (chosen; the monograph gives no numbers for 18-100).</li>\
<li><b>c_1</b> = 2 MN/m: lateral stiffness of the set about half the vertical one, as for coil springs in shear (chosen).</li>\
<li><b>c_0</b> = 60 MN/m, <b>c_10</b> = 30 MN/m: structure and track in series (chosen).</li>\
<li><b>d</b> = 0.35: the decrement of 3.2 [115]; <b>Z_ST</b> = 206 kN: a quarter of a loaded gondola's sprung weight.</li>\
<li><b>Delta_M</b> = 80 mm, <b>delta_M</b> = 30 mm: structural limits (chosen).</li>\
<li><b>h_max</b> = 0.5 ms: backward Euler sub-steps while the wedge slides; against 1 us sub-steps the peaks of Z and Y and the absorbed energy are within 3e-4 on a combined +-8 mm / +-6 mm path and within 5e-4 on +-40 mm / +-12 mm; within 1.6e-3 on a +-150 mm drive through the structural limits and lift-off (0.25 ms: 7e-4 there, 1 ms: 3.6e-3).</li></ul>",
    example: "Vertical oscillation with a lateral one of another frequency: the coupled wedge dissipates less in each direction than two \
independent mechanisms of the same mu (the circle's limit is shared), and whenever the force vector falls inside the circle both \
motions of the set stop together.",
    computed: None,
};

pub static META: ModelMeta = ModelMeta {
    model_identifier: "WedgeSpringSet3D",
    model_name: "railfmu.WedgeSpringSet3D",
    description: "Bogie spring set with friction wedges in space (monograph 3.2): coupled vertical and lateral wedge friction, structure in series, limits; axle-box and disc-damper variants",
    variables: &VARIABLES,
    units: crate::models::units::RAILWAY,
    default_stop_time: 1.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::Suspension,
    docs: DOCS,
};

/// The model's parameters from a value table, checked.
pub fn params(values: &[f64]) -> Result<SpatialParams, String> {
    let mass = values[Z_ST] / GRAVITY;
    let (c_0, c_10) = (values[C_0], values[C_10]);
    // (3.7)-(3.8) write the dashpot as c·β·d/dt: β is a time constant.
    let beta = |c: f64| damping_from_decrement(values[D], c, mass) / c;
    if values[MU] == 0.0 && values[F_0] == 0.0 {
        return Err("mu = 0 and F_0 = 0: the set has no friction at all; give mu > 0 (wedges) or F_0 > 0 (disc dampers)".into());
    }
    Ok(SpatialParams {
        c: values[C],
        c_1: values[C_1],
        mu: values[MU],
        f_0: values[F_0],
        friction: match values[COUPLED] as i32 {
            0 => Friction::Vertical,
            1 => Friction::Coupled,
            _ => Friction::Independent,
        },
        c_0,
        c_10,
        beta_z: beta(c_0),
        beta_y: beta(c_10),
        delta_m: values[DELTA_M],
        lateral_m: values[LATERAL_M],
    })
}

/// The `WedgeSpringSet3D` FMU model.
#[derive(Clone, Debug)]
pub struct WedgeSpringSet3D {
    s: Spatial,
    h_max: f64,
    z_st: f64,
}

impl CouplingModel for WedgeSpringSet3D {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&META];
        &VARIANTS
    }
    fn new(values: &[f64]) -> Result<Self, String> {
        let p = params(values)?;
        Ok(WedgeSpringSet3D { s: Spatial::new(p, values[DELTA], values[LATERAL]), h_max: values[H_MAX], z_st: values[Z_ST] })
    }
    fn max_substep(&self) -> f64 {
        // The model takes its own sub-steps: none while the wedge is stuck.
        f64::INFINITY
    }
    fn substep(&mut self, inputs: &[f64], dt: f64) {
        self.s.advance(inputs[0], inputs[2], dt, self.h_max);
    }
    fn write_outputs(&self, values: &mut [f64]) {
        let s = &self.s;
        let f = s.force();
        values[S] = -f.x;
        values[Z] = f.x;
        values[Y] = f.y;
        values[Z_D] = f.x - self.z_st;
        values[W] = s.work();
        values[E_ABS] = s.dissipated();
        values[P_DISS] = s.power();
        values[E_STORED] = s.stored();
        values[E_FRICTION] = s.friction_heat();
        values[DELTA_SET] = s.set_deflection().x;
        values[LATERAL_SET] = s.set_deflection().y;
        values[MOTION] = s.motion() as u8 as f64;
    }
    fn save_state(&self) -> Vec<f64> {
        self.s.save()
    }
    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        self.s.load(state)
    }
}

const _: () = assert!(Motion::Stuck as usize == 2 && MOTION_TYPE.items.len() == 3);
