//! The project's FMI 2.0 Co-Simulation importer, on rust-fmi's `fmi` crate: opens a
//! packaged FMU (or a model description and binary about to be packaged), instantiates
//! it and drives it exactly as an external host would. Used by the packer's demo, the
//! tests, the benchmarks and the certification procedures.
//!
//! What `fmi` 0.8 lacks, and this thin layer adds:
//! * statuses as [`Status`] with the messages the instance logged (`fmi` returns a
//!   `Result` without text; the text reaches the `log` crate, captured here by instance);
//! * `Send` instances (FMI allows any thread as long as calls do not overlap);
//! * instantiation with a chosen GUID or resource location, for tests of refusals
//!   ([`raw_instantiate`], through `fmi`'s raw binding);
//! * `fmi2FreeFMUstate`: `fmi` keeps every state until the instance is freed, so
//!   [`Slave::free_state`] only lets go of the handle (the C ABI's own free is exercised by
//!   the fuzz driver).

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, FmuState, InstanceCS};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::{FmiImport, FmiStatus};

use crate::fmi::log::Status;

fn status(r: Result<Fmi2Res, Fmi2Error>) -> Status {
    match r {
        Ok(Fmi2Res::OK) => Status::Ok,
        Ok(Fmi2Res::Warning) => Status::Warning,
        Ok(_) => Status::Discard, // fmi2Pending: never returned by a synchronous FMU
        Err(Fmi2Error::Discard) => Status::Discard,
        Err(Fmi2Error::Error) => Status::Error,
        Err(_) => Status::Fatal,
    }
}

