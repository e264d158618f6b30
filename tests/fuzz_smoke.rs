//! The bounded stable run of the C-ABI fuzz driver (`fuzz/src/driver.rs`) for CI: every
//! model family gets its committed corpus (`fuzz/corpus/<family>/`) and then random call
//! sequences for a fixed time, 6 s per family (42 s in all). The long coverage-guided
//! runs are `cargo +nightly fuzz run <family>` (see `fuzz/README.md`).

#[path = "../fuzz/src/driver.rs"]
mod driver;

use std::time::{Duration, Instant};

use railfmu::fmi::CouplingModel;

/// Per family: 8 families in 48 s.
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
    // A family without a committed corpus yet (`python3 fuzz/make_seeds.py` makes one)
    // still gets the random inputs.
    let mut corpus: Vec<_> = std::fs::read_dir(&dir).map(|d| d.flatten().map(|e| e.path()).collect()).unwrap_or_default();
    corpus.sort();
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
/// The corpus and fuzz-target name of a family: its binary in snake case.
fn snake(binary: &str) -> String {
    let mut out = String::new();
    for (i, c) in binary.chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            out.push('_');
        }
        out.push(c.to_ascii_lowercase());
    }
    out
}

/// Replays one input given by `RAILFMU_FUZZ_REPLAY=<family>:<file>` (the family in
/// snake case, as the fuzz targets are named; with `RAILFMU_FUZZ_TRACE=1` to print the
/// calls); does nothing otherwise.
#[test]
fn replay_one_input() {
    let Some(spec) = std::env::var_os("RAILFMU_FUZZ_REPLAY") else { return };
    let spec = spec.to_string_lossy().into_owned();
    let (family, file) = spec.split_once(':').expect("<family>:<file>");
    let input = std::fs::read(file).unwrap();
    let mut found = false;
    macro_rules! replay {
        ($binary:ident, $model:ty) => {
            if snake(stringify!($binary)) == family {
                driver::drive::<$model>(&input);
                found = true;
            }
        };
    }
    railfmu::families!(replay);
    assert!(found, "unknown family {family}");
}

// One test, families in turn: the driver owns the process's logger and its per-thread
// capture, and the budget is CI's.
#[test]
fn every_family_survives_random_call_sequences() {
    macro_rules! smoke {
        ($binary:ident, $model:ty) => {
            smoke::<$model>(&snake(stringify!($binary)));
        };
    }
    railfmu::families!(smoke);
}
