//! One FMU instance driven step by step: inputs q, v in, the coupling outputs out, every
//! status checked (an error ends the procedure with the FMU's messages), and optionally
//! every communication point recorded for the FMI Cross-Check files.

use crate::import::Slave;

use super::{Device, Table};

/// The outputs after one step. Optional ones are NaN where the FMU lacks them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Coupling force S [N] (compression negative).
    pub s: f64,
    pub e_abs: f64,
    pub e_stored: f64,
    /// The gear's own stroke (`x_gear`) [m], NaN if the FMU has none.
    pub x_gear: f64,
    /// The first temperature output [K].
    pub temperature: f64,
}

pub struct Rig {
    slave: Slave,
    pub t: f64,
    vq: u32,
    vv: u32,
    vs: u32,
    /// (vr, index in Sample) of the optional outputs read every step.
    optional: Vec<(u32, usize)>,
    record: Option<(Table, Table)>,
    /// The inputs and size of the last step, for the recording's last row.
    last_step: (f64, f64, f64),
    pub last: Sample,
}

impl Rig {
    /// A fresh instance of `device` (its coupling interface checked).
    pub fn new(device: &Device, name: &str) -> Result<Rig, String> {
        Rig::from_slave(device, device.instance(name)?)
    }

    /// A rig around an instance of `device` made otherwise (start values set).
    pub fn from_slave(device: &Device, slave: Slave) -> Result<Rig, String> {
        let ([vq, vv, vs], _) = device.drive_interface()?;
        let mut optional = vec![];
        for (i, names) in [&["E_abs"][..], &["E_stored"], &["x_gear", "x_gear_1"]].iter().enumerate() {
            if let Some((v, _)) = device.output_of(names) {
                optional.push((v, i));
            }
        }
        if let Some((v, _)) = device.temperature() {
            optional.push((v, 3));
        }
        let mut rig = Rig {
            slave,
            t: 0.0,
            vq,
            vv,
            vs,
            optional,
            record: None,
            last_step: (0.0, 0.0, 0.0),
            last: Sample { s: 0.0, e_abs: f64::NAN, e_stored: f64::NAN, x_gear: f64::NAN, temperature: f64::NAN },
        };
        rig.last = rig.read()?;
        Ok(rig)
    }

    /// Reads only the force and the energies after each step from now on (a train has no
    /// use for the stroke and the temperature, and reads them millions of times).
    pub fn energies_only(mut self) -> Rig {
        self.optional.retain(|(_, i)| *i < 2);
        self
    }

    /// Records every step from now on: inputs (time, q, v) and outputs (time, S, …).
    pub fn record(&mut self) {
        let inputs = Table::new("inputs", &["time", "q", "v"]);
        let outputs = Table::new("outputs", &["time", "S", "E_abs", "E_stored"]);
        self.record = Some((inputs, outputs));
    }

    /// The recorded (inputs, outputs), as the FMI Cross-Check rules lay them out: one
    /// row per communication point from the first (StartTime) to the last (StopTime),
    /// the same time points in both. The outputs of StartTime are those at the first
    /// inputs, every later point's those right after the step that ends there (as
    /// fmpy's `simulate_fmu` samples them).
    pub fn recorded(&mut self) -> Option<(Table, Table)> {
        let (mut inputs, outputs) = self.record.take()?;
        if !inputs.rows.is_empty() {
            let (q, v, h) = self.last_step;
            inputs.rows.push(vec![self.t, q + v * h, v]);
        }
        Some((inputs, outputs))
    }

    fn read(&mut self) -> Result<Sample, String> {
        let mut vrs = vec![self.vs];
        vrs.extend(self.optional.iter().map(|o| o.0));
        let (st, out) = self.slave.get_real(&vrs)?;
        self.slave.check(st, "fmi2GetReal")?;
        let mut extra = [f64::NAN; 4];
        for (k, (_, i)) in self.optional.iter().enumerate() {
            extra[*i] = out[k + 1];
        }
        Ok(Sample { s: out[0], e_abs: extra[0], e_stored: extra[1], x_gear: extra[2], temperature: extra[3] })
    }

    /// Sets q (at the start of the step) and v, steps by h, reads the outputs.
    pub fn step(&mut self, q: f64, v: f64, h: f64) -> Result<Sample, String> {
        if let Some((inputs, _)) = &mut self.record {
            inputs.rows.push(vec![self.t, q, v]);
        }
        let st = self.slave.set_real(&[self.vq, self.vv], &[q, v])?;
        self.slave.check(st, "fmi2SetReal")?;
        if self.record.as_ref().is_some_and(|(_, outputs)| outputs.rows.is_empty()) {
            // StartTime's row: the outputs at the first inputs (reading changes nothing).
            let l = self.read()?;
            if let Some((_, outputs)) = &mut self.record {
                outputs.rows.push(vec![self.t, l.s, l.e_abs, l.e_stored]);
            }
        }
        let st = self.slave.do_step(self.t, h)?;
        if st > crate::fmi::log::Status::Warning {
            // The message is made only when it is needed (a train makes millions of steps).
            self.slave.check(st, &format!("fmi2DoStep at t = {} s", self.t))?;
        }
        self.t += h;
        self.last_step = (q, v, h);
        self.last = self.read()?;
        if let Some((_, outputs)) = &mut self.record {
            let l = self.last;
            outputs.rows.push(vec![self.t, l.s, l.e_abs, l.e_stored]);
        }
        Ok(self.last)
    }

