//! `WedgeSpringSet`: one spring set of a three-piece freight bogie (18-100, TsNII-Kh3)
//! with its friction wedges, in the vertical plane (monograph 3.1, (3.1)-(3.4)).
//!
//! # The model
//! The set is the friction engine of chapter 2 ([`friction_gear::physics`]) with the
//! set's own characteristic, acting in compression only:
//! * (3.1) loading `R = c_load·Δ_s` and unloading `R = c_unload·Δ_s` through the origin
//!   (the springs' c·Δ plus and minus the wedges' friction, proportional to the spring
//!   force), the dead zone between them held with the wedges stuck, and beyond Δ_T the
//!   springs solid;
//! * (3.2) the side frame, bolster and wheelsets (and the track) as the element in series
//!   with stiffness c_kT and viscous coefficient β_kT: while the set does not work, only
//!   it deforms, `R = R(t−h) + c_kT·ΔΔ + β_kT·ΔΔ̇`, which is the increment form of the
//!   Kelvin-Voigt element `R = c_kT·Δ_k + β_kT·Δ̇_k`;
//! * Δ ≤ 0: the bolster lifts off the set, R = 0 (the element relaxes meanwhile);
//! * (3.3) the dynamic component `R_D = R − R_ST`;
//! * (3.4), optional: the bolster's turning moment `M_Tb = c_φ·(1 + β_φ·d/dt)(φ_b − φ_T)`
//!   from its own inputs, a Kelvin-Voigt element of its own.
//!
//! Exact stepping from event to event (stick, slide, closure, lift-off, renewed contact)
//! with the element's viscous term in closed form, as for the draft gears.
//!
//! # Readings chosen
//! * (3.1) writes the branches in the total Δ (`min{c_load·Δ, R_kT}`): the explicit
//!   scheme's shortcut. Here the element is in series on every branch, so the sliding
//!   slope is `c_load·c_kT/(c_load + c_kT)` (0.07 % below c_load for the defaults);
//!   the tests check the series value.
//! * The wedges are rigid while stuck (the stuck line's own stiffness is 1000·c_load):
//!   "under the forces when the sets' spring deformations do not change, only this
//!   spring (c_kT) is deformed".
//! * β_kT "determined experimentally" is set, as 3.2 does for β_y, β_z, by the damping
//!   decrement d of the free oscillation of the static load's mass R_ST/g on c_kT:
//!   `β_kT = 2ζ·√(c_kT·R_ST/g)`, `ζ = d/√(4π² + d²)`; d = 0.35 by default [115].
//! * Signs: the coupling interface's q = −Δ and S = −R (compression negative), so that
//!   every host, bench and train of the project drives the set unchanged.

pub mod spatial;
pub mod spatial_fmu;

use super::friction_gear::curve::Curve;
use super::friction_gear::fmu::{GearCoupling, Layout, H_MAX_VARIABLE};
use super::friction_gear::gear::GearLaw;
use super::friction_gear::physics::{self, Coupling, CouplingParams};
use crate::coupling::{self, input};
use crate::fmi::meta::{vr_of, ModelDocs, ModelMeta, Variable};
use crate::fmi::{CouplingModel, Event};
use crate::thermal::ThermalParams;

pub use super::units::GRAVITY;

