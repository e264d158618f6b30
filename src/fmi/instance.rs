//! One FMU instance: the FMI 2.0 Co-Simulation state machine, the value table,
//! sub-stepping and FMU states, in safe Rust. The C ABI in [`super::abi`] only
//! converts pointers and calls these methods.

use std::path::PathBuf;

use super::log::{Category, Logger, Status};
use super::meta::{Causality, ModelMeta, VarType};
use super::model::CouplingModel;
use super::snapshot;

/// States of the FMI 2.0 Co-Simulation state machine (spec. section 4.2.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Instantiated = 0,
    InitializationMode = 1,
    StepComplete = 2,
    Terminated = 3,
    Fatal = 4,
}

impl Phase {
    fn from_code(c: f64) -> Option<Phase> {
        [Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated].into_iter().find(|p| *p as i32 as f64 == c)
    }
}

/// An error of an FMI call: the status to return and the message to log.
pub struct Failure {
    pub status: Status,
    pub message: String,
}

pub type Outcome<T> = Result<T, Failure>;

/// Most internal sub-steps (of the model's `max_substep`) one `fmi2DoStep` may take: a
/// longer step is refused with a message, never a hang. A model with error control
/// splits each at most `numeric::MAX_CONTROLLED_SUBSTEPS` times.
pub const MAX_SUBSTEPS: f64 = 1e6;

/// Shortest communication step [s]: far below every time scale of the models, and
/// long enough that rates such as β/dt stay finite.
pub const MIN_STEP: f64 = 1e-12;
/// Longest communication step [s] (about 12 days): no energy integral overflows.
pub const MAX_STEP: f64 = 1e6;

fn error<T>(message: impl Into<String>) -> Outcome<T> {
    Err(Failure { status: Status::Error, message: message.into() })
}

/// Everything `fmi2GetFMUstate` captures.
#[derive(Clone)]
pub struct Snapshot<M> {
    /// The variant (FMU) whose instance made it: only such instances take it.
    meta: &'static ModelMeta,
    phase: Phase,
    time: f64,
    last_step: f64,
    inputs_dirty: bool,
    values: Vec<f64>,
    model: Option<M>,
    expected: Option<Vec<f64>>,
}

/// The outputs at inputs set since the last step, on a copy of the model moved there.
struct Preview<M> {
    values: Vec<f64>,
    model: M,
    /// Its deferred outputs are written.
    deferred_fresh: bool,
}

pub struct Instance<M: CouplingModel> {
    pub logger: Logger,
    /// The variant this instance was made for (chosen by GUID at instantiation).
    pub meta: &'static ModelMeta,
    pub resource_dir: Option<PathBuf>,
    phase: Phase,
    time: f64,
    stop_time: Option<f64>,
    last_step: f64,
    /// Inputs were set since the model last moved to them (in `fmi2DoStep`).
    inputs_dirty: bool,
    /// Parameters, inputs, and the outputs at the model's state (the last
    /// communication point, or initialization).
    values: Vec<f64>,
    model: Option<M>,
    /// The outputs at the inputs set since the last step, computed on a copy of the
    /// model: reading outputs never changes the state (cleared by every set of an input).
    preview: Option<Preview<M>>,
    /// The model's deferred outputs in `values` are those of its state (cleared by every
    /// move of the model; written when a host reads one of them).
    deferred_fresh: bool,
    /// The last fmi2DoStep failed inside the model (cleared by a set state or a reset).
    step_failed: bool,
    /// Where each rate-driven input is expected at the next communication point,
    /// `q + v·h` of the last step; a host whose `q` departs from it is warned once.
    expected: Option<Vec<f64>>,
    consistency_warned: bool,
    /// Value references of the inputs, and for each input the index (within the
    /// inputs) of its rate input, if any.
    inputs: Vec<usize>,
    rates: Vec<Option<usize>>,
    /// Value references of the outputs written at every step (not deferred): those
    /// checked to be finite after each step.
    stepped_outputs: Vec<usize>,
}

