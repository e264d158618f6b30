//! Panic safety: a model that panics inside a step must not take the host down.
use super::*;
use crate::fmi::meta::{ModelDocs, ModelMeta, Variable};

#[derive(Clone)]
struct Panicky;

static VARS: [Variable; 7] = crate::coupling::INTERFACE;
static META: ModelMeta = ModelMeta {
    model_identifier: "Panicky",
    model_name: "Panicky",
    description: "panics in every step",
    variables: &VARS,
    units: &[],
    default_stop_time: 1.0,
    default_step_size: 1e-3,
    docs: ModelDocs { summary: "", source: "", equations: &[], defaults: "", example: "", computed: None },
};

impl CouplingModel for Panicky {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&META];
        &VARIANTS
    }
    fn new(_: &[f64]) -> Result<Self, String> {
        Ok(Panicky)
    }
    fn max_substep(&self) -> f64 {
        1.0
    }
    fn substep(&mut self, _: &[f64], dt: f64) {
        if dt > 0.0 {
            panic!("deliberate panic in substep");
        }
    }
    fn write_outputs(&self, _: &mut [f64]) {}
    fn save_state(&self) -> Vec<f64> {
        vec![]
    }
    fn load_state(&mut self, _: &[f64]) -> Result<(), String> {
        Ok(())
    }
}

#[test]
fn a_panic_becomes_fatal_and_the_instance_can_still_be_freed() {
    let guid = std::ffi::CString::new(META.guid()).unwrap();
    // SAFETY: valid C strings, NULL callbacks (no logger), a component used once.
    unsafe {
        let c = instantiate::<Panicky>(c"p".as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 0);
        assert!(!c.is_null());
        assert_eq!(enter_initialization_mode::<Panicky>(c), OK);
        assert_eq!(exit_initialization_mode::<Panicky>(c), OK);
        assert_eq!(do_step::<Panicky>(c, 0.0, 1e-3, 0), FATAL);
        // Once fatal, everything but fmi2FreeInstance answers fmi2Fatal.
        assert_eq!(do_step::<Panicky>(c, 0.0, 1e-3, 0), FATAL);
        assert_eq!(reset::<Panicky>(c), FATAL);
        free_instance::<Panicky>(c);
        // NULL components are refused, not dereferenced.
        assert_eq!(do_step::<Panicky>(std::ptr::null_mut(), 0.0, 1e-3, 0), ERROR);
    }
}

/// A model whose force turns NaN once it has stepped: the step must end in fmi2Error
/// naming the output, never hand the host a NaN.
#[derive(Clone)]
struct Nan(bool);

static NAN_META: ModelMeta = ModelMeta { model_identifier: "Nan", model_name: "Nan", description: "outputs NaN after a step", ..META };

impl CouplingModel for Nan {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&NAN_META];
        &VARIANTS
    }
    fn new(_: &[f64]) -> Result<Self, String> {
        Ok(Nan(false))
    }
    fn max_substep(&self) -> f64 {
        1.0
    }
    fn substep(&mut self, _: &[f64], dt: f64) {
        self.0 |= dt > 0.0;
    }
    fn write_outputs(&self, values: &mut [f64]) {
        values[crate::coupling::S] = if self.0 { f64::NAN } else { 0.0 };
    }
    fn save_state(&self) -> Vec<f64> {
        vec![]
    }
    fn load_state(&mut self, _: &[f64]) -> Result<(), String> {
        Ok(())
    }
}

#[test]
fn a_non_finite_output_is_an_error() {
    let guid = std::ffi::CString::new(NAN_META.guid()).unwrap();
    // SAFETY: valid C strings, NULL callbacks (no logger), a component used once.
    unsafe {
        let c = instantiate::<Nan>(c"n".as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 0);
        assert!(!c.is_null());
        assert_eq!(enter_initialization_mode::<Nan>(c), OK);
        assert_eq!(exit_initialization_mode::<Nan>(c), OK);
        assert_eq!(do_step::<Nan>(c, 0.0, 1e-3, 0), ERROR);
        free_instance::<Nan>(c);
    }
}