const VARIABLES: [Variable; 25] = coupling::table(&[
    input("phi", "rad", "deg", Some("phi_dot"), "Turning angle of the bolster relative to the side frame, phi_b - phi_T (3.4)"),
    input("phi_dot", "rad/s", "", None, "Its rate; within a step phi moves as phi + phi_dot*tau"),
    Variable::output("R", "N", "kN", Some(0.0), true, "Vertical support reaction R of the set (3.1), positive: R = -S"),
    Variable::output("R_D", "N", "kN", None, true, "Its dynamic component R_D = R - R_ST (3.3)"),
    Variable::output("Delta_set", "m", "mm", Some(0.0), true, "Compression of the spring set itself (0 ... Delta_T)"),
    Variable::output(
        "Delta_k",
        "m",
        "mm",
        None,
        true,
        "Deformation of the frame, bolster and wheelsets in series (c_kT), compression positive",
    ),
    Variable::enumeration_output(
        "branch",
        &physics::BRANCH_TYPE,
        "0 lifted off (or unloaded), 1 loading, 2 unloading, 3 wedges stuck (dead zone), 4 springs solid (Delta_set = Delta_T)",
    ),
    Variable::output("E_friction", "J", "kJ", Some(0.0), true, "Heat of the wedges' friction since the start"),
    Variable::output("M_Tb", "N.m", "kN.m", None, true, "Moment restoring the bolster's position (3.4); 0 unless c_phi > 0"),
    Variable::parameter(
        "c_load",
        4.4e6,
        1.0,
        1e10,
        "N/m",
        "MN/m",
        "Stiffness c_load of the set under loading (3.1): springs and wedge friction",
    ),
    Variable::parameter("c_unload", 3.6e6, 0.0, 1e10, "N/m", "MN/m", "Stiffness c_unload of the set under unloading (3.1); <= c_load"),
    Variable::parameter("Delta_T", 0.08, 1e-4, 1.0, "m", "mm", "Set compression Delta_T beyond which the springs no longer compress (3.1)"),
    Variable::parameter(
        "c_kT",
        6.0e7,
        1.0,
        1e12,
        "N/m",
        "MN/m",
        "Stiffness c_kT of the frame, bolster and wheelsets in series with the set (3.2)",
    ),
    Variable::parameter(
        "d_kT",
        0.35,
        0.0,
        6.0,
        "",
        "",
        "Damping decrement d of the free oscillation of R_ST/g on c_kT, which sets beta_kT of (3.2) (3.2: d = 0.35 [115])",
    ),
    Variable::parameter(
        "R_ST",
        2.06e5,
        0.0,
        1e8,
        "N",
        "kN",
        "Static component R_ST of the reaction (3.3): the set's share of the car's weight",
    ),
    Variable::parameter(
        "c_phi",
        0.0,
        0.0,
        1e10,
        "N.m/rad",
        "kN.m/rad",
        "Stiffness c_phi against the bolster's turning (3.4); 0: no moment",
    ),
    Variable::parameter("beta_phi", 0.0, 0.0, 100.0, "s", "ms", "Viscous coefficient beta_phi of the turning (3.4), a time constant"),
    H_MAX_VARIABLE,
]);

const PHI: usize = vr_of(&VARIABLES, "phi");
const R: usize = vr_of(&VARIABLES, "R");
const R_D: usize = vr_of(&VARIABLES, "R_D");
const DELTA_SET: usize = vr_of(&VARIABLES, "Delta_set");
const DELTA_K: usize = vr_of(&VARIABLES, "Delta_k");
const BRANCH: usize = vr_of(&VARIABLES, "branch");
const E_FRICTION: usize = vr_of(&VARIABLES, "E_friction");
const M_TB: usize = vr_of(&VARIABLES, "M_Tb");
const C_LOAD: usize = vr_of(&VARIABLES, "c_load");
const C_UNLOAD: usize = vr_of(&VARIABLES, "c_unload");
const DELTA_T: usize = vr_of(&VARIABLES, "Delta_T");
const C_KT: usize = vr_of(&VARIABLES, "c_kT");
const D_KT: usize = vr_of(&VARIABLES, "d_kT");
const R_ST: usize = vr_of(&VARIABLES, "R_ST");
const C_PHI: usize = vr_of(&VARIABLES, "c_phi");
const BETA_PHI: usize = vr_of(&VARIABLES, "beta_phi");
const H_MAX: usize = vr_of(&VARIABLES, "h_max");

/// The wedges' stiffness while stuck, as a multiple of c_load: rigid for the set.
const STUCK_STIFFNESS: f64 = 1e3;

/// Input order of [`CouplingModel::substep`]: q, v, phi, phi_dot.
const IN_PHI: usize = 2;
const IN_PHI_DOT: usize = 3;
const _: () = assert!(PHI == coupling::FIRST_MODEL_VR);

