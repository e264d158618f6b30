//! The bounded stable run of the C-ABI fuzz driver (`fuzz/src/driver.rs`) for CI: every
//! model family gets its committed corpus (`fuzz/corpus/<family>/`) and then random call
//! sequences for a fixed time, 6 s per family (42 s in all). The long coverage-guided
//! runs are `cargo +nightly fuzz run <family>` (see `fuzz/README.md`).

#[path = "../fuzz/src/driver.rs"]
mod driver;

use std::time::{Duration, Instant};

use railfmu::fmi::CouplingModel;
use railfmu::models::{friction_gear, hydraulic, spring_damper};

const BUDGET: Duration = Duration::from_secs(6);

/// SplitMix64 bytes: the same random inputs on every run.
fn random_input(seed: &mut u64) -> Vec<u8> {
    let mut next = || {
        *seed = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    let n = 16 + (next() % 2048) as usize;
    (0..n).map(|_| next() as u8).collect()
}

fn smoke<M: CouplingModel>(family: &str) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(family);
    let mut corpus: Vec<_> =
        std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())).flatten().map(|e| e.path()).collect();
    corpus.sort();
    assert!(!corpus.is_empty(), "no corpus for {family}");
    for path in &corpus {
        driver::drive::<M>(&std::fs::read(path).unwrap());
    }
    let (start, mut seed, mut runs) = (Instant::now(), 0x5eed ^ family.len() as u64, 0u64);
    while start.elapsed() < BUDGET {
        let input = random_input(&mut seed);
        if std::panic::catch_unwind(|| driver::drive::<M>(&input)).is_err() {
            // Kept for `cargo fuzz run <family> <file>` and for the corpus once fixed.
            let keep = std::env::temp_dir().join(format!("railfmu-fuzz-smoke-{family}-{runs}"));
            std::fs::write(&keep, &input).unwrap();
            panic!("{family}: random input {runs} failed; written to {}", keep.display());
        }
        runs += 1;
    }
    eprintln!("{family}: {} corpus inputs and {runs} random inputs in {:?}", corpus.len(), start.elapsed());
}

// One test, families in turn: the driver owns the process's logger and its per-thread
// capture, and the budget is CI's.
/// Replays one input given by `RAILFMU_FUZZ_REPLAY=<family>:<file>` (with
/// `RAILFMU_FUZZ_TRACE=1` to print the calls); does nothing otherwise.
#[test]
fn replay_one_input() {
    let Some(spec) = std::env::var_os("RAILFMU_FUZZ_REPLAY") else { return };
    let spec = spec.to_string_lossy().into_owned();
    let (family, file) = spec.split_once(':').expect("<family>:<file>");
    let input = std::fs::read(file).unwrap();
    match family {
        "friction_single" => driver::drive::<friction_gear::FrictionDraftGear>(&input),
        "tabulated" => driver::drive::<friction_gear::tabulated::DraftGear>(&input),
        "pair" => driver::drive::<friction_gear::tabulated::DraftGearPair>(&input),
        "hydraulic_damper" => driver::drive::<hydraulic::fmu::HydraulicDamper>(&input),
        "inclined_damper" => driver::drive::<hydraulic::fmu::inclined::InclinedDamper>(&input),
        "hydraulic_member" => driver::drive::<hydraulic::fmu::member::HydraulicMember>(&input),
        "spring_damper" => driver::drive::<spring_damper::SpringDamper>(&input),
        other => panic!("unknown family {other}"),
    }
}

#[test]
fn every_family_survives_random_call_sequences() {
    smoke::<friction_gear::FrictionDraftGear>("friction_single");
    smoke::<friction_gear::tabulated::DraftGear>("tabulated");
    smoke::<friction_gear::tabulated::DraftGearPair>("pair");
    smoke::<hydraulic::fmu::HydraulicDamper>("hydraulic_damper");
    smoke::<hydraulic::fmu::inclined::InclinedDamper>("inclined_damper");
    smoke::<hydraulic::fmu::member::HydraulicMember>("hydraulic_member");
    smoke::<spring_damper::SpringDamper>("spring_damper");
}
