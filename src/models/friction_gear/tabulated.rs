//! `DraftGear` FMUs: the gear coupling with tabulated characteristics (2.9)-(2.10),
//! one binary serving every catalogue preset (chapter 1) as its own FMU.

use super::curve::Curve;
use super::gear::GearLaw;
use super::physics::{Coupling, CouplingParams};
use crate::coupling;
use crate::fmi::meta::{ModelDocs, ModelMeta, Variable};
use crate::fmi::CouplingModel;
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
}

// Value references after the common interface (0..=6).
pub const T_HOUSING: usize = 7;
pub const Q_AMBIENT: usize = 8;
pub const X_GEAR: usize = 9;
pub const Q_K: usize = 10;
pub const BRANCH: usize = 11;
pub const JUMPS: usize = 12;
pub const N_POINTS: usize = 13;
pub const X_1: usize = 14;
pub const S_1: usize = X_1 + MAX_POINTS;
pub const ETA: usize = S_1 + MAX_POINTS;
pub const N_POINTS_U: usize = ETA + 1;
pub const XU_1: usize = N_POINTS_U + 1;
pub const SU_1: usize = XU_1 + MAX_POINTS;
pub const K_B: usize = SU_1 + MAX_POINTS;
pub const K_K: usize = K_B + 1;
pub const BETA_K: usize = K_B + 2;
pub const GAP: usize = K_B + 3;
pub const N_GEARS: usize = K_B + 4;
pub const C_HOUSING: usize = K_B + 5;
pub const G_HOUSING: usize = K_B + 6;
pub const T_AMBIENT: usize = K_B + 7;
pub const T_START: usize = K_B + 8;
pub const H_MAX: usize = K_B + 9;
pub const N_VARS: usize = H_MAX + 1;

const X_NAMES: [&str; MAX_POINTS] = ["x_1", "x_2", "x_3", "x_4", "x_5", "x_6", "x_7", "x_8", "x_9", "x_10", "x_11", "x_12"];
const S_NAMES: [&str; MAX_POINTS] = ["S_1", "S_2", "S_3", "S_4", "S_5", "S_6", "S_7", "S_8", "S_9", "S_10", "S_11", "S_12"];
const XU_NAMES: [&str; MAX_POINTS] = ["xu_1", "xu_2", "xu_3", "xu_4", "xu_5", "xu_6", "xu_7", "xu_8", "xu_9", "xu_10", "xu_11", "xu_12"];
const SU_NAMES: [&str; MAX_POINTS] = ["Su_1", "Su_2", "Su_3", "Su_4", "Su_5", "Su_6", "Su_7", "Su_8", "Su_9", "Su_10", "Su_11", "Su_12"];

