//! A compression-only gear in a yoke: one mechanism that makes every single-acting
//! gear model (the gas, hydro-gas, approximated and spool gears, which resist only
//! `q < 0`) a draft gear that acts alike in draft and buff, `S(−q) = −S(q)`.
//!
//! A car's draft gear sits between two followers in the yoke: in buff the coupler
//! pushes the front follower back, in draft the yoke pulls the rear follower forward;
//! either way the gear is compressed by `|q|` ((9.9)'s sign q and (9.28)'s sign ε say
//! the same). A gear that has not yet returned when the coupling reverses simply lies
//! loose between its followers: the model's own "the coupling has come apart" branch,
//! entered from the other side. So the wrapped model keeps one state (one gear, one gas)
//! and is driven by the mirror of the inputs whenever `q > 0`.
//!
//! A sub-step whose straight path crosses `q = 0` is split there, so the gear is driven
//! along `−|q|` exactly (it reaches its free position and leaves it again) rather than
//! along a chord. The other inputs (the rate, a car's acceleration along the axis) are
//! mirrored with `q`: a draft event is the mirror image of a buff event.
//!
//! The integer parameter `arrangement` chooses: 0 the yoke (the default of every draft
//! gear), 1 compression only (a side buffer, or a member acting one way).

use crate::coupling;
use crate::fmi::meta::{ModelMeta, Variable};
use crate::fmi::{CouplingModel, Event};

/// `arrangement` for a draft gear: the yoke by default.
pub const ARRANGEMENT: Variable = Variable::integer_parameter(
    "arrangement",
    0,
    0,
    1,
    "0: draft gear in a yoke, compressed by |q| in draft (q > 0) and buff (q < 0) alike, S(-q) = -S(q); 1: compression only (a side buffer): no force for q > 0",
);

/// `arrangement` for a member that acts one way unless told otherwise.
pub const ARRANGEMENT_ONE_WAY: Variable = Variable::integer_parameter(
    "arrangement",
    1,
    0,
    1,
    "0: in a yoke, compressed by |q| in tension (q > 0) and compression (q < 0) alike, S(-q) = -S(q); 1: compression only: no force for q > 0",
);

/// A single-acting model `M` in a yoke (or, by `arrangement`, left single-acting).
#[derive(Clone, Debug)]
pub struct Yoke<M> {
    inner: M,
    /// Both directions (the yoke) or compression only.
    both: bool,
    /// The inputs of the last sub-step as the host gave them (not mirrored).
    last: Vec<f64>,
}

impl<M> Yoke<M> {
    /// −1 where the inputs `q` must be mirrored for the single-acting model, else 1.
    fn factor(&self, q: f64) -> f64 {
        mirror(self.both, q)
    }

    fn mirrored(&self, inputs: &[f64]) -> Vec<f64> {
        let f = self.factor(inputs[0]);
        inputs.iter().map(|x| f * x).collect()
    }
}

/// −1 where a yoke (`both`) mirrors the inputs at `q`, else 1.
fn mirror(both: bool, q: f64) -> f64 {
    if both && q > 0.0 {
        -1.0
    } else {
        1.0
    }
}

fn meta<M: CouplingModel>() -> &'static ModelMeta {
    M::variants()[0]
}

impl<M: CouplingModel + std::fmt::Debug> CouplingModel for Yoke<M> {
    fn variants() -> &'static [&'static ModelMeta] {
        M::variants()
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let m = meta::<M>();
        let both = m.vr("arrangement").is_none_or(|vr| values[vr as usize] == 0.0);
        let last: Vec<f64> = m.inputs().map(|i| values[i]).collect();
        let f = mirror(both, values[coupling::Q]);
        let mut start = values.to_vec();
        for i in m.inputs() {
            start[i] *= f;
        }
        Ok(Yoke { inner: M::new(&start)?, both, last })
    }

    fn max_substep(&self) -> f64 {
        self.inner.max_substep()
    }

    fn substep(&mut self, inputs: &[f64], dt: f64) {
        let (from, to) = (self.last[0], inputs[0]);
        if self.both && from * to < 0.0 {
            // The straight path passes q = 0: the gear reaches its free position there
            // and is compressed from the other side after it.
            let theta = from / (from - to);
            let mut mid: Vec<f64> = self.last.iter().zip(inputs).map(|(a, b)| a + theta * (b - a)).collect();
            mid[0] = 0.0;
            let f_old = self.factor(from);
            let first: Vec<f64> = mid.iter().map(|x| f_old * x).collect();
            self.inner.substep(&first, theta * dt);
            self.inner.substep(&self.mirrored(&mid), 0.0);
            self.inner.substep(&self.mirrored(inputs), (1.0 - theta) * dt);
        } else {
            self.inner.substep(&self.mirrored(inputs), dt);
        }
        self.last.copy_from_slice(inputs);
    }

    fn write_outputs(&self, values: &mut [f64]) {
        self.inner.write_outputs(values);
        values[coupling::S] *= self.factor(self.last[0]);
    }

    const DEFERRED_OUTPUTS: &'static [usize] = M::DEFERRED_OUTPUTS;

    fn write_deferred_outputs(&self, values: &mut [f64]) {
        self.inner.write_deferred_outputs(values);
    }

    fn save_state(&self) -> Vec<f64> {
        let mut s = self.inner.save_state();
        s.extend_from_slice(&self.last);
        s
    }

    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        let n = self.last.len();
        if state.len() < n {
            return Err(format!("state too short: {} values", state.len()));
        }
        let (inner, last) = state.split_at(state.len() - n);
        if last.iter().any(|x| !x.is_finite()) {
            return Err("state outside the model's domain (the last inputs are not finite)".into());
        }
        self.inner.load_state(inner)?;
        self.last.copy_from_slice(last);
        Ok(())
    }

    fn take_events(&mut self) -> Vec<Event> {
        self.inner.take_events()
    }

    fn failure(&self) -> Option<String> {
        self.inner.failure()
    }
}
