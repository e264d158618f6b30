//! One FMU model for every gear-coupling layout: the glue between a value table and
//! [`Coupling`]. A [`Layout`] says how the parameters are read and which model-specific
//! outputs are written; everything else (sub-steps, states, events) is common.

use std::marker::PhantomData;

use super::physics::{Booster, Branch, Coupling, CouplingParams, I4_GRID};
use crate::coupling;
use crate::fmi::meta::{ModelMeta, Variable};
use crate::fmi::{CouplingModel, Event};

/// `h_max` of every gear coupling: 0 (the default) steps exactly from event to event
/// ([`Coupling::advance`]); a positive value keeps the fixed grid of backward-Euler
/// sub-steps that preceded it, for comparison.
pub const H_MAX_VARIABLE: Variable = Variable::parameter(
    "h_max",
    0.0,
    0.0,
    1e-2,
    "s",
    "ms",
    "0: exact stepping from event to event (element k's viscous term in closed form); > 0: the old fixed grid, equal \
backward-Euler sub-steps no longer than this",
);

/// How one FMU layout maps its value table to the coupling and back.
pub trait Layout: Clone + Send + 'static {
    fn variants() -> &'static [&'static ModelMeta];
    /// The coupling's parameters, validated; errors name the parameter and value.
    fn params(values: &[f64]) -> Result<CouplingParams, String>;
    /// Start temperature [K] and sub-step bound [s].
    fn run(values: &[f64]) -> (f64, f64);
    /// The model-specific outputs (the common interface is written by the model).
    fn write(c: &Coupling, values: &mut [f64]);
    /// Where the free play's middle lies in the input q [m]: 0 for the symmetric slack
    /// |q| <= delta/2, delta/2 for the monograph's (I.2), free for 0 <= q <= delta.
    fn slack_centre(_values: &[f64]) -> f64 {
        0.0
    }
}

/// The slack convention of every friction coupling (the monograph's (I.2) or the
/// symmetric one).
pub const SLACK_VARIABLE: Variable = Variable::integer_parameter(
    "slack_one_sided",
    0,
    0,
    1,
    "0: the slack delta is symmetric, no force while |q| <= delta/2 (the default, S(-q) = -S(q)); 1: the monograph's (I.2), \
no force while 0 <= q <= delta (the free play on the extension side)",
);

/// (I.4)'s viscous coefficient of every friction coupling (per car side).
pub const BETA_K_Q_VARIABLE: Variable = Variable::parameter(
    "beta_k_q",
    0.0,
    0.0,
    1e12,
    "N.s/m2",
    "MN.s/m2",
    "Viscous coefficient of (I.4) of one car side of element k: S = k_k*q_k + beta_k_q*|q_k|*dq_k/dt (with beta_k of (I.5) \
beside it), no viscous jump at first contact; > 0 steps on the grid (h_max, or 10 us when h_max = 0): (I.4) has no closed form",
);

/// The hydraulic booster of every one-gear-type friction coupling: its coefficient and
/// its valve's force.
pub const BOOSTER_VARIABLES: [Variable; 3] = [
    Variable::parameter(
        "booster_beta",
        0.0,
        0.0,
        1e10,
        "N.s2/m2",
        "kN.s2/m2",
        "Hydraulic booster inside each gear, in parallel with its friction unit (hydro-friction gears PGF, H-60/H-100): its force beta_h*(dx/dt)^2 while the gear compresses, none on release; a booster (this or booster_p2 > 0) steps on the grid (h_max, or 10 us when h_max = 0); both 0: no booster",
    ),
    Variable::parameter(
        "booster_valve",
        0.0,
        0.0,
        1e8,
        "N",
        "kN",
        "Force at which the booster's differential valve opens and holds it (its slot widens); 0: no valve, the quadratic law throughout",
    ),
    Variable::parameter(
        "booster_p2",
        0.0,
        0.0,
        1e4,
        "s2/m2",
        "",
        "Part of the booster proportional to the friction unit's force S_f: p_2*S_f*(dx/dt)^2 while the gear compresses, (9.9)'s S_R*(1 + p_2 v^2) for a throttled elastomer (elastomer gears, chapter 1); 0: none",
    ),
];

/// The booster of the first gear set of `p` from its three parameters at `at` (named
/// `names`), checked. It may stand beside a spring part, a second gear and element k's
/// plasticity: the series solution takes the first set's compression as its unknown
/// while the booster acts.
pub fn read_booster(values: &[f64], at: usize, names: [&str; 3], p: &mut CouplingParams) -> Result<(), String> {
    let (beta, valve, p2) = (values[at], values[at + 1], values[at + 2]);
    for (name, v, unit) in [(names[0], beta, "N.s2/m2"), (names[1], valve, "N"), (names[2], p2, "s2/m2")] {
        if !(v >= 0.0 && v.is_finite()) {
            return Err(format!("{name} = {v} {unit}: must be finite and >= 0"));
        }
    }
    if beta == 0.0 && p2 == 0.0 {
        return Ok(());
    }
    p.gears[0].booster = Some(Booster { beta, p2, valve: if valve > 0.0 { valve } else { f64::INFINITY } });
    Ok(())
}

/// [`Layout::slack_centre`] from the layout's `slack_one_sided` and `gap`.
pub fn slack_centre_of(values: &[f64], one_sided: usize, gap: usize) -> f64 {
    if values[one_sided] == 1.0 {
        0.5 * values[gap]
    } else {
        0.0
    }
}

