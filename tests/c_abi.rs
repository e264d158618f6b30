//! The packaged FrictionDraftGear binary driven through the C ABI with `libloading`,
//! exactly as an external host drives it.

mod common;

use railfmu::coupling::{E_ABS, Q, S, V, W};
use railfmu::fmi::log::Status;
use railfmu::import::{collision, Slave};
use railfmu::models::friction_gear::{self as fg, META};
use railfmu::models::spring_damper;

fn guid() -> String {
    META.guid()
}

fn ready(name: &str) -> Slave {
    Slave::ready(&common::load(&META), name, &[], &[]).expect("instantiates and initializes")
}

/// Drives q = -A(1 - cos ωt) for `steps` steps of `h` from the instance's time `t0`,
/// returning every output after each step.
fn run(s: &mut Slave, t0: f64, steps: usize, h: f64) -> Vec<Vec<f64>> {
    let (amp, w) = (0.09, 6.0);
    let all: Vec<u32> = (0..=10).collect();
    let mut out = vec![];
    for k in 0..steps {
        let t = t0 + k as f64 * h;
        let q = -amp * (1.0 - (w * t).cos());
        let v = -amp * w * (w * t).sin();
        assert_eq!(s.set_real(&[Q as u32, V as u32], &[q, v]).unwrap(), Status::Ok);
        assert_eq!(s.do_step(t, h).unwrap(), Status::Ok, "{:?}", s.messages());
        let (st, vals) = s.get_real(&all).unwrap_or_else(|e| panic!("{e}"));
        // vr 10 is q_k (Real); branch (11) is Integer and read separately.
        assert_eq!(st, Status::Ok);
        let (st, b) = s.get_integer(&[fg::BRANCH as u32]).unwrap();
        assert_eq!(st, Status::Ok);
        let mut row = vals;
        row.push(b[0] as f64);
        out.push(row);
    }
    out
}

fn bits(rows: &[Vec<f64>]) -> Vec<Vec<u64>> {
    rows.iter().map(|r| r.iter().map(|x| x.to_bits()).collect()).collect()
}

#[test]
fn exports_all_34_functions_and_checks_the_guid() {
    // The import owns the extracted folder: it lives while `lib` does.
    let lib = common::load(&META);
    let so = lib.binary().unwrap();
    // SAFETY: loading our own FMU binary (no global constructors); symbols only looked up.
    let raw = unsafe { libloading::Library::new(&so) }.unwrap();
    for name in common::suite::FMI2_CS_FUNCTIONS {
        // SAFETY: only the presence of the symbol is checked; it is never called.
        let sym = unsafe { raw.get::<unsafe extern "C" fn()>(name.as_bytes()) };
        assert!(sym.is_ok(), "{name} is not exported");
    }
    let e = railfmu::import::raw_instantiate(&lib, "wrong-guid", "{00000000-0000-0000-0000-000000000000}", None).err().unwrap();
    assert!(e.contains("does not match"), "{e}");
    // Resource locations are URIs: both forms, percent-escapes.
    for uri in ["file:///tmp/rail%20fmu/resources", "file:/tmp/x"] {
        assert!(railfmu::import::raw_instantiate(&lib, "uri", &guid(), Some(uri)).is_ok());
    }
}

#[test]
fn fmu_state_restores_bit_for_bit_and_survives_serialization() {
    let mut s = ready("state");
    let h = 1e-3;
    run(&mut s, 0.0, 500, h);
    let (st, state) = s.get_state(None).unwrap();
    assert_eq!(st, Status::Ok);
    let first = run(&mut s, 0.5, 500, h);
    assert_eq!(s.set_state(&state).unwrap(), Status::Ok);
    let second = run(&mut s, 0.5, 500, h);
    assert_eq!(bits(&first), bits(&second), "set state: identical outputs");
    // Serialize, deserialize into a fresh instance of the same model.
    let (st, bytes) = s.serialize(&state).unwrap();
    assert_eq!(st, Status::Ok);
    let mut other = ready("state-other");
    let (st, restored) = other.deserialize(&bytes).unwrap();
    assert_eq!(st, Status::Ok);
    let restored = restored.expect("a state");
    assert_eq!(other.set_state(&restored).unwrap(), Status::Ok);
    let third = run(&mut other, 0.5, 500, h);
    assert_eq!(bits(&first), bits(&third), "deserialized state: identical outputs");
    // Reusing a state handle does not leak or change the semantics.
    let (st, reused) = s.get_state(Some(state)).unwrap();
    assert_eq!(st, Status::Ok);
    assert_eq!(s.free_state(reused).unwrap(), Status::Ok);
    assert_eq!(other.free_state(restored).unwrap(), Status::Ok);
}

