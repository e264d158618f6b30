//! A SpringDamper whose `fmi2DeSerializeFMUstate` quietly keeps the state it had:
//! everything else conforms. Shared with the test by `#[path]`, so
//! that both see the same metadata (and GUID).

use railfmu::fmi::meta::ModelMeta;
use railfmu::fmi::CouplingModel;
use railfmu::models::spring_damper::{self, SpringDamper};

pub static META: ModelMeta = ModelMeta {
    model_identifier: "BrokenState",
    model_name: "railfmu.tests.BrokenState",
    description: "A SpringDamper that does not restore its FMU state (a deliberately broken model)",
    variables: spring_damper::META.variables,
    units: railfmu::models::units::RAILWAY,
    default_stop_time: 1.0,
    default_step_size: 1e-3,
    kind: railfmu::fmi::meta::DeviceKind::Element,
    docs: spring_damper::META.docs,
};

#[derive(Clone, Debug)]
pub struct Forgetful {
    inner: SpringDamper,
}

impl CouplingModel for Forgetful {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&META];
        &VARIANTS
    }
    fn new(values: &[f64]) -> Result<Self, String> {
        Ok(Forgetful { inner: SpringDamper::new(values)? })
    }
    fn max_substep(&self) -> f64 {
        self.inner.max_substep()
    }
    fn substep(&mut self, inputs: &[f64], dt: f64) {
        self.inner.substep(inputs, dt)
    }
    fn write_outputs(&self, values: &mut [f64]) {
        self.inner.write_outputs(values)
    }
    fn save_state(&self) -> Vec<f64> {
        self.inner.save_state()
    }
    /// The defect: the state is checked but not taken.
    fn load_state(&mut self, state: &[f64]) -> Result<(), String> {
        let mut scratch = self.inner.clone();
        scratch.load_state(state)
    }
}