const DOCS: ModelDocs = ModelDocs {
    summary: "One spring set of a three-piece freight bogie (18-100, TsNII-Kh3) with its friction wedges, between bolster and side frame, \
in the vertical plane: the loading and unloading stiffnesses of the set with the wedges' dead zone between them, the springs going solid \
beyond Delta_T, the frame, bolster and wheelsets as a viscoelastic element in series, and lift-off of the bolster. Optionally the moment \
restoring the bolster's turning relative to the side frame. The coupling interface's q is minus the set's compression Delta and S minus \
its reaction R.",
    source: "Manashkin, Myamlin, Prikhodko (2007), section 3.1 (lines 1040-1074); damping decrement d = 0.35 from section 3.2 (line 1125).",
    equations: &[
        ("(3.1)", "R = 0 for Delta &lt;= 0; loading min{c_load*Delta_s, R_kT}, unloading max{c_unload*Delta_s, R_kT}, held as a state (the wedges' slip) with the dead zone between; R_kT beyond Delta_T."),
        ("(3.2)", "R_kT = R(t-h) + c_kT*[Delta(t) - Delta(t-h)] + beta_kT*[Delta'(t) - Delta'(t-h)]: the element c_kT, beta_kT in series, solved in closed form between events."),
        ("(3.3)", "R_D = R - R_ST."),
        ("(3.4)", "M_Tb = c_phi*(1 + beta_phi*d/dt)(phi_b - phi_T)."),
        ("energy", "W = E_abs + E_stored: wedge friction (E_friction), the element's viscous work and the turning's viscous work are absorbed; the springs, the element and the turning spring store."),
    ],
    defaults: "<ul><li><b>c_load</b> = 4.4 MN/m, <b>c_unload</b> = 3.6 MN/m: a set of about 4 MN/m with a relative friction coefficient of 0.1 \
(c(1 +- 0.1)); chosen, the monograph gives no numbers for 18-100.</li>\
<li><b>R_ST</b> = 206 kN: a quarter of the sprung weight of a loaded eight-wheel gondola (about 84 t over four sets); static compression 47 mm.</li>\
<li><b>Delta_T</b> = 80 mm: the set solid 33 mm below the static position (chosen).</li>\
<li><b>c_kT</b> = 60 MN/m: side frame, bolster, wheelsets and track in series (chosen; the set's compression dominates by a factor of 14).</li>\
<li><b>d_kT</b> = 0.35: the decrement 3.2 uses for its series elements [115]; beta_kT = 2*zeta*sqrt(c_kT*R_ST/g) = 125 kN s/m for the defaults.</li>\
<li><b>c_phi</b> = 0: no turning moment unless set.</li>\
<li><b>h_max</b> = 0: exact stepping from event to event.</li></ul>",
    example: "A car body quarter of 21 t settles on the set under gravity (R = R_ST at 47 mm); dropped from a 10 mm wedge it oscillates \
and stops within a few cycles when the force enters the dead zone: `railfmu bench frf WedgeSpringSet.fmu` identifies its frequency \
and damping by the method of 10.3.",
    computed: None,
};

pub static META: ModelMeta = ModelMeta {
    model_identifier: "WedgeSpringSet",
    model_name: "railfmu.WedgeSpringSet",
    description: "Bogie spring set with friction wedges in the vertical plane (monograph 3.1): loading/unloading stiffness, dead zone, solid springs, frame element in series, lift-off, bolster moment",
    variables: &VARIABLES,
    units: crate::models::units::RAILWAY,
    default_stop_time: 1.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::Suspension,
    docs: DOCS,
};

/// The viscous coefficient [N·s/m] of a Kelvin-Voigt element of stiffness `c` whose
/// free oscillation with mass `m` has the damping decrement `d`: ζ = d/√(4π² + d²),
/// β = 2ζ·√(c·m). β_kT of (3.2) with m = R_ST/g; β_z, β_y of (3.7)-(3.8) are it over c.
pub fn damping_from_decrement(d: f64, c: f64, m: f64) -> f64 {
    let zeta = d / (4.0 * std::f64::consts::PI.powi(2) + d * d).sqrt();
    2.0 * zeta * (c * m).sqrt()
}

/// How the value table maps onto the friction engine.
#[derive(Clone, Copy, Debug)]
pub struct Plane;

