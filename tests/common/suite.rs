//! The generic conformance checks, through the C ABI of a packaged binary: the helpers
//! (random consistent paths, runs) and the checks that return what failed, so that a
//! test can also show them failing on a deliberately broken model (`tests/broken_model.rs`).
#![allow(dead_code)]

use std::sync::Arc;

use railfmu::fmi::log::Status;
use railfmu::fmi::meta::{Causality, ModelMeta, VarType};
use railfmu::import::{Library, Slave};

/// A deterministic generator (SplitMix64): the paths are the same on every run.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next()
    }
}

/// The inputs of a model as (displacement, rate) value-reference pairs.
pub fn input_pairs(meta: &ModelMeta) -> Vec<(u32, u32)> {
    meta.variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Input)
        .filter_map(|(i, v)| v.rate.map(|r| (i as u32, meta.vr(r).expect("rate input exists"))))
        .collect()
}

pub fn outputs(meta: &ModelMeta, ty: VarType) -> Vec<u32> {
    (0..meta.variables.len() as u32)
        .filter(|&i| {
            let v = &meta.variables[i as usize];
            v.causality == Causality::Output && v.ty == ty
        })
        .collect()
}

/// A random consistent path: per displacement input, piecewise-constant rates held for
/// 5...60 ms, |rate| ≤ 0.8 m/s, displacements kept within ±0.14 m (past the strokes of
/// the gears, so closures and stops happen). Row k holds the inputs at t = k·h.
/// Inputs that are neither a displacement nor the rate of one (such as a car's
/// acceleration): the random path gives them piecewise-constant values in ±30.
pub fn standalone_inputs(meta: &ModelMeta) -> Vec<u32> {
    let pairs = input_pairs(meta);
    meta.inputs().map(|i| i as u32).filter(|i| !pairs.iter().any(|(q, v)| q == i || v == i)).collect()
}

pub fn random_path(meta: &ModelMeta, seed: u64, steps: usize, h: f64) -> Vec<Vec<(u32, f64)>> {
    let first = input_pairs(meta).first().map_or(-1.0, |&(q, _)| compression_sign(meta, q));
    random_path_from(meta, seed, steps, h, first)
}

/// The sign of a displacement input that compresses the device: −1 in the coupling
/// interface's convention, +1 where the input says it is positive in compression (the
/// spatial suspension's Δ).
pub fn compression_sign(meta: &ModelMeta, vr: u32) -> f64 {
    if meta.variables[vr as usize].description.contains("positive in compression") {
        1.0
    } else {
        -1.0
    }
}

/// [`random_path`] whose displacements start towards `start`: −1 is compression in the
/// coupling interface's sign (where single-acting members resist), +1 loads an input
/// that is positive in compression (the spatial suspension's Δ).
pub fn random_path_from(meta: &ModelMeta, seed: u64, steps: usize, h: f64, start: f64) -> Vec<Vec<(u32, f64)>> {
    let pairs = input_pairs(meta);
    let single = standalone_inputs(meta);
    let mut rng = Rng(seed);
    let mut state: Vec<(f64, f64, f64)> = pairs.iter().map(|_| (0.0, 0.0, 0.0)).collect(); // q, v, hold left
    let mut held: Vec<(f64, f64)> = single.iter().map(|_| (0.0, 0.0)).collect(); // value, hold left
    let mut rows = Vec::with_capacity(steps);
    for _ in 0..steps {
        let mut row = Vec::new();
        for (i, s) in single.iter().zip(held.iter_mut()) {
            if s.1 <= 0.0 {
                *s = (rng.range(-30.0, 30.0), rng.range(0.005, 0.06));
            }
            row.push((*i, s.0));
            s.1 -= h;
        }
        for (p, s) in pairs.iter().zip(state.iter_mut()) {
            if s.2 <= 0.0 {
                s.1 = rng.range(-0.8, 0.8);
                s.2 = rng.range(0.005, 0.06);
                if rows.is_empty() {
                    s.1 = start * s.1.abs();
                }
            }
            if (s.0 > 0.14 && s.1 > 0.0) || (s.0 < -0.14 && s.1 < 0.0) {
                s.1 = -s.1;
            }
            row.push((p.0, s.0));
            row.push((p.1, s.1));
            s.0 += s.1 * h;
            s.2 -= h;
        }
        rows.push(row);
    }
    rows
}

pub fn set_row(s: &mut Slave, row: &[(u32, f64)]) {
    let (vr, val): (Vec<u32>, Vec<f64>) = row.iter().copied().unzip();
    let st = s.set_real(&vr, &val).unwrap();
    assert!(st <= Status::Warning, "{}: fmi2SetReal {st:?}: {:?}", s.name, s.messages());
}