#[test]
fn bad_state_buffers_are_rejected_and_the_instance_goes_on() {
    let mut s = ready("bad-buffers");
    run(&mut s, 0.0, 100, 1e-3);
    let (_, state) = s.get_state(None).unwrap();
    let (_, bytes) = s.serialize(&state).unwrap();
    let mut bad: Vec<(&str, Vec<u8>)> = vec![("truncated", bytes[..bytes.len() / 2].to_vec()), ("empty", vec![])];
    let mut corrupted = bytes.clone();
    corrupted[bytes.len() / 2] ^= 0x5a;
    bad.push(("corrupted", corrupted));
    // A state of another model.
    let lib = common::load(&spring_damper::META);
    let mut sd = Slave::ready(&lib, "foreign-source", &[], &[]).unwrap();
    let (_, sd_state) = sd.get_state(None).unwrap();
    let (_, foreign) = sd.serialize(&sd_state).unwrap();
    bad.push(("foreign", foreign));
    for (what, buf) in bad {
        let before = s.messages().len();
        let (st, _) = s.deserialize(&buf).unwrap();
        assert_eq!(st, Status::Error, "{what} buffer");
        let msgs = s.messages();
        assert!(msgs.len() > before && msgs.last().unwrap().contains("fmi2DeSerializeFMUstate"), "{what}: {msgs:?}");
    }
    // The instance still steps normally.
    let rows = run(&mut s, 0.1, 10, 1e-3);
    assert!(rows.iter().all(|r| r.iter().all(|x| x.is_finite())));
}

/// Asserts that the call failed with fmi2Error and that the last log line names `culprit`.
fn rejected(s: &Slave, st: Status, culprit: &str) {
    assert_eq!(st, Status::Error, "expected fmi2Error for {culprit}");
    let msgs = s.messages();
    let last = msgs.last().expect("a log message");
    assert!(last.contains(culprit), "message {last:?} does not name {culprit}");
}

#[test]
fn bad_inputs_and_calls_are_rejected_with_named_errors() {
    let lib = common::load(&META);
    let mut s = Slave::instantiate(&lib, "bad-input", false).unwrap();
    // Out of sequence: stepping before initialization.
    let st = s.do_step(0.0, 1e-3).unwrap();
    rejected(&s, st, "fmi2DoStep");
    assert!(s.messages().last().unwrap().contains("Instantiated"));
    assert_eq!(s.setup(0.0, Some(1.0)).unwrap(), Status::Ok);
    assert_eq!(s.enter_initialization().unwrap(), Status::Ok);
    // A bad parameter, reported at fmi2ExitInitializationMode with its range.
    assert_eq!(s.set_real(&[fg::STROKE as u32], &[-0.01]).unwrap(), Status::Ok);
    let st = s.exit_initialization().unwrap();
    rejected(&s, st, "stroke = -0.01");
    assert_eq!(s.set_real(&[fg::STROKE as u32], &[0.09]).unwrap(), Status::Ok);
    assert_eq!(s.set_real(&[fg::K_B as u32], &[1e6]).unwrap(), Status::Ok);
    let st = s.exit_initialization().unwrap();
    rejected(&s, st, "k_b = 1000000");
    assert_eq!(s.set_real(&[fg::K_B as u32], &[META.variables[fg::K_B].start]).unwrap(), Status::Ok);
    assert_eq!(s.set_integer(&[fg::N_GEARS as u32], &[0]).unwrap(), Status::Ok);
    let st = s.exit_initialization().unwrap();
    rejected(&s, st, "n_gears = 0");
    assert_eq!(s.set_integer(&[fg::N_GEARS as u32], &[2]).unwrap(), Status::Ok);
    assert_eq!(s.exit_initialization().unwrap(), Status::Ok);
    // Inputs: NaN and infinity, named; the value is not taken.
    for (vr, x, name) in [(Q, f64::NAN, "q = NaN"), (V, f64::INFINITY, "v = inf")] {
        let st = s.set_real(&[vr as u32], &[x]).unwrap();
        rejected(&s, st, name);
    }
    // Steps: negative, zero, NaN; a wrong communication point.
    for h in [-1e-3, 0.0, f64::NAN] {
        let st = s.do_step(0.0, h).unwrap();
        rejected(&s, st, "communicationStepSize");
    }
    let st = s.do_step(0.5, 1e-3).unwrap();
    rejected(&s, st, "currentCommunicationPoint = 0.5");
    // Unknown value reference, wrong type, output set, fixed parameter after init.
    let st = s.set_real(&[999], &[1.0]).unwrap();
    rejected(&s, st, "unknown value reference 999");
    let (st, _) = s.get_real(&[fg::BRANCH as u32]).unwrap();
    rejected(&s, st, "branch");
    let st = s.set_real(&[S as u32], &[1.0]).unwrap();
    rejected(&s, st, "S is an output");
    let st = s.set_real(&[fg::ETA as u32], &[0.5]).unwrap();
    rejected(&s, st, "eta is a fixed parameter");
    let st = s.set_debug_logging(true, &["logNonsense"]).unwrap();
    rejected(&s, st, "logNonsense");
    // The instance was never disturbed: it runs, and after fmi2Reset it runs again
    // exactly like a fresh instance.
    let a = collision(&mut s, 100e3, 100e3, 1.5, 1e-3, 2.0).unwrap();
    assert_eq!(s.reset().unwrap(), Status::Ok);
    assert_eq!(s.setup(0.0, None).unwrap(), Status::Ok);
    assert_eq!(s.enter_initialization().unwrap(), Status::Ok);
    assert_eq!(s.exit_initialization().unwrap(), Status::Ok);
    let b = collision(&mut s, 100e3, 100e3, 1.5, 1e-3, 2.0).unwrap();
    let fresh = collision(&mut ready("bad-input-fresh"), 100e3, 100e3, 1.5, 1e-3, 2.0).unwrap();
    assert_eq!(a, fresh);
    assert_eq!(b, fresh);
}

