//! A minimal FMI 2.0 Co-Simulation importer: loads an FMU's shared library with
//! `libloading` (through `fmi-sys`'s binding) and drives it exactly as an external
//! host would. Used by the demo, the Rust tests and the benchmarks.

use std::path::Path;
use std::sync::{Arc, Mutex, OnceLock};

use fmi_sys::fmi2::{self, Fmi2Binding};

use crate::fmi::log::Status;

fn status(code: fmi2::fmi2Status) -> Status {
    match code {
        fmi2::fmi2Status_fmi2OK => Status::Ok,
        fmi2::fmi2Status_fmi2Warning => Status::Warning,
        fmi2::fmi2Status_fmi2Discard => Status::Discard,
        fmi2::fmi2Status_fmi2Error => Status::Error,
        _ => Status::Fatal,
    }
}

/// Messages the FMUs sent to the host logger, by instance name. `fmi-sys`'s C handler
/// formats the printf-style call and hands it to the `log` crate, whose logger is
/// process-wide; this is the importer's side only, never the FMU's.
static MESSAGES: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }
    fn log(&self, r: &log::Record) {
        let line = format!("[{}] {}", r.level(), r.args());
        if let Ok(mut m) = MESSAGES.lock() {
            m.push((r.target().to_string(), line));
        }
    }
    fn flush(&self) {}
}

fn install_capture() {
    static ONCE: OnceLock<()> = OnceLock::new();
    ONCE.get_or_init(|| {
        if log::set_logger(&Capture).is_ok() {
            log::set_max_level(log::LevelFilter::Trace);
        }
    });
}

/// A loaded FMU binary.
pub struct Library {
    b: Fmi2Binding,
}

impl Library {
    /// Loads `lib<Id>.so` or `binaries/linux64/<Id>.so`; fails if any of the 34
    /// functions is missing.
    pub fn load(path: &Path) -> Result<Arc<Library>, String> {
        // SAFETY: loading a shared library runs its initializers; the FMUs we load are
        // Rust cdylibs without global constructors.
        let b = unsafe { Fmi2Binding::new(path) }.map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        Ok(Arc::new(Library { b }))
    }
}

macro_rules! f {
    ($s:expr, $name:ident) => {
        $s.lib.b.$name.as_ref().map_err(|e| format!("{}: {e}", stringify!($name)))
    };
}

/// One instance of an FMU. Freed on drop.
pub struct Slave {
    lib: Arc<Library>,
    c: fmi2::fmi2Component,
    pub name: String,
}

// SAFETY: an FMU instance is a heap object owned by this handle; FMI allows any thread
// to call it as long as calls do not overlap, which `&mut self`/ownership ensures.
unsafe impl Send for Slave {}

/// An FMU state handle owned by the host.
pub struct State(fmi2::fmi2FMUstate);

impl Slave {
    /// `fmi2Instantiate` as a Co-Simulation slave.
    pub fn instantiate(lib: &Arc<Library>, name: &str, guid: &str, resources: Option<&str>, logging_on: bool) -> Result<Slave, String> {
        install_capture();
        let functions = fmi2::fmi2CallbackFunctions {
            logger: Some(fmi2::logger::callback_logger_handler),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let cname = std::ffi::CString::new(name).map_err(|e| e.to_string())?;
        let cguid = std::ffi::CString::new(guid).map_err(|e| e.to_string())?;
        let cres = resources.map(std::ffi::CString::new).transpose().map_err(|e| e.to_string())?;
        let inst = lib.b.fmi2Instantiate.as_ref().map_err(|e| e.to_string())?;
        // SAFETY: all strings are NUL-terminated and outlive the call; `functions` is
        // a valid struct for the duration of the call (the FMU copies it).
        let c = unsafe {
            inst(
                cname.as_ptr(),
                fmi2::fmi2Type_fmi2CoSimulation,
                cguid.as_ptr(),
                cres.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()),
                &functions,
                0,
                logging_on as i32,
            )
        };
        if c.is_null() {
            return Err(format!("fmi2Instantiate returned NULL: {}", messages(name).join(" | ")));
        }
        Ok(Slave { lib: lib.clone(), c, name: name.to_string() })
    }

    /// Messages logged by this instance so far.
    pub fn messages(&self) -> Vec<String> {
        messages(&self.name)
    }

    /// Ok for fmi2OK and fmi2Warning; else an error naming the call, the status and
    /// what the instance logged.
    pub fn check(&self, st: Status, what: &str) -> Result<(), String> {
        if st <= Status::Warning {
            Ok(())
        } else {
            Err(format!("{what} returned {st:?}: {}", self.messages().join(" | ")))
        }
    }

    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> Result<Status, String> {
        let g = f!(self, fmi2SetupExperiment)?;
        // SAFETY: `c` is a live instance of this library.
        Ok(status(unsafe { g(self.c, 0, 0.0, start, stop.is_some() as i32, stop.unwrap_or(0.0)) }))
    }