impl Layout for Plane {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&META];
        &VARIANTS
    }

    fn params(values: &[f64]) -> Result<CouplingParams, String> {
        let (c_load, c_unload, stroke) = (values[C_LOAD], values[C_UNLOAD], values[DELTA_T]);
        if c_unload > c_load {
            return Err(format!(
                "c_unload = {c_unload} N/m: must not exceed c_load = {c_load} N/m (friction adds to the springs under loading)"
            ));
        }
        let law = GearLaw::new(Curve::linear(0.0, c_load, stroke), Curve::linear(0.0, c_unload, stroke), STUCK_STIFFNESS * c_load)?;
        let beta = damping_from_decrement(values[D_KT], values[C_KT], values[R_ST] / GRAVITY);
        // The wedges' heat is counted, not followed: a node of about 40 kg of steel.
        let thermal = ThermalParams { capacity: 2e4, conductance: 5.0, ambient: 293.15 };
        Ok(CouplingParams { compression_only: true, ..CouplingParams::single(law, 1.0, values[C_KT], beta, 0.0, thermal) })
    }

    fn run(values: &[f64]) -> (f64, f64) {
        (293.15, values[H_MAX])
    }

    fn write(c: &Coupling, values: &mut [f64]) {
        let r = -c.force();
        values[R] = r.max(0.0);
        values[R_D] = r - values[R_ST];
        values[DELTA_SET] = c.gear_compression();
        values[DELTA_K] = -c.structure_deformation();
        values[BRANCH] = c.branch() as i32 as f64;
        values[E_FRICTION] = c.friction_work();
    }
}

/// The bolster's turning (3.4): a spring c_φ and a dashpot c_φ·β_φ in parallel.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Turning {
    c: f64,
    beta: f64,
    phi: f64,
    /// The host's rate, for the output (the moment's viscous part).
    host_rate: f64,
    work: f64,
    dissipated: f64,
    power: f64,
}

impl Turning {
    /// Moves to `phi` over `dt` (0: in no time, the dashpot takes no part).
    fn move_to(&mut self, phi: f64, host_rate: f64, dt: f64) {
        let elastic = 0.5 * self.c * (phi * phi - self.phi * self.phi);
        // The dashpot's work over the sub-step's own rate (the layer moves phi along
        // phi_dot, so that is the host's rate).
        let viscous = if dt > 0.0 {
            let r = (phi - self.phi) / dt;
            self.c * self.beta * r * r * dt
        } else {
            0.0
        };
        self.work += elastic + viscous;
        self.dissipated += viscous;
        if dt > 0.0 {
            self.power = viscous / dt;
        }
        (self.phi, self.host_rate) = (phi, host_rate);
    }
    fn moment(&self) -> f64 {
        self.c * (self.phi + self.beta * self.host_rate)
    }
    fn stored(&self) -> f64 {
        0.5 * self.c * self.phi * self.phi
    }
}

/// The `WedgeSpringSet` FMU: the set on the friction engine, and the turning.
#[derive(Clone, Debug)]
pub struct WedgeSpringSet {
    set: GearCoupling<Plane>,
    turning: Turning,
}

impl CouplingModel for WedgeSpringSet {
    fn variants() -> &'static [&'static ModelMeta] {
        Plane::variants()
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let set = GearCoupling::<Plane>::new(values)?;
        let mut turning = Turning { c: values[C_PHI], beta: values[BETA_PHI], ..Default::default() };
        // The start angle as a preload, like the set's start compression.
        turning.move_to(values[PHI], 0.0, 0.0);
        Ok(WedgeSpringSet { set, turning })
    }

    fn max_substep(&self) -> f64 {
        self.set.max_substep()
    }

    fn substep(&mut self, inputs: &[f64], dt: f64) {
        self.set.substep(inputs, dt);
        self.turning.move_to(inputs[IN_PHI], inputs[IN_PHI_DOT], dt);
    }

    fn write_outputs(&self, values: &mut [f64]) {
        self.set.write_outputs(values);
        let t = &self.turning;
        values[coupling::W] += t.work;
        values[coupling::E_ABS] += t.dissipated;
        values[coupling::P_DISS] += t.power;
        values[coupling::E_STORED] += t.stored();
        values[M_TB] = t.moment();
    }

    fn save_state(&self) -> Vec<f64> {
        let t = &self.turning;
        let mut s = self.set.save_state();
        s.extend([t.phi, t.host_rate, t.work, t.dissipated, t.power]);
        s
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        let Some(split) = state.len().checked_sub(5) else { return Err("state too short".into()) };
        let (set, t) = state.split_at(split);
        if t.iter().any(|x| !x.is_finite()) || t[3] < 0.0 {
            return Err("state outside the model's domain (turning)".into());
        }
        self.set.load_state(set)?;
        let (c, beta) = (self.turning.c, self.turning.beta);
        self.turning = Turning { c, beta, phi: t[0], host_rate: t[1], work: t[2], dissipated: t[3], power: t[4] };
        Ok(())
    }

    fn take_events(&mut self) -> Vec<Event> {
        self.set.take_events()
    }
}