impl<M: CouplingModel> Instance<M> {
    pub fn new(meta: &'static ModelMeta, logger: Logger, resource_dir: Option<PathBuf>) -> Self {
        let m = meta;
        let inputs: Vec<usize> = m.inputs().collect();
        let rates =
            inputs.iter().map(|&i| m.variables[i].rate.and_then(|r| inputs.iter().position(|&j| m.variables[j].name == r))).collect();
        let stepped_outputs = (0..m.variables.len())
            .filter(|&i| m.variables[i].causality == Causality::Output && !M::DEFERRED_OUTPUTS.contains(&i))
            .collect();
        Instance {
            logger,
            meta,
            resource_dir,
            phase: Phase::Instantiated,
            time: 0.0,
            stop_time: None,
            last_step: 0.0,
            inputs_dirty: false,
            values: m.start_values(),
            model: None,
            preview: None,
            deferred_fresh: false,
            step_failed: false,
            expected: None,
            consistency_warned: false,
            inputs,
            rates,
            stepped_outputs,
        }
    }

    pub fn phase(&self) -> Phase {
        self.phase
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// Logs a failure. Every `fmi2Error` of this layer is a rejected call: it is
    /// detected before anything changes, so the instance stays in its state and the
    /// host may correct the call and go on (a strict FMI 2.0 host calls `fmi2Reset`,
    /// which works too). Only `fmi2Fatal` (an internal panic) ends the instance.
    pub fn fail(&mut self, function: &str, f: Failure) -> Status {
        let category = if f.status >= Status::Error { Category::Error } else { Category::Warning };
        self.logger.log(f.status, category, &format!("{function}: {}", f.message));
        if f.status == Status::Fatal {
            self.phase = Phase::Fatal;
        }
        f.status
    }

    /// Checks that `function` may be called in the current state.
    pub fn require(&self, function: &str, allowed: &[Phase]) -> Outcome<()> {
        if allowed.contains(&self.phase) {
            Ok(())
        } else {
            let names: Vec<String> = allowed.iter().map(|p| format!("{p:?}")).collect();
            error(format!("illegal call of {function} in state {:?} (allowed in: {})", self.phase, names.join(", ")))
        }
    }

    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Outcome<()> {
        self.require("fmi2SetupExperiment", &[Phase::Instantiated])?;
        if !start.is_finite() {
            return error(format!("startTime = {start} is not finite"));
        }
        if let Some(s) = stop {
            if !(s.is_finite() && s >= start) {
                return error(format!("stopTime = {s} is not a finite time after startTime = {start}"));
            }
        }
        self.time = start;
        self.stop_time = stop;
        Ok(())
    }

    pub fn enter_initialization(&mut self) -> Outcome<()> {
        self.require("fmi2EnterInitializationMode", &[Phase::Instantiated])?;
        self.phase = Phase::InitializationMode;
        Ok(())
    }

    /// Validates every parameter and builds the model.
    fn build_model(&self) -> Outcome<M> {
        for (vr, v) in self.meta.variables.iter().enumerate() {
            if v.causality != Causality::Output {
                if let Err(e) = v.check(self.values[vr]) {
                    return error(format!("bad {}: {e}", v.causality.as_str()));
                }
            }
        }
        M::new(&self.values).or_else(|e| error(format!("bad parameter: {e}")))
    }

    pub fn exit_initialization(&mut self) -> Outcome<()> {
        self.require("fmi2ExitInitializationMode", &[Phase::InitializationMode])?;
        let model = self.build_model()?;
        model.write_outputs(&mut self.values);
        self.model = Some(model);
        self.deferred_fresh = false;
        self.inputs_dirty = false;
        self.preview = None;
        self.expected = None;
        self.last_step = 0.0;
        self.phase = Phase::StepComplete;
        Ok(())
    }

    pub fn terminate(&mut self) -> Outcome<()> {
        self.require("fmi2Terminate", &[Phase::StepComplete])?;
        self.phase = Phase::Terminated;
        Ok(())
    }

    /// Back to the state right after `fmi2Instantiate`: start values, time 0, no model.
    pub fn reset(&mut self) -> Outcome<()> {
        self.require("fmi2Reset", &[Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated])?;
        self.values = self.meta.start_values();
        self.model = None;
        self.deferred_fresh = false;
        self.step_failed = false;
        self.phase = Phase::Instantiated;
        self.time = 0.0;
        self.stop_time = None;
        self.last_step = 0.0;
        self.inputs_dirty = false;
        self.preview = None;
        self.expected = None;
        self.consistency_warned = false;
        Ok(())
    }

    fn check_vr(&self, vr: u32, ty: VarType) -> Outcome<usize> {
        let m = self.meta;
        match m.variable(vr) {
            None => {
                error(format!("unknown value reference {vr} ({} has value references 0..{})", m.model_identifier, m.variables.len() - 1))
            }
            Some(v) if v.ty != ty => error(format!("value reference {vr} ({}) is {:?}, not {ty:?}", v.name, v.ty)),
            Some(_) => Ok(vr as usize),
        }
    }

    fn current_inputs(&self) -> Vec<f64> {
        self.inputs.iter().map(|&i| self.values[i]).collect()
    }

    /// The value table to read outputs from. With inputs set since the last step, the
    /// outputs are those of the state at the communication point moved to the new
    /// inputs as an instantaneous displacement, computed on a copy of the model: a
    /// pure function of (state, inputs), so a host may set and get any number of times
    /// (iterations, finite-difference probes) before `fmi2DoStep` without effect.
    /// `deferred`: the read includes a deferred output, written now if it is not yet.
    fn readable_values(&mut self, deferred: bool) -> Outcome<&[f64]> {
        let meta = self.meta;
        if self.inputs_dirty {
            if let (None, Some(model)) = (&self.preview, &self.model) {
                let mut probe = model.clone();
                probe.substep(&self.current_inputs(), 0.0);
                let mut values = self.values.clone();
                probe.write_outputs(&mut values);
                self.preview = Some(Preview { values, model: probe, deferred_fresh: false });
            }
            if let Some(p) = &mut self.preview {
                if deferred && !p.deferred_fresh {
                    write_deferred(meta, &p.model, &mut p.values)?;
                    p.deferred_fresh = true;
                }
                return Ok(&p.values);
            }
        }
        if deferred && !self.deferred_fresh && self.step_failed {
            return error("fmi2DoStep failed before: the model's energies are not defined (set an FMU state or reset)");
        }
        if deferred && !self.deferred_fresh {
            if let Some(model) = &self.model {
                write_deferred(meta, model, &mut self.values)?;
                self.deferred_fresh = true;
            }
        }
        Ok(&self.values)
    }

    const GET_PHASES: [Phase; 3] = [Phase::InitializationMode, Phase::StepComplete, Phase::Terminated];

    pub fn get(&mut self, function: &str, vrs: &[u32], ty: VarType, out: &mut [f64]) -> Outcome<()> {
        self.require(function, &Self::GET_PHASES)?;
        let idx: Vec<usize> = vrs.iter().map(|&vr| self.check_vr(vr, ty)).collect::<Outcome<_>>()?;
        let deferred = idx.iter().any(|i| M::DEFERRED_OUTPUTS.contains(i));
        if self.phase == Phase::InitializationMode {
            // Initial unknowns: computed from the current parameters if they are valid;
            // an invalid parameter is reported by fmi2ExitInitializationMode.
            if let Ok(model) = self.build_model() {
                model.write_outputs(&mut self.values);
                if deferred {
                    model.write_deferred_outputs(&mut self.values);
                }
            }
        }
        let values = self.readable_values(deferred)?;
        for (o, i) in out.iter_mut().zip(idx) {
            *o = values[i];
        }
        Ok(())
    }

    pub fn set(&mut self, function: &str, vrs: &[u32], ty: VarType, vals: &[f64]) -> Outcome<()> {
        self.require(function, &[Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete])?;
        let m = self.meta;
        // Check everything before changing anything: a rejected call leaves no trace.
        for (&vr, &x) in vrs.iter().zip(vals) {
            let i = self.check_vr(vr, ty)?;
            let var = &m.variables[i];
            match (var.causality, self.phase) {
                (Causality::Output, _) => return error(format!("{} is an output and cannot be set", var.name)),
                (Causality::Parameter, Phase::StepComplete) => {
                    return error(format!("{} is a fixed parameter: set it before fmi2ExitInitializationMode", var.name))
                }
                _ => {}
            }
            if !x.is_finite() {
                return error(format!("{} = {x} is not a finite number", var.name));
            }
            if var.causality == Causality::Input {
                // Parameters are range-checked at fmi2ExitInitializationMode; inputs now.
                if let Err(e) = var.check(x) {
                    return error(format!("bad input: {e}"));
                }
            }
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            let i = vr as usize;
            if self.values[i].to_bits() != x.to_bits() && m.variables[i].causality == Causality::Input {
                self.inputs_dirty = true;
                self.preview = None;
            }
            self.values[i] = x;
        }
        Ok(())
    }

    pub fn do_step(&mut self, current: f64, h: f64) -> Outcome<()> {
        self.require("fmi2DoStep", &[Phase::StepComplete])?;
        if !(MIN_STEP..=MAX_STEP).contains(&h) {
            return error(format!("communicationStepSize = {h}: it must be a time from {MIN_STEP:e} s to {MAX_STEP:e} s"));
        }
        let tol = 1e-9 * self.time.abs().max(1.0);
        if !current.is_finite() || (current - self.time).abs() > tol {
            return error(format!("currentCommunicationPoint = {current} but the FMU is at t = {}", self.time));
        }
        let u0 = self.current_inputs();
        let inconsistent = self.departure_from_expected(&u0);
        let Some(model) = self.model.as_mut() else {
            return Err(Failure { status: Status::Fatal, message: "no model in step mode (internal error)".into() });
        };
        // Equal sub-steps no longer than the model's bound: the same grid for one long
        // step as for many short ones, so results do not depend on the host's step.
        // (the small tolerance keeps h = 100·h_max at 100 sub-steps despite rounding)
        // Refused before the model moves at all.
        let n = (h / model.max_substep() * (1.0 - 1e-12)).ceil().max(1.0);
        if n > MAX_SUBSTEPS || !(current + h).is_finite() {
            return error(format!(
                "communicationStepSize = {h} s would take {n:e} internal sub-steps of at most {} s (limit {MAX_SUBSTEPS:e} per \
fmi2DoStep, so that every call returns in bounded time): split the step, or raise h_max where the FMU has it",
                model.max_substep()
            ));
        }
        // The jump to the inputs set here (a model steps the whole step after it).
        model.substep(&u0, 0.0);
        let dt = h / n;
        let mut u = u0.clone();
        for k in 1..=(n as u64) {
            let tau = h * (k as f64 / n);
            for (j, r) in self.rates.iter().enumerate() {
                if let Some(r) = *r {
                    u[j] = u0[j] + u0[r] * tau;
                }
            }
            model.substep(&u, dt);
        }
        if let Some(why) = model.failure() {
            // The model has moved and cannot go on: its deferred outputs would be of
            // neither this point nor the last (reads of them are refused until a state
            // is set or the instance reset).
            self.deferred_fresh = false;
            self.step_failed = true;
            return error(format!("fmi2DoStep from t = {current} s: {why}"));
        }
        model.write_outputs(&mut self.values);
        self.deferred_fresh = false;
        // Never a silently wrong number: an output that is not finite ends the step with
        // an error naming it (the model left its domain without saying why); a deferred
        // output is checked when it is read.
        // One pass over the outputs written (nearly always all finite), the named search
        // only when one is not.
        let all_finite = self.stepped_outputs.iter().fold(0.0, |acc, &i| acc + self.values[i] * 0.0) == 0.0;
        if !all_finite {
            finite_outputs(self.meta, &self.values, |i| !M::DEFERRED_OUTPUTS.contains(&i))
                .or_else(|f| error(format!("fmi2DoStep from t = {current} s: {}", f.message)))?;
        }
        let events = model.take_events();
        self.time = current + h;
        self.last_step = h;
        self.inputs_dirty = false;
        self.preview = None;
        self.expected = Some(u);
        if let Some(text) = inconsistent {
            if !self.consistency_warned {
                self.consistency_warned = true;
                self.logger.log(Status::Warning, Category::Warning, &format!("fmi2DoStep at t = {current} s: {text}"));
            }
        }
        for e in events {
            let (status, category) = if e.warning { (Status::Warning, Category::Warning) } else { (Status::Ok, Category::Events) };
            self.logger.log(status, category, &format!("t = {:.6} s: {}", self.time, e.text));
        }
        Ok(())
    }

    /// A rate-driven input (q) set at this communication point far from where the last
    /// step took it (q + v·h): the host does not keep v = dq/dt, and the FMU jumps.
    fn departure_from_expected(&self, u: &[f64]) -> Option<String> {
        let expected = self.expected.as_ref()?;
        for (j, r) in self.rates.iter().enumerate() {
            let Some(r) = *r else { continue };
            let gap = (u[j] - expected[j]).abs();
            // Host integrators differ from q + v·h by O(a·h²): tolerate 1 nm plus 10 % of
            // the last step's travel; a host that leaves v unset misses by all of it.
            let travel = (expected[r] * self.last_step).abs();
            if gap > 1e-9 + 0.1 * travel {
                let name = self.meta.variables[self.inputs[j]].name;
                let rate = self.meta.variables[self.inputs[r]].name;
                return Some(format!(
                    "{name} = {} set here, but the last step moved {name} with {rate} to {}: \
set {rate} = d{name}/dt with {name} at every communication point, otherwise {name} jumps here (warned once)",
                    u[j], expected[j]
                ));
            }
        }
        None
    }

    pub fn last_successful_time(&self) -> f64 {
        self.time
    }

    // ---- FMU state ----

    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            meta: self.meta,
            phase: self.phase,
            time: self.time,
            last_step: self.last_step,
            inputs_dirty: self.inputs_dirty,
            values: self.values.clone(),
            model: self.model.clone(),
            expected: self.expected.clone(),
        }
    }

    /// Sets a state made by an instance of the same FMU (another variant's is refused).
    pub fn restore(&mut self, s: &Snapshot<M>) -> Outcome<()> {
        if !std::ptr::eq(s.meta, self.meta) {
            return error(format!(
                "the FMU state was made by {}, not by {}: it cannot be set here",
                s.meta.model_identifier, self.meta.model_identifier
            ));
        }
        self.phase = s.phase;
        self.time = s.time;
        self.last_step = s.last_step;
        self.inputs_dirty = s.inputs_dirty;
        self.values.clone_from(&s.values);
        self.model.clone_from(&s.model);
        self.expected.clone_from(&s.expected);
        self.preview = None;
        self.deferred_fresh = false;
        self.step_failed = false;
        Ok(())
    }

    pub fn serialize(&self, s: &Snapshot<M>) -> Vec<u8> {
        let mut p = vec![s.phase as i32 as f64, s.time, s.last_step, s.inputs_dirty as i32 as f64];
        p.push(s.values.len() as f64);
        p.extend_from_slice(&s.values);
        match &s.model {
            None => p.push(-1.0),
            Some(m) => {
                let st = m.save_state();
                p.push(st.len() as f64);
                p.extend(st);
            }
        }
        snapshot::encode(&self.meta.guid(), &p)
    }

    pub fn deserialize(&self, bytes: &[u8]) -> Outcome<Snapshot<M>> {
        let p = snapshot::decode(&self.meta.guid(), bytes).or_else(error)?;
        let bad = || Failure { status: Status::Error, message: "FMU state payload is inconsistent".into() };
        let head = p.get(..5).ok_or_else(bad)?;
        let phase = Phase::from_code(head[0]).ok_or_else(bad)?;
        let nvals = head[4] as usize;
        if nvals != self.meta.variables.len() {
            return Err(bad());
        }
        let values = p.get(5..5 + nvals).ok_or_else(bad)?.to_vec();
        let nstate = *p.get(5 + nvals).ok_or_else(bad)?;
        let rest = &p[6 + nvals..];
        let model = if nstate < 0.0 {
            if !rest.is_empty() {
                return Err(bad());
            }
            None
        } else {
            if rest.len() != nstate as usize {
                return Err(bad());
            }
            let mut m = M::new(&values).or_else(|e| error(format!("FMU state has bad parameters: {e}")))?;
            m.load_state(rest).or_else(|e| error(format!("FMU state rejected: {e}")))?;
            Some(m)
        };
        Ok(Snapshot {
            meta: self.meta,
            phase,
            time: head[1],
            last_step: head[2],
            inputs_dirty: head[3] != 0.0,
            values,
            model,
            expected: None,
        })
    }
}

/// Writes `model`'s deferred outputs into `values`, an error naming one that is not finite.
fn write_deferred<M: CouplingModel>(meta: &ModelMeta, model: &M, values: &mut [f64]) -> Outcome<()> {
    model.write_deferred_outputs(values);
    finite_outputs(meta, values, |i| M::DEFERRED_OUTPUTS.contains(&i))
}

/// An error naming the first output picked by `which` (a value reference) that is not finite.
fn finite_outputs(meta: &ModelMeta, values: &[f64], which: impl Fn(usize) -> bool) -> Outcome<()> {
    let bad = meta.variables.iter().enumerate().find(|&(i, v)| v.causality == Causality::Output && which(i) && !values[i].is_finite());
    match bad {
        Some((i, v)) => error(format!("output {} = {} (the model left its domain)", v.name, values[i])),
        None => Ok(()),
    }
}