#[test]
fn eight_threads_give_the_sequential_results() {
    let speeds: Vec<f64> = (0..8).map(|i| 0.5 + 0.3 * i as f64).collect();
    let sequential: Vec<_> =
        speeds.iter().map(|&v| collision(&mut ready(&format!("seq-{v}")), 80e3, 100e3, v, 1e-4, 2.0).unwrap()).collect();
    let lib = common::load(&META);
    let handles: Vec<_> = speeds
        .iter()
        .map(|&v| {
            let mut s = Slave::ready(&lib, &format!("par-{v}"), &[], &[]).unwrap();
            std::thread::spawn(move || collision(&mut s, 80e3, 100e3, v, 1e-4, 2.0).unwrap())
        })
        .collect();
    let parallel: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(sequential, parallel);
}

#[test]
fn events_are_logged_only_when_asked_for() {
    let mut s = ready("events");
    run(&mut s, 0.0, 300, 1e-3);
    assert!(!s.messages().iter().any(|m| m.contains("branch")), "logEvents is off by default");
    assert_eq!(s.set_debug_logging(true, &["logEvents"]).unwrap(), Status::Ok);
    run(&mut s, 0.3, 400, 1e-3);
    let msgs = s.messages();
    assert!(msgs.iter().any(|m| m.contains("branch Loading -> Stuck")), "{msgs:?}");
}

#[test]
fn car_collision_conserves_energy_and_does_not_depend_on_the_step() {
    let coarse = collision(&mut ready("coll-1ms"), 100e3, 100e3, 1.5, 1e-3, 3.0).unwrap();
    let fine = collision(&mut ready("coll-10us"), 100e3, 100e3, 1.5, 1e-5, 3.0).unwrap();
    for c in [&coarse, &fine] {
        let balance = c.kinetic_after + c.absorbed + c.stored;
        let err = (c.kinetic_before - balance).abs() / c.kinetic_before;
        eprintln!(
            "steps {}: KE0 {:.1} J, KE1 {:.1} J, E_abs {:.1} J, E_stored {:.1} J, balance error {:.2e}",
            c.steps, c.kinetic_before, c.kinetic_after, c.absorbed, c.stored, err
        );
        assert!((c.kinetic_before - c.kinetic_after - c.absorbed).abs() <= 5e-3 * c.kinetic_before);
        if c.steps > 10_000 {
            // At 10 us the host and the FMU see the same sub-steps. The FMU's W is the
            // exact work along its path; the host's Verlet energy is the trapezoid rule on
            // the same forces, which errs at the branch changes inside a sub-step, and
            // reads element k's dashpot as the trapezoid rather than backward Euler's own
            // beta_k*rate^2*dt: measured 1.5e-6 of the kinetic energy.
            assert!(err < 5e-6, "balance error {err}");
        }
    }
    let df = (coarse.peak_force - fine.peak_force).abs() / fine.peak_force;
    let dq = (coarse.max_compression - fine.max_compression).abs() / fine.max_compression;
    eprintln!(
        "1 ms vs 10 us: peak force {:.1} / {:.1} kN ({df:.2e}), max compression {:.2} / {:.2} mm ({dq:.2e})",
        coarse.peak_force * 1e-3,
        fine.peak_force * 1e-3,
        coarse.max_compression * 1e3,
        fine.max_compression * 1e3
    );
    assert!(df < 0.01 && dq < 0.01);
}

#[test]
fn outputs_follow_inputs_set_at_the_same_instant() {
    // Direct feedthrough, as <ModelStructure> declares: after setting q, S reflects it.
    let mut s = ready("feedthrough");
    assert_eq!(s.set_real(&[Q as u32, V as u32], &[-0.05, 0.0]).unwrap(), Status::Ok);
    let (_, before_step) = s.get_real(&[S as u32, W as u32, E_ABS as u32]).unwrap();
    assert!(before_step[0] < -1e5, "S = {}", before_step[0]);
    // The following step starts from there: no second jump, no extra work.
    assert_eq!(s.do_step(0.0, 1e-3).unwrap(), Status::Ok);
    let (_, after) = s.get_real(&[S as u32, W as u32]).unwrap();
    // (equal up to the rounding of the backward-Euler terms of beta_k at v = 0)
    assert!((after[0] - before_step[0]).abs() <= 1e-12 * before_step[0].abs());
    assert!((after[1] - before_step[1]).abs() <= 1e-9 * before_step[1].abs());
}