    /// Brings the coupling from input `q` back to its free position, q = 0, at a steady
    /// rate over `time`, then leaves it as long at rest (steps of `h`).
    pub fn return_to_rest(&mut self, q: f64, time: f64, h: f64) -> Result<(), String> {
        let n = (time / h).ceil().max(1.0) as usize;
        let v = -q / (n as f64 * h);
        for k in 0..n {
            self.step(q + v * k as f64 * h, v, h)?;
        }
        for _ in 0..n {
            self.step(0.0, 0.0, h)?;
        }
        Ok(())
    }

    /// Rests at q = 0 for `time` [s] (steps of at most 1 s): the specimen between tests,
    /// cooling as the model cools at rest.
    pub fn rest(&mut self, time: f64) -> Result<(), String> {
        let mut left = time;
        while left > 0.0 {
            let h = left.min(1.0);
            self.step(0.0, 0.0, h)?;
            left -= h;
        }
        Ok(())
    }

    /// The instance's state now (FMU state, time, last outputs), to come back to.
    pub fn snapshot(&mut self) -> Result<Snapshot, String> {
        let (st, state) = self.slave.get_state(None)?;
        self.slave.check(st, "fmi2GetFMUstate")?;
        Ok(Snapshot { state, t: self.t, last: self.last })
    }

    /// Puts the instance back to a [`Rig::snapshot`] (the recording, if any, goes on).
    pub fn restore(&mut self, snap: &Snapshot) -> Result<(), String> {
        let st = self.slave.set_state(&snap.state)?;
        self.slave.check(st, "fmi2SetFMUstate")?;
        (self.t, self.last) = (snap.t, snap.last);
        Ok(())
    }

    /// The instance's state as bytes (`fmi2SerializeFMUstate`) and its time: a specimen
    /// another instance (or another tool, through fmpy) can start from.
    pub fn saved(&mut self) -> Result<SavedState, String> {
        let snap = self.snapshot()?;
        let (st, bytes) = self.slave.serialize(&snap.state)?;
        self.slave.check(st, "fmi2SerializeFMUstate")?;
        let t = snap.t;
        self.forget(snap)?;
        Ok(SavedState { bytes, t })
    }

    /// Puts this instance into a [`Rig::saved`] state (of an instance of the same FMU).
    pub fn start_from(&mut self, saved: &SavedState) -> Result<(), String> {
        let (st, state) = self.slave.deserialize(&saved.bytes)?;
        self.slave.check(st, "fmi2DeSerializeFMUstate")?;
        let state = state.ok_or("fmi2DeSerializeFMUstate gave no state")?;
        let st = self.slave.set_state(&state)?;
        self.slave.check(st, "fmi2SetFMUstate")?;
        let st = self.slave.free_state(state)?;
        self.slave.check(st, "fmi2FreeFMUstate")?;
        self.t = saved.t;
        self.last = self.read()?;
        Ok(())
    }

    /// Frees a snapshot's FMU state.
    pub fn forget(&mut self, snap: Snapshot) -> Result<(), String> {
        let st = self.slave.free_state(snap.state)?;
        self.slave.check(st, "fmi2FreeFMUstate")
    }

    /// The gear stroke after the last step: the FMU's `x_gear` where it has one, else
    /// the coupling compression −q.
    pub fn stroke(&self, q: f64) -> f64 {
        if self.last.x_gear.is_nan() {
            -q
        } else {
            self.last.x_gear
        }
    }
}

/// An instance's state as `fmi2SerializeFMUstate` bytes, and the time it was at.
#[derive(Clone, Debug, PartialEq)]
pub struct SavedState {
    pub bytes: Vec<u8>,
    pub t: f64,
}

/// A rig's instance state, time and last outputs.
pub struct Snapshot {
    state: crate::import::State,
    t: f64,
    last: Sample,
}

/// A body of mass `m` carried by the FMU under its weight `weight` [N], moving along the
/// FMU's axis with z downwards (a compression: q = −z), the FMU's force S (negative in
/// compression) acting on it: the drop tests' master, one velocity Verlet step at a
/// time. A damper to ground (`damper` [N·s/m], 0: none) takes its first half kick
/// explicitly and its second implicitly (it is linear in the rate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Carried {
    pub m: f64,
    pub weight: f64,
    /// Displacement z [m], its rate [m/s], and the FMU's force S [N] after the last step.
    pub z: f64,
    pub zd: f64,
    pub s: f64,
}

impl Carried {
    pub fn step(&mut self, rig: &mut Rig, h: f64, damper: f64) -> Result<Sample, String> {
        let c = damper / self.m;
        let half = self.zd + (self.weight + self.s) / self.m * (0.5 * h) - c * self.zd * (0.5 * h);
        let out = rig.step(-self.z, -half, h)?;
        self.z += half * h;
        self.s = out.s;
        self.zd = (half + (self.weight + self.s) / self.m * (0.5 * h)) / (1.0 + 0.5 * h * c);
        Ok(out)
    }
}