/// Value references of the outputs that every one-gear-type layout has after the
/// common interface, in this order.
pub const T_HOUSING: usize = 7;
pub const Q_AMBIENT: usize = 8;
pub const X_GEAR: usize = 9;
pub const Q_K: usize = 10;
pub const BRANCH: usize = 11;

/// Writes those outputs: housing temperature, heat to ambient, gear compression,
/// element k, branch.
pub fn write_one_type(c: &Coupling, values: &mut [f64]) {
    values[T_HOUSING] = c.housing().temperature;
    values[Q_AMBIENT] = c.p.n_gears() * c.housing().heat_lost;
    values[X_GEAR] = c.gear_compression();
    values[Q_K] = c.structure_deformation();
    values[BRANCH] = c.branch() as i32 as f64;
}

/// A gear coupling FMU with layout `L`.
#[derive(Clone, Debug)]
pub struct GearCoupling<L> {
    coupling: Coupling,
    h_max: f64,
    /// The input q where the free play's middle lies: the coupling sees q − centre.
    slack_centre: f64,
    /// Branches and grasp releases last reported through `logEvents`, and whether a
    /// residual deformation has been reported.
    reported: (Vec<Branch>, u64),
    residual_reported: bool,
    /// Whether a step finished on the grid has been reported.
    fallback_reported: bool,
    layout: PhantomData<L>,
}

impl<L> GearCoupling<L> {
    fn now(&self) -> (Vec<Branch>, u64) {
        (self.coupling.sets.iter().map(|g| g.branch).collect(), self.coupling.jumps())
    }
}

impl<L: Layout> CouplingModel for GearCoupling<L> {
    fn variants() -> &'static [&'static ModelMeta] {
        L::variants()
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let p = L::params(values)?;
        let (t_start, h_max) = L::run(values);
        // (I.4) and a booster have no closed form along a piece of path: the grid.
        let h_max = if h_max == 0.0 && p.needs_grid() { I4_GRID } else { h_max };
        let slack_centre = L::slack_centre(values);
        let coupling = Coupling::new(p, values[coupling::Q] - slack_centre, t_start);
        let mut m = GearCoupling {
            coupling,
            h_max,
            slack_centre,
            reported: (vec![], 0),
            residual_reported: false,
            fallback_reported: false,
            layout: PhantomData,
        };
        m.reported = m.now();
        Ok(m)
    }

    fn max_substep(&self) -> f64 {
        if self.h_max > 0.0 {
            self.h_max
        } else {
            f64::INFINITY
        }
    }

    fn substep(&mut self, inputs: &[f64], dt: f64) {
        let q = inputs[0] - self.slack_centre;
        if self.h_max > 0.0 {
            self.coupling.move_to(q, dt);
        } else if dt == 0.0 {
            self.coupling.jump(q);
        } else {
            self.coupling.advance(q, dt);
        }
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let c = &self.coupling;
        let o = coupling::Outputs { force: c.force(), work: c.work(), absorbed: c.dissipated(), power: c.power(), stored: c.stored_now() };
        coupling::write_interface(values, &o);
        L::write(c, values);
    }

    fn save_state(&self) -> Vec<f64> {
        self.coupling.save()
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        self.coupling.load(state)?;
        self.reported = self.now();
        let [t, comp] = self.coupling.residual();
        self.residual_reported = t > 0.0 || comp > 0.0;
        Ok(())
    }

    fn take_events(&mut self) -> Vec<Event> {
        let mut ev = vec![];
        let c = &self.coupling;
        let [t, comp] = c.residual();
        if !self.residual_reported && (t > 0.0 || comp > 0.0) {
            self.residual_reported = true;
            ev.push(Event::warning(format!(
                "element k deformed plastically at S = {:.3} MN: residual deformation {:.3} mm (compression), {:.3} mm (tension) (I.6)-(I.8)",
                c.force() * 1e-6,
                comp * 1e3,
                t * 1e3
            )));
        }
        if !self.fallback_reported && c.grid_fallbacks() > 0 {
            self.fallback_reported = true;
            ev.push(Event::warning(
                "exact stepping took more than 10000 events in one step and finished it on the backward-Euler grid (h_max = 0 cannot \
resolve this input path; results there are the grid's)"
                    .to_string(),
            ));
        }
        // Unchanged (nearly every step): no event, and nothing allocated to find out.
        if c.jumps() == self.reported.1 && c.sets.iter().map(|g| g.branch).eq(self.reported.0.iter().copied()) {
            return ev;
        }
        let now = self.now();
        let was = std::mem::replace(&mut self.reported, now.clone());
        for (i, (a, b)) in was.0.iter().zip(&now.0).enumerate() {
            if a != b {
                let gear = if now.0.len() > 1 { format!("gear {}: ", i + 1) } else { String::new() };
                ev.push(Event::info(format!(
                    "{gear}branch {a:?} -> {b:?} at S = {:.3} kN, x_gear = {:.3} mm",
                    c.force() * 1e-3,
                    c.sets[i].x * 1e3
                )));
            }
        }
        if now.1 != was.1 {
            ev.push(Event::info(format!("{} grasp release(s) (2.9) at S = {:.3} kN", now.1 - was.1, c.force() * 1e-3)));
        }
        ev
    }
}
