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
    kind: crate::fmi::meta::DeviceKind::Element,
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

/// A model with a deferred output: `E_stored = q²`, computed only when read; `E_abs`
/// counts the computations (a `Cell`: the count is this test's probe, not state), and
/// `E_stored` turns NaN beyond q = 10.
#[derive(Clone)]
struct Deferred {
    q: f64,
    computed: std::cell::Cell<f64>,
}

static DEFERRED_META: ModelMeta =
    ModelMeta { model_identifier: "Deferred", model_name: "Deferred", description: "a deferred output", ..META };

impl CouplingModel for Deferred {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&DEFERRED_META];
        &VARIANTS
    }
    fn new(_: &[f64]) -> Result<Self, String> {
        Ok(Deferred { q: 0.0, computed: Default::default() })
    }
    fn max_substep(&self) -> f64 {
        1.0
    }
    fn substep(&mut self, inputs: &[f64], _: f64) {
        self.q = inputs[0];
    }
    fn write_outputs(&self, values: &mut [f64]) {
        values[crate::coupling::S] = self.q;
    }
    const DEFERRED_OUTPUTS: &'static [usize] = &[crate::coupling::E_ABS, crate::coupling::E_STORED];
    fn write_deferred_outputs(&self, values: &mut [f64]) {
        self.computed.set(self.computed.get() + 1.0);
        values[crate::coupling::E_ABS] = self.computed.get();
        values[crate::coupling::E_STORED] = if self.q > 10.0 { f64::NAN } else { self.q * self.q };
    }
    fn save_state(&self) -> Vec<f64> {
        vec![self.q]
    }
    fn load_state(&mut self, s: &[f64]) -> Result<(), String> {
        self.q = s[0];
        Ok(())
    }
    fn failure(&self) -> Option<String> {
        (self.q > 50.0).then(|| "q beyond 50".to_string())
    }
}

#[test]
fn deferred_outputs_are_computed_when_read_from_the_state_read() {
    use crate::coupling::{E_ABS, E_STORED, Q, S, V};
    let guid = std::ffi::CString::new(DEFERRED_META.guid()).unwrap();
    // SAFETY: valid C strings, NULL callbacks (no logger), arrays as long as the counts
    // passed, a component used once.
    unsafe {
        let c = instantiate::<Deferred>(c"d".as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), std::ptr::null(), 0, 0);
        assert!(!c.is_null());
        assert_eq!(enter_initialization_mode::<Deferred>(c), OK);
        assert_eq!(exit_initialization_mode::<Deferred>(c), OK);
        let get = |vrs: &[u32]| {
            let mut out = vec![0.0; vrs.len()];
            let status = get_real::<Deferred>(c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr());
            (status, out)
        };
        let vrs = |v: &[usize]| v.iter().map(|&i| i as u32).collect::<Vec<u32>>();
        let step = |q: f64, t: f64| {
            let (vr, x) = (vrs(&[Q, V]), [q, 0.0]);
            assert_eq!(set_real::<Deferred>(c, vr.as_ptr(), 2, x.as_ptr()), OK);
            assert_eq!(do_step::<Deferred>(c, t, 1.0, 0), OK);
        };
        step(2.0, 0.0);
        // The force alone: nothing deferred computed.
        assert_eq!(get(&vrs(&[S])), (OK, vec![2.0]));
        // A deferred output: computed once, from the state reached, and kept.
        assert_eq!(get(&vrs(&[E_STORED, E_ABS])), (OK, vec![4.0, 1.0]));
        assert_eq!(get(&vrs(&[E_ABS, S])), (OK, vec![1.0, 2.0]));
        step(3.0, 1.0);
        assert_eq!(get(&vrs(&[S])), (OK, vec![3.0]));
        assert_eq!(get(&vrs(&[E_STORED, E_ABS])), (OK, vec![9.0, 2.0]));
        // Inputs set since the step: the preview's deferred outputs, at the new input.
        let (vr, x) = (vrs(&[Q]), [5.0]);
        assert_eq!(set_real::<Deferred>(c, vr.as_ptr(), 1, x.as_ptr()), OK);
        assert_eq!(get(&vrs(&[S])), (OK, vec![5.0]));
        assert_eq!(get(&vrs(&[E_STORED, E_ABS])), (OK, vec![25.0, 3.0]));
        assert_eq!(get(&vrs(&[E_ABS])), (OK, vec![3.0]));
        // A restored state recomputes them from that state.
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        step(4.0, 2.0);
        assert_eq!(get_fmu_state::<Deferred>(c, &mut state), OK);
        step(6.0, 3.0);
        assert_eq!(get(&vrs(&[E_STORED])), (OK, vec![36.0]));
        assert_eq!(set_fmu_state::<Deferred>(c, state), OK);
        assert_eq!(get(&vrs(&[E_STORED])), (OK, vec![16.0]));
        assert_eq!(free_fmu_state::<Deferred>(c, &mut state), OK);
        // A deferred output that is not finite: the read is an error, the step was not.
        step(11.0, 3.0);
        assert_eq!(get(&vrs(&[S])), (OK, vec![11.0]));
        assert_eq!(get(&vrs(&[E_STORED])).0, ERROR);
        // A step that fails inside the model: its deferred outputs are refused (they would
        // be of neither point) until a state is set.
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(get_fmu_state::<Deferred>(c, &mut state), OK);
        let (vr, x) = (vrs(&[Q, V]), [60.0, 0.0]);
        assert_eq!(set_real::<Deferred>(c, vr.as_ptr(), 2, x.as_ptr()), OK);
        assert_eq!(do_step::<Deferred>(c, 4.0, 1.0, 0), ERROR);
        assert_eq!(get(&vrs(&[E_STORED])).0, ERROR);
        assert_eq!(set_fmu_state::<Deferred>(c, state), OK);
        step(5.0, 4.0);
        assert_eq!(get(&vrs(&[E_STORED])), (OK, vec![25.0]));
        assert_eq!(free_fmu_state::<Deferred>(c, &mut state), OK);
        free_instance::<Deferred>(c);
    }
}