/// The variable table of a preset (all presets share the layout, not the start values).
pub const fn variables(d: &GearData) -> [Variable; N_VARS] {
    let mut extra = [coupling::INTERFACE[0]; N_VARS - 7];
    let o = 7;
    extra[T_HOUSING - o] = Variable::output("T_housing", "K", "degC", Some(0.0), true, "Lumped housing temperature of each gear, heated by its friction work");
    extra[Q_AMBIENT - o] = Variable::output("Q_ambient", "J", "kJ", None, true, "Heat given off by all gear housings to ambient since the start");
    extra[X_GEAR - o] = Variable::output("x_gear", "m", "mm", Some(0.0), true, "Compression of each gear (0 ... stroke), same in tension and compression");
    extra[Q_K - o] = Variable::output("q_k", "m", "mm", None, true, "Deformation of the structure element k (car structure and fixtures), signed like q");
    extra[BRANCH - o] = Variable::integer_output("branch", 0, 4, "Branch of the characteristic: 0 gap/unloaded, 1 loading, 2 unloading, 3 stuck (dead zone, slope k_b), 4 closed");
    extra[JUMPS - o] = Variable::integer_output("n_jumps", 0, i32::MAX, "Grasp releases so far: jumps over descending segments of the loading table (2.9)");
    extra[N_POINTS - o] = Variable::integer_parameter("n_points", d.n as i32, 2, MAX_POINTS as i32, "Number of junction points (x_j, S_j) of the loading branch used (2.9); x_1 = 0, the last x is the stroke");
    let mut j = 0;
    while j < MAX_POINTS {
        extra[X_1 + j - o] = Variable::parameter(X_NAMES[j], d.loading[j].0, 0.0, 1.0, "m", "mm", "Loading branch junction point: gear compression x_j (2.9)");
        extra[S_1 + j - o] = Variable::parameter(S_NAMES[j], d.loading[j].1, 0.0, 1e8, "N", "kN", "Loading branch junction point: force S_lj (2.9); a lower S_l,j+1 is a grasp release");
        extra[XU_1 + j - o] = Variable::parameter(XU_NAMES[j], d.unloading[j].0, 0.0, 1.0, "m", "mm", "Own unloading branch junction point: gear compression (2.10)");
        extra[SU_1 + j - o] = Variable::parameter(SU_NAMES[j], d.unloading[j].1, 0.0, 1e8, "N", "kN", "Own unloading branch junction point: force (2.10)");
        j += 1;
    }
    extra[ETA - o] = Variable::parameter("eta", d.eta, 0.0, 0.999, "", "", "Irreversible energy absorption coefficient eta: S_u = (1-eta)*S_l (2.6) when n_points_u = 0");
    extra[N_POINTS_U - o] = Variable::integer_parameter("n_points_u", d.n_u as i32, 0, MAX_POINTS as i32, "Junction points of an own unloading branch (2.10); 0: S_u = (1-eta)*S_l");
    extra[K_B - o] = Variable::parameter("k_b", d.k_b, 0.0, 1e13, "N/m", "MN/m", "Transition stiffness k_b (k_bc for rubber-metal gears) of the stuck branch (2.2)");
    extra[K_K - o] = Variable::parameter("k_k", d.k_k, 0.0, 1e13, "N/m", "MN/m", "Stiffness k_k of the structure element k in series (I.4)-(I.5)");
    extra[BETA_K - o] = Variable::parameter("beta_k", d.beta_k, 0.0, 1e9, "N.s/m", "kN.s/m", "Viscous coefficient beta_k of the structure element k (I.5)");
    extra[GAP - o] = Variable::parameter("gap", d.gap, 0.0, 0.5, "m", "mm", "Total coupler slack delta: no force while |q| <= delta/2 (I.2)-(I.3), symmetric");
    extra[N_GEARS - o] = Variable::integer_parameter("n_gears", d.n_gears, 1, 8, "Number a of identical gears in series: 1 car against a rigid stop, 2 two cars each with its gear (I.2)");
    extra[C_HOUSING - o] = Variable::parameter("C_housing", d.c_housing, 0.0, 1e9, "J/K", "kJ/K", "Heat capacity of one gear housing");
    extra[G_HOUSING - o] = Variable::parameter("G_housing", d.g_housing, 0.0, 1e7, "W/K", "", "Heat-transfer conductance from one gear housing to ambient");
    extra[T_AMBIENT - o] = Variable::parameter("T_ambient", 293.15, 150.0, 500.0, "K", "degC", "Ambient temperature");
    extra[T_START - o] = Variable::parameter("T_start", 293.15, 150.0, 1000.0, "K", "degC", "Housing temperature at the start");
    extra[H_MAX - o] = Variable::parameter("h_max", 1e-5, 1e-7, 1e-2, "s", "ms", "Largest internal sub-step; communication steps are split into equal sub-steps no longer than this");
    coupling::table(&extra)
}

/// Reads a table of `n` points starting at value references `x0` and `s0`.
fn read_table(values: &[f64], n: usize, x0: usize, s0: usize, what: &str) -> Result<Curve, String> {
    let pts = (0..n).map(|j| (values[x0 + j], values[s0 + j])).collect();
    Curve::new(pts).map_err(|e| format!("{what}: {e}"))
}

