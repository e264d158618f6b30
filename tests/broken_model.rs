//! The conformance suite is not a formality: on a deliberately broken model (a
//! SpringDamper that does not restore a deserialized FMU state, `tests/broken_fmu/`) the generic
//! state check fails, while the checks the defect does not touch pass.

mod common;

// The test needs the metadata only (the model runs in the built binary).
#[path = "broken_fmu/src/model.rs"]
#[allow(dead_code)]
mod broken;

use std::path::PathBuf;

use common::suite;
use railfmu::import::Library;

#[test]
fn the_suite_fails_on_a_model_that_does_not_restore_its_state() {
    let so = common::target_dir().join("release").join("libBrokenState.so");
    assert!(so.exists(), "{}: build it with `cargo build --release -p fmu-broken-state` (tests/run.sh does)", so.display());
    let xml = railfmu_model_description::model_description_xml(&broken::META);
    let lib = Library::from_parts(&xml, &PathBuf::from(&so)).unwrap();
    let meta = &broken::META;
    let err = suite::state_round_trip(meta, &lib).expect_err("the suite must catch a model that does not restore its state");
    // (fmi2GetFMUstate/fmi2SetFMUstate copy the whole model in the generic layer; the
    // model's own load_state serves deserialization, where the defect shows.)
    assert!(err.contains("a deserialized state does not continue bit for bit"), "{err}");
    // The rest of it conforms: the suite tells the defect, not noise.
    suite::exports_all_functions(&lib).unwrap();
    suite::names_bad_inputs(meta, &lib).unwrap();
    suite::reset_is_fresh(meta, &lib).unwrap();
}
