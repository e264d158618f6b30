//! The C-ABI fuzz driver: decodes a byte string into a sequence of FMI 2.0 calls on up
//! to three instances of one model family, through the very functions that
//! `railfmu::export_fmu!` exports, and checks every answer.
//!
//! Used by the libFuzzer targets in `fuzz/fuzz_targets/` (nightly, `cargo fuzz`) and by
//! the bounded stable smoke run `tests/fuzz_smoke.rs` (which includes this file).
//!
//! What it asserts after every call: the status is a valid `fmi2Status`; `fmi2Fatal`
//! never happens (it means a panic inside the model); every `fmi2Error` on a live
//! instance was logged; after every successful `fmi2DoStep` and `fmi2GetReal` all Real
//! outputs are finite. No crash and no hang are libFuzzer's own checks (with
//! `-timeout`); the smoke run times every call.
//!
//! It never does what the FMI contract forbids a host (calls on a freed instance, a
//! freed FMU state, arrays shorter than their length): those are the host's bugs, not
//! the FMU's.

use std::cell::RefCell;
use std::ffi::{c_char, CString};
use std::time::{Duration, Instant};

use railfmu::fmi::abi;
use railfmu::fmi::meta::{Causality, ModelMeta, VarType};
use railfmu::fmi::CouplingModel;
use railfmu::fmi_sys::fmi2::*;

thread_local! {
    /// Messages the FMUs logged on this thread: (instance name, status, text).
    static LOGGED: RefCell<Vec<(String, log::Level, String)>> = const { RefCell::new(Vec::new()) };
}

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        LOGGED.with(|l| l.borrow_mut().push((r.target().to_string(), r.level(), r.args().to_string())));
    }
    fn flush(&self) {}
}

/// Routes the FMUs' logger (fmi-sys's C handler, which calls the `log` crate) here.
pub fn install_logger() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        log::set_logger(&Capture).expect("the fuzz driver owns the process's logger");
        log::set_max_level(log::LevelFilter::Trace);
    });
}

fn logged_count() -> usize {
    LOGGED.with(|l| l.borrow().len())
}

/// A cursor over the fuzz input; past its end every read gives zeros.
struct Input<'a> {
    data: &'a [u8],
    at: usize,
}

impl Input<'_> {
    fn done(&self) -> bool {
        self.at >= self.data.len()
    }
    fn u8(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    fn bytes(&mut self, n: usize) -> Vec<u8> {
        (0..n).map(|_| self.u8()).collect()
    }
    /// A real number: the values that break numerical code, or realistic ones.
    fn real(&mut self) -> f64 {
        match self.u8() % 16 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 1e300,
            4 => -1e300,
            5 => 5e-324,
            6 => -0.0,
            7 => 0.0,
            8 => f64::from_bits(u64::from_le_bytes(self.bytes(8).try_into().unwrap())),
            9 => 1e-3,
            10 => f64::MAX,
            11 => 1e9,
            _ => (self.u32() as i32 as f64) * 1e-9, // within ±2.1
        }
    }
    /// A value reference: valid, just out of range, 2³²−1 or any.
    fn vr(&mut self, n_vars: usize) -> u32 {
        match self.u8() % 8 {
            0 => n_vars as u32,
            1 => u32::MAX,
            2 => self.u32(),
            _ => self.u32() % n_vars as u32,
        }
    }
}

struct Slot {
    c: fmi2Component,
    meta: &'static ModelMeta,
    name: String,
    /// Instantiated with a logger (a host may pass no callbacks at all).
    logs: bool,
    states: Vec<fmi2FMUstate>,
    time: f64,
}

/// Everything one fuzz input made: freed at the end, states before instances.
struct World {
    slots: Vec<Option<Slot>>,
    buffers: Vec<Vec<u8>>,
    callbacks: Box<fmi2CallbackFunctions>,
    calls: u64,
}

/// Calls whose answer took longer than this (wall time) are reported as hangs. The FMU
/// bounds every call by its work (at most 1e6 sub-steps, about a second of computing for
/// the costliest model); the margin is for sanitizer builds on a loaded machine, where a
/// second of computing has been seen to take 18 s.
pub const CALL_LIMIT: Duration = Duration::from_secs(60);

/// With `RAILFMU_FUZZ_TRACE` set, the calls are printed (to replay a finding).
fn trace(what: &str) {
    if std::env::var_os("RAILFMU_FUZZ_TRACE").is_some() {
        eprintln!("  {what}");
    }
}

