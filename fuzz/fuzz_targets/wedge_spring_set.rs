//! Random FMI 2.0 call sequences on railfmu::models::wedge::WedgeSpringSet.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| railfmu_fuzz::drive::<railfmu::models::wedge::WedgeSpringSet>(data));