/// All outputs (Reals, then Integers as f64 bit patterns) after the host's reads.
pub fn read_all(s: &mut Slave, meta: &ModelMeta) -> Vec<u64> {
    let (st, r) = s.get_real(&outputs(meta, VarType::Real)).unwrap();
    assert_eq!(st, Status::Ok, "{}: {:?}", s.name, s.messages());
    let (st, i) = s.get_integer(&outputs(meta, VarType::Integer)).unwrap();
    assert_eq!(st, Status::Ok, "{}: {:?}", s.name, s.messages());
    r.iter().map(|x| x.to_bits()).chain(i.iter().map(|&x| x as u64)).collect()
}

/// Runs `path` and returns the outputs after every step. With `probe`, before each
/// step the host sets random inputs and reads every output a few times, as masters
/// iterating at one point or probing derivatives by finite differences do.
pub fn run(meta: &ModelMeta, lib: &Arc<Library>, name: &str, path: &[Vec<(u32, f64)>], h: f64, probe: Option<u64>) -> Vec<Vec<u64>> {
    run_logged(meta, lib, name, path, h, probe).0
}

/// [`run`], also returning what the instance logged.
pub fn run_logged(
    meta: &ModelMeta,
    lib: &Arc<Library>,
    name: &str,
    path: &[Vec<(u32, f64)>],
    h: f64,
    probe: Option<u64>,
) -> (Vec<Vec<u64>>, Vec<String>) {
    let mut s = Slave::ready(lib, name, &[], &[]).unwrap_or_else(|e| panic!("{e}"));
    let mut rng = probe.map(Rng);
    let mut out = Vec::with_capacity(path.len());
    for (k, row) in path.iter().enumerate() {
        if let Some(rng) = rng.as_mut() {
            for _ in 0..3 {
                let scrambled: Vec<(u32, f64)> = row.iter().map(|&(vr, x)| (vr, x + rng.range(-0.03, 0.03))).collect();
                set_row(&mut s, &scrambled);
                read_all(&mut s, meta);
            }
            set_row(&mut s, row);
            read_all(&mut s, meta);
        } else {
            set_row(&mut s, row);
        }
        let st = s.do_step(k as f64 * h, h).unwrap();
        assert!(st <= Status::Warning, "{name}: fmi2DoStep {st:?} at step {k}: {:?}", s.messages());
        out.push(read_all(&mut s, meta));
    }
    (out, s.messages())
}

/// Fails with `what` unless `cond`.
fn ensure(cond: bool, what: impl FnOnce() -> String) -> Result<(), String> {
    if cond {
        Ok(())
    } else {
        Err(what())
    }
}

/// The names of the 34 FMI 2.0 common and Co-Simulation functions.
pub const FMI2_CS_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Every one of the 34 functions is exported by the binary.
pub fn exports_all_functions(lib: &Library) -> Result<(), String> {
    let so = lib.binary()?;
    // SAFETY: loading one of our FMU binaries (no global constructors); symbols are only
    // looked up, never called.
    let raw = unsafe { libloading::Library::new(&so) }.map_err(|e| e.to_string())?;
    for name in FMI2_CS_FUNCTIONS {
        // SAFETY: only the presence of the symbol is checked.
        let sym = unsafe { raw.get::<unsafe extern "C" fn()>(name.as_bytes()) };
        ensure(sym.is_ok(), || format!("{name} is not exported"))?;
    }
    Ok(())
}

/// Runs `path` from step `k0` on an initialized slave; the outputs after every step.
pub fn drive(s: &mut Slave, meta: &ModelMeta, path: &[Vec<(u32, f64)>], k0: usize, h: f64) -> Vec<Vec<u64>> {
    let mut out = Vec::with_capacity(path.len());
    for (k, row) in path.iter().enumerate() {
        set_row(s, row);
        let st = s.do_step((k0 + k) as f64 * h, h).unwrap();
        assert!(st <= Status::Warning, "{}: fmi2DoStep {st:?}: {:?}", s.name, s.messages());
        out.push(read_all(s, meta));
    }
    out
}