fn check_status(function: &str, status: fmi2Status) {
    assert!((0..=4).contains(&status), "{function} returned {status}, not an fmi2Status");
    assert_ne!(status, fmi2Status_fmi2Fatal, "{function} returned fmi2Fatal: a panic inside the model");
}

impl World {
    /// Runs one call on a live slot and checks its answer.
    fn checked(&mut self, slot: usize, function: &str, f: impl FnOnce(fmi2Component) -> fmi2Status) -> fmi2Status {
        let Some(s) = self.slots[slot].as_ref() else { return fmi2Status_fmi2OK };
        let before = logged_count();
        let started = Instant::now();
        let status = f(s.c);
        let took = started.elapsed();
        if std::env::var_os("RAILFMU_FUZZ_TRACE").is_some() {
            eprintln!("{} {function} -> {status}", s.name);
        }
        self.calls += 1;
        assert!(took < CALL_LIMIT, "{function} took {took:?}");
        check_status(function, status);
        if status == fmi2Status_fmi2Error && s.logs {
            let name = s.name.clone();
            let logged = LOGGED.with(|l| l.borrow()[before..].iter().any(|(n, lv, _)| *n == name && *lv == log::Level::Error));
            assert!(logged, "{function} returned fmi2Error on {name} without logging why");
        }
        status
    }
}

