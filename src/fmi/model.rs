//! The contract between a physics model and the generic FMI 2.0 layer.

use super::meta::ModelMeta;

/// A coupling model as the FMI layer sees it. Implementations are plain Rust: no FFI,
/// no globals, no knowledge of FMI call sequences.
///
/// `values` is the instance's value table indexed by value reference
/// ([`ModelMeta::variables`] order): parameters and inputs are read from it, outputs
/// are written into it.
pub trait CouplingModel: Clone + Send + 'static {
    /// Every variant this binary serves: the same variables with other start values
    /// and documentation (catalogue presets). `fmi2Instantiate` picks one by GUID.
    fn variants() -> &'static [&'static ModelMeta];

    /// Builds the model from the parameter values and the inputs at the start time.
    /// The layer has already checked every value against its declared `min`/`max`;
    /// this checks the relations between parameters. The error names the parameter,
    /// its value and the allowed range.
    fn new(values: &[f64]) -> Result<Self, String>;

    /// Upper bound of an internal integration sub-step [s].
    fn max_substep(&self) -> f64;

    /// Moves the model from its current inputs to `inputs` (values in input
    /// declaration order) over `dt` seconds, along a straight line. `dt == 0` is an
    /// instantaneous displacement: rate-dependent forces take no part in it.
    fn substep(&mut self, inputs: &[f64], dt: f64);

    /// Writes the outputs into the value table (all but [`CouplingModel::DEFERRED_OUTPUTS`]).
    fn write_outputs(&self, values: &mut [f64]);

    /// Value references of outputs too costly to compute at every communication point
    /// (a real gas's returnable work, integrated along its isentrope): the layer has
    /// [`CouplingModel::write_deferred_outputs`] write them from the same state only when
    /// a host reads one of them, so a host that reads the force alone does not pay for them.
    const DEFERRED_OUTPUTS: &'static [usize] = &[];

    /// Writes the outputs of [`CouplingModel::DEFERRED_OUTPUTS`] into the value table.
    fn write_deferred_outputs(&self, _values: &mut [f64]) {}

    /// The internal state as plain numbers (for FMU-state serialization).
    fn save_state(&self) -> Vec<f64>;

    /// Restores a state saved by [`CouplingModel::save_state`] of a model built from the
    /// same parameters. Rejects a vector of the wrong length or with impossible values.
    fn load_state(&mut self, state: &[f64]) -> Result<(), String>;

    /// Discrete events since the last call (e.g. branch changes): logged under
    /// `logEvents`, or under `logStatusWarning` for warnings.
    fn take_events(&mut self) -> Vec<Event> {
        Vec::new()
    }

    /// A state the model cannot go on from (e.g. a gas chamber compressed to its
    /// co-volume): `fmi2DoStep` returns fmi2Error with this message.
    fn failure(&self) -> Option<String> {
        None
    }
}

/// A discrete event of a model, for the log.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// Something the user should know (logged as a warning), not just a branch change.
    pub warning: bool,
    pub text: String,
}

impl Event {
    pub fn info(text: String) -> Event {
        Event { warning: false, text }
    }
    pub fn warning(text: String) -> Event {
        Event { warning: true, text }
    }
}