    pub fn enter_initialization(&mut self) -> Result<Status, String> {
        let g = f!(self, fmi2EnterInitializationMode)?;
        // SAFETY: `c` is a live instance of this library.
        Ok(status(unsafe { g(self.c) }))
    }

    pub fn exit_initialization(&mut self) -> Result<Status, String> {
        let g = f!(self, fmi2ExitInitializationMode)?;
        // SAFETY: `c` is a live instance of this library.
        Ok(status(unsafe { g(self.c) }))
    }

    pub fn terminate(&mut self) -> Result<Status, String> {
        let g = f!(self, fmi2Terminate)?;
        // SAFETY: `c` is a live instance of this library.
        Ok(status(unsafe { g(self.c) }))
    }

    pub fn reset(&mut self) -> Result<Status, String> {
        let g = f!(self, fmi2Reset)?;
        // SAFETY: `c` is a live instance of this library.
        Ok(status(unsafe { g(self.c) }))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<Status, String> {
        let g = f!(self, fmi2SetDebugLogging)?;
        let owned: Vec<std::ffi::CString> = categories.iter().map(|c| std::ffi::CString::new(*c).unwrap_or_default()).collect();
        let ptrs: Vec<*const std::ffi::c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `ptrs` holds `len` valid C strings that outlive the call.
        Ok(status(unsafe { g(self.c, on as i32, ptrs.len(), ptrs.as_ptr()) }))
    }

    pub fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<Status, String> {
        assert_eq!(vr.len(), v.len());
        let g = f!(self, fmi2SetReal)?;
        // SAFETY: both arrays hold `len` elements.
        Ok(status(unsafe { g(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }))
    }

    pub fn set_integer(&mut self, vr: &[u32], v: &[i32]) -> Result<Status, String> {
        assert_eq!(vr.len(), v.len());
        let g = f!(self, fmi2SetInteger)?;
        // SAFETY: both arrays hold `len` elements.
        Ok(status(unsafe { g(self.c, vr.as_ptr(), vr.len(), v.as_ptr()) }))
    }

    /// `fmi2GetReal`; the status is returned with the values.
    pub fn get_real(&mut self, vr: &[u32]) -> Result<(Status, Vec<f64>), String> {
        let g = f!(self, fmi2GetReal)?;
        let mut out = vec![f64::NAN; vr.len()];
        // SAFETY: both arrays hold `len` elements.
        let s = status(unsafe { g(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) });
        Ok((s, out))
    }

    pub fn get_integer(&mut self, vr: &[u32]) -> Result<(Status, Vec<i32>), String> {
        let g = f!(self, fmi2GetInteger)?;
        let mut out = vec![i32::MIN; vr.len()];
        // SAFETY: both arrays hold `len` elements.
        let s = status(unsafe { g(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) });
        Ok((s, out))
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status, String> {
        let g = f!(self, fmi2DoStep)?;
        // SAFETY: `c` is a live instance of this library.
        Ok(status(unsafe { g(self.c, t, h, 1) }))
    }

    pub fn get_state(&mut self, reuse: Option<State>) -> Result<(Status, State), String> {
        let g = f!(self, fmi2GetFMUstate)?;
        let mut s = reuse.map_or(std::ptr::null_mut(), |r| {
            let p = r.0;
            std::mem::forget(r);
            p
        });
        // SAFETY: `s` is NULL or a state of this instance's library.
        let st = status(unsafe { g(self.c, &mut s) });
        Ok((st, State(s)))
    }

    pub fn set_state(&mut self, s: &State) -> Result<Status, String> {
        let g = f!(self, fmi2SetFMUstate)?;
        // SAFETY: `s` was made by this library.
        Ok(status(unsafe { g(self.c, s.0) }))
    }

    pub fn free_state(&mut self, s: State) -> Result<Status, String> {
        let g = f!(self, fmi2FreeFMUstate)?;
        let mut p = s.0;
        std::mem::forget(s);
        // SAFETY: `p` was made by this library and is freed once.
        Ok(status(unsafe { g(self.c, &mut p) }))
    }

    pub fn serialize(&mut self, s: &State) -> Result<(Status, Vec<u8>), String> {
        let size_of = f!(self, fmi2SerializedFMUstateSize)?;
        let ser = f!(self, fmi2SerializeFMUstate)?;
        let mut n = 0usize;
        // SAFETY: `s` was made by this library; `n` is a valid out pointer.
        let st = status(unsafe { size_of(self.c, s.0, &mut n) });
        if st != Status::Ok {
            return Ok((st, Vec::new()));
        }
        let mut buf = vec![0u8; n];
        // SAFETY: `buf` holds `n` bytes.
        let st = status(unsafe { ser(self.c, s.0, buf.as_mut_ptr() as *mut fmi2::fmi2Byte, n) });
        Ok((st, buf))
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<(Status, State), String> {
        let de = f!(self, fmi2DeSerializeFMUstate)?;
        let mut s: fmi2::fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `bytes` holds `len` bytes; `s` is a valid out pointer.
        let st = status(unsafe { de(self.c, bytes.as_ptr() as *const fmi2::fmi2Byte, bytes.len(), &mut s) });
        Ok((st, State(s)))
    }

    /// Instantiate → setup → set parameters → initialize: ready to step from t = 0.
    pub fn ready(lib: &Arc<Library>, name: &str, guid: &str, reals: &[(u32, f64)], ints: &[(u32, i32)]) -> Result<Slave, String> {
        let mut s = Slave::instantiate(lib, name, guid, None, false)?;
        let st = s.setup(0.0, None)?;
        s.check(st, "fmi2SetupExperiment")?;
        let st = s.enter_initialization()?;
        s.check(st, "fmi2EnterInitializationMode")?;
        for &(vr, v) in reals {
            let st = s.set_real(&[vr], &[v])?;
            s.check(st, "fmi2SetReal")?;
        }
        for &(vr, v) in ints {
            let st = s.set_integer(&[vr], &[v])?;
            s.check(st, "fmi2SetInteger")?;
        }
        let st = s.exit_initialization()?;
        s.check(st, "fmi2ExitInitializationMode")?;
        Ok(s)
    }
}

impl Drop for Slave {
    fn drop(&mut self) {
        if let Ok(g) = self.lib.b.fmi2FreeInstance.as_ref() {
            // SAFETY: `c` is live and freed exactly once, here.
            unsafe { g(self.c) }
        }
    }
}

fn messages(name: &str) -> Vec<String> {
    MESSAGES
        .lock()
        .map(|m| m.iter().filter(|(n, _)| n == name).map(|(_, l)| l.clone()).collect())
        .unwrap_or_default()
}

/// Result of [`collision`].
#[derive(Clone, Debug, PartialEq)]
pub struct Collision {
    pub peak_force: f64,
    /// Largest compression of the coupling, max(−q) [m].
    pub max_compression: f64,
    pub kinetic_before: f64,
    pub kinetic_after: f64,
    /// `E_abs` output at the end.
    pub absorbed: f64,
    /// `E_stored` output at the end.
    pub stored: f64,
    /// Relative speed of separation at the end [m/s].
    pub separation_speed: f64,
    pub duration: f64,
    pub steps: usize,
}

/// A hammer car (body 2, mass `m2`) runs at `speed` into a standing car (body 1,
/// mass `m1`) through the coupling FMU; the host integrates the car masses with
/// velocity Verlet at step `h`, which moves `q` exactly as the FMU assumes within a
/// step (q + v·τ). Stops when the coupling is back at q = 0 (the cars separate) or at
/// `t_max`. Uses only the common interface (q, v, S, E_abs, E_stored).
pub fn collision(slave: &mut Slave, m1: f64, m2: f64, speed: f64, h: f64, t_max: f64) -> Result<Collision, String> {
    use crate::coupling::{E_ABS, E_STORED, Q, S, V};
    let (q_vr, v_vr) = (Q as u32, V as u32);
    let (mut x1, mut x2, mut v1, mut v2) = (0.0f64, 0.0f64, 0.0f64, speed);
    let kinetic = |v1: f64, v2: f64| 0.5 * m1 * v1 * v1 + 0.5 * m2 * v2 * v2;
    let kinetic_before = kinetic(v1, v2);
    let (st, out) = slave.get_real(&[S as u32])?;
    slave.check(st, "fmi2GetReal")?;
    let mut force = out[0];
    let (mut t, mut steps, mut peak, mut max_c) = (0.0, 0usize, 0.0f64, 0.0f64);
    let mut was_compressed = false;
    while t < t_max - 0.5 * h {
        // Half kick with the force at the start of the step (−S on body 1, +S on body 2).
        let v1h = v1 - force / m1 * 0.5 * h;
        let v2h = v2 + force / m2 * 0.5 * h;
        let st = slave.set_real(&[q_vr, v_vr], &[x1 - x2, v1h - v2h])?;
        slave.check(st, "fmi2SetReal")?;
        let st = slave.do_step(t, h)?;
        slave.check(st, "fmi2DoStep")?;
        let (st, out) = slave.get_real(&[S as u32])?;
        slave.check(st, "fmi2GetReal")?;
        force = out[0];
        x1 += v1h * h;
        x2 += v2h * h;
        v1 = v1h - force / m1 * 0.5 * h;
        v2 = v2h + force / m2 * 0.5 * h;
        t += h;
        steps += 1;
        peak = peak.max(force.abs());
        max_c = max_c.max(x2 - x1);
        was_compressed |= x1 - x2 < 0.0;
        if was_compressed && x1 - x2 >= 0.0 {
            break;
        }
    }
    let (st, e) = slave.get_real(&[E_ABS as u32, E_STORED as u32])?;
    slave.check(st, "fmi2GetReal")?;
    Ok(Collision {
        peak_force: peak,
        max_compression: max_c,
        kinetic_before,
        kinetic_after: kinetic(v1, v2),
        absorbed: e[0],
        stored: e[1],
        separation_speed: v1 - v2,
        duration: t,
        steps,
    })
}