/// Drives one fuzz input through model family `M`.
pub fn drive<M: CouplingModel>(data: &[u8]) {
    install_logger();
    LOGGED.with(|l| l.borrow_mut().clear());
    let variants = M::variants();
    let mut input = Input { data, at: 0 };
    let mut w = World {
        slots: vec![None, None, None],
        buffers: Vec::new(),
        callbacks: Box::new(fmi2CallbackFunctions {
            logger: Some(logger::callback_logger_handler),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        }),
        calls: 0,
    };
    let mut ops = 0;
    while !input.done() && ops < 400 {
        ops += 1;
        let op = input.u8();
        let slot = (input.u8() % 3) as usize;
        let meta: &ModelMeta = w.slots[slot].as_ref().map_or(variants[0], |s| s.meta);
        let n_vars = meta.variables.len();
        match op % 36 {
            0 => instantiate::<M>(&mut w, &mut input, slot, variants),
            1 => {
                if let Some(s) = w.slots[slot].take() {
                    // The host frees its FMU states first (with the instance still alive).
                    for mut st in s.states {
                        // SAFETY: `s.c` is live and `st` one of its states, freed once.
                        check_status("fmi2FreeFMUstate", unsafe { abi::free_fmu_state::<M>(s.c, &mut st) });
                    }
                    // SAFETY: `s.c` is live and freed exactly once.
                    unsafe { abi::free_instance::<M>(s.c) };
                }
            }
            2 => {
                let (tol, start, stop_defined, stop) = (input.real(), input.real(), input.u8() as i32 % 2, input.real());
                // SAFETY: a live component; scalar arguments.
                let st =
                    w.checked(slot, "fmi2SetupExperiment", |c| unsafe { abi::setup_experiment::<M>(c, 1, tol, start, stop_defined, stop) });
                if st == fmi2Status_fmi2OK {
                    if let Some(s) = w.slots[slot].as_mut() {
                        s.time = start;
                    }
                }
            }
            // SAFETY (3-6): a live component, no other arguments.
            3 => _ = w.checked(slot, "fmi2EnterInitializationMode", |c| unsafe { abi::enter_initialization_mode::<M>(c) }),
            4 => _ = w.checked(slot, "fmi2ExitInitializationMode", |c| unsafe { abi::exit_initialization_mode::<M>(c) }),
            5 => _ = w.checked(slot, "fmi2Terminate", |c| unsafe { abi::terminate::<M>(c) }),
            6 => {
                // SAFETY: a live component.
                let st = w.checked(slot, "fmi2Reset", |c| unsafe { abi::reset::<M>(c) });
                if st == fmi2Status_fmi2OK {
                    if let Some(s) = w.slots[slot].as_mut() {
                        s.time = 0.0;
                    }
                }
            }
            7 => {
                let names = ["logStatusError", "logStatusWarning", "logEvents", "logCalls", "logNothing", ""];
                let n = (input.u8() % 4) as usize;
                let owned: Vec<CString> = (0..n).map(|_| CString::new(names[input.u8() as usize % names.len()]).unwrap()).collect();
                let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
                let (on, null) = (input.u8() as i32 % 2, input.u8().is_multiple_of(8) && n > 0);
                let p = if null { std::ptr::null() } else { ptrs.as_ptr() };
                // SAFETY: `p` is NULL or holds `n` valid C strings that outlive the call.
                w.checked(slot, "fmi2SetDebugLogging", |c| unsafe { abi::set_debug_logging::<M>(c, on, n, p) });
            }
            8 | 9 | 30 | 31 => {
                let n = (input.u8() % 6) as usize;
                let vrs: Vec<u32> = (0..n).map(|_| input.vr(n_vars)).collect();
                let mut out = vec![0.0f64; n];
                let st = w.checked(slot, "fmi2GetReal", |c| {
                    // SAFETY: both arrays hold `n` elements.
                    unsafe { abi::get_real::<M>(c, vrs.as_ptr(), n, out.as_mut_ptr()) }
                });
                if st == fmi2Status_fmi2OK {
                    for (vr, x) in vrs.iter().zip(&out) {
                        assert!(x.is_finite(), "fmi2GetReal gave {x} for value reference {vr}");
                    }
                }
            }
            10 => {
                let n = (input.u8() % 4) as usize;
                let vrs: Vec<u32> = (0..n).map(|_| input.vr(n_vars)).collect();
                let mut out = vec![0i32; n];
                // SAFETY: both arrays hold `n` elements.
                w.checked(slot, "fmi2GetInteger", |c| unsafe { abi::get_integer::<M>(c, vrs.as_ptr(), n, out.as_mut_ptr()) });
            }
            11 | 12 | 32 | 33 => {
                // Mostly inputs (what hosts set), sometimes anything.
                let n = (input.u8() % 4) as usize;
                let inputs: Vec<u32> = meta.inputs().map(|i| i as u32).collect();
                let vrs: Vec<u32> = (0..n)
                    .map(|_| if input.u8().is_multiple_of(4) { input.vr(n_vars) } else { inputs[input.u8() as usize % inputs.len()] })
                    .collect();
                let vals: Vec<f64> = (0..n).map(|_| input.real()).collect();
                trace(&format!("set {vrs:?} = {vals:?}"));
                // SAFETY: both arrays hold `n` elements.
                w.checked(slot, "fmi2SetReal", |c| unsafe { abi::set_real::<M>(c, vrs.as_ptr(), n, vals.as_ptr()) });
            }
            13 => {
                let n = (input.u8() % 3) as usize;
                let params: Vec<u32> =
                    (0..n_vars as u32).filter(|&i| meta.variables[i as usize].causality == Causality::Parameter).collect();
                let vrs: Vec<u32> = (0..n)
                    .map(|_| {
                        if input.u8().is_multiple_of(2) || params.is_empty() {
                            input.vr(n_vars)
                        } else {
                            params[input.u8() as usize % params.len()]
                        }
                    })
                    .collect();
                let vals: Vec<f64> = (0..n).map(|_| input.real()).collect();
                trace(&format!("set parameters {vrs:?} = {vals:?}"));
                // SAFETY: both arrays hold `n` elements.
                w.checked(slot, "fmi2SetReal (parameters)", |c| unsafe { abi::set_real::<M>(c, vrs.as_ptr(), n, vals.as_ptr()) });
            }
            14 => {
                let n = (input.u8() % 3) as usize;
                let vrs: Vec<u32> = (0..n).map(|_| input.vr(n_vars)).collect();
                let vals: Vec<i32> = (0..n).map(|_| input.u32() as i32 % 10).collect();
                // SAFETY: both arrays hold `n` elements.
                w.checked(slot, "fmi2SetInteger", |c| unsafe { abi::set_integer::<M>(c, vrs.as_ptr(), n, vals.as_ptr()) });
            }
            15 => {
                let vr = [input.vr(n_vars)];
                // SAFETY: a one-element array.
                w.checked(slot, "fmi2GetBoolean", |c| unsafe { abi::no_variables_of_type::<M>(c, "fmi2GetBoolean", vr.as_ptr(), 1) });
            }
            16 | 34 => {
                // Get a new state or overwrite an old one.
                let reuse = input.u8().is_multiple_of(2);
                let Some(s) = w.slots[slot].as_mut() else { continue };
                let mut st: fmi2FMUstate = if reuse { s.states.pop().unwrap_or(std::ptr::null_mut()) } else { std::ptr::null_mut() };
                // SAFETY: `st` is NULL or a live state of this instance.
                w.checked(slot, "fmi2GetFMUstate", |c| unsafe { abi::get_fmu_state::<M>(c, &mut st) });
                if !st.is_null() {
                    w.slots[slot].as_mut().unwrap().states.push(st);
                }
            }
            17 => {
                // Set a state of this instance, or of another live one (same family).
                let from = (input.u8() % 3) as usize;
                let st = w.slots[from].as_ref().and_then(|s| s.states.last().copied()).unwrap_or(std::ptr::null_mut());
                // SAFETY: `st` is NULL or a live state made by this model.
                w.checked(slot, "fmi2SetFMUstate", |c| unsafe { abi::set_fmu_state::<M>(c, st) });
            }
            18 => {
                let Some(s) = w.slots[slot].as_mut() else { continue };
                let mut st = s.states.pop().unwrap_or(std::ptr::null_mut());
                // SAFETY: `st` is NULL or a live state of this instance, freed once.
                w.checked(slot, "fmi2FreeFMUstate", |c| unsafe { abi::free_fmu_state::<M>(c, &mut st) });
            }
            19 | 35 => {
                let Some(s) = w.slots[slot].as_ref() else { continue };
                let st = s.states.last().copied().unwrap_or(std::ptr::null_mut());
                let mut size = 0usize;
                // SAFETY: `st` is NULL or a live state; `size` is a valid out pointer.
                let status = w.checked(slot, "fmi2SerializedFMUstateSize", |c| unsafe { abi::serialized_size::<M>(c, st, &mut size) });
                if status == fmi2Status_fmi2OK {
                    let give = match input.u8() % 4 {
                        0 => size.saturating_sub(1 + input.u8() as usize),
                        1 => size + input.u8() as usize,
                        _ => size,
                    };
                    let mut buf = vec![0u8; give];
                    // SAFETY: `buf` holds `give` bytes.
                    let status = w.checked(slot, "fmi2SerializeFMUstate", |c| unsafe {
                        abi::serialize::<M>(c, st, buf.as_mut_ptr() as *mut fmi2Byte, give)
                    });
                    if status == fmi2Status_fmi2OK {
                        buf.truncate(size);
                        w.buffers.push(buf);
                    }
                }
            }
            20 | 21 => {
                // Deserialize: a real buffer, mangled (flipped bits, truncated, extended),
                // or pure garbage.
                let mut bytes = w.buffers.last().cloned().unwrap_or_default();
                match input.u8() % 5 {
                    0 if !bytes.is_empty() => {
                        let i = input.u32() as usize % bytes.len();
                        bytes[i] ^= 1 << (input.u8() % 8);
                    }
                    1 => bytes.truncate(input.u32() as usize % (bytes.len() + 1)),
                    2 => {
                        let n = (input.u8() % 16) as usize;
                        bytes.extend(input.bytes(n));
                    }
                    3 => {
                        let n = input.u8() as usize * 4;
                        bytes = input.bytes(n);
                    }
                    _ => {}
                }
                if w.slots[slot].is_none() {
                    continue;
                }
                let mut st: fmi2FMUstate = std::ptr::null_mut();
                // SAFETY: `bytes` holds its length; `st` is a valid out pointer.
                w.checked(slot, "fmi2DeSerializeFMUstate", |c| unsafe {
                    abi::deserialize::<M>(c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), &mut st)
                });
                if !st.is_null() {
                    w.slots[slot].as_mut().unwrap().states.push(st);
                }
            }
            22..=26 => {
                // A step: usually from the current time with a sensible size.
                let Some(s) = w.slots[slot].as_ref() else { continue };
                let t = if input.u8().is_multiple_of(6) { input.real() } else { s.time };
                let h = match input.u8() % 8 {
                    0 => input.real(),
                    1 => 1e-5 * (1 + input.u8() as i32) as f64,
                    2 => 0.1 * (1 + input.u8() % 4) as f64,
                    _ => 1e-3,
                };
                trace(&format!("doStep({t}, {h})"));
                // SAFETY: scalar arguments.
                let status = w.checked(slot, "fmi2DoStep", |c| unsafe { abi::do_step::<M>(c, t, h, 1) });
                if status <= fmi2Status_fmi2Warning {
                    let outs: Vec<u32> = (0..n_vars as u32)
                        .filter(|&i| {
                            meta.variables[i as usize].causality == Causality::Output && meta.variables[i as usize].ty == VarType::Real
                        })
                        .collect();
                    let mut out = vec![0.0; outs.len()];
                    // SAFETY: both arrays hold `outs.len()` elements.
                    let st =
                        w.checked(slot, "fmi2GetReal", |c| unsafe { abi::get_real::<M>(c, outs.as_ptr(), outs.len(), out.as_mut_ptr()) });
                    if st == fmi2Status_fmi2OK {
                        for (vr, x) in outs.iter().zip(&out) {
                            assert!(x.is_finite(), "after fmi2DoStep({t}, {h}) output {} = {x}", meta.variables[*vr as usize].name);
                        }
                    }
                    w.slots[slot].as_mut().unwrap().time = t + h;
                }
            }
            27 => {
                let mut value: fmi2Status = 0;
                let kind = input.u32() as i32 % 5;
                // SAFETY: a valid out pointer.
                w.checked(slot, "fmi2GetStatus", |c| unsafe { abi::get_status::<M>(c, kind as fmi2StatusKind, &mut value) });
                check_status("fmi2GetStatus value", value);
            }
            28 => {
                let mut value = 0.0;
                let kind = input.u32() as i32 % 5;
                // SAFETY: a valid out pointer.
                w.checked(slot, "fmi2GetRealStatus", |c| unsafe { abi::get_real_status::<M>(c, kind as fmi2StatusKind, &mut value) });
            }
            _ => {
                let mut value = 0i32;
                let kind = input.u32() as i32 % 5;
                // SAFETY: a valid out pointer.
                w.checked(slot, "fmi2GetBooleanStatus", |c| unsafe { abi::get_boolean_status::<M>(c, kind as fmi2StatusKind, &mut value) });
                // SAFETY: scalar arguments.
                w.checked(slot, "fmi2CancelStep", |c| unsafe { abi::not_provided::<M>(c, "fmi2CancelStep", "never asynchronous") });
            }
        }
    }
    // The host cleans up: states first, then instances.
    for s in w.slots.iter_mut().filter_map(Option::take) {
        for mut st in s.states {
            // SAFETY: `s.c` is live and `st` one of its states, freed once.
            check_status("fmi2FreeFMUstate", unsafe { abi::free_fmu_state::<M>(s.c, &mut st) });
        }
        // SAFETY: `s.c` is live and freed exactly once.
        unsafe { abi::free_instance::<M>(s.c) };
    }
    let _ = w.calls;
}

