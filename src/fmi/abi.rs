//! The FMI 2.0 C ABI, generic over the model. Each function converts the C arguments,
//! calls the safe [`Instance`] method inside `catch_unwind`, and turns failures into an
//! FMI status plus a log line. [`crate::export_fmu!`] instantiates these for one model
//! under the 34 exported `fmi2…` names.

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_sys::fmi2::*;

use super::instance::{Failure, Instance, Outcome, Phase, Snapshot};
use super::log::{Category, Logger, Status};
use super::meta::VarType;
use super::model::CouplingModel;
use super::uri::file_uri_to_path;

const OK: fmi2Status = fmi2Status_fmi2OK;
const ERROR: fmi2Status = fmi2Status_fmi2Error;
const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f` on the instance behind `c`: no panic escapes, every failure is logged.
///
/// # Safety
/// `c` must be NULL or a component returned by [`instantiate`] for the same model and
/// not yet freed, and no other call may use it at the same time (FMI host contract).
pub unsafe fn call<M: CouplingModel>(c: fmi2Component, function: &str, f: impl FnOnce(&mut Instance<M>) -> Outcome<()>) -> fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    let ptr = c as *mut Instance<M>;
    let result = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per this function's contract `ptr` is a live, exclusively used instance.
        let inst = unsafe { &mut *ptr };
        if inst.phase() == Phase::Fatal {
            inst.logger.log(Status::Fatal, Category::Error, &format!("{function}: the instance is in the fatal state"));
            return Some(FATAL);
        }
        if inst.logger.enabled(Category::Calls) {
            inst.logger.log(Status::Ok, Category::Calls, &format!("{function} (state {:?}, t = {})", inst.phase(), inst.time()));
        }
        match f(inst) {
            Ok(()) => Some(OK),
            Err(e) => Some(inst.fail(function, e).to_fmi()),
        }
    }));
    match result {
        Ok(Some(s)) => s,
        Ok(None) => ERROR,
        Err(p) => {
            let msg = format!("internal panic ({}); the instance can only be freed", panic_text(&*p));
            // A second panic here (e.g. inside the host's logger) must not escape either.
            let _ = catch_unwind(AssertUnwindSafe(|| {
                // SAFETY: as above; the closure that panicked no longer holds a borrow.
                let inst = unsafe { &mut *ptr };
                inst.fail(function, Failure { status: Status::Fatal, message: msg });
            }));
            FATAL
        }
    }
}

/// Reads a C string argument, NULL-safe.
///
/// # Safety
/// `s` must be NULL or a NUL-terminated string valid for the duration of the call.
unsafe fn text(s: fmi2String) -> Option<String> {
    // SAFETY: per contract.
    (!s.is_null()).then(|| unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned())
}

/// Views a C array argument, accepting NULL when it is empty.
///
/// # Safety
/// `p` must be NULL or point to `n` valid, initialized elements.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Outcome<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Failure { status: Status::Error, message: format!("NULL array for {n} values") });
    }
    // SAFETY: non-null and, per contract, valid for `n` elements.
    Ok(unsafe { std::slice::from_raw_parts(p, n) })
}

/// # Safety
/// As [`slice`], for writing.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Outcome<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Failure { status: Status::Error, message: format!("NULL array for {n} values") });
    }
    // SAFETY: non-null and, per contract, valid and exclusive for `n` elements.
    Ok(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

fn unsupported<T>(what: &str) -> Outcome<T> {
    Err(Failure { status: Status::Error, message: format!("not supported: {what}") })
}

pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// # Safety
/// The arguments must satisfy `fmi2Instantiate`'s contract (valid C strings or NULL,
/// `functions` NULL or pointing to a valid struct for the duration of the call).
pub unsafe fn instantiate<M: CouplingModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let made = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per contract; the struct is copied, not kept.
        let (callback, env) = match unsafe { functions.as_ref() } {
            Some(f) => (f.logger, f.componentEnvironment),
            None => (None, std::ptr::null_mut()),
        };
        // SAFETY: per contract.
        let name = unsafe { text(instance_name) }.unwrap_or_default();
        let logger = Logger::new(callback, env, &name, logging_on != 0);
        let fail = |msg: String| {
            logger.log(Status::Error, Category::Error, &format!("fmi2Instantiate: {msg}"));
            None
        };
        if name.is_empty() {
            return fail("instanceName is NULL or empty".into());
        }
        // SAFETY: per contract.
        let given = unsafe { text(guid) }.unwrap_or_default();
        // One binary may serve several variants (presets): the GUID says which.
        let Some(meta) = M::variants().iter().copied().find(|m| m.guid() == given) else {
            let known: Vec<String> = M::variants().iter().map(|m| format!("{} {}", m.model_identifier, m.guid())).collect();
            return fail(format!("fmuGUID {given} does not match this binary ({})", known.join(", ")));
        };
        if fmu_type != fmi2Type_fmi2CoSimulation {
            return fail(format!("{} supports Co-Simulation only (fmuType = {fmu_type})", meta.model_identifier));
        }
        // SAFETY: per contract.
        let resource_dir = match unsafe { text(resource_location) } {
            None => None,
            Some(uri) => match file_uri_to_path(&uri) {
                Ok(p) => Some(p),
                Err(e) => {
                    logger.log(Status::Warning, Category::Warning, &format!("fmi2Instantiate: {e}; resources unused"));
                    None
                }
            },
        };
        Some(Box::new(Instance::<M>::new(meta, logger, resource_dir)))
    }));
    match made {
        Ok(Some(b)) => Box::into_raw(b) as fmi2Component,
        _ => std::ptr::null_mut(),
    }
}

/// # Safety
/// `c` must be NULL or a live component of this model; it is invalid afterwards.
pub unsafe fn free_instance<M: CouplingModel>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `c` came from Box::into_raw in `instantiate` and is freed exactly once.
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    }));
}

/// # Safety
/// See [`call`]; `categories` must hold `n` valid C strings.
pub unsafe fn set_debug_logging<M: CouplingModel>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2SetDebugLogging", |i| {
            let cats = slice(categories, n)?;
            let names: Vec<String> = cats.iter().map(|&s| text(s).unwrap_or_default()).collect();
            i.logger.set(on != 0, &names).map_err(|message| Failure { status: Status::Error, message })
        })
    }
}

/// # Safety
/// See [`call`].
pub unsafe fn setup_experiment<M: CouplingModel>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    // SAFETY: per contract.
    unsafe { call::<M>(c, "fmi2SetupExperiment", |i| i.setup_experiment(start, (stop_defined != 0).then_some(stop))) }
}

/// # Safety
/// See [`call`].
pub unsafe fn enter_initialization_mode<M: CouplingModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: per contract.
    unsafe { call::<M>(c, "fmi2EnterInitializationMode", |i| i.enter_initialization()) }
}

/// # Safety
/// See [`call`].
pub unsafe fn exit_initialization_mode<M: CouplingModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: per contract.
    unsafe { call::<M>(c, "fmi2ExitInitializationMode", |i| i.exit_initialization()) }
}

/// # Safety
/// See [`call`].
pub unsafe fn terminate<M: CouplingModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: per contract.
    unsafe { call::<M>(c, "fmi2Terminate", |i| i.terminate()) }
}

/// # Safety
/// See [`call`].
pub unsafe fn reset<M: CouplingModel>(c: fmi2Component) -> fmi2Status {
    // SAFETY: per contract.
    unsafe { call::<M>(c, "fmi2Reset", |i| i.reset()) }
}

/// # Safety
/// See [`call`]; the arrays must hold `n` elements.
pub unsafe fn get_real<M: CouplingModel>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2GetReal", |i| {
            let (vr, out) = (slice(vr, n)?, slice_mut(value, n)?);
            i.get("fmi2GetReal", vr, VarType::Real, out)
        })
    }
}

/// # Safety
/// See [`call`]; the arrays must hold `n` elements.
pub unsafe fn get_integer<M: CouplingModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2GetInteger", |i| {
            let (vr, out) = (slice(vr, n)?, slice_mut(value, n)?);
            let mut tmp = vec![0.0; n];
            i.get("fmi2GetInteger", vr, VarType::Integer, &mut tmp)?;
            for (o, t) in out.iter_mut().zip(tmp) {
                *o = t as fmi2Integer;
            }
            Ok(())
        })
    }
}

/// # Safety
/// See [`call`]; the arrays must hold `n` elements.
pub unsafe fn set_real<M: CouplingModel>(c: fmi2Component, vr: *const fmi2ValueReference, n: usize, value: *const fmi2Real) -> fmi2Status {
    // SAFETY: per contract.
    unsafe { call::<M>(c, "fmi2SetReal", |i| i.set("fmi2SetReal", slice(vr, n)?, VarType::Real, slice(value, n)?)) }
}

/// # Safety
/// See [`call`]; the arrays must hold `n` elements.
pub unsafe fn set_integer<M: CouplingModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    n: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2SetInteger", |i| {
            let vals: Vec<f64> = slice(value, n)?.iter().map(|&x| x as f64).collect();
            i.set("fmi2SetInteger", slice(vr, n)?, VarType::Integer, &vals)
        })
    }
}

/// Boolean and String variables: none of our models has any, so only empty calls succeed.
///
/// # Safety
/// See [`call`]; `vr` must hold `n` elements.
pub unsafe fn no_variables_of_type<M: CouplingModel>(
    c: fmi2Component,
    function: &'static str,
    vr: *const fmi2ValueReference,
    n: usize,
) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, function, |i| match slice(vr, n)?.first() {
            None => Ok(()),
            Some(v) => Err(Failure {
                status: Status::Error,
                message: format!("value reference {v}: {} has no variables of this type", i.meta.model_identifier),
            }),
        })
    }
}

/// # Safety
/// See [`call`]; `state` must be a valid pointer to an FMU-state handle (NULL or ours).
pub unsafe fn get_fmu_state<M: CouplingModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2GetFMUstate", |i| {
            let slot = state.as_mut().ok_or_else(|| Failure { status: Status::Error, message: "FMUstate pointer is NULL".into() })?;
            let snap = i.snapshot();
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(snap)) as fmi2FMUstate;
            } else {
                // Reuse the host's earlier state instead of leaking it.
                *(*slot as *mut Snapshot<M>) = snap;
            }
            Ok(())
        })
    }
}

/// # Safety
/// See [`call`]; `state` must be NULL or a state made by this model's `fmi2GetFMUstate`.
pub unsafe fn set_fmu_state<M: CouplingModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2SetFMUstate", |i| {
            let s = (state as *const Snapshot<M>)
                .as_ref()
                .ok_or_else(|| Failure { status: Status::Error, message: "FMUstate is NULL".into() })?;
            i.require("fmi2SetFMUstate", &[Phase::Instantiated, Phase::InitializationMode, Phase::StepComplete, Phase::Terminated])?;
            i.restore(s)
        })
    }
}

/// # Safety
/// See [`call`]; `state` must point to NULL or to a state made by this model.
pub unsafe fn free_fmu_state<M: CouplingModel>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2FreeFMUstate", |_| {
            if let Some(slot) = state.as_mut() {
                if !slot.is_null() {
                    drop(Box::from_raw(*slot as *mut Snapshot<M>));
                    *slot = std::ptr::null_mut();
                }
            }
            Ok(())
        })
    }
}

/// # Safety
/// See [`call`]; `state` must be a state made by this model, `size` a valid pointer.
pub unsafe fn serialized_size<M: CouplingModel>(c: fmi2Component, state: fmi2FMUstate, size: *mut usize) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2SerializedFMUstateSize", |i| {
            let s = (state as *const Snapshot<M>)
                .as_ref()
                .ok_or_else(|| Failure { status: Status::Error, message: "FMUstate is NULL".into() })?;
            let out = size.as_mut().ok_or_else(|| Failure { status: Status::Error, message: "size pointer is NULL".into() })?;
            *out = i.serialize(s).len();
            Ok(())
        })
    }
}

/// # Safety
/// See [`call`]; `buffer` must hold `size` bytes.
pub unsafe fn serialize<M: CouplingModel>(c: fmi2Component, state: fmi2FMUstate, buffer: *mut fmi2Byte, size: usize) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2SerializeFMUstate", |i| {
            let s = (state as *const Snapshot<M>)
                .as_ref()
                .ok_or_else(|| Failure { status: Status::Error, message: "FMUstate is NULL".into() })?;
            let bytes = i.serialize(s);
            if size < bytes.len() {
                return Err(Failure { status: Status::Error, message: format!("buffer of {size} bytes, the state needs {}", bytes.len()) });
            }
            let out = slice_mut(buffer as *mut u8, bytes.len())?;
            out.copy_from_slice(&bytes);
            Ok(())
        })
    }
}

/// # Safety
/// See [`call`]; `buffer` must hold `size` bytes, `state` must be a valid handle pointer.
pub unsafe fn deserialize<M: CouplingModel>(
    c: fmi2Component,
    buffer: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2DeSerializeFMUstate", |i| {
            let bytes = slice(buffer as *const u8, size)?;
            let snap = i.deserialize(bytes)?;
            let slot = state.as_mut().ok_or_else(|| Failure { status: Status::Error, message: "FMUstate pointer is NULL".into() })?;
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(snap)) as fmi2FMUstate;
            } else {
                *(*slot as *mut Snapshot<M>) = snap;
            }
            Ok(())
        })
    }
}

/// # Safety
/// See [`call`].
pub unsafe fn do_step<M: CouplingModel>(c: fmi2Component, current: fmi2Real, h: fmi2Real, _no_set_prior: fmi2Boolean) -> fmi2Status {
    // SAFETY: per contract.
    unsafe { call::<M>(c, "fmi2DoStep", |i| i.do_step(current, h)) }
}

/// A function the FMU declares it does not provide (capability flag false).
///
/// # Safety
/// See [`call`].
pub unsafe fn not_provided<M: CouplingModel>(c: fmi2Component, function: &'static str, why: &'static str) -> fmi2Status {
    // SAFETY: per contract.
    unsafe { call::<M>(c, function, |_| unsupported(why)) }
}

/// # Safety
/// See [`call`]; `value` must be a valid pointer.
pub unsafe fn get_status<M: CouplingModel>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2GetStatus", |i| {
            i.require("fmi2GetStatus", &[Phase::StepComplete, Phase::Terminated])?;
            let out = value.as_mut().ok_or_else(|| Failure { status: Status::Error, message: "value pointer is NULL".into() })?;
            match kind {
                k if k == fmi2StatusKind_fmi2DoStepStatus => {
                    *out = OK;
                    Ok(())
                }
                _ => unsupported("fmi2GetStatus for this status kind (steps are never asynchronous)"),
            }
        })
    }
}

/// # Safety
/// See [`call`]; `value` must be a valid pointer.
pub unsafe fn get_real_status<M: CouplingModel>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2GetRealStatus", |i| {
            i.require("fmi2GetRealStatus", &[Phase::StepComplete, Phase::Terminated])?;
            let out = value.as_mut().ok_or_else(|| Failure { status: Status::Error, message: "value pointer is NULL".into() })?;
            match kind {
                k if k == fmi2StatusKind_fmi2LastSuccessfulTime => {
                    *out = i.last_successful_time();
                    Ok(())
                }
                _ => unsupported("fmi2GetRealStatus for this status kind"),
            }
        })
    }
}

/// # Safety
/// See [`call`]; `value` must be a valid pointer.
pub unsafe fn get_boolean_status<M: CouplingModel>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Boolean) -> fmi2Status {
    // SAFETY: per contract.
    unsafe {
        call::<M>(c, "fmi2GetBooleanStatus", |i| {
            i.require("fmi2GetBooleanStatus", &[Phase::StepComplete, Phase::Terminated])?;
            let out = value.as_mut().ok_or_else(|| Failure { status: Status::Error, message: "value pointer is NULL".into() })?;
            match kind {
                k if k == fmi2StatusKind_fmi2Terminated => {
                    *out = 0;
                    Ok(())
                }
                _ => unsupported("fmi2GetBooleanStatus for this status kind"),
            }
        })
    }
}

/// Outcome helper used by the macro for functions that never touch their arguments.
pub fn ok() -> Outcome<()> {
    Ok(())
}

#[cfg(test)]
#[path = "abi_tests.rs"]
mod tests;
