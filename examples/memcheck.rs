//! The memory check of every model family: N full life cycles per family through the
//! packaged binaries and the C ABI (instantiate, initialize, step, get/set/serialize/
//! deserialize/free FMU states, reset, terminate, free), meant to run under valgrind:
//!
//! ```sh
//! cargo build --release --example memcheck
//! valgrind --leak-check=full --errors-for-leak-kinds=definite --error-exitcode=1 \
//!     target/release/examples/memcheck 10000
//! ```
//! (`bash tests/memcheck.sh` does both.) Needs the packaged FMUs in `target/fmu/`.

use std::path::PathBuf;

use railfmu::certify::Device;
use railfmu::fmi::log::Status;
use railfmu::models::one_per_binary;

fn ok(st: Status, what: &str) {
    assert!(st <= Status::Warning, "{what}: {st:?}");
}

fn main() {
    let cycles: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(100);
    let fmu_dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target/fmu");
    // One FMU per binary (family).
    for e in one_per_binary() {
        let id = e.meta.model_identifier;
        let device = Device::open(&fmu_dir.join(format!("{id}.fmu"))).unwrap_or_else(|e| panic!("{e}"));
        let inputs: Vec<u32> = e.meta.inputs().map(|i| i as u32).collect();
        for k in 0..cycles {
            let mut s = device.instance(&format!("mem-{id}-{k}")).unwrap();
            let x = -1e-3 * (k % 50) as f64;
            let values: Vec<f64> = inputs.iter().enumerate().map(|(j, _)| if j % 2 == 0 { x } else { -0.1 }).collect();
            ok(s.set_real(&inputs, &values).unwrap(), "fmi2SetReal");
            ok(s.do_step(0.0, 1e-4).unwrap(), "fmi2DoStep");
            let (st, state) = s.get_state(None).unwrap();
            ok(st, "fmi2GetFMUstate");
            ok(s.do_step(1e-4, 1e-4).unwrap(), "fmi2DoStep");
            let (st, state) = s.get_state(Some(state)).unwrap();
            ok(st, "fmi2GetFMUstate (reused)");
            ok(s.set_state(&state).unwrap(), "fmi2SetFMUstate");
            let (st, bytes) = s.serialize(&state).unwrap();
            ok(st, "fmi2SerializeFMUstate");
            let (st, copy) = s.deserialize(&bytes).unwrap();
            ok(st, "fmi2DeSerializeFMUstate");
            let copy = copy.expect("a state");
            // A mangled buffer is refused, and leaves nothing behind.
            let mut bad = bytes.clone();
            bad[bytes.len() / 2] ^= 0x10;
            let (st, refused) = s.deserialize(&bad).unwrap();
            assert!(st == Status::Error && refused.is_none());
            ok(s.set_state(&copy).unwrap(), "fmi2SetFMUstate (deserialized)");
            ok(s.free_state(copy).unwrap(), "fmi2FreeFMUstate");
            ok(s.free_state(state).unwrap(), "fmi2FreeFMUstate");
            ok(s.do_step(2e-4, 1e-4).unwrap(), "fmi2DoStep");
            if k % 2 == 0 {
                ok(s.reset().unwrap(), "fmi2Reset");
            } else {
                ok(s.terminate().unwrap(), "fmi2Terminate");
            }
            drop(s); // fmi2FreeInstance
        }
        println!("{id}: {cycles} cycles");
    }
}