/// Messages the FMUs sent to the host logger, by instance name. `fmi`'s callbacks hand
/// them to the `log` crate, whose logger is process-wide; this is the importer's side
/// only, never the FMU's.
static MESSAGES: Mutex<Vec<(String, String)>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, m: &log::Metadata) -> bool {
        // The FMUs' messages only (`fmi` logs its own progress under its module path).
        !m.target().starts_with("fmi")
    }
    fn log(&self, r: &log::Record) {
        if r.module_path() != Some("logger") {
            return;
        }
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

/// An imported FMU: its files extracted by `fmi` into a folder it owns (removed when the
/// last handle goes), its model description read.
pub struct Library {
    import: Fmi2Import,
    model_identifier: String,
    /// One binding held open for the life of the import: `fmi` opens the shared library
    /// again for every instance and closes it with the instance, which would otherwise
    /// unmap and map it again between instances.
    _resident: fmi::fmi2::binding::Fmi2Binding,
}

impl Library {
    /// Opens a packaged `.fmu` archive.
    pub fn open(fmu: &Path) -> Result<Arc<Library>, String> {
        let import: Fmi2Import = fmi::import::from_path(fmu).map_err(|e| format!("cannot import {}: {e}", fmu.display()))?;
        Library::wrap(import, &fmu.display().to_string())
    }

    /// An FMU not packaged yet: its model description and its shared library, laid out as
    /// an extracted archive (the packer's demo runs before the archive exists).
    pub fn from_parts(model_description: &str, binary: &Path) -> Result<Arc<Library>, String> {
        let what = binary.display().to_string();
        let dir = tempfile::Builder::new().prefix("railfmu-import").tempdir().map_err(|e| format!("{what}: {e}"))?;
        std::fs::write(dir.path().join("modelDescription.xml"), model_description).map_err(|e| format!("{what}: {e}"))?;
        // `fmi` reads the description (and the model identifier); the binary goes where
        // it looks for it before anything loads it.
        let import = Fmi2Import::new(dir, model_description).map_err(|e| format!("cannot import {what}: {e}"))?;
        let cs = import.model_description().co_simulation.as_ref().ok_or_else(|| format!("{what}: not a Co-Simulation FMU"))?;
        let so = import.archive_path().join(import.shared_lib_path(&cs.model_identifier).map_err(|e| e.to_string())?);
        let bin = so.parent().ok_or_else(|| format!("{}: no folder", so.display()))?;
        std::fs::create_dir_all(bin).map_err(|e| format!("{}: {e}", bin.display()))?;
        std::fs::copy(binary, &so).map_err(|e| format!("{what}: {e}"))?;
        Library::wrap(import, &what)
    }

    fn wrap(import: Fmi2Import, what: &str) -> Result<Arc<Library>, String> {
        let cs = import.model_description().co_simulation.as_ref().ok_or_else(|| format!("{what}: not a Co-Simulation FMU"))?;
        let model_identifier = cs.model_identifier.clone();
        let resident = import.binding(&model_identifier).map_err(|e| format!("{what}: {e}"))?;
        Ok(Arc::new(Library { import, model_identifier, _resident: resident }))
    }

    pub fn guid(&self) -> &str {
        &self.import.model_description().guid
    }

    pub fn model_identifier(&self) -> &str {
        &self.model_identifier
    }

    /// The extracted shared library.
    pub fn binary(&self) -> Result<PathBuf, String> {
        let relative = self.import.shared_lib_path(&self.model_identifier).map_err(|e| e.to_string())?;
        Ok(self.import.archive_path().join(relative))
    }
}

/// `fmi2Instantiate` with a chosen GUID and resource location, then `fmi2FreeInstance`:
/// what `fmi` cannot do (it passes the model description's GUID and its own folder).
/// For tests of the FMU's refusals; the error holds what the FMU logged.
pub fn raw_instantiate(lib: &Library, name: &str, guid: &str, resources: Option<&str>) -> Result<(), String> {
    install_capture();
    let b = lib.import.binding(&lib.model_identifier).map_err(|e| e.to_string())?;
    let functions = fmi::fmi2::binding::fmi2CallbackFunctions {
        logger: Some(fmi::fmi2::binding::logger::callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: std::ptr::null_mut(),
    };
    let cname = std::ffi::CString::new(name).map_err(|e| e.to_string())?;
    let cguid = std::ffi::CString::new(guid).map_err(|e| e.to_string())?;
    let cres = resources.map(std::ffi::CString::new).transpose().map_err(|e| e.to_string())?;
    // SAFETY: all strings are NUL-terminated and outlive the call; `functions` is a
    // valid struct for the duration of the call (the FMU copies it).
    let c = unsafe {
        b.fmi2Instantiate(
            cname.as_ptr(),
            fmi::fmi2::binding::fmi2Type_fmi2CoSimulation,
            cguid.as_ptr(),
            cres.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()),
            &functions,
            0,
            0,
        )
    };
    if c.is_null() {
        return Err(format!("fmi2Instantiate returned NULL: {}", messages(name).join(" | ")));
    }
    // SAFETY: `c` was just made by this library and is freed once.
    unsafe { b.fmi2FreeInstance(c) };
    Ok(())
}

/// One instance of an FMU. Freed on drop (with the states it still holds).
pub struct Slave {
    inst: InstanceCS,
    _lib: Arc<Library>,
    pub name: String,
}

// SAFETY: an FMU instance is a heap object owned by this handle; FMI allows any thread
// to call it as long as calls do not overlap, which `&mut self`/ownership ensures. The
// `fmi` instance is not `Send` only because it holds raw pointers.
unsafe impl Send for Slave {}

/// An FMU state handle of one instance.
pub struct State(FmuState);

impl Slave {
    /// `fmi2Instantiate` as a Co-Simulation slave, with the model description's GUID.
    pub fn instantiate(lib: &Arc<Library>, name: &str, logging_on: bool) -> Result<Slave, String> {
        install_capture();
        let inst = lib
            .import
            .instantiate_cs(name, false, logging_on)
            .map_err(|e| format!("fmi2Instantiate failed ({e}): {}", messages(name).join(" | ")))?;
        Ok(Slave { inst, _lib: lib.clone(), name: name.to_string() })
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
        Ok(status(self.inst.setup_experiment(None, start, stop)))
    }

    pub fn enter_initialization(&mut self) -> Result<Status, String> {
        Ok(status(Common::enter_initialization_mode(&mut self.inst)))
    }

    pub fn exit_initialization(&mut self) -> Result<Status, String> {
        Ok(status(Common::exit_initialization_mode(&mut self.inst)))
    }

    pub fn terminate(&mut self) -> Result<Status, String> {
        Ok(status(Common::terminate(&mut self.inst)))
    }

    pub fn reset(&mut self) -> Result<Status, String> {
        Ok(status(Common::reset(&mut self.inst)))
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<Status, String> {
        Ok(status(Common::set_debug_logging(&mut self.inst, on, categories)))
    }

    pub fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<Status, String> {
        assert_eq!(vr.len(), v.len());
        Ok(status(self.inst.set_real(vr, v)))
    }

    pub fn set_integer(&mut self, vr: &[u32], v: &[i32]) -> Result<Status, String> {
        assert_eq!(vr.len(), v.len());
        Ok(status(self.inst.set_integer(vr, v)))
    }

    /// `fmi2GetReal`; the status is returned with the values.
    pub fn get_real(&mut self, vr: &[u32]) -> Result<(Status, Vec<f64>), String> {
        let mut out = vec![f64::NAN; vr.len()];
        let s = status(self.inst.get_real(vr, &mut out));
        Ok((s, out))
    }

    pub fn get_integer(&mut self, vr: &[u32]) -> Result<(Status, Vec<i32>), String> {
        let mut out = vec![i32::MIN; vr.len()];
        let s = status(self.inst.get_integer(vr, &mut out));
        Ok((s, out))
    }

    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Status, String> {
        Ok(status(self.inst.do_step(t, h, true)))
    }

    /// `fmi2GetFMUstate`, into `reuse` where given.
    pub fn get_state(&mut self, reuse: Option<State>) -> Result<(Status, State), String> {
        match reuse {
            Some(s) => Ok((status(self.inst.update_fmu_state(&s.0).ok()), s)),
            None => self.inst.get_fmu_state().map(|s| (Status::Ok, State(s))).map_err(|e| self.failed("fmi2GetFMUstate", e)),
        }
    }

    pub fn set_state(&mut self, s: &State) -> Result<Status, String> {
        Ok(status(self.inst.set_fmu_state(&s.0).ok()))
    }

    /// Lets go of the handle; `fmi` frees the state with the instance.
    pub fn free_state(&mut self, s: State) -> Result<Status, String> {
        let State(_) = s;
        Ok(Status::Ok)
    }

    pub fn serialize(&mut self, s: &State) -> Result<(Status, Vec<u8>), String> {
        match self.inst.serialize_fmu_state(&s.0) {
            Ok(bytes) => Ok((Status::Ok, bytes)),
            Err(e) => Ok((status(Err(e)), Vec::new())),
        }
    }

    /// `fmi2DeSerializeFMUstate`: the state, or the status of the refusal.
    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<(Status, Option<State>), String> {
        match self.inst.deserialize_fmu_state(bytes) {
            Ok(s) => Ok((Status::Ok, Some(State(s)))),
            Err(e) => Ok((status(Err(e)), None)),
        }
    }

    fn failed(&self, what: &str, e: Fmi2Error) -> String {
        format!("{what} returned {e:?}: {}", self.messages().join(" | "))
    }

    /// Instantiate → setup → set parameters → initialize: ready to step from t = 0.
    pub fn ready(lib: &Arc<Library>, name: &str, reals: &[(u32, f64)], ints: &[(u32, i32)]) -> Result<Slave, String> {
        let mut s = Slave::instantiate(lib, name, false)?;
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

fn messages(name: &str) -> Vec<String> {
    MESSAGES.lock().map(|m| m.iter().filter(|(n, _)| n == name).map(|(_, l)| l.clone()).collect()).unwrap_or_default()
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
    /// Whether the cars came apart (q back to 0 after the compression) within `t_max`.
    pub separated: bool,
    pub duration: f64,
    pub steps: usize,
}

/// A hammer car (body 2, mass `m2`) runs at `speed` into a standing car (body 1,
/// mass `m1`) through the coupling FMU; the host integrates the car masses with
/// velocity Verlet at step `h`, which moves `q` exactly as the FMU assumes within a
/// step (q + v·τ). Stops when the coupling is back at q = 0 (the cars separate) or at
/// `t_max`. Uses only the common interface (q, v, S, E_abs, E_stored).
pub fn collision(slave: &mut Slave, m1: f64, m2: f64, speed: f64, h: f64, t_max: f64) -> Result<Collision, String> {
    collision_observed(slave, m1, m2, speed, h, t_max, true, |_, _, _| Ok(()))
}

/// [`collision`] with `observe(slave, t, S)` called after every step (to read a
/// model's own outputs), and, with `stop_at_separation` false, run on to `t_max` after
/// the cars part (to see the coupling come back to rest).
#[allow(clippy::too_many_arguments)]
pub fn collision_observed(
    slave: &mut Slave,
    m1: f64,
    m2: f64,
    speed: f64,
    h: f64,
    t_max: f64,
    stop_at_separation: bool,
    mut observe: impl FnMut(&mut Slave, f64, f64) -> Result<(), String>,
) -> Result<Collision, String> {
    use crate::coupling::{E_ABS, E_STORED, Q, S, V};
    let (q_vr, v_vr) = (Q as u32, V as u32);
    let (mut x1, mut x2, mut v1, mut v2) = (0.0f64, 0.0f64, 0.0f64, speed);
    let kinetic = |v1: f64, v2: f64| 0.5 * m1 * v1 * v1 + 0.5 * m2 * v2 * v2;
    let kinetic_before = kinetic(v1, v2);
    let (st, out) = slave.get_real(&[S as u32])?;
    slave.check(st, "fmi2GetReal")?;
    let mut force = out[0];
    let (mut t, mut steps, mut peak, mut max_c) = (0.0, 0usize, 0.0f64, 0.0f64);
    let (mut was_compressed, mut separated) = (false, false);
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
        observe(slave, t, force)?;
        was_compressed |= x1 - x2 < 0.0;
        if !separated && was_compressed && x1 - x2 >= 0.0 {
            separated = true;
            if stop_at_separation {
                break;
            }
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
        separated,
        duration: t,
        steps,
    })
}
