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
        [Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated]
            .into_iter()
            .find(|p| *p as i32 as f64 == c)
    }
}

/// An error of an FMI call: the status to return and the message to log.
pub struct Failure {
    pub status: Status,
    pub message: String,
}

pub type Outcome<T> = Result<T, Failure>;

fn error<T>(message: impl Into<String>) -> Outcome<T> {
    Err(Failure { status: Status::Error, message: message.into() })
}

/// Everything `fmi2GetFMUstate` captures.
#[derive(Clone)]
pub struct Snapshot<M> {
    phase: Phase,
    time: f64,
    last_step: f64,
    inputs_dirty: bool,
    values: Vec<f64>,
    model: Option<M>,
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
    /// Inputs were set since the outputs were last computed.
    inputs_dirty: bool,
    values: Vec<f64>,
    model: Option<M>,
    /// Value references of the inputs, and for each input the index (within the
    /// inputs) of its rate input, if any.
    inputs: Vec<usize>,
    rates: Vec<Option<usize>>,
}

impl<M: CouplingModel> Instance<M> {
    pub fn new(meta: &'static ModelMeta, logger: Logger, resource_dir: Option<PathBuf>) -> Self {
        let m = meta;
        let inputs: Vec<usize> = m.inputs().collect();
        let rates = inputs
            .iter()
            .map(|&i| {
                m.variables[i]
                    .rate
                    .and_then(|r| inputs.iter().position(|&j| m.variables[j].name == r))
            })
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
            values: m.variables.iter().map(|v| v.start).collect(),
            model: None,
            inputs,
            rates,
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
            error(format!(
                "illegal call of {function} in state {:?} (allowed in: {})",
                self.phase,
                names.join(", ")
            ))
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
        self.inputs_dirty = false;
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
        self.require(
            "fmi2Reset",
            &[Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated],
        )?;
        let fresh_values = self.meta.variables.iter().map(|v| v.start).collect();
        self.values = fresh_values;
        self.model = None;
        self.phase = Phase::Instantiated;
        self.time = 0.0;
        self.stop_time = None;
        self.last_step = 0.0;
        self.inputs_dirty = false;
        Ok(())
    }

    fn check_vr(&self, vr: u32, ty: VarType) -> Outcome<usize> {
        let m = self.meta;
        match m.variable(vr) {
            None => error(format!(
                "unknown value reference {vr} ({} has value references 0..{})",
                m.model_identifier,
                m.variables.len() - 1
            )),
            Some(v) if v.ty != ty => error(format!("value reference {vr} ({}) is {:?}, not {ty:?}", v.name, v.ty)),
            Some(_) => Ok(vr as usize),
        }
    }

    /// Brings outputs up to date with inputs set since the last computation: the new
    /// inputs are applied at the current instant (an instantaneous displacement).
    fn refresh_outputs(&mut self) {
        if let (true, Some(model)) = (self.inputs_dirty, self.model.as_mut()) {
            let u: Vec<f64> = self.inputs.iter().map(|&i| self.values[i]).collect();
            model.substep(&u, 0.0);
            model.write_outputs(&mut self.values);
            self.inputs_dirty = false;
        }
    }

    const GET_PHASES: [Phase; 3] = [Phase::InitializationMode, Phase::StepComplete, Phase::Terminated];

    pub fn get(&mut self, function: &str, vrs: &[u32], ty: VarType, out: &mut [f64]) -> Outcome<()> {
        self.require(function, &Self::GET_PHASES)?;
        let idx: Vec<usize> = vrs.iter().map(|&vr| self.check_vr(vr, ty)).collect::<Outcome<_>>()?;
        if self.phase == Phase::InitializationMode {
            // Initial unknowns: computed from the current parameters if they are valid;
            // an invalid parameter is reported by fmi2ExitInitializationMode.
            if let Ok(model) = self.build_model() {
                model.write_outputs(&mut self.values);
            }
        } else {
            self.refresh_outputs();
        }
        for (o, i) in out.iter_mut().zip(idx) {
            *o = self.values[i];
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
                    return error(format!(
                        "{} is a fixed parameter: set it before fmi2ExitInitializationMode",
                        var.name
                    ))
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
            if self.values[i] != x && m.variables[i].causality == Causality::Input {
                self.inputs_dirty = true;
            }
            self.values[i] = x;
        }
        Ok(())
    }

    pub fn do_step(&mut self, current: f64, h: f64) -> Outcome<()> {
        self.require("fmi2DoStep", &[Phase::StepComplete])?;
        if !(h.is_finite() && h > 0.0) {
            return error(format!("communicationStepSize = {h}: it must be a finite positive time"));
        }
        let tol = 1e-9 * self.time.abs().max(1.0);
        if !current.is_finite() || (current - self.time).abs() > tol {
            return error(format!(
                "currentCommunicationPoint = {current} but the FMU is at t = {}",
                self.time
            ));
        }
        let Some(model) = self.model.as_mut() else {
            return Err(Failure { status: Status::Fatal, message: "no model in step mode (internal error)".into() });
        };
        let u0: Vec<f64> = self.inputs.iter().map(|&i| self.values[i]).collect();
        model.substep(&u0, 0.0);
        // Equal sub-steps no longer than the model's bound: the same grid for one long
        // step as for many short ones, so results do not depend on the host's step.
        // (the small tolerance keeps h = 100·h_max at 100 sub-steps despite rounding)
        let n = (h / model.max_substep() * (1.0 - 1e-12)).ceil().max(1.0);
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
        model.write_outputs(&mut self.values);
        let events = model.take_events();
        self.time = current + h;
        self.last_step = h;
        self.inputs_dirty = false;
        for e in events {
            let (status, category) = if e.warning { (Status::Warning, Category::Warning) } else { (Status::Ok, Category::Events) };
            self.logger.log(status, category, &format!("t = {:.6} s: {}", self.time, e.text));
        }
        Ok(())
    }

    pub fn last_successful_time(&self) -> f64 {
        self.time
    }

    // ---- FMU state ----

    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            phase: self.phase,
            time: self.time,
            last_step: self.last_step,
            inputs_dirty: self.inputs_dirty,
            values: self.values.clone(),
            model: self.model.clone(),
        }
    }

    pub fn restore(&mut self, s: &Snapshot<M>) {
        self.phase = s.phase;
        self.time = s.time;
        self.last_step = s.last_step;
        self.inputs_dirty = s.inputs_dirty;
        self.values.clone_from(&s.values);
        self.model.clone_from(&s.model);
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
        Ok(Snapshot { phase, time: head[1], last_step: head[2], inputs_dirty: head[3] != 0.0, values, model })
    }
}