/// Coupling parameters from a value table of this layout.
pub fn params(values: &[f64]) -> Result<CouplingParams, String> {
    let loading = read_table(values, values[N_POINTS] as usize, X_1, S_1, "loading table x_j, S_j")?;
    let n_u = values[N_POINTS_U] as usize;
    let unloading = if n_u == 0 {
        loading.scaled(1.0 - values[ETA])
    } else {
        read_table(values, n_u, XU_1, SU_1, "unloading table xu_j, Su_j")?
    };
    for (name, vr) in [("k_k", K_K), ("C_housing", C_HOUSING)] {
        if values[vr] <= 0.0 {
            return Err(format!("{name} = {}: must be > 0", values[vr]));
        }
    }
    Ok(CouplingParams::single(
        GearLaw::new(loading, unloading, values[K_B])?,
        values[N_GEARS],
        values[K_K],
        values[BETA_K],
        values[GAP],
        ThermalParams { capacity: values[C_HOUSING], conductance: values[G_HOUSING], ambient: values[T_AMBIENT] },
    ))
}

/// The FMU model.
#[derive(Clone, Debug)]
pub struct DraftGear {
    coupling: Coupling,
    h_max: f64,
    reported: (super::physics::Branch, u64),
}

impl CouplingModel for DraftGear {
    fn variants() -> &'static [&'static ModelMeta] {
        &super::catalogue::VARIANTS
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let p = params(values)?;
        let coupling = Coupling::new(p, values[coupling::Q], values[T_START]);
        let reported = (coupling.branch(), 0);
        Ok(DraftGear { coupling, h_max: values[H_MAX], reported })
    }

    fn max_substep(&self) -> f64 {
        self.h_max
    }

    fn substep(&mut self, inputs: &[f64], dt: f64) {
        self.coupling.move_to(inputs[0], dt);
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let c = &self.coupling;
        coupling::write_interface(values, c.force(), c.work(), c.dissipated(), c.power(), c.stored());
        values[T_HOUSING] = c.housing().temperature;
        values[Q_AMBIENT] = c.p.n_gears() * c.housing().heat_lost;
        values[X_GEAR] = c.gear_compression();
        values[Q_K] = c.structure_deformation();
        values[BRANCH] = c.branch() as i32 as f64;
        values[JUMPS] = c.jumps().min(i32::MAX as u64) as f64;
    }

    fn save_state(&self) -> Vec<f64> {
        self.coupling.save()
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        self.coupling.load(state)?;
        self.reported = (self.coupling.branch(), self.coupling.jumps());
        Ok(())
    }

    fn take_events(&mut self) -> Vec<String> {
        let now = (self.coupling.branch(), self.coupling.jumps());
        if now == self.reported {
            return Vec::new();
        }
        let was = std::mem::replace(&mut self.reported, now);
        let mut ev = vec![];
        if now.0 != was.0 {
            ev.push(format!("branch {:?} -> {:?} at S = {:.3} kN, x_gear = {:.3} mm", was.0, now.0, self.coupling.force() * 1e-3, self.coupling.gear_compression() * 1e3));
        }
        if now.1 != was.1 {
            ev.push(format!("{} grasp release(s) (2.9), now at x_gear = {:.3} mm", now.1 - was.1, self.coupling.gear_compression() * 1e3));
        }
        ev
    }
}

/// Documentation common to every preset; the preset adds its own summary and table.
pub const fn docs(summary: &'static str, defaults: &'static str) -> ModelDocs {
    ModelDocs {
        summary,
        source: "Manashkin, Myamlin, Prikhodko (2007): chapter 2 (lines 903-1039), Introduction (lines 55-120); gear data from chapter 1 (lines 330-720).",
        equations: &[
            ("(I.1)-(I.3)", "a identical gears, the slack delta and element k in series; free play |q| &lt;= delta/2."),
            ("(I.5)", "Element k: S = k_k*q_k + beta_k*dq_k/dt (backward Euler per sub-step)."),
            ("(2.1)-(2.2)", "Hysteresis state: loading, unloading, stuck (slope k_b) and closure branches."),
            ("(2.6), (2.10)", "Unloading branch (1-eta)*S_l or its own table; its lower non-decreasing envelope is used."),
            ("(2.9)", "Tabulated loading branch; a descending segment is a grasp release: the gear jumps to the next junction."),
            ("(2.11)", "Series condition solved exactly at every sub-step."),
        ],
        defaults,
        example: "Two cars of the preset's collision statement (or 2 x 100 t) collide; see the calibration table for the preset's figures against the monograph.",
    }
}