fn instantiate<M: CouplingModel>(w: &mut World, input: &mut Input, slot: usize, variants: &[&'static ModelMeta]) {
    if w.slots[slot].is_some() {
        return; // a host keeps its handle; instantiating again into the same slot would leak it
    }
    let meta = variants[input.u8() as usize % variants.len()];
    let guid = match input.u8() % 8 {
        0 => "{00000000-0000-0000-0000-000000000000}".to_string(),
        1 => String::new(),
        _ => meta.guid(),
    };
    let name = match input.u8() % 8 {
        0 => String::new(),
        _ => format!("fuzz{slot}"),
    };
    let resources = match input.u8() % 4 {
        0 => None,
        1 => Some("file:///tmp/rail%20fmu/resources".to_string()),
        2 => Some(String::from_utf8_lossy(&input.bytes(8)).replace('\0', "")),
        _ => Some("file:/tmp".to_string()),
    };
    let ty = if input.u8().is_multiple_of(8) { fmi2Type_fmi2ModelExchange } else { fmi2Type_fmi2CoSimulation };
    let logging = input.u8() as i32 % 2;
    let no_callbacks = input.u8().is_multiple_of(16);
    let (cname, cguid) = (CString::new(name.clone()).unwrap(), CString::new(guid).unwrap());
    let cres = resources.map(|r| CString::new(r).unwrap());
    let functions: *const fmi2CallbackFunctions = if no_callbacks { std::ptr::null() } else { &*w.callbacks };
    // SAFETY: every string is NUL-terminated and outlives the call; `functions` is NULL
    // or a valid struct (the FMU copies it).
    let c = unsafe {
        abi::instantiate::<M>(
            cname.as_ptr(),
            ty,
            cguid.as_ptr(),
            cres.as_ref().map_or(std::ptr::null(), |r| r.as_ptr()),
            functions,
            0,
            logging,
        )
    };
    if !c.is_null() {
        w.slots[slot] = Some(Slot { c, meta, name, logs: !no_callbacks, states: Vec::new(), time: 0.0 });
    }
}