/// A state got, set back, serialized and deserialized into a fresh instance continues
/// bit for bit like the run it was taken from.
pub fn state_round_trip(meta: &ModelMeta, lib: &Arc<Library>) -> Result<(), String> {
    let h = 1e-3;
    let path = random_path(meta, 21, 300, h);
    let (first, rest) = path.split_at(150);
    let id = meta.model_identifier;
    let mut s = Slave::ready(lib, &format!("state-{id}"), &[], &[])?;
    drive(&mut s, meta, first, 0, h);
    let (st, state) = s.get_state(None)?;
    ensure(st == Status::Ok, || format!("fmi2GetFMUstate: {st:?}"))?;
    let reference = drive(&mut s, meta, rest, 150, h);
    ensure(s.set_state(&state)? == Status::Ok, || "fmi2SetFMUstate failed".into())?;
    let again = drive(&mut s, meta, rest, 150, h);
    ensure(again == reference, || format!("{id}: after fmi2SetFMUstate the outputs differ from the run the state was taken from"))?;
    let (st, bytes) = s.serialize(&state)?;
    ensure(st == Status::Ok, || format!("fmi2SerializeFMUstate: {st:?}"))?;
    let mut other = Slave::ready(lib, &format!("state-other-{id}"), &[], &[])?;
    let (st, restored) = other.deserialize(&bytes)?;
    let restored = restored.ok_or_else(|| format!("fmi2DeSerializeFMUstate: {st:?}: {:?}", other.messages()))?;
    ensure(other.set_state(&restored)? == Status::Ok, || "fmi2SetFMUstate (deserialized) failed".into())?;
    let third = drive(&mut other, meta, rest, 150, h);
    ensure(third == reference, || format!("{id}: a deserialized state does not continue bit for bit"))
}

/// Truncated, extended, corrupted, empty and foreign state buffers are refused with a
/// logged error, and the instance goes on.
pub fn refuses_bad_states(meta: &ModelMeta, lib: &Arc<Library>, foreign: &[u8]) -> Result<(), String> {
    let id = meta.model_identifier;
    let mut s = Slave::ready(lib, &format!("bad-states-{id}"), &[], &[])?;
    let path = random_path(meta, 5, 50, 1e-3);
    drive(&mut s, meta, &path, 0, 1e-3);
    let (_, state) = s.get_state(None)?;
    let (_, bytes) = s.serialize(&state)?;
    let mut corrupted = bytes.clone();
    corrupted[bytes.len() / 2] ^= 0x5a;
    let mut extended = bytes.clone();
    extended.extend([0u8; 8]);
    let cases = [
        ("truncated", bytes[..bytes.len() / 2].to_vec()),
        ("extended", extended),
        ("corrupted", corrupted),
        ("empty", vec![]),
        ("foreign", foreign.to_vec()),
    ];
    for (what, buf) in cases {
        let before = s.messages().len();
        let (st, state) = s.deserialize(&buf)?;
        ensure(st == Status::Error && state.is_none(), || format!("{id}: a {what} state buffer gave {st:?}"))?;
        let msgs = s.messages();
        ensure(msgs.len() > before && msgs.last().is_some_and(|m| m.contains("fmi2DeSerializeFMUstate")), || {
            format!("{id}: {what}: {msgs:?}")
        })?;
    }
    let more = random_path(meta, 6, 10, 1e-3);
    drive(&mut s, meta, &more, 50, 1e-3);
    Ok(())
}

/// The last message names `culprit` after a call that had to fail.
fn named(s: &Slave, st: Status, culprit: &str) -> Result<(), String> {
    let last = s.messages().last().cloned().unwrap_or_default();
    ensure(st == Status::Error && last.contains(culprit), || format!("{}: expected fmi2Error naming {culprit}, got {st:?}: {last}", s.name))
}

/// Every class of bad input is refused with fmi2Error and a message that names it.
pub fn names_bad_inputs(meta: &ModelMeta, lib: &Arc<Library>) -> Result<(), String> {
    let id = meta.model_identifier;
    let (q, _) = input_pairs(meta)[0];
    let q_name = meta.variables[q as usize].name;
    let mut s = Slave::instantiate(lib, &format!("bad-{id}"), false)?;
    let st = s.do_step(0.0, 1e-3)?;
    named(&s, st, "fmi2DoStep")?; // out of sequence
    s.setup(0.0, None)?;
    s.enter_initialization()?;
    // A parameter outside its range, refused at fmi2ExitInitializationMode with its name.
    if let Some((vr, p)) =
        meta.variables.iter().enumerate().find(|(_, v)| v.causality == Causality::Parameter && v.ty == VarType::Real && v.max.is_some())
    {
        s.set_real(&[vr as u32], &[p.max.unwrap() * 10.0 + 1.0])?;
        let st = s.exit_initialization()?;
        named(&s, st, p.name)?;
        s.set_real(&[vr as u32], &[p.start])?;
    }
    let st = s.exit_initialization()?;
    ensure(st == Status::Ok, || format!("{id}: exit after fixing the parameter: {st:?}"))?;
    let st = s.set_real(&[q], &[f64::NAN])?;
    named(&s, st, q_name)?;
    let st = s.set_real(&[q], &[1e9])?;
    named(&s, st, q_name)?;
    let unknown = meta.variables.len() as u32;
    let st = s.set_real(&[unknown], &[0.0])?;
    named(&s, st, &format!("unknown value reference {unknown}"))?;
    let (st, _) = s.get_real(&[u32::MAX])?;
    named(&s, st, "unknown value reference")?;
    for h in [-1e-3, 0.0, f64::NAN, 1e9] {
        let st = s.do_step(0.0, h)?;
        named(&s, st, "communicationStepSize")?;
    }
    let st = s.do_step(5.0, 1e-3)?;
    named(&s, st, "currentCommunicationPoint")?;
    if let Some((vr, p)) = meta.variables.iter().enumerate().find(|(_, v)| v.causality == Causality::Parameter && v.ty == VarType::Real) {
        let st = s.set_real(&[vr as u32], &[p.start])?;
        named(&s, st, p.name)?; // fixed after initialization
    }
    // Nothing changed: the instance steps on.
    ensure(s.do_step(0.0, 1e-3)? <= Status::Warning, || format!("{id}: no step after the refusals"))
}

