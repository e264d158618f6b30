//! Random FMI 2.0 call sequences on railfmu::models::friction_gear::presets::DraftGear.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| railfmu_fuzz::drive::<railfmu::models::friction_gear::presets::DraftGear>(data));