/// `fmi2Reset` gives an instance that behaves like a fresh one, bit for bit.
pub fn reset_is_fresh(meta: &ModelMeta, lib: &Arc<Library>) -> Result<(), String> {
    let h = 1e-3;
    let path = random_path(meta, 31, 200, h);
    let id = meta.model_identifier;
    let mut fresh = Slave::ready(lib, &format!("fresh-{id}"), &[], &[])?;
    let reference = drive(&mut fresh, meta, &path, 0, h);
    let mut s = Slave::ready(lib, &format!("reset-{id}"), &[], &[])?;
    drive(&mut s, meta, &random_path(meta, 32, 150, h), 0, h);
    for (st, what) in [
        (s.reset()?, "fmi2Reset"),
        (s.setup(0.0, None)?, "setup"),
        (s.enter_initialization()?, "enter"),
        (s.exit_initialization()?, "exit"),
    ] {
        ensure(st == Status::Ok, || format!("{id}: {what}: {st:?}"))?;
    }
    let again = drive(&mut s, meta, &path, 0, h);
    ensure(again == reference, || format!("{id}: after fmi2Reset the outputs differ from a fresh instance's"))
}

/// A smooth drive stepped at 1 ms and at 10 µs: peak force and absorbed energy agree
/// within `tol` (relative); they differ only by the host's sampling of the path (its
/// chords through the points).
pub fn step_independent(meta: &ModelMeta, lib: &Arc<Library>, tol: f64) -> Result<(f64, f64), String> {
    let id = meta.model_identifier;
    let pairs = input_pairs(meta);
    let (s_vr, e_vr) = (meta.vr("S").ok_or("no S")?, meta.vr("E_abs").ok_or("no E_abs")?);
    let run = |h: f64| -> Result<(f64, f64), String> {
        let mut s = Slave::ready(lib, &format!("steps-{id}-{h}"), &[], &[])?;
        let n = (1.0 / h).round() as usize;
        let w = 2.0 * std::f64::consts::PI * 1.5;
        let mut peak = 0.0f64;
        for k in 0..n {
            let t = k as f64 * h;
            // The host follows the path as the interface asks: q at the point, v the
            // secant to the next one (a tangent rate would make q jump at every point,
            // an O(h) error of any viscous element's dissipation that is the host's).
            let path = |t: f64, q: u32| compression_sign(meta, q) * 0.06 * (1.0 - (w * t).cos());
            let row: Vec<(u32, f64)> = pairs.iter().flat_map(|&(q, v)| [(q, path(t, q)), (v, (path(t + h, q) - path(t, q)) / h)]).collect();
            set_row(&mut s, &row);
            let st = s.do_step(t, h)?;
            s.check(st, "fmi2DoStep")?;
            let (_, out) = s.get_real(&[s_vr])?;
            peak = peak.max(out[0].abs());
        }
        let (_, e) = s.get_real(&[e_vr])?;
        Ok((peak, e[0]))
    };
    let (coarse, fine) = (run(1e-3)?, run(1e-5)?);
    ensure(fine.0 > 0.0, || format!("{id}: the drive gave no force"))?;
    let df = (coarse.0 - fine.0).abs() / fine.0.max(1e-12);
    let de = (coarse.1 - fine.1).abs() / fine.1.abs().max(1e-12);
    ensure(df <= tol && de <= tol, || format!("{id}: 1 ms against 10 us: peak force {df:.1e}, absorbed energy {de:.1e} (limit {tol:e})"))?;
    Ok((df, de))
}
